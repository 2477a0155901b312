"""Wall time of the arm paper's full PSO (Table 2) with 1 and 2 local worker processes, or of
the exo's default Harmony Search against the sum of its simulations.

The search is ``smclab tune arm --optimizer pso``'s: population 20, 50 iterations, so 1000
evaluations of a 10 s arm run, each iteration's swarm one batch through a
``ProcessPoolExecutor``. Prints both wall times (pool start-up included), the parallel
efficiency ``t1 / (2 t2)``, the CPU seconds spent (this process and its workers), whether the
two searches found the same result (they must), and the load average before and after.

Usage::

    python benchmarks/bench_tuning.py [--controller rise|twisting] [--quick] [--serial]
                                      [--workers 1,2] [--iterations 50]
    python benchmarks/bench_tuning.py --exo-hs LAW [--population P] [--iterations I]

``--quick``: 4 x 2 evaluations of a 1 s run (a smoke test); ``--serial`` also times the search
in this process; ``--workers`` the pool sizes; ``--iterations`` fewer of the paper's iterations.
The floor is the evaluation count times the wall time of one run of Drake's C++
``PidController`` closing the same arm (``bench_arm.make_pid_diagram``, ``AdvanceTo`` alone,
the median of three runs before the searches and three after), divided by the workers; each
search's wall and CPU seconds are printed as ratios to it (CPU holds on a busy machine).

``--exo-hs LAW`` times ``smclab tune exo --controller LAW --optimizer hs`` in this process
against the sum of its walks' simulations (:func:`timed_exo_hs`).
"""

import argparse
import importlib
import os
import statistics
import time


def pid_run_seconds(duration, repeats=3):
    """``(wall, cpu)``: seconds of each of ``repeats`` ``AdvanceTo(duration)`` of the C++ PID
    arm loop, wall and this process's CPU."""
    from _timing import time_advance
    from bench_arm import initial_context, make_pid_diagram

    from smclab.diagrams import get_robot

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
    from smclab.tuning import open_executor, pso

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


def timed_exo_hs(law, population=None, iterations=None):
    """``smclab tune exo --controller LAW --optimizer hs`` in this process, timed:
    ``{"cpu", "wall"}`` of the whole call, ``{"simulation_cpu", "simulation_wall"}`` summed
    over its walks' ``advance``, ``"walks"`` (how many) and ``"result"`` (``tune``'s).

    The call holds the search, its defaults' walk and everything around them; the simulations
    are every ``advance`` its walks run (building, collecting and scoring excluded). The budget
    is ``robot.yaml``'s (10 harmonies, then 10 batches of 10: 110 walks of 10 s, and the
    defaults' walk); ``population`` and ``iterations`` shrink it with the same walks, so the
    ratio holds up to the one-off costs (the first walk's caches), spread over fewer walks.
    Only ``smclab.experiments.tune`` and ``smclab.diagrams.simulate`` are imported, so another
    checkout of the package on ``PYTHONPATH`` is timed the same way.
    """
    from smclab.experiments.tune import tune

    # The module, not the function smclab.diagrams re-exports under its name.
    simulate_module = importlib.import_module("smclab.diagrams.simulate")
    advance = simulate_module.advance
    spent = {"simulation_cpu": 0.0, "simulation_wall": 0.0, "walks": 0}

    def timed_advance(*args, **kwargs):
        cpu, wall = time.process_time(), time.perf_counter()
        try:
            return advance(*args, **kwargs)
        finally:
            spent["simulation_cpu"] += time.process_time() - cpu
            spent["simulation_wall"] += time.perf_counter() - wall
            spent["walks"] += 1

    simulate_module.advance = timed_advance
    try:
        cpu, wall = time.process_time(), time.perf_counter()
        result = tune("exo", law, "hs", population=population, iterations=iterations,
                      progress=False)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    finally:
        simulate_module.advance = advance
    return {"cpu": cpu, "wall": wall, **spent, "result": result}


def exo_hs_main(args):
    """Print :func:`timed_exo_hs`'s numbers for ``--exo-hs``."""
    print(f"smclab tune exo --controller {args.exo_hs} --optimizer hs (population "
          f"{args.population or 'robot.yaml'}, iterations {args.iterations or 'robot.yaml'}), "
          f"in-process; {os.cpu_count()} CPUs, load average before {os.getloadavg()[0]:.2f}",
          flush=True)
    m = timed_exo_hs(args.exo_hs, args.population, args.iterations)
    result = m["result"]
    print(f"  walks {m['walks']} ({result['evaluations']} evaluations of "
          f"{result['duration']:g} s and the defaults' walk), best cost {result['cost']:.6g}")
    print(f"  CPU  {m['cpu']:8.1f} s, simulations {m['simulation_cpu']:8.1f} s: ratio "
          f"{m['cpu'] / m['simulation_cpu']:.3f}; per walk {m['cpu'] / m['walks']:.2f} s "
          f"against {m['simulation_cpu'] / m['walks']:.2f} s")
    print(f"  wall {m['wall']:8.1f} s, simulations {m['simulation_wall']:8.1f} s: ratio "
          f"{m['wall'] / m['simulation_wall']:.3f}; load average now {os.getloadavg()[0]:.2f}")
    return 0


def main(argv=None):
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default="rise", choices=("rise", "twisting"))
    parser.add_argument("--quick", action="store_true", help="a few short evaluations")
    parser.add_argument("--serial", action="store_true", help="also time it in-process")
    parser.add_argument("--workers", default="1,2", help="pool sizes, comma-separated")
    parser.add_argument("--iterations", type=int, default=None,
                        help="PSO iterations of the full-size swarm (default: the paper's 50); "
                        "--exo-hs: the search's iterations (default robot.yaml's)")
    parser.add_argument("--exo-hs", metavar="LAW", default=None,
                        help="time the exo's default Harmony Search for LAW instead")
    parser.add_argument("--population", type=int, default=None,
                        help="--exo-hs: harmony memory and batch size (default robot.yaml's)")
    args = parser.parse_args(argv)
    if args.exo_hs is not None:
        return exo_hs_main(args)
    if args.population is not None:
        parser.error("--population is for --exo-hs")
    from smclab.tuning import pso
    from smclab.tuning.costs import tracking_cost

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
