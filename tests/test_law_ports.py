"""A law's C++ systems flat in the closed loop: the same run as the nested Diagram, its ports."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

import smclab.diagrams.closed_loop as closed_loop
from smclab.diagrams import build_closed_loop, make_scenario, simulate
from smclab.systems.controllers.law_ports import LawPorts
from smclab.systems.controllers.pd import PdController
from smclab.systems.controllers.sliding_mode import ModelBasedLaw
from smclab.systems.controllers.symbolic import make_symbolic_controller


@pytest.fixture
def nested(monkeypatch):
    """Every C++ form built as its own Diagram: makers without a ``builder`` keyword."""
    for cls in (PdController, ModelBasedLaw):
        original = cls.cpp_system
        monkeypatch.setattr(cls, "cpp_system", lambda self, control_in_state=False, _f=original:
                            _f(self, control_in_state))
    monkeypatch.setattr(closed_loop, "make_symbolic_controller",
                        lambda law, control_in_state=False: make_symbolic_controller(
                            law, control_in_state=control_in_state))


@pytest.mark.parametrize("law", ["pd", "rise", "twisting", "smc", "astsmc"])
def test_the_flat_law_runs_the_nested_diagrams_trajectory_bitwise(law, request):
    flat = build_closed_loop(make_scenario("arm", law, duration=0.3))
    assert isinstance(flat.controller, LawPorts)
    assert "controller" not in [s.get_name() for s in flat.diagram.GetSystems()]
    request.getfixturevalue("nested")
    nested = build_closed_loop(make_scenario("arm", law, duration=0.3))
    assert not isinstance(nested.controller, LawPorts)
    a, b = simulate(flat, progress=False), simulate(nested, progress=False)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.control, b.control)


def test_the_flat_laws_ports_read_the_loop_and_an_unread_input_has_no_system():
    loop = build_closed_loop(make_scenario("arm", "twisting", duration=0.05))
    law = loop.controller
    names = [s.get_name() for s in law.GetSystems()]
    assert all(name.startswith("controller_") for name in names)
    assert not any("unused" in name for name in names)  # desired_acceleration: no sink
    assert law.HasInputPort("desired_acceleration") and not law.HasInputPort("stance")
    simulator = Simulator(loop.diagram, loop.initial_context())
    simulator.AdvanceTo(0.0105)
    root = simulator.get_context()
    assert law.GetMyContextFromRoot(root) is root
    x = loop.plant.GetPositionsAndVelocities(loop.plant.GetMyContextFromRoot(root))
    np.testing.assert_array_equal(law.GetInputPort("state").Eval(root), x)
    # The held control is the law's output at the last tick, 10 ms, as the logger saw it.
    np.testing.assert_array_equal(law.GetOutputPort("control").Eval(root),
                                  loop.plant.get_actuation_input_port().Eval(
                                      loop.plant.GetMyContextFromRoot(root)))
    with pytest.raises(ValueError, match="no input port 'stance'"):
        law.GetInputPort("stance")
    with pytest.raises(ValueError, match="no output port 'torque'"):
        law.GetOutputPort("torque")


def test_a_flat_law_refuses_a_forced_update_by_hand():
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.05))
    context = loop.initial_context()
    with pytest.raises(ValueError, match="added flat.*Diagram form"):
        loop.controller.CalcForcedDiscreteVariableUpdate(
            context, loop.diagram.AllocateDiscreteVariables())


def test_the_flat_and_diagram_forms_are_assembled_by_one_mixin():
    from smclab.systems.controllers.symbolic_assembly import SymbolicAssembly
    from smclab.systems.controllers.symbolic_controller import (
        FlatSymbolicController,
        SymbolicController,
    )

    assert issubclass(SymbolicController, SymbolicAssembly)
    assert issubclass(FlatSymbolicController, SymbolicAssembly)
    law = build_closed_loop(make_scenario("arm", "rise", duration=0.05)).controller
    assert isinstance(law, SymbolicAssembly)
    assert law.internal_state_names  # RISE's integral and latch, read through the mixin
