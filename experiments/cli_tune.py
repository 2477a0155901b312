"""The ``smclab tune`` command: its arguments into :func:`~smclab.experiments.tune.tune`, the
result folder (``result.json`` and ``convergence.png``, written as one set), SIGTERM and lost
workers as exit statuses with what a rerun resumes from.
"""

import contextlib
import json
import math
import shutil
import signal
import sys
import threading
import time
from pathlib import Path

from smclab.diagrams.io import atomic_folder, write_json
from smclab.experiments.tune import parse_torso, robust_lines, tune
from smclab.experiments.tuned_tables import OPTIMIZER_NAMES
from smclab.tuning.evaluate import WorkersLost

__all__ = ["Terminated", "plot_convergence", "run_tune"]


def plot_convergence(result, path):
    """Best cost after each iteration (the arm paper's figures 3 and 7) into ``path``."""
    from smclab.analysis.plots import save_figure, subplots

    history = [math.nan if h is None else h for h in result["history"]]
    fig, ax = subplots(figsize=(6.4, 3.6))
    ax.plot(range(1, len(history) + 1), history, "C0.-", lw=1.2,
            label=f"{OPTIMIZER_NAMES[result['optimizer']]}, best so far")
    paper = result["reference"]["paper_cost"]
    if paper is not None:
        ax.axhline(paper, color="k", ls="--", lw=0.8, label=f"paper's best cost {paper:g}")
    finite = [h for h in history if math.isfinite(h)]
    if finite and min(finite + ([] if paper is None else [paper])) > 0:
        ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"eq. 6 cost over {result['duration']:g} s" if result["setup"] == "exo"
                  else f"MRSE over {result['duration']:g} s (rad)")
    ax.set_title(f"{result['setup']}/{result['controller']}: fitness per iteration")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return save_figure(fig, path)


def run_tune(args):
    """The ``smclab tune`` command; returns the exit status."""
    names = None
    if args.gains is not None:
        names = [n.strip() for n in args.gains.split(",")]
        if not all(names):
            raise ValueError(f"--gains expects NAME,NAME, got {args.gains!r}")
    torso = parse_torso(args.torso)
    disturbed = f"d{args.disturbance:g}" if args.disturbance else None
    held = None if torso is None else "torso_" + ("_".join(torso) or "none")
    out = args.out or Path("results") / "-".join(
        x for x in ("tune", args.setup, args.controller, args.optimizer, args.scenario,
                    disturbed, held) if x)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a directory")
    start = time.perf_counter()
    try:
        with _sigterm_raises():
            result = tune(args.setup, args.controller, args.optimizer, gains=names,
                          population=args.population, iterations=args.iterations,
                          seed=args.seed, duration=args.duration, workers=args.workers,
                          dask=args.dask, checkpoint=args.checkpoint, progress=not args.quiet,
                          out=out, start_at_defaults=args.start_at_defaults,
                          backend=args.backend, scenario=args.scenario,
                          disturbance=args.disturbance, seeds=args.seeds,
                          robust=args.robust, cvar_alpha=args.cvar_alpha,
                          held_out=args.held_out, torso=torso, figures=args.figures,
                          jitter=args.jitter, jitter_points=args.jitter_points,
                          jitter_seed=args.jitter_seed, start=args.start,
                          spread=args.spread)
    except Terminated:
        print(f"smclab: terminated; every worker stopped; {_checkpoint_note(args.checkpoint)}",
              file=sys.stderr)
        return 128 + signal.SIGTERM
    except WorkersLost as error:
        print(f"smclab: tuning failed: {error}; {_checkpoint_note(args.checkpoint)}",
              file=sys.stderr)
        return 1
    wall = time.perf_counter() - start
    with atomic_folder(out) as stage:  # result.json and its figure as one set
        write_json(stage / "result.json", result)
        plot_convergence(result, stage / "convergence.png")
        _keep_checkpoint(args.checkpoint, out, stage)
    if not args.quiet:
        gains = ", ".join(f"{k} = {v:.4g}" for k, v in result["x"].items())
        cost = "inf (every candidate failed)" if result["cost"] is None else f"{result['cost']:.6g}"
        paper = result["reference"]["paper_cost"]
        at_default = result["reference"]["cost"]
        print(f"best cost {cost} at {gains}; {result['evaluations']} evaluations, "
              f"{result['failed']} failed, {wall:.1f} s wall\n"
              f"paper: {'none printed' if paper is None else f'{paper:g}'}; our model at the "
              f"default gains: {'inf' if at_default is None else f'{at_default:.6g}'}\n"
              f"wrote {out / 'result.json'} and {out / 'convergence.png'}")
    if "robust" in result:
        print(robust_lines(result["robust"]))
    return 0


class Terminated(BaseException):
    """SIGTERM arrived: unwinds the search like ``KeyboardInterrupt`` (workers killed)."""


@contextlib.contextmanager
def _sigterm_raises():
    """While the block runs (in the main thread), SIGTERM raises :class:`Terminated`."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise Terminated

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _checkpoint_note(checkpoint):
    """What a stopped search leaves to resume from, in words."""
    if checkpoint is None:
        return "no checkpoint (pass --checkpoint FILE to resume a search)"
    try:
        iteration = json.loads(Path(checkpoint).read_text())["state"]["iteration"]
    except (OSError, ValueError, KeyError, TypeError):
        return f"no iteration finished, nothing in --checkpoint {checkpoint}"
    return f"checkpoint {checkpoint} kept at iteration {iteration}; rerun to resume"


def _keep_checkpoint(checkpoint, out, stage):
    """A checkpoint kept inside ``out`` belongs to the new set too: copy it into ``stage``."""
    if checkpoint is None or not Path(checkpoint).is_file():
        return
    try:
        inside = Path(checkpoint).resolve().relative_to(Path(out).resolve())
    except ValueError:
        return
    (stage / inside).parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(checkpoint, stage / inside)
