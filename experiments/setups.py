"""The papers' setups that ``smclab run/reproduce`` drive: metrics, figures, report sections.

A setup is a robot (``smclab.diagrams.robots``) plus the paper's way of measuring it. Each
setup module (``smclab.experiments.arm``, ``.exo``, ``.nao``) defines ``SETUP = Setup(...)``;
modules are imported lazily, so ``smclab list`` stays fast.
"""

import dataclasses
import importlib
from collections.abc import Callable

import numpy as np

from smclab.analysis.metrics import compute_metrics
from smclab.analysis.walk import walk_measures, zmp_cop_gap

__all__ = ["SETUP_MODULES", "Setup", "available_setups", "get_setup", "run_metrics"]

#: Setup name -> module defining ``SETUP``.
SETUP_MODULES = {
    "arm": "smclab.experiments.arm",
    "exo": "smclab.experiments.exo",
    "nao": "smclab.experiments.nao",
}


@dataclasses.dataclass(frozen=True)
class Setup:
    """One paper's setup.

    Attributes
    ----------
    name : str
        The robot's name (``arm``, ``exo``, ``nao``).
    paper_laws : tuple of str
        The laws the paper compares (any registered law runs on the robot).
    metrics : callable
        ``metrics(result) -> dict`` for ``metrics.json``.
    plots : callable
        ``plots(result, out_dir) -> list of paths``.
    reproduce : callable or None
        ``reproduce(out_dir, *, quick, progress) -> str``: a report section that simulates
        as it writes, for a setup whose comparison is not yet a study
        (:mod:`smclab.experiments.study`); ``None`` where it is.
    """

    name: str
    paper_laws: tuple
    metrics: Callable
    plots: Callable
    reproduce: Callable | None = None


def available_setups():
    """Names of the setups, in registry order."""
    return list(SETUP_MODULES)


def get_setup(name):
    """The :class:`Setup` called ``name``; ``ValueError`` listing the valid ones."""
    if name not in SETUP_MODULES:
        raise ValueError(f"unknown setup {name!r}; valid: {', '.join(SETUP_MODULES)}")
    return importlib.import_module(SETUP_MODULES[name]).SETUP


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
