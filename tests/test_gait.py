"""The Huang-style gait: continuity at phase switches, consistency with the IK, bad input."""

import numpy as np
import pytest
from test_leg_ik import planar_leg_fk

from smclab.planning.exo.gait import GaitParameters, plan_gait
from smclab.planning.exo.leg_ik import EXO7_LEG
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.systems.foot_contact import FLAT, HEEL, OFF, TOE

EPS = 1e-7


@pytest.fixture(scope="module")
def plan():
    # Non-zero foot angles exercise the toe-off and heel-strike rotations.
    params = GaitParameters(steps=3, lift_off_angle=0.15, strike_angle=0.1, hip_height=0.86,
                            step_length=0.28)
    return plan_gait(params, TorsoTrajectory(offset=0.05, amplitude=0.03, period=0.9))


def test_joint_references_continuous_at_switches(plan):
    traj, vel = plan.trajectory, plan.trajectory.derivative(1)
    for t in plan.switch_times:
        q_before, q_after = traj.value(t - EPS).ravel(), traj.value(t + EPS).ravel()
        v_before, v_after = vel.value(t - EPS).ravel(), vel.value(t + EPS).ravel()
        np.testing.assert_allclose(q_before, q_after, atol=1e-5)
        np.testing.assert_allclose(v_before, v_after, atol=1e-3)


def test_task_space_continuous_at_switches(plan):
    h = 1e-6
    for t in plan.switch_times:
        left = plan.task([t - 2 * h, t - h])
        right = plan.task([t + h, t + 2 * h])
        for key in ("hip", "left_ankle", "right_ankle", "left_psi", "right_psi"):
            a, b = np.asarray(left[key]), np.asarray(right[key])
            np.testing.assert_allclose(a[1], b[0], atol=1e-5, err_msg=f"{key} at {t}")
            slope_left, slope_right = (a[1] - a[0]) / h, (b[1] - b[0]) / h
            np.testing.assert_allclose(slope_left, slope_right, atol=2e-3,
                                       err_msg=f"{key} velocity at {t}")


def test_references_reproduce_the_task(plan):
    t = np.linspace(0.0, plan.duration, 97)
    task = plan.task(t)
    q = np.array([plan.trajectory.value(s).ravel() for s in t])
    for side, cols in (("left", slice(0, 3)), ("right", slice(3, 6))):
        _, ankle, psi = planar_leg_fk(task["hip"], q[:, cols], task["theta"])
        np.testing.assert_allclose(ankle, task[f"{side}_ankle"], atol=2e-5)
        np.testing.assert_allclose(psi, task[f"{side}_psi"], atol=2e-4)


def test_feet_flat_on_the_ground_in_stance(plan):
    t = np.linspace(0.0, plan.duration, 400)
    task, stance = plan.task(t), plan.stance(t)
    for k, side in enumerate(("left", "right")):
        flat = stance[:, k] == FLAT
        np.testing.assert_allclose(task[f"{side}_ankle"][flat, 1], EXO7_LEG.ankle_height)
        np.testing.assert_allclose(task[f"{side}_psi"][flat], 0.0)
    touching = np.column_stack([task[f"{s}_heel_on"] | task[f"{s}_toe_on"]
                                for s in ("left", "right")])
    assert np.all(touching.any(axis=1))  # never both feet in the air
    assert np.all(touching | ~stance)
    assert not np.all(stance.all(axis=1))  # single support happens


def test_zmp_desired_is_middle_of_the_stance_foot(plan):
    p = plan.parameters
    t = p.start_hold + p.initial_shift + 0.5 * p.single_support  # mid-SS of the first step
    left_x = plan.task([t])["left_ankle"][0, 0]
    assert plan.stance([t])[0].tolist() == [True, False]
    assert plan.zmp_desired([t])[0, 0] == pytest.approx(left_x + EXO7_LEG.sole_middle)


def _zmp_desired_per_sample(plan, t):
    """The planned ZMP one sample at a time, from ``plan.task``: the middle of the box around
    the ground points of every edge on the ground."""
    g, out = plan.geometry, []
    for s in t:
        task, points = plan.task([s]), []
        for side, y in (("left", 0.09), ("right", -0.09)):
            x, psi = task[f"{side}_ankle"][0, 0], task[f"{side}_psi"][0]
            for lever, on in ((-g.heel, "heel_on"), (g.toe, "toe_on")):
                if task[f"{side}_{on}"][0]:
                    points.append((x + lever * np.cos(psi)
                                   + (g.ankle_height - g.edge_radius) * np.sin(psi), y))
        points = np.array(points)
        out.append(0.5 * (points.min(axis=0) + points.max(axis=0)))
    return np.array(out)


def test_zmp_desired_matches_the_per_sample_support_polygon(plan):
    """Over the whole plan (every phase and its switches), the vectorised ZMP is the middle of
    each sample's support points, as ``support_points`` lists them."""
    t = np.concatenate([np.linspace(-0.1, plan.duration + 0.1, 400), plan.switch_times])
    zmp = plan.zmp_desired(t)
    np.testing.assert_allclose(zmp, _zmp_desired_per_sample(plan, t), rtol=0, atol=1e-12)
    for k in range(0, t.size, 37):
        points = np.array(plan.support_points(t[k]))
        middle = 0.5 * (points.min(axis=0) + points.max(axis=0))
        np.testing.assert_allclose(zmp[k], middle, rtol=0, atol=1e-12)
    assert plan.zmp_desired(t[5]).shape == (1, 2)


def test_clearance_reached_at_mid_swing(plan):
    p = plan.parameters
    t = p.start_hold + p.initial_shift + 0.5 * p.single_support
    z = plan.task([t])["right_ankle"][0, 1]
    assert z == pytest.approx(EXO7_LEG.ankle_height + p.clearance, abs=1e-9)


@pytest.mark.parametrize("changes, name", [
    ({"step_length": 0.9}, "step_length"),
    ({"step_length": -0.3}, "step_length"),
    ({"step_period": -1.0}, "step_period"),
    ({"double_support": -0.1}, "double_support"),
    ({"double_support": 1.2}, "double_support"),
    ({"clearance": -0.01}, "clearance"),
    ({"initial_shift": 0.0}, "initial_shift"),
    ({"hip_height": 1.2}, "hip_height"),
    ({"steps": 0}, "steps"),
    ({"lift_off_angle": -0.1}, "lift_off_angle"),
    ({"hip_start": 0.2}, "hip_end"),
])
def test_bad_parameters_raise_naming_the_parameter(changes, name):
    with pytest.raises(ValueError, match=name):
        plan_gait(GaitParameters().replace(**changes))


def test_bad_torso_parameters():
    with pytest.raises(ValueError, match="amplitude"):
        TorsoTrajectory(amplitude=-0.1)
    with pytest.raises(ValueError, match="period"):
        TorsoTrajectory(period=0.0)


def test_default_walk_keeps_planned_zmp_inside_support():
    """Huang's criterion: the planned motion's own ZMP stays between the planned contacts."""
    from smclab.diagrams.robots.exo import walk_plan
    from smclab.models.plants import make_exo_plant
    from smclab.planning.exo.stability import planned_zmp

    plan = walk_plan(10.0)
    t = np.arange(0.0, plan.duration, 0.02)
    _, margin = planned_zmp(plan, make_exo_plant(0.0, ground=False), t)
    assert margin.min() > 0.0
    assert np.percentile(margin, 10) > 0.03


def test_hip_rises_over_single_support_and_is_smooth():
    rise = 0.02
    plan = plan_gait(GaitParameters(hip_rise=rise, strike_angle=0.1, steps=2))
    p = plan.parameters
    start = plan.single_support_starts[0]
    z, zd, zdd = plan.hip_height([start + 0.5 * p.single_support, start - 0.01, start])
    np.testing.assert_allclose(z, [p.hip_height + rise, p.hip_height, p.hip_height],
                               atol=1e-15)
    # Rate and acceleration are the derivatives of the height (central differences).
    t = np.linspace(start + 0.01, start + p.single_support - 0.01, 7)
    h = 1e-6
    np.testing.assert_allclose(plan.hip_height(t)[1], (plan.hip_height(t + h)[0]
                               - plan.hip_height(t - h)[0]) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(plan.hip_height(t)[2], (plan.hip_height(t + h)[1]
                               - plan.hip_height(t - h)[1]) / (2 * h), atol=1e-5)
    # The plant's planned base height follows it.
    q, v, _ = plan.plant_motion(t)
    np.testing.assert_allclose(q[:, 1], plan.hip_height(t)[0])
    np.testing.assert_allclose(v[:, 1], plan.hip_height(t)[1])
    with pytest.raises(ValueError, match="hip_rise"):
        GaitParameters(hip_rise=-0.01)


def test_stance_codes_and_rolling_edges_match_the_plant(plan):
    """Toe-off and heel strike: the plan's stance codes, and its joint references roll the
    walker's own edge sphere (exo7.urdf) on the ground without slipping."""
    from smclab.diagrams.robots.exo import HEEL_CENTRE, SPHERE_RADIUS, TOE_CENTRE
    from smclab.models.plants import make_exo_plant

    t = np.linspace(0.0, plan.duration, 2000)
    stance, task = plan.stance(t), plan.task(t)
    assert set(np.unique(stance)) == {OFF, FLAT, TOE, HEEL}
    plant = make_exo_plant(0.0, ground=False)
    context = plant.CreateDefaultContext()
    q = plan.plant_motion(t)[0]
    for k, side in enumerate(("left", "right")):
        foot = plant.GetBodyByName(f"{side}_foot")
        for code, centre, lever in ((TOE, TOE_CENTRE, EXO7_LEG.toe),
                                    (HEEL, HEEL_CENTRE, -EXO7_LEG.heel)):
            rows = np.flatnonzero(stance[:, k] == code)
            assert rows.size > 10
            for i in rows[::5]:
                plant.SetPositions(context, q[i])
                c = plant.EvalBodyPoseInWorld(context, foot) @ centre
                psi = task[f"{side}_psi"][i]
                np.testing.assert_allclose(c[2], SPHERE_RADIUS, atol=3e-5)
                # Rolled from the flat pose: the centre moved -r psi from above the foothold's
                # edge; the planned support point is its ground point.
                foothold = min(plan.footholds[side], key=lambda x: abs(x + lever - c[0]))
                np.testing.assert_allclose(c[0] + SPHERE_RADIUS * psi, foothold + lever,
                                           atol=3e-5)
                points = [p[0] for p in plan.support_points(t[i])]
                assert min(abs(np.array(points) - c[0])) < 3e-5


def test_one_foot_stays_flat_in_double_support():
    """With the rolls split (the defaults), every DS sample has a flat foot."""
    p = GaitParameters(steps=3, lift_off_angle=0.1, strike_angle=0.1)
    plan = plan_gait(p)
    t = np.linspace(p.start_hold, p.walking_time, 3000)
    stance = plan.stance(t)
    both = np.all(stance > 0, axis=1)
    assert np.any(both & np.any(stance > FLAT, axis=1))
    assert np.all(np.any(stance[both] == FLAT, axis=1))
    with pytest.raises(ValueError, match="lift_roll"):
        GaitParameters(lift_roll=0.0)
