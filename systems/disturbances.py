"""Joint-torque disturbances.

The papers write the disturbance on the left of the dynamics, ``M qdd + C v + G + tau_d = tau``
(arm paper eq. 1), so the force the plant receives is ``-tau_d``. Every source here outputs both
``disturbance`` (``tau_d``, for logging) and ``generalized_force`` (``-tau_d``, for the plant's
``applied_generalized_force`` port). A ball's hits are :mod:`~smclab.systems.ball_kick`'s
and, in C++ on the generalized forces, :mod:`~smclab.systems.kick_forces`' (re-exported here).
"""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, Gain, Sine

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
        num_terms, n = self.amplitudes.shape
        self.num_joints = n
        builder = DiagramBuilder()
        sines = [builder.AddNamedSystem(
            f"sine{k}", Sine(self.amplitudes[k], self.frequencies[k], self.phases[k]))
            for k in range(num_terms)]
        total = sines[0].get_output_port(0)
        if num_terms > 1:  # (one sine is its own sum: no adder to evaluate every step)
            adder = builder.AddNamedSystem("sum", Adder(num_terms, n))
            for k, sine in enumerate(sines):
                builder.Connect(sine.get_output_port(0), adder.get_input_port(k))
            total = adder.get_output_port()
        negate = builder.AddNamedSystem("negate", Gain(-1.0, n))
        builder.Connect(total, negate.get_input_port())
        builder.ExportOutput(total, "disturbance")
        builder.ExportOutput(negate.get_output_port(), "generalized_force")
        builder.BuildInto(self)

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
