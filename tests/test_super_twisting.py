"""Adaptive super-twisting (exo paper eqs. 3-4): the gain A, the integral v, the output."""

import numpy as np
import pytest
from test_controllers_arm import fixed_context, update

from smclab.diagrams import run
from smclab.experiments.cli import main
from smclab.systems.controllers.super_twisting import SuperTwistingController, SuperTwistingGains

T = 0.01
GAINS = SuperTwistingGains(lam=2.0, a0=5.0, eps=1.5, w1=8.0, gamma1=8.0, mu=0.1, a_m=1.0,
                           eta=3.0)
RATE = 8.0 * np.sqrt(8.0 / 2.0)  # W1 sqrt(gamma1 / 2) = 16


def law(a, v, s_values, gains=GAINS):
    """A law with ``A = a``, ``v = v`` whose inputs make ``S = s`` (``e = 0``, ``de = s``)."""
    s_values = np.atleast_1d(np.asarray(s_values, float))
    n = s_values.size
    system = SuperTwistingController(n, gains, period=T)
    context = fixed_context(system, np.concatenate([np.zeros(n), s_values]), np.zeros(2 * n))
    system.set_internal_state(context, np.full(n, a), "A")
    system.set_internal_state(context, np.full(n, v), "v")
    return system, context


def test_output_by_hand():
    # e = q - q_d = (0.1, -0.2), de = v - v_d = (-0.3, 1.0): S = de + 2 e = (-0.1, 0.6).
    system = SuperTwistingController(2, GAINS, period=T)
    x = np.array([0.1, -0.2, -0.3, 1.0])
    context = fixed_context(system, x, np.zeros(4))
    system.set_internal_state(context, [4.0, 9.0], "A")
    system.set_internal_state(context, [0.5, -2.0], "v")
    u = update(system, context)
    np.testing.assert_allclose(u, [4.0 * np.sqrt(0.1) + 0.5, -9.0 * np.sqrt(0.6) - 2.0],
                               rtol=1e-12)


def test_a_grows_while_s_exceeds_mu_and_shrinks_inside():
    for s, sign in ((0.5, 1.0), (-0.5, 1.0), (0.05, -1.0), (-0.05, -1.0)):
        system, context = law(5.0, 0.0, s)
        update(system, context)
        np.testing.assert_allclose(system.internal_state(context, "A"), [5.0 + sign * T * RATE],
                                   rtol=1e-12)


@pytest.mark.parametrize("a", [1.0, 0.4])
def test_a_moves_at_eta_at_or_below_the_floor(a):
    for s in (0.5, 0.05):  # whatever |S| is
        system, context = law(a, 0.0, s)
        update(system, context)
        np.testing.assert_allclose(system.internal_state(context, "A"), [a + T * 3.0],
                                   rtol=1e-12)


def test_a_settles_at_the_floor_when_s_stays_inside_mu():
    system, context = law(1.5, 0.0, 0.01)
    for _ in range(200):
        update(system, context)
    # Down at 16/s to the floor, then one eta step up, one rate step down: within a step of it.
    a = system.internal_state(context, "A")[0]
    assert 1.0 - T * RATE <= a <= 1.0 + T * 3.0 + 1e-12


def test_v_integrates_minus_half_beta_sgn_s():
    gains = GAINS.replace(w1=0.0)  # A held at 5: beta / 2 = eps A = 7.5 per second
    system, context = law(5.0, 0.2, [0.3, -0.3, 0.0], gains)
    for _ in range(10):
        update(system, context)
    np.testing.assert_allclose(system.internal_state(context, "v"),
                               [0.2 - 10 * T * 7.5, 0.2 + 10 * T * 7.5, 0.2], rtol=1e-12)
    # The held control uses the values before the last step: w = -A sqrt|S| sgn S + v_9.
    u = system.GetOutputPort("control").Eval(context)
    np.testing.assert_allclose(u, [-5.0 * np.sqrt(0.3) + 0.2 - 9 * T * 7.5,
                                   5.0 * np.sqrt(0.3) + 0.2 + 9 * T * 7.5, 0.2], rtol=1e-12)


@pytest.mark.parametrize("field,value", [("mu", -0.1), ("a_m", 0.0), ("a_m", -1.0),
                                         ("eps", np.nan), ("a0", np.inf)])
def test_bad_gains_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SuperTwistingGains(**{field: value})


def test_cli_bad_a_m_exits_2_with_one_line(capsys):
    assert main(["run", "arm", "--controller", "astsmc", "--gain", "a_m=0", "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "a_m" in lines[0]


def test_backends_agree_on_a_sequence_of_inputs():
    gains = GAINS.replace(a0=np.array([5.0, 1.0]))  # one joint starts at the floor
    python = SuperTwistingController(2, gains, period=T)
    cpp = SuperTwistingController.cpp(2, gains, T)
    contexts = [s.CreateDefaultContext() for s in (python, cpp)]
    rng = np.random.default_rng(4)
    for _ in range(50):
        x, x_desired = rng.normal(0, 0.2, 4), rng.normal(0, 0.2, 4)
        outputs = []
        for system, context in zip((python, cpp), contexts):
            system.GetInputPort("state").FixValue(context, x)
            system.GetInputPort("desired_state").FixValue(context, x_desired)
            system.GetInputPort("desired_acceleration").FixValue(context, np.zeros(2))
            outputs.append(update(system, context))
        np.testing.assert_allclose(outputs[0], outputs[1], rtol=1e-12, atol=1e-12)
    for name in ("A", "v"):
        np.testing.assert_allclose(python.internal_state(contexts[0], name),
                                   cpp.internal_state(contexts[1], name), rtol=1e-12)


@pytest.mark.parametrize("robot", ["arm", "exo", "nao"])
def test_runs_on_every_robot(robot):
    result = run(robot, "astsmc", duration=0.3, progress=False)
    assert not result.fell
    assert np.all(np.isfinite(result.control))
