"""Implicit (backward-Euler) twisting: the two set-valued signs solved at the next tick.

After Huber, Acary, Brogliato & Plestan (implicit twisting, CDC 2014 / IEEE TIE 2016): the
twisting law's ``Sgn(e)`` and ``Sgn(de/dt)`` are taken at the next tick's predicted error, so
near the origin the control is the piecewise-linear torque that lands the prediction there,
not a sign that flips every tick.
"""

import dataclasses

import numpy as np
import pydrake.symbolic as sym

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.implicit_smc import check_inertia_share, predicted_inertia
from smclab.systems.controllers.symbolic import SymbolicLaw, clip, is_symbolic, sgn
from smclab.systems.controllers.twisting import TwistingGains

__all__ = ["ImplicitTwistingController", "ImplicitTwistingGains", "median"]


def _expression(value):
    return value if isinstance(value, sym.Expression) else sym.Expression(value)


def _pairwise(numeric, symbolic, a, b):
    """``numeric(a, b)`` on numbers, ``symbolic`` entry by entry on expressions."""
    if not (is_symbolic(a) or is_symbolic(b)):
        return numeric(a, b)
    pairs = np.broadcast_arrays(np.asarray(a, dtype=object), np.asarray(b, dtype=object))
    out = [symbolic(_expression(p), _expression(q)) for p, q in zip(*(p.flat for p in pairs))]
    return np.array(out, dtype=object).reshape(pairs[0].shape)


def median(low_or_high, middle, high_or_low):
    """Per entry, the median of three values (floats or expressions): ``middle`` clamped
    between the other two, in either order."""
    low = _pairwise(np.minimum, sym.min, low_or_high, high_or_low)
    high = _pairwise(np.maximum, sym.max, low_or_high, high_or_low)
    return _pairwise(np.maximum, sym.max, low, _pairwise(np.minimum, sym.min, high, middle))


@dataclasses.dataclass(frozen=True)
class ImplicitTwistingGains(TwistingGains):
    """Gains of the implicit twisting law: the explicit one's ``c1 > c2 > 0`` (N m) and
    ``inertia_share`` (``rho`` in ``(0, 1]``), the share of the robot's apparent inertia
    ``1 / (M^-1)_ii`` the prediction uses (as in
    :class:`~smclab.systems.controllers.implicit_smc.ImplicitSmcGains`)."""

    inertia_share: float | np.ndarray = 0.5  # rho

    BOUNDS = {**TwistingGains.BOUNDS, "inertia_share": (0.05, 1.0)}
    POSITIVE = ("c1", "c2", "inertia_share")

    def check(self):
        super().check()
        check_inertia_share(self)


class ImplicitTwistingController(SymbolicLaw, JointController):
    """Implicit twisting, per joint, on the double integrator the law assumes.

    With ``e = q_d - q``, the predicted inertia ``m = rho / (M^-1)_ii`` and the period ``h``,
    the law's model of one tick is the semi-implicit Euler step of ``m d2e/dt2 = -u``, and the
    signs are taken at its end:

    .. math::

        \\dot e_{k+1} = \\dot e_k - \\frac{h}{m} u_k, \\quad
        e_{k+1} = e_k + h \\dot e_{k+1}, \\quad
        u_k \\in c_1 \\mathrm{Sgn}(e_{k+1}) + c_2 \\mathrm{Sgn}(\\dot e_{k+1}).

    ``u_k`` enters both predictions, so this is the scalar inclusion
    ``0 in u + c1 Sgn(u - u_e) + c2 Sgn(u - u_v)`` with ``u_e = m (e + h de/dt) / h^2`` and
    ``u_v = m de/dt / h``: strictly monotone in ``u``, so its solution is unique, and it is

    .. math::

        u_k = \\mathrm{clip}\\big(\\mathrm{median}(u_e,\\ (c_1 - c_2)\\,\\mathrm{sgn}(e_k),\\
              u_v),\\ c_1 + c_2\\big)

    (``u_e - u_v = m e_k / h^2`` orders the two break points). Far from the origin it is the
    explicit law's ``c1 sgn(e) + c2 sgn(de/dt)`` at the predicted signs; near it a linear
    torque that brings the prediction to ``e = de/dt = 0``. The map is continuous in the state.
    Memoryless; ports per :class:`~smclab.systems.controllers.base.JointController`
    (``desired_acceleration`` not read); ``.cpp(num_joints, gains, period,
    joint_inertia=...)`` runs it in C++.

    Parameters
    ----------
    num_joints : int
    gains : ImplicitTwistingGains
    period : float
        Update period ``h`` (s).
    joint_inertia : array_like
        The robot's ``1 / (M^-1)_ii`` per joint (kg m^2; the registry's ``joint_inertia``).
    """

    odd = True

    @staticmethod
    def output_bound(gains):
        """``|u| <= c1 + c2``."""
        return np.asarray(gains.c1) + np.asarray(gains.c2)

    def __init__(self, num_joints, gains=None, period=1e-3, joint_inertia=None):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, ImplicitTwistingGains)
        c1, c2 = gains.per_joint("c1", self._n), gains.per_joint("c2", self._n)
        self._sum, self._difference = c1 + c2, c1 - c2
        inertia = predicted_inertia(gains, joint_inertia, self._n, "twisting_implicit")
        h = self.period
        self._position_gain, self._velocity_gain = inertia / h ** 2, inertia / h

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick: ``u = clip(median(u_e, (c1 - c2) sgn e, u_v), c1 + c2)``."""
        n = self._n
        error = x_desired - x  # (e, de/dt)
        e, rate = error[:n], error[n:]
        to_origin = self._position_gain * (e + self.period * rate)  # u_e
        to_rest = self._velocity_gain * rate  # u_v
        return clip(median(to_origin, self._difference * sgn(e), to_rest), self._sum), ()
