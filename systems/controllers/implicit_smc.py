"""Implicit (backward-Euler) first-order sliding mode on the nominal model.

The set-valued ``Sgn`` of ``u = tau_hat - K Sgn(S)`` is solved at the next tick's sliding
variable instead of read at the sampled one (Acary & Brogliato, Systems & Control Letters 59,
2010): the multiplier is a projection onto ``[-1, 1]``, so inside the projection's range the
law lands ``S`` on zero in one tick and holds it there with a constant control, where the
explicit ``-K sgn(S)`` switches every tick.
"""

import dataclasses

import numpy as np

from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.sliding_mode import ModelBasedLaw, check_model_damping
from smclab.systems.controllers.symbolic import clip

__all__ = ["ImplicitSmcController", "ImplicitSmcGains", "OneTickPredictionLaw",
           "check_inertia_share", "predicted_inertia"]


def check_inertia_share(gains):
    """``inertia_share`` must lie in ``(0, 1]`` (``ValueError`` naming it)."""
    if np.any(np.asarray(gains.inertia_share) > 1.0):
        raise ValueError(f"gain 'inertia_share' must be in (0, 1], got {gains.inertia_share!r}")


def predicted_inertia(gains, joint_inertia, n, law):
    """``rho m_i``: the per-joint inertia an implicit law predicts its next state with.

    ``joint_inertia`` is the robot's ``1 / (M^-1)_ii`` (kg m^2, ``ROBOT_DATA``); ``law`` names
    the law in the error for a missing or malformed one.
    """
    if joint_inertia is None:
        raise ValueError(f"{law} needs joint_inertia (the robot's 1 / (M^-1)_ii per joint)")
    inertia = np.asarray(joint_inertia, dtype=float)
    if inertia.shape not in ((), (n,)) or not np.all(np.isfinite(inertia)) or np.any(
            inertia <= 0):
        raise ValueError(f"{law}: joint_inertia must be {n} finite values > 0 (kg m^2), got "
                         f"{joint_inertia!r}")
    return gains.per_joint("inertia_share", n) * np.broadcast_to(inertia, (n,))


class OneTickPredictionLaw(ModelBasedLaw):
    """A model-based law whose robust part solves for the sliding variable a tick ahead,
    predicted from the joints' inertia (``self._joint_inertia``) and ``self._drift``, ``h (1 -
    nu) lam``, both set by the subclass."""

    def robust_law(self):
        """The model-free twin, with this law's joint inertia."""
        return type(self)(self._n, self.gains, self.period, joint_inertia=self._joint_inertia)

    def predicted_sliding(self, x, x_desired):
        """``S~ = S + h (1 - nu) lam de/dt``: the sliding variable a tick ahead under the
        feed-forward alone."""
        n = self._n
        return self.sliding_variable(x, x_desired) + self._drift * (x[n:] - x_desired[n:])


@dataclasses.dataclass(frozen=True)
class ImplicitSmcGains(Gains):
    """Gains of the implicit SMC ``u = tau_hat - K sigma``, ``sigma in Sgn(S_next)``.

    ``lam``, ``k`` and ``model_damping`` mean what they mean in
    :class:`~smclab.systems.controllers.sliding_mode.SlidingModeGains` (whose defaults these
    are); there is no layer width, the projection replaces it. ``inertia_share`` (``rho`` in
    ``(0, 1]``) scales the robot's apparent joint inertia ``m_i = 1 / (M^-1)_ii`` in the
    prediction. Inside the projection's range the sampled loop on ``S`` is
    ``S+ = (I - rho M^-1 diag(m)) S``; ``M^-1 diag(m)`` has a unit diagonal and eigenvalues
    up to the number of strongly coupled joints, so ``rho = 1`` can put one outside the unit
    circle, and ``rho = 0.5`` keeps them inside wherever the largest is below 4.
    """

    lam: float | np.ndarray = 15.0   # 1/s: slope of the sliding surface
    k: float | np.ndarray = 30.0     # N m: switching gain K
    model_damping: float | np.ndarray = 1.0  # nu: 1 = exo paper eq. 2 as printed
    inertia_share: float | np.ndarray = 0.5  # rho: share of 1 / (M^-1)_ii predicted with

    BOUNDS = {"lam": (1.0, 40.0), "k": (0.0, 300.0), "model_damping": (0.0, 1.0),
              "inertia_share": (0.05, 1.0)}
    POSITIVE = ("lam", "inertia_share")
    TUNABLE = ("lam", "k")

    def check(self):
        check_model_damping(self)
        check_inertia_share(self)


class ImplicitSmcController(OneTickPredictionLaw):
    """Implicit first-order SMC on the nominal model, solved exactly each tick.

    With ``e = q - q_d``, ``S = de/dt + lam e`` and ``tau_hat = M (a_d - nu lam de/dt) + C + G``
    (as :class:`~smclab.systems.controllers.sliding_mode.SlidingModeController`), the nominal
    loop gives ``dS/dt = (1 - nu) lam de/dt + M^-1 (w + disturbance)``. Per joint, with the
    predicted inertia ``m = rho / (M^-1)_ii`` and the period ``h``, the backward-Euler step

    .. math::

        S_{k+1} = \\tilde S_{k+1} - \\frac{h K}{m} \\sigma_k, \\quad
        \\sigma_k \\in \\mathrm{Sgn}(S_{k+1}), \\quad
        \\tilde S_{k+1} = S_k + h (1 - \\nu) \\lambda \\dot e_k

    has the unique solution ``sigma_k = proj_[-1, 1](m S~ / (h K))``, so

    .. math::

        u_k = \\hat\\tau_k - K \\sigma_k = \\hat\\tau_k - \\mathrm{clip}(m \\tilde S_{k+1} / h, K).

    Where ``|m S~ / h| <= K`` the law drives the predicted ``S`` to zero in one tick; beyond,
    it is ``-K sgn(S~)``. It is thus a boundary layer of width ``h K / m``, set by the period
    and the inertia instead of chosen. Memoryless apart from the zero-order hold of
    ``control``; ports as the explicit SMC's.

    Parameters
    ----------
    num_joints : int
    gains : ImplicitSmcGains
    period : float
        Update period ``h`` (s).
    model : NominalModel, optional
        The nominal model; ``None``: ``tau_hat = 0``.
    joint_inertia : array_like
        The robot's ``1 / (M^-1)_ii`` per joint (kg m^2; the registry's ``joint_inertia``).
    """

    odd = True  # without a model: (x, x_d, a_d) -> -(x, x_d, a_d) negates the control

    def __init__(self, num_joints, gains=None, period=1e-3, model=None, joint_inertia=None):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, ImplicitSmcGains)
        self._joint_inertia = joint_inertia
        self._lam = gains.per_joint("lam", self._n)
        self._k = gains.per_joint("k", self._n)
        inertia = predicted_inertia(gains, joint_inertia, self._n, "smc_implicit")
        self._gain = inertia / self.period  # m / h
        self._attach_model(model, gains)
        self._drift = self.period * (self._lam - self._model_lam)  # h (1 - nu) lam

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick's robust part ``w = -clip(m (S + h (1 - nu) lam de/dt) / h, K)``."""
        return -clip(self._gain * self.predicted_sliding(x, x_desired), self._k), ()
