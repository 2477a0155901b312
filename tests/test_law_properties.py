"""Hypothesis properties of every registered control law, stepped through Drake by hand.

For each law of the registry (so a law registered later is covered too), on both back-ends
where it has two: finite control and state for finite inputs; the update against the law's own
formula (the paper's equations below, else the law's ``next_state``); odd symmetry and a bound
on the control where the law has them (the tables below, or a law class's ``odd`` and
``output_bound(gains)`` attributes).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from smclab.diagrams import get_robot
from smclab.systems.controllers.registry import LAWS

N, PERIOD = 3, 1e-3
FINITE = st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False)


def _sgn(x):
    return np.sign(x)


def _pd(g, x, xd, ad, internal):
    e = xd - x
    return g.kp * e[:N] + g.kd * e[N:], internal


def _rise(g, x, xd, ad, internal):
    e = xd - x
    e2 = e[N:] + g.alpha1 * e[:N]  # eq. 6
    k, integral, e2_0 = g.ks + 1.0, internal[:N], internal[N:]
    u = k * (e2 - e2_0) + integral  # eq. 8
    return u, np.concatenate([integral + PERIOD * (k * g.alpha2 * e2 + g.beta1 * _sgn(e2)),
                              e2_0])


def _twisting(g, x, xd, ad, internal):
    e = xd - x
    return g.c1 * _sgn(e[:N]) + g.c2 * _sgn(e[N:]), internal  # eq. 10


#: The paper's equations of the laws we know; others are checked against their next_state.
FORMULAS = {"pd": _pd, "rise": _rise, "twisting": _twisting}
#: Laws whose update is odd: (state, reference, acceleration, internal) -> their negatives
#: give the negated control and internal state (the PD without a nominal model).
ODD = {"pd", "rise", "twisting"}
#: Laws with a bounded control: gains -> the bound on |u|.
BOUNDS = {"twisting": lambda g: g.c1 + g.c2}


def formula(name, law):
    if name in FORMULAS:
        return FORMULAS[name]
    if hasattr(law.controller, "next_state"):
        def own(g, x, xd, ad, internal, system):
            u, parts = system.next_state(x, xd, ad, internal)
            parts = [np.ravel(p) for p in parts]
            return u, np.concatenate(parts) if parts else internal
        return own
    return None


def needs(law):
    """What ``law`` takes beyond its gains: the arm's nominal model where required, and the
    robot data it declares (``law.needs``), with plausible values for ``N`` joints."""
    kwargs = {}
    if law.model == "required":
        kwargs["model"] = get_robot("arm").nominal_model()
    data = {"effort_limits": np.full(N, 50.0), "joint_inertia": np.full(N, 0.2),
            "initial_torque": np.full(N, 0.5)}
    kwargs.update({name: data[name] for name in getattr(law, "needs", ())})
    return kwargs


def build(law, gains, backend):
    """The law on ``backend``: its Python ``JointController`` or its C++ system."""
    if backend == "cpp":
        return law.controller.cpp(N, gains, PERIOD, **needs(law))
    return law.controller(N, gains, PERIOD, **needs(law))


def step(system, x, xd, ad, internal):
    """``(control, internal, start)`` after one forced update from ``start``: ``internal``
    with the entries that follow the latched inputs (C++ RISE's ``e2_initial``) at their
    latched value, with fixed inputs."""
    context = system.CreateDefaultContext()
    for port, value in (("state", x), ("desired_state", xd), ("desired_acceleration", ad),
                        ("plant_state", x)):  # the arm: plant state = joint state
        if system.HasInputPort(port):
            system.GetInputPort(port).FixValue(context, value)
    if system.HasInputPort("stance"):
        port = system.GetInputPort("stance")
        port.FixValue(context, np.ones(port.size()))
    internal = np.array(internal, dtype=float)
    latched = getattr(system, "latched_entries", ())
    if latched:  # latch the fixed inputs, as the hold does at t = 0
        system.latch(context)
    for name in latched:
        internal[system.law.internal_slices[name]] = system.internal_state(context, name)
    if internal.size:
        system.set_internal_state(context, internal)
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.control_state(context), system.internal_state(context), internal


@st.composite
def gain_sets(draw, law):
    """Valid gains of ``law``: every field with a search box drawn in it, or, where that set
    is refused (a flag's box is [0, 1] but only its ends are valid), the tunable fields alone
    with the others at their defaults."""
    values = {name: draw(st.floats(max(low, 1e-3), high)) for name, (low, high)
              in law.gains.BOUNDS.items()}
    for fields in (values, {k: v for k, v in values.items() if k in law.gains.TUNABLE}):
        try:
            return law.gains(**fields)
        except ValueError:  # a cross-field condition (twisting's c1 > c2)
            continue
    assume(False)


def internal_size(law, gains):
    system = law.controller(N, gains, PERIOD, **needs(law))
    return system.internal_state(system.CreateDefaultContext()).size


CASES = [(name, backend) for name, law in LAWS.items()
         for backend in (("python", "cpp") if law.symbolic else ("python",))]


#: States on a grid of 1/64 within +-100: their sums and differences are exact in any order.
#: Drake's expressions add their terms in their own order, so with arbitrary floats a sliding
#: variable within round-off of zero (1 + 1e-37 - 1) could take another sign there than in
#: numpy, and a switching term flip; on the grid both back-ends see the same sign.
ON_GRID = st.integers(-6400, 6400).map(lambda k: k / 64.0)


def inputs(draw, size):
    vector = lambda k, elements=FINITE: draw(arrays(float, k, elements=elements))  # noqa: E731
    return vector(2 * N, ON_GRID), vector(2 * N, ON_GRID), vector(N), vector(size)


@pytest.mark.parametrize("name, backend", CASES)
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_an_update_is_finite_and_follows_the_formula(name, backend, data):
    law = LAWS[name]
    gains = data.draw(gain_sets(law))
    x, xd, ad, internal = inputs(data.draw, internal_size(law, gains))
    system = build(law, gains, backend)
    u, nxt, internal = step(system, x, xd, ad, internal)
    assert np.all(np.isfinite(u)) and np.all(np.isfinite(nxt))
    own = formula(name, law)
    if own is None:
        pytest.skip(f"law {name!r} has neither a known formula nor next_state")
    extra = {} if name in FORMULAS else {"system": law.controller(N, gains, PERIOD,
                                                                  **needs(law))}
    expected_u, expected_next = own(gains, x, xd, ad, internal, **extra)
    np.testing.assert_allclose(u, expected_u, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(nxt, expected_next, rtol=1e-12, atol=1e-9)
    bound = BOUNDS.get(name) or getattr(law.controller, "output_bound", None)
    if bound is not None:
        assert np.all(np.abs(u) <= bound(gains) * (1 + 1e-12))


ODD_CASES = [case for case in CASES
             if case[0] in ODD or getattr(LAWS[case[0]].controller, "odd", False)]


@pytest.mark.parametrize("name, backend", ODD_CASES)
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_odd_laws_are_odd(name, backend, data):
    law = LAWS[name]
    gains = data.draw(gain_sets(law))
    x, xd, ad, internal = inputs(data.draw, internal_size(law, gains))
    system = build(law, gains, backend)
    u, nxt, start = step(system, x, xd, ad, internal)
    u_neg, nxt_neg, start_neg = step(system, -x, -xd, -ad, -internal)
    np.testing.assert_array_equal(start_neg, -start)
    np.testing.assert_allclose(u_neg, -u, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(nxt_neg, -nxt, rtol=1e-12, atol=1e-9)


def test_every_registered_law_is_covered():
    assert {name for name, _ in CASES} == set(LAWS)
    assert {name for name, _ in CASES if LAWS[name].symbolic} >= {"rise", "twisting"}
