"""Running a closed loop: initial state, chunked ``AdvanceTo`` with progress, early stop on a
fall, divergence check, then the logs collected into a ``RunResult``.

A run that diverges (:mod:`smclab.diagrams.divergence`) stops with ``SimulationDiverged``;
the bounds are checked after every chunk of ``AdvanceTo`` (no Python per step) and, once,
over every logged sample at the end, so a spike between two chunks is caught too.
"""

import sys

import numpy as np
from pydrake.systems.analysis import Simulator

from smclab.diagrams.closed_loop import ClosedLoop, build_closed_loop
from smclab.diagrams.collect import collect
from smclab.diagrams.divergence import (
    SPEED_FACTOR,
    TORQUE_FACTOR,
    SimulationDiverged,
    physical_bounds,
    violation,
)
from smclab.diagrams.scenario import Scenario, make_scenario

__all__ = ["SPEED_FACTOR", "TORQUE_FACTOR", "SimulationDiverged", "advance", "physical_bounds",
           "progress_enabled", "run", "simulate"]

def progress_enabled(progress):
    """``progress`` resolved: ``None`` means 'only when stderr is a terminal'."""
    if progress is None:
        return sys.stderr.isatty()
    return bool(progress)


class _NoBar:
    """The part of a tqdm bar :func:`advance` uses, doing nothing."""

    n = 0.0

    def update(self, step):
        self.n += step

    def close(self):
        pass


def _bar(duration, description):
    """A tqdm bar over ``duration`` simulated seconds (tqdm is imported only when one is
    drawn)."""
    from tqdm.auto import tqdm

    return tqdm(total=duration, desc=description, unit="sim s", leave=False,
                bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]")


def advance(diagram, context, duration, *, plant=None, plant_context=None, chunks=100,
            progress=None, description="simulating", state_bound=1e6, stop=None, check=None,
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
    check : callable, optional
        ``check(t)`` after each chunk; raises :class:`SimulationDiverged` to end the run.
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
    # No tqdm at all without a bar: even disabled, it creates a multiprocessing lock, which a
    # tuning worker killed mid-run would leak.
    bar = _bar(duration, description) if progress_enabled(progress) else _NoBar()
    try:
        for t in np.linspace(0.0, duration, int(chunks) + 1)[1:]:
            try:
                simulator.AdvanceTo(t)
            except RuntimeError as error:
                # Drake refuses a NaN input (an unstable law's control) with a RuntimeError.
                if "NaN" not in str(error):
                    raise
                raise SimulationDiverged(
                    f"non-finite signal by t = {context.get_time():.3f} s: "
                    f"{str(error).splitlines()[0]}", time=context.get_time()) from error
            bar.update(t - bar.n)
            if check is not None:
                check(t)
            if plant is not None:
                x = plant.GetPositionsAndVelocities(plant_context)
                if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > state_bound:
                    raise SimulationDiverged(
                        f"plant state diverged by t = {t:.3f} s", time=t,
                        reason="non-finite" if not np.all(np.isfinite(x)) else "state bound")
                if stop is not None and stop(x[:plant.num_positions()]):
                    break
    finally:
        bar.close()
    return float(context.get_time())


def simulate(loop, duration=None, *, progress=None, check_period=None, realtime_rate=0.0):
    """Simulate a :class:`~smclab.diagrams.closed_loop.ClosedLoop` and return its RunResult.

    The robot starts in its initial state; every ``check_period`` simulated seconds (``None``:
    0.05 s for a walker, a hundredth of the run otherwise) the run is checked for divergence
    and stops early once the robot's fall test holds.
    ``realtime_rate`` caps simulated seconds per wall second (see :func:`advance`).

    Raises
    ------
    SimulationDiverged
        The run diverged (module docstring); its ``result`` holds what was logged until then.
    ValueError
        For a bad ``duration`` or ``check_period``.
    """
    if not isinstance(loop, ClosedLoop):
        raise ValueError(f"loop must be a ClosedLoop (from build_closed_loop), got "
                         f"{type(loop).__name__}")
    robot = loop.robot
    duration = loop.scenario.duration if duration is None else _seconds("duration", duration)
    if duration > robot.max_duration:
        raise ValueError(f"duration must be at most {robot.max_duration:g} s for {robot.name}, "
                         f"got {duration:g} s")
    if check_period is None and not robot.is_walker:
        chunks = 100
    else:
        check_period = _seconds("check_period", 0.05 if check_period is None else check_period)
        chunks = max(1, int(round(duration / check_period)))
    context = loop.initial_context()
    plant, plant_context = loop.plant, loop.plant.GetMyContextFromRoot(context)
    name = "/".join(x for x in (robot.name, loop.law.name, loop.plan_name) if x)
    stop = (lambda q: bool(robot.fallen(q)[0])) if robot.is_walker else None
    bounds = physical_bounds(loop)
    starts = [plant.GetJointByName(n).velocity_start() for n in loop.joint_names]
    actuation = plant.get_actuation_input_port()

    def check(t):
        error = violation(t, plant.GetVelocities(plant_context)[starts],
                           actuation.Eval(plant_context), bounds, loop.joint_names)
        if error is not None:
            raise error

    try:
        advance(loop.diagram, context, duration, plant=plant, plant_context=plant_context,
                chunks=chunks,
                progress=progress, description=name, stop=stop, check=check,
                realtime_rate=realtime_rate)
        result = collect(loop, context)
        # The logged samples between the chunks' checks (NaN fails the comparison).
        sane = (np.all(np.abs(result.v) <= bounds[0], axis=1)
                & np.all(np.abs(result.control) <= bounds[1], axis=1))
        if not np.all(sane):
            k = int(np.argmin(sane))
            error = violation(result.time[k], result.v[k], result.control[k], bounds,
                               loop.joint_names)
            error.result = result
            raise error
    except SimulationDiverged as error:
        if error.result is None:
            error.result = _logged(loop, context)
        raise
    return result


def _seconds(name, value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of seconds, got {value!r}") from None
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number of seconds > 0, got {value!r}")
    return value


def _logged(loop, context):
    """The RunResult of what was logged so far, or ``None`` if it cannot be assembled."""
    try:
        return collect(loop, context)
    except Exception:  # noqa: BLE001 - a diverged run's logs are kept only if they assemble
        return None


def run(robot, law=None, gains=None, *, duration=None, progress=None, meshcat=None,
        **fields):
    """Build and simulate in one call, from keywords: ``make_scenario(robot, law, gains,
    duration=..., **fields)``, :func:`~smclab.diagrams.closed_loop.build_closed_loop`, then
    :func:`simulate`. ``robot`` may also be a :class:`~smclab.diagrams.scenario.Scenario`
    (then ``law``, ``gains``, ``duration`` and ``fields`` must be left out)."""
    if isinstance(robot, Scenario):
        if law is not None or gains is not None or duration is not None or fields:
            raise ValueError("run(scenario) takes no other run settings; use "
                             "scenario.replace(...)")
        scenario = robot
    else:
        scenario = make_scenario(robot, law, gains, duration=duration, **fields)
    loop = build_closed_loop(scenario, meshcat=meshcat)
    return simulate(loop, progress=progress)
