"""Turning in place: the footsteps' yaws and clearance, the rotated soles' polygons and ZMP
reference, the coupled torso yaw of the plan, and a short closed-loop turn."""

import numpy as np
import pytest

from smclab.planning.nao.footsteps import MAX_TURN, TURN_WIDTH, plan_turn
from smclab.planning.nao.ik_turning import nao_legs_ik_yawed
from smclab.planning.nao.speed import SPEED_PLANS, WalkCommand, speed_parameters, turn_footsteps
from smclab.planning.nao.walk import WalkParameters, plan_walk, zmp_margins
from smclab.planning.nao.zmp_reference import SOLE_BOX, sole_support_polygon, zmp_reference


def _turned(points, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.asarray(points) @ np.array([[c, s], [-s, c]])


def test_turning_steps_open_then_close_about_the_midpoint():
    a = np.radians(20.0)
    plan = plan_turn(num_steps=4, turn_step=a)
    assert [s.foot for s in plan.steps] == ["left", "right", "left", "right"]
    np.testing.assert_allclose([s.target_yaw for s in plan.steps], [a, a, 2 * a, 2 * a])
    np.testing.assert_allclose([s.start_yaw for s in plan.steps], [0, 0, a, a])
    half = TURN_WIDTH / 2
    for step in plan.steps:  # each foot across its own heading, TURN_WIDTH / 2 from (0, 0)
        side = half if step.foot == "left" else -half
        h = step.target_yaw
        np.testing.assert_allclose(step.target, [-side * np.sin(h), side * np.cos(h)],
                                   atol=1e-15)
    assert plan.yaws_at_end() == pytest.approx((2 * a, 2 * a))
    clockwise = plan_turn(num_steps=2, turn_step=-a)
    assert [s.foot for s in clockwise.steps] == ["right", "left"]


def test_open_v_keeps_the_heels_apart_by_hand():
    # After the first step at MAX_TURN the left sole is turned by 29 deg about the midpoint; its
    # inner heel corner (-0.055, 0.017) from the midpoint turns to y = -0.055 sin a + 0.017 cos a,
    # while the right sole (not turned) has its inner edge at y = -0.055 + 0.038 = -0.017.
    plan = plan_turn(num_steps=2, turn_step=MAX_TURN)
    step = plan.steps[0]
    x0, x1, y0, y1 = SOLE_BOX
    left = _turned([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], step.target_yaw) + step.target
    a = MAX_TURN
    assert left[:, 1].min() == pytest.approx(-0.055 * np.sin(a) + 0.017 * np.cos(a), abs=1e-12)
    right_inner = plan.right_start[1] - y0  # the right sole spans [-y1, -y0]
    assert left[:, 1].min() - right_inner == pytest.approx(0.0052, abs=1e-4)  # 5 mm apart
    with pytest.raises(ValueError, match="turn_step"):
        plan_turn(num_steps=2, turn_step=1.01 * MAX_TURN)


def test_rotated_support_polygon_by_hand():
    # The left sole alone (right foot swinging) at (0.1, 0.2), turned by 90 deg: (x, y) -> (-y, x).
    x0, x1, y0, y1 = SOLE_BOX
    polygon = sole_support_polygon({"left": (0.1, 0.2), "right": (0.0, 0.0)}, 2,
                                   {"left": np.pi / 2, "right": 0.0})
    expected = np.array([[-y0, x0], [-y0, x1], [-y1, x1], [-y1, x0]]) + [0.1, 0.2]
    assert polygon.shape == (4, 2)
    for corner in expected:
        assert np.min(np.linalg.norm(polygon - corner, axis=1)) < 1e-15


def test_zmp_reference_sits_on_the_turned_stance_sole():
    a = np.radians(25.0)
    plan = plan_turn(num_steps=4, turn_step=a)
    step = plan.steps[2]  # the left foot swings; the right stands turned by a
    stance = plan.steps[1]
    mid = 0.5 * (step.lift_time + step.land_time)
    zmp = zmp_reference(plan, np.array([mid]), forward=0.02, inward=0.01)[0]
    # The right sole's point: 0.02 m ahead and 0.01 m inwards (+y) in its own frame.
    expected = np.asarray(stance.target) + _turned([[0.02, 0.01]], a)[0]
    np.testing.assert_allclose(zmp, expected, atol=1e-15)


def test_turn_45_plan_by_the_rule_with_the_torso_between_the_feet():
    command = SPEED_PLANS["turn_45"]
    _, params = speed_parameters(command, WalkParameters())
    # 45 deg/s with pairs of MAX_TURN (29 deg): T = 29 / (2 * 45) s, 6 s of stepping / T = 18.6
    # steps, rounded to 18 (even).
    assert params.timing.period == pytest.approx(29.0 / 90.0)
    walk = plan_walk("turn_45")
    assert len(walk.footsteps.steps) == 18
    np.testing.assert_allclose(np.degrees(walk.yaws[-1]), [9 * 29.0] * 3, atol=1e-9)
    # One motor drives both hip yaw-pitch joints: at the plan's torso yaw the two legs' own
    # solutions agree, and the torso's yaw stays within 3 deg of the span of the feet's (the
    # mean of the feet's yaws for mirrored legs; the torso over one foot breaks the mirror).
    q = nao_legs_ik_yawed(walk.torso, walk.left_sole, walk.right_sole, *walk.yaws.T)
    np.testing.assert_allclose(q[:, 0], q[:, 6], atol=1e-9)
    np.testing.assert_allclose(np.delete(q, 6, axis=1), walk.q, atol=1e-12)
    low = np.minimum(walk.yaws[:, 1], walk.yaws[:, 2]) - np.radians(3.0)
    high = np.maximum(walk.yaws[:, 1], walk.yaws[:, 2]) + np.radians(3.0)
    assert np.all((low <= walk.yaws[:, 0]) & (walk.yaws[:, 0] <= high))
    assert np.max(zmp_margins(walk)) > 0 and np.min(zmp_margins(walk)) > 0.02
    clockwise = turn_footsteps(WalkCommand(turn=-45.0), WalkParameters())
    assert clockwise.steps[0].foot == "right"
    assert clockwise.yaws_at_end() == pytest.approx(tuple(-np.radians(9 * 29.0) * np.ones(2)))
    with pytest.raises(ValueError, match="turn"):
        WalkCommand(turn=45.0, forward=0.1)
    with pytest.raises(ValueError, match="turn"):
        speed_parameters(WalkCommand(turn=150.0), WalkParameters())


def test_closed_loop_turn_follows_the_plans_heading():
    # The stock PD on carpet seed 0, 4 s: the standing start and 9 turning steps (136 deg).
    from smclab.diagrams import get_robot, run

    result = run("nao", "pd", None, scenario="turn_45", seed=0, duration=4.0)
    assert not result.fell
    walk = plan_walk("turn_45", ground_height=result.metadata["carpet"]["max_height"] / 2)
    yaw = np.unwrap(get_robot("nao").base_yaw(result.plant_q))
    planned = np.interp(result.time, walk.times, walk.yaws[:, 0])
    assert np.degrees(planned[-1]) > 130.0
    # The torso's yaw stays within 8 deg of the plan's (the feet slip a little at each turn).
    assert np.max(np.abs(np.degrees(yaw - yaw[0] - planned))) < 8.0
    from smclab.experiments.nao_speeds import turned_angle

    assert turned_angle(result) == pytest.approx(np.degrees(planned[-1]), abs=8.0)


def test_turn_rows_of_the_speed_table_are_in_degrees_per_second(tmp_path):
    from smclab.experiments.nao_speeds import speed_figure, study_speed_rows
    from smclab.experiments.report_nao import speed_table

    quality = {"fell": False, "fall_time": None, "zmp_rms": 0.03, "cop_inside_share": 0.9,
               "stance_tilt_p95": 0.02, "torso_roll_max": 0.02, "torso_pitch_max": 0.02,
               "heading_drift_per_metre": 10.0, "clearance_min": 0.016,
               "torque_rms_ratio": 0.9, "torque_rms_joint": "LHipPitch", "saturated_share": 0.09}
    rows = [{"id": "pd-turn_45", "seed": None, "measures": {
        "distance_forward": 0.01, "distance_right": 0.0, "turned": 250.0, "quality": quality}},
        {"id": "pd-forward_10", "seed": None, "measures": {
            "distance_forward": 0.5, "distance_right": 0.0, "turned": 1.0, "quality": quality}}]
    speeds = study_speed_rows(rows)
    turn = next(r for r in speeds if r["scenario"] == "turn_45")
    # 18 steps of T = 29 / 90 s, 28 % double support: stepping 18 T - 0.28 T; 9 pairs of 29 deg.
    period = 29.0 / 90.0
    stepping = 18 * period - 0.28 * period
    assert turn["commanded_speed"] == 45.0
    assert turn["planned_speed"] == pytest.approx(261.0 / stepping)
    assert turn["achieved_speed"] == pytest.approx(250.0 / stepping)
    assert any(line.startswith("| turn_45 | 0 | no | 45.000 | 45.711 | 43.785 | deg/s |")
               for line in speed_table(speeds))
    assert speed_figure(speeds, tmp_path / "speeds.png").stat().st_size > 10_000
