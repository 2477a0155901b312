"""Joint-torque disturbances.

The papers write the disturbance on the left of the dynamics, ``M qdd + C v + G + tau_d = tau``
(arm paper eq. 1), so the force the plant receives is ``-tau_d``. Every source here outputs both
``disturbance`` (``tau_d``, for logging) and ``generalized_force`` (``-tau_d``, for the plant's
``applied_generalized_force`` port).
"""

import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex, JacobianWrtVariable
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    Gain,
    Multiplexer,
    Sine,
    SymbolicVectorSystem,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["BallKick", "BodyPointKick", "FloatingBaseKick", "SineDisturbance",
           "arm_paper_disturbance"]


class SineDisturbance(Diagram):
    """``tau_d,j(t) = sum_k a_kj sin(w_kj t + phi_kj)``, built from Drake's C++ ``Sine``.

    Parameters
    ----------
    amplitudes, frequencies, phases : array_like
        Shape ``(n,)`` for one sine per joint or ``(K, n)`` for a sum of ``K`` sines per joint;
        amplitudes in N m, frequencies in rad/s, phases in rad.
    """

    def __init__(self, amplitudes, frequencies, phases):
        super().__init__()
        terms = []
        for name, value in (("amplitudes", amplitudes), ("frequencies", frequencies),
                            ("phases", phases)):
            array = np.asarray(value, dtype=float)
            if array.ndim == 1:
                array = array[np.newaxis, :]
            if array.ndim != 2 or array.size == 0:
                raise ValueError(f"{name} must have shape (n,) or (K, n), got {array.shape}")
            if not np.all(np.isfinite(array)):
                raise ValueError(f"{name} must be finite")
            terms.append(array)
        if not (terms[0].shape == terms[1].shape == terms[2].shape):
            raise ValueError(f"amplitudes, frequencies and phases must have one shape, got "
                             f"{terms[0].shape}, {terms[1].shape}, {terms[2].shape}")
        self.amplitudes, self.frequencies, self.phases = terms
        num_terms, n = self.amplitudes.shape
        self.num_joints = n
        builder = DiagramBuilder()
        sines = [builder.AddNamedSystem(
            f"sine{k}", Sine(self.amplitudes[k], self.frequencies[k], self.phases[k]))
            for k in range(num_terms)]
        total = sines[0].get_output_port(0)
        if num_terms > 1:  # (one sine is its own sum: no adder to evaluate every step)
            adder = builder.AddNamedSystem("sum", Adder(num_terms, n))
            for k, sine in enumerate(sines):
                builder.Connect(sine.get_output_port(0), adder.get_input_port(k))
            total = adder.get_output_port()
        negate = builder.AddNamedSystem("negate", Gain(-1.0, n))
        builder.Connect(total, negate.get_input_port())
        builder.ExportOutput(total, "disturbance")
        builder.ExportOutput(negate.get_output_port(), "generalized_force")
        builder.BuildInto(self)

    def value(self, t):
        """``tau_d(t)`` in closed form (for tests and plots)."""
        t = np.asarray(t, dtype=float)[..., np.newaxis, np.newaxis]
        return np.sum(self.amplitudes * np.sin(self.frequencies * t + self.phases), axis=-2)


def arm_paper_disturbance(scale=1.0):
    """``tau_d = scale * [0.2 sin 2t, 0.1 cos 2t, 0.1 sin t]`` N m (arm paper, section 5)."""
    scale = float(scale)
    if not np.isfinite(scale) or scale < 0:
        raise ValueError(f"disturbance scale must be finite and >= 0, got {scale!r}")
    return SineDisturbance(amplitudes=scale * np.array([0.2, 0.1, 0.1]),
                           frequencies=[2.0, 2.0, 1.0],
                           phases=[0.0, np.pi / 2, 0.0])  # arm paper, section 5


class BallKick(LeafSystem):
    """Ball hits on one body: half-sine force pulses applied as ``ExternallyAppliedSpatialForce``.

    A ball of mass ``m`` arriving at ``speed`` and bouncing off a much heavier body with
    coefficient of ``restitution`` e leaves the impulse ``J = m (1 + e) speed`` (NAO paper,
    section 5: a 450 g ball, hits at t = 4 s and 10 s). Each hit is the pulse
    ``F(t) = (pi J / 2T) sin(pi (t - t_hit) / T)`` over the contact time ``T``, along
    ``direction`` (world), at ``point`` of ``body`` (body frame), so ``integral F dt = J``.

    With ``sample_period`` h, the output at ``t`` is the pulse's mean over ``[t, t + h)``, so a
    discrete plant stepping at h (which holds its input over each step) receives exactly ``J``.

    Output ports ``spatial_forces`` (list of ``ExternallyAppliedSpatialForce``, for the plant's
    ``applied_spatial_force`` input) and ``force`` (3, the world force, for logging). The plant
    evaluates them every step, so they are cheap: outside the hits (all but a few steps) one
    time comparison returns a prebuilt zero force; within a hit only the force value of a
    prebuilt object is set.

    Parameters
    ----------
    body_index : BodyIndex
        The struck body.
    point : array_like, shape (3,)
        Contact point in the body's frame (m).
    direction : array_like, shape (3,)
        Direction of the force in world (normalised here).
    times : sequence of float
        Start of each contact (s).
    ball_mass, speed, restitution, duration : float
        kg, m/s, 0..1, s.
    sample_period : float, optional
        Average over each plant step of this length (s); ``None``: the pulse's point value.
    """

    def __init__(self, body_index, point, direction, times, *, ball_mass=0.45, speed=1.5,
                 restitution=0.5, duration=0.01, sample_period=None):
        super().__init__()
        direction = np.asarray(direction, dtype=float)
        if direction.shape != (3,) or not np.all(np.isfinite(direction)) or \
                np.linalg.norm(direction) == 0:
            raise ValueError(f"direction must be a non-zero 3-vector, got {direction!r}")
        point = np.asarray(point, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ValueError(f"point must be a finite 3-vector, got {point!r}")
        for name, value in (("ball_mass", ball_mass), ("speed", speed), ("duration", duration)):
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if not 0 <= restitution <= 1:
            raise ValueError(f"restitution must lie in [0, 1], got {restitution!r}")
        if sample_period is not None and not sample_period > 0:
            raise ValueError(f"sample_period must be > 0 s, got {sample_period!r}")
        self.body_index = body_index
        self.point = point
        self.direction = direction / np.linalg.norm(direction)
        self.times = tuple(float(t) for t in times)
        self.ball_mass, self.speed = float(ball_mass), float(speed)
        self.restitution, self.duration = float(restitution), float(duration)
        self.sample_period = None if sample_period is None else float(sample_period)
        # Per hit, the times at which the output is non-zero: the pulse itself, or with
        # sampling every step [t, t + h) that overlaps it, i.e. start - h < t <= start + T.
        lead = 0.0 if self.sample_period is None else self.sample_period
        self._windows = tuple((start - lead, start + self.duration, start)
                              for start in self.times)
        self._span = ((min(w[0] for w in self._windows), max(w[1] for w in self._windows))
                      if self._windows else (np.inf, -np.inf))
        self._peak = np.pi * self.impulse / (2 * self.duration)
        # Prebuilt outputs: outside the hits the plant gets the same zero force every step;
        # during a hit only the force value of one prebuilt object changes.
        self._zero = np.zeros(3)
        idle = ExternallyAppliedSpatialForce()
        idle.body_index, idle.p_BoBq_B = body_index, point
        idle.F_Bq_W = SpatialForce(self._zero, self._zero)
        self._idle = [idle]
        self._hit_force = ExternallyAppliedSpatialForce()
        self._hit_force.body_index, self._hit_force.p_BoBq_B = body_index, point
        self._hit = [self._hit_force]
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make(list(self._idle)),
            self._calc_spatial_forces)
        self.DeclareVectorOutputPort("force", 3, self._calc_force)

    @property
    def impulse(self):
        """``J = m (1 + e) v`` (N s), per hit."""
        return self.ball_mass * (1.0 + self.restitution) * self.speed

    def _cumulative(self, s):
        """``integral_0^s`` of one pulse's magnitude."""
        s = min(max(s, 0.0), self.duration)
        return 0.5 * self.impulse * (1.0 - math.cos(math.pi * s / self.duration))

    def magnitude(self, t):
        """Force magnitude (N) at ``t``: the pulse value, or its mean over one sample period."""
        low, high = self._span
        if t < low or t > high:
            return 0.0  # the fast path: every plant step before, between or after the hits
        total = 0.0
        for begin, end, start in self._windows:
            s = t - start
            if self.sample_period is None:
                if begin <= t <= end:
                    total += self._peak * math.sin(math.pi * s / self.duration)
            elif begin < t <= end:
                h = self.sample_period
                total += (self._cumulative(s + h) - self._cumulative(s)) / h
        return total

    def _calc_force(self, context, output):
        magnitude = self.magnitude(context.get_time())
        if magnitude == 0.0:
            output.SetZero()
        else:
            output.SetFromVector(magnitude * self.direction)

    def _calc_spatial_forces(self, context, output):
        magnitude = self.magnitude(context.get_time())
        if magnitude == 0.0:
            output.set_value(self._idle)
            return
        self._hit_force.F_Bq_W = SpatialForce(self._zero, magnitude * self.direction)
        output.set_value(self._hit)


class FloatingBaseKick(Diagram):
    """:class:`BallKick`'s hits on a floating base body, all C++: a ``TrajectorySource`` of the
    world force (its value at each plant step is the pulse's mean over that step, as
    ``BallKick`` gives it) and a ``SymbolicVectorSystem`` mapping it to the plant's generalized
    forces, ``[p_W x f; f]`` on the base's velocities (angular, then translational, world
    frame) with ``p_W = R_WB(q) p_B`` from the base's quaternion.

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
    """:class:`BallKick`'s hits on any body of a discrete plant, all C++: a ``TrajectorySource``
    of the world force ``f`` (as :class:`FloatingBaseKick` makes it) and a
    ``SymbolicVectorSystem`` of the generalized force ``J(q)^T f``, where ``J`` is the
    translational Jacobian (with respect to v) of the kick's point, computed once on the
    plant's symbolic form. For a fixed-base arm this is the joint torque of a force at the
    end-effector.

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
