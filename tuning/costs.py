"""Picklable cost functions for tuning a setup's gains (arm paper eq. 12 for the arm).

A cost is a small frozen dataclass (controller name, gain names, horizon), so it pickles by
value to a process pool or a Dask worker, which rebuilds the diagram there. Gain names and their
search box come from the gains dataclass (``BOUNDS``, ``TUNABLE``).
"""

import dataclasses

import numpy as np

from smclab.analysis.metrics import mrse
from smclab.diagrams import get_robot, run
from smclab.systems.controllers.registry import get_law

DEFAULT_DURATION = 10.0

__all__ = ["ArmCost", "arm_cost"]


@dataclasses.dataclass(frozen=True)
class ArmCost:
    """MRSE (arm paper eq. 12) of an arm run with the candidate gains.

    Calling it with a vector ``x`` sets the gains ``names`` to ``x`` (the others keep their
    defaults, the paper's), simulates ``duration`` seconds and returns the MRSE over the
    samples at ``t >= t_start``. A candidate the gains class rejects (e.g. twisting's
    ``c1 <= c2``) raises ``ValueError`` and a run that blows up raises ``SimulationDiverged``;
    :func:`smclab.tuning.pso.minimize` and :func:`smclab.tuning.harmony.minimize` count either
    as ``inf`` and record its type. Use :meth:`safe` for a cost that returns ``inf`` itself.

    Attributes
    ----------
    controller : {"rise", "twisting"}
    names : tuple of str
        The tuned gains, in vector order.
    duration : float
        Simulated seconds per evaluation.
    t_start : float
        MRSE window start (0: every sample, as eq. 12).
    """

    controller: str
    names: tuple
    duration: float = DEFAULT_DURATION
    t_start: float = 0.0

    @property
    def gains_class(self):
        """The controller's gains dataclass."""
        return get_robot("arm").gains_class(self.controller)

    def bounds(self):
        """``(lower, upper)`` of the tuned gains (the gains class's ``BOUNDS``)."""
        return self.gains_class.bounds(self.names)

    def gains(self, x):
        """The gain set for vector ``x`` (raises ``ValueError`` for an invalid one)."""
        return self.gains_class.from_vector(x, self.names)

    def __call__(self, x):
        result = run("arm", self.controller, self.gains(x), duration=self.duration,
                     progress=False)
        return mrse(result, self.t_start)

    def safe(self, x):
        """Like calling it, but ``inf`` for a candidate that raises or diverges."""
        try:
            value = float(self(x))
        except Exception:  # noqa: BLE001 - an invalid or diverging candidate just costs inf
            return float("inf")
        return value if np.isfinite(value) else float("inf")

    def describe(self):
        """JSON-friendly description (stored in checkpoints and ``result.json``)."""
        return {"setup": "arm", "controller": self.controller, "gains": list(self.names),
                "duration": self.duration, "t_start": self.t_start}


def arm_cost(controller, names=None, *, duration=DEFAULT_DURATION, t_start=0.0):
    """A validated :class:`ArmCost`.

    Parameters
    ----------
    controller : {"rise", "twisting"}
    names : sequence of str, optional
        Gains to tune (default: the gains class's ``TUNABLE``, the paper's).
    duration : float
        Seconds simulated per evaluation, finite and > 0.
    t_start : float
        MRSE window start, in ``[0, duration)``.

    Raises
    ------
    ValueError
        For an unknown controller or gain name, a repeated name, or a bad horizon.
    """
    gains_class = get_robot("arm").gains_class(get_law(controller).name)
    names = tuple(gains_class.TUNABLE if names is None else names)
    if not names:
        raise ValueError("no gains to tune")
    if len(set(names)) != len(names):
        raise ValueError(f"gain names repeat: {', '.join(names)}")
    gains_class.bounds(names)  # unknown names raise ValueError listing the valid ones
    duration, t_start = float(duration), float(t_start)
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0, got {duration!r}")
    ceiling = get_robot("arm").max_duration
    if duration > ceiling:  # else every candidate would be refused, one by one
        raise ValueError(f"--duration must be at most {ceiling:g} s per run, got {duration:g}")
    if not (np.isfinite(t_start) and 0 <= t_start < duration):
        raise ValueError(f"t_start must be in [0, duration), got {t_start!r}")
    return ArmCost(controller, names, duration, t_start)
