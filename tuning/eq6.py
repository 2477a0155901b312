"""The exo paper's eq. 6 on a walk, with the terms it sums and the ZMP samples it skips.

The ZMP is the ground reaction's moment divided by its normal force, so it is undefined in
flight and meaningless where the total normal ground force is a small fraction of the body
weight (a heel strike's first millisecond, a lift-off): there a rounding-sized moment puts it
metres from the feet, and a handful of such samples can outweigh a whole walk's ZMP error.
:func:`eq6_terms` counts a sample's ZMP error only where the normal force is at least
:data:`ZMP_MIN_NORMAL_FORCE` of the body weight (and the ZMP is finite), and reports how many
samples it skipped.
"""

import numpy as np

__all__ = ["FALL_COST_PER_SECOND", "ZMP_MIN_NORMAL_FORCE", "eq6_terms"]

#: What a fall costs per second of the horizon not walked (see :func:`eq6_terms`).
FALL_COST_PER_SECOND = 1.0

#: The share of the body weight the total normal ground force must reach for a sample's ZMP to
#: count in eq. 6. At 5 % of the exo's weight a moment error of 1 N m moves the ZMP by about
#: 2 cm; at the near-zero forces of an impact it moves it by metres.
ZMP_MIN_NORMAL_FORCE = 0.05


def eq6_terms(result, theta_desired, duration, weight, min_normal=ZMP_MIN_NORMAL_FORCE):
    """Eq. 6 of the exo paper, ``int |zmp - zmp_des|^2 dt + sum_i int e_i^2 dt``, and its parts.

    The sum runs over the seven tracked angles (six joints plus the trunk pitch, the floating
    base's, against ``theta_desired(t)``); ``zmp_des`` is the plan's, the middle of the
    planned support polygon. Only the sagittal (x) ZMP counts: the planar walker's lateral
    moments are taken by its planar joint, not the ground. A sample adds to the ZMP integral
    only where its ZMP is finite and the total normal ground force is at least
    ``min_normal * weight``. A walk that fell at ``t_f`` is charged
    :data:`FALL_COST_PER_SECOND` per second of ``duration - t_f`` on top (a steady error of
    1 rad on one angle), so a fall always costs more than walking on.

    Parameters
    ----------
    result : RunResult
        An exo run (``zmp``, ``zmp_desired``, ``normal_force``, ``plant_q``).
    theta_desired : callable
        ``theta_desired(t) -> (theta, ...)`` the trunk pitch reference (``TorsoTrajectory``).
    duration : float
        The horizon the walk was meant to last (s).
    weight : float
        The body weight (N).
    min_normal : float
        The share of ``weight`` under which a sample's ZMP is undefined.

    Returns
    -------
    dict
        ``cost`` (the sum), ``zmp`` (the ZMP integral), ``tracking`` (the angles' integral),
        ``fall`` (the fall's charge), ``zmp_skipped`` (samples whose ZMP did not count:
        undefined or under the force threshold), ``zmp_skipped_low_force`` (those of them
        with a finite ZMP, skipped for the force alone), ``fell`` and ``fall_time``
        (``None`` for a walk that did not fall).

    Raises
    ------
    ValueError
        For a result without ``normal_force``, a weight that is not positive or a negative
        ``min_normal``.
    """
    if result.normal_force is None:
        raise ValueError("eq. 6 needs the run's normal_force (a walker's result)")
    if not min_normal >= 0:
        raise ValueError(f"min_normal must be >= 0, got {min_normal!r}")
    weight = float(weight)
    if not weight > 0:
        raise ValueError(f"weight must be > 0 N, got {weight!r}")
    dt = result.metadata.get("controller_period", 1e-3)
    zmp_gap = result.zmp[:, 0] - result.zmp_desired[:, 0]
    finite = np.isfinite(zmp_gap)
    counted = finite & (result.normal_force[:, 0] >= min_normal * weight)
    zmp_term = float(np.sum(np.where(counted, zmp_gap, 0.0) ** 2) * dt)
    pitch = result.plant_q[:, 2]  # base (x, z, pitch) come first
    errors = np.column_stack([result.error, np.asarray(theta_desired(result.time)[0]) - pitch])
    tracking = float(np.sum(errors ** 2) * dt)
    fall = (FALL_COST_PER_SECOND * max(0.0, duration - float(result.fall_time))
            if result.fell else 0.0)
    return {"cost": zmp_term + tracking + fall, "zmp": zmp_term, "tracking": tracking,
            "fall": fall, "zmp_skipped": int(np.sum(~counted)),
            "zmp_skipped_low_force": int(np.sum(finite & ~counted)), "fell": bool(result.fell),
            "fall_time": float(result.fall_time) if result.fell else None}

