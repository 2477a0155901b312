"""What a benchmark run measures and whether it succeeds.

:func:`study_measures` (the ``bench`` measures of a study) records per window of the run every
joint's RMS error and the control's three chattering measures, and for a walker whether and
when it fell and its walk measures (:data:`WALK_MEASURES`); :func:`row_success` reads a row
against a ladder's :class:`~smclab.experiments.bench.Criterion`.
"""

import math

import numpy as np

__all__ = ["WALK_MEASURES", "WINDOW_STEP", "row_success", "study_measures", "window"]

#: Seconds between the window starts :func:`study_measures` records.
WINDOW_STEP = 0.5
#: The walk measures a criterion's ``targets`` may bound: those of
#: :func:`~smclab.analysis.walk.walk_measures` (every walker; ``zmp_inside_share`` is
#: ``1 - zmp_outside_share``) and of :func:`~smclab.analysis.walk_quality.walk_quality`
#: (walkers with a floating base, from t = 1 s). The ZMP margins count only samples whose
#: total normal ground force reaches eq. 6's :data:`~smclab.tuning.eq6.ZMP_MIN_NORMAL_FORCE`
#: of the body weight, where the ZMP is defined.
WALK_MEASURES = ("distance", "steps", "heading_drift", "zmp_margin_min", "zmp_margin_median",
                 "zmp_outside_share", "zmp_inside_share", "cop_in_sole_share", "zmp_rms",
                 "zmp_rms_single", "zmp_rms_double", "cop_inside_share", "stance_tilt_p95",
                 "torso_roll_max", "torso_pitch_max", "heading_drift_per_metre",
                 "clearance_min", "clearance_median", "scuff_share")

def study_measures(result):
    """Per window ``t >= start`` (``start`` every :data:`WINDOW_STEP` s before the horizon's
    end, 0 at least), every joint's RMS error and the three chattering measures of the
    control; for a walker also ``walk``: whether and when it fell and the
    :data:`WALK_MEASURES` it has.

    Returns ``{"duration", "windows": {"START": {"rms", "chattering",
    "chattering_power_share", "sign_changes_per_s"}}}`` (and ``"walk"``).
    """
    from smclab.analysis.metrics import compute_metrics
    from smclab.analysis.walk import result_robot

    duration = float(result.time[-1])
    windows = {}
    for k in range(max(1, int(math.floor(duration / WINDOW_STEP + 1e-9)))):
        start = k * WINDOW_STEP
        m = compute_metrics(result, start)
        windows[f"{start:g}"] = {"rms": [float(v) for v in m["rms"].values()],
                                 "chattering": m["chattering"],
                                 "chattering_power_share": m["chattering_power_share"],
                                 "sign_changes_per_s": m["sign_changes_per_s"]}
    out = {"duration": duration, "windows": windows}
    if result.feet:
        out["walk"] = _walk(result, result_robot(result)[0])
    return out


def _walk(result, robot):
    """The walker measures :data:`WALK_MEASURES` names (JSON: NaN as ``None``)."""
    from smclab.analysis.walk import walk_measures
    from smclab.analysis.walk_quality import walk_quality
    from smclab.tuning.eq6 import ZMP_MIN_NORMAL_FORCE

    walk = {"fell": bool(result.fell),
            "fall_time": float(result.fall_time) if result.fell else None}
    walk.update(walk_measures(result, min_normal=ZMP_MIN_NORMAL_FORCE))
    outside = walk.get("zmp_outside_share")
    walk["zmp_inside_share"] = None if outside is None else 1.0 - outside
    if not robot.planar and result.time[-1] > 1.0:
        quality = walk_quality(result)
        walk.update({k: quality[k] for k in WALK_MEASURES if k in quality})
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in walk.items()}


def window(row, settling_time):
    """The window of ``row``'s measures the criterion reads: the latest start at or before
    ``settling_time``, at most half the run's horizon (a quick run's)."""
    windows = row["measures"]["windows"]
    limit = min(settling_time, row["measures"]["duration"] / 2)
    starts = [float(k) for k in windows if float(k) <= limit + 1e-9]
    return windows[f"{max(starts):g}"]


def row_success(row, criterion):
    """Whether ``row`` meets ``criterion``: measured, not diverged, every joint's RMS over
    the window finite and at most the threshold (where one is given), no fall (where
    ``no_fall``), every target's walk measure finite and within its bound."""
    measures = row.get("measures")
    if measures is None or row.get("diverged") or row.get("failure"):
        return False
    if criterion.rms_threshold is not None:
        rms = np.asarray(window(row, criterion.settling_time)["rms"], dtype=float)
        if not (rms.size and np.all(np.isfinite(rms))
                and np.all(rms <= criterion.rms_threshold)):
            return False
    walk = measures.get("walk") or {}
    if criterion.no_fall and walk.get("fell", True):
        return False
    for name, (bound, kind) in criterion.targets.items():
        value = walk.get(name)
        if value is None or not math.isfinite(value) or (
                value > bound if kind == "max" else value < bound):
            return False
    return True
