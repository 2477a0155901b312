"""A law's search box on a robot: its gains class's ``BOUNDS``, with the robot's own box
(``robot.yaml`` ``tuning: bounds: {LAW: {GAIN: [low, high]}}``) in their place where it
names them.

The gains classes' boxes are their papers' (the arm paper's Table 2); a robot whose defaults
lie outside them (the exo's twisting near its 250-300 N m effort limits) states its own box,
so a search from its defaults starts inside it.
"""

import numpy as np

from smclab.systems.controllers.registry import get_law, laws

__all__ = ["check_robot_bounds", "search_bounds"]


def check_robot_bounds(robot):
    """``ValueError`` naming the robot, law and gain of a box in ``robot.yaml``'s
    ``tuning.bounds`` that names an unregistered law or a gain its gains class has no box
    for (its shape is checked when the file is read)."""
    for law, gains in robot.data.tuning.bounds.items():
        if law not in laws():
            raise ValueError(f"{robot.name} robot.yaml: tuning.bounds names unknown law "
                             f"{law!r}; valid: {', '.join(laws())}")
        valid = robot.gains_class(get_law(law).name).BOUNDS
        unknown = [g for g in gains if g not in valid]
        if unknown:
            raise ValueError(f"{robot.name} robot.yaml: tuning.bounds.{law} names unknown "
                             f"gain(s) {', '.join(unknown)}; valid: {', '.join(valid)}")


def search_bounds(robot, controller, names):
    """``(lower, upper)`` arrays of the search box of gains ``names`` of law ``controller``
    on ``robot`` (a :class:`~smclab.diagrams.robots.base.Robot`): the robot's box where its
    ``robot.yaml`` states one, else the gains class's ``BOUNDS``.

    Raises
    ------
    ValueError
        For a gain without a box, or a robot box that :func:`check_robot_bounds` refuses.
    """
    check_robot_bounds(robot)
    lower, upper = robot.gains_class(controller).bounds(names)
    own = robot.data.tuning.bounds.get(controller, {})
    for i, name in enumerate(names):
        if name in own:
            lower[i], upper[i] = own[name]
    return np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
