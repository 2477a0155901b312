"""The C++ back-end's layout of a law's internal state, its input latch and its input blocks,
each module checked on the laws that need it."""

import numpy as np
import pydrake.symbolic as sym
import pytest

from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic_controller import make_symbolic_controller
from smclab.systems.controllers.symbolic_inputs import split_signals
from smclab.systems.controllers.symbolic_latch import COMMON_PORTS, latched_initialize
from smclab.systems.controllers.symbolic_law import SymbolicLaw
from smclab.systems.controllers.symbolic_layout import flagged_entries
from smclab.systems.controllers.symbolic_math import sgn
from smclab.systems.controllers.symbolic_state import SymbolicState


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


def test_the_control_is_the_svs_output_held_outside_it():
    """The SVS keeps only the internal entries that are not the control: none for a
    memoryless law; for TDE starting at a holding torque (a flagged entry), the delayed
    velocities, the two flags and ``initialized``, its delayed torque read from the hold."""
    twisting = make_symbolic_controller(law("twisting"))
    assert twisting._svs.num_discrete_state_groups() == 0
    n = 2
    tde = make_symbolic_controller(LAWS["tde"].controller(
        n, None, 1e-3, effort_limits=np.full(n, 4.0), initial_torque=np.full(n, 0.5)))
    assert tde._aliased == {"tau_delayed"} and "tau_delayed" in tde._flagged
    assert tde._state(tde.CreateDefaultContext()).size == 2 * n + 2 + 1
    context = tde.CreateDefaultContext()
    np.testing.assert_array_equal(tde.internal_state(context, "tau_delayed"), [0.5, 0.5])
    tde.set_internal_state(context, [1.0, -2.0], "tau_delayed")  # the held control itself
    np.testing.assert_array_equal(tde.control_state(context), [1.0, -2.0])


def test_an_unheld_law_that_reads_its_held_control_back_is_refused():
    with pytest.raises(ValueError, match="tau_delayed"):
        make_symbolic_controller(law("tde"), held=False)
    smc = make_symbolic_controller(law("smc"), shared_signals=False, held=False)
    assert smc.HasAnyDirectFeedthrough()  # the control at the current inputs, not held
    # Its state reader has no held control to read.
    assert isinstance(smc, SymbolicState)
    with pytest.raises(ValueError, match="not held"):
        smc.control_state(smc.CreateDefaultContext())
