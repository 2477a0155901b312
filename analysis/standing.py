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
"""

import dataclasses

import numpy as np

__all__ = ["STILLNESS_TARGETS", "Stillness", "alternating_share", "stillness"]

#: The standing targets: CoP deviation std per axis (m), torso rate RMS (rad/s), share of
#: cycles with an alternating joint torque.
STILLNESS_TARGETS = {"cop_std": 3e-3, "rate_rms": 0.02, "alternating_share": 0.05}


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
