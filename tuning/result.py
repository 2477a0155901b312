"""The outcome of a search: :class:`OptimizationResult`."""

import dataclasses
import math

import numpy as np

__all__ = ["OptimizationResult", "json_float"]


def json_float(value):
    """``value`` as a float for strict JSON: ``None`` where it is not finite (a failed cost)."""
    value = float(value)
    return value if math.isfinite(value) else None


@dataclasses.dataclass
class OptimizationResult:
    """What :func:`smclab.tuning.pso.minimize` and :func:`smclab.tuning.harmony.minimize` return.

    Attributes
    ----------
    x : numpy.ndarray
        The best point found (inside the bounds).
    cost : float
        Its cost; ``inf`` only if every candidate failed.
    history : list of float
        The best cost after each iteration (one batch of candidates per iteration).
    evaluations : int
        Number of cost evaluations, failed ones included.
    failed : int
        Evaluations that raised or returned a non-finite value (each counted as ``inf``).
    seed : int
        The seed of the search's random generator.
    optimizer : str
        ``"pso"`` or ``"hs"``.
    parameters : dict
        The optimiser's settings (population, iterations, coefficients ...).
    failure_kinds : dict
        ``{exception type name or "non-finite": count}``; the counts sum to ``failed``.
    """

    x: np.ndarray
    cost: float
    history: list
    evaluations: int
    failed: int
    seed: int = 0
    optimizer: str = ""
    parameters: dict = dataclasses.field(default_factory=dict)
    failure_kinds: dict = dataclasses.field(default_factory=dict)

    def to_dict(self):
        """JSON-friendly dictionary (non-finite costs become ``None``)."""
        return {
            "x": [float(v) for v in np.asarray(self.x, dtype=float)],
            "cost": json_float(self.cost),
            "history": [json_float(v) for v in self.history],
            "evaluations": int(self.evaluations),
            "failed": int(self.failed),
            "seed": int(self.seed),
            "optimizer": self.optimizer,
            "parameters": dict(self.parameters),
            "failure_kinds": dict(self.failure_kinds),
        }
