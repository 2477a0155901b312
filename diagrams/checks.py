"""Checks of what the public entry points pass on to Drake: a bad value is a ``ValueError``
naming the argument, never a Drake assertion (which aborts the whole process)."""

import numbers

import numpy as np

from smclab.diagrams.robots import get_robot
from smclab.diagrams.robots.base import Robot

__all__ = ["check_level", "check_robot", "check_seed", "seconds"]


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
