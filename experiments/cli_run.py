"""``smclab run``: one scenario simulated into a result set, and its arguments."""

import sys
import warnings
from pathlib import Path

from smclab.diagrams import (
    SimulationDiverged,
    build_closed_loop,
    load_scenario,
    make_scenario,
    simulate,
)
from smclab.diagrams.io import atomic_folder, prepare_set, write_json, write_text
from smclab.diagrams.scenario import Percent, gains_overrides
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.experiments.cli_args import UsageError, number, parse_gain_overrides, resolve_choice
from smclab.experiments.cli_figures import FiguresFailed, start_figures
from smclab.experiments.cli_heap import long_lived_heap
from smclab.experiments.setups import available_setups, get_setup

__all__ = ["add_run_parser", "cmd_run", "run_scenario"]


def add_run_parser(sub):
    """Add ``run`` and its options to the subparsers ``sub``."""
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
    run.add_argument("--duration", type=number("--duration"), metavar="S",
                     help="simulated seconds (default: the robot's)")
    run.add_argument("--gain", action="append", metavar="NAME=VALUE", default=[],
                     help="override one gain of the law, in its own unit (N m/rad, 1/s, ...); "
                          "repeat for more")
    run.add_argument("--gains-preset", metavar="NAME",
                     help="start from the robot's named gain set (robot.yaml presets, e.g. "
                          "nao's paper: the paper's own gains) instead of its defaults")
    run.add_argument("--disturbance", type=number("--disturbance", minimum=0.0, strict=False),
                     metavar="PERCENT",
                     help="the disturbance in percent of the robot's paper scale (arm: of the "
                          "paper's tau_d, 100 by default; exo: of each joint's peak nominal "
                          "torque, 0 by default; nao: of the ball's 1.5 m/s, kicks only)")
    run.add_argument("--seed", type=number("--seed", int, 0, strict=False),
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
        scenario = make_scenario(resolve_choice("setup", args.setup, available_setups(), None))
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


def cmd_run(args):
    """Simulate the run of ``args`` and write its result set; returns the exit status."""
    scenario = run_scenario(args)
    meshcat = None
    if args.meshcat:  # only asked for: without it nothing of Meshcat is started
        from smclab.diagrams.meshcat import new_meshcat

        meshcat = new_meshcat()
        print(f"meshcat: {meshcat.web_url()}", flush=True)
    # Build first: every bad argument is refused before anything is written.
    loop = build_closed_loop(scenario, meshcat=meshcat)
    resolved = loop.scenario
    setup = get_setup(resolved.robot)  # its modules load before the heap is frozen
    out = args.out or Path("results") / "-".join(
        x for x in (resolved.robot, resolved.law, resolved.plan) if x)
    prepare_set(out, "--out")  # an unwritable --out fails before simulating
    # The figures' processes load matplotlib while this one simulates (Meshcat's server
    # threads are not forked: with it, the figures are drawn here).
    figures_drawer = start_figures(setup, 0 if meshcat is not None else None,
                                   panels=len(loop.joint_names))
    try:
        diverged, metrics, figures = _simulate_and_write(
            loop, setup, out, figures_drawer, args.quiet, meshcat)
    except FiguresFailed as error:
        if error.details:
            print(error.details.rstrip(), file=sys.stderr)
        print(f"smclab: error: {error}; {out} was left as it was", file=sys.stderr)
        return 1
    finally:
        figures_drawer.close()
    if diverged is not None:
        print(f"smclab: simulation diverged: {diverged}; kept what was logged in {out} "
              "(metrics.json: diverged)", file=sys.stderr)
        return 1
    if not args.quiet:
        print(_format_metrics({k: v for k, v in metrics.items() if k != "diverged"}))
        print(f"wrote {out / 'run.npz'}, {out / 'scenario.yaml'}, {out / 'metrics.json'} and "
              f"{', '.join(Path(f).name for f in figures)}")
    return 0


def _simulate_and_write(loop, setup, out, figures_drawer, quiet, meshcat):
    """Simulate ``loop`` and write its whole result set into ``out``: ``(diverged or None,
    metrics, figure paths)``. The figures are drawn (by ``figures_drawer``) while the metrics
    are computed; a diverged run gets none."""
    diverged = None
    with long_lived_heap():
        try:
            result = simulate(loop, progress=None if not quiet else False,
                              realtime_rate=1.0 if meshcat is not None else 0.0)  # watchable
        except SimulationDiverged as error:
            if error.result is None:
                raise
            diverged, result = error, error.result
        with atomic_folder(out) as stage:  # the whole set, or the old one, never a mix
            try:
                result.save(stage / "run.npz")
                write_text(stage / "scenario.yaml", result.metadata["scenario_file"])
                if diverged is None:
                    figures_drawer.submit(result, stage / "run.npz", stage)
                else:  # nothing to draw: the figures' process may exit by itself
                    figures_drawer.close(wait=5.0)
                metrics = _run_metrics(setup, result, diverged)
                write_json(stage / "metrics.json", metrics)
                figures = figures_drawer.collect() if diverged is None else []
            finally:
                figures_drawer.close()  # no child writes into the stage once it is removed
            if meshcat is not None:  # a diverged run's replay shows what was logged
                from smclab.diagrams.meshcat import write_replay

                figures.append(write_replay(result, stage / "replay.html", meshcat))
    return diverged, metrics, figures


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
