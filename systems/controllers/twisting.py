"""Twisting second-order sliding mode (arm paper eq. 10)."""

import dataclasses

import numpy as np

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.symbolic import SymbolicLaw, sgn

__all__ = ["TwistingController", "TwistingGains"]


@dataclasses.dataclass(frozen=True)
class TwistingGains(Gains):
    """Gains of ``u = c1 sgn(e) + c2 sgn(de/dt)``, ``e = q_d - q``.

    Defaults are the arm paper's PSO result (Table 3).
    """

    c1: float | np.ndarray = 32.0  # arm paper Table 3
    c2: float | np.ndarray = 18.2  # arm paper Table 3

    BOUNDS = {"c1": (0.0, 35.0), "c2": (0.0, 35.0)}  # arm paper Table 2
    POSITIVE = ("c1", "c2")
    TUNABLE = ("c1", "c2")

    def check(self):
        c1, c2 = np.asarray(self.c1), np.asarray(self.c2)
        if c1.ndim and c2.ndim and c1.shape != c2.shape:
            raise ValueError(f"gain 'c2' has {c2.size} entries but 'c1' has {c1.size}")
        # The twisting condition c1 > c2 > 0 (arm paper, after eq. 10).
        if np.any(c1 <= c2):
            raise ValueError(f"gain 'c1' must exceed 'c2' (twisting condition c1 > c2 > 0), "
                             f"got c1={self.c1!r}, c2={self.c2!r}")


class TwistingController(SymbolicLaw, JointController):
    """Twisting controller: ``u = c1 sgn(q_d - q) + c2 sgn(v_d - v)`` per joint.

    Memoryless apart from the zero-order hold of ``control``; ports per
    :class:`~smclab.systems.controllers.base.JointController` (``desired_acceleration`` is
    declared for the common contract and not read). The law is :meth:`next_state`, on floats
    or symbolic expressions: this class runs it in Python, ``TwistingController.cpp(num_joints,
    gains, period)`` in C++ (:mod:`~smclab.systems.controllers.symbolic`).

    Parameters
    ----------
    num_joints : int
        Number of joints.
    gains : TwistingGains
        Scalar or per-joint gains.
    period : float
        Update period in seconds (default 1 ms).
    """

    def __init__(self, num_joints, gains=None, period=1e-3):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, TwistingGains)
        self._c1 = gains.per_joint("c1", self._n)
        self._c2 = gains.per_joint("c2", self._n)

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick: ``u = c1 sgn(e) + c2 sgn(de/dt)`` (eq. 10), no internal state."""
        n = self._n
        signs = sgn(x_desired - x)  # (sgn e, sgn de/dt)
        return self._c1 * signs[:n] + self._c2 * signs[n:], ()
