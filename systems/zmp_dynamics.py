"""The multibody ZMP through the floating base's inverse dynamics, with no Python per sample.

For a walker whose only external forces besides gravity are ground contacts (and pushes), the
unactuated (floating-base) rows of the inverse dynamics ``M vdot + C v - tau_g`` are the
generalized force of the external wrench: ``tau_u = J_u^T F``, with ``F = (tau_B, f)`` the
wrench on the robot at the base body's origin and ``J_u`` the base velocities' Jacobian of that
point. Moved to the world origin (``tau_O = tau_B + p_B x f``), the point of the ground plane
about which ``F`` has no horizontal moment is

``x_zmp = -tau_O,y / f_z``,  ``y_zmp = tau_O,x / f_z``.

This is the multibody ZMP of :func:`~smclab.systems.zmp.zmp_from_accelerations` (the exo
paper's eq. 5) rearranged by Newton and Euler: the rate of the robot's momentum equals gravity
plus ``F``.
``InverseDynamicsZmp`` is a diagram of Drake's C++ ``InverseDynamics`` and a
``SymbolicVectorSystem`` holding the formula above, so a sample costs no Python;
``tests/test_zmp_dynamics.py`` checks it against ``zmp_from_accelerations`` to round-off. A planar
(sagittal) walker's base has no lateral rows: its ``y_zmp`` is 0.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.symbolic import Expression, MakeVectorVariable, if_then_else
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

__all__ = ["InverseDynamicsZmp", "ground_point", "zmp_expressions"]


class InverseDynamicsZmp(Diagram):
    """The multibody ZMP of ``plant`` from its floating base's inverse dynamics (C++ only).

    Input ports ``state`` and ``generalized_acceleration`` (the plant's outputs of those names);
    output ``zmp`` (2: world x, y), the point of the ground plane ``z = rise x``
    (:func:`ground_point`). In flight (no upward external force) the output is ``+inf``:
    Drake's symbolic expressions cannot hold a NaN, so readers treat a non-finite ZMP as
    undefined (``smclab.diagrams.collect`` stores NaN).

    Parameters
    ----------
    plant : MultibodyPlant
        Finalized, gravity along -z, with unactuated base velocities (a walker) whose base
        Jacobian is constant and whose base origin is linear in the positions (the NAO's
        quaternion joint, the exo's prismatic-prismatic-revolute chain).
    rise : float
        The ground plane's slope along +x, ``tan`` of its angle (0: flat ground).

    Raises
    ------
    ValueError
        For a fixed base, gravity not along -z, or a base this closed form does not cover (use
        ``smclab.systems.zmp.zmp_from_accelerations`` there).
    """

    def __init__(self, plant, rise=0.0):
        super().__init__()
        nq, nv = plant.num_positions(), plant.num_velocities()
        # The formula, as expressions of [generalized force (nv), state (nq + nv)].
        w = MakeVectorVariable(nv + nq + nv, "w")
        zmp = zmp_expressions(plant, w[:nv], w[nv:nv + nq], rise)
        builder = DiagramBuilder()
        dynamics = builder.AddNamedSystem("inverse_dynamics", InverseDynamics(
            plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics))
        mux = builder.AddNamedSystem("force_and_state", Multiplexer([nv, nq + nv]))
        formula = builder.AddNamedSystem("zmp_formula", SymbolicVectorSystem(
            state=[], input=w, output=zmp, time_period=0.0))
        builder.Connect(dynamics.get_output_port_generalized_force(), mux.get_input_port(0))
        builder.Connect(mux.get_output_port(), formula.get_input_port())
        builder.ExportInput(dynamics.get_input_port_estimated_state(), "state")
        builder.ConnectInput("state", mux.get_input_port(1))
        builder.ExportInput(dynamics.get_input_port_desired_acceleration(),
                            "generalized_acceleration")
        builder.ExportOutput(formula.get_output_port(), "zmp")
        builder.BuildInto(self)


def zmp_expressions(plant, force, q, rise=0.0):
    """The ZMP ``[x, y]`` (:class:`InverseDynamicsZmp`'s output) as expressions of the
    inverse dynamics' generalized ``force`` (nv variables) and the positions ``q`` (nq).

    Raises
    ------
    ValueError
        As :class:`InverseDynamicsZmp`.
    """
    g = np.asarray(plant.gravity_field().gravity_vector())
    if not (g[0] == 0 and g[1] == 0 and g[2] < 0):
        raise ValueError(f"the ZMP needs gravity along -z, got {g.tolist()}")
    base, u = _floating_base(plant)
    pinv, A, b = _base_maps(plant, base, u)
    weight = -g[2] * plant.CalcTotalMass(plant.CreateDefaultContext())
    return ground_point(_linear(pinv, np.asarray(force)[u]), _linear(A, q, b), weight,
                        float(rise))


def ground_point(F, p, weight, rise=0.0):
    """``[x, y]`` (expressions) of the point of the ground plane ``z = rise x`` about which
    the wrench ``F = (tau, f)`` at the point ``p`` has no moment along the plane; ``+inf``
    unless the force across the plane, ``f_z - rise f_x``, exceeds ``1e-9 weight``.

    With the point ``(x, y, rise x)`` and the wrench moved to the world origin (``tau_O``),
    the moment about the point along the plane's tangents ``(0, 1, 0)`` and ``(1, 0, rise)``
    vanishes at ``x = -tau_Oy / n`` and ``y = (tau_Ox + rise tau_Oz) / n``, ``n = f_z - rise
    f_x``; on flat ground (``rise = 0``) the point of ``z = 0`` with no horizontal moment.
    """
    f = F[3:]
    tau_x = F[0] + p[1] * f[2] - p[2] * f[1]  # moved to the world origin: tau + p x f
    tau_y = F[1] + p[2] * f[0] - p[0] * f[2]
    inf = Expression(np.inf)
    if rise == 0.0:
        loaded = f[2] > 1e-9 * weight
        return [if_then_else(loaded, -tau_y / f[2], inf),
                if_then_else(loaded, tau_x / f[2], inf)]
    tau_z = F[2] + p[0] * f[1] - p[1] * f[0]
    across = f[2] - rise * f[0]
    loaded = across > 1e-9 * weight
    return [if_then_else(loaded, -tau_y / across, inf),
            if_then_else(loaded, (tau_x + rise * tau_z) / across, inf)]


def _linear(M, x, c=None):
    """``M x + c`` as expressions, from the non-zero entries only (short expression trees)."""
    c = np.zeros(M.shape[0]) if c is None else c
    return [sum((float(M[i, k]) * x[k] for k in np.flatnonzero(np.abs(M[i]) > 1e-15)),
                Expression(float(c[i]))) for i in range(M.shape[0])]


def _base_maps(plant, base, u, trials=3):
    """``(pinv(J_u^T), A, b)``: the wrench from the base's generalized forces and the base
    origin ``p_B = A q + b``, checked constant (and linear) over random configurations."""
    context = plant.CreateDefaultContext()
    q0 = plant.GetPositions(context)
    rng = np.random.default_rng(0)

    def sample(q):
        plant.SetPositions(context, q)
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV,
                                              base.body_frame(), np.zeros(3),
                                              plant.world_frame(), plant.world_frame())
        return J[:, u], plant.EvalBodyPoseInWorld(context, base).translation()

    J0, p0 = sample(q0)
    A = np.empty((3, q0.size))
    for k in range(q0.size):  # p_B is linear for the bases covered: one-sided steps are exact
        step = np.zeros(q0.size)
        step[k] = 1.0
        A[:, k] = sample(q0 + step)[1] - p0
    b = p0 - A.dot(q0)
    for _ in range(trials):
        q = q0 + rng.uniform(-0.5, 0.5, q0.size)
        plant.SetPositions(context, q)
        q = plant.GetPositions(context)  # a quaternion comes back normalised
        J, p = sample(q)
        if not (np.allclose(J, J0, atol=1e-12) and np.allclose(p, A.dot(q) + b, atol=1e-9)):
            raise ValueError(f"base {base.name()!r}: its Jacobian is not constant or its origin "
                             "not linear in q; use smclab.systems.zmp.zmp_from_accelerations")
    return np.linalg.pinv(J0.T), A, b


def _floating_base(plant):
    """``(base body, its velocity indices)``: the chain of unactuated joints from the world,
    through massless links, to the first body with mass (the NAO's quaternion joint to its
    torso; the exo's prismatic x, prismatic z and pitch joints to its trunk).

    Raises
    ------
    ValueError
        When no unactuated joint leaves the world (a fixed base).
    """
    context = plant.CreateDefaultContext()
    actuated = {int(plant.get_joint_actuator(a).joint().index())
                for a in plant.GetJointActuatorIndices()}
    joints = [plant.get_joint(j) for j in plant.GetJointIndices()]
    body, velocities = plant.world_body(), []
    while True:
        step = next((j for j in joints if j.parent_body().index() == body.index()
                     and int(j.index()) not in actuated and j.num_velocities() > 0), None)
        if step is None:
            break
        velocities.extend(range(step.velocity_start(),
                                step.velocity_start() + step.num_velocities()))
        body = step.child_body()
        if body.CalcSpatialInertiaInBodyFrame(context).get_mass() > 0:
            break
    if not velocities:
        raise ValueError("the inverse-dynamics ZMP needs a floating (unactuated) base")
    return body, np.array(velocities)
