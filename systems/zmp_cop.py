"""A flat-ground walker's multibody ZMP and contact CoP as one C++ formula, flat in the loop.

:class:`~smclab.systems.zmp_dynamics.InverseDynamicsZmp` and
:class:`~smclab.systems.contact_cop.FlatGroundCenterOfPressure` each hold a ``Multiplexer`` and
a ``SymbolicVectorSystem`` inside a Diagram of their own. Both read the plant's state, so
:func:`add_zmp_and_cop` adds their formulas (the same expressions, evaluated on the same
values) as one ``SymbolicVectorSystem`` behind one ``Multiplexer`` of ``[inverse dynamics'
force, contact forces, state]``, directly into the caller's builder: every system and every
nested Diagram costs the simulator work on every step, evaluated or not.
"""

from pydrake.symbolic import MakeVectorVariable
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

from smclab.systems.contact_cop import cop_expressions
from smclab.systems.zmp_dynamics import zmp_expressions

__all__ = ["add_zmp_and_cop"]


def add_zmp_and_cop(builder, plant, spheres, rise=0.0, instance=None, prefix="balance_"):
    """Add the ZMP and the CoP summary of ``plant`` to ``builder``, wired to its outputs.

    Parameters
    ----------
    builder : DiagramBuilder
        The builder that holds ``plant``.
    plant : MultibodyPlant
        As :class:`~smclab.systems.contact_cop.FlatGroundCenterOfPressure` takes it.
    spheres : dict
        :func:`~smclab.systems.contact_cop.foot_spheres`: each foot's collision spheres.
    rise : float
        The ground plane's slope along +x (0: the plane ``z = 0``).
    instance : ModelInstanceIndex, optional
        The robot's model instance (its ``generalized_contact_forces``); default that of the
        first foot's body.
    prefix : str
        Prefix of the added systems' names.

    Returns
    -------
    port : OutputPort
        ``[zmp x, zmp y, cop x, cop y, normal force, contacts per foot]``: the
        ``InverseDynamicsZmp`` output, then the ``FlatGroundCenterOfPressure`` summary.
    sizes : tuple of int
        The two parts' sizes, ``(2, len(summary))``.

    Raises
    ------
    ValueError
        Where either system would refuse ``plant``.
    """
    nq, nv = plant.num_positions(), plant.num_velocities()
    if instance is None:
        instance = plant.GetBodyByName(next(iter(spheres))).model_instance()
    w = MakeVectorVariable(nv + nv + nq + nv, "w")  # [id force, contact forces, q, v]
    q, v = w[2 * nv:2 * nv + nq], w[2 * nv + nq:]
    zmp = zmp_expressions(plant, w[:nv], q, rise)
    summary = cop_expressions(plant, spheres, w[nv:2 * nv], q, v, rise)
    dynamics = builder.AddNamedSystem(f"{prefix}inverse_dynamics", InverseDynamics(
        plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics))
    mux = builder.AddNamedSystem(f"{prefix}inputs", Multiplexer([nv, nv, nq + nv]))
    formula = builder.AddNamedSystem(f"{prefix}formula", SymbolicVectorSystem(
        state=[], input=w, output=[*zmp, *summary], time_period=0.0))
    state = plant.get_state_output_port()
    builder.Connect(state, dynamics.get_input_port_estimated_state())
    builder.Connect(plant.get_generalized_acceleration_output_port(),
                    dynamics.get_input_port_desired_acceleration())
    builder.Connect(dynamics.get_output_port_generalized_force(), mux.get_input_port(0))
    builder.Connect(plant.get_generalized_contact_forces_output_port(instance),
                    mux.get_input_port(1))
    builder.Connect(state, mux.get_input_port(2))
    builder.Connect(mux.get_output_port(), formula.get_input_port())
    return formula.get_output_port(), (len(zmp), len(summary))
