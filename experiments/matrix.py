"""The law x robot matrix: every registered law on every robot at its default gains.

The study is ``experiments/studies/matrix.yaml`` (run ids ``ROBOT-LAW``, and ``ROBOT-LAW_PRESET``
for a run at one of the robot's gain presets); its section is rendered from the rows by
:func:`smclab.experiments.report.render_matrix`, a fall with :func:`fall_limit`'s text beside it.
"""

import numpy as np
from pydrake.common.yaml import yaml_load_data

from smclab.analysis.walk import result_robot
from smclab.experiments.setups import run_metrics

__all__ = ["DIVERGED", "FINAL", "fall_limit", "study_measures"]

#: A joint has left its reference once its tracking error exceeds this (rad).
DIVERGED = 0.1
#: The window before a fall whose saturation :func:`fall_limit` sets against the run's before
#: it (s): a disturbance that brings the fall about (a kick) shows there as a rise.
FINAL = 1.0


def study_measures(result):
    """Mean joint RMS (after the first second of runs longer than 2 s), chattering, the fall
    (with :func:`fall_limit` when it fell) and a walker's distance, with the requested
    horizon."""
    duration = float(yaml_load_data(result.metadata["scenario_file"])["duration"])
    m = run_metrics(result, 1.0 if duration > 2.0 else 0.0)
    return {"duration": duration, "rms": float(np.mean(list(m["rms"].values()))),
            "chattering": m["chattering"], "fell": bool(result.fell),
            "fall_time": None if np.isnan(result.fall_time) else float(result.fall_time),
            "limit": fall_limit(result) if result.fell else None,
            "distance": m.get("distance")}


def fall_limit(result):
    """What the run measured up to its fall, in one line: the joint whose commanded torque
    sat at or beyond its effort limit for the largest share of the samples before the fall;
    where a joint's share in the :data:`FINAL` seconds before the fall exceeds its share
    before them, the joint whose share rose most, with both shares; and the joint whose
    tracking error first exceeded :data:`DIVERGED`.

    The effort limits are the robot's URDF's (``Robot.effort_limits``); a joint without one
    never counts as at its limit.
    """
    robot, plant = result_robot(result)
    limits = robot.effort_limits(plant)
    end = result.fall_time if result.fell else float(result.time[-1])
    before = result.time <= end
    names = result.joint_names
    at_limit = np.mean(np.abs(result.control[before]) >= limits, axis=0)
    worst = int(np.argmax(at_limit))
    parts = [f"{names[worst]} at its {limits[worst]:.1f} N m limit "
             f"{100 * at_limit[worst]:.0f} % of 0-{end:.2f} s"]
    final = before & (result.time > end - FINAL)
    if final.any() and (~final & before).any():
        saturated = np.abs(result.control) >= limits
        rise = (np.mean(saturated[final], axis=0)
                - np.mean(saturated[before & ~final], axis=0))
        joint = int(np.argmax(rise))
        if rise[joint] > 0:
            late = np.mean(saturated[final, joint])
            parts.append(f"{names[joint]} at its limit {100 * late:.0f} % of its last "
                         f"{FINAL:g} s, {100 * (late - rise[joint]):.0f} % before")
    off = np.abs(result.error[before]) > DIVERGED
    if off.any():
        first = np.where(off.any(axis=0), np.argmax(off, axis=0), off.shape[0])
        joint = int(np.argmin(first))
        parts.append(f"{names[joint]} first off its reference by {DIVERGED:g} rad at "
                     f"{result.time[before][first[joint]]:.2f} s")
    return "; ".join(parts)
