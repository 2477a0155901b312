"""The inertias the TDE law's ``Abar`` is derived from: the model's (:func:`model_abar`) and the
one a torque law sees through a position servo over one hold (:func:`servo_hold_inertia`)."""

import numpy as np

from smclab.systems.controllers.gains import as_joint_vector

__all__ = ["model_abar", "servo_hold_inertia"]


def model_abar(scale, joint_inertia):
    """Per-joint ``Abar_i = scale * joint_inertia_i`` (:class:`TdeSmcGains`' ``abar_model``).

    Parameters
    ----------
    scale : float
        ``abar_model`` (> 0).
    joint_inertia : array_like
        The joints' inertias ``A_i`` as the law sees them (kg m^2, > 0).
    """
    inertia = np.asarray(joint_inertia, dtype=float)
    if inertia.ndim != 1 or not np.all(np.isfinite(inertia)) or np.any(inertia <= 0):
        raise ValueError(f"joint_inertia must be a 1-D array of finite values > 0, got "
                         f"{joint_inertia!r}")
    return float(scale) * inertia


def servo_hold_inertia(inertia, kp, kd, period):
    """The inertia a torque law sees through a position servo over one hold, per joint.

    Behind :class:`~smclab.systems.actuators.TorqueToPositionTransformer` the servo returns
    the law's torque ``tau`` at the sample, then pulls the joint back to the sampled state
    over the hold: ``J x'' + Kd x' + Kp x = tau`` for ``x = q - q_k``. The law's estimate
    divides the velocity change over the period by the period, so the inertia it sees is
    ``T / dv(T)``, ``dv(T)`` the velocity change per unit torque:
    ``(exp(s1 T) - exp(s2 T)) / (J (s1 - s2))`` with ``s1, s2`` the roots of
    ``J s^2 + Kd s + Kp`` (``T exp(s T) / J`` at a double root). Without a servo
    (``kp = kd = 0``) it is ``J``.

    Parameters
    ----------
    inertia : array_like
        The joints' inertias ``J`` (kg m^2, > 0).
    kp, kd : float or array_like
        The servo's gains (N m/rad, N m s/rad, >= 0).
    period : float
        The hold ``T`` (s, > 0).
    """
    inertia = np.asarray(inertia, dtype=float)
    n = inertia.size
    kp, kd = (as_joint_vector(g, n, name) for g, name in ((kp, "kp"), (kd, "kd")))
    T = float(period)
    out = np.empty(n)
    for i, (J, p, d) in enumerate(zip(inertia, kp, kd)):
        s1, s2 = np.roots([J, d, p]).astype(complex) if p > 0 else (0.0, -d / J)
        if abs(s1 - s2) < 1e-9 * max(1.0, abs(s1)):
            dv = T * np.exp(s1 * T) / J
        else:
            dv = (np.exp(s1 * T) - np.exp(s2 * T)) / (J * (s1 - s2))
        out[i] = T / float(np.real(dv))
    return out
