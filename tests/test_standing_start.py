"""The walk's standing start: the torso lowers as the legs tilt, so the legs keep their length."""

import dataclasses

import numpy as np
import pytest

from smclab.planning.nao.footsteps import GaitTiming, plan_footsteps
from smclab.planning.nao.ik import FOOT_HEIGHT, HIP_OFFSET, LEG_JOINTS, LEG_LIMITS
from smclab.planning.nao.standing_start import STILL_REST, STILL_SHIFT, start_heights, still_start
from smclab.planning.nao.walk import WalkParameters, plan_walk
from smclab.planning.nao.zmp_reference import zmp_reference


def _leg_lengths(walk):
    """Hip-to-ankle distance (K, 2) of the left and the right leg along the plan."""
    ankle = np.array([0.0, 0.0, FOOT_HEIGHT])
    return np.column_stack([
        np.linalg.norm(walk.torso + HIP_OFFSET[side] - (sole + ankle), axis=1)
        for side, sole in (("left", walk.left_sole), ("right", walk.right_sole))])


def test_start_heights_keep_two_tilted_legs_at_their_length():
    # Feet 0.1 m apart, the torso sliding 40 mm sideways at 0.3 m: both legs tilt alike.
    k = 5
    torso = np.column_stack([np.zeros(k), np.linspace(0.0, 0.04, k), np.full(k, 0.3)])
    left = np.tile([0.0, 0.05, 0.0], (k, 1))
    right = np.tile([0.0, -0.05, 0.0], (k, 1))
    heights = start_heights(torso, left, right, k - 1)
    hip = 0.3 + HIP_OFFSET["left"][2] - FOOT_HEIGHT  # the hips' height above the ankles
    length = np.hypot(0.04, hip)
    np.testing.assert_allclose(heights - 0.3, np.sqrt(length**2 - torso[:, 1] ** 2) - hip,
                               rtol=1e-12, atol=1e-15)
    assert heights[-1] == 0.3 and heights[0] > 0.3
    # No lift-off: the heights as given.
    np.testing.assert_array_equal(start_heights(torso, left, right, -1), torso[:, 2])


def test_the_plans_legs_keep_their_length_and_pitch_joints_until_the_first_lift_off():
    walk = plan_walk("straight", WalkParameters(keep_leg_length=True))
    lift = int(np.flatnonzero(walk.swing > 0)[0]) - 1
    lengths = _leg_lengths(walk)[:lift + 1]
    # The two legs' mean length holds; each leg alone within 0.1 mm (the x offsets differ).
    np.testing.assert_allclose(lengths.mean(axis=1), lengths[-1].mean(), atol=1e-9)
    np.testing.assert_allclose(lengths - lengths[-1], 0.0, atol=1e-4)
    speed = np.gradient(walk.q, walk.times, axis=0)[:lift]
    names = list(walk.joint_names)
    knees = [names.index("LKneePitch"), names.index("RKneePitch")]
    rolls = [names.index("LHipRoll"), names.index("RHipRoll")]
    assert np.abs(speed[:, knees]).max() < 0.05 < np.abs(speed[:, rolls]).max()
    # From the first lift-off on, the torso is at the walk's height, as without it.
    flat = plan_walk("straight")
    np.testing.assert_allclose(walk.torso[lift:, 2], flat.torso[lift:, 2], atol=1e-12)
    assert np.ptp(flat.torso[:, 2]) == 0.0
    knee_flat = np.gradient(flat.q, flat.times, axis=0)[:lift, knees]
    assert np.abs(knee_flat).max() > 0.3  # the legs lengthen at the constant height


def test_the_first_weight_shift_spans_shift_seconds_before_the_lift_off():
    timing = GaitTiming(initial=1.2, shift=0.8)
    plan = plan_footsteps("straight", num_steps=2, timing=timing)
    times = np.arange(0.0, plan.duration, 0.01)
    ref = zmp_reference(plan, times)
    moving = times[np.abs(np.gradient(ref[:, 1], times)) > 1e-9]
    assert moving[0] == pytest.approx(1.2 - 0.8, abs=0.011)
    assert ref[0, 1] == ref[39, 1]  # standing still before the shift
    with pytest.raises(ValueError, match="shift"):
        GaitTiming(initial=0.5, shift=0.6)
    assert GaitTiming().first_shift == GaitTiming().initial / 2  # no shift given: half
    same = zmp_reference(plan_footsteps("straight", num_steps=2,
                                        timing=GaitTiming(initial=1.2, shift=0.6)), times)
    half = zmp_reference(plan_footsteps("straight", num_steps=2,
                                        timing=GaitTiming(initial=1.2)), times)
    np.testing.assert_array_equal(same, half)


def test_the_still_start_slows_the_rolls_and_its_side_step_stays_inside_the_ankle_limit():
    still = still_start(WalkParameters())
    assert still.keep_leg_length and still.timing.shift == STILL_SHIFT
    assert still.timing.initial == pytest.approx(STILL_REST + STILL_SHIFT)
    assert dataclasses.replace(still, keep_leg_length=False,
                               timing=WalkParameters().timing) == WalkParameters()

    def start_speeds(walk):
        lift = int(np.flatnonzero(walk.swing > 0)[0]) - 1
        return np.abs(np.gradient(walk.q, walk.times, axis=0)[:lift]), lift

    walk, fast = plan_walk("right", still), plan_walk("right")
    joints = list(walk.joint_names)
    rolls = [joints.index(j) for j in ("LHipRoll", "RHipRoll", "LAnkleRoll", "RAnkleRoll")]
    slow_speed, lift = start_speeds(walk)
    fast_speed, _ = start_speeds(fast)
    assert walk.times[lift] == pytest.approx(STILL_REST + STILL_SHIFT)
    # The rolls carry the same sideways shift over 1.7 s instead of 0.5 s (the CoM's preview
    # starts it earlier in both): their peak speed falls by more than half.
    assert slow_speed[:, rolls].max() < 0.5 * fast_speed[:, rolls].max()
    # The first side step's RAnkleRoll, the tightest joint, inside its limit in the plan.
    ankle = LEG_LIMITS[LEG_JOINTS.index("RAnkleRoll"), 1]
    assert 0.35 < walk.q[:, joints.index("RAnkleRoll")].max() <= ankle


def test_the_start_figure_draws_every_variant_from_its_runs(tmp_path):
    import types

    from smclab.experiments.nao_stand import START_VARIANTS, STILL_START, start_figure

    def fabricated(dt, amplitude):
        time = np.arange(0.0, 1.05, dt)
        q = np.zeros((time.size, 2))
        q[:, 0], q[:, 1] = 0.1 * time, -0.2 * time**2
        plant_v = np.zeros((time.size, 6))
        plant_v[:, 0] = amplitude * np.sin(2 * np.pi * 100 * time + 0.3)
        return types.SimpleNamespace(time=time, q=q, plant_v=plant_v,
                                     joint_names=("LKneePitch", "LHipRoll"))

    runs = {label: (fabricated(0.01, a), fabricated(0.001, a))
            for label, a in zip([*START_VARIANTS, STILL_START], (0.04, 0.03, 0.01))}
    path = start_figure(runs, tmp_path / "start.png")
    assert path.stat().st_size > 10_000
    assert list(START_VARIANTS.values()) == [False, True]
