"""Robust integral of the sign of the error, RISE (arm paper eqs. 5-8)."""

import dataclasses

import numpy as np

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.symbolic import SymbolicLaw, sgn

__all__ = ["RiseController", "RiseGains"]


@dataclasses.dataclass(frozen=True)
class RiseGains(Gains):
    """Gains of the RISE law.

    ``ks``, ``beta1`` and ``alpha2`` default to the arm paper's PSO result (Table 4).
    The paper never states ``alpha1`` (eq. 6); we default to ``alpha1 = 4`` rad/s. Linearised
    about a joint of inertia ``m``, RISE closes the loop ``m s^3 + k s^2 + k (alpha1 + alpha2) s
    + k alpha1 alpha2 = 0`` with ``k = ks + 1``, which Routh's test keeps stable only while
    ``k (alpha1 + alpha2) > m alpha1 alpha2``. With the paper's ``ks, alpha2`` and the arm
    stretched out, joint 1 alone (``m = M11 = 4.22 kg m^2``) gives ``alpha1 < 7.9``; with all
    three joints free the same gains act on every joint, the loop splits along the
    eigenvectors of ``M``, and its heaviest mode (``m = 5.25``) gives ``alpha1 < 6.05``
    (:mod:`smclab.analysis.stability` finds slightly lower ones on the linearised, sampled 1 ms
    closed loop). The default ``alpha1 = 4`` therefore keeps a gain margin of about 1.5. Once
    ``e2`` is held near zero the position error decays as ``exp(-alpha1 t)``. It is tunable
    with the others.
    """

    ks: float | np.ndarray = 25.32  # arm paper Table 4
    beta1: float | np.ndarray = 16.7  # arm paper Table 4
    alpha1: float | np.ndarray = 4.0  # not in the paper; see the class docstring
    alpha2: float | np.ndarray = 29.3  # arm paper Table 4

    BOUNDS = {  # arm paper Table 2 for the paper's three; alpha1 searched over the same box
        "ks": (0.0, 35.0), "beta1": (0.0, 35.0), "alpha1": (0.0, 35.0), "alpha2": (0.0, 35.0)}
    POSITIVE = ("alpha1", "alpha2")
    TUNABLE = ("ks", "beta1", "alpha2")


class RiseController(SymbolicLaw, JointController):
    """RISE feedback, discretised at a fixed period.

    With ``e1 = q_d - q`` and ``e2 = de1/dt + alpha1 e1`` (eqs. 5-6), the law of eq. 8 is
    ``u(t) = (ks+1) e2(t) - (ks+1) e2(0) + I(t)`` with
    ``dI/dt = (ks+1) alpha2 e2 + beta1 sgn(e2)``, ``I(0) = 0``. At tick ``k`` the control uses
    ``I_k``, then ``I`` advances by forward Euler: ``I_{k+1} = I_k + T (...)``.

    Internal discrete state ``[integral (I, n), e2_initial (e2(0), n)]``, entries named in
    :attr:`internal_state_names` and read with ``internal_state(context, name)``.

    ``e2(0)`` is latched from the inputs by an initialization event, so a Simulator sets it in
    ``Initialize()`` and the periodic update tests nothing. With a discrete plant that is the
    error at the initial state: Drake steps the plant (an unrestricted update) before the
    controllers' discrete updates at the same instant, so the first tick, at t = 0, already
    reads the state one plant step later and its ``u = (ks+1) (e2 - e2(0))`` is small but not
    zero. ``e2(0)`` is NaN until latched: an update forced on a fresh context with
    ``CalcForcedDiscreteVariableUpdate`` (no Simulator) latches it first from the same inputs,
    so that first forced update outputs ``u = 0``.

    The law is :meth:`next_state`, on floats or symbolic expressions: this class runs it in
    Python, ``RiseController.cpp(num_joints, gains, period)`` in C++
    (:mod:`~smclab.systems.controllers.symbolic`), with the same trajectory.

    Parameters
    ----------
    num_joints : int
        Number of joints.
    gains : RiseGains
        Scalar or per-joint gains.
    period : float
        Update period in seconds (default 1 ms).
    """

    def __init__(self, num_joints, gains=None, period=1e-3):
        super().__init__(num_joints, period, internal_layout={
            "integral": np.zeros(num_joints), "e2_initial": np.full(num_joints, np.nan)})
        gains = self._set_gains(gains, RiseGains)
        n = self._n
        self._k = gains.per_joint("ks", n) + 1.0
        self._beta1 = gains.per_joint("beta1", n)
        self._alpha1 = gains.per_joint("alpha1", n)
        self._k_alpha2_T = self._k * gains.per_joint("alpha2", n) * self._period
        self._beta1_T = self._beta1 * self._period

    def _e2(self, x, x_desired):
        # eq. 6, e2 = de1/dt + alpha1 e1, on floats or expressions
        error = x_desired - x  # (e1, de1/dt), eq. 5
        return error[self._n:] + self._alpha1 * error[:self._n]

    def _initialize(self, context, x, x_desired, internal):
        internal[self._n:] = self._e2(x, x_desired)  # latch e2(0)

    def _is_initialized(self, internal):
        return not np.isnan(internal[self._n])

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick: ``u_k = (ks+1) (e2_k - e2(0)) + I_k`` (eq. 8), and the forward-Euler step
        ``I_{k+1} = I_k + T ((ks+1) alpha2 e2_k + beta1 sgn(e2_k))``; ``e2(0)`` is kept."""
        n = self._n
        e2 = self._e2(x, x_desired)
        integral, e2_initial = internal[:n], internal[n:]
        u = self._k * (e2 - e2_initial) + integral
        integral_next = integral + (self._k_alpha2_T * e2 + self._beta1_T * sgn(e2))
        return u, (integral_next, e2_initial)
