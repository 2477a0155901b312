"""Checking a search box and evaluating one batch of candidates through any Executor.

A batch is submitted as a whole to a :class:`concurrent.futures.Executor` (or evaluated in this
process when there is none) and the costs are gathered in submission order, so the search sees
the same numbers whatever the executor and however many workers it has. A candidate whose cost
raises an ``Exception`` or returns a non-finite value costs ``inf`` and is counted as failed.
"""

import concurrent.futures
import contextlib
import dataclasses
import math

import numpy as np

from smclab.tuning.robust import RobustCost, walk_outcome

__all__ = ["BatchResult", "SafeCost", "SafeOutcome", "WorkersLost", "check_bounds", "check_start",
           "evaluate_batch", "gather_retrying"]


def check_bounds(bounds):
    """``(lower, upper)`` float arrays from ``bounds = (lower, upper)``, validated.

    Raises
    ------
    ValueError
        If the two are not equally long 1-D non-empty arrays of finite numbers with every lower
        bound strictly below its upper bound.
    """
    try:
        lower, upper = bounds
        lower = np.array(lower, dtype=float, ndmin=1)
        upper = np.array(upper, dtype=float, ndmin=1)
    except (TypeError, ValueError):
        raise ValueError("bounds must be a pair (lower, upper) of equally long sequences of "
                         f"numbers, got {bounds!r}") from None
    if lower.ndim != 1 or lower.shape != upper.shape or lower.size == 0:
        raise ValueError(f"bounds must be two equally long, non-empty 1-D sequences; got "
                         f"shapes {lower.shape} and {upper.shape}")
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
        raise ValueError(f"bounds must be finite, got lower {lower.tolist()}, upper "
                         f"{upper.tolist()}")
    bad = np.flatnonzero(lower >= upper)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"lower bound {lower[i]:g} is not below upper bound {upper[i]:g} "
                         f"(dimension {i})")
    return lower, upper


def check_start(start, lower, upper, names=None):
    """``start`` as a float array inside the box ``[lower, upper]``, or ``ValueError``.

    A starting point outside the box is refused rather than clipped: a clipped start is
    another point, whose cost the caller did not ask for. ``names`` (one per dimension) name
    the culprit in the message; without them it is named by its index.

    Raises
    ------
    ValueError
        If ``start`` is not one finite number per dimension, or a value lies outside its
        bounds.
    """
    try:
        x = np.array(start, dtype=float, ndmin=1)
    except (TypeError, ValueError):
        raise ValueError(f"start must be a sequence of numbers, got {start!r}") from None
    if x.shape != lower.shape:
        raise ValueError(f"start must hold {lower.size} values (one per dimension), got "
                         f"shape {x.shape}")
    for i, (value, low, high) in enumerate(zip(x, lower, upper)):
        if not low <= value <= high:  # also refuses NaN
            name = f"{names[i]!r}" if names is not None else f"dimension {i}"
            raise ValueError(f"start value {value:g} of {name} lies outside its search bounds "
                             f"[{low:g}, {high:g}]")
    return x


@dataclasses.dataclass(frozen=True)
class SafeCost:
    """Picklable wrapper: ``SafeCost(cost)(x) -> (value, failure)``.

    ``failure`` is ``None`` for a finite cost; otherwise ``value`` is ``inf`` and ``failure`` is
    the exception's type name, or ``"non-finite"`` when the cost returned NaN or infinity.
    A ``BaseException`` that is not an ``Exception`` (``KeyboardInterrupt``) still propagates.
    """

    cost: object

    def __call__(self, x):
        try:
            value = float(self.cost(x))
        except Exception as error:  # noqa: BLE001 - any failure of a candidate is its cost
            return math.inf, type(error).__name__
        if not math.isfinite(value):
            return math.inf, "non-finite"
        return value, None


@dataclasses.dataclass(frozen=True)
class SafeOutcome:
    """Picklable wrapper: ``SafeOutcome(cost)(x) -> (value, failure, fell)``, one walk of a
    robust cost: :class:`SafeCost`'s ``(value, failure)`` of
    :func:`~smclab.tuning.robust.walk_outcome`, and whether the walk fell (``False`` for a
    failure, already ``inf``, and for a cost that reports no falls)."""

    cost: object

    def __call__(self, x):
        try:
            value, fell = walk_outcome(self.cost, x)
        except Exception as error:  # noqa: BLE001 - any failure of a candidate is its cost
            return math.inf, type(error).__name__, False
        if not math.isfinite(value):
            return math.inf, "non-finite", False
        return value, None, fell


@dataclasses.dataclass
class BatchResult:
    """Costs of one batch, in candidate order, and the failures among them (``per_seed``: a
    robust cost's walks, one row per candidate, one column per seed and neighbour; ``falls``:
    whether each of them fell)."""

    costs: np.ndarray
    failures: list
    per_seed: np.ndarray | None = None
    falls: np.ndarray | None = None

    @property
    def failed(self):
        """Number of failed candidates in the batch."""
        return sum(f is not None for f in self.failures)


class WorkersLost(RuntimeError):
    """The executor's workers kept dying: the batch could not be evaluated within the
    allowed retries."""


def _lost_errors():
    """Executor failures that lose a batch's evaluations (not failures of the cost itself)."""
    errors = [concurrent.futures.BrokenExecutor]
    with contextlib.suppress(ImportError):
        from distributed import KilledWorker
        from distributed.comm import CommClosedError
        errors += [KilledWorker, CommClosedError]
    return tuple(errors)


def evaluate_batch(cost, candidates, executor=None, on_result=None, *, retries=3):
    """Evaluate ``cost`` at each row of ``candidates``.

    A :class:`~smclab.tuning.robust.RobustCost` is evaluated one walk per candidate, seed and
    neighbour, every walk of the batch submitted at once, and each candidate's walks are
    aggregated with their fall flags (:meth:`~smclab.tuning.robust.RobustCost.aggregate`); a
    candidate fails (its first failing walk's kind) when any of its walks does.

    Parameters
    ----------
    cost : callable
        ``cost(x) -> float``; must be picklable when ``executor`` runs in other processes.
    candidates : (m, d) array
    executor : concurrent.futures.Executor, optional
        Where to run the evaluations; ``None`` evaluates them here, one after the other.
    on_result : callable, optional
        ``on_result(value)`` after each evaluation (each walk of a robust cost) finishes, in
        completion order (for a progress bar); the returned costs are in submission order
        regardless.
    retries : int
        When the executor loses workers (a broken process pool, a Dask ``KilledWorker``), the
        evaluations not yet finished are submitted again, after ``executor.restart()`` where
        the executor has one, up to ``retries`` times in a row.

    Returns
    -------
    BatchResult

    Raises
    ------
    WorkersLost
        When the workers are lost more than ``retries`` times in a row.
    """
    rows = [np.array(x, dtype=float) for x in np.asarray(candidates, dtype=float)]
    robust = isinstance(cost, RobustCost)
    if robust:  # seed by seed, the candidate then its neighbours
        tasks = [(SafeOutcome(c), p) for x in rows for c, p in cost.tasks(x)]
    else:
        tasks = [(SafeCost(cost), x) for x in rows]
    outcomes = gather_retrying(executor, tasks, retries=retries, on_outcome=(
        None if on_result is None else lambda outcome: on_result(outcome[0])))
    if not robust:
        costs = np.array([value for value, _ in outcomes], dtype=float)
        return BatchResult(costs=costs, failures=[failure for _, failure in outcomes])
    k = len(tasks) // max(len(rows), 1)
    per_seed = np.array([o[0] for o in outcomes], dtype=float).reshape(len(rows), k)
    falls = np.array([o[2] for o in outcomes], dtype=bool).reshape(len(rows), k)
    failures = [next((o[1] for o in outcomes[i * k:(i + 1) * k] if o[1] is not None), None)
                for i in range(len(rows))]
    costs = np.array([cost.aggregate(v, f) for v, f in zip(per_seed, falls)], dtype=float)
    return BatchResult(costs=costs, failures=failures, per_seed=per_seed, falls=falls)


def gather_retrying(executor, tasks, *, retries=3, on_outcome=None):
    """``[function(x) for function, x in tasks]``, on ``executor`` (``None``: here, in order).

    The outcomes are in task order whatever the order they finish in. When the executor loses
    workers (a broken process pool, a Dask ``KilledWorker``), the tasks not yet finished are
    submitted again, after ``executor.restart()`` where the executor has one, up to
    ``retries`` times in a row; a finished task is never run again, so a deterministic task
    list gives the same outcomes with or without the losses. ``on_outcome(outcome)`` runs
    after each task, in completion order.

    Raises
    ------
    WorkersLost
        When the workers are lost more than ``retries`` times in a row.
    """
    outcomes = [None] * len(tasks)
    if executor is None:
        for i, (function, x) in enumerate(tasks):
            outcomes[i] = function(x)
            if on_outcome is not None:
                on_outcome(outcomes[i])
        return outcomes
    lost, attempt = _lost_errors(), 0
    while True:
        try:
            _gather(executor, tasks, outcomes, on_outcome)
            return outcomes
        except lost as error:
            attempt += 1
            if attempt > retries:
                raise WorkersLost(f"the workers were lost {attempt} times in a row in one "
                                  f"batch ({type(error).__name__}); giving up") from error
            if hasattr(executor, "restart"):
                executor.restart()


def _gather(executor, tasks, outcomes, on_outcome):
    """Submit the ``(function, x)`` tasks whose outcome is missing; fill ``outcomes`` as they
    complete."""
    futures = {executor.submit(*tasks[i]): i for i, o in enumerate(outcomes) if o is None}
    try:
        for future in concurrent.futures.as_completed(futures):
            outcomes[futures[future]] = future.result()
            if on_outcome is not None:
                on_outcome(outcomes[futures[future]])
    except BaseException:
        for future in futures:
            future.cancel()
        raise
