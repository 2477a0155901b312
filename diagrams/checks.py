"""Checks of what the public entry points pass on to Drake: a bad value is a ``ValueError``
naming the argument, never a Drake assertion (which aborts the whole process)."""

import numbers

import numpy as np

from smclab.diagrams.robots import get_robot
from smclab.diagrams.robots.base import Robot

__all__ = ["check_choice", "check_duration", "check_level", "check_mass_error", "check_period",
           "check_robot", "check_seed", "seconds"]


def check_robot(robot):
    """A :class:`Robot` from its name or itself."""
    if isinstance(robot, str):
        return get_robot(robot)
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a robot's name or a Robot, got {type(robot).__name__}")
    return robot


def seconds(name, value):
    """``value`` as a float, or ``ValueError`` naming ``name``."""
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of seconds, got {value!r}") from None


def check_seed(seed):
    """``seed`` as an ``int >= 0``."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    return int(seed)


def check_level(percent):
    """A disturbance percentage (``None``: none) as a float >= 0."""
    if percent is None:
        return None
    try:
        level = float(percent)
    except (TypeError, ValueError):
        level = float("nan")
    if not np.isfinite(level) or level < 0:
        raise ValueError(f"disturbance must be a percentage >= 0, got {percent!r}")
    return level


def check_choice(name, value, valid):
    """``value`` if it is one of ``valid``, else ``ValueError`` listing them."""
    if value not in valid:
        raise ValueError(f"{name} must be one of {', '.join(valid)}, got {value!r}")
    return value


def check_duration(robot, duration):
    """A run's duration: the robot's default, or a number in ``(0, robot.max_duration]``."""
    duration = robot.default_duration if duration is None else seconds("duration", duration)
    if not (np.isfinite(duration) and 0 < duration <= robot.max_duration):
        raise ValueError(f"duration must be > 0 and at most {robot.max_duration:g} s for "
                         f"{robot.name} (plans and logs are allocated up front), got "
                         f"{duration:g} s")
    return duration


def check_period(period, duration):
    """A controller period in ``(0, duration]``."""
    period = seconds("period", period)
    if not (np.isfinite(period) and 0 < period <= duration):
        raise ValueError(f"period must be > 0 and at most the duration ({duration:g} s), got "
                         f"{period!r}")
    return period


def check_mass_error(error):
    """The nominal model's relative mass error, finite and > -1."""
    try:
        error = float(error)
    except (TypeError, ValueError):
        error = float("nan")
    if not (np.isfinite(error) and error > -1):
        raise ValueError(f"model_mass_error must be finite and > -1, got {error!r}")
    return error
