"""The torso's height in the walk's standing start: the legs keep their length while they tilt.

In the standing start the torso moves sideways over the first stance foot with both soles
down, so both legs tilt by the same roll angle. At a constant torso height a tilting leg must
lengthen (by ``L (1 / cos(theta) - 1)``: 8 mm for the default walk's legs, 0.3 rad from
upright at the first lift-off), and with the knee bent close to straight that takes a large
motion of the knee and both pitch joints.
Every joint that moves under the NAO's 10 ms command hold carries a torque sawtooth of
``Kp v h`` at the cycle's frequency, which rocks the torso and which the gyro, sampled on that
cycle, reads at the same phase every time. :func:`start_heights` lowers the torso instead, from
a start standing that much taller, so that the legs keep the length they have at the first
lift-off and the pitch joints stay still; the height it then stays at is the walk's.

The hip and ankle rolls still carry the sideways shift, at a speed set by the first weight
shift's length. :func:`still_start` slows that shift (:data:`STILL_SHIFT`, after
:data:`STILL_REST` at rest) with the legs keeping their length, for a start that stands still
by :mod:`smclab.analysis.standing`'s targets; the leg IK checks the slower plan's posture against
the joint limits (the first side step's ankle roll included), as any plan's.
"""

import dataclasses

import numpy as np

from smclab.planning.nao.ik import FOOT_HEIGHT, HIP_OFFSET

__all__ = ["STILL_REST", "STILL_SHIFT", "start_heights", "still_start"]

#: The still start's first weight shift (s): the CoM moves onto the first stance foot slowly
#: enough that the rolls' held-command ripple and the carpet's yield under the moving load keep
#: the torso's rate under its standing target on every study carpet.
STILL_SHIFT = 1.7
#: Rest (s) before the still start's shift: the servos settle on the carpet before the CoM
#: moves (the stillness window opens at 0.2 s, :data:`~smclab.analysis.standing.SETTLE`).
STILL_REST = 0.3


def still_start(params, shift=STILL_SHIFT, rest=STILL_REST):
    """``params`` with the still standing start: the legs keep their length and the first
    weight shift lasts ``shift`` seconds after ``rest`` seconds at rest.

    Parameters
    ----------
    params : WalkParameters
    shift, rest : float
        The first weight shift's length and the rest before it (s).

    Returns
    -------
    WalkParameters
        ``keep_leg_length`` on, ``timing.initial = rest + shift`` and ``timing.shift = shift``;
        everything else as in ``params``.
    """
    timing = dataclasses.replace(params.timing, initial=rest + shift, shift=shift)
    return dataclasses.replace(params, keep_leg_length=True, timing=timing)


def start_heights(torso, left, right, lift):
    """Torso heights (K,) that keep both legs at their length of sample ``lift`` until then.

    Parameters
    ----------
    torso : (K, 3) ndarray
        The torso's planned positions (m), at the walk's height ``torso[lift, 2]`` throughout.
    left, right : (K, 3) ndarray
        The soles' positions (m); both are on the ground up to sample ``lift``.
    lift : int
        The first lift-off's sample (none before it swings).

    Returns
    -------
    ndarray
        ``torso[:, 2]`` with the samples up to ``lift`` replaced by the height at which the two
        legs' mean length (hip to ankle) equals theirs at ``lift``; the other samples as given.
    """
    heights = np.array(torso[:, 2], dtype=float)
    if lift <= 0:
        return heights
    rows = slice(0, lift + 1)
    horizontal, vertical = [], []
    for side, sole in (("left", left), ("right", right)):
        leg = torso[rows] + HIP_OFFSET[side] - (sole[rows] + np.array([0.0, 0.0, FOOT_HEIGHT]))
        length_sq = float(leg[-1] @ leg[-1])
        horizontal.append(length_sq - np.sum(leg[:, :2] ** 2, axis=1))
        vertical.append(leg[-1, 2])
    # Each leg's hip height above its ankle at its own length; the soles share one plane here.
    drop = np.mean([np.sqrt(h) for h in horizontal], axis=0) - np.mean(vertical)
    heights[rows] = torso[lift, 2] + drop
    return heights
