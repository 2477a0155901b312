"""The NAO TDE-vs-PD comparison's own measures: kick recovery, torque steps, the figures."""

import numpy as np
import pytest

from smclab.analysis.plots import side_by_side
from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.result import RunResult
from smclab.experiments import nao_tde_limits as tde_limits
from smclab.experiments.nao_tde import FIGURE_JOINTS, STIFF, kick_recovery, variant_gains
from smclab.experiments.nao_tde_limits import abar_ratios, equivalent_pd, torque_steps

NAMES = ("LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
         "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")


def synthetic(error_norm, dt=0.01, fell=False):
    """A run whose joint error has the norm ``error_norm(t)`` (on the first joint)."""
    t = np.arange(0.0, 14.0, dt)
    q = np.zeros((t.size, len(NAMES)))
    q[:, 0] = error_norm(t)
    zeros = np.zeros_like(q)
    return RunResult(time=t, q=q, v=zeros, q_desired=zeros, v_desired=zeros,
                     control=np.outer(t, np.arange(len(NAMES))), disturbance=zeros,
                     joint_names=NAMES, fell=fell, fall_time=t[-1] if fell else float("nan"))


def test_kick_recovery_times_the_return_to_the_pre_kick_band():
    # 0.01 rad of walking error; kick 1 raises it for 0.8 s, kick 2 not at all.
    def error(t):
        base = 0.01 * np.abs(np.sin(3 * t))
        return base + np.where((t >= 4.0) & (t < 4.8), 0.2, 0.0)
    recovery = kick_recovery(synthetic(error), (4.0, 10.0))
    assert recovery[0] == pytest.approx(0.8, abs=0.011)
    assert recovery[1] == 0.0


def test_kick_recovery_is_none_when_the_error_never_settles():
    recovery = kick_recovery(synthetic(lambda t: np.where(t >= 4.0, 1.0 + t, 0.01)), (4.0,))
    assert recovery == [None]
    # The run ends (14 s) before a kick at 13.8 s has its second to show.
    assert kick_recovery(synthetic(lambda t: 0.01 + 0 * t), (13.8,)) == [None]


def test_torque_steps_per_joint():
    median, p95 = torque_steps(synthetic(lambda t: 0 * t))
    np.testing.assert_allclose(median, 0.01 * np.arange(len(NAMES)), rtol=1e-9)
    np.testing.assert_allclose(p95, median, rtol=1e-9)


def test_side_by_side_has_a_panel_per_joint_and_run():
    runs = {"PD": synthetic(lambda t: 0 * t), "TDE": synthetic(lambda t: 0.1 * t, fell=True)}
    for kind in ("tracking", "error"):
        fig = side_by_side(runs, FIGURE_JOINTS, kind, "title")
        axes = np.array(fig.axes).reshape(len(FIGURE_JOINTS), 2)
        assert axes[0, 1].get_title().startswith("TDE (fell at")
        assert axes[2, 0].get_ylabel().startswith(FIGURE_JOINTS[2])
    with pytest.raises(ValueError, match="kind"):
        side_by_side(runs, FIGURE_JOINTS, "control", "title")


def test_stiffness_variant_telescopes_into_the_stock_servos_stiffness(monkeypatch):
    # The non-paper variant's beta and K2 are its rules, at whatever period it runs: a PD of
    # the stock servo's Kp, and eq. 12's K2 Abar at the stock walk's torque step per tick.
    steps = 0.1 * np.arange(1, len(NAMES) + 1)  # N m per 10 ms (95th percentile)
    monkeypatch.setattr(tde_limits, "stock_torque_steps", lambda: (0.5 * steps, steps))
    for period in (0.002, 0.01):
        law, gains = variant_gains(STIFF, period)
        abar = gains["abar_model"] * abar_ratios(period)[0]
        kp, kd = equivalent_pd(abar, period, gains["beta"])
        np.testing.assert_allclose(kp, get_robot("nao").servo.kp_vector(NAMES))
        np.testing.assert_allclose(kd, abar / period)
        np.testing.assert_allclose(gains["k2"] * abar, steps * period / 0.01)
    assert law == "tde" and gains["current_acceleration"] == 1.0


@pytest.mark.parametrize("pair", ["abar_model", "abar_model=x", "=0.5"])
def test_walk_table_refuses_a_malformed_gain(pair, capsys):
    from smclab.experiments.nao_walk import main
    with pytest.raises(SystemExit) as stop:
        main(["--controller", "tde", "--gain", pair])
    assert stop.value.code == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].endswith(
        f"--gain {pair!r} is not NAME=VALUE with a number")


@pytest.mark.parametrize("argv, culprit", [(["--gain", "unknown=1"], "unknown gain(s) unknown"),
                                           (["--scenarios", "sideways"], "sideways")])
def test_walk_table_names_a_bad_gain_or_scenario_with_exit_2(argv, culprit, capsys):
    from smclab.experiments.nao_walk import main
    with pytest.raises(SystemExit) as stop:
        main([*argv, "--seeds", "0", "--duration", "0.1"])
    assert stop.value.code == 2
    assert culprit in capsys.readouterr().err.strip().splitlines()[-1]


def _held_speed(inertia, kp, kd, torque, period, holds=3000, steps=40):
    """The mean speed over the last 10 holds of a free joint behind the transformer with the
    law's torque at ``torque``, integrated step by step (RK4) from rest."""
    q = v = 0.0
    dt = period / steps

    def accel(x, xdot, q_k, v_k):
        return (torque + kd * v_k - kp * (x - q_k) - kd * xdot) / inertia

    for k in range(holds):
        if k == holds - 10:
            start = q
        q_k, v_k = q, v
        for _ in range(steps):
            k1 = (v, accel(q, v, q_k, v_k))
            k2 = (v + dt / 2 * k1[1], accel(q + dt / 2 * k1[0], v + dt / 2 * k1[1], q_k, v_k))
            k3 = (v + dt / 2 * k2[1], accel(q + dt / 2 * k2[0], v + dt / 2 * k2[1], q_k, v_k))
            k4 = (v + dt * k3[1], accel(q + dt * k3[0], v + dt * k3[1], q_k, v_k))
            q += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            v += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return (q - start) / (10 * period)


@pytest.mark.parametrize("inertia, kp, period", [(0.01, 300.0, 0.01), (0.05, 300.0, 0.01),
                                                 (0.03, 100.0, 0.01), (0.03, 300.0, 0.002)])
def test_the_clamped_speed_is_the_transformed_joints_steady_speed(inertia, kp, period):
    expected = _held_speed(inertia, kp, 1.5, 3.02, period)
    speed = tde_limits.clamped_speed([inertia], kp, 1.5, 3.02, period)
    np.testing.assert_allclose(speed, expected, rtol=1e-6)


def test_a_massless_joint_moves_by_the_servos_first_order_lag():
    # J -> 0: Kd x' = torque + Kd v_k - Kp x, each hold closing the gap by 1 - exp(-T Kp / Kd).
    kp, kd, torque, period = 300.0, 1.5, 3.02, 0.01
    decay = np.exp(-period * kp / kd)
    v_k = torque / kd * decay / (1.0 - decay)
    expected = (torque + kd * v_k) / kp * (1.0 - decay) / period
    speed = tde_limits.clamped_speed([1e-7], kp, kd, torque, period)
    np.testing.assert_allclose(speed, expected, rtol=1e-4)


def test_the_clamped_nao_knees_cannot_keep_up_with_the_plan_at_10_ms_and_can_at_2_ms():
    loop = build_closed_loop(make_scenario("nao", "tde", duration=14.0, scenario="straight"))
    walk = loop.plan.source
    planned = np.abs(np.gradient(walk.q, walk.times, axis=0)).max(axis=0)
    swing = [loop.joint_names.index(name) for name in
             ("LHipPitch", "LKneePitch", "RHipPitch", "RKneePitch")]
    assert np.all(planned[swing] > 2.5 * tde_limits.nao_clamped_speeds(0.01)[swing])
    assert np.all(planned[swing] < tde_limits.nao_clamped_speeds(0.002)[swing])
