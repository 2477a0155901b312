"""The loop both optimisers share: ask a batch, evaluate it, tell the results, checkpoint.

An optimiser is a *strategy* object (:class:`~smclab.tuning.pso.ParticleSwarm`,
:class:`~smclab.tuning.harmony.HarmonySearch`) with

- ``name`` and ``settings()`` (a JSON-friendly dict of its parameters),
- ``iterations`` and ``batch_size(iteration)``,
- ``ask(rng, iteration) -> (m, d) array`` of candidates and ``tell(candidates, costs)``,
- ``best() -> (x, cost)``, ``get_state() -> dict`` and ``set_state(dict)``.

:func:`run_search` drives it. All randomness comes from one ``numpy`` ``Generator`` (PCG64)
seeded once and saved in every checkpoint, and every batch's costs are gathered in submission
order, so the search is a function of the seed alone: the executor, its worker count and any
interruption-and-resume change nothing.
"""

import json
import math
import numbers

import numpy as np

from smclab.tuning.checkpoint import check_state, load_checkpoint, save_checkpoint
from smclab.tuning.evaluate import check_bounds, evaluate_batch
from smclab.tuning.progress import SearchProgress
from smclab.tuning.result import OptimizationResult

__all__ = ["check_count", "check_seed", "run_search"]


def check_seed(seed):
    """``seed`` as a non-negative ``int``, or ``ValueError``."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def check_count(name, value, minimum):
    """``value`` as an ``int >= minimum``, or ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _state_to_json(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def run_search(strategy, cost, bounds, *, seed, executor=None, checkpoint=None, progress=True,
               problem=None):
    """Run ``strategy`` on ``cost`` and return an :class:`OptimizationResult`.

    Parameters
    ----------
    strategy
        An optimiser strategy (see the module docstring), built for ``bounds``.
    cost : callable
        ``cost(x) -> float``, picklable if ``executor`` uses other processes.
    bounds : (lower, upper)
    seed : int
    executor : concurrent.futures.Executor, optional
        Runs each batch; ``None`` evaluates in this process.
    checkpoint : path-like, optional
        Resume from this file when it exists; rewrite it after every iteration.
    progress : bool
        Draw a progress bar when stderr is a terminal.
    problem : JSON-serialisable, optional
        A description of the cost (e.g. setup, controller, horizon) stored in the checkpoint; a
        checkpoint whose description differs is refused rather than resumed.
    """
    lower, upper = check_bounds(bounds)
    seed = check_seed(seed)
    identity = {"optimizer": strategy.name, "parameters": strategy.settings(),
                "bounds": [lower.tolist(), upper.tolist()], "seed": seed, "problem": problem}
    try:
        json.dumps(identity)
    except TypeError as error:
        raise ValueError(f"problem must be JSON-serialisable: {error}") from None
    rng = np.random.Generator(np.random.PCG64(seed))
    iteration, history, evaluations, failed, kinds = 0, [], 0, 0, {}
    saved = load_checkpoint(checkpoint, identity) if checkpoint is not None else None
    if saved is not None:
        check_state(checkpoint, saved, strategy)
        iteration, history = saved["iteration"], saved["history"]
        evaluations, failed, kinds = saved["evaluations"], saved["failed"], saved["failure_kinds"]
        rng.bit_generator.state = saved["rng"]
        strategy.set_state(saved["strategy"])
    total = sum(strategy.batch_size(i) for i in range(strategy.iterations))
    best = history[-1] if history else math.inf
    with SearchProgress(total, evaluations, best, progress, f"{strategy.name}") as bar:
        while iteration < strategy.iterations:
            candidates = strategy.ask(rng, iteration)
            batch = evaluate_batch(cost, candidates, executor, on_result=bar.update)
            strategy.tell(candidates, batch.costs)
            iteration += 1
            evaluations += len(batch.costs)
            failed += batch.failed
            for kind in batch.failures:
                if kind is not None:
                    kinds[kind] = kinds.get(kind, 0) + 1
            history.append(float(strategy.best()[1]))
            if checkpoint is not None:
                state = {"iteration": iteration, "history": history, "evaluations": evaluations,
                         "failed": failed, "failure_kinds": kinds,
                         "rng": rng.bit_generator.state,
                         "strategy": {k: _state_to_json(v)
                                      for k, v in strategy.get_state().items()}}
                save_checkpoint(checkpoint, identity, state)
    x, value = strategy.best()
    return OptimizationResult(x=np.array(x, dtype=float), cost=float(value),
                              history=[float(h) for h in history], evaluations=int(evaluations),
                              failed=int(failed), seed=seed, optimizer=strategy.name,
                              parameters=strategy.settings(), failure_kinds=dict(kinds))
