"""Scalar measures of a run: MRSE (arm paper eq. 12), per-joint RMS, and chattering three ways.

Chattering is measured as the control's total variation per second
(:func:`chattering_index`), the share of its power above the robot's bandwidth
(:func:`chattering_power_share`) and its sign changes per second (:func:`sign_change_rate`).
"""

import numpy as np

__all__ = ["chattering_index", "chattering_power_share", "compute_metrics", "mrse",
           "result_bandwidth", "rms", "sign_change_rate"]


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


def chattering_power_share(result, bandwidth_hz, t_start=0.0):
    """Share of the control's power above ``bandwidth_hz`` (Hz), pooled over joints, in [0, 1].

    Each joint's control at ``time >= t_start`` has its least-squares line removed, is
    multiplied by a Hann window (against leakage from a window that is not a whole number of
    periods) and transformed (``numpy.fft.rfft`` at the median sample spacing); the share is
    the summed ``|X(f)|^2`` at ``f > bandwidth_hz`` over the summed ``|X(f)|^2`` at every
    ``f``. A control that is a line (what is left under ``1e-12`` of its largest magnitude)
    has a share of 0.
    """
    keep = _window(result, t_start)
    u, t = result.control[keep], result.time[keep]
    if t.size < 3:
        return 0.0
    basis = np.column_stack([np.ones_like(t), t - t[0]])
    residual = u - basis @ np.linalg.lstsq(basis, u, rcond=None)[0]
    if not np.max(np.abs(residual)) > 1e-12 * np.max(np.abs(u)):
        return 0.0
    power = np.abs(np.fft.rfft(residual * np.hanning(t.size)[:, None], axis=0)) ** 2
    total = float(np.sum(power))
    frequencies = np.fft.rfftfreq(t.size, float(np.median(np.diff(t))))
    return float(np.sum(power[frequencies > bandwidth_hz]) / total)


def sign_change_rate(result, t_start=0.0):
    """Sign changes of the control per second, averaged over joints (1/s).

    Per joint, the samples at ``time >= t_start`` whose control is exactly zero are dropped;
    a sign change is a pair of consecutive remaining samples of opposite signs. Their count
    over the window's length ``t[-1] - t[0]``, averaged over the joints: a square wave of
    frequency ``f`` gives ``2 f``.
    """
    keep = _window(result, t_start)
    u, t = result.control[keep], result.time[keep]
    if t.size < 2:
        return 0.0
    changes = [np.count_nonzero(np.diff(np.sign(column[column != 0.0])))
               for column in u.T]
    return float(np.mean(changes) / (t[-1] - t[0]))


def result_bandwidth(result):
    """The ``chattering_bandwidth`` (Hz) of the robot that made ``result``
    (``metadata["setup"]``); ``None`` for a robot that is not registered. A registered
    robot whose description does not load raises its ``ValueError``."""
    from smclab.diagrams.robots import get_robot, is_registered

    setup = result.metadata.get("setup")
    if not isinstance(setup, str) or not is_registered(setup):
        return None
    return float(get_robot(setup).data.chattering_bandwidth)


def compute_metrics(result, t_start=0.0, bandwidth_hz=None):
    """The common measures of ``result``, the core of ``smclab run``'s ``metrics.json``.

    ``bandwidth_hz`` (default: the robot's, :func:`result_bandwidth`) sets
    ``chattering_power_share``, which is ``None`` when there is none.
    """
    bandwidth_hz = result_bandwidth(result) if bandwidth_hz is None else bandwidth_hz
    return {
        "mrse": mrse(result, t_start),
        "rms": rms(result, t_start),
        "chattering": chattering_index(result, t_start),
        "chattering_power_share": (None if bandwidth_hz is None else
                                   chattering_power_share(result, bandwidth_hz, t_start)),
        "chattering_bandwidth": bandwidth_hz,
        "sign_changes_per_s": sign_change_rate(result, t_start),
        "fell": result.fell,
        "fall_time": None if np.isnan(result.fall_time) else result.fall_time,
        "t_start": float(t_start),
        "samples": int(np.count_nonzero(_window(result, t_start))),
    }
