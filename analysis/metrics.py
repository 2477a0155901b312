"""Scalar measures of a run: MRSE (arm paper eq. 12), per-joint RMS, chattering index."""

import numpy as np

__all__ = ["chattering_index", "compute_metrics", "mrse", "rms"]


def _window(result, t_start):
    keep = result.time >= t_start
    if not np.any(keep):
        raise ValueError(f"t_start = {t_start} s leaves no samples (the run ends at "
                         f"{result.time[-1]:g} s)")
    return keep


def mrse(result, t_start=0.0):
    """Mean over samples of the Euclidean norm of the tracking error (arm paper eq. 12).

    Parameters
    ----------
    result : RunResult
    t_start : float
        Only samples at ``time >= t_start`` count (e.g. 1.0 to skip the transient).
    """
    keep = _window(result, t_start)
    return float(np.mean(np.linalg.norm(result.error[keep], axis=1)))


def rms(result, t_start=0.0):
    """Per-joint RMS tracking error, ``{joint_name: rad}``."""
    keep = _window(result, t_start)
    values = np.sqrt(np.mean(result.error[keep] ** 2, axis=0))
    return dict(zip(result.joint_names, values.tolist()))


def chattering_index(result, t_start=0.0):
    """Total variation of the control per second, summed over joints (N m / s).

    A continuous control has a total variation of the order of its amplitude times its
    bandwidth; a switching one adds twice its jump size at every switch.
    """
    keep = _window(result, t_start)
    u, t = result.control[keep], result.time[keep]
    if t.size < 2:
        return 0.0
    return float(np.sum(np.abs(np.diff(u, axis=0))) / (t[-1] - t[0]))


def compute_metrics(result, t_start=0.0):
    """The common measures of ``result``, the core of ``smclab run``'s ``metrics.json``."""
    return {
        "mrse": mrse(result, t_start),
        "rms": rms(result, t_start),
        "chattering": chattering_index(result, t_start),
        "fell": result.fell,
        "fall_time": None if np.isnan(result.fall_time) else result.fall_time,
        "t_start": float(t_start),
        "samples": int(np.count_nonzero(_window(result, t_start))),
    }
