"""How still a robot stands: the CoP against the plan, the torso's rate, alternating torques.

:func:`stillness` measures a run over a window ``[t0, t1]`` in which the robot should hold
still (both feet down). A limit cycle at the controller's Nyquist frequency shows in all three
measures: the CoP jumps about the planned ZMP, the torso rocks, and the joint torques flip
from one cycle to the next.

- ``cop_std``: standard deviation (m) of the contact CoP's deviation from the planned ZMP, per
  horizontal axis ``(x, y)``; a plan that moves the ZMP smoothly does not count, only the
  CoP's departure from it;
- ``rate_rms``: RMS (rad/s) of the floating base's angular velocity norm;
- ``alternating_share``: per joint, the share of cycles ``k`` in which the torque rises by
  more than ``threshold`` into ``k`` and falls by more than it out of ``k`` (or the reverse);
  the largest share over the joints.

:func:`still_windows` names the windows of a run in which it should stand still and
:func:`standing_measures` measures each of them.
"""

import dataclasses

import numpy as np

__all__ = ["SETTLE", "STILLNESS_TARGETS", "Stillness", "alternating_share", "standing_measures",
           "still_windows", "stillness"]

#: The standing targets: CoP deviation std per axis (m), torso rate RMS (rad/s), share of
#: cycles with an alternating joint torque.
STILLNESS_TARGETS = {"cop_std": 3e-3, "rate_rms": 0.02, "alternating_share": 0.05}
#: A window opens this long (s) after the run starts (the servos settling on the carpet) and
#: after the walk's last touchdown (the landing's transient).
SETTLE = (0.2, 0.5)


@dataclasses.dataclass(frozen=True)
class Stillness:
    """The three stillness measures of a window (module doc)."""

    cop_std: tuple
    rate_rms: float
    alternating_share: float

    def meets_targets(self, targets=STILLNESS_TARGETS):
        """Whether every measure is within ``targets``."""
        return (max(self.cop_std) <= targets["cop_std"]
                and self.rate_rms <= targets["rate_rms"]
                and self.alternating_share <= targets["alternating_share"])


def alternating_share(signal, threshold=0.1):
    """Largest share over the columns of ``signal`` (N, n) of the samples ``k`` (of the
    ``N - 2`` with a neighbour on each side) where it rises by more than ``threshold`` into
    ``k`` and falls by more than ``threshold`` out of it, or falls and then rises."""
    x = np.asarray(signal, float)
    x = x[:, np.newaxis] if x.ndim == 1 else x
    if x.shape[0] < 3:
        return 0.0
    step = np.diff(x, axis=0)
    before, after = step[:-1], step[1:]
    flips = (((before > threshold) & (after < -threshold))
             | ((before < -threshold) & (after > threshold)))
    return float(np.max(np.mean(flips, axis=0)))


def stillness(result, t0, t1, threshold=0.1):
    """The stillness measures (:class:`Stillness`) of ``result`` over ``t0 <= t <= t1``.

    Parameters
    ----------
    result : RunResult
        Its ``time``, ``cop`` and ``zmp_desired`` (N, 2), ``plant_v`` (the floating base's
        angular velocity first) and ``control`` (the joint torques).
    t0, t1 : float
        The window (s).
    threshold : float
        The torque change (N m) that counts as a rise or a fall.
    """
    window = (result.time >= t0) & (result.time <= t1)
    if np.count_nonzero(window) < 3:
        raise ValueError(f"the window [{t0}, {t1}] s holds fewer than 3 samples")
    deviation = result.cop[window] - result.zmp_desired[window]
    deviation = deviation[~np.isnan(deviation).any(axis=1)]
    cop_std = tuple(float(s) for s in np.std(deviation, axis=0)) if deviation.size else (
        float("nan"), float("nan"))
    rate = np.linalg.norm(np.asarray(result.plant_v)[window, :3], axis=1)
    return Stillness(cop_std=cop_std, rate_rms=float(np.sqrt(np.mean(rate**2))),
                     alternating_share=alternating_share(result.control[window], threshold))


def still_windows(result, settle=SETTLE):
    """``{name: (t0, t1)}``: the windows (s) of ``result`` in which both feet stay planned down.

    From the plan's stance schedule (``result.stance``): a plan with no swing has one window,
    ``"stand"``, from ``settle[0]`` to the run's end; a walk has ``"start"``, from
    ``settle[0]`` to its first planned lift-off (the planned weight shift onto the first
    stance foot included), and ``"end"``, from ``settle[1]`` after its last planned
    touchdown to the run's end, where the run reaches it. A run that falls ends at the fall.
    A window shorter than three samples is left out.
    """
    if result.stance is None:
        raise ValueError("the stillness windows need the plan's stance schedule in the result")
    time = np.asarray(result.time)
    end = float(result.fall_time) if result.fell else float(time[-1])
    up = np.flatnonzero(np.any(np.asarray(result.stance) < 0.5, axis=1))
    if up.size == 0:
        windows = {"stand": (settle[0], end)}
    else:
        windows = {"start": (settle[0], float(time[max(up[0] - 1, 0)]))}
        if up[-1] + 1 < time.size:
            windows["end"] = (float(time[up[-1] + 1]) + settle[1], end)
    return {name: (t0, t1) for name, (t0, t1) in windows.items()
            if np.count_nonzero((time >= t0) & (time <= t1)) >= 3}


def standing_measures(result, threshold=0.1):
    """``{window: {"t0", "t1", "cop_std", "rate_rms", "alternating_share", "meets"}}`` of
    every window of :func:`still_windows` (:func:`stillness` on each; plain floats, for a
    study's rows)."""
    out = {}
    for name, (t0, t1) in still_windows(result).items():
        s = stillness(result, t0, t1, threshold)
        out[name] = {"t0": t0, "t1": t1, "cop_std": list(s.cop_std), "rate_rms": s.rate_rms,
                     "alternating_share": s.alternating_share,
                     "meets": bool(s.meets_targets())}
    return out
