"""The law x robot matrix: every registered law on every robot at its default gains.

The study is ``experiments/studies/matrix.yaml`` (run ids ``ROBOT-LAW``); its section is
rendered from the rows by :func:`smclab.experiments.report.render_matrix`.
"""

import numpy as np
from pydrake.common.yaml import yaml_load_data

from smclab.experiments.setups import run_metrics

__all__ = ["study_measures"]


def study_measures(result):
    """Mean joint RMS (after the first second of runs longer than 2 s), chattering, the fall
    and a walker's distance, with the requested horizon."""
    duration = float(yaml_load_data(result.metadata["scenario_file"])["duration"])
    m = run_metrics(result, 1.0 if duration > 2.0 else 0.0)
    return {"duration": duration, "rms": float(np.mean(list(m["rms"].values()))),
            "chattering": m["chattering"], "fell": bool(result.fell),
            "fall_time": None if np.isnan(result.fall_time) else float(result.fall_time),
            "distance": m.get("distance")}
