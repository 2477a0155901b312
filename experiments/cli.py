"""The ``smclab`` command line.

Bad arguments exit with status 2 and one line on stderr; results are written atomically.
"""

import argparse
import atexit
import contextlib
import functools
import gc
import math
import os
import sys
import warnings
from pathlib import Path

from smclab.diagrams import (
    SimulationDiverged,
    build_closed_loop,
    get_robot,
    load_scenario,
    make_scenario,
    simulate,
)
from smclab.diagrams.io import atomic_folder, prepare_set, write_json, write_text
from smclab.diagrams.scenario import Percent, gains_overrides
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.experiments.setups import available_setups, get_setup
from smclab.systems.controllers.registry import laws

__all__ = ["main"]


class UsageError(Exception):
    """A bad command-line argument: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line and exit status 2."""

    def error(self, message):
        raise UsageError(message)


def _number(name, kind=float, minimum=0.0, strict=True):
    """An argparse type: a finite ``kind`` above ``minimum`` (or at least, if not ``strict``)."""
    noun = "an integer" if kind is int else "a number"

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {noun}, got {text!r}") from None
        if not math.isfinite(value) or (value <= minimum if strict else value < minimum):
            bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
            raise argparse.ArgumentTypeError(f"{name} must be finite and {bound}, got {text!r}"
                                             if kind is float else
                                             f"{name} must be {bound}, got {text!r}")
        return value
    return parse


def parse_gain_overrides(items):
    """``["ks=20", "beta1=3"]`` -> ``{"ks": 20.0, "beta1": 3.0}``; bad syntax is a UsageError."""
    gains = {}
    for item in items or ():
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"--gain expects NAME=VALUE, got {item!r}")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"--gain {name}: {text!r} is not a number") from None
        gains[name] = value
    return gains


def build_parser():
    """The argument parser of the ``smclab`` command."""
    parser = _Parser(prog="smclab", description="Sliding-mode-family robust control on Drake.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sub.add_parser("list", help="list setups, their controllers and scenarios")

    run = sub.add_parser(
        "run", help="simulate one scenario: a robot and a law, or a scenario file",
        description="Simulate one run. SETUP is a robot's name (smclab list) or a scenario "
                    "YAML file (such as a result's scenario.yaml); the options below override "
                    "its fields.")
    run.add_argument("setup", metavar="SETUP|FILE.yaml")
    run.add_argument("--controller", metavar="LAW",
                     help="the law (default: the first of the robot's paper)")
    run.add_argument("--scenario", metavar="PLAN",
                     help="the robot's plan (nao: straight, right, kicks; exo: huang)")
    run.add_argument("--duration", type=_number("--duration"), metavar="S",
                     help="simulated seconds (default: the robot's)")
    run.add_argument("--gain", action="append", metavar="NAME=VALUE", default=[],
                     help="override one gain of the law, in its own unit (N m/rad, 1/s, ...); "
                          "repeat for more")
    run.add_argument("--gains-preset", metavar="NAME",
                     help="start from the robot's named gain set (robot.yaml presets, e.g. "
                          "nao's paper: the paper's own gains) instead of its defaults")
    run.add_argument("--disturbance", type=_number("--disturbance", minimum=0.0, strict=False),
                     metavar="PERCENT",
                     help="the disturbance in percent of the robot's paper scale (arm: of the "
                          "paper's tau_d, 100 by default; exo: of each joint's peak nominal "
                          "torque, 0 by default; nao: of the ball's 1.5 m/s, kicks only)")
    run.add_argument("--seed", type=_number("--seed", int, 0, strict=False),
                     help="seeds the disturbance and the terrain (default 0)")
    run.add_argument("--backend", choices=("cpp", "python"),
                     help="how the law runs (default: cpp where the law allows it)")
    run.add_argument("--set", action="append", metavar="FIELD=YAML", default=[],
                     help="override any scenario field with a YAML value, e.g. period=0.002 "
                          "(s) or options={feedback_period: null}")
    run.add_argument("--out", type=Path, metavar="DIR",
                     help="result folder (default results/SETUP-LAW[-PLAN])")
    run.add_argument("--meshcat", action="store_true",
                     help="draw the run live in Meshcat (at most real time) and write replay.html "
                          "beside run.npz")
    run.add_argument("--quiet", action="store_true", help="print nothing but errors")

    tune = sub.add_parser("tune", help="tune a controller's gains with PSO or Harmony Search")
    tune.add_argument("setup")
    tune.add_argument("--controller", required=True)
    tune.add_argument("--optimizer", required=True)
    tune.add_argument("--population", type=_number("--population", int, 1, strict=False),
                      help="PSO particles, or HS memory size and batch (default 20; exo 10; "
                           ">= 2)")
    tune.add_argument("--iterations", type=_number("--iterations", int, 1, strict=False),
                      help="PSO swarm evaluations, or HS batches counting the initial memory "
                           "(default 50; exo 11)")
    tune.add_argument("--seed", type=_number("--seed", int, 0, strict=False), default=0)
    tune.add_argument("--duration", type=_number("--duration"),
                      help="simulated seconds per evaluation (default 10)")
    tune.add_argument("--gains", metavar="NAME,NAME", help="gains to tune (default: the paper's)")
    tune.add_argument("--start-at-defaults", action=argparse.BooleanOptionalAction,
                      help="put the untuned defaults into the first batch, so the result is "
                           "never worse than them (default: on for exo, off for arm, whose "
                           "Table-2 PSO starts at random)")
    tune.add_argument("--backend", choices=("cpp", "python"),
                      help="exo: how the law runs in every walk (default: cpp where it can)")
    tune.add_argument("--scenario",
                      help="exo: the gait every walk follows (default: the flat-footed one; "
                           "huang: the paper's Fig. 1 gait)")
    tune.add_argument("--disturbance", type=_number("--disturbance", minimum=0.0, strict=False),
                      metavar="PERCENT",
                      help="exo: the disturbance every walk is scored under, in percent of "
                           "the exo's torque scale (default 0)")
    tune.add_argument("--seeds", type=_number("--seeds", int, 1, strict=False), metavar="K",
                      help="score each candidate over scenario seeds 0..K-1 (disturbance, "
                           "terrain, noise), then walk the result on held-out seeds 100..")
    tune.add_argument("--robust", metavar="mean|worst|cvar",
                      help="how --seeds aggregates a candidate's costs (default mean; cvar: "
                           "the mean of the worst ceil(alpha K))")
    tune.add_argument("--cvar-alpha", type=_number("--cvar-alpha"),
                      metavar="A", help="the CVaR's share of the worst seeds, in (0, 1] "
                                        "(default 0.5)")
    tune.add_argument("--held-out", type=_number("--held-out", int, 0, strict=False),
                      metavar="N", help="with --seeds: held-out seeds 100..100+N-1 the result "
                                        "is walked on (default 8)")
    workers = tune.add_mutually_exclusive_group()
    workers.add_argument("--workers", type=_number("--workers", int, 1, strict=False),
                         help="evaluate each batch in N local processes")
    workers.add_argument("--dask", metavar="ADDRESS|local",
                         help="evaluate on a Dask scheduler, or a LocalCluster started for the run")
    tune.add_argument("--checkpoint", type=Path,
                      help="resume from FILE if it exists; rewritten after every iteration")
    tune.add_argument("--out", type=Path,
                      help="output folder (default results/tune-SETUP-CONTROLLER-OPTIMIZER)")
    tune.add_argument("--quiet", action="store_true")

    reproduce = sub.add_parser(
        "reproduce", help="every paper's comparison and report.md",
        description="Run every study's tier into --out, then render report.md. Tiers: "
        "--quick (the runs flagged quick, short horizons), the default (every run without "
        "`full: true` in its study file: each paper's main comparison), --full (every run). "
        "A run whose row is in --out is not run again; the report renders every tier's rows "
        "that are there and says which tier each section ran and when.")
    tiers = reproduce.add_mutually_exclusive_group()
    tiers.add_argument("--quick", action="store_true",
                       help="the quick tier: a few runs at short horizons, for a smoke run")
    tiers.add_argument("--full", action="store_true",
                       help="the full tier: every run, the heavy studies too (the NAO's "
                       "other TDE variants, carpet-seed walk-quality tables, speed plans and "
                       "period study, the arm on a continuous plant, the exo's PD under the "
                       "heavier model); the default tier is every paper's main comparison")
    reproduce.add_argument("--out", type=Path, default=Path("results"))
    reproduce.add_argument("--quiet", action="store_true")
    reproduce.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                           help="sections run side by side in this many processes (default: "
                                "2, or 1 on a single core)")

    bench = sub.add_parser(
        "bench", help="the robustness benchmark: every law on a robot's perturbation ladders",
        description="Run the robot's ladders (experiments/bench/ROBOT.yaml, or a ladder file) "
                    "on the held-out seeds into OUT/bench-ROBOT/rows.json (resumed where it "
                    "stopped) and render bench.md beside it.")
    bench.add_argument("robot", metavar="ROBOT|FILE.yaml")
    bench.add_argument("--laws", metavar="LAW,LAW", help="default: every registered law")
    bench.add_argument("--categories", metavar="NAME,NAME",
                       help="default: every category of the ladder")
    bench.add_argument("--seeds", type=_number("--seeds", int, 1, strict=False), metavar="N",
                       help="the first N held-out seeds (default: all)")
    bench.add_argument("--quick", action="store_true",
                       help="the ladder's quick_duration as the horizon, for a smoke run")
    bench_workers = bench.add_mutually_exclusive_group()
    bench_workers.add_argument("--workers", type=_number("--workers", int, 1, strict=False),
                               metavar="N", help="run in N local processes")
    bench_workers.add_argument("--dask", metavar="ADDRESS|local",
                               help="run on a Dask scheduler, or a LocalCluster")
    bench.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                       help="results folder (default results): DIR/bench-ROBOT/")
    bench.add_argument("--quiet", action="store_true", help="no progress lines")

    report = sub.add_parser("report", help="render RESULTS_DIR/report.md from its studies' rows "
                                           "(no simulation)")
    report.add_argument("results", type=Path, metavar="RESULTS_DIR")
    return parser


def _resolve_choice(kind, value, valid, default):
    if value is None:
        return default
    if value not in valid:
        raise UsageError(f"unknown {kind} {value!r}; valid: {', '.join(valid)}")
    return value


def cmd_list(args):
    names = available_setups()
    robots = [get_robot(name) for name in names]
    for robot in robots:
        line = f"{robot.name:4s} {robot.description}"
        if robot.scenarios:
            line += f"\n     scenarios: {', '.join(robot.scenarios)}"
        print(line)
    print("\ncontrollers (any law on any robot):")
    registered = laws()
    width = max(len(law) for law in registered)
    print(f"  {'':{width}s}  " + "  ".join(f"{r.name:11s}" for r in robots) + "  description")
    for name, law in registered.items():
        marks = "  ".join(f"{_mark(robot, law):11s}" for robot in robots)
        print(f"  {name:{width}s}  {marks}  {law.description}")
    print("\n  paper: the paper's own comparison; yes: runs; needs model: the robot has no "
          "nominal model")
    return 0


def _mark(robot, law):
    if law.name in robot.paper_laws:
        return "paper"
    if law.model == "required" and robot.nominal_model() is None:
        return "needs model"
    return "yes"


def _format_metrics(metrics):
    parts = []
    for key, value in metrics.items():
        if isinstance(value, dict):
            inner = ", ".join(f"{k}={v:.3g}" for k, v in value.items())
            parts.append(f"{key}: {inner}")
        elif isinstance(value, float):
            parts.append(f"{key}: {value:.6g}")
        else:
            parts.append(f"{key}: {value}")
    return "\n".join(parts)


def run_scenario(args):
    """The :class:`~smclab.diagrams.scenario.Scenario` of ``smclab run``'s arguments."""
    source = Path(args.setup)
    if source.suffix in (".yaml", ".yml") or source.is_file():
        scenario = load_scenario(source)
    else:
        scenario = make_scenario(_resolve_choice("setup", args.setup, available_setups(), None))
    changes = {"law": args.controller, "plan": args.scenario, "duration": args.duration,
               "seed": args.seed, "backend": args.backend, "gains_preset": args.gains_preset}
    scenario = scenario.replace(**{k: v for k, v in changes.items() if v is not None})
    if changes["law"] is not None and not args.gain:
        scenario = scenario.replace(gains={})  # another law: the robot's gains for it
    if args.gain:
        scenario = scenario.replace(gains=scenario.gains | gains_overrides(
            parse_gain_overrides(args.gain)))
    if args.disturbance is not None:
        scenario = scenario.replace(disturbance=Percent(args.disturbance))
    for item in args.set:
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"--set expects FIELD=YAML, got {item!r}")
        scenario = scenario_from_text(f"{name}: {text}", scenario, where="--set")
    return scenario


@functools.cache
def _skip_final_collection():
    """Freeze the heap at interpreter exit (registered once): the exit then skips its last
    cyclic collection over every object of Drake, NumPy and matplotlib, memory the operating
    system reclaims anyway. smclab closes every file it writes, and the interpreter still
    flushes stdout and stderr."""
    atexit.register(gc.freeze)


@contextlib.contextmanager
def _long_lived_heap():
    """Within the block, the objects alive at its start (modules, the built diagram) are left
    out of the cyclic collector's passes (``gc.freeze``); they rejoin them after it. A heap
    the caller froze stays as the caller left it."""
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def cmd_run(args):
    scenario = run_scenario(args)
    meshcat = None
    if args.meshcat:  # only asked for: without it nothing of Meshcat is started
        from smclab.diagrams.meshcat import new_meshcat, write_replay

        meshcat = new_meshcat()
        print(f"meshcat: {meshcat.web_url()}", flush=True)
    # Build first: every bad argument is refused before anything is written.
    loop = build_closed_loop(scenario, meshcat=meshcat)
    resolved = loop.scenario
    setup = get_setup(resolved.robot)  # its modules load before the heap is frozen
    out = args.out or Path("results") / "-".join(
        x for x in (resolved.robot, resolved.law, resolved.plan) if x)
    prepare_set(out, "--out")  # an unwritable --out fails before simulating
    diverged = None
    with _long_lived_heap():
        try:
            result = simulate(loop, progress=None if not args.quiet else False,
                              realtime_rate=1.0 if meshcat is not None else 0.0)  # watchable
        except SimulationDiverged as error:
            if error.result is None:
                raise
            diverged, result = error, error.result
        with atomic_folder(out) as stage:  # the whole set, or the old one, never a mix
            result.save(stage / "run.npz")
            write_text(stage / "scenario.yaml", result.metadata["scenario_file"])
            metrics = _run_metrics(setup, result, diverged)
            write_json(stage / "metrics.json", metrics)
            figures = setup.plots(result, stage) if diverged is None else []
            if meshcat is not None:  # a diverged run's replay shows what was logged
                figures.append(write_replay(result, stage / "replay.html", meshcat))
    if diverged is not None:
        print(f"smclab: simulation diverged: {diverged}; kept what was logged in {out} "
              "(metrics.json: diverged)", file=sys.stderr)
        return 1
    if not args.quiet:
        print(_format_metrics({k: v for k, v in metrics.items() if k != "diverged"}))
        print(f"wrote {out / 'run.npz'}, {out / 'scenario.yaml'}, {out / 'metrics.json'} and "
              f"{', '.join(Path(f).name for f in figures)}")
    return 0


def _run_metrics(setup, result, diverged):
    """The setup's metrics of ``result``, with ``diverged``: ``null``, or where and why."""
    try:
        with warnings.catch_warnings():  # a diverged run's overflows are expected
            if diverged is not None:
                warnings.simplefilter("ignore", RuntimeWarning)
            metrics = setup.metrics(result)
    except Exception:  # noqa: BLE001 - a diverged run's samples may defeat a metric
        if diverged is None:
            raise
        metrics = {}
    metrics["diverged"] = None if diverged is None else diverged.describe()
    return metrics


def cmd_tune(args):
    from smclab.experiments.tune import run_tune

    return run_tune(args)


def cmd_reproduce(args):
    from smclab.experiments.reproduce import reproduce

    reproduce(args.out, quick=args.quick, full=args.full, workers=args.workers,
              quiet=args.quiet)
    return 0


def _names(text, option):
    """``"a,b"`` -> ``["a", "b"]`` (``None`` stays ``None``); an empty name is a UsageError."""
    if text is None:
        return None
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise UsageError(f"{option} expects NAME,NAME,..., got {text!r}")
    return names


def cmd_bench(args):
    from smclab.experiments.bench import bench_study, ladder_from_text, ladder_text
    from smclab.experiments.report_bench import FIGURES, bench_markdown
    from smclab.experiments.study import read_rows, run_study

    text, where = ladder_text(args.robot)
    ladder = ladder_from_text(text, where=where)
    study = bench_study(ladder, laws=_names(args.laws, "--laws"),
                        categories=_names(args.categories, "--categories"), seeds=args.seeds)
    folder = args.out / study.name
    prepare_set(folder, "--out")
    write_text(folder / "ladder.yaml", text)  # the ladder the rows are scored on
    say = None if args.quiet else (lambda line: print(line, flush=True))
    path = run_study(study, args.out, quick=args.quick, workers=args.workers, dask=args.dask,
                     progress=say)
    figures = [name for name in FIGURES if (folder / name).exists()]
    bench = folder / "bench.md"
    write_text(bench, bench_markdown(read_rows(path)["rows"], ladder, figures=figures,
                                     heading="#") + "\n")
    if not args.quiet:
        print(f"wrote {path} and {bench}")
    return 0


def cmd_report(args):
    from smclab.experiments.report import write_report

    print(f"wrote {write_report(args.results)}")
    return 0


COMMANDS = {"list": cmd_list, "run": cmd_run, "tune": cmd_tune, "reproduce": cmd_reproduce,
            "report": cmd_report, "bench": cmd_bench}


def main(argv=None):
    """Entry point of the ``smclab`` console script; returns the exit status."""
    _skip_final_collection()
    try:
        args = build_parser().parse_args(argv)
        return COMMANDS[args.command](args)
    except (UsageError, ValueError) as error:
        print(f"smclab: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (smclab list | head): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as error:  # e.g. --out names a file or an unwritable folder
        print(f"smclab: error: {error.strerror or error}: {error.filename or ''}",
              file=sys.stderr)
        return 2
    except SimulationDiverged as error:
        print(f"smclab: simulation failed: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("smclab: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

