"""Robot descriptions, one module each: the arm, the exo walker and the NAO humanoid.

``ROBOTS`` maps a setup name to its description's class; :func:`get_robot` returns an
instance. A new robot is one :class:`~smclab.diagrams.robots.base.Robot` subclass and one line
here (or :func:`register_robot` from a user's code).
"""

import importlib

from smclab.diagrams.robots.base import Plan, Robot

__all__ = ["ROBOTS", "Plan", "Robot", "get_robot", "register_robot"]

#: Setup name -> ``"module:Class"`` of its description (imported on first use, so ``smclab
#: list`` stays fast).
ROBOTS = {
    "arm": "smclab.diagrams.robots.arm:Arm",
    "exo": "smclab.diagrams.robots.exo:Exo",
    "nao": "smclab.diagrams.robots.nao:Nao",
}
_INSTANCES = {}


def register_robot(name, robot_class):
    """Make ``robot_class`` (a :class:`Robot` subclass, or its ``"module:Class"``) available as
    ``name``; ``ValueError`` for anything else."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"a robot needs a non-empty name, got {name!r}")
    lazy = isinstance(robot_class, str) and robot_class.count(":") == 1
    if not lazy and not (isinstance(robot_class, type) and issubclass(robot_class, Robot)):
        raise ValueError(f"robot_class must be a Robot subclass or 'module:Class', got "
                         f"{robot_class!r}")
    ROBOTS[name] = robot_class
    _INSTANCES.pop(name, None)


def get_robot(name):
    """The description called ``name``; ``ValueError`` listing the valid names otherwise."""
    if name not in ROBOTS:
        raise ValueError(f"unknown setup {name!r}; valid: {', '.join(ROBOTS)}")
    if name not in _INSTANCES:
        entry = ROBOTS[name]
        if isinstance(entry, str):
            module, cls = entry.split(":")
            entry = getattr(importlib.import_module(module), cls)
        _INSTANCES[name] = entry()
    return _INSTANCES[name]
