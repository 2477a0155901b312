"""Wall time of the arm paper's full PSO (Table 2) with 1 and 2 local worker processes.

The search is the one ``smclab tune arm --optimizer pso`` runs: population 20, 50 iterations,
so 1000 evaluations of a 10 s arm run, each iteration's swarm one batch through a
``ProcessPoolExecutor``. Prints both wall times (pool start-up included), the parallel
efficiency at two workers, ``t1 / (2 t2)``, the CPU seconds spent (this process and its
workers; a wall time well above the CPU time per worker means the machine was busy), whether
the two searches found the same result (they must), and the load average before and after.

Usage::

    python benchmarks/bench_tuning.py [--controller rise|twisting] [--quick] [--serial]

``--quick`` runs 4 x 2 evaluations of a 1 s run, a smoke test of the script; ``--serial`` also
times the search in this process, without a pool.
"""

import argparse
import os
import time

from smclab.tuning import open_executor, pso
from smclab.tuning.costs import tracking_cost


def timed_search(cost, settings, workers):
    """``(wall s, CPU s, OptimizationResult)`` of one PSO with ``workers`` processes (or none).

    CPU seconds are this process's plus its reaped workers' (user + system).
    """
    before = os.times()
    start = time.perf_counter()
    with open_executor(workers=workers) as executor:
        result = pso.minimize(cost, cost.bounds(), seed=0, executor=executor, progress=False,
                              **settings)
    wall = time.perf_counter() - start
    after = os.times()
    cpu = sum(getattr(after, k) - getattr(before, k)
              for k in ("user", "system", "children_user", "children_system"))
    return wall, cpu, result


def main(argv=None):
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default="rise", choices=("rise", "twisting"))
    parser.add_argument("--quick", action="store_true", help="a few short evaluations")
    parser.add_argument("--serial", action="store_true", help="also time it in-process")
    args = parser.parse_args(argv)
    if args.quick:
        settings, duration = {"population": 4, "iterations": 2}, 1.0
    else:
        settings, duration = {"population": pso.PAPER["population"],
                              "iterations": pso.PAPER["iterations"]}, 10.0
    cost = tracking_cost("arm", args.controller, duration=duration)
    evaluations = settings["population"] * settings["iterations"]
    print(f"PSO on arm/{args.controller}: {evaluations} evaluations of a {duration:g} s run; "
          f"{os.cpu_count()} CPUs, load average before {os.getloadavg()[0]:.2f}", flush=True)
    times, results = {}, {}
    runs = (["serial"] if args.serial else []) + [1, 2]
    for workers in runs:
        wall, cpu, result = timed_search(cost, settings,
                                         None if workers == "serial" else workers)
        times[workers], results[workers] = wall, result
        label = "in-process" if workers == "serial" else f"{workers} worker(s)"
        print(f"  {label:12s} {wall:8.1f} s wall, {wall / evaluations * 1e3:6.1f} ms per "
              f"evaluation, {cpu:8.1f} CPU s, best cost {result.cost:.6g}, load average now "
              f"{os.getloadavg()[0]:.2f}", flush=True)
    same = all(r.to_dict() == results[1].to_dict() for r in results.values())
    efficiency = times[1] / (2.0 * times[2])
    print(f"speed-up at 2 workers {times[1] / times[2]:.2f}, parallel efficiency "
          f"t1 / (2 t2) = {efficiency:.2f}; identical results: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
