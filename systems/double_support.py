"""The stance-constrained nominal model in C++ for double support: both feet flat.

:class:`~smclab.systems.inverse_dynamics.NominalModel` holds both contact frames still, three
planar rows each (``w_y, v_x, v_z``). With ``a*`` fixed the six rows over-determine the three
base accelerations, so it takes them by least squares, the contact wrenches ``lambda`` by the
minimum-norm solution of the base rows, and ``tau`` from the joint rows.

In the tree re-rooted at foot A's contact frame
(:func:`~smclab.systems.rerooted_tree.rerooted_plant`) the root accelerations ``s`` are foot A's
rows themselves and foot B's are ``J s + c`` (``J`` its planar Jacobian on the root, ``c`` its
acceleration at ``s = 0``). The change of base
coordinates is invertible and keeps every row, so the least squares and the minimum norm are
the same problems:

- ``s = -(I + J^T J)^-1 J^T c``;
- ``F = ID_A(x, [s; a*])``, the tree's inverse dynamics, and ``w = (I + J^T J)^-1 F_root``;
- ``lambda = (w, J w)`` and ``tau = F_joints - (J_B^T J w)_joints``.

``J_B^T J_B v`` and ``J_B^T (J_B vdot + Jdot_B v)`` are the inverse dynamics of an auxiliary copy
of the tree without gravity whose only mass is a unit point mass with unit rotational inertia
at foot B's contact point (its spatial inertia is the identity on the planar rows, and an
isotropic inertia has no gyroscopic torque). So the solve is three passes of that copy, one of
the tree, all Drake's C++ ``InverseDynamics``, and two 3x3 solves in a ``SymbolicVectorSystem``.
Because the root's x and z are prismatic, ``J``'s first two columns are constant unit columns
and ``J^T J`` is known from its pitch column, one pass at zero velocity.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.multibody.tree import RotationalInertia, SpatialInertia
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    MatrixGain,
    Multiplexer,
    SymbolicVectorSystem,
)

from smclab.systems.rerooted_tree import inverse_dynamics, rerooted_plant, tree_maps

__all__ = ["DoubleSupportInverseDynamics", "add_double_support"]


def _solve3(col, rhs, root):
    """``(I + K)^-1 rhs`` as expressions, ``K = J^T J`` from its pitch column ``col`` (root
    order x, z, pitch): ``K = [[1, 0, a], [0, 1, b], [a, b, c]]``."""
    ix, iz, ip = root
    a, b, c = col[ix], col[iz], col[ip]
    # I + K = [[2, 0, a], [0, 2, b], [a, b, 1 + c]], by its adjugate.
    d = 1.0 + c
    det = 2.0 * (2.0 * d - b * b) - 2.0 * a * a
    gx, gz, gp = rhs[ix], rhs[iz], rhs[ip]
    return ((2.0 * d - b * b) * gx + a * b * gz - 2.0 * a * gp) / det, \
        (a * b * gx + (2.0 * d - a * a) * gz - 2.0 * b * gp) / det, \
        (-2.0 * a * gx - 2.0 * b * gz + 4.0 * gp) / det


class DoubleSupportInverseDynamics(Diagram):
    """``tau_hat`` with both feet flat on the ground, in C++ (see the module docstring).

    Input ports ``plant_state`` (the walker's) and ``desired_acceleration`` (``a*``, actuator
    order); output ``tau`` (actuator order). Equal to ``NominalModel``'s least-squares,
    minimum-norm solve to round-off.

    Parameters
    ----------
    plant : MultibodyPlant
        The walker's nominal (continuous, ground-free) plant, a planar floating base.
    feet : (str, str)
        The two feet's bodies; the tree is rooted at the first.
    contact_offsets : (array_like, array_like)
        Their flat contact frames' origins in the foot frames.
    context : Context, optional
        ``plant``'s context whose body inertias the tree takes; default ``plant``'s default.
    """

    def __init__(self, plant, feet, contact_offsets, context=None):
        super().__init__()
        builder = DiagramBuilder()
        self.tree, state, acceleration, to_actuators = tree_maps(
            builder, plant, feet[0], contact_offsets[0], context)
        torque, rest, self.probe = add_double_support(
            builder, plant, self.tree, feet, contact_offsets, context, state.D(),
            state.get_output_port(), acceleration.get_output_port(), to_actuators)
        builder.ExportInput(state.get_input_port(), "plant_state")
        builder.ConnectInput("plant_state", rest)
        builder.ExportInput(acceleration.get_input_port(), "desired_acceleration")
        builder.ExportOutput(torque, "tau")
        builder.BuildInto(self)


def add_double_support(builder, plant, tree, feet, contact_offsets, context, state_map,
                       tree_state, tree_acceleration, to_actuators, prefix=""):
    """Add the double support's passes to ``builder``, on ``tree`` (``plant`` rooted at the
    first foot's flat contact frame) from the output ports ``tree_state`` (``state_map`` times
    the walker's state) and ``tree_acceleration``.

    Returns
    -------
    tau : OutputPort
        The torques, actuator order (``to_actuators`` maps the tree's generalized forces).
    rest : InputPort
        The walker's state, for the map to the tree's state at rest (connect it).
    probe : MultibodyPlant
        The unit-inertia copy (it must outlive the diagram).
    """
    foot_b, offset_b = feet[1], contact_offsets[1]
    unit = SpatialInertia.MakeFromCentralInertia(1.0, np.asarray(offset_b, float),
                                                 RotationalInertia(1.0, 1.0, 1.0))
    probe = rerooted_plant(plant, feet[0], contact_offsets[0], context, {foot_b: unit},
                           np.zeros(3))
    n, nq = tree.num_velocities(), tree.num_positions()
    root = [tree.GetJointByName(name).velocity_start()
            for name in ("root_x", "root_z", "root_pitch")]
    S_rest = np.array(state_map, dtype=float)
    S_rest[nq:] = 0.0  # the same configuration at rest: J_B^T J_B vdot alone
    rest = builder.AddNamedSystem(f"{prefix}to_tree_state_at_rest", MatrixGain(S_rest))
    pitch_unit = np.zeros(n)
    pitch_unit[root[2]] = 1.0
    pitch = builder.AddNamedSystem(f"{prefix}unit_pitch", ConstantVectorSource(pitch_unit))

    def probe_pass(name, x, vdot):
        system = builder.AddNamedSystem(f"{prefix}{name}", inverse_dynamics(probe))
        builder.Connect(x, system.get_input_port_estimated_state())
        builder.Connect(vdot, system.get_input_port_desired_acceleration())
        return system.get_output_port_generalized_force()

    column = probe_pass("probe_pitch_column", rest.get_output_port(),
                        pitch.get_output_port())  # K e_pitch
    bias = probe_pass("probe_acceleration", tree_state, tree_acceleration)  # J^T c (root rows)
    # s = -(I + K)^-1 J^T c, placed in the root rows of [s; a*].
    col, jtc, vd0 = (sym.MakeVectorVariable(n, name) for name in ("col", "jtc", "vd0"))
    vd = np.array(list(vd0), dtype=object)
    for i, value in zip(root, _solve3(col, jtc, root)):
        vd[i] = -value
    first = builder.AddNamedSystem(f"{prefix}root_acceleration", SymbolicVectorSystem(
        input=np.concatenate([col, jtc, vd0]), output=vd))
    stack = builder.AddNamedSystem(f"{prefix}first_inputs", Multiplexer([n, n, n]))
    for k, port in enumerate((column, bias, tree_acceleration)):
        builder.Connect(port, stack.get_input_port(k))
    builder.Connect(stack.get_output_port(), first.get_input_port())
    dynamics = builder.AddNamedSystem(f"{prefix}inverse_dynamics", inverse_dynamics(tree))
    builder.Connect(tree_state, dynamics.get_input_port_estimated_state())
    builder.Connect(first.get_output_port(), dynamics.get_input_port_desired_acceleration())
    forces = dynamics.get_output_port_generalized_force()
    # w = (I + K)^-1 F_root; J_B^T J_B [w; 0] is the probe at rest under [w; 0].
    force = sym.MakeVectorVariable(n, "F")
    w = np.array([sym.Expression(0.0)] * n, dtype=object)
    for i, value in zip(root, _solve3(col, force, root)):
        w[i] = value
    second = builder.AddNamedSystem(f"{prefix}root_multipliers", SymbolicVectorSystem(
        input=np.concatenate([col, force]), output=w))
    pair = builder.AddNamedSystem(f"{prefix}second_inputs", Multiplexer([n, n]))
    builder.Connect(column, pair.get_input_port(0))
    builder.Connect(forces, pair.get_input_port(1))
    builder.Connect(pair.get_output_port(), second.get_input_port())
    correction = probe_pass("probe_contact_forces", rest.get_output_port(),
                            second.get_output_port())
    # tau = F_joints - (J_B^T J w)_joints, in actuator order.
    both = builder.AddNamedSystem(f"{prefix}forces_and_correction", Multiplexer([n, n]))
    builder.Connect(forces, both.get_input_port(0))
    builder.Connect(correction, both.get_input_port(1))
    torque = builder.AddNamedSystem(f"{prefix}to_actuators", MatrixGain(
        np.hstack([to_actuators, -to_actuators])))
    builder.Connect(both.get_output_port(), torque.get_input_port())
    return torque.get_output_port(), rest.get_input_port(), probe
