"""Wall time of the arm paper's full PSO (Table 2) with 1 and 2 local worker processes.

The search is the one ``smclab tune arm --optimizer pso`` runs: population 20, 50 iterations,
so 1000 evaluations of a 10 s arm run, each iteration's swarm one batch through a
``ProcessPoolExecutor``. Prints both wall times (pool start-up included), the parallel
efficiency at two workers, ``t1 / (2 t2)``, the CPU seconds spent (this process and its
workers; a wall time well above the CPU time per worker means the machine was busy), whether
the two searches found the same result (they must), and the load average before and after.

Usage::

    python benchmarks/bench_tuning.py [--controller rise|twisting] [--quick] [--serial]
                                      [--workers 1,2] [--iterations 50]

``--quick`` runs 4 x 2 evaluations of a 1 s run, a smoke test of the script; ``--serial`` also
times the search in this process, without a pool; ``--workers`` picks the pool sizes (default
1,2); ``--iterations`` runs fewer of the paper's iterations (the same swarm, the same 10 s runs).

The floor is the search's simulations alone: its evaluation count times the wall time of one
run of Drake's C++ ``PidController`` closing the same arm (``bench_arm.make_pid_diagram``, the
same horizon, ``AdvanceTo`` alone, the median of three runs timed before the searches and three
after), divided by the workers; each search's wall time is printed as a ratio to it, and its CPU
seconds (this process and its workers) as a ratio to the floor's runs' CPU seconds, which holds
on a busy machine, where the workers do not get a core each.
"""

import argparse
import os
import statistics
import time

from _timing import time_advance
from bench_arm import initial_context, make_pid_diagram

from smclab.diagrams import get_robot
from smclab.tuning import open_executor, pso
from smclab.tuning.costs import tracking_cost


def pid_run_seconds(duration, repeats=3):
    """``(wall, cpu)``: seconds of each of ``repeats`` ``AdvanceTo(duration)`` of the C++ PID
    arm loop, wall and this process's CPU."""
    diagram, plant = make_pid_diagram(get_robot("arm").plant_time_step)
    wall, cpu = [], []
    for _ in range(repeats):
        start = time.process_time()
        wall.append(time_advance(diagram, initial_context(diagram, plant), duration))
        cpu.append(time.process_time() - start)
    return wall, cpu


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
    parser.add_argument("--workers", default="1,2", help="pool sizes, comma-separated")
    parser.add_argument("--iterations", type=int, default=None,
                        help="PSO iterations of the full-size swarm (default: the paper's 50)")
    args = parser.parse_args(argv)
    try:
        pools = [int(w) for w in args.workers.split(",")]
    except ValueError:
        parser.error(f"--workers must be integers, comma-separated, got {args.workers!r}")
    if not pools or min(pools) < 1:
        parser.error(f"--workers must be integers >= 1, got {args.workers!r}")
    if args.quick:
        settings, duration = {"population": 4, "iterations": 2}, 1.0
    else:
        settings, duration = {"population": pso.PAPER["population"],
                              "iterations": args.iterations or pso.PAPER["iterations"]}, 10.0
    cost = tracking_cost("arm", args.controller, duration=duration)
    evaluations = settings["population"] * settings["iterations"]
    print(f"PSO on arm/{args.controller}: {evaluations} evaluations of a {duration:g} s run; "
          f"{os.cpu_count()} CPUs, load average before {os.getloadavg()[0]:.2f}", flush=True)
    pid = pid_run_seconds(duration)
    times, cpus, results = {}, {}, {}
    runs = (["serial"] if args.serial else []) + pools
    for workers in runs:
        wall, cpu, result = timed_search(cost, settings,
                                         None if workers == "serial" else workers)
        times[workers], cpus[workers], results[workers] = wall, cpu, result
        label = "in-process" if workers == "serial" else f"{workers} worker(s)"
        print(f"  {label:12s} {wall:8.1f} s wall, {wall / evaluations * 1e3:6.1f} ms per "
              f"evaluation, {cpu:8.1f} CPU s, best cost {result.cost:.6g}, load average now "
              f"{os.getloadavg()[0]:.2f}", flush=True)
    after = pid_run_seconds(duration)
    pid, pid_cpu = pid[0] + after[0], pid[1] + after[1]
    run_wall, run_cpu = statistics.median(pid), statistics.median(pid_cpu)
    print(f"floor: {evaluations} x {run_wall * 1e3:.1f} ms (the C++ PID loop's {duration:g} s "
          f"run, median of {len(pid)}, {min(pid) * 1e3:.1f}-{max(pid) * 1e3:.1f}; "
          f"{run_cpu * 1e3:.1f} ms CPU) / workers")
    for workers in runs:
        floor = evaluations * run_wall / (1 if workers == "serial" else workers)
        label = "in-process" if workers == "serial" else f"{workers} worker(s)"
        print(f"  {label:12s} {times[workers]:8.1f} s wall / floor {floor:8.1f} s = "
              f"{times[workers] / floor:.2f}; CPU {cpus[workers]:.1f} s / "
              f"{evaluations * run_cpu:.1f} s = {cpus[workers] / (evaluations * run_cpu):.2f}")
    first = results[runs[0]].to_dict()
    same = all(r.to_dict() == first for r in results.values())
    if 1 in times and 2 in times:
        print(f"speed-up at 2 workers {times[1] / times[2]:.2f}, parallel efficiency "
              f"t1 / (2 t2) = {times[1] / (2.0 * times[2]):.2f}")
    print(f"identical results: {same}; load average now {os.getloadavg()[0]:.2f}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
