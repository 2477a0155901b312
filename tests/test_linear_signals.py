"""The split of a law's expressions into shared linear signals and a nonlinear rest."""

import numpy as np
import pydrake.symbolic as sym
import pytest

from smclab.systems.controllers.linear_signals import split_linear
from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic import make_symbolic_controller, sgn


def evaluate(expressions, values):
    env = {v: float(x) for v, x in values.items()}
    return np.array([e.Evaluate(env) for e in expressions])


def test_a_sliding_variable_used_three_times_is_two_signals_its_differences():
    q, v, q_d, v_d = sym.MakeVectorVariable(4, "in")
    z = sym.Variable("z")  # a state entry: never part of a signal
    sigma = (v - v_d) + 7.0 * (q - q_d)
    expressions = [z + 2.0 * sigma + 3.0 * sgn(sigma), abs(sigma) * z, 0.5 * sigma - 1.0]
    rest, variables, gain = split_linear(expressions, [q, v, q_d, v_d])
    # Two signals, v - v_d and q - q_d, read by every use of sigma (7 is not a power of two,
    # so 7 (q - q_d) stays in the rest); the rest reads no raw input.
    assert len(variables) == 2
    assert sorted(map(tuple, gain)) == [(0.0, 1.0, 0.0, -1.0), (1.0, 0.0, -1.0, 0.0)]
    for e in rest:
        assert e.GetVariables().IsSubsetOf(sym.Variables([*variables, z]))
    rng = np.random.default_rng(0)
    for _ in range(20):
        inputs = rng.normal(size=4)
        state = rng.normal()
        signal = gain @ inputs
        original = evaluate(expressions, dict(zip([q, v, q_d, v_d, z], [*inputs, state])))
        split = evaluate(rest, {**dict(zip(variables, signal)), z: state})
        np.testing.assert_allclose(split, original, rtol=1e-13, atol=1e-14)


def test_a_signal_is_shared_only_by_exact_multiples_so_its_sign_switches_where_it_did():
    q, v, q_d, v_d = sym.MakeVectorVariable(4, "in")
    sigma = (v - v_d) + (q - q_d)
    # 0.2 sigma is no signal (0.2 x each input, summed, is 8.7e-19, not 0, at the inputs
    # below): sigma is, and 0.2 sigma, sgn(sigma) and -0.5 sigma all read it.
    expressions = [0.2 * sigma, sgn(sigma), -0.5 * sigma]
    rest, variables, gain = split_linear(expressions, [q, v, q_d, v_d])
    assert len(variables) == 1
    np.testing.assert_array_equal(gain[0], [1.0, 1.0, -1.0, -1.0])
    inputs = np.array([0.0, 0.046875, 0.015625, 0.03125])  # sigma = 0 exactly
    signal = gain @ inputs
    split = evaluate(rest, dict(zip(variables, signal)))
    original = evaluate(expressions, dict(zip([q, v, q_d, v_d], inputs)))
    assert split[1] == original[1] == 0.0  # the sign, exactly
    np.testing.assert_allclose(split, original, rtol=0, atol=1e-17)  # the rest, to round-off


def test_linear_terms_of_a_sum_are_gathered_and_a_bare_input_stays_direct():
    a, b, c = sym.MakeVectorVariable(3, "in")
    z = sym.Variable("z")
    rest, variables, gain = split_linear([a - b + z * c, c], [a, b, c])
    # a - b is one signal; c is read directly (under z * c and alone).
    assert len(variables) == 2
    np.testing.assert_array_equal(gain, [[1.0, -1.0, 0.0], [0.0, 0.0, 1.0]])
    assert rest[1].EqualTo(sym.Expression(c))


def law_pair(name, n=3):
    spec = LAWS[name]
    data = {"effort_limits": np.full(n, 4.0), "joint_inertia": np.full(n, 0.05),
            "initial_torque": np.zeros(n)}
    law = spec.controller(n, None, 1e-3, **{k: data[k] for k in spec.needs})
    return (make_symbolic_controller(law, shared_signals=False),
            make_symbolic_controller(law))


@pytest.mark.parametrize("name", [name for name, spec in LAWS.items() if spec.symbolic])
def test_split_and_unsplit_controllers_agree_to_round_off(name):
    """Every symbolic law, stepped by hand on the same random inputs, with and without its
    linear signals split off: the same control and internal state to round-off."""
    systems = law_pair(name)
    contexts = [s.CreateDefaultContext() for s in systems]
    rng = np.random.default_rng(3)
    for k in range(30):
        x, x_desired, a_desired = rng.normal(size=6), rng.normal(size=6), rng.normal(size=3)
        out = []
        for system, context in zip(systems, contexts):
            system.GetInputPort("state").FixValue(context, x)
            system.GetInputPort("desired_state").FixValue(context, x_desired)
            system.GetInputPort("desired_acceleration").FixValue(context, a_desired)
            if k == 0:
                system.latch(context)
            state = system.AllocateDiscreteVariables()
            system.CalcForcedDiscreteVariableUpdate(context, state)
            context.SetDiscreteState(state)
            out.append(np.concatenate([system.GetOutputPort("control").Eval(context),
                                       system.internal_state(context)]))
        np.testing.assert_allclose(out[1], out[0], rtol=1e-12, atol=1e-12)
    unsplit, split = systems
    assert split.GetSubsystemByName("linear_signals") is not None
    assert split.internal_state_names == unsplit.internal_state_names
