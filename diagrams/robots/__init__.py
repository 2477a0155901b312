"""The robot registry: one folder per robot, found by its name.

A robot is a folder holding its URDF and ``robot.yaml`` (:mod:`~smclab.diagrams.robots.data`).
The folder's name is the robot's: smclab's own are ``models/arm``, ``models/exo``,
``models/nao`` and ``models/ur5e``; the folders listed in the ``SMCLAB_ROBOT_PATH``
environment variable (``:``-separated, each holding robot folders) and the ``smclab.robots``
entry points of installed distributions (a robot folder's path, or a
:class:`~smclab.diagrams.robots.base.Robot` subclass) add more. ``robot.yaml`` names the
Python description that drives it (``arm.py``, ``exo.py``, ``nao.py`` here) or none, for a
robot described by its data alone (:class:`~smclab.diagrams.robots.data_robot.DataRobot`).
"""

import importlib
import os
from importlib.metadata import entry_points
from pathlib import Path

from smclab.diagrams.robots.base import Plan, Robot
from smclab.diagrams.robots.data import DATA_FILE, RobotData, read_robot_data
from smclab.models import MODELS_DIR

__all__ = ["ROBOT_PATH_VARIABLE", "Plan", "Robot", "get_robot", "is_registered",
           "register_robot", "robot_names"]

#: The environment variable listing more folders of robot folders.
ROBOT_PATH_VARIABLE = "SMCLAB_ROBOT_PATH"
_REGISTERED = {}  # name -> robot folder, Robot subclass or "module:Class"
_INSTANCES = {}


def _folders():
    """``{name: folder}`` of every robot folder on the search path, smclab's first."""
    roots = [MODELS_DIR] + [Path(p) for p in os.environ.get(ROBOT_PATH_VARIABLE, "").split(
        os.pathsep) if p]
    found = {}
    for root in roots:
        for data in sorted(root.glob(f"*/{DATA_FILE}")):
            found.setdefault(data.parent.name, data.parent)
    return found


def _entry_points():
    return {ep.name: ep for ep in entry_points(group="smclab.robots")}


def robot_names():
    """The registered robots' names: smclab's, the search path's, entry points', then
    :func:`register_robot`'s."""
    names = dict.fromkeys([*_folders(), *_entry_points(), *_REGISTERED])
    return list(names)


def is_registered(name):
    """Whether ``name`` is a registered robot (a robot already built answers without a scan
    of the search path)."""
    return name in _INSTANCES or name in robot_names()


def register_robot(name, robot):
    """Make ``robot`` available as ``name``: a robot folder (``str`` or ``Path`` holding
    ``robot.yaml``), a :class:`Robot` subclass or its ``"module:Class"``; ``ValueError``
    for anything else."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"a robot needs a non-empty name, got {name!r}")
    if isinstance(robot, (str, Path)) and (Path(robot) / DATA_FILE).is_file():
        robot = Path(robot)
    elif not (isinstance(robot, str) and robot.count(":") == 1) and not (
            isinstance(robot, type) and issubclass(robot, Robot)):
        raise ValueError(f"robot must be a robot folder, a Robot subclass or 'module:Class', "
                         f"got {robot!r}")
    _REGISTERED[name] = robot
    _INSTANCES.pop(name, None)


def unregister_robot(name):
    """Remove a :func:`register_robot` entry (a no-op when absent)."""
    _REGISTERED.pop(name, None)
    _INSTANCES.pop(name, None)


def _class(entry):
    if isinstance(entry, str):
        module, cls = entry.split(":")
        entry = getattr(importlib.import_module(module), cls)
    if not (isinstance(entry, type) and issubclass(entry, Robot)):
        raise ValueError(f"{entry!r} is not a Robot subclass")
    return entry


def _make(name):
    entry = _REGISTERED.get(name)
    if entry is None:
        entry = _folders().get(name)
    if entry is None:
        entry = _entry_points()[name].load()
    if isinstance(entry, (str, Path)) and (Path(entry) / DATA_FILE).is_file():
        folder = Path(entry)
        data = read_robot_data(folder)
        if data.description:
            cls = _class(data.description)
        else:
            from smclab.diagrams.robots.data_robot import DataRobot
            cls = DataRobot
        return cls(name=name, data=data, folder=folder)
    cls = _class(entry)
    # A subclass of a robot with a folder (its class attribute ``name``) keeps that folder's
    # data: registering ``MyExo(Exo)`` changes the behaviour, not the description.
    folder = _folders().get(getattr(cls, "name", None))
    if folder is not None:
        return cls(name=name, data=read_robot_data(folder), folder=folder)
    return cls(name=name, data=getattr(cls, "data", None) or RobotData())


def get_robot(name):
    """The registered robot ``name`` with its default options (one shared instance: robots
    are never changed; :meth:`Robot.with_options` makes another); ``ValueError`` listing the
    valid names otherwise."""
    if name not in _INSTANCES:
        if not isinstance(name, str) or name not in robot_names():
            raise ValueError(f"unknown setup {name!r}; valid: {', '.join(robot_names())}")
        _INSTANCES[name] = _make(name)
    return _INSTANCES[name]
