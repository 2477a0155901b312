"""What one tuning evaluation costs beyond its simulation, per setup, as a ratio in one run.

Each setup's cost is the one ``smclab tune`` builds from the robot's ``robot.yaml``: the arm's
MRSE (eq. 12, RISE, a 10 s run), the exo's eq. 6 (ASTSMC, a walk of ``--exo-duration`` s) and
the NAO's walk cost (its servo PD, a 5 s walk). In a spawned process, as a pool worker is, the
setup's first evaluation is timed alone (what a worker pays once: imports done, caches cold),
then the repeats alternate one evaluation (``cost(x)`` at the defaults: scenario, closed-loop
build, simulation, collect, metric) with the bare ``Simulator.AdvanceTo`` of the same diagram
(built and initialised untimed). Times are the worker's CPU seconds; the ratio column is the
median of the repeats' ratios, the range spans them. With ``--cold``, each repeat also times
one evaluation after :func:`clear_build_caches` (what every evaluation paid before the
per-process caches of the walk plan and the engine's yaw Jacobian): the ``cold`` columns.

Usage::

    python benchmarks/bench_evaluation.py [--setups arm,exo,nao] [--repeats 3]
                                          [--exo-duration 10] [--quick] [--cold]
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


def clear_build_caches():
    """Empty what a process caches across builds: the NAO's walk plans and yaw Jacobians."""
    from smclab.planning.nao.turning import yaw_jacobian
    from smclab.planning.nao.walk import plan_walk

    plan_walk.cache_clear()
    yaw_jacobian.cache_clear()


def _timed(cost, x):
    start = time.process_time()
    value = cost(x)
    return time.process_time() - start, value


def measure(setup, duration, repeats, cold=False):
    """In this (worker) process: ``{"first", "evaluation": [...], "cold": [...],
    "simulation": [...], "cost"}``, CPU seconds; every evaluation's cost must be the first's."""
    cost, x = make_cost(setup, duration)
    first, value = _timed(cost, x)
    evaluation, uncached, simulation = [], [], []
    for _ in range(repeats):
        seconds, again = _timed(cost, x)
        evaluation.append(seconds)
        if cold:
            clear_build_caches()
            seconds, fresh = _timed(cost, x)
            uncached.append(seconds)
            if fresh != value:
                raise RuntimeError(f"{setup}: an evaluation with cleared caches gives {fresh!r}, "
                                   f"not {value!r}")
        if again != value:
            raise RuntimeError(f"{setup}: a repeated evaluation gives {again!r}, not {value!r}")
        simulation.append(bare_simulation(cost, x))
    return {"first": first, "evaluation": evaluation, "cold": uncached,
            "simulation": simulation, "cost": float(value), "duration": cost.duration}


def main(argv=None):
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--setups", default="arm,exo,nao")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--exo-duration", type=float, default=None,
                        help="the exo's walk (s; default: its robot.yaml tuning duration)")
    parser.add_argument("--quick", action="store_true",
                        help="1 s runs past the cost's start, 1 repeat (a smoke run)")
    parser.add_argument("--cold", action="store_true",
                        help="also time each repeat's evaluation with the build caches cleared")
    args = parser.parse_args(argv)
    setups = [s.strip() for s in args.setups.split(",") if s.strip()]
    unknown = [s for s in setups if s not in SETUPS]
    if unknown or args.repeats < 1:
        parser.error(f"unknown setup(s) {', '.join(unknown)}; valid: {', '.join(SETUPS)}"
                     if unknown else "--repeats must be >= 1")
    context = multiprocessing.get_context("spawn")  # what a RestartablePool worker is
    print(f"one evaluation vs its bare AdvanceTo, worker CPU seconds, {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f}", flush=True)
    cold = f" {'cold':>7s} {'ratio':>6s} {'range':>10s}" if args.cold else ""
    print(f"{'setup':14s} {'horizon':>7s} {'first':>7s} {'eval':>7s} {'sim':>7s} {'ratio':>6s} "
          f"{'range':>10s}{cold}  cost")
    for setup in setups:
        # --quick: 1 s past the cost's window start (the NAO's MRSE starts at 1 s).
        duration = (1.0 + get_robot(setup).data.tuning.t_start if args.quick else
                    args.exo_duration if setup == "exo" else None)
        with context.Pool(1) as pool:
            m = pool.apply(measure, (setup, duration, 1 if args.quick else args.repeats,
                                     args.cold))
        row = [f"{setup + '/' + SETUPS[setup]:14s} {m['duration']:6g}s {m['first']:7.3f}"]
        for key in ("evaluation", "cold") if args.cold else ("evaluation",):
            ratios = [e / s for e, s in zip(m[key], m["simulation"])]
            row.append(f"{statistics.median(m[key]):7.3f}"
                       + (f" {statistics.median(m['simulation']):7.3f}" if key != "cold" else "")
                       + f" {statistics.median(ratios):6.3f} "
                         f"{min(ratios):4.3f}-{max(ratios):4.3f}")
        print(" ".join(row) + f"  {m['cost']:.6g}", flush=True)
    print(f"load average after {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
