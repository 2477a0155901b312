"""Joint-torque disturbances.

The papers write the disturbance on the left of the dynamics, ``M qdd + C v + G + tau_d = tau``
(arm paper eq. 1), so the force the plant receives is ``-tau_d``. Every source here outputs both
``disturbance`` (``tau_d``, for logging) and ``generalized_force`` (``-tau_d``, for the plant's
``applied_generalized_force`` port). A ball's hits are :mod:`~smclab.systems.ball_kick`'s
and, in C++ on the generalized forces, :mod:`~smclab.systems.kick_forces`' (re-exported here).
"""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, Sine

from smclab.systems.ball_kick import BallKick
from smclab.systems.kick_forces import BodyPointKick, FloatingBaseKick

__all__ = ["BallKick", "BodyPointKick", "FloatingBaseKick", "SineDisturbance",
           "arm_paper_disturbance"]


class SineDisturbance(Diagram):
    """``tau_d,j(t) = sum_k a_kj sin(w_kj t + phi_kj)``, built from Drake's C++ ``Sine``.

    Parameters
    ----------
    amplitudes, frequencies, phases : array_like
        Shape ``(n,)`` for one sine per joint or ``(K, n)`` for a sum of ``K`` sines per joint;
        amplitudes in N m, frequencies in rad/s, phases in rad.
    """

    def __init__(self, amplitudes, frequencies, phases):
        super().__init__()
        terms = []
        for name, value in (("amplitudes", amplitudes), ("frequencies", frequencies),
                            ("phases", phases)):
            array = np.asarray(value, dtype=float)
            if array.ndim == 1:
                array = array[np.newaxis, :]
            if array.ndim != 2 or array.size == 0:
                raise ValueError(f"{name} must have shape (n,) or (K, n), got {array.shape}")
            if not np.all(np.isfinite(array)):
                raise ValueError(f"{name} must be finite")
            terms.append(array)
        if not (terms[0].shape == terms[1].shape == terms[2].shape):
            raise ValueError(f"amplitudes, frequencies and phases must have one shape, got "
                             f"{terms[0].shape}, {terms[1].shape}, {terms[2].shape}")
        self.amplitudes, self.frequencies, self.phases = terms
        self.num_joints = self.amplitudes.shape[1]
        builder = DiagramBuilder()
        builder.ExportOutput(self._add_sum(builder, "disturbance", 1.0), "disturbance")
        builder.ExportOutput(self.add_force_to(builder, "generalized_force"),
                             "generalized_force")
        builder.BuildInto(self)

    def add_force_to(self, builder, name):
        """Add the sources of ``-tau_d`` alone to ``builder`` as its own systems, with no
        Diagram around them; returns their output port.

        ``-tau_d`` is the sines of negated amplitudes, not a gain on ``tau_d``: IEEE negation
        is exact and commutes with rounded products and sums, so both give the same numbers
        bitwise.

        Parameters
        ----------
        builder : DiagramBuilder
        name : str
            The name of the added ``Sine`` or, for a sum of sines, of their ``Adder`` (its
            terms are ``NAME_sineK``).

        Returns
        -------
        OutputPort
            ``-tau_d`` (the plant's generalized force).
        """
        return self._add_sum(builder, name, -1.0)

    def _add_sum(self, builder, name, sign):
        """``sign * tau_d``: one ``Sine`` per term, and an ``Adder`` over several."""
        num_terms, n = self.amplitudes.shape
        if num_terms == 1:
            return builder.AddNamedSystem(name, Sine(
                sign * self.amplitudes[0], self.frequencies[0], self.phases[0])).get_output_port(0)
        adder = builder.AddNamedSystem(name, Adder(num_terms, n))
        for k in range(num_terms):
            sine = builder.AddNamedSystem(f"{name}_sine{k}", Sine(
                sign * self.amplitudes[k], self.frequencies[k], self.phases[k]))
            builder.Connect(sine.get_output_port(0), adder.get_input_port(k))
        return adder.get_output_port()

    def value(self, t):
        """``tau_d(t)`` in closed form (for tests and plots)."""
        t = np.asarray(t, dtype=float)[..., np.newaxis, np.newaxis]
        return np.sum(self.amplitudes * np.sin(self.frequencies * t + self.phases), axis=-2)


def arm_paper_disturbance(scale=1.0):
    """``tau_d = scale * [0.2 sin 2t, 0.1 cos 2t, 0.1 sin t]`` N m (arm paper, section 5)."""
    scale = float(scale)
    if not np.isfinite(scale) or scale < 0:
        raise ValueError(f"disturbance scale must be finite and >= 0, got {scale!r}")
    return SineDisturbance(amplitudes=scale * np.array([0.2, 0.1, 0.1]),
                           frequencies=[2.0, 2.0, 1.0],
                           phases=[0.0, np.pi / 2, 0.0])  # arm paper, section 5
