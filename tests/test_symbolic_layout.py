"""The C++ back-end's layout of a law's internal state, its input latch and its input blocks,
each module checked on the laws that need it."""

import numpy as np
import pydrake.symbolic as sym

from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic_controller import make_symbolic_controller
from smclab.systems.controllers.symbolic_inputs import split_signals
from smclab.systems.controllers.symbolic_latch import COMMON_PORTS, latched_initialize
from smclab.systems.controllers.symbolic_law import SymbolicLaw
from smclab.systems.controllers.symbolic_layout import flagged_entries
from smclab.systems.controllers.symbolic_math import sgn


def law(name, n=2):
    return LAWS[name].controller(n, None, 1e-3)


def test_only_entries_that_start_away_from_zero_are_flagged():
    z = sym.Variable("z")
    slices = {"zero": slice(0, 2), "one": slice(2, 3), "free": slice(3, 4)}
    initial = np.array([sym.Expression(0.0), sym.Expression(0.0), sym.Expression(1.0),
                        sym.Expression(z)], dtype=object)
    assert flagged_entries(slices, initial) == {"one", "free"}


def test_rise_reads_e2_initial_from_the_latch_and_tde_its_delayed_torque_from_the_control():
    rise = make_symbolic_controller(law("rise"))
    tde = make_symbolic_controller(law("tde"))
    assert isinstance(rise.law, SymbolicLaw) and rise.latched_entries == ("e2_initial",)
    assert tde.latched_entries == () and tde._aliased == {"tau_delayed"}


def test_the_latched_initial_state_is_the_python_laws_latch():
    """e2(0) = de/dt + alpha1 e, with e = q_d - q, on numbers as the Python RISE latches it."""
    rise = law("rise", n=1)
    default = rise.internal_state(rise.CreateDefaultContext())
    x0, x_desired0 = np.array([0.1, -0.2]), np.array([0.35, 0.05])
    internal = latched_initialize(rise, default, x0, x_desired0)
    alpha1 = float(np.ravel(rise.gains.alpha1)[0])
    e2 = (0.05 + 0.2) + alpha1 * (0.35 - 0.1)
    np.testing.assert_allclose(internal[rise.internal_slices["e2_initial"]], [e2], rtol=1e-15)
    assert COMMON_PORTS[:2] == ("state", "desired_state")  # the two inputs the latch holds


def test_an_input_block_no_signal_reads_is_not_multiplexed():
    x = sym.MakeVectorVariable(2, "x")
    a = sym.MakeVectorVariable(1, "a")
    dynamics = [sgn(x[0] - x[1])]
    inputs = np.concatenate([x, a])
    split, variables, used, gain = split_signals(dynamics, inputs, [2, 1], True)
    assert used == [True, False]
    np.testing.assert_array_equal(gain, [[1.0, -1.0]])
    raw, raw_inputs, raw_used, raw_gain = split_signals(dynamics, inputs, [2, 1], False)
    assert raw is dynamics and raw_used == [True, True] and raw_gain is None
    assert list(raw_inputs) == list(inputs)
