"""Kajita's foot-force-difference control in its damping form: the update by hand, the wiring,
the refusals, and the double-support ZMP on a short walk."""

import types

import numpy as np
import pytest

from smclab.analysis.walk_quality import walk_quality
from smclab.diagrams import build_closed_loop, get_robot, run
from smclab.diagrams.robots.nao_sensor_options import Fsr
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.planning.nao.balance import BalancedReference, BalanceGains
from smclab.planning.nao.force_difference import (
    MAX_LENGTH_DIFFERENCE,
    ForceDifference,
    wanted_share,
)
from smclab.planning.nao.schedule import smoothed_stance
from smclab.planning.nao.torso_jacobian import torso_jacobian
from smclab.planning.nao.walk import plan_walk


@pytest.fixture(scope="module")
def walk():
    return plan_walk("straight")


def test_the_wanted_share_is_where_the_plans_zmp_lies_between_the_soles():
    plan = types.SimpleNamespace(left_sole=np.array([[0.0, 0.05, 0.0]] * 3),
                                 right_sole=np.array([[0.0, -0.05, 0.0]] * 3),
                                 zmp_reference=np.array([[0.01, 0.02], [0.0, 0.09],
                                                         [0.0, -0.2]]))
    # (0.07 * 0.1) / 0.1^2 = 0.7; beyond the left sole 1, beyond the right one 0.
    assert wanted_share(plan) == pytest.approx([0.7, 1.0, 0.0], abs=1e-12)


def _update(system, t, delta, fsr):
    context = system.CreateDefaultContext()
    context.SetTime(t)
    context.SetDiscreteState(np.array([delta]))
    system.GetInputPort("fsr").FixValue(context, fsr)
    correction = system.GetOutputPort("correction").Eval(context)
    return system.EvalUniquePeriodicDiscreteUpdate(context).get_vector().value()[0], correction


def test_the_update_integrates_the_load_shares_error_and_leaks(walk):
    rate, decay, period = 0.05, 5.0, 0.01
    system = ForceDifference(walk, rate, decay, period)
    both = np.minimum(*smoothed_stance(walk.times, walk.swing).T)
    k = int(np.flatnonzero(both == 1.0)[40])  # a sample of full double support after the start
    t, delta = float(walk.times[k]), 0.004
    fsr = np.array([5.0, 5.0, 5.0, 5.0, 10.0, 10.0, 5.0, 5.0])  # the left foot carries 0.4
    wanted = wanted_share(walk)[k]
    expected = delta + period * (rate * (wanted - 0.4) - decay * delta)
    after, correction = _update(system, t, delta, fsr)
    assert after == pytest.approx(expected, abs=1e-15)
    height = torso_jacobian(walk, axes=(2,))[k, :, 0]
    legs = np.array([1.0 if name.startswith("L") else -1.0 for name in walk.joint_names])
    n = len(walk.joint_names)
    assert correction[:n] == pytest.approx(0.5 * delta * legs * height, abs=1e-12)
    assert not np.any(correction[n:])
    # Unloaded feet: only the leak; a huge error: clipped.
    assert _update(system, t, delta, np.zeros(8))[0] == pytest.approx(
        delta * (1 - period * decay), abs=1e-15)
    fast = ForceDifference(walk, 1e3, 0.0, period)
    assert wanted > 0
    assert _update(fast, t, 0.0, np.r_[np.zeros(4), np.full(4, 10.0)])[0] == pytest.approx(
        MAX_LENGTH_DIFFERENCE)


def test_single_support_only_leaks(walk):
    system = ForceDifference(walk, 0.05, 5.0, 0.01)
    k = int(np.flatnonzero(walk.swing == 1)[10])
    after, _ = _update(system, float(walk.times[k]), 0.004, np.r_[np.zeros(4), np.full(4, 12.0)])
    assert after == pytest.approx(0.004 * (1 - 0.05), abs=1e-15)


def test_bad_settings_are_refused_by_name(walk):
    with pytest.raises(ValueError, match="k_force_rate"):
        BalanceGains(k_force_rate=-0.1)
    with pytest.raises(ValueError, match="force_decay"):
        BalanceGains(force_decay=float("inf"))
    with pytest.raises(ValueError, match="rate"):
        ForceDifference(walk, 0.0, 1.0, 0.01)
    with pytest.raises(ValueError, match="decay"):
        ForceDifference(walk, 0.1, -1.0, 0.01)
    plant = get_robot("nao").kinematics_plant()
    with pytest.raises(ValueError, match="k_force_rate.*feedback_period"):
        BalancedReference(walk, BalanceGains(k_force_rate=0.1), plant, period=None)
    assert BalanceGains(k_force_rate=0.1).reads_fsr


def test_the_control_moves_the_double_support_zmp_onto_the_plan():
    """A short straight walk on carpet seed 0: the double-support ZMP error shrinks."""
    nao = get_robot("nao")
    base = nao.options_class(fsr=Fsr())
    force = base.__class__(**{**base.__dict__, "balance": BalanceGains(
        **{**base.balance.__dict__, "k_force_rate": 0.2, "force_decay": 1.0})})
    measures = [walk_quality(run("nao", "pd", scenario="straight", seed=0, duration=3.0,
                                 options=options), 1.0) for options in (base, force)]
    assert not any(m["fell"] for m in measures)
    assert measures[1]["zmp_rms_double"] < 0.95 * measures[0]["zmp_rms_double"]


@pytest.mark.parametrize("text, match", [
    ("{balance: {k_force_rate: -0.2}}", "k_force_rate must be finite and >= 0"),
    ("{balance: {k_force_rate: 0.2}}", "k_force_rate read the soles' FSRs: set fsr"),
    ("{fsr: {}, balance: {k_force_rate: 0.2}, feedback_period: null}",
     "k_force_rate runs on the engine's cycle: set feedback_period")])
def test_a_scenario_with_bad_force_settings_is_refused_by_name(text, match):
    with pytest.raises(ValueError, match=match):
        build_closed_loop(scenario_from_text(f"robot: nao\nlaw: pd\noptions: {text}"))
