"""The stance a walker's nominal model assumes: the plan's, optionally gated by the contacts.

The stance-constrained model holds every stance foot fixed. When the walker lags its plan, a
foot the plan puts down can still be in the air, or rock on its heel or toe; holding it
"fixed" asks for torques of thousands of N m (measured on the exo's flat gait at 30 %
disturbance, model 20 % heavier: peaks of 17 kN m under SMC, 15 kN m under ASTSMC). Gating the
plan by the measured contacts (a foot counts only while flat: heel and toe both touching;
counted then from the contact results) removes that case: SMC's peak fell to 441 N m and it
still walked the 10 s; ASTSMC's peak fell to 390 N m but it fell at 4.1 s (it walked the 10 s
on the plan's stance). Gated by any contact (heel or toe alone counting) the peaks stayed above
12 kN m.

With heel strike and toe-off (stance codes of :mod:`smclab.systems.foot_contact`) a foot the
plan puts on an edge counts with one contact. On the exo's spheres the contacts are read from
the plant's state (a sphere centre less than its radius above the ground) by one C++
``SymbolicVectorSystem``; a sphere counts once it carries about 50 N (:data:`LOADED`).
Taking a planned-flat foot on one loaded sphere as on that edge instead of in the air diverged
(Huang gait, model +20 %, measured while the C++ single support still had the plant's masses:
PD past 3e4 N m at 2.55 s, SMC at 4.35 s; ASTSMC fell at 2.0 s with a 19.8 kN m peak): its
ankle feed-forward then jumps between the flat foot's and the free edge's from one tick to the
next as the sphere makes and breaks contact.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.geometry import SceneGraph
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

from smclab.systems.contact_cop import _sphere_heights, contact_count, foot_spheres
from smclab.systems.ground_reaction import CenterOfPressure

__all__ = ["STANCE_SOURCES", "add_contact_gated_stance"]

#: Penetration (m) from which a sphere counts as loaded: 50 N at the exo's 1e6 N/m stiffness.
LOADED = 5e-5

#: Where the law's ``stance`` comes from: the plan alone, or the plan gated by the contacts.
STANCE_SOURCES = ("plan", "contact")


def add_contact_gated_stance(builder, plant, feet, planned):
    """The stance the law's model assumes: the plan's, for each foot the plan puts down, with
    the contact the foot has (C++).

    ``stance_k = planned_k`` while foot ``k`` has as many point contacts as planned (two flat,
    at least one on an edge), else 0. Feet of collision spheres on flat ground: the spheres
    whose centres are less than a radius above ``z = 0`` in the plant's state count (C++);
    other feet: counted by :class:`CenterOfPressure` on the plant's contact results (one step
    late, none before the first step).

    Parameters
    ----------
    builder : DiagramBuilder
    plant : MultibodyPlant
    feet : sequence of str
        Foot body names, in the order of ``planned``'s entries.
    planned : OutputPort
        The plan's stance codes.

    Returns
    -------
    OutputPort
        The gated stance codes.
    """
    scene_graph = next(s for s in builder.GetSystems() if isinstance(s, SceneGraph))
    try:
        spheres = foot_spheres(plant, scene_graph, feet)
    except ValueError:
        spheres = None
    if spheres is None or any(len(balls) != 2 for balls in spheres.values()):
        return _count_gated_stance(builder, plant, feet, planned)
    n, nx = len(feet), plant.num_positions() + plant.num_velocities()
    plan, x = sym.MakeVectorVariable(n, "plan"), sym.MakeVectorVariable(nx, "x")
    gated = []
    for k, heights in enumerate(_sphere_heights(plant, spheres, x[:plant.num_positions()])):
        gated.append(_gate(plan[k], contact_count(heights, LOADED)))
    gate = builder.AddNamedSystem("stance_gate", SymbolicVectorSystem(
        input=np.concatenate([plan, x]), output=np.array(gated, dtype=object)))
    mux = builder.AddNamedSystem("stance_inputs", Multiplexer([n, nx]))
    builder.Connect(planned, mux.get_input_port(0))
    builder.Connect(plant.get_state_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), gate.get_input_port())
    return gate.get_output_port()


def _gate(plan, count):
    """``plan`` while the foot has the contacts it plans: two flat (code 1), at least one on an
    edge (codes 2, 3); else 0."""
    return sym.if_then_else(count > sym.if_then_else(plan > 1.5, 0.5, 1.5),
                            sym.Expression(plan), sym.Expression(0.0))


def _count_gated_stance(builder, plant, feet, planned):
    n = len(feet)
    cop = builder.AddNamedSystem("stance_contacts", CenterOfPressure(plant, feet=feet))
    builder.Connect(plant.get_contact_results_output_port(), cop.GetInputPort("contact_results"))
    plan = sym.MakeVectorVariable(n, "plan")
    summary = sym.MakeVectorVariable(3 + n, "summary")  # [cop (2), force, contacts per foot]
    gated = [_gate(plan[k], summary[3 + k]) for k in range(n)]
    gate = builder.AddNamedSystem("stance_gate", SymbolicVectorSystem(
        input=np.concatenate([plan, summary]), output=np.array(gated, dtype=object)))
    mux = builder.AddNamedSystem("stance_inputs", Multiplexer([n, 3 + n]))
    builder.Connect(planned, mux.get_input_port(0))
    builder.Connect(cop.GetOutputPort("summary"), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), gate.get_input_port())
    return gate.get_output_port()
