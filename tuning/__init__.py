"""Gain tuning: PSO and Harmony Search over any ``concurrent.futures.Executor``.

Knows nothing of Drake: it minimises a picklable ``cost(x) -> float`` over a box.
``pso.minimize`` and ``harmony.minimize`` share one interface and return an
:class:`OptimizationResult`; :func:`open_executor` gives a local process pool or a Dask
cluster's executor.
"""

from smclab.tuning import harmony, pso
from smclab.tuning.evaluate import check_bounds, evaluate_batch
from smclab.tuning.executors import open_executor
from smclab.tuning.result import OptimizationResult

__all__ = ["OPTIMIZERS", "OptimizationResult", "check_bounds", "evaluate_batch", "harmony",
           "open_executor", "pso"]

#: Optimizer name (as on the command line) -> its ``minimize``.
OPTIMIZERS = {"pso": pso.minimize, "hs": harmony.minimize}
