"""The walking engine's online feedback: signs, stance weighting, the CoM shift, the wiring."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.models.terrain import Carpet
from smclab.planning.nao.balance import (
    AttitudeFeedback,
    BalancedReference,
    BalanceGains,
    WalkFeedback,
    torso_jacobian,
)
from smclab.planning.nao.ik import LEG_JOINTS, nao_legs_ik
from smclab.planning.nao.schedule import stance_weights, support_share
from smclab.planning.nao.turning import yaw_jacobian
from smclab.planning.nao.walk import plan_walk


@pytest.fixture(scope="module")
def setup():
    walk = plan_walk("straight")
    plant = get_robot("nao").kinematics_plant()
    return walk, plant


def _state(plant, walk, k, rpy=(0.0, 0.0, 0.0), rate=(0.0, 0.0, 0.0)):
    """The plan's posture at sample ``k`` with the torso turned by ``rpy`` and spinning."""
    context = plant.CreateDefaultContext()
    q12 = np.insert(walk.q[k], 6, walk.q[k, 0])
    for name, angle in zip(LEG_JOINTS, q12):
        plant.GetJointByName(name).set_angle(context, angle)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("torso"),
                          RigidTransform(RollPitchYaw(*rpy), walk.torso[k]))
    x = plant.GetPositionsAndVelocities(context).copy()
    x[plant.num_positions():plant.num_positions() + 3] = rate
    return x


def test_gains_are_validated_and_zero_means_off():
    assert not BalanceGains().active
    assert BalanceGains(d_com=0.05).active
    with pytest.raises(ValueError, match="k_ankle"):
        BalanceGains(k_ankle=-1.0)
    with pytest.raises(ValueError, match="d_com"):
        BalanceGains(d_com=float("nan"))


def test_stance_weights_ramp_between_zero_and_one(setup):
    walk, _ = setup
    weights = stance_weights(walk.times, walk.swing)
    lift = walk.footsteps.steps[0].lift_time  # the right foot lifts first
    right = [weights.value(t)[1, 0] for t in (lift - 0.05, lift, lift + 0.05)]
    assert right[0] == pytest.approx(1.0) and right[2] == pytest.approx(0.0)
    assert 0.0 < right[1] < 1.0
    assert weights.value(lift + 0.05)[0, 0] == pytest.approx(1.0)  # the left one stands


def test_attitude_feedback_turns_the_stance_ankles_and_hips_against_the_tilt(setup):
    walk, plant = setup
    gains = BalanceGains(k_ankle=1.0, d_ankle=0.1, k_hip=0.5, d_hip=0.0)
    feedback = WalkFeedback(walk, gains, plant)
    step = walk.footsteps.steps[0]
    t = 0.5 * (step.lift_time + step.land_time)  # right foot in the air, left stance
    k = int(round(t / (walk.times[1] - walk.times[0])))
    names = list(walk.joint_names)
    pitch, roll, spin = 0.02, -0.01, 0.3
    dq = feedback.correction(t, _state(plant, walk, k, rpy=(roll, pitch, 0.0),
                                       rate=(0.0, spin, 0.0)))
    # Leaning forward: the stance ankle pitches the body back (+), by k theta + d w_y.
    assert dq[names.index("LAnklePitch")] == pytest.approx(pitch + 0.1 * spin, rel=1e-6)
    assert dq[names.index("LHipPitch")] == pytest.approx(0.5 * pitch, rel=1e-6)
    assert dq[names.index("LAnkleRoll")] == pytest.approx(roll, rel=1e-6)
    assert dq[names.index("LHipRoll")] == pytest.approx(0.5 * roll, rel=1e-6)
    # The swinging leg is left alone.
    for name in ("RAnklePitch", "RAnkleRoll", "RHipPitch", "RHipRoll"):
        assert dq[names.index(name)] == 0.0
    assert feedback.correction(t, _state(plant, walk, k)) == pytest.approx(np.zeros(11))


def test_levelling_turns_the_swing_foot_level_in_the_world_and_leaves_the_stance_leg(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(k_level=1.0), plant)
    step = walk.footsteps.steps[0]  # the right foot swings, the left one stands
    t = 0.5 * (step.lift_time + step.land_time)
    k = int(round(t / (walk.times[1] - walk.times[0])))
    roll, pitch = 0.012, -0.008
    x = _state(plant, walk, k, rpy=(roll, pitch, 0.0))
    dq = feedback.correction(t, x)
    names = list(walk.joint_names)
    assert dq[names.index("RAnkleRoll")] == pytest.approx(-roll, rel=1e-6)
    assert dq[names.index("RAnklePitch")] == pytest.approx(-pitch, rel=1e-6)
    moved = {"RAnkleRoll", "RAnklePitch"}
    np.testing.assert_array_equal([dq[i] for i, n in enumerate(names) if n not in moved], 0.0)

    def foot_tilt(q11, state=x):
        context = plant.CreateDefaultContext()
        plant.SetPositionsAndVelocities(context, state)
        for name, angle in zip(LEG_JOINTS, np.insert(q11, 6, q11[0])):
            plant.GetJointByName(name).set_angle(context, angle)
        pose = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("r_ankle"))
        return RollPitchYaw(pose.rotation()).vector()[:2]

    # Carried along with the tilted torso the swing foot is tilted; levelled, it is as flat
    # as in the plan (up to the second-order coupling of the two tilts).
    planned = foot_tilt(walk.q[k], _state(plant, walk, k))
    assert np.max(np.abs(foot_tilt(walk.q[k]) - planned)) > 0.007
    np.testing.assert_allclose(foot_tilt(walk.q[k] + dq), planned, atol=5e-4)
    # In double support both legs stand: nothing to level.
    ds = int(np.flatnonzero((walk.times > step.land_time + 0.05) & (walk.swing == 0))[0])
    level = feedback.correction(walk.times[ds], _state(plant, walk, ds, rpy=(roll, pitch, 0.0)))
    np.testing.assert_allclose(level, 0.0, atol=1e-12)


def test_com_velocity_error_shifts_the_torso_through_the_leg_ik_jacobian(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(d_com=0.05), plant)
    k = 300
    t = walk.times[k]
    x = _state(plant, walk, k)
    nq = plant.num_positions()
    # The plan's own posture, moving with the plan's CoM velocity plus 0.1 m/s forward.
    x[nq + 3:nq + 5] = walk.com_velocity[k, :2] + [0.1, 0.0]
    dq = feedback.correction(t, x)
    jacobian = torso_jacobian(walk)[k]
    np.testing.assert_allclose(dq, jacobian @ [-0.05 * 0.1, 0.0], atol=1e-9)  # 5 mm back
    assert np.max(np.abs(dq)) > 5e-3
    # The Jacobian is the leg IK's: a 0.5 mm torso shift re-solved agrees within 2 %.
    shifted = walk.torso[k] + [-5e-4, 0.0, 0.0]
    q = nao_legs_ik(np.vstack([walk.torso[k], shifted]), np.vstack([walk.left_sole[k]] * 2),
                    np.vstack([walk.right_sole[k]] * 2), check_limits=False)
    exact = np.delete(q[1] - q[0], 6)
    np.testing.assert_allclose(jacobian @ [-5e-4, 0.0], exact, atol=0.02 * np.max(np.abs(exact)))


def test_support_share_is_the_stance_foot_and_linear_across_double_support(setup):
    walk, _ = setup
    share = support_share(walk.times, walk.swing)
    np.testing.assert_array_equal(share[walk.swing == 2], 1.0)  # right swings: left stands
    np.testing.assert_array_equal(share[walk.swing == 1], 0.0)
    assert share[0] == share[-1] == 0.5
    # The first double support after a right touch-down hands the support from left to right
    # at a constant rate.
    land = walk.footsteps.steps[0].land_time
    rows = np.flatnonzero((walk.times > land) & (walk.swing == 0))[:5]
    np.testing.assert_allclose(np.diff(share[rows]), np.diff(share[rows])[0], atol=1e-12)
    assert np.all(np.diff(share[rows]) < 0)


def _shifted(x, offset):
    """The state ``x`` with the whole robot moved by ``offset`` (x, y) in the world."""
    out = x.copy()
    out[4:6] += offset  # the floating base's position follows its quaternion in q
    return out


def test_footholds_move_only_the_swing_foot_against_the_stance_foots_drift(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(k_foot=0.5), plant)
    step = walk.footsteps.steps[0]  # the right foot swings, the left one stands
    t = 0.5 * (step.lift_time + step.land_time)
    k = int(round(t / (walk.times[1] - walk.times[0])))
    x = _state(plant, walk, k)
    assert feedback.correction(t, x) == pytest.approx(np.zeros(11), abs=1e-12)
    drift = np.array([0.004, -0.002])  # the stance foot (and the body) 4 mm ahead, 2 mm right
    dq = feedback.correction(t, _shifted(x, drift))
    names = list(walk.joint_names)
    left = [names.index(n) for n in names if n.startswith("L")]
    right = [names.index(n) for n in names if n.startswith("R")]
    np.testing.assert_array_equal(dq[left], 0.0)
    np.testing.assert_allclose(dq[right], torso_jacobian(walk)[k][right] @ (0.5 * drift),
                               rtol=1e-9)
    # The same as re-solving the IK with the swing foot half the drift back on its plan.
    q = nao_legs_ik(np.vstack([walk.torso[k]] * 2), np.vstack([walk.left_sole[k]] * 2),
                    np.vstack([walk.right_sole[k], walk.right_sole[k] - [*0.5 * drift, 0.0]]),
                    check_limits=False)
    exact = np.delete(q[1] - q[0], 6)
    np.testing.assert_allclose(dq, exact, atol=0.05 * np.max(np.abs(exact)))


def test_footholds_leave_a_rigidly_shifted_double_support_alone(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(k_foot=1.0), plant)
    k = int(np.flatnonzero((walk.times > walk.footsteps.steps[0].land_time + 0.05)
                           & (walk.swing == 0))[0])
    x = _shifted(_state(plant, walk, k), [0.003, 0.003])
    # Both feet (and the torso) off their plan by the same offset: the legs already agree.
    assert feedback.correction(walk.times[k], x) == pytest.approx(np.zeros(11), abs=1e-12)


def test_the_closed_loop_feeds_the_plant_state_to_the_engine():
    loop = build_closed_loop(make_scenario("nao", "pd", duration=1.0))
    reference = loop.diagram.GetSubsystemByName("reference")
    assert reference.HasInputPort("plant_state")
    assert loop.metadata["balance"]["d_com"] > 0


def test_yaw_direction_turns_the_right_foot_against_the_left_and_nothing_else(setup):
    walk, plant = setup
    k = int(np.flatnonzero(walk.swing == 2)[10])  # left single support
    share = support_share(walk.times, walk.swing)
    direction = yaw_jacobian(walk, plant, share)[k]
    context = plant.CreateDefaultContext()

    def relative(q11):
        """(right foot in left foot, torso in left foot) for the 11 actuated angles."""
        x = _state(plant, walk, k)
        plant.SetPositionsAndVelocities(context, x)
        for name, angle in zip(LEG_JOINTS, np.insert(q11, 6, q11[0])):
            plant.GetJointByName(name).set_angle(context, angle)
        left = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("l_ankle")).inverse()
        return tuple(left @ plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(body))
                     for body in ("r_ankle", "torso"))

    angle = 1e-4
    (foot0, torso0), (foot1, torso1) = relative(walk.q[k]), relative(walk.q[k] + angle * direction)
    turn = RollPitchYaw((foot0.inverse() @ foot1).rotation()).vector()
    np.testing.assert_allclose(turn / angle, [0.0, 0.0, 1.0], atol=1e-3)
    np.testing.assert_allclose((foot1.translation() - foot0.translation()) / angle, 0.0,
                               atol=1e-3)
    tilt = RollPitchYaw((torso0.inverse() @ torso1).rotation()).vector()
    np.testing.assert_allclose(tilt[:2] / angle, 0.0, atol=1e-3)  # the torso turns, level
    np.testing.assert_allclose((torso1.translation() - torso0.translation()) / angle, 0.0,
                               atol=1e-3)
    # Mostly the hip yaw-pitch pair: 1/sqrt(2) rad per rad on its 45-degree axes.
    assert direction[0] == pytest.approx(1 / np.sqrt(2), abs=0.03)


def test_heading_feedback_turns_the_swing_foot_back_to_the_plans_heading(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(k_yaw=0.5), plant)
    step = walk.footsteps.steps[0]  # the right foot swings
    t = 0.5 * (step.lift_time + step.land_time)
    k = int(round(t / (walk.times[1] - walk.times[0])))
    direction = yaw_jacobian(walk, plant, support_share(walk.times, walk.swing))[k]
    # The robot turned 2 degrees left, stance foot and all: the swing foot turns back by half.
    dq = feedback.correction(t, _state(plant, walk, k, rpy=(0.0, 0.0, np.radians(2.0))))
    np.testing.assert_allclose(dq, direction * (0.0 - 0.5 * np.radians(2.0)), rtol=1e-9)


def test_the_engine_runs_once_per_tick_and_the_log_shows_what_the_servo_was_given(monkeypatch):
    calls = []
    original = WalkFeedback.correction

    def spy(self, t, plant_state):
        out = original(self, t, plant_state)
        calls.append((t, out, np.array(plant_state)))
        return out

    monkeypatch.setattr(WalkFeedback, "correction", spy)
    robot = get_robot("nao")
    result = run("nao", "pd", duration=0.3, progress=False)
    # One evaluation per 10 ms tick (the final instant is logged, never sampled).
    np.testing.assert_allclose([t for t, _, _ in calls], result.time[:-1], atol=1e-12)
    walk = robot.plan("straight", 0.3, Carpet(seed=0)).source
    planned = np.array([walk.trajectory.value(t).ravel() for t in result.time])
    expected = np.array([out for _, out, _ in calls])
    options = robot.options
    if options.feedback_period is not None and options.live_attitude:
        # The attitude terms run in C++ beside it (AttitudeFeedback), on the same state.
        attitude = WalkFeedback(walk, dataclasses.replace(
            options.balance, k_com=0.0, d_com=0.0, k_foot=0.0, k_yaw=0.0),
            robot.kinematics_plant())
        expected = expected + [original(attitude, t, x) for t, _, x in calls]
    np.testing.assert_allclose(result.q_desired[:-1] - planned[:-1], expected, atol=1e-12)


def _random_states(plant, rng, count):
    """Plant states with the torso tilted a few degrees, spinning, joints anywhere near zero."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    for _ in range(count):
        x = np.zeros(nq + nv)
        quaternion = np.concatenate([[1.0], rng.normal(size=3) * [0.05, 0.05, 0.3]])
        x[:4] = quaternion / np.linalg.norm(quaternion)
        x[4:nq] = rng.normal(size=nq - 4) * 0.1
        x[nq:] = rng.normal(size=nv)
        yield x


def test_the_cpp_attitude_terms_are_walk_feedbacks_to_round_off(setup):
    walk, plant = setup
    gains = dataclasses.replace(get_robot("nao").options.balance, k_hip=0.3, d_hip=0.02, k_com=1.0)
    attitude_only = dataclasses.replace(gains, k_com=0.0, d_com=0.0, k_foot=0.0, k_yaw=0.0)
    python, cpp = WalkFeedback(walk, attitude_only, plant), AttitudeFeedback(walk, gains, plant)
    python_context, cpp_context = python.CreateDefaultContext(), cpp.CreateDefaultContext()
    rng = np.random.default_rng(1)
    times = np.concatenate([rng.uniform(-0.5, walk.times[-1] + 0.5, 60), walk.times[::97]])
    largest = 0.0
    for t, x in zip(times, _random_states(plant, rng, times.size)):
        for system, context in ((python, python_context), (cpp, cpp_context)):
            context.SetTime(t)
            system.get_input_port().FixValue(context, x)
        expected = python.get_output_port().Eval(python_context)
        np.testing.assert_allclose(cpp.get_output_port().Eval(cpp_context), expected,
                                   rtol=0, atol=1e-12, err_msg=f"t = {t}")
        largest = max(largest, np.abs(expected).max())
    assert largest > 0.01  # the terms were not all zero


def test_the_split_reference_sums_to_the_whole_engine(setup):
    walk, plant = setup
    gains = get_robot("nao").options.balance
    whole = BalancedReference(walk, gains, plant)
    split = BalancedReference(walk, gains, plant, period=0.01, hold="extrapolate",
                              live_attitude=True)
    contexts = whole.CreateDefaultContext(), split.CreateDefaultContext()
    rng = np.random.default_rng(2)
    for t, x in zip(rng.uniform(0.0, walk.times[-1], 20), _random_states(plant, rng, 20)):
        values = []
        for system, context in zip((whole, split), contexts):
            context.SetTime(t)  # before any grid sample both are live
            system.GetInputPort("plant_state").FixValue(context, x)
            values.append(system.GetOutputPort("desired_state").Eval(context))
        np.testing.assert_allclose(values[1], values[0], rtol=0, atol=1e-12)


def test_a_lagged_feedback_compares_its_input_with_the_plan_of_the_sampling_instant(setup):
    """With ``lag`` L the CoM terms at t read the plan of t - L: a state sampled then gives at
    t the torso shift the unlagged feedback gives it at t - L, mapped by the Jacobian of t."""
    walk, plant = setup
    gains = BalanceGains(k_com=0.5, d_com=0.05)
    lagged, live = WalkFeedback(walk, gains, plant, lag=0.03), WalkFeedback(walk, gains, plant)
    land = walk.footsteps.steps[1].land_time
    k = int(np.flatnonzero((walk.times < land - 0.1) & (walk.swing > 0))[-1])  # single support
    x = _state(plant, walk, k - 3)  # sampled 30 ms before t_k, with the plan's CoM velocity
    nq = plant.num_positions()
    x[nq + 3:nq + 5] = walk.com_velocity[k - 3, :2] + [0.05, -0.02]
    jacobian = torso_jacobian(walk)
    shift = np.linalg.lstsq(jacobian[k - 3], live.correction(walk.times[k - 3], x), rcond=None)[0]
    assert np.max(np.abs(shift)) > 1e-3
    np.testing.assert_allclose(lagged.correction(walk.times[k], x), jacobian[k] @ shift,
                               atol=1e-9)
    # Read against the plan of t_k instead, the plan's own 30 ms of motion counts as error.
    assert np.max(np.abs(live.correction(walk.times[k], x)
                         - lagged.correction(walk.times[k], x))) > 1e-3
    with pytest.raises(ValueError, match="lag"):
        WalkFeedback(walk, gains, plant, lag=-0.01)
