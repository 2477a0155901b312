"""Step adjustment from the measured capture point: the NAO steps to catch itself.

After B-Human's ``WalkStepAdjustment`` and Englsberger et al.'s capture-point (DCM) walks:
the capture point ``xi = c + cdot / omega`` (``omega^2 = g / z_c``) relative to the support
feet (:class:`~smclab.systems.com_estimator.ComEstimator`) is compared on the engine's cycle
with the plan's; beyond a dead band the swing foot lands off its planned foothold by the error.

The adjustment is a set of world offsets from the plan, ``a = (a_left, a_right, a_torso)``,
the engine's discrete state. Leg ``f`` gets ``T_f (a_torso - a_f)`` (``T_f`` its rows of the
leg IK's torso Jacobian along the plan, :func:`~smclab.planning.nao.balance.torso_jacobian`):
the joint change that moves its foot by ``a_f`` and the torso by ``a_torso``. Per cycle:

- in single support, with ``tau`` to the planned touch-down, the swing foot's offset moves
  towards ``a_stance + clip(gain * deadband(e) * exp(omega * min(tau, horizon)))`` (the
  error as the pendulum's divergence carries it up to ``horizon`` s ahead) by the share
  ``h / (tau - freeze)`` of the way, so it arrives at touch-down (and stays put over the last
  ``freeze`` s); ``e`` is the
  measured capture point minus the plan's, both relative to the support point, the plan's
  shifted by ``a_torso - a_support``;
- the torso's offset follows the support feet's (``a_support``, their offsets weighted by the
  plan's stance weights) with the time constant ``follow``: after an adjusted step the CoM and
  ZMP reference of the rest of the walk move with the foot that was put down, and the next
  swing foot, with no error left, lands shifted by the same amount.

With no error beyond the dead band every offset stays 0 and the references are the plan's.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.schedule import smoothed_stance
from smclab.planning.nao.speed import FORWARD_REACH, SIDE_REACH
from smclab.systems.com_estimator import ComEstimator

__all__ = ["StepAdjuster", "StepAdjustment", "add_step_adjustment"]


@dataclasses.dataclass(frozen=True)
class StepAdjustment:
    """Gains and limits of the step adjustment (module doc).

    Attributes
    ----------
    gain : float
        Swing-foot offset per m of capture-point error beyond the dead band (> 0).
    dead_band : float
        Capture-point error (m, per axis) the plan tolerates before a step moves.
    follow : float
        Time constant (s, > 0) of the torso's offset following the support feet's.
    freeze : float
        The swing foot's offset is held over this last part of the swing (s, >= 0).
    horizon : float
        How far ahead (s, >= 0) the error is carried by the pendulum's divergence.
    forward_reach : float
        Largest ``|x|`` (m) of the swing foot's landing ahead of or behind the stance foot.
    outward, inward : float
        How much wider (m) than the feet's standing width a landing may be, and narrower.
    blend : float
        The CoM estimator's filter weight ``a`` (``[0, 1)``; > 0 reads the FSRs).
    """

    gain: float = 1.0
    dead_band: float = 0.01
    follow: float = 0.3
    freeze: float = 0.05
    horizon: float = 0.1
    forward_reach: float = FORWARD_REACH
    outward: float = SIDE_REACH
    inward: float = 0.01
    blend: float = 0.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value) and value >= 0):
                raise ValueError(f"step_adjustment.{field.name} must be a finite number >= 0, "
                                 f"got {value!r}")
        for name in ("gain", "follow", "forward_reach"):
            if not getattr(self, name) > 0:
                raise ValueError(f"step_adjustment.{name} must be > 0, got "
                                 f"{getattr(self, name)!r}")
        if not self.blend < 1:
            raise ValueError(f"step_adjustment.blend must be < 1, got {self.blend!r}")


def _landing_table(walk):
    """Per sample: the time of the current swing's touch-down (the sample's own time outside
    a swing) and the swing foot's planned landing relative to the stance foot's (x, y)."""
    times, swing = walk.times, walk.swing
    size = times.size
    land = times.copy()
    relative = np.zeros((size, 2))
    end = size - 1
    for k in range(size - 1, -1, -1):
        if swing[k] == 0:
            end = k
            continue
        if k + 1 < size and swing[k + 1] != swing[k]:
            end = k + 1
        land[k] = times[end]
        feet = (walk.left_sole, walk.right_sole) if swing[k] == 1 else (walk.right_sole,
                                                                        walk.left_sole)
        relative[k] = feet[0][end, :2] - feet[1][end, :2]
    return land, relative


class StepAdjuster(LeafSystem):
    """The step adjustment (module doc) on the engine's cycle.

    Input ``com_state`` (:class:`~smclab.systems.com_estimator.ComEstimator`'s output: the CoM
    and its rate relative to the support point). Output ``correction`` (2n: the legs' joint
    position changes, then zero velocities) and ``offsets`` (6: ``a_left, a_right, a_torso``,
    m, world), both state outputs (C++ copies) updated at ``k period``.

    Parameters
    ----------
    walk : WalkPlan
    settings : StepAdjustment
    period : float
        The engine's cycle (s).
    jacobian : (K, n, 2) ndarray
        :func:`~smclab.planning.nao.balance.torso_jacobian` of ``walk``.
    """

    def __init__(self, walk, settings, period, jacobian):
        super().__init__()
        names = walk.joint_names
        self._n = n = len(names)
        self._settings, self._period = settings, float(period)
        self._omega = math.sqrt(9.81 / walk.com_height)
        self._legs = np.array([[name.startswith(side) for name in names] for side in "LR"],
                              float)
        weights = smoothed_stance(walk.times, walk.swing)
        share = weights / np.maximum(weights.sum(axis=1, keepdims=True), 1e-9)
        support = (share[:, :1] * walk.left_sole[:, :2] + share[:, 1:] * walk.right_sole[:, :2])
        capture = walk.com[:, :2] - support + walk.com_velocity[:, :2] / self._omega
        land, relative = _landing_table(walk)
        self._width = float(walk.left_sole[0, 1] - walk.right_sole[0, 1])
        self._table = np.column_stack([share, capture, land, relative])
        self._jacobian = jacobian
        self._swing = walk.swing
        self._t0, self._dt = float(walk.times[0]), float(walk.times[1] - walk.times[0])
        self._input = self.DeclareVectorInputPort("com_state", 6)
        self._offsets = self.DeclareDiscreteState(6)
        self._correction = self.DeclareDiscreteState(2 * n)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        self.DeclareStateOutputPort("correction", self._correction)
        self.DeclareStateOutputPort("offsets", self._offsets)

    def _clip(self, target, relative, side):
        """``target`` (2,) clipped so that the landing ``relative + target`` is in reach and
        clear of the stance foot (``side``: +1 the left foot swinging, -1 the right)."""
        s = self._settings
        x = min(max(target[0], -s.forward_reach - relative[0]), s.forward_reach - relative[0])
        width = side * relative[1]
        low = min(self._width - s.inward, width)
        high = max(self._width + s.outward, width)
        y = side * (min(max(width + side * target[1], low), high) - width)
        return x, y

    def next_offsets(self, t, com_state, offsets):
        """The offsets (6,) after the cycle at ``t`` from ``offsets`` (6,) and the measured
        ``com_state`` (6,), in numpy."""
        s, h = self._settings, self._period
        k = min(max(int(round((t - self._t0) / self._dt)), 0), self._table.shape[0] - 1)
        row = self._table[k]
        a = np.array(offsets, float).reshape(3, 2)
        support = row[0] * a[0] + row[1] * a[1]
        measured = com_state[:2] + com_state[2:4] / self._omega
        error = measured - (row[2:4] + a[2] - support)
        swing = int(self._swing[k])
        tau = row[4] - t
        if swing and tau > s.freeze + 1e-9:
            band = np.sign(error) * np.maximum(np.abs(error) - s.dead_band, 0.0)
            foot, stance = (0, 1) if swing == 1 else (1, 0)
            growth = math.exp(self._omega * min(tau, s.horizon))
            step = self._clip(s.gain * growth * band, row[5:7], 1.0 if swing == 1 else -1.0)
            wanted = a[stance] + step
            remaining = tau - s.freeze  # the last cycle before the freeze goes all the way
            a[foot] += (wanted - a[foot]) * (1.0 if remaining < h * (1 + 1e-6) else h / remaining)
        a[2] += (support - a[2]) * min(1.0, h / s.follow)
        return a.ravel()

    def correction(self, t, offsets):
        """The legs' joint position changes (n,) for ``offsets`` (6,) at ``t``."""
        k = min(max(int(round((t - self._t0) / self._dt)), 0), self._jacobian.shape[0] - 1)
        a = np.asarray(offsets).reshape(3, 2)
        jacobian = self._jacobian[k]
        return (self._legs[0] * (jacobian @ (a[2] - a[0]))
                + self._legs[1] * (jacobian @ (a[2] - a[1])))

    def _update(self, context, state):
        t = context.get_time()
        offsets = self.next_offsets(t, self._input.Eval(context),
                                    context.get_discrete_state(self._offsets).get_value())
        state.get_mutable_vector(self._offsets).SetFromVector(offsets)
        correction = state.get_mutable_vector(self._correction)
        value = np.zeros(2 * self._n)
        value[:self._n] = self.correction(t + self._period, offsets)  # over the next cycle
        correction.SetFromVector(value)


def add_step_adjustment(builder, walk, settings, plant, period, jacobian):
    """Add the CoM estimator and :class:`StepAdjuster` to ``builder``.

    Returns ``(state, fsr, correction, offsets)``: the estimator's state input port (the
    engine's state), its FSR input port (``None`` unless ``settings.blend`` > 0), and the
    adjuster's ``correction`` and ``offsets`` output ports. The estimator's support weights
    are the plan's stance weights (a ``TrajectorySource``, C++).
    """
    estimator = builder.AddNamedSystem("com_estimator", ComEstimator(
        plant, walk.com_height, period, blend=settings.blend, fsr=settings.blend > 0))
    weights = builder.AddNamedSystem("support_weights", TrajectorySource(
        PiecewisePolynomial.FirstOrderHold(walk.times,
                                           smoothed_stance(walk.times, walk.swing).T)))
    adjuster = builder.AddNamedSystem("step_adjuster",
                                      StepAdjuster(walk, settings, period, jacobian))
    builder.Connect(weights.get_output_port(), estimator.GetInputPort("support"))
    builder.Connect(estimator.get_output_port(), adjuster.get_input_port())
    fsr = estimator.GetInputPort("fsr") if estimator.HasInputPort("fsr") else None
    return (estimator.GetInputPort("state"), fsr, adjuster.GetOutputPort("correction"),
            adjuster.GetOutputPort("offsets"))
