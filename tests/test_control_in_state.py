"""A symbolic law's control held in its own state (``control_in_state``) gives the numbers of
the ``ZeroOrderHold`` it replaces, tick by tick, and the closed loop picks it only where the law
ticks at every plant step."""

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic_controller import make_symbolic_controller


def cpp_form(name, control_in_state):
    """The law's C++ form as the closed loop builds it (its own ``cpp_system`` where it has
    one: TDE's and the model-free SMC family's keep their expressions whole)."""
    law = LAWS[name].controller(2, None, 1e-3)
    if hasattr(law, "cpp_system"):
        return law.cpp_system(control_in_state=control_in_state)
    return make_symbolic_controller(law, control_in_state=control_in_state)


def inputs(rng):
    return rng.normal(size=4), rng.normal(size=4), rng.normal(size=2)


def fix(system, context, values):
    for name, value in zip(("state", "desired_state", "desired_acceleration"), values):
        system.GetInputPort(name).FixValue(context, value)


def tick(system, context):
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context).copy()


def names(system):
    # (a law added flat into the closed loop names its systems after itself: controller_*)
    return [s.get_name().removeprefix(f"{system.get_name()}_") for s in system.GetSystems()]


@pytest.mark.parametrize("name", ["rise", "tde", "astsmc"])
def test_the_control_in_state_ticks_as_the_hold(name):
    held, in_state = cpp_form(name, False), cpp_form(name, True)
    assert "control_hold" in names(held) and "control_hold" not in names(in_state)
    rng = np.random.default_rng(3)
    first = inputs(rng)
    contexts = [system.CreateDefaultContext() for system in (held, in_state)]
    for system, context in zip((held, in_state), contexts):
        fix(system, context, first)
        system.latch(context)
    for _ in range(6):
        values = inputs(rng)
        for system, context in zip((held, in_state), contexts):
            fix(system, context, values)
        np.testing.assert_array_equal(tick(in_state, contexts[1]), tick(held, contexts[0]))
        np.testing.assert_array_equal(in_state.control_state(contexts[1]),
                                      held.control_state(contexts[0]))
        np.testing.assert_array_equal(in_state.internal_state(contexts[1]),
                                      held.internal_state(contexts[0]))
    # Set by hand (the latched constants at their latched value), then one more tick alike.
    value = held.internal_state(contexts[0])
    free = [where for entry, where in held.internal_slices.items()
            if entry not in held.latched_entries]
    for where in free:
        value[where] = rng.normal(size=where.stop - where.start)
    for system, context in zip((held, in_state), contexts):
        system.set_internal_state(context, value)
        np.testing.assert_array_equal(system.internal_state(context), value)
    if "tau_delayed" in held.internal_slices:  # the delayed torque is the held control
        np.testing.assert_array_equal(in_state.control_state(contexts[1]),
                                      value[held.internal_slices["tau_delayed"]])
    np.testing.assert_array_equal(tick(in_state, contexts[1]), tick(held, contexts[0]))


def test_a_memoryless_law_keeps_its_hold_and_an_unheld_law_is_refused():
    twisting = cpp_form("twisting", True)
    assert "control_hold" in names(twisting) and not twisting._control_in_state
    law = LAWS["rise"].controller(2, None, 1e-3)
    with pytest.raises(ValueError, match="control_in_state.*held=True"):
        make_symbolic_controller(law, held=False, control_in_state=True)


def test_the_closed_loop_holds_the_control_in_state_only_at_one_tick_per_plant_step():
    every_step = build_closed_loop(make_scenario("arm", "rise"))
    assert "control_hold" not in names(every_step.controller)
    every_other = build_closed_loop(make_scenario("arm", "rise", period=2e-3))
    assert "control_hold" in names(every_other.controller)
