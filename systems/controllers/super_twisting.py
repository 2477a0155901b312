"""Adaptive super-twisting sliding mode on the nominal model (exo paper eqs. 3-4).

After Shtessel, Taleb & Plestan (2012), the paper's reference [5].
"""

import dataclasses

import numpy as np
import pydrake.symbolic as sym

from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.sliding_mode import ModelBasedLaw, check_model_damping
from smclab.systems.controllers.symbolic import abs_, is_symbolic, sgn, sqrt_abs

__all__ = ["SuperTwistingController", "SuperTwistingGains"]


@dataclasses.dataclass(frozen=True)
class SuperTwistingGains(Gains):
    """Gains of the adaptive super-twisting law (eqs. 3-4).

    ``lam`` is the sliding surface's slope; ``a0`` the initial gain ``A(0)``; ``eps`` sets
    ``beta = 2 eps A``; ``w1`` and ``gamma1`` the adaptation rate ``W1 sqrt(gamma1 / 2)``;
    ``mu`` the band ``|S| < mu`` in which ``A`` shrinks; ``a_m`` the floor below which ``A``
    rises at ``eta``. The paper prints no values. Ours: ``lam = 15`` as the SMC's;
    ``A`` adapts to the level at which the 1 ms discretisation itself keeps ``|S|`` near
    ``mu`` (a sampled super-twisting settles into a 2-cycle with ``|S| ~ (T A / 2 M_ii)^2``),
    so ``a0 = 20 N m s^1/2`` and a rate ``W1 sqrt(gamma1/2) = 200 N m s^-1/2`` per second only
    set how fast it gets there; ``eps = 2`` (``beta / 2 = 2 A`` per second); ``mu = 0.05
    rad/s``; ``a_m = 2``, ``eta = 50``. ``model_damping`` as in
    :class:`~smclab.systems.controllers.sliding_mode.SlidingModeGains` (1: eq. 3 with the
    printed ``tau_hat``).
    """

    lam: float | np.ndarray = 15.0    # 1/s
    a0: float | np.ndarray = 20.0     # initial A
    eps: float | np.ndarray = 2.0     # beta = 2 eps A
    w1: float | np.ndarray = 200.0    # W1 of eq. 4
    gamma1: float | np.ndarray = 2.0  # gamma1 of eq. 4 (sqrt(gamma1/2) = 1)
    mu: float | np.ndarray = 0.05     # rad/s: adaptation band
    a_m: float | np.ndarray = 2.0     # floor of A
    eta: float | np.ndarray = 50.0    # rate of A at or below the floor (1/s units of A)
    model_damping: float | np.ndarray = 1.0  # nu: 1 = tau_hat as printed

    BOUNDS = {"lam": (1.0, 40.0), "a0": (0.0, 200.0), "eps": (0.0, 20.0),
              "w1": (0.0, 2000.0), "gamma1": (0.0, 10.0), "mu": (0.0, 1.0),
              "a_m": (0.1, 50.0), "eta": (0.0, 500.0), "model_damping": (0.0, 1.0)}
    POSITIVE = ("lam", "a_m")
    TUNABLE = ("lam", "a0", "eps", "w1", "mu")

    def check(self):
        check_model_damping(self)


def _where_positive(value, if_positive, otherwise):
    """``if_positive`` where ``value > 0``, else ``otherwise`` (floats or expressions)."""
    if not any(map(is_symbolic, (value, if_positive, otherwise))):
        return np.where(value > 0, if_positive, otherwise)
    value, a, b = np.broadcast_arrays(*(np.asarray(v, dtype=object)
                                        for v in (value, if_positive, otherwise)))
    return np.array([sym.if_then_else(_expression(c) > 0, _expression(p), _expression(q))
                     for c, p, q in zip(value.flat, a.flat, b.flat)], dtype=object)


def _expression(value):
    return value if isinstance(value, sym.Expression) else sym.Expression(
        value if isinstance(value, sym.Variable) else float(value))


class SuperTwistingController(ModelBasedLaw):
    """Adaptive super-twisting, eqs. 3-4 of the exo paper.

    ``u = tau_hat + w``, ``w = -A sqrt|S| sgn(S) + v``, ``dv/dt = -(beta/2) sgn(S)``,
    ``beta = 2 eps A``; ``dA/dt = W1 sqrt(gamma1/2) sgn(|S| - mu)`` while ``A > a_m``, else
    ``eta``. ``S = de/dt + lam e`` with ``e = q - q_d`` (the paper prints ``+A sqrt|S| sgn S``;
    with ``S`` from ``q - q_d`` the minus sign is the stabilising one), and ``tau_hat`` the
    nominal model's ``M (a_d - lam de/dt) + C + G`` (exo paper eq. 2).

    Internal discrete state, per joint: ``A`` (starts at ``a0``) and ``v`` (starts at 0),
    advanced by forward Euler at each tick from the current values:
    ``v_{k+1} = v_k - T eps A_k sgn(S_k)``, ``A_{k+1} = A_k + T rate_k``.

    Parameters
    ----------
    num_joints : int
    gains : SuperTwistingGains
    period : float
        Update period (s).
    model : NominalModel, optional
        The controller's nominal model (may differ from the plant); ``None``: ``tau_hat = 0``.
    """

    def __init__(self, num_joints, gains=None, period=1e-3, model=None):
        gains = SuperTwistingGains() if gains is None else gains
        if not isinstance(gains, SuperTwistingGains):
            raise ValueError(f"gains must be SuperTwistingGains, got {type(gains).__name__}")
        super().__init__(num_joints, period, internal_layout={
            "A": gains.per_joint("a0", int(num_joints)), "v": np.zeros(int(num_joints))})
        self._set_gains(gains, SuperTwistingGains)
        n = self._n
        self._lam = gains.per_joint("lam", n)
        self._half_beta_over_a_T = gains.per_joint("eps", n) * self._period  # beta/2 = eps A
        self._rate_T = (gains.per_joint("w1", n) * np.sqrt(gains.per_joint("gamma1", n) / 2)
                        * self._period)
        self._eta_T = gains.per_joint("eta", n) * self._period
        self._mu = gains.per_joint("mu", n)
        self._a_m = gains.per_joint("a_m", n)
        self._attach_model(model, gains)

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick: ``w_k = -A_k sqrt|S_k| sgn S_k + v_k`` and the Euler steps of ``v`` and
        ``A`` (eqs. 3-4)."""
        n = self._n
        a, v = internal[:n], internal[n:]
        s = self.sliding_variable(x, x_desired)
        sign = sgn(s)
        w = -a * sqrt_abs(s) * sign + v
        v_next = v - self._half_beta_over_a_T * a * sign
        step = _where_positive(a - self._a_m, self._rate_T * sgn(abs_(s) - self._mu),
                               self._eta_T)
        return w, (a + step, v_next)
