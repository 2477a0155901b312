"""Curves shared by the planners, on a normalised time ``tau`` in [0, 1].

:func:`minimum_jerk` is the one rest-to-rest quintic of the package and :func:`swing_bump` the
exo's swing-clearance profile: the exo gait's feet (:mod:`smclab.planning.exo.foot_path`) use
both, the NAO swing foot (:mod:`smclab.planning.nao.swing`) the quintic alone.
"""

import numpy as np

__all__ = ["minimum_jerk", "swing_bump"]


def minimum_jerk(tau):
    """``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` and its first two derivatives, ``tau`` in [0, 1].

    Rest-to-rest: ``s, s', s''`` are ``0, 0, 0`` at ``tau = 0`` and ``1, 0, 0`` at ``tau = 1``.
    ``tau`` is clipped to [0, 1], so the curve holds its end values outside.

    Parameters
    ----------
    tau : float or array_like
        Normalised time.

    Returns
    -------
    s, ds, dds : ndarray
        The curve and its first and second derivatives with respect to ``tau``, shaped like
        ``tau``.
    """
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return (tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2,
            60 * tau * (1 - tau) * (1 - 2 * tau))


def swing_bump(tau):
    """``64 tau^3 (1 - tau)^3``: 0 at both ends, 1 at mid-swing, flat to second order at the ends.

    Parameters
    ----------
    tau : float or array_like
        Normalised time, clipped to [0, 1].

    Returns
    -------
    ndarray
        The bump, shaped like ``tau``.
    """
    tau = np.clip(tau, 0.0, 1.0)
    return 64 * tau**3 * (1 - tau) ** 3
