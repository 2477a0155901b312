"""Feet trajectories of a footstep plan: stance feet fixed, swing feet on a smooth arc.

The swing foot's height rises over the first ``lift`` of the normalised swing time ``t``, holds
the clearance ``h``, and comes down over the last ``lift``, each part the minimum-jerk quintic
(:func:`smclab.planning.curves.minimum_jerk`). Its horizontal motion is the same quintic over
the middle part ``u = (t - a) / (b - a)`` of the swing (:data:`HORIZONTAL_WINDOW`). Every part
starts and ends with zero velocity and acceleration; the foot rises before it moves and lands
vertically. With ``lift = 0.35`` the sole is at 40 % of ``h`` (8 mm at 20 mm) when it starts to
move forward, clear of the carpet's bumps; the bump ``64 t^3 (1 - t)^3``
(:func:`~smclab.planning.curves.swing_bump`) would be at 13 % (2.7 mm) there. A turning step's
yaw follows the horizontal quintic."""

import numpy as np

from smclab.planning.curves import minimum_jerk

__all__ = ["HORIZONTAL_WINDOW", "LIFT", "feet_trajectories", "lift_profile"]

#: Fractions of the swing time between which the foot moves horizontally.
HORIZONTAL_WINDOW = (0.15, 0.85)
#: Default fraction of the swing time over which the foot rises (and, at the end, lands).
LIFT = 0.35


def lift_profile(tau, lift=LIFT, land=None):
    """Swing height over the clearance (0..1) at normalised swing times ``tau``.

    Minimum-jerk rise over ``[0, lift]``, 1 in between, minimum-jerk descent over
    ``[1 - land, 1]`` (``land`` defaults to ``lift``); both in ``(0, 0.5]``.
    """
    land = lift if land is None else land
    for name, value in (("lift", lift), ("land", land)):
        if not 0 < value <= 0.5:
            raise ValueError(f"{name} must lie in (0, 0.5], got {value!r}")
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return minimum_jerk(tau / lift)[0] * minimum_jerk((1 - tau) / land)[0]


def feet_trajectories(plan, times, clearance, ground_height=0.0, lift=LIFT, land=None):
    """Ankle-frame positions of both feet at ``times``.

    Parameters
    ----------
    plan : FootstepPlan
    times : array_like, shape (K,)
    clearance : float
        Peak height of the sole above the ground during a swing (m).
    ground_height : float
        Height of the sole plane at rest (m).
    lift : float
        Fraction of the swing time to rise, and to land (:func:`lift_profile`).

    Returns
    -------
    dict
        ``{"left": (K, 3), "right": (K, 3)}`` sole positions (x, y, z) in world,
        ``"left_yaw"``, ``"right_yaw"``: (K,) the soles' yaws (rad), and ``"swing"``: (K,)
        array of 0 (double support), 1 (left swings) or 2 (right swings).
    """
    times = np.asarray(times, dtype=float)
    feet = {}
    for foot, start in (("left", plan.left_start), ("right", plan.right_start)):
        xyz = np.empty((times.size, 3))
        xyz[:, :2] = start
        xyz[:, 2] = ground_height
        feet[foot] = xyz
        feet[f"{foot}_yaw"] = np.zeros(times.size)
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
        xyz[during, 2] = ground_height + clearance * lift_profile(tau[during], lift, land)
        xyz[after, :2] = target
        yaw = feet[f"{step.foot}_yaw"]
        yaw[during] = step.start_yaw + s[:, 0] * (step.target_yaw - step.start_yaw)
        yaw[after] = step.target_yaw
        swing[during] = 1 if step.foot == "left" else 2
    feet["swing"] = swing
    return feet
