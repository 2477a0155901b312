"""The papers' setups that ``smclab run`` drives: each robot's metrics and figures.

A setup is a robot (``smclab.diagrams.robots``) plus the paper's way of measuring it. Each
setup module (``smclab.experiments.arm``, ``.exo``, ``.nao``) defines ``SETUP = Setup(...)``;
modules are imported lazily, so ``smclab list`` stays fast.
"""

import dataclasses
import functools
import importlib
import importlib.util
from collections.abc import Callable

import numpy as np

from smclab.analysis.metrics import compute_metrics
from smclab.analysis.walk import walk_measures, zmp_cop_gap
from smclab.diagrams.robots import get_robot, robot_names

__all__ = ["Setup", "available_setups", "generic_setup", "get_setup", "run_metrics"]

@dataclasses.dataclass(frozen=True)
class Setup:
    """One paper's setup.

    Attributes
    ----------
    name : str
        The robot's name (``arm``, ``exo``, ``nao``).
    metrics : callable
        ``metrics(result) -> dict`` for ``metrics.json``.
    plots : callable
        ``plots(result, out_dir) -> list of paths``.
    """

    name: str
    metrics: Callable
    plots: Callable


def available_setups():
    """Names of the registered robots (:func:`~smclab.diagrams.robots.robot_names`)."""
    return robot_names()


def get_setup(name):
    """The :class:`Setup` of robot ``name``: the ``SETUP`` of ``smclab.experiments.NAME``
    when that module exists (a paper's own way of measuring), else :func:`generic_setup`;
    ``ValueError`` for an unknown robot."""
    get_robot(name)  # an unknown robot: ValueError listing the valid ones
    module = f"smclab.experiments.{name}"
    try:
        found = importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        found = False
    if found:
        setup = getattr(importlib.import_module(module), "SETUP", None)
        if isinstance(setup, Setup):
            return setup
    return generic_setup(name)


def generic_setup(name):
    """The :class:`Setup` of a robot with no paper module: :func:`run_metrics` after its
    first second, the run's standard figures, no report section of its own."""
    from smclab.analysis.plots import plot_run

    return Setup(name=name, metrics=functools.partial(run_metrics, t_start=1.0),
                 plots=plot_run)


def run_metrics(result, t_start=0.0):
    """``metrics.json`` of any run: the common metrics, and a walker's measures.

    Walkers add :func:`~smclab.analysis.walk.walk_measures`, the ZMP-CoP gap, the RMS distance
    of the ZMP from the plan's and the robot's own diagnostics (``metadata["result"]``).
    """
    metrics = compute_metrics(result, min(t_start, float(result.time[-1]) / 2))
    if result.plant_q is None:
        return metrics
    metrics.update(walk_measures(result))
    metrics.update(zmp_cop_gap(result))
    walking = result.time <= (result.fall_time if result.fell else result.time[-1])
    error = np.linalg.norm(result.zmp[walking] - result.zmp_desired[walking], axis=1)
    finite = error[np.isfinite(error)]
    metrics["zmp_rms_from_reference"] = (float(np.sqrt(np.mean(finite**2)))
                                         if finite.size else None)
    metrics["simulated_time"] = float(result.time[-1])
    metrics.update(result.metadata.get("result", {}))
    return metrics
