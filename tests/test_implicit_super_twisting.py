"""The implicit super-twisting: hand-computed ticks in both regions, the inclusion it solves,
finite-time S = 0 without switching on a double integrator, gain checks. Both back-ends on the
arm: ``tests/test_implicit_laws.py``."""

import numpy as np
import pytest

from smclab.systems.controllers import SuperTwistingController, SuperTwistingGains
from smclab.systems.controllers.implicit_super_twisting import (
    ImplicitSuperTwistingController,
    ImplicitSuperTwistingGains,
)


def tick(system, x, v):
    """``(control, v_next)`` after one forced update of ``system`` from the integral ``v``,
    reference at rest at zero."""
    n = x.size // 2
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("desired_state").FixValue(context, np.zeros(2 * n))
    system.GetInputPort("desired_acceleration").FixValue(context, np.zeros(n))
    system.set_internal_state(context, v)
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context), system.internal_state(context, "v")


def test_a_tick_by_hand_outside_and_inside_the_threshold():
    # h = 0.01, m = rho (M^-1)_ii^-1 = [0.2, 1.0], m / h = [20, 100], h k2 = 0.5,
    # h (1 - nu) lam = 0.05. e = q = 9e-4 on both joints, de/dt = (0.02, -0.02):
    # S~ = de/dt (1 + 0.05) + 10 e = (0.03, -0.012).
    gains = ImplicitSuperTwistingGains(lam=10.0, k1=2.0, k2=50.0, model_damping=0.5,
                                       inertia_share=0.5)
    x = np.array([9e-4, 9e-4, 0.02, -0.02])
    v = np.array([0.3, 1.0])
    # Joint 0: p = 20 (0.03) + 0.3 = 0.9 > h k2, outside: 20 r^2 + 2 r = 0.9 - 0.5 has the root
    # r = 0.1, so S+ = r^2 = 0.01, v+ = 0.3 - 0.5 = -0.2 and w = -0.2 - 2 (0.1) = -0.4.
    # Joint 1: p = 100 (-0.012) + 1 = -0.2, inside: S+ = 0, sigma = -0.2 / 0.5 = -0.4,
    # v+ = 1 + 0.5 (0.4) = 1.2 = w = -(m / h) S~.
    for system in (ImplicitSuperTwistingController(2, gains, 0.01, joint_inertia=[0.4, 2.0]),
                   ImplicitSuperTwistingController.cpp(2, gains, 0.01,
                                                       joint_inertia=[0.4, 2.0])):
        u, v_next = tick(system, x, v)
        np.testing.assert_allclose(u, [-0.4, 1.2], rtol=1e-12)
        np.testing.assert_allclose(v_next, [-0.2, 1.2], rtol=1e-12)
    # The law's prediction S+ = S~ + (h / m) w: r^2 on joint 0, zero on joint 1.
    np.testing.assert_allclose([0.03 + 0.05 * -0.4, -0.012 + 0.01 * 1.2], [0.01, 0.0],
                               atol=1e-17)


def test_the_closed_form_solves_the_inclusion():
    # Against the definition: with w and v+ the law's, S+ = S~ + (h / m) w, and
    # sigma = (v - v+) / (h k2), sigma is in Sgn(S+) and w = -k1 |S+|^(1/2) sigma + v+.
    rng = np.random.default_rng(11)
    inside = 0
    for h, rho in ((1e-3, 1.0), (1e-2, 0.5)):
        for _ in range(400):
            m, k1, k2 = rng.uniform(0.05, 3.0), rng.uniform(0.1, 50.0), rng.uniform(0.1, 200.0)
            gains = ImplicitSuperTwistingGains(lam=5.0, k1=k1, k2=k2, inertia_share=rho)
            law = ImplicitSuperTwistingController(1, gains, h, joint_inertia=[m / rho])
            scale = 10.0 ** rng.uniform(-7, 0)
            s, v = rng.normal(0.0, scale), rng.normal(0.0, h * k2 * 3)
            w, (v_next,) = law.next_state(np.array([0.0, s]), np.zeros(2), None, np.array([v]))
            s_next = s + h * w[0] / m  # nu = 1: S~ = S
            sigma = (v - v_next[0]) / (h * k2)
            assert abs(sigma) <= 1.0 + 1e-12
            if abs(s_next) > 1e-12 * (abs(s) + h * abs(v) / m):  # beyond the round-off of S+
                assert sigma == pytest.approx(np.sign(s_next), abs=1e-12)
                assert w[0] == pytest.approx(-k1 * np.sqrt(abs(s_next)) * sigma + v_next[0],
                                             rel=1e-9, abs=1e-12)
            else:  # S+ = 0: w = v+
                inside += 1
                assert w[0] == v_next[0]
    assert 100 < inside < 700  # both regions drawn


def _double_integrator(law, internal, d, ticks):
    """Controls, ``S`` after each tick and the positions the law read, on the unit joint
    ``q+ = q + h v``, ``v+ = v + h (u + d) / m`` under ``law``'s ``next_state`` from
    ``q = 0.5`` at rest."""
    h, m, lam = law.period, 0.5, 4.0
    x, controls, sliding, positions = np.array([0.5, 0.0]), [], [], []
    for _ in range(ticks):
        u, parts = law.next_state(x, np.zeros(2), np.zeros(1), internal)
        internal = np.concatenate(parts)
        positions.append(x[0])
        x = np.array([x[0] + h * x[1], x[1] + h * (u[0] + d) / m])
        controls.append(u[0])
        sliding.append(x[1] + lam * x[0])
    return np.array(controls), np.array(sliding), np.array(positions)


@pytest.mark.parametrize("d", [0.0, 0.3])
def test_it_lands_s_in_finite_ticks_then_holds_the_equivalent_control(d):
    # nu = 0, rho = 1: the law's one-tick model is this plant's, S+ = S~ + h (u + d) / m. The
    # prediction leaves d out, so from a finite tick on S+ = h d / m exactly (zero for d = 0)
    # and u = -(m / h) S~ = m lam^2 q - d - lam h d: the equivalent control on that surface,
    # with no switching. The explicit super-twisting at the same k1 = A and k2 = eps A keeps
    # crossing S = 0.
    h, m, lam, k1, k2 = 0.01, 0.5, 4.0, 3.0, 20.0
    gains = ImplicitSuperTwistingGains(lam=lam, k1=k1, k2=k2, model_damping=0.0,
                                       inertia_share=1.0)
    law = ImplicitSuperTwistingController(1, gains, h, joint_inertia=[m])
    controls, sliding, positions = _double_integrator(law, np.zeros(1), d, 1000)
    off = np.flatnonzero(np.abs(sliding - h * d / m) > 1e-12)
    landed = int(off[-1]) + 1
    assert landed < 100  # measured: 77 (d = 0), 79 (d = 0.3)
    after = controls[landed + 1:]
    np.testing.assert_allclose(after, m * lam ** 2 * positions[landed + 1:] - d - lam * h * d,
                               rtol=0, atol=1e-12)
    assert np.count_nonzero(np.diff(np.sign(after))) == 0
    explicit = SuperTwistingController(1, SuperTwistingGains(lam=lam, a0=k1, eps=k2 / k1,
                                                             w1=0.0, model_damping=0.0), h)
    controls, sliding, _ = _double_integrator(explicit, np.array([k1, 0.0]), d, 1000)
    assert np.count_nonzero(np.diff(np.sign(sliding[-100:]))) >= 20  # measured 25 and 33
    assert np.sum(np.abs(np.diff(controls[-100:]))) > 10.0  # measured 17.4 and 17.9 N m


@pytest.mark.parametrize("make, message", [
    (lambda: ImplicitSuperTwistingGains(k1=0.0), "gain 'k1' must be > 0"),
    (lambda: ImplicitSuperTwistingGains(k2=[1.0, -1.0]), "gain 'k2' must be > 0"),
    (lambda: ImplicitSuperTwistingGains(lam=0.0), "gain 'lam' must be > 0"),
    (lambda: ImplicitSuperTwistingGains(inertia_share=1.5), "gain 'inertia_share' must be in"),
    (lambda: ImplicitSuperTwistingGains(model_damping=2.0), "gain 'model_damping' must be in"),
    (lambda: ImplicitSuperTwistingGains(k1=float("nan")), "gain 'k1' must be finite"),
    (lambda: ImplicitSuperTwistingController(2), "super_twisting_implicit needs joint_inertia"),
    (lambda: ImplicitSuperTwistingController(2, joint_inertia=[0.1, 0.0]),
     "joint_inertia must be 2"),
    (lambda: ImplicitSuperTwistingController(
        2, ImplicitSuperTwistingGains(k2=[1.0, 2.0, 3.0]), joint_inertia=[0.1, 0.2]),
     "gain 'k2' has 3 entries but the controller has 2 joints"),
])
def test_bad_gains_and_data_are_refused_by_name(make, message):
    with pytest.raises(ValueError, match=message):
        make()
