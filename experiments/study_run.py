"""One run of a study: its scenario simulated, measured, and its files saved as one set.

:func:`evaluate` is a top-level function of plain arguments, so a worker process or a Dask
worker runs it; :func:`measure_function` resolves a study's ``"module:function"`` entries of
:data:`~smclab.experiments.study_spec.MEASURES` and
:data:`~smclab.experiments.study_spec.FIGURES`.
"""

import datetime
import importlib
import time
import warnings
from pathlib import Path

from smclab.diagrams.io import atomic_folder, json_safe
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.experiments.study_spec import MEASURES

__all__ = ["evaluate", "measure_function", "now"]


def now():
    """The UTC time now, ISO 8601 to the second (the rows' ``started`` and ``finished``)."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def measure_function(spec):
    """The function named by ``spec``, ``"module:function"``."""
    module, _, attr = spec.partition(":")
    return getattr(importlib.import_module(module), attr)


def evaluate(scenario_text, measures, folder=None, figures=True):
    """Simulate one run and measure it with ``measures``, a name of
    :data:`~smclab.experiments.study_spec.MEASURES` (or a tuple of names: then the outcome's
    ``measures`` maps each name to its measures).

    ``folder`` (a path, or ``None``): where the run's ``run.npz`` and, if ``figures``, its
    robot's figures go, as one set.
    Returns ``{"scenario": resolved YAML text, "measures", "diverged", "failure", "wall_s",
    "cpu_s", "started"}``: ``diverged`` is the divergence's description (the measures then
    cover what was logged), ``failure`` one line when the scenario could not be built (no
    measures); ``wall_s`` and ``cpu_s`` the run's wall and CPU seconds in the process that ran
    it (building, simulating, measuring, saving), ``started`` when it began (UTC).
    """
    from smclab.diagrams import SimulationDiverged, build_closed_loop, simulate
    from smclab.experiments.setups import get_setup

    start, cpu, started = time.perf_counter(), time.process_time(), now()
    names = (measures,) if isinstance(measures, str) else tuple(measures)

    def done(out):
        return out | {"wall_s": time.perf_counter() - start,
                      "cpu_s": time.process_time() - cpu, "started": started}

    scenario = scenario_from_text(scenario_text)
    out = {"scenario": scenario_text, "measures": None, "diverged": None, "failure": None}
    try:
        loop = build_closed_loop(scenario)
    except ValueError as error:
        out["failure"] = str(error).splitlines()[0]
        return done(out)
    out["scenario"] = loop.metadata["scenario_file"]
    try:
        result = simulate(loop, progress=False)
    except SimulationDiverged as error:
        out["diverged"] = error.describe()
        result = error.result
    if result is not None:
        with warnings.catch_warnings():
            if out["diverged"] is not None:
                warnings.simplefilter("ignore", RuntimeWarning)
            values = {}
            for name in names:
                try:
                    values[name] = json_safe(measure_function(MEASURES[name])(result))
                except Exception:  # noqa: BLE001 - a diverged run's samples may defeat it
                    if out["diverged"] is None:
                        raise
            out["measures"] = values.get(measures) if isinstance(measures, str) else values
        if folder is not None:
            with atomic_folder(Path(folder)) as stage:
                result.save(stage / "run.npz")
                if figures and out["diverged"] is None:
                    get_setup(scenario.robot).plots(result, stage)
    return done(out)
