"""A candidate at the precision it ships at, and the neighbourhood it is scored over.

Eq. 6 of an exo walk can be chaotic in the gains: a point that walks at full precision may fall
once its gains are written to three figures, or moved by a fraction of a percent. Two tuning
options make the score robust to that:

- ``figures``: every gain a candidate builds is rounded to that many significant figures
  (:func:`round_figures`) before it is simulated, so the best point is one that can be
  written down and shipped as it was scored;
- a :class:`Neighbourhood` (``jitter``, ``points``, ``seed``): the candidate ``x`` is also
  walked at ``points`` relative perturbations ``x (1 + jitter u_k)``, ``u_k`` uniform in
  ``[-1, 1]^d`` from the generator seeded by ``seed``, the same for every candidate, so the
  score stays a function of ``x`` alone. :class:`~smclab.tuning.robust.RobustCost` aggregates
  the centre's and the neighbours' costs with its rule (mean, worst, CVaR). A walk that costs
  ``inf`` anywhere in the neighbourhood (a diverging run, a tracking cost's fall) makes the
  candidate's score ``inf`` under every rule; eq. 6 charges a fall per second of the horizon
  not walked, which ``worst`` carries whole.
"""

import dataclasses
import math
import numbers

import numpy as np

__all__ = ["Neighbourhood", "check_figures", "neighbourhood", "round_figures"]


def check_figures(figures, option="--figures"):
    """``figures`` as an ``int >= 1``, or ``None`` (full precision); ``ValueError`` otherwise."""
    if figures is None:
        return None
    if isinstance(figures, bool) or not isinstance(figures, numbers.Integral) or figures < 1:
        raise ValueError(f"{option} must be an integer >= 1 (significant figures), got "
                         f"{figures!r}")
    return int(figures)


def round_figures(value, figures):
    """``value`` (a number or an array) rounded to ``figures`` significant figures, as
    ``"%.{figures}g"`` writes it; ``figures`` ``None``: ``value`` unchanged. A scalar comes back
    a ``float``, an array an array of the same shape."""
    if figures is None:
        return value
    digits = check_figures(figures)
    array = np.asarray(value, dtype=float)
    rounded = np.array([float(f"{v:.{digits}g}") for v in array.ravel()]).reshape(array.shape)
    return float(rounded) if array.ndim == 0 else rounded


@dataclasses.dataclass(frozen=True)
class Neighbourhood:
    """``points`` relative perturbations of size up to ``jitter`` of a candidate, drawn from
    ``seed`` (see the module docstring)."""

    jitter: float
    points: int
    seed: int = 0

    def offsets(self, dimension):
        """The ``(points, dimension)`` relative offsets ``jitter u_k``."""
        rng = np.random.Generator(np.random.PCG64(self.seed))
        return self.jitter * (2.0 * rng.random((self.points, dimension)) - 1.0)

    def around(self, x):
        """``x`` then its ``points`` neighbours, ``(1 + points, d)``: row 0 is ``x`` itself."""
        x = np.asarray(x, dtype=float).ravel()
        return np.vstack([x, x * (1.0 + self.offsets(x.size))])

    def describe(self):
        """JSON-friendly settings (stored in checkpoints and ``result.json``)."""
        return {"jitter": self.jitter, "jitter_points": self.points, "jitter_seed": self.seed}


def neighbourhood(jitter=None, points=None, seed=None):
    """A validated :class:`Neighbourhood`, or ``None`` when neither ``jitter`` nor ``points``
    is given (the candidate alone).

    Raises
    ------
    ValueError
        When only one of ``jitter`` and ``points`` is given, ``jitter`` is not in ``(0, 1)``,
        ``points`` is not an integer >= 1, or ``seed`` is not a non-negative integer.
    """
    if jitter is None and points is None:
        if seed is not None:
            raise ValueError("--jitter-seed needs --jitter REL and --jitter-points K")
        return None
    if jitter is None or points is None:
        missing = "--jitter REL" if jitter is None else "--jitter-points K"
        raise ValueError(f"a neighbourhood needs both --jitter and --jitter-points; {missing} "
                         "is missing")
    try:
        rel = float(jitter)
    except (TypeError, ValueError):
        raise ValueError(f"--jitter must be a number in (0, 1), got {jitter!r}") from None
    if not (math.isfinite(rel) and 0.0 < rel < 1.0):
        raise ValueError(f"--jitter must be in (0, 1) (a relative perturbation), got {jitter!r}")
    if isinstance(points, bool) or not isinstance(points, numbers.Integral) or points < 1:
        raise ValueError(f"--jitter-points must be an integer >= 1, got {points!r}")
    seed = 0 if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"--jitter-seed must be a non-negative integer, got {seed!r}")
    return Neighbourhood(rel, int(points), int(seed))
