"""``smclab tune``: tune a setup's gains with PSO or harmony search (DESIGN sections 7-8).

Writes ``DIR/result.json`` (the best gains and cost, the best cost after each iteration, the
evaluation and failure counts, the seed and the search's settings) and ``DIR/convergence.png``
(the arm paper's figures 3 and 7). Nothing in ``result.json`` depends on the executor, the
worker count, the output folder or an interruption, so the same command with the same seed
writes the same file. :func:`tuned_table_markdown` turns result files into the report's
Tables 3/4-style table.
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

from smclab.analysis.io import atomic_folder, prepare_folder, write_json
from smclab.diagrams import get_robot
from smclab.experiments.setups import get_setup
from smclab.systems.controllers.registry import get_law
from smclab.tuning import OPTIMIZERS, open_executor
from smclab.tuning.costs import DEFAULT_DURATION, arm_cost, exo_cost
from smclab.tuning.evaluate import WorkersLost
from smclab.tuning.harmony import HarmonySearch
from smclab.tuning.pso import PAPER, ParticleSwarm
from smclab.tuning.result import json_float

__all__ = ["TUNABLE_SETUPS", "optimizer_settings", "plot_convergence", "run_tune", "tune",
           "tuned_table_markdown"]

#: Setups ``smclab tune`` can tune, with their paper's best costs per controller (the exo
#: paper prints none).
TUNABLE_SETUPS = {"arm": {"twisting": 0.001629, "rise": 0.001139},  # arm paper Tables 3-4
                  "exo": {"smc": None, "astsmc": None}}
#: The exo's default budget (a 10 s walk per evaluation, 8-15 s of wall each): a memory of 10
#: harmonies, then 10 batches of 10, 110 walks, about 10-15 minutes with 2 workers.
EXO_BUDGET = {"population": 10, "iterations": 11}
OPTIMIZER_NAMES = {"pso": "PSO", "hs": "harmony search"}



def optimizer_settings(optimizer, population=None, iterations=None):
    """Keyword arguments of the optimiser's ``minimize`` for a population and iteration count.

    ``pso``: ``population`` particles for ``iterations`` swarm evaluations (default Table 2's
    20 x 50). ``hs``: a memory of ``population`` harmonies, then ``iterations - 1`` batches of
    ``population`` improvisations, so both spend ``population * iterations`` evaluations.

    Raises
    ------
    ValueError
        For an unknown optimiser, a population under 2 or too few iterations.
    """
    if optimizer not in OPTIMIZERS:
        raise ValueError(f"unknown optimizer {optimizer!r}; valid: {', '.join(OPTIMIZERS)}")
    population = PAPER["population"] if population is None else population
    iterations = PAPER["iterations"] if iterations is None else iterations
    if population < 2:
        raise ValueError(f"--population must be >= 2, got {population}")
    if iterations < 1:
        raise ValueError(f"--iterations must be >= 1, got {iterations}")
    if optimizer == "pso":
        return {"population": population, "iterations": iterations}
    if iterations < 2:
        raise ValueError("hs needs --iterations >= 2 (the first one fills the harmony memory)")
    return {"memory_size": population, "batch": population,
            "improvisations": (iterations - 1) * population}


def tune(setup="arm", controller="rise", optimizer="pso", *, gains=None, population=None,
         iterations=None, seed=0, duration=None, workers=None, dask=None, checkpoint=None,
         progress=True, out=None):
    """Run one tuning search and return the ``result.json`` dictionary.

    Parameters mirror ``smclab tune``; ``gains`` is a sequence of gain names (default: the
    paper's tuned set); ``out`` the result folder, created and checked writable before the
    search. Everything is validated before any worker starts or file is written.

    Raises
    ------
    ValueError
        For any bad argument or an unreachable Dask scheduler.
    """
    if setup not in TUNABLE_SETUPS:
        get_setup(setup)  # an unknown setup: ValueError listing the valid ones
        raise ValueError(f"tuning is available for: {', '.join(TUNABLE_SETUPS)}")
    get_law(controller)  # an unknown law: ValueError listing the registered ones
    if controller not in TUNABLE_SETUPS[setup]:
        raise ValueError(f"{setup} tuning compares the paper's laws: "
                          f"{', '.join(TUNABLE_SETUPS[setup])}; got {controller!r}")
    duration = DEFAULT_DURATION if duration is None else duration
    if setup == "exo":
        cost = exo_cost(controller, gains, duration=duration)
        population = EXO_BUDGET["population"] if population is None else population
        iterations = EXO_BUDGET["iterations"] if iterations is None else iterations
    else:
        cost = arm_cost(controller, gains, duration=duration)
    names = getattr(cost, "all_names", cost.names)  # the exo's adds the torso's parameters
    bounds = cost.bounds()
    settings = optimizer_settings(optimizer, population, iterations)
    strategy_class = ParticleSwarm if optimizer == "pso" else HarmonySearch
    strategy_class(bounds, **settings)  # validate now, before a worker starts
    if checkpoint is not None and Path(checkpoint).is_dir():
        raise ValueError(f"--checkpoint {checkpoint} is a directory")
    with open_executor(workers=workers, dask=dask) as executor:
        # Every argument is valid (the scheduler answered): make sure the result can be written
        # before the search, so it is never lost at the end.
        if checkpoint is not None:
            prepare_folder(Path(checkpoint).parent, "--checkpoint")
        if out is not None:
            prepare_folder(out, "--out")
        result = OPTIMIZERS[optimizer](cost, bounds, seed=seed, executor=executor,
                                       checkpoint=checkpoint, progress=progress,
                                       problem=cost.describe(), **settings)
    gains_class = get_robot(setup).gains_class(controller)
    tuned = cost.gains(result.x) if math.isfinite(result.cost) else None
    paper_names = gains_class.TUNABLE
    default = gains_class()
    if setup == "exo":  # the exo's own defaults, per joint as they are, and the gait's torso
        reference_x = cost.default_x()
        reference_cost = cost.safe_default()
    else:
        reference_x = default.to_vector(cost.names)
        reference_cost = cost.safe(reference_x)
    return {
        "x": dict(zip(names, (float(v) for v in result.x))),
        "cost": json_float(result.cost),
        "history": [json_float(h) for h in result.history],
        "evaluations": result.evaluations,
        "failed": result.failed,
        "seed": result.seed,
        "setup": setup,
        "controller": controller,
        "optimizer": optimizer,
        "parameters": result.parameters,
        "bounds": {n: [float(lo), float(hi)] for n, lo, hi in zip(names, *bounds)},
        "duration": cost.duration,
        "t_start": getattr(cost, "t_start", 0.0),
        **({"cost_setup": cost.describe()} if setup == "exo" else {}),
        "gains": tuned.as_dict() if tuned is not None else None,
        "failure_kinds": result.failure_kinds,
        "reference": {
            "x": dict(zip(names, (float(v) for v in reference_x))),
            "cost": json_float(reference_cost),
            "paper_x": ({n: default.as_dict()[n] for n in paper_names} if setup == "arm"
                        else None),
            "paper_cost": TUNABLE_SETUPS[setup][controller],
        },
    }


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
    out = args.out or Path("results") / f"tune-{args.setup}-{args.controller}-{args.optimizer}"
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a directory")
    start = time.perf_counter()
    try:
        with _sigterm_raises():
            result = tune(args.setup, args.controller, args.optimizer, gains=names,
                          population=args.population, iterations=args.iterations,
                          seed=args.seed, duration=args.duration, workers=args.workers,
                          dask=args.dask, checkpoint=args.checkpoint, progress=not args.quiet,
                          out=out)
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


def _gain_text(values):
    return ", ".join(f"{k} = {v:.4g}" for k, v in values.items())


def tuned_table_markdown(result_json_paths, metric="MRSE",
                         hint="smclab tune arm --controller twisting|rise --optimizer pso"):
    """A Tables 3/4-style Markdown table from ``smclab tune`` result files.

    Parameters
    ----------
    result_json_paths : iterable of path-like
        ``result.json`` files; paths that do not exist are skipped.
    metric : str
        The cost's name in the header (``"eq. 6 cost"`` for the exo).
    hint : str
        The command to suggest when no result is found.

    Returns
    -------
    str
        The table (one row per result, with the paper's gains and cost beside ours, and our
        model's cost at the paper's gains), or one sentence saying no result was found.
    """
    rows = []
    for path in result_json_paths:
        path = Path(path)
        if not path.exists():
            continue
        r = json.loads(path.read_text())
        ref = r["reference"]
        cost = "inf" if r["cost"] is None else f"{r['cost']:.6f}"
        at_paper = "inf" if ref["cost"] is None else f"{ref['cost']:.6f}"
        paper_cost = ("none printed" if ref["paper_cost"] is None
                      else f"{ref['paper_cost']:.6f}")
        paper_x = _gain_text(ref["paper_x"]) if ref["paper_x"] else "none printed"
        iters = len(r["history"])
        rows.append(
            f"| {r['controller']} | {OPTIMIZER_NAMES[r['optimizer']]} ({r['evaluations']} evals, "
            f"{iters} iterations, {r['failed']} failed, seed {r['seed']}) | {_gain_text(r['x'])}"
            f" | {cost} | {paper_x} | {paper_cost} | {at_paper} | {r['duration']:g} s |")
    if not rows:
        return f"No tuning results found; run `{hint}`."
    return "\n".join([
        f"| controller | search | tuned gains (ours) | {metric} (ours) | paper gains | paper "
        f"{metric} | our {metric} at the default (paper) gains | horizon |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
    ])
