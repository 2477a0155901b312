"""What ``smclab run ROBOT`` costs beyond its simulation, for every robot.

Each run is one fresh process, ``python benchmarks/bench_command.py --child ROBOT``, which calls
``smclab.experiments.cli.main(["run", ROBOT, "--duration", D, "--out", TMP, "--quiet"])`` with
timers around the phases of ``cmd_run``: ``build`` (the closed loop), ``advance`` (the chunked
``Simulator.AdvanceTo``: the simulation itself), ``collect`` (logs -> ``RunResult``),
``metrics``, ``plots`` (the setup's figures), ``save`` (``run.npz``) and ``other`` (the rest of
``main()``: mostly importing the setup's module and matplotlib). The parent times the whole
process, so importing ``smclab.experiments.cli`` and the interpreter's exit count too: that is
what a user waits for. Printed per robot: the medians, and the ratios of ``main()`` and of the
whole process to the simulation (``build + advance``) and to ``advance`` alone, each ratio taken
inside one process.

Usage::

    python benchmarks/bench_command.py [--robots arm exo nao ur5e] [--duration 10]
                                       [--repeats 1] [--profile 25]

``--profile N`` runs each robot once more under cProfile and prints its top ``N`` functions by
cumulative time.
"""

import argparse
import dataclasses
import importlib
import json
import statistics
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

START = time.perf_counter()
ROBOTS = ("arm", "exo", "nao", "ur5e")
PHASES = ("import", "build", "advance", "collect", "metrics", "plots", "save", "main")


def _timed(module, name, times):
    """Replace ``module.name`` by a wrapper that adds its wall seconds to ``times[name]``."""
    function = getattr(module, name)

    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            times[name] = times.get(name, 0.0) + time.perf_counter() - start

    setattr(module, name, wrapper)


def child(robot, duration, out, profile):
    """Run ``smclab run robot`` in this process; print its phases' wall seconds as JSON."""
    from smclab.diagrams.result import RunResult
    from smclab.experiments import cli

    times = {"import": time.perf_counter() - START}
    simulate = importlib.import_module("smclab.diagrams.simulate")  # the module, not the function

    _timed(cli, "build_closed_loop", times)
    _timed(simulate, "advance", times)
    _timed(simulate, "collect", times)
    _timed(cli, "_run_metrics", times)
    _timed(RunResult, "save", times)
    get_setup = cli.get_setup

    def timed_setup(name):
        setup = get_setup(name)
        holder = types.SimpleNamespace(plots=setup.plots)
        _timed(holder, "plots", times)
        return dataclasses.replace(setup, plots=holder.plots)

    cli.get_setup = timed_setup
    argv = ["run", robot, "--duration", f"{duration:g}", "--out", str(out), "--quiet"]
    start = time.perf_counter()
    if profile:
        import cProfile
        import pstats

        profiler = cProfile.Profile()
        status = profiler.runcall(cli.main, argv)
        pstats.Stats(profiler, stream=sys.stderr).sort_stats("cumulative").print_stats(profile)
    else:
        status = cli.main(argv)
    times["main"] = time.perf_counter() - start
    times["build"] = times.pop("build_closed_loop", 0.0)
    times["metrics"] = times.pop("_run_metrics", 0.0)
    if status != 0:
        raise SystemExit(f"smclab run {robot} exited with {status}")
    print(json.dumps(times))


def run_child(robot, duration, out, profile=0):
    """One fresh process: its wall seconds and the phases it reported."""
    command = [sys.executable, __file__, "--child", robot, "--duration", f"{duration:g}",
               "--out", str(out)]
    if profile:
        command += ["--profile", str(profile)]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr}")
    wall = time.perf_counter() - start
    if profile:
        print(done.stderr)
    return wall, json.loads(done.stdout.strip().splitlines()[-1])


def report(robot, runs):
    """One line per robot: median phases, and the ratios of ``main()`` and of the whole
    process to the simulation (``build + advance``) and to ``advance`` alone."""
    median = {k: statistics.median(r[1].get(k, 0.0) for r in runs) for k in PHASES}
    median["process"] = statistics.median(r[0] for r in runs)
    median["other"] = median["main"] - sum(median[k] for k in PHASES[1:-1])

    def ratio(total, *parts):
        return statistics.median((r[0] if total == "process" else r[1][total])
                                 / sum(r[1][p] for p in parts) for r in runs)

    print(f"{robot:5s} " + "  ".join(f"{k} {median[k]:.2f}" for k in (
        "process", *PHASES[:-1], "other", "main")))
    print(f"      main/(build+advance) {ratio('main', 'build', 'advance'):.2f}  "
          f"process/(build+advance) {ratio('process', 'build', 'advance'):.2f}  "
          f"main/advance {ratio('main', 'advance'):.2f}  "
          f"process/advance {ratio('process', 'advance'):.2f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=list(ROBOTS), choices=ROBOTS)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--profile", type=int, default=0, metavar="N",
                        help="also profile one run per robot; print the top N functions")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return child(args.child, args.duration, args.out, args.profile)
    print(f"smclab run ROBOT --duration {args.duration:g} --quiet, seconds, median of "
          f"{args.repeats} fresh processes")
    with tempfile.TemporaryDirectory() as tmp:
        for robot in args.robots:
            runs = [run_child(robot, args.duration, Path(tmp) / f"{robot}{i}")
                    for i in range(args.repeats)]
            report(robot, runs)
            if args.profile:
                run_child(robot, args.duration, Path(tmp) / f"{robot}-profile", args.profile)


if __name__ == "__main__":
    main()
