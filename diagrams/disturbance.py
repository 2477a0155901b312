"""A scenario's disturbance as data: the robot's default, the paper's percent, or physical.

:func:`~smclab.diagrams.resolve.resolve` keeps the disturbance as given; the robot makes a
:class:`RobotDefault` or :class:`Percent` physical on the built plan
(``Robot.resolve_disturbance``), so a resolved scenario holds one of :data:`PHYSICAL` or
``None``.
"""

import dataclasses

import numpy as np

__all__ = ["PHYSICAL", "BallKicks", "Disturbance", "MultiSineTorque", "Percent", "Pushes",
           "RobotDefault", "SineTorque", "check_pushes"]


@dataclasses.dataclass
class RobotDefault:
    """The robot's own default disturbance (the arm paper's ``tau_d``; the exo: none; the
    NAO: its ball kicks in the ``kicks`` plan)."""


@dataclasses.dataclass
class Percent:
    """A disturbance as the robot's paper sizes it: ``percent`` of the arm paper's ``tau_d``,
    of each exo joint's peak nominal torque along the plan, of the NAO's ball speed.
    :func:`resolve` turns it into the physical disturbance."""

    percent: float = 100.0


@dataclasses.dataclass
class SineTorque:
    """``tau_d,i(t) = amplitude_i sin(frequency_i t + phase_i)`` on each actuated joint."""

    amplitude: list[float] = dataclasses.field(default_factory=list)  # N m
    frequency: list[float] = dataclasses.field(default_factory=list)  # rad/s
    phase: list[float] = dataclasses.field(default_factory=list)  # rad


@dataclasses.dataclass
class MultiSineTorque:
    """Per joint, ``terms`` sines whose amplitudes sum to ``amplitude_i``; their weights,
    frequencies (0.5-3 Hz) and phases are drawn from the scenario's seed."""

    amplitude: list[float] = dataclasses.field(default_factory=list)  # N m
    terms: int = 3


@dataclasses.dataclass
class BallKicks:
    """A ball hitting ``body`` at ``times``: impulse ``ball_mass (1 + restitution) speed``
    as a half-sine force over ``duration``, along ``direction`` at ``point`` (body frame)."""

    times: list[float] = dataclasses.field(default_factory=list)  # s
    ball_mass: float = 0.45  # kg
    speed: float = 1.5  # m/s
    restitution: float = 0.5
    duration: float = 0.01  # s
    body: str = "torso"
    point: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m
    direction: list[float] = dataclasses.field(default_factory=lambda: [1.0, 0.0, 0.0])


Disturbance = RobotDefault | Percent | SineTorque | MultiSineTorque | BallKicks | None
#: The physical disturbances a resolved scenario holds (or ``None``).
PHYSICAL = (SineTorque, MultiSineTorque, BallKicks)


@dataclasses.dataclass
class Pushes:
    """``count`` pushes on ``body``, each an impulse of ``impulse`` N s as a half-sine force
    over ``duration`` s at ``point`` (body frame). Their start times are drawn uniformly in
    ``[start, end]`` (s) and their directions uniformly on the unit circle normal to
    ``normal`` (world), both from the scenario's seed. ``body`` ``""``: the robot's push body
    (a walker's base body, an arm's last link)."""

    count: int = 1
    impulse: float = 1.0  # N s
    duration: float = 0.05  # s
    start: float = 1.0  # s
    end: float = 1.0  # s
    body: str = ""
    point: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m
    normal: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 1.0])


def check_pushes(pushes):
    """``pushes`` (``Pushes`` or ``None``): a count >= 1, an impulse and a duration > 0,
    ``0 <= start <= end``, a finite point and a non-zero normal (3 each)."""
    if pushes is None:
        return None
    if isinstance(pushes.count, bool) or not isinstance(pushes.count, int) or pushes.count < 1:
        raise ValueError(f"pushes.count must be an integer >= 1, got {pushes.count!r}")
    for name in ("impulse", "duration"):
        value = getattr(pushes, name)
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"pushes.{name} must be finite and > 0, got {value!r}")
    if not (np.isfinite(pushes.start) and np.isfinite(pushes.end)
            and 0 <= pushes.start <= pushes.end):
        raise ValueError(f"pushes.start and pushes.end must satisfy 0 <= start <= end (s), "
                         f"got {pushes.start!r}, {pushes.end!r}")
    point, normal = list(pushes.point), list(pushes.normal)
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)
               for v in point + normal):
        raise ValueError("pushes.point and pushes.normal must be finite numbers")
    if len(point) != 3 or len(normal) != 3 or not np.any(normal):
        raise ValueError("pushes.point must be 3 numbers (m) and pushes.normal a non-zero "
                         "3-vector")
    return pushes
