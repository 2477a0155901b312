"""What one tuning evaluation costs beyond its simulation, per setup, as a ratio in one run.

Each setup's cost is the one ``smclab tune`` builds from the robot's ``robot.yaml``: the arm's
MRSE (eq. 12, RISE, a 10 s run), the exo's eq. 6 (ASTSMC, a walk of ``--exo-duration`` s) and
the NAO's walk cost (its servo PD, a 5 s walk). In a spawned process, as a pool worker is, the
setup's first evaluation is timed alone (what a worker pays once: imports done, caches cold),
then the repeats alternate one evaluation (``cost(x)`` at the defaults: scenario, closed-loop
build, simulation, collect, metric) with the bare ``Simulator.AdvanceTo`` of the same diagram
(built and initialised untimed). Times are the worker's CPU seconds; the ratio column is the
median of the repeats' ratios, the range spans them.

Usage::

    python benchmarks/bench_evaluation.py [--setups arm,exo,nao] [--repeats 3]
                                          [--exo-duration 10] [--quick]
"""

import argparse
import multiprocessing
import os
import statistics
import time

from smclab.diagrams import get_robot

SETUPS = {"arm": "rise", "exo": "astsmc", "nao": "pd"}


def make_cost(setup, duration=None):
    """The cost ``smclab tune SETUP`` builds for the setup's law, and its default ``x``."""
    from smclab.tuning.costs import exo_cost, tracking_cost

    tuning = get_robot(setup).data.tuning
    duration = tuning.duration if duration is None else duration
    law = SETUPS[setup]
    if tuning.cost == "eq6":
        cost = exo_cost(law, duration=duration)
        return cost, cost.default_x()
    cost = tracking_cost(setup, law, duration=duration, t_start=tuning.t_start)
    return cost, get_robot(setup).gains(law).to_vector(cost.names)


def bare_simulation(cost, x):
    """CPU seconds of ``AdvanceTo`` over the cost's horizon on the diagram it builds at ``x``."""
    from pydrake.systems.analysis import Simulator

    from smclab.diagrams import build_closed_loop

    loop = build_closed_loop(cost.run_scenario(x))
    simulator = Simulator(loop.diagram, loop.initial_context())
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(loop.scenario.duration)
    return time.process_time() - start


def measure(setup, duration, repeats):
    """In this (worker) process: ``{"first", "evaluation": [...], "simulation": [...],
    "cost"}``, CPU seconds."""
    cost, x = make_cost(setup, duration)
    start = time.process_time()
    value = cost(x)
    first = time.process_time() - start
    evaluation, simulation = [], []
    for _ in range(repeats):
        start = time.process_time()
        cost(x)
        evaluation.append(time.process_time() - start)
        simulation.append(bare_simulation(cost, x))
    return {"first": first, "evaluation": evaluation, "simulation": simulation,
            "cost": float(value), "duration": cost.duration}


def main(argv=None):
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--setups", default="arm,exo,nao")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--exo-duration", type=float, default=None,
                        help="the exo's walk (s; default: its robot.yaml tuning duration)")
    parser.add_argument("--quick", action="store_true", help="1 s runs, 1 repeat (a smoke run)")
    args = parser.parse_args(argv)
    setups = [s.strip() for s in args.setups.split(",") if s.strip()]
    unknown = [s for s in setups if s not in SETUPS]
    if unknown or args.repeats < 1:
        parser.error(f"unknown setup(s) {', '.join(unknown)}; valid: {', '.join(SETUPS)}"
                     if unknown else "--repeats must be >= 1")
    context = multiprocessing.get_context("spawn")  # what a RestartablePool worker is
    print(f"one evaluation vs its bare AdvanceTo, worker CPU seconds, {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f}", flush=True)
    print(f"{'setup':14s} {'horizon':>7s} {'first':>7s} {'eval':>7s} {'sim':>7s} {'ratio':>6s} "
          f"{'range':>10s}  cost")
    for setup in setups:
        duration = 1.0 if args.quick else (args.exo_duration if setup == "exo" else None)
        with context.Pool(1) as pool:
            m = pool.apply(measure, (setup, duration, 1 if args.quick else args.repeats))
        ratios = [e / s for e, s in zip(m["evaluation"], m["simulation"])]
        print(f"{setup + '/' + SETUPS[setup]:14s} {m['duration']:6g}s {m['first']:7.3f} "
              f"{statistics.median(m['evaluation']):7.3f} "
              f"{statistics.median(m['simulation']):7.3f} {statistics.median(ratios):6.3f} "
              f"{min(ratios):4.3f}-{max(ratios):4.3f}  {m['cost']:.6g}", flush=True)
    print(f"load average after {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
