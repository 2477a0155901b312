"""A :class:`~smclab.systems.ball_kick.BallKick`'s hits as generalized forces, all in C++.

:class:`FloatingBaseKick` (a floating base body) and :class:`BodyPointKick` (any body of a
fixed-base plant, through ``J(q)^T f``) map the kicks' world force, a ``TrajectorySource`` of
each pulse's mean over the plant's step, to the plant's ``applied_generalized_force``.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.multibody.tree import BodyIndex, JacobianWrtVariable
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["BodyPointKick", "FloatingBaseKick"]


class FloatingBaseKick(Diagram):
    """A :class:`~smclab.systems.ball_kick.BallKick`'s hits on a floating base body, all C++: a
    ``TrajectorySource`` of the world force (its value at each plant step is the pulse's mean
    over that step, as ``BallKick`` gives it) and a ``SymbolicVectorSystem`` mapping it to the
    plant's generalized forces, ``[p_W x f; f]`` on the base's velocities (angular, then
    translational, world frame) with ``p_W = R_WB(q) p_B`` from the base's quaternion.

    Input port ``state`` (the plant's); output ports ``generalized_force`` (for the plant's
    ``applied_generalized_force`` input) and ``force`` (3, the world force, for logging).

    Parameters
    ----------
    plant : MultibodyPlant
        Discrete (the pulse is averaged over its step).
    kick : BallKick or sequence of BallKick
        The hits (their body must be the plant's floating base body); several kicks share
        one body and point and add their forces.

    Raises
    ------
    ValueError
        For a continuous plant or a struck body that is not a floating base.
    """

    def __init__(self, plant, kick):
        super().__init__()
        kicks = _check_kicks(plant, kick, "FloatingBaseKick")
        body = plant.get_body(kicks[0].body_index)
        if not body.is_floating_base_body():
            raise ValueError(f"FloatingBaseKick: body {body.name()!r} is not a floating base "
                             "(use BallKick)")
        self.kick = kick
        kick = kicks[0]
        builder = DiagramBuilder()
        nq, nv = plant.num_positions(), plant.num_velocities()
        x = sym.MakeVectorVariable(nq + nv, "x")
        f = sym.MakeVectorVariable(3, "f")
        start = body.floating_positions_start()
        w, qx, qy, qz = x[start:start + 4]
        norm = w * w + qx * qx + qy * qy + qz * qz  # R of the normalised quaternion
        R = np.array([[w * w + qx * qx - qy * qy - qz * qz, 2 * (qx * qy - w * qz),
                       2 * (qx * qz + w * qy)],
                      [2 * (qx * qy + w * qz), w * w - qx * qx + qy * qy - qz * qz,
                       2 * (qy * qz - w * qx)],
                      [2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx),
                       w * w - qx * qx - qy * qy + qz * qz]], dtype=object)
        with np.errstate(all="ignore"):  # object arrays of expressions: numpy's flags are moot
            p = (R / norm).dot(kick.point)
        torque = [p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2],
                  p[0] * f[1] - p[1] * f[0]]
        tau = np.full(nv, sym.Expression(0.0), dtype=object)
        v0 = body.floating_velocities_start_in_v()
        tau[v0:v0 + 3], tau[v0 + 3:v0 + 6] = torque, f
        _build_kick(builder, self, kicks, x, f, tau, plant.time_step())


class BodyPointKick(Diagram):
    """A :class:`~smclab.systems.ball_kick.BallKick`'s hits on any body of a discrete plant, all
    C++: a ``TrajectorySource`` of the world force ``f`` (as :class:`FloatingBaseKick` makes it)
    and a ``SymbolicVectorSystem`` of the generalized force ``J(q)^T f``, where ``J`` is the
    translational Jacobian (with respect to v) of the kick's point, computed once on the plant's
    symbolic form. For a fixed-base arm this is the joint torque of a force at the end-effector.

    Input port ``state`` (the plant's); output ports ``generalized_force`` and ``force`` (3).

    Parameters
    ----------
    plant : MultibodyPlant
        Discrete, with no quaternion floating joint (use :class:`FloatingBaseKick` there).
    kick : BallKick or sequence of BallKick
        The hits, sharing one body and point.
    """

    def __init__(self, plant, kick):
        super().__init__()
        kicks = _check_kicks(plant, kick, "BodyPointKick")
        if any(plant.get_body(BodyIndex(i)).is_floating_base_body()
               for i in range(plant.num_bodies())):
            raise ValueError("BodyPointKick: the plant has a floating base (use "
                             "FloatingBaseKick)")
        self.kick = kick
        nq, nv = plant.num_positions(), plant.num_velocities()
        x = sym.MakeVectorVariable(nq + nv, "x")
        f = sym.MakeVectorVariable(3, "f")
        symbolic = plant.ToSymbolic()
        context = symbolic.CreateDefaultContext()
        symbolic.SetPositions(context, x[:nq])
        J = symbolic.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV,
            symbolic.get_body(kicks[0].body_index).body_frame(), kicks[0].point,
            symbolic.world_frame(), symbolic.world_frame())
        with np.errstate(all="ignore"):  # object arrays of expressions
            tau = J.T.dot(f)
        # Between the pushes (all but a few steps) f = 0: the if-then-else evaluates only its
        # condition there, not J(q), whose expression tree is large on a 6-DOF arm.
        pushing = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] > 0
        tau = np.array([sym.if_then_else(pushing, e, sym.Expression(0.0)) for e in tau],
                       dtype=object)
        _build_kick(DiagramBuilder(), self, kicks, x, f, tau, plant.time_step())


def _check_kicks(plant, kick, name):
    """The kicks (a list) of ``kick``, checked: a discrete plant, sampled at its step, one
    body and point."""
    kicks = list(kick) if isinstance(kick, (list, tuple)) else [kick]
    h = plant.time_step()
    if not h > 0:
        raise ValueError(f"{name} needs a discrete plant (the pulse is averaged over each "
                         "step)")
    if not kicks:
        raise ValueError(f"{name} needs at least one kick")
    for one in kicks:
        if one.sample_period != h:
            raise ValueError(f"the kick's sample_period ({one.sample_period!r} s) must be the "
                             f"plant's time step ({h} s)")
        if one.body_index != kicks[0].body_index or not np.array_equal(one.point,
                                                                        kicks[0].point):
            raise ValueError(f"{name}: every kick must strike one body at one point")
    return kicks


def _build_kick(builder, diagram, kicks, x, f, tau, h):
    """Build into ``diagram``: the kicks' force source, the map ``[x; f] -> tau`` (C++
    ``SymbolicVectorSystem``), ports ``state``, ``generalized_force`` and ``force``."""
    force = builder.AddNamedSystem("kick_force", TrajectorySource(_pulse_profile(kicks, h)))
    to_plant = builder.AddNamedSystem("kick_to_generalized_force", SymbolicVectorSystem(
        state=[], input=np.concatenate([x, f]),
        output=np.array([e if isinstance(e, sym.Expression) else sym.Expression(e)
                         for e in tau], dtype=object), time_period=0.0))
    mux = builder.AddNamedSystem("state_and_force", Multiplexer([len(x), 3]))
    builder.Connect(force.get_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), to_plant.get_input_port())
    builder.ExportInput(mux.get_input_port(0), "state")
    builder.ExportOutput(to_plant.get_output_port(), "generalized_force")
    builder.ExportOutput(force.get_output_port(), "force")
    builder.BuildInto(diagram)


def _pulse_profile(kicks, h):
    """The world force of ``kicks`` (a BallKick or a list) as a zero-order-hold trajectory:
    the sum of each ``kick.magnitude(t_k)`` along its direction on ``[t_k - h/2, t_k + h/2)``
    around each plant step ``t_k = k h`` of a hit, zero elsewhere (the half-step margins make
    the value at a step independent of how the simulator rounds its time)."""
    kicks = list(kicks) if isinstance(kicks, (list, tuple)) else [kicks]
    steps = sorted({k for kick in kicks for begin, end, _ in kick._windows
                    for k in range(max(int(np.floor(begin / h)) - 1, 1),
                                   int(np.ceil(end / h)) + 2)})
    breaks, values = [0.0], [np.zeros(3)]
    for k in steps:
        if not np.isclose(breaks[-1], (k - 0.5) * h, rtol=0, atol=h / 4):
            breaks.append((k - 0.5) * h)  # after a gap: the zero segment ends here
            values.append(np.zeros(3))
        values[-1] = sum((kick.magnitude(k * h) * kick.direction for kick in kicks),
                         np.zeros(3))
        breaks.append((k + 0.5) * h)
        values.append(np.zeros(3))
    breaks.append(breaks[-1] + 1.0)
    values.append(np.zeros(3))
    return PiecewisePolynomial.ZeroOrderHold(breaks, np.column_stack(values))
