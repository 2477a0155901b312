"""Footstep plans, feet trajectories and the ZMP reference of the NAO walk."""

import numpy as np
import pytest

from smclab.planning.nao.footsteps import GaitTiming, plan_footsteps, plan_right, plan_straight
from smclab.planning.nao.swing import feet_trajectories
from smclab.planning.nao.zmp_reference import zmp_reference


def test_straight_alternates_feet_and_advances():
    plan = plan_straight(num_steps=6, step_length=0.03)
    assert [s.foot for s in plan.steps] == ["right", "left"] * 3
    x = [s.target[0] for s in plan.steps]
    np.testing.assert_allclose(x, [0.03, 0.06, 0.09, 0.12, 0.15, 0.15])  # last step closes
    assert all(abs(s.target[1]) == pytest.approx(0.05) for s in plan.steps)
    left, right = plan.feet_at_end()
    assert left[0] == right[0] == pytest.approx(0.15)


def test_right_side_steps_then_closes():
    plan = plan_right(num_steps=4, side_step=0.04)
    assert [s.foot for s in plan.steps] == ["right", "left"] * 2
    left, right = plan.feet_at_end()
    assert right[1] == pytest.approx(-0.05 - 0.08)
    assert left[1] - right[1] == pytest.approx(0.1)
    assert all(s.target[0] == 0.0 for s in plan.steps)


def test_timing_gives_28_steps_of_half_a_second_in_14_s():
    timing = GaitTiming()
    assert timing.period == pytest.approx(0.5)
    plan = plan_straight(num_steps=24)
    assert plan.duration <= 14.0
    lifts = np.array([s.lift_time for s in plan.steps])
    np.testing.assert_allclose(np.diff(lifts), 0.5)


@pytest.mark.parametrize("call,culprit", [
    (lambda: plan_straight(step_length=0.5), "step_length"),
    (lambda: plan_right(side_step=-0.1), "side_step"),
    (lambda: plan_straight(num_steps=0), "num_steps"),
    (lambda: plan_footsteps("backwards"), "backwards"),
    (lambda: GaitTiming(single_support=0.0), "single_support"),
])
def test_bad_plans_raise_naming_the_parameter(call, culprit):
    with pytest.raises(ValueError, match=culprit):
        call()


def test_swing_foot_rises_and_lands_on_target_and_stance_foot_stays():
    plan = plan_straight(num_steps=2, step_length=0.04)
    step = plan.steps[0]
    times = np.linspace(step.lift_time - 0.1, step.land_time + 0.1, 201)
    feet = feet_trajectories(plan, times, clearance=0.02)
    right, left = feet["right"], feet["left"]
    assert right[:, 2].max() == pytest.approx(0.02, abs=1e-4)
    np.testing.assert_allclose(right[-1], [0.04, -0.05, 0.0])
    np.testing.assert_allclose(left, np.tile([0.0, 0.05, 0.0], (times.size, 1)))
    assert set(np.unique(feet["swing"])) == {0, 2}


def test_zmp_reference_sits_on_the_stance_foot_in_single_support():
    plan = plan_straight(num_steps=4, step_length=0.03)
    step = plan.steps[1]  # left swings, right (at x = 0.03) supports
    mid = 0.5 * (step.lift_time + step.land_time)
    zmp = zmp_reference(plan, np.array([0.0, mid]), forward=0.02, inward=0.01)
    np.testing.assert_allclose(zmp[0], [0.02, 0.0])  # starts between the feet
    np.testing.assert_allclose(zmp[1], [0.03 + 0.02, -0.05 + 0.01])


def test_default_side_step_is_the_walks_and_within_the_ankle_roll_limit():
    from smclab.planning.nao.walk import WalkParameters, plan_walk

    steps = plan_right(num_steps=2).steps
    assert steps[0].target[1] - steps[0].start[1] == pytest.approx(-WalkParameters().side_step)
    assert WalkParameters().side_step == pytest.approx(0.027)
    # 24 steps: 12 of the right foot, 0.324 m to the right (at least issue 5's 0.3 m).
    assert plan_right().feet_at_end()[1][1] == pytest.approx(-0.05 - 12 * 0.027)
    with pytest.raises(ValueError, match="RAnkleRoll"):  # 36 mm: past its 0.398 rad limit
        plan_walk("right", WalkParameters(side_step=0.036, num_steps=2))


def test_landing_fraction_slows_only_the_descent():
    from smclab.planning.nao.swing import lift_profile
    from smclab.planning.nao.walk import WalkParameters

    tau = np.linspace(0.0, 1.0, 1001)
    same, slow = lift_profile(tau, 0.35), lift_profile(tau, 0.35, land=0.5)
    np.testing.assert_array_equal(lift_profile(tau, 0.35, land=0.35), same)
    rising = tau <= 0.5
    np.testing.assert_array_equal(slow[rising], same[rising])  # the same rise and top
    assert slow[0] == slow[-1] == 0.0 and slow[500] == 1.0
    # Coming down over half the swing: lower sooner, and a gentler last approach.
    assert np.all(slow[tau > 0.5] <= same[tau > 0.5] + 1e-15)
    speed = np.abs(np.gradient(slow, tau)), np.abs(np.gradient(same, tau))
    assert speed[0][tau > 0.5].max() < 0.75 * speed[1][tau > 0.5].max()
    with pytest.raises(ValueError, match="land"):
        lift_profile(tau, 0.35, land=0.6)
    with pytest.raises(ValueError, match="swing_land"):
        WalkParameters(swing_land=0.0)
