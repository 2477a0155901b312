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
"""

import numpy as np

from smclab.planning.nao.ik import FOOT_HEIGHT, HIP_OFFSET

__all__ = ["start_heights"]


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
