"""Picklable cost functions for tuning a setup's gains: the tracking cost (the arm paper's
eq. 12, :mod:`~smclab.tuning.tracking_cost`) and the exo paper's eq. 6
(:mod:`~smclab.tuning.exo_cost`), gathered under one name.

A cost is a small frozen dataclass (controller name, gain names, horizon), so it pickles by
value to a process pool or a Dask worker, which rebuilds the diagram there. Gain names and their
search box come from the gains dataclass (``BOUNDS``, ``TUNABLE``).
"""

from smclab.tuning.exo_cost import (
    FALL_COST_PER_SECOND,
    TORSO_NAMES,
    ZMP_MIN_NORMAL_FORCE,
    ExoCost,
    body_weight,
    default_torso,
    eq6_cost,
    eq6_terms,
    exo_cost,
)
from smclab.tuning.tracking_cost import DEFAULT_DURATION, RUN_CHECKS, TrackingCost, tracking_cost

__all__ = ["DEFAULT_DURATION", "FALL_COST_PER_SECOND", "RUN_CHECKS", "TORSO_NAMES",
           "ZMP_MIN_NORMAL_FORCE", "ExoCost", "TrackingCost", "body_weight", "default_torso",
           "eq6_cost", "eq6_terms", "exo_cost", "tracking_cost"]
