"""Diagram assembly: one closed loop for every robot and law, its logs and its simulation.

``build_closed_loop(scenario)`` wires a :class:`~smclab.diagrams.robots.base.Robot`
description around a registered law; ``simulate(loop)`` runs it into a ``RunResult``; ``run``
does both.
"""

from smclab.diagrams.closed_loop import ClosedLoop, build_closed_loop
from smclab.diagrams.robots import get_robot, robot_names
from smclab.diagrams.scenario import Scenario, make_scenario
from smclab.diagrams.scenario_files import dump_scenario, load_scenario
from smclab.diagrams.simulate import SimulationDiverged, run, simulate

__all__ = ["ClosedLoop", "Scenario", "SimulationDiverged", "build_closed_loop",
           "dump_scenario", "get_robot", "load_scenario", "make_scenario", "robot_names", "run",
           "simulate"]
