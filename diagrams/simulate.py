"""Running a closed loop: initial state, chunked ``AdvanceTo`` with progress, early stop on a
fall, divergence check, then the logs collected into a ``RunResult``."""

import sys

import numpy as np
from pydrake.systems.analysis import Simulator
from tqdm.auto import tqdm

from smclab.diagrams.closed_loop import build_closed_loop
from smclab.diagrams.collect import collect

__all__ = ["SimulationDiverged", "advance", "progress_enabled", "run", "simulate"]


class SimulationDiverged(RuntimeError):
    """The plant state became non-finite or left a sane bound."""


def progress_enabled(progress):
    """``progress`` resolved: ``None`` means 'only when stderr is a terminal'."""
    if progress is None:
        return sys.stderr.isatty()
    return bool(progress)


def advance(diagram, context, duration, *, plant=None, plant_context=None, chunks=100,
            progress=None, description="simulating", state_bound=1e6, stop=None,
            realtime_rate=0.0):
    """Advance ``diagram`` from ``context`` to ``duration`` seconds, in ``chunks`` pieces.

    Chunks let a progress bar be drawn and the plant state be checked (divergence, ``stop``)
    without a per-step Python monitor: the per-step path stays in C++.

    Parameters
    ----------
    diagram, context
        The diagram and its (initialised) root context.
    duration : float
        Simulated seconds, finite and > 0.
    plant, plant_context : optional
        If given, the plant state is checked after each chunk.
    progress : bool or None
        Draw a tqdm bar; ``None``: only when stderr is a terminal.
    state_bound : float
        A plant state entry above this in magnitude counts as divergence.
    stop : callable, optional
        ``stop(plant_positions) -> bool`` after each chunk; ``True`` ends the run early.
    realtime_rate : float
        Simulated seconds per wall second at most (1: watchable live); 0: as fast as possible.

    Returns
    -------
    float
        The simulated time reached.

    Raises
    ------
    SimulationDiverged
        If the plant state became non-finite or exceeded ``state_bound``.
    """
    duration = float(duration)
    if not np.isfinite(duration) or duration <= 0:
        raise ValueError(f"duration must be a finite number of seconds > 0, got {duration!r}")
    simulator = Simulator(diagram, context)
    simulator.set_target_realtime_rate(realtime_rate)
    simulator.Initialize()
    bar = tqdm(total=duration, desc=description, unit="sim s", leave=False,
               disable=not progress_enabled(progress),
               bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]")
    try:
        for t in np.linspace(0.0, duration, int(chunks) + 1)[1:]:
            try:
                simulator.AdvanceTo(t)
            except RuntimeError as error:
                # Drake refuses a NaN input (an unstable law's control) with a RuntimeError.
                if "NaN" not in str(error):
                    raise
                raise SimulationDiverged(
                    f"non-finite signal by t = {context.get_time():.3f} s: {error}") from error
            bar.update(t - bar.n)
            if plant is not None:
                x = plant.GetPositionsAndVelocities(plant_context)
                if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > state_bound:
                    raise SimulationDiverged(f"plant state diverged by t = {t:.3f} s")
                if stop is not None and stop(x[:plant.num_positions()]):
                    break
    finally:
        bar.close()
    return float(context.get_time())


def simulate(loop, duration=None, *, progress=None, check_period=0.05, realtime_rate=0.0):
    """Simulate a :class:`~smclab.diagrams.closed_loop.ClosedLoop` and return its RunResult.

    The robot starts in its initial state; every ``check_period`` simulated seconds the run
    is checked for divergence and stops early once the robot's fall test holds.
    ``realtime_rate`` caps simulated seconds per wall second (see :func:`advance`).
    """
    robot = loop.robot
    duration = robot.default_duration if duration is None else float(duration)
    context = loop.diagram.CreateDefaultContext()
    plant_context = loop.plant.GetMyContextFromRoot(context)
    robot.set_initial_state(loop.plant, plant_context, loop.plan, loop.terrain)
    name = "/".join(x for x in (robot.name, loop.law.name, loop.scenario) if x)
    stop = (lambda q: bool(robot.fallen(q)[0])) if robot.is_walker else None
    advance(loop.diagram, context, duration, plant=loop.plant, plant_context=plant_context,
            chunks=max(1, int(round(duration / check_period))) if stop else 100,
            progress=progress, description=name, stop=stop, realtime_rate=realtime_rate)
    return collect(loop, context)


def run(robot, law, gains=None, *, duration=None, progress=None, **options):
    """Build and simulate in one call: ``build_closed_loop(...)`` then :func:`simulate`.

    ``options`` go to :func:`~smclab.diagrams.closed_loop.build_closed_loop` (``scenario``,
    ``disturbance``, ``seed``, ``period``, ``plant_time_step``, ``log_balance``).
    """
    loop = build_closed_loop(robot, law, gains, duration=duration, **options)
    return simulate(loop, duration, progress=progress)
