"""Feet trajectories of a footstep plan: stance feet fixed, swing feet on a smooth arc.

The swing foot's height follows the bump ``h 64 t^3 (1 - t)^3``
(:func:`smclab.planning.curves.swing_bump`, ``t`` the normalised swing time) and its horizontal
motion the minimum-jerk quintic ``s = 10 u^3 - 15 u^4 + 6 u^5``
(:func:`smclab.planning.curves.minimum_jerk`) over the middle part ``u = (t - a) / (b - a)`` of
the swing (:data:`HORIZONTAL_WINDOW`): both start and end with zero velocity and acceleration,
and the foot rises before it moves and lands vertically, so a foot that sags a few millimetres
under its servo does not drag on the carpet."""

import numpy as np

from smclab.planning.curves import minimum_jerk, swing_bump

__all__ = ["HORIZONTAL_WINDOW", "feet_trajectories"]

#: Fractions of the swing time between which the foot moves horizontally.
HORIZONTAL_WINDOW = (0.15, 0.85)


def feet_trajectories(plan, times, clearance, ground_height=0.0):
    """Ankle-frame positions of both feet at ``times``.

    Parameters
    ----------
    plan : FootstepPlan
    times : array_like, shape (K,)
    clearance : float
        Peak height of the sole above the ground during a swing (m).
    ground_height : float
        Height of the sole plane at rest (m).

    Returns
    -------
    dict
        ``{"left": (K, 3), "right": (K, 3)}`` sole positions (x, y, z) in world, and
        ``"swing"``: (K,) array of 0 (double support), 1 (left swings) or 2 (right swings).
    """
    times = np.asarray(times, dtype=float)
    feet = {}
    for foot, start in (("left", plan.left_start), ("right", plan.right_start)):
        xyz = np.empty((times.size, 3))
        xyz[:, :2] = start
        xyz[:, 2] = ground_height
        feet[foot] = xyz
    swing = np.zeros(times.size, dtype=int)
    for step in plan.steps:
        xyz = feet[step.foot]
        tau = (times - step.lift_time) / (step.land_time - step.lift_time)
        during = (tau > 0) & (tau < 1)
        after = tau >= 1
        start, target = np.asarray(step.start), np.asarray(step.target)
        a, b = HORIZONTAL_WINDOW
        s = minimum_jerk((tau[during] - a) / (b - a))[0][:, np.newaxis]
        xyz[during, :2] = start + s * (target - start)
        xyz[during, 2] = ground_height + clearance * swing_bump(tau[during])
        xyz[after, :2] = target
        swing[during] = 1 if step.foot == "left" else 2
    feet["swing"] = swing
    return feet
