"""The NAO's ``stand`` plan, the stillness measures, and the engine's averaged rates."""

import types

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from smclab.analysis.standing import (
    STILLNESS_TARGETS,
    alternating_share,
    standing_measures,
    still_windows,
    stillness,
)
from smclab.diagrams import get_robot, run
from smclab.models.plants import make_nao_plant
from smclab.planning.nao.balance import BalanceGains, WalkFeedback, averaged_rates
from smclab.planning.nao.footsteps import plan_footsteps
from smclab.planning.nao.walk import plan_walk


def _fabricated(n=401, dt=0.01):
    """A run whose CoP is the plan plus a 2 mm sine (x) and a +-3 mm square wave at the
    Nyquist frequency (y), whose torso spins at a constant 0.03 rad/s about z, and whose
    torques alternate by +-0.5 N m on joint 1 in every cycle, joint 0 ramping smoothly."""
    time = np.arange(n) * dt
    plan = np.column_stack([0.02 + 0.01 * time, np.zeros(n)])
    k = np.arange(n)
    cop = plan + np.column_stack([0.002 * np.sin(2 * np.pi * time), 0.003 * (-1.0) ** k])
    plant_v = np.zeros((n, 6))
    plant_v[:, 2] = 0.03
    control = np.column_stack([0.5 * time, 0.25 * (-1.0) ** k])
    return types.SimpleNamespace(time=time, cop=cop, zmp_desired=plan, plant_v=plant_v,
                                 control=control)


def test_stillness_of_fabricated_signals_has_the_closed_forms():
    result = _fabricated()
    measures = stillness(result, 0.0, 4.0)
    # A whole number of sine periods: std = amplitude / sqrt(2); the square wave's std is its
    # amplitude (401 samples: mean 3 mm / 401, std = 3 mm sqrt(1 - 1/401^2)).
    assert measures.cop_std[0] == pytest.approx(0.002 / np.sqrt(2), rel=1e-2)
    assert measures.cop_std[1] == pytest.approx(0.003, rel=1e-4)
    assert measures.rate_rms == pytest.approx(0.03)
    assert measures.alternating_share == 1.0  # joint 1 flips by 0.5 N m in every cycle
    assert not measures.meets_targets()
    quiet = stillness(result, 0.0, 4.0, threshold=0.6)
    assert quiet.alternating_share == 0.0
    window = stillness(result, 1.0, 2.0)  # 101 samples
    assert window.rate_rms == pytest.approx(0.03)


def test_alternating_share_counts_flips_above_the_threshold_only():
    signal = np.array([0.0, 0.2, 0.0, 0.2, 0.25, 0.3, 0.0])
    # Inner samples 1..5: up-down at 1, down-up at 2, up-up at 3 and 4, up-down at 5 (but
    # 0.3 -> 0.0 falls by 0.3 after a rise of 0.05 only).
    assert alternating_share(signal, 0.1) == pytest.approx(2 / 5)
    assert alternating_share(np.zeros((2, 3))) == 0.0
    with pytest.raises(ValueError, match="fewer than 3"):
        stillness(_fabricated(), 1.0, 1.01)


def _walk(fell=False):
    """A fabricated 3 s walk at 10 ms: both feet down to 1.0 s, the right foot up 1.01-1.36 s,
    the left 1.51-1.86 s, both down from 1.87 s; still, the CoP on the plan."""
    result = _fabricated(301)
    up = ((result.time > 1.005) & (result.time < 1.365), (result.time > 1.505)
          & (result.time < 1.865))
    result.stance = np.column_stack([~up[1], ~up[0]]).astype(float)
    result.fell, result.fall_time = fell, 2.5 if fell else np.inf
    return result


def test_the_still_windows_are_the_plans_double_support_at_both_ends():
    windows = still_windows(_walk())
    assert windows["start"] == (0.2, pytest.approx(1.0))  # the last sample before lift-off
    assert windows["end"] == (pytest.approx(1.87 + 0.5), pytest.approx(3.0))
    # A fall ends the run: the end window is 2.37-2.5 s; one before 2.39 s leaves none.
    assert still_windows(_walk(fell=True))["end"][1] == 2.5
    early = _walk(fell=True)
    early.fall_time = 2.385
    assert "end" not in still_windows(early)
    stand = _walk()
    stand.stance = np.ones_like(stand.stance)
    assert still_windows(stand) == {"stand": (0.2, pytest.approx(3.0))}
    measures = standing_measures(_walk())
    # The fabricated CoP's y flips 3 mm every sample and joint 1's torque 0.5 N m.
    assert measures["start"]["cop_std"][1] == pytest.approx(0.003, rel=1e-2)
    assert measures["end"]["rate_rms"] == pytest.approx(0.03)
    assert measures["end"]["alternating_share"] == 1.0 and not measures["end"]["meets"]
    assert set(measures["start"]) == {"t0", "t1", "cop_std", "rate_rms", "alternating_share",
                                      "meets"}
    bare = _fabricated()
    bare.stance = None
    with pytest.raises(ValueError, match="stance schedule"):
        still_windows(bare)


def test_the_stand_plan_keeps_both_feet_down_and_the_zmp_between_them():
    footsteps = plan_footsteps("stand", duration=3.0)
    assert footsteps.steps == () and footsteps.duration == pytest.approx(3.0)
    walk = plan_walk("stand", duration=3.0)
    assert walk.times[-1] == pytest.approx(3.0)
    assert np.all(walk.swing == 0)
    np.testing.assert_allclose(np.ptp(walk.zmp_reference, axis=0), 0.0, atol=1e-12)
    # Nearly still: the preview settles the CoM on the multibody correction by a few mrad.
    np.testing.assert_allclose(np.ptp(walk.q, axis=0), 0.0, atol=3e-3)
    assert "stand" in get_robot("nao").scenarios
    with pytest.raises(ValueError, match="duration"):
        plan_footsteps("stand", duration=0.1)


def test_averaged_rates_keep_the_positions_and_average_the_velocities():
    plant = make_nao_plant(None, 1e-3)
    builder = DiagramBuilder()
    inputs, output = averaged_rates(builder, plant, 0.01)
    for k, port in enumerate(inputs):
        builder.ExportInput(port, f"state_{k}")
    builder.ExportOutput(output, "read")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    nq, nv = plant.num_positions(), plant.num_velocities()
    rng = np.random.default_rng(0)
    earlier, now = rng.normal(size=nq + nv), rng.normal(size=nq + nv)
    hold = diagram.GetSubsystemByName("previous_state")
    hold.GetMyMutableContextFromRoot(context).SetDiscreteState(earlier)  # the held sample
    for k in range(2):
        diagram.get_input_port(k).FixValue(context, now)
    read = diagram.get_output_port().Eval(context)
    np.testing.assert_array_equal(read[:nq], now[:nq])
    np.testing.assert_allclose(read[nq:], (now[nq:] + earlier[nq:]) / 2, rtol=1e-12)


def test_the_pd_nao_stands_still():
    result = run("nao", "pd", scenario="stand", duration=2.0, progress=False)
    assert not result.fell
    measures = stillness(result, 0.2, 2.0)
    assert max(measures.cop_std) <= STILLNESS_TARGETS["cop_std"]
    assert measures.rate_rms <= STILLNESS_TARGETS["rate_rms"]
    assert measures.alternating_share <= STILLNESS_TARGETS["alternating_share"]


def test_the_pd_nao_stands_still_through_the_still_starts_weight_shift():
    from smclab.planning.nao.standing_start import still_start

    walk = still_start(get_robot("nao").options.walk)
    result = run("nao", "pd", scenario="straight", duration=walk.timing.initial + 0.05,
                 options={"walk": walk}, progress=False)
    start = standing_measures(result)["start"]
    assert start["t1"] == pytest.approx(walk.timing.initial)
    assert max(start["cop_std"]) <= STILLNESS_TARGETS["cop_std"]
    assert start["rate_rms"] <= STILLNESS_TARGETS["rate_rms"]
    assert start["alternating_share"] <= STILLNESS_TARGETS["alternating_share"]


def test_the_stance_legs_share_the_gyro_terms_and_not_the_tilt_terms():
    plant = make_nao_plant(None, 1e-3)
    walk = plan_walk("straight")
    feedback = WalkFeedback(walk, BalanceGains(k_ankle=1.0, d_ankle=0.05), plant)
    names = list(walk.joint_names)
    left, right = names.index("LAnkleRoll"), names.index("RAnkleRoll")
    x = np.zeros(plant.num_positions() + plant.num_velocities())
    x[0] = 1.0
    x[plant.num_positions()] = 0.2  # the torso rolls at 0.2 rad/s, level
    both = feedback.correction(0.3, x)  # standing start: both legs' weights 1
    np.testing.assert_allclose(both[[left, right]], 0.05 * 0.2 / 2, rtol=1e-12)
    single = feedback.correction(1.18, x)  # the right foot swings: left stance only
    np.testing.assert_allclose(single[[left, right]], [0.05 * 0.2, 0.0], atol=1e-12)
    tilt = np.radians(1.0)  # a roll of 1 degree, still: each stance leg gets the whole term
    x[:4] = [np.cos(tilt / 2), np.sin(tilt / 2), 0.0, 0.0]
    x[plant.num_positions()] = 0.0
    np.testing.assert_allclose(feedback.correction(0.3, x)[[left, right]], tilt, rtol=1e-9)
