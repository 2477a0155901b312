"""The stance a walker's nominal model assumes: the plan's, optionally gated by the contacts.

The stance-constrained model holds every stance foot fixed. When the walker lags its plan, a
foot the plan puts down can still be in the air, or rock on its heel or toe; holding it
"fixed" asks for torques of thousands of N m (measured on the exo at 30 % disturbance, model
20 % heavier: peaks of 17 kN m under SMC, 15 kN m under ASTSMC). Gating the plan by the
measured contacts (a foot counts only while flat: heel and toe both touching) removes that
case: SMC's peak fell to 441 N m and it still walked the 10 s; ASTSMC's peak fell to 390 N m
but it fell at 4.1 s (it walked the 10 s on the plan's stance). Gated by any contact (heel or
toe alone counting) the peaks stayed above 12 kN m. The plan's stance stays the default.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

from smclab.systems.zmp import CenterOfPressure

__all__ = ["STANCE_SOURCES", "add_contact_gated_stance"]

#: Where the law's ``stance`` comes from: the plan alone, or the plan gated by the contacts.
STANCE_SOURCES = ("plan", "contact")


def add_contact_gated_stance(builder, plant, feet, planned):
    """``stance_k = planned_k`` while foot ``k`` touches as planned (a flat foot with heel and
    toe on the ground, a foot planned on its toe or heel edge with at least one), else 0
    (the gate is C++; the contact count comes from :class:`CenterOfPressure` on the plant's
    contact results, which a discrete plant reports for its last step: one step late, and
    none before the first step).

    Parameters
    ----------
    builder : DiagramBuilder
    plant : MultibodyPlant
    feet : sequence of str
        Foot body names, in the order of ``planned``'s entries.
    planned : OutputPort
        The plan's stance flags.

    Returns
    -------
    OutputPort
        The gated stance flags.
    """
    n = len(feet)
    cop = builder.AddNamedSystem("stance_contacts", CenterOfPressure(plant, feet=feet))
    builder.Connect(plant.get_contact_results_output_port(), cop.GetInputPort("contact_results"))
    plan = sym.MakeVectorVariable(n, "plan")
    summary = sym.MakeVectorVariable(3 + n, "summary")  # [cop (2), force, contacts per foot]
    # A flat foot (code 1) has two contact points (heel and toe) on the ground, a foot on an
    # edge (codes 2, 3) at least one.
    gated = [sym.if_then_else(summary[3 + k] > sym.if_then_else(plan[k] > 1.5, 0.5, 1.5),
                              sym.Expression(plan[k]), sym.Expression(0.0)) for k in range(n)]
    gate = builder.AddNamedSystem("stance_gate", SymbolicVectorSystem(
        input=np.concatenate([plan, summary]), output=np.array(gated, dtype=object)))
    mux = builder.AddNamedSystem("stance_inputs", Multiplexer([n, 3 + n]))
    builder.Connect(planned, mux.get_input_port(0))
    builder.Connect(cop.GetOutputPort("summary"), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), gate.get_input_port())
    return gate.get_output_port()
