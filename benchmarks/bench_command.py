"""What ``smclab run ROBOT`` costs beyond its simulation, for every robot.

Each run is one fresh process, ``python benchmarks/bench_command.py --child ROBOT``, which calls
``smclab.experiments.cli.main(["run", ROBOT, "--duration", D, "--out", TMP, "--quiet"])`` with
timers around the phases of ``cmd_run``: ``build``, ``advance`` (the chunked
``Simulator.AdvanceTo``: the simulation itself), ``collect``, ``metrics``, ``plots`` (the
figures; where forked processes draw them, ``experiments/cli_figures.py``, the wait for them
after the metrics; ``shares``: each share's process's CPU seconds, the run's loading included
since ``cli_figure_child.py``), ``save`` (``run.npz``) and ``other`` (the rest of ``main()``:
the setup's import, forking). The parent times the whole process, imports and exit included:
what a user waits for. Printed per robot: the medians, and the ratios of ``main()`` and of the
whole process to the simulation (``build + advance``), each inside one process, in wall and in CPU
seconds (``time.process_time`` per phase; ``getrusage`` of the whole process, which counts its
reaped children, the figures' processes), since a shared machine's wall times are noisy.

``--baseline REV`` times an earlier commit's tree too, alternating robot by robot, so both see
the same machine. ``floor`` is a process that imports only pydrake's framework and plant.

Usage::

    python benchmarks/bench_command.py [--robots arm exo nao ur5e] [--duration 10]
                                       [--repeats 1] [--profile 25] [--baseline REV]

``--profile N`` also prints each robot's top ``N`` functions by cumulative time (cProfile).
"""

import argparse
import dataclasses
import importlib
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

START, START_CPU = time.perf_counter(), time.process_time()
ROBOTS = ("arm", "exo", "nao", "ur5e")
PHASES = ("import", "build", "advance", "collect", "metrics", "plots", "save", "main")


def _timed(module, name, times, key=None):
    """Replace ``module.name`` by a wrapper that adds its wall seconds to ``times[key]`` and
    its CPU seconds to ``times[key + "_cpu"]`` (``key``: ``name`` by default)."""
    function = getattr(module, name)
    key = name if key is None else key

    def wrapper(*args, **kwargs):
        start, cpu = time.perf_counter(), time.process_time()
        try:
            return function(*args, **kwargs)
        finally:
            times[key] = times.get(key, 0.0) + time.perf_counter() - start
            times[f"{key}_cpu"] = times.get(f"{key}_cpu", 0.0) + time.process_time() - cpu

    setattr(module, name, wrapper)


def child(robot, duration, out, profile):
    """Run ``smclab run robot`` in this process; print its phases' seconds as JSON."""
    from smclab.diagrams.result import RunResult
    from smclab.experiments import cli

    try:  # the run command's module (its own since cli.py's split; cli.py itself before)
        run_module = importlib.import_module("smclab.experiments.cli_run")
    except ModuleNotFoundError:
        run_module = cli
    times = {"import": time.perf_counter() - START, "import_cpu": time.process_time() - START_CPU}
    simulate = importlib.import_module("smclab.diagrams.simulate")  # the module, not the function

    _timed(run_module, "build_closed_loop", times)
    _timed(simulate, "advance", times)
    _timed(simulate, "collect", times)
    _timed(run_module, "_run_metrics", times)
    _timed(RunResult, "save", times)
    if hasattr(run_module, "start_figures"):  # the drawers (that may fork) since they exist
        figures = importlib.import_module("smclab.experiments.cli_figures")
        for drawer in (figures.ForkedFigures, figures.InProcessFigures):
            _timed(drawer, "collect", times, key="plots")
        # the figures' processes' own module (cli_figures.py itself before its split; not
        # found by import, since smclab's namespace may reach into the tree timed beside it)
        processes = (figures if hasattr(figures, "_draw_share")
                     else importlib.import_module("smclab.experiments.cli_figure_child"))
        log = Path(f"{out}.figures.jsonl")  # the figures' processes append their CPU seconds
        for name in ("_warm_up", "_draw_share"):
            _logged(processes, name, log)
    else:
        get_setup = run_module.get_setup

        def timed_setup(name):
            setup = get_setup(name)
            holder = types.SimpleNamespace(plots=setup.plots)
            _timed(holder, "plots", times)
            return dataclasses.replace(setup, plots=holder.plots)

        run_module.get_setup = timed_setup
    argv = ["run", robot, "--duration", f"{duration:g}", "--out", str(out), "--quiet"]
    start, cpu = time.perf_counter(), time.process_time()
    if profile:
        import cProfile
        import pstats

        profiler = cProfile.Profile()
        status = profiler.runcall(cli.main, argv)
        pstats.Stats(profiler, stream=sys.stderr).sort_stats("cumulative").print_stats(profile)
    else:
        status = cli.main(argv)
    times["main"], times["main_cpu"] = time.perf_counter() - start, time.process_time() - cpu
    for old, new in (("build_closed_loop", "build"), ("_run_metrics", "metrics")):
        for suffix in ("", "_cpu"):
            times[new + suffix] = times.pop(old + suffix, 0.0)
    if status != 0:
        raise SystemExit(f"smclab run {robot} exited with {status}")
    log = Path(f"{out}.figures.jsonl")
    if log.is_file():
        for line in log.read_text().splitlines():
            name, seconds = json.loads(line)
            times.setdefault(name, []).append(seconds)
    print(json.dumps(times))


def _logged(module, name, log):
    """Replace ``module.name`` by a wrapper that appends ``[name, CPU seconds]`` to ``log``: it
    runs in the figures' forked processes, whose own timers die with them."""
    function = getattr(module, name)

    def wrapper(*args, **kwargs):
        cpu = time.process_time()
        try:
            return function(*args, **kwargs)
        finally:
            with open(log, "a") as file:
                file.write(json.dumps([name, time.process_time() - cpu]) + "\n")

    setattr(module, name, wrapper)


def _children_cpu():
    """User and system CPU seconds of this process's finished children."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _environment(pythonpath):
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = f"{pythonpath}{os.pathsep}{env.get('PYTHONPATH', '')}"
    return env


def run_child(robot, duration, out, profile=0, pythonpath=None):
    """One fresh process (``pythonpath`` first on its path): its wall and CPU seconds, and
    the phases it reported."""
    command = [sys.executable, __file__, "--child", robot, "--duration", f"{duration:g}",
               "--out", str(out)]
    if profile:
        command += ["--profile", str(profile)]
    start, cpu = time.perf_counter(), _children_cpu()
    done = subprocess.run(command, capture_output=True, text=True,
                          env=_environment(pythonpath))
    wall, cpu = time.perf_counter() - start, _children_cpu() - cpu
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr}")
    if profile:
        print(done.stderr)
    return wall, cpu, json.loads(done.stdout.strip().splitlines()[-1])


def floor():
    """Wall and CPU seconds of a process that imports what any run of a plant needs."""
    start, cpu = time.perf_counter(), _children_cpu()
    subprocess.run([sys.executable, "-c",
                    "import pydrake.systems.framework, pydrake.multibody.plant"], check=True)
    return time.perf_counter() - start, _children_cpu() - cpu


def report(label, runs):
    """Two lines per robot and tree: the median phases (wall seconds) and the process's CPU
    seconds, then the ratios of ``main()`` and of the whole process to the simulation
    (``build + advance``), in wall and in CPU seconds, each taken inside one process."""
    median = {k: statistics.median(r[2].get(k, 0.0) for r in runs) for k in PHASES}
    median["process"] = statistics.median(r[0] for r in runs)
    median["other"] = median["main"] - sum(median[k] for k in PHASES[1:-1])

    def ratio(total, cpu):
        suffix = "_cpu" if cpu else ""
        return statistics.median(
            (r[1 if cpu else 0] if total == "process" else r[2][total + suffix])
            / (r[2]["build" + suffix] + r[2]["advance" + suffix]) for r in runs)

    print(f"{label:14s} " + "  ".join(f"{k} {median[k]:.2f}" for k in (
        "process", *PHASES[:-1], "other", "main"))
        + f"  cpu: process {statistics.median(r[1] for r in runs):.2f}  build+advance "
        f"{statistics.median(r[2]['build_cpu'] + r[2]['advance_cpu'] for r in runs):.2f}")
    print(f"{'':14s} wall: main/(build+advance) {ratio('main', False):.2f}  "
          f"process/(build+advance) {ratio('process', False):.2f}   "
          f"cpu: main/(build+advance) {ratio('main', True):.2f}  "
          f"process/(build+advance) {ratio('process', True):.2f}")
    print(f"{'':14s} critical path in cpu seconds / (build+advance) "
          f"{statistics.median(_critical(r[2]) for r in runs):.2f}" + (
              f"   figures' processes, cpu: warm-up "
              f"{statistics.median(sum(r[2]['_warm_up']) for r in runs):.2f}  shares "
              f"{' '.join(f'{x:.2f}' for x in runs[0][2]['_draw_share'])}"
              if all("_draw_share" in r[2] for r in runs) else ""))


def _critical(phases):
    """The run's critical path in CPU seconds over its ``build + advance``: what a quiet
    machine with a core for the figures waits for. This process's own CPU seconds (imports,
    ``main()``) plus, where forked processes draw the figures, what the slowest share's
    drawing takes beyond the metrics computed meanwhile, plus what their import and warm-up
    (from the fork on, on the other core) take beyond the simulation."""
    late = max(0.0, sum(phases.get("_warm_up", [])) - phases["advance_cpu"]
               - phases["collect_cpu"] - phases["save_cpu"])
    wait = late + max(phases.get("_draw_share", [0.0])) - phases["metrics_cpu"]
    return ((phases["import_cpu"] + phases["main_cpu"] + max(0.0, wait))
            / (phases["build_cpu"] + phases["advance_cpu"]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=list(ROBOTS), choices=ROBOTS)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--profile", type=int, default=0, metavar="N",
                        help="also profile one run per robot; print the top N functions")
    parser.add_argument("--baseline", metavar="REV",
                        help="also time REV's tree, alternating with this one")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return child(args.child, args.duration, args.out, args.profile)
    print(f"smclab run ROBOT --duration {args.duration:g} --quiet, seconds, median of "
          f"{args.repeats} fresh processes; load average {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"now": None}
        if args.baseline:
            from bench_cli_run import export_tree  # beside this file

            trees = {args.baseline: export_tree(args.baseline, Path(tmp) / "baseline"), **trees}
        wall, cpu = floor()
        print(f"floor (a process importing pydrake's framework and plant): wall {wall:.2f}  "
              f"cpu {cpu:.2f}")
        for robot in args.robots:
            runs = {label: [] for label in trees}
            for i in range(args.repeats):
                for label, path in trees.items():
                    runs[label].append(run_child(robot, args.duration,
                                                 Path(tmp) / f"{robot}-{label}-{i}",
                                                 pythonpath=path))
            for label in trees:
                report(f"{robot} {label}", runs[label])
            if args.profile:
                run_child(robot, args.duration, Path(tmp) / f"{robot}-profile", args.profile)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
