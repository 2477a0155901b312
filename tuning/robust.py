"""Robust costs: one candidate scored over a set of scenario seeds, then aggregated.

A :class:`RobustCost` wraps a seeded cost (a frozen dataclass with a ``seed`` field:
:class:`~smclab.tuning.costs.ExoCost`, :class:`~smclab.tuning.costs.TrackingCost`) and a tuple
of training seeds. :func:`~smclab.tuning.evaluate.evaluate_batch` sends its walks, one per
candidate and seed, to the executor like any other evaluations and aggregates each candidate's
costs with :meth:`RobustCost.aggregate`: their mean, their worst, or their CVaR at ``alpha``
(the mean of the worst ``ceil(alpha K)`` of the ``K``). A failed walk costs ``inf``, so a
candidate is only as good as its worst failure under every aggregate. A cost that reports its
falls (an :class:`~smclab.tuning.costs.ExoCost`: :meth:`~smclab.tuning.costs.ExoCost.outcome`)
is ranked falls first: each walk that fell adds :data:`FALL_RANK` to the aggregate, so the
score orders candidates by their number of falls, then by the aggregate (whose eq. 6 charges a
fall by the time it leaves unwalked). Eq. 6 alone cannot do that: a fall at 9.7 s of 10 costs
0.3 on top of its walk, less than a poor walk's ZMP error. With a
:class:`~smclab.tuning.neighbourhood.Neighbourhood`, every seed walks the candidate and each of
its neighbours, and the aggregate is over all of those walks.
"""

import dataclasses
import math
import numbers

import numpy as np

__all__ = ["AGGREGATES", "FALL_RANK", "RobustCost", "SafeDetails", "aggregate", "check_alpha",
           "check_seeds", "evaluate_seeds", "held_out_seeds", "robust_cost", "seed_summary",
           "walk_outcome"]

#: The aggregates ``--robust`` accepts.
AGGREGATES = ("mean", "worst", "cvar")

#: The first held-out seed: held-out seeds are ``HELD_OUT_START ..``, disjoint from the
#: training seeds ``0 .. K-1`` for any ``K`` up to it.
HELD_OUT_START = 100

#: What each fall adds to a fall-aware aggregate. It is above eq. 6 of any walk that stays up:
#: such a walk keeps its ZMP within its feet (under a metre from the plan) and its seven angles
#: within a radian or so, about 10 per second of walk, so over any horizon under 10^4 s every
#: walk with ``n`` falls ranks below every walk with ``n - 1``.
FALL_RANK = 1.0e6


def check_alpha(alpha):
    """``alpha`` as a float in ``(0, 1]``, or ``ValueError``."""
    try:
        value = float(alpha)
    except (TypeError, ValueError):
        raise ValueError(f"--cvar-alpha must be a number in (0, 1], got {alpha!r}") from None
    if not 0.0 < value <= 1.0:  # also refuses NaN
        raise ValueError(f"--cvar-alpha must be in (0, 1], got {alpha!r}")
    return value


def check_seeds(seeds, option="--seeds"):
    """``seeds`` as a tuple of distinct non-negative ints (at least one), or ``ValueError``."""
    values = tuple(seeds)
    if not values or any(isinstance(s, bool) or not isinstance(s, numbers.Integral) or s < 0
                         for s in values):
        raise ValueError(f"{option} must be one or more non-negative integers, got {seeds!r}")
    if len(set(values)) != len(values):
        raise ValueError(f"{option} repeat: {', '.join(map(str, values))}")
    return tuple(int(s) for s in values)


def held_out_seeds(count=8, start=HELD_OUT_START):
    """The held-out seeds ``start .. start + count - 1``."""
    return tuple(range(start, start + count))


def aggregate(values, robust="mean", alpha=0.5, falls=None):
    """The mean, the worst or the CVaR at ``alpha`` of ``values`` (``inf`` if any is), plus
    :data:`FALL_RANK` for each true entry of ``falls`` (one per value; ``None``: none fell).

    ``cvar`` is the mean of the worst ``ceil(alpha K)`` of the ``K`` values: ``alpha = 1`` is
    the mean, ``alpha <= 1 / K`` the worst. With ``falls`` the score is lexicographic in
    (number of falls, aggregate) for every aggregate: a candidate that fell anywhere ranks
    below every candidate that walked everywhere.
    """
    values = np.asarray(values, dtype=float).ravel()
    if values.size == 0:
        raise ValueError("nothing to aggregate")
    fell = 0
    if falls is not None:
        falls = np.asarray(falls, dtype=bool).ravel()
        if falls.shape != values.shape:
            raise ValueError(f"falls must hold one flag per value ({values.size}), got "
                             f"{falls.size}")
        fell = int(np.count_nonzero(falls))
    if not np.all(np.isfinite(values)):
        return math.inf
    if robust == "mean":
        score = float(np.mean(values))
    elif robust == "worst":
        score = float(np.max(values))
    elif robust == "cvar":
        worst = math.ceil(check_alpha(alpha) * values.size - 1e-12)
        score = float(np.mean(np.sort(values)[::-1][:worst]))
    else:
        raise ValueError(f"unknown --robust aggregate {robust!r}; valid: {', '.join(AGGREGATES)}")
    return score + FALL_RANK * fell if fell else score


@dataclasses.dataclass(frozen=True)
class RobustCost:
    """``cost`` over ``seeds``, aggregated by ``robust`` (``alpha``: the CVaR's share), at the
    candidate and, with a ``neighbourhood``, at each of its neighbours; with ``falls_first``
    (the default), falls first (:func:`aggregate` with the walks' fall flags, for a cost that
    reports them).

    Calling it evaluates the walks one after the other here; an executor gets them one walk at
    a time through :meth:`tasks` (see :func:`~smclab.tuning.evaluate.evaluate_batch`). The
    box, the names and the gains are the wrapped cost's.
    """

    cost: object
    seeds: tuple
    robust: str = "mean"
    alpha: float = 0.5
    neighbourhood: object = None
    falls_first: bool = True

    def at(self, seed):
        """The wrapped cost at scenario seed ``seed``."""
        return dataclasses.replace(self.cost, seed=int(seed))

    def points(self, x):
        """The points every seed walks for candidate ``x``: ``x``, then its neighbours."""
        x = np.asarray(x, dtype=float).ravel()
        return [x] if self.neighbourhood is None else list(self.neighbourhood.around(x))

    def tasks(self, x):
        """``[(cost at a seed, point)]`` for candidate ``x``: seed by seed, each of
        :meth:`points` (the order :meth:`aggregate` receives their values in)."""
        points = self.points(x)
        return [(self.at(s), p) for s in self.seeds for p in points]

    def aggregate(self, values, falls=None):
        """This cost's aggregate of per-seed ``values`` (in :attr:`seeds` order) and their
        fall flags ``falls`` (ignored unless :attr:`falls_first`)."""
        return aggregate(values, self.robust, self.alpha,
                         falls if self.falls_first else None)

    def __call__(self, x):
        return self.aggregate(*zip(*(walk_outcome(cost, p) for cost, p in self.tasks(x))))

    def safe(self, x):
        """Like calling it, but ``inf`` for a candidate that raises or diverges."""
        outcomes = []
        for cost, p in self.tasks(x):
            try:
                outcomes.append(walk_outcome(cost, p))
            except Exception:  # noqa: BLE001 - a diverging walk just costs inf
                outcomes.append((math.inf, False))
        return self.aggregate(*zip(*outcomes))

    def __getattr__(self, name):  # bounds, names, gains, split, default_x, ... of the cost
        if name.startswith("__") or name == "cost":
            raise AttributeError(name)
        return getattr(self.cost, name)

    def describe(self):
        """The wrapped cost's description with the seeds and the aggregate in place of its
        seed (stored in checkpoints and ``result.json``)."""
        described = {k: v for k, v in self.cost.describe().items() if k != "seed"}
        described.update({"seeds": list(self.seeds), "robust": self.robust})
        if self.robust == "cvar":
            described["cvar_alpha"] = self.alpha
        if self.neighbourhood is not None:
            described.update(self.neighbourhood.describe())
        if self.falls_first:
            described["falls_first"] = True
        return described


def walk_outcome(cost, x):
    """``(value, fell)`` of one walk: ``cost.outcome(x)`` for a cost that reports its falls,
    else ``(cost(x), False)``."""
    if hasattr(cost, "outcome"):
        value, fell = cost.outcome(x)
        return float(value), bool(fell)
    return float(cost(x)), False


def robust_cost(cost, seeds, robust="mean", alpha=0.5, neighbourhood=None, falls_first=True):
    """A validated :class:`RobustCost` of ``cost`` over ``seeds`` (and ``neighbourhood``, a
    :class:`~smclab.tuning.neighbourhood.Neighbourhood` or ``None``), falls first unless
    ``falls_first`` is false.

    Raises
    ------
    ValueError
        For a cost without a ``seed`` field, bad seeds, an unknown aggregate or ``alpha``
        outside ``(0, 1]``.
    """
    if not (dataclasses.is_dataclass(cost)
            and "seed" in {f.name for f in dataclasses.fields(cost)}):
        raise ValueError(f"{type(cost).__name__} has no scenario seed to vary")
    if robust not in AGGREGATES:
        raise ValueError(f"unknown --robust aggregate {robust!r}; valid: {', '.join(AGGREGATES)}")
    return RobustCost(cost, check_seeds(seeds), robust, check_alpha(alpha), neighbourhood,
                      bool(falls_first))


@dataclasses.dataclass(frozen=True)
class SafeDetails:
    """Picklable: ``SafeDetails(cost)(x)`` is ``cost.details(x)`` with a JSON-safe ``cost``
    (``None`` where not finite), or ``{"cost": None, "failure": type name}`` where it raises."""

    cost: object

    def __call__(self, x):
        try:
            details = dict(self.cost.details(x))
        except Exception as error:  # noqa: BLE001 - a failing walk is reported, not raised
            return {"cost": None, "failure": type(error).__name__}
        value = float(details["cost"])
        details["cost"] = value if math.isfinite(value) else None
        return details


def evaluate_seeds(cost, points, executor=None, *, retries=3):
    """``details`` of ``cost`` at each ``(x, seeds)`` of ``points``, every walk submitted at
    once: a list (one per point) of lists (one dict per seed, its ``seed`` added).

    Lost workers are handled as :func:`~smclab.tuning.evaluate.evaluate_batch` handles them
    (:func:`~smclab.tuning.evaluate.gather_retrying`): the walks not yet finished run again,
    up to ``retries`` times in a row, and the rows are the same as without the losses.

    Raises
    ------
    WorkersLost
        When the workers are lost more than ``retries`` times in a row.
    """
    # Imported here: evaluate imports this module for RobustCost.
    from smclab.tuning.evaluate import gather_retrying

    seeds = [s for _, point_seeds in points for s in point_seeds]
    tasks = [(SafeDetails(cost.at(s)), np.asarray(x, dtype=float))
             for x, point_seeds in points for s in point_seeds]
    outcomes = gather_retrying(executor, tasks, retries=retries)
    rows = [{"seed": s, **outcome} for s, outcome in zip(seeds, outcomes)]
    grouped, start = [], 0
    for _, point_seeds in points:
        grouped.append(rows[start:start + len(point_seeds)])
        start += len(point_seeds)
    return grouped


def seed_summary(rows, robust="mean", alpha=0.5, falls_first=False):
    """``{"score", "walked", "of", "per_seed"}`` of per-seed ``details`` rows: the aggregate of
    their costs (``None`` if any failed), how many did not fall, out of how many; with
    ``falls_first``, also ``ranked``, the falls-first aggregate a search compares
    (:data:`FALL_RANK` added per fall: a search's ``cost`` for these walks)."""
    values = [math.inf if r["cost"] is None else r["cost"] for r in rows]
    score = aggregate(values, robust, alpha)
    walked = sum(1 for r in rows if r.get("cost") is not None and not r.get("fell", False))
    summary = {"score": score if math.isfinite(score) else None, "walked": walked,
               "of": len(rows), "per_seed": rows}
    if falls_first:
        ranked = aggregate(values, robust, alpha, [bool(r.get("fell", False)) for r in rows])
        summary["ranked"] = ranked if math.isfinite(ranked) else None
    return summary
