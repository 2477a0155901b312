"""The trunk (upper-limb) pitch reference of the exo walker (exo paper, section 3).

The paper shapes the upper limb's trajectory so that the ZMP stays inside the support polygon and
tunes its parameters with Harmony Search. We parameterise it as a lean plus one harmonic at the
step frequency: ``theta(t) = offset + amplitude sin(2 pi t / period + phase)``.
"""

import dataclasses
import math

import numpy as np

__all__ = ["TorsoTrajectory"]


@dataclasses.dataclass(frozen=True)
class TorsoTrajectory:
    """Trunk pitch ``theta(t)`` (rad, > 0 leaning forward) with exact derivatives.

    Attributes
    ----------
    offset : float
        Mean forward lean (rad).
    amplitude : float
        Amplitude of the step-frequency oscillation (rad, >= 0).
    phase : float
        Phase of the oscillation (rad).
    period : float
        Oscillation period (s, > 0); the gait sets it to its step period.
    """

    offset: float = 0.05
    amplitude: float = 0.0
    phase: float = 0.0
    period: float = 1.0

    BOUNDS = {"offset": (-0.2, 0.3), "amplitude": (0.0, 0.15), "phase": (-math.pi, math.pi)}

    def __post_init__(self):
        for name in ("offset", "amplitude", "phase", "period"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"torso {name} must be a finite number, got {value!r}")
        if self.amplitude < 0:
            raise ValueError(f"torso amplitude must be >= 0, got {self.amplitude!r}")
        if self.period <= 0:
            raise ValueError(f"torso period must be > 0, got {self.period!r}")
        if abs(self.offset) + self.amplitude > 0.6:
            raise ValueError(f"torso offset and amplitude lean the trunk beyond 0.6 rad "
                             f"(offset={self.offset!r}, amplitude={self.amplitude!r})")

    def __call__(self, t):
        """``(theta, theta_dot, theta_ddot)`` at times ``t`` (arrays of ``t``'s shape)."""
        t = np.asarray(t, dtype=float)
        w = 2 * math.pi / self.period
        s, c = np.sin(w * t + self.phase), np.cos(w * t + self.phase)
        return (self.offset + self.amplitude * s, self.amplitude * w * c,
                -self.amplitude * w * w * s)
