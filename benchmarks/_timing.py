"""Shared by the benchmark scripts: the wall time of one ``AdvanceTo``, building excluded."""

import time

from pydrake.systems.analysis import Simulator

__all__ = ["time_advance"]


def time_advance(diagram, context, duration):
    """Wall seconds for a fresh ``Simulator`` to advance ``context`` to ``duration``.

    ``Initialize`` runs before the clock starts, so only the simulation itself is timed.
    """
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return time.perf_counter() - start
