"""Running a diagram: chunked ``AdvanceTo`` with a progress bar and a divergence check."""

import sys

import numpy as np
from pydrake.systems.analysis import Simulator
from tqdm.auto import tqdm

__all__ = ["SimulationDiverged", "simulate", "progress_enabled"]


class SimulationDiverged(RuntimeError):
    """The plant state became non-finite or left a sane bound."""


def progress_enabled(progress):
    """``progress`` resolved: ``None`` means 'only when stderr is a terminal'."""
    if progress is None:
        return sys.stderr.isatty()
    return bool(progress)


def simulate(diagram, context, duration, *, plant=None, plant_context=None, chunks=100,
             progress=None, description="simulating", state_bound=1e6, stop=None):
    """Advance ``diagram`` from ``context`` to ``duration`` seconds.

    The run is split into ``chunks`` calls of ``AdvanceTo`` so a progress bar can be drawn and
    the plant state can be checked for divergence without a per-step Python monitor (the
    per-step path stays in C++).

    Parameters
    ----------
    diagram, context
        The diagram and its (initialised) root context.
    duration : float
        Simulated seconds.
    plant, plant_context : optional
        If given, the plant state is checked after each chunk.
    progress : bool or None
        Draw a tqdm bar; ``None``: only when stderr is a terminal.
    state_bound : float
        A plant state entry above this in magnitude counts as divergence.
    stop : callable, optional
        ``stop(context) -> bool`` checked after each chunk; ``True`` ends the run early
        (e.g. a walker that fell). The time reached is returned.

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
    simulator.Initialize()
    bar = tqdm(total=duration, desc=description, unit="sim s", leave=False,
               disable=not progress_enabled(progress),
               bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]")
    try:
        edges = np.linspace(0.0, duration, int(chunks) + 1)[1:]
        for t in edges:
            try:
                simulator.AdvanceTo(t)
            except RuntimeError as error:
                # Drake refuses a NaN input (e.g. an unstable law's control) with a
                # RuntimeError; report it as the divergence it is.
                if "NaN" not in str(error):
                    raise
                raise SimulationDiverged(
                    f"non-finite signal by t = {context.get_time():.3f} s: {error}") from error
            bar.update(t - bar.n)
            if plant is not None:
                x = plant.GetPositionsAndVelocities(plant_context)
                if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > state_bound:
                    raise SimulationDiverged(f"plant state diverged by t = {t:.3f} s")
            if stop is not None and stop(context):
                return float(context.get_time())
    finally:
        bar.close()
    return float(context.get_time())
