"""Implicit (backward-Euler) super-twisting on the nominal model, solved in closed form.

After Brogliato, Polyakov & Efimov (IEEE TAC 65(8), 2020), with the approach of Acary &
Brogliato (Systems & Control Letters 59, 2010). Per joint, with ``e = q - q_d``,
``S = de/dt + lam e``, the period ``h`` and the predicted inertia ``m = rho / (M^-1)_ii``, the
super-twisting law ``w = -k1 |S|^(1/2) sgn S + v``, ``dv/dt = -k2 sgn S`` is taken at the end
of the tick, through the law's one-tick prediction ``S_{k+1} = S~ + (h / m) w_k`` (``S~`` as in
:mod:`~smclab.systems.controllers.implicit_smc`):

.. math::

    w_k = -k_1 |S_{k+1}|^{1/2} \\sigma + v_{k+1}, \\quad
    v_{k+1} = v_k - h k_2 \\sigma, \\quad \\sigma \\in \\mathrm{Sgn}(S_{k+1}).

Eliminating ``w_k`` and ``v_{k+1}`` leaves one scalar inclusion in ``S_{k+1}``,

.. math::

    \\frac{m}{h} S_{k+1} + \\big(k_1 |S_{k+1}|^{1/2} + h k_2\\big) \\sigma = p, \\quad
    p = \\frac{m}{h} \\tilde S + v_k,

whose left side is strictly increasing in ``S_{k+1}``, so its solution is unique
(:class:`ImplicitSuperTwistingController` gives it).
"""

import dataclasses

import numpy as np
import pydrake.symbolic as sym

from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.implicit_smc import (
    OneTickPredictionLaw,
    check_inertia_share,
    predicted_inertia,
)
from smclab.systems.controllers.sliding_mode import check_model_damping
from smclab.systems.controllers.symbolic import abs_, clip, is_symbolic, sqrt_abs
from smclab.systems.controllers.symbolic_math import as_expression

__all__ = ["ImplicitSuperTwistingController", "ImplicitSuperTwistingGains", "positive_part"]


def positive_part(value):
    """``max(value, 0)`` per entry, on numbers or expressions."""
    if not is_symbolic(value):
        return np.maximum(value, 0.0)
    out = [sym.max(as_expression(entry), 0.0) for entry in np.ravel(value)]
    return np.array(out, dtype=object).reshape(np.shape(value))


@dataclasses.dataclass(frozen=True)
class ImplicitSuperTwistingGains(Gains):
    """Gains of the implicit super-twisting ``w = -k1 |S|^(1/2) sgn S + v``,
    ``dv/dt = -k2 sgn S``, signs at the next tick.

    ``lam`` and ``model_damping`` mean what they mean in
    :class:`~smclab.systems.controllers.super_twisting.SuperTwistingGains`; ``k1``
    (N m (rad/s)^-1/2) and ``k2`` (N m/s) are the explicit law's ``A`` and ``beta / 2 = eps A``
    held fixed, and the defaults are that law's at its start (``k1 = a0 = 20``,
    ``k2 = eps a0 = 40``). ``inertia_share`` (``rho`` in ``(0, 1]``) scales the robot's apparent
    joint inertia in the prediction, as in
    :class:`~smclab.systems.controllers.implicit_smc.ImplicitSmcGains`. Inside the threshold
    the law brings the predicted ``S`` to zero each tick; it stays there while ``k2`` exceeds
    the rate of change of the torque it has to hold (the continuous law's condition).
    """

    lam: float | np.ndarray = 15.0   # 1/s: slope of the sliding surface
    k1: float | np.ndarray = 20.0    # N m (rad/s)^-1/2: gain of |S|^(1/2)
    k2: float | np.ndarray = 40.0    # N m/s: rate of the integral v
    model_damping: float | np.ndarray = 1.0  # nu: 1 = tau_hat as printed (exo paper eq. 2)
    inertia_share: float | np.ndarray = 0.5  # rho: share of 1 / (M^-1)_ii predicted with

    BOUNDS = {"lam": (1.0, 40.0), "k1": (0.0, 200.0), "k2": (0.0, 1000.0),
              "model_damping": (0.0, 1.0), "inertia_share": (0.05, 1.0)}
    POSITIVE = ("lam", "k1", "k2", "inertia_share")
    TUNABLE = ("lam", "k1", "k2")

    def check(self):
        check_model_damping(self)
        check_inertia_share(self)


class ImplicitSuperTwistingController(OneTickPredictionLaw):
    """Implicit super-twisting on the nominal model: ``u = tau_hat + w``, ``w`` the unique
    solution of the backward-Euler inclusion of the module docstring:

    - ``|p| <= h k2`` (inside the threshold): ``S_{k+1} = 0`` and ``sigma = p / (h k2)`` in
      ``[-1, 1]``; then ``w_k = v_{k+1} = -(m / h) S~``, the torque that lands the prediction
      on zero;
    - ``|p| > h k2``: ``sigma = sgn p`` and ``r = |S_{k+1}|^(1/2) > 0`` is the positive root of
      ``(m / h) r^2 + k1 r + h k2 - |p| = 0``, written
      ``r = 2 (|p| - h k2) / (k1 + sqrt(k1^2 + 4 (m / h)(|p| - h k2)))`` (no cancellation).

    With ``sigma = clip(p / (h k2), 1)`` and ``|p| - h k2`` replaced by its positive part, the
    two regions are one continuous map, written once in :meth:`next_state` with the symbolic
    helpers, so it runs in Python and as Drake's C++ system.

    ``tau_hat = M (a_d - nu lam de/dt) + C + G`` as in
    :class:`~smclab.systems.controllers.super_twisting.SuperTwistingController`. Internal
    discrete state, per joint: ``v`` (starts at 0), the integral term. Ports as the explicit
    law's; ``.cpp(num_joints, gains, period, joint_inertia=...)`` runs the model-free law in
    C++, and ``cpp_system()`` adds the model's C++ feed-forward.

    Parameters
    ----------
    num_joints : int
    gains : ImplicitSuperTwistingGains
    period : float
        Update period ``h`` (s).
    model : NominalModel, optional
        The nominal model; ``None``: ``tau_hat = 0``.
    joint_inertia : array_like
        The robot's ``1 / (M^-1)_ii`` per joint (kg m^2; the registry's ``joint_inertia``).
    """

    odd = True  # without a model: (x, x_d, a_d, v) -> their negatives negate w and v

    def __init__(self, num_joints, gains=None, period=1e-3, model=None, joint_inertia=None):
        super().__init__(num_joints, period, internal_layout={"v": num_joints})
        gains = self._set_gains(gains, ImplicitSuperTwistingGains)
        self._joint_inertia = joint_inertia
        n = self._n
        self._lam = gains.per_joint("lam", n)
        self._k1 = gains.per_joint("k1", n)
        self._k1_squared = self._k1 ** 2
        self._step = self.period * gains.per_joint("k2", n)  # h k2: v's largest step
        self._inverse_step = 1.0 / self._step
        inertia = predicted_inertia(gains, joint_inertia, n, "super_twisting_implicit")
        self._gain = inertia / self.period  # m / h
        self._four_gain = 4.0 * self._gain
        self._attach_model(model, gains)
        self._drift = self.period * (self._lam - self._model_lam)  # h (1 - nu) lam

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick: ``sigma = clip(p / (h k2), 1)``, ``r`` the root of the module docstring,
        ``v_{k+1} = v_k - h k2 sigma`` and ``w_k = v_{k+1} - k1 r sigma``."""
        n = self._n
        v = internal[:n]
        p = self._gain * self.predicted_sliding(x, x_desired) + v
        excess = positive_part(abs_(p) - self._step)  # |p| - h k2 outside, 0 inside
        root = 2.0 * excess / (self._k1 + sqrt_abs(self._k1_squared + self._four_gain * excess))
        sigma = clip(p * self._inverse_step, 1.0)
        v_next = v - self._step * sigma
        return v_next - self._k1 * root * sigma, (v_next,)
