"""The NAO's speed plans: the step and timing rule, the refusals beyond reach, a short walk."""

import numpy as np
import pytest

from smclab.planning.nao.footsteps import GaitTiming, plan_right, plan_straight
from smclab.planning.nao.ik import LEG_JOINTS, LEG_LIMITS
from smclab.planning.nao.speed import SPEED_PLANS, WalkCommand, speed_parameters
from smclab.planning.nao.walk import WalkParameters, plan_walk


def _footsteps(name):
    scenario, params = speed_parameters(SPEED_PLANS[name], WalkParameters())
    if scenario == "straight":
        return params, plan_straight(params.num_steps, params.step_length, params.timing)
    return params, plan_right(params.num_steps, params.side_step, params.timing)


# (plan, step (m), period (s), steps, hip height (m)): at the default 0.5 s, 0.10 m/s is a
# 0.05 m step and 0.15 m/s one of 0.075 m, the reach at the 0.185 m hip height; crouched at
# 0.17 m the reach is 0.10 m: 0.20 m/s at 0.5 s, and 0.25 m/s at 0.10 / 0.25 = 0.4 s.
# Sideways a pair of steps (out, close) moves s in 2 T: the 27 mm side step would need
# 0.135 s, below 0.25 s, so 0.10 m/s is 2 * 0.25 * 0.10 = 0.05 m at 0.25 s. Steps: 6 s of
# stepping, rounded to an even number.
# Double support: 28 % of the period, the sideways preset's 10 %.
@pytest.mark.parametrize("name,step,period,num_steps,hip,ds", [
    ("forward_10", 0.05, 0.5, 12, 0.185, 0.28), ("forward_15", 0.075, 0.5, 12, 0.185, 0.28),
    ("forward_20", 0.10, 0.5, 12, 0.17, 0.28), ("forward_25", 0.10, 0.4, 16, 0.17, 0.28),
    ("side_10", 0.05, 0.25, 24, 0.185, 0.10)])
def test_speed_plans_step_and_time_by_the_rule(name, step, period, num_steps, hip, ds):
    params, plan = _footsteps(name)
    assert params.hip_height == pytest.approx(hip)
    assert params.timing.period == pytest.approx(period)
    assert params.timing.double_support == pytest.approx(ds * period)
    assert len(plan.steps) == num_steps
    lifts = np.array([s.lift_time for s in plan.steps])
    np.testing.assert_allclose(np.diff(lifts), period)
    np.testing.assert_allclose([s.land_time - s.lift_time for s in plan.steps],
                               (1 - ds) * period)
    assert lifts[0] == pytest.approx(1.0)  # the default standing start
    left, right = plan.feet_at_end()
    if name.startswith("forward"):
        x = np.array([s.target[0] for s in plan.steps])
        np.testing.assert_allclose(np.diff(np.concatenate([[0.0], x]))[:-1], step)
        assert left[0] == right[0] == pytest.approx((num_steps - 1) * step)  # feet close
        assert step / period == pytest.approx(SPEED_PLANS[name].forward)
    else:
        y = np.array([s.target[1] for s in plan.steps])
        np.testing.assert_allclose(y[::2], -0.05 - step * np.arange(1, num_steps // 2 + 1))
        assert left[1] - right[1] == pytest.approx(0.1)
        assert step / (2 * period) == pytest.approx(SPEED_PLANS[name].sideways)
    assert all(s.target[0] == 0.0 for s in plan.steps) or name.startswith("forward")


@pytest.mark.parametrize("command,culprit", [
    (lambda: WalkCommand(forward=0.31), "forward"),  # a 0.0775 m step: over the 0.075 m reach
    (lambda: WalkCommand(forward=0.1, max_step=0.2), "max_step"),
    (lambda: WalkCommand(forward=0.1, double_support=0.9), "double_support"),
    (lambda: WalkCommand(sideways=0.11), "sideways"),  # a 0.055 m side step: over 0.05 m
    (lambda: WalkCommand(forward=-0.1), "forward"),
    (lambda: WalkCommand(forward=0.1, sideways=0.1), "one speed"),
    (lambda: WalkCommand(), "one speed"),
    (lambda: WalkCommand(forward=0.1, walking_time=0.0), "walking_time"),
    (lambda: WalkCommand(forward=0.1, swing_land=0.6), "swing_land"),
])
def test_speeds_beyond_reach_are_refused_naming_them(command, culprit):
    with pytest.raises(ValueError, match=culprit):
        speed_parameters(command(), WalkParameters())


def test_the_widest_speed_plan_passes_the_leg_ik_and_its_reach_is_the_iks():
    walk = plan_walk("side_10")  # the rule sets the side step and the steps
    assert walk.footsteps.steps[0].target[1] == pytest.approx(-0.1)
    assert len(walk.footsteps.steps) == 24
    # 0.06 m at 0.25 s with the default 28 % double support: the footsteps' widest side step
    # passes the IK, RAnkleRoll inside its limit in the planned posture; 0.07 m is refused.
    timing = GaitTiming(single_support=0.18, double_support=0.07)
    quick = plan_walk("right", WalkParameters(side_step=0.06, num_steps=2, timing=timing))
    roll = quick.q[:, quick.joint_names.index("RAnkleRoll")]
    assert 0.3 < roll.max() <= LEG_LIMITS[LEG_JOINTS.index("RAnkleRoll"), 1]
    with pytest.raises(ValueError, match="side_step=0.07"):
        plan_walk("right", WalkParameters(side_step=0.07, num_steps=2, timing=timing))


def test_a_commanded_speed_is_data_and_its_ik_refusal_names_it():
    command = WalkCommand(forward=0.12)  # 0.06 m at 0.5 s
    walk = plan_walk("speed", WalkParameters(command=command))
    assert walk.footsteps.steps[0].target[0] == pytest.approx(0.06)
    # 0.11 m steps at the default hip height: past the stretched leg, refused naming the speed.
    far = WalkParameters(command=WalkCommand(forward=0.22, max_step=0.11))
    with pytest.raises(ValueError, match=r"forward=0\.22 m/s.*beyond reach.*out of reach"):
        plan_walk("speed", far)
    with pytest.raises(ValueError, match="walk.command"):
        plan_walk("speed")


def test_the_forward_presets_land_slower_and_the_others_keep_the_walks_landing():
    default = WalkParameters()
    for name in SPEED_PLANS:
        _, params = speed_parameters(SPEED_PLANS[name], default)
        expected = 0.5 if name in ("forward_10", "forward_15") else default.swing_land
        assert params.swing_land == expected
        assert params.swing_lift == default.swing_lift
