"""Ball hits on one body: half-sine force pulses, as Drake's externally applied spatial forces.

:class:`BallKick` sizes each hit from the ball's mass, speed and restitution; the C++ forms of
its hits on the plant's generalized forces are :mod:`~smclab.systems.kick_forces`'.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

__all__ = ["BallKick"]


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
