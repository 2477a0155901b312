"""Tune a setup's gains with PSO or harmony search (DESIGN sections 7-8): :func:`tune`.

The ``smclab tune`` command (:mod:`smclab.experiments.cli_tune`) writes ``DIR/result.json``
(the best gains and cost, the best cost after each iteration, the evaluation and failure
counts, the seed and the search's settings) and ``DIR/convergence.png`` (the arm paper's
figures 3 and 7). Nothing in ``result.json`` depends on the executor, the
worker count, the output folder or an interruption, so the same command with the same seed
writes the same file. :mod:`smclab.experiments.tuned_tables` turns result files into the
report's tuning tables (:func:`tuned_table_markdown` is re-exported here).
"""

import math
from pathlib import Path

from smclab.diagrams import get_robot
from smclab.diagrams.io import prepare_folder
from smclab.experiments.tune_scores import robust_lines, robust_setup, seed_scores
from smclab.experiments.tune_start import read_start
from smclab.experiments.tuned_tables import tuned_table_markdown
from smclab.systems.controllers.registry import get_law
from smclab.tuning import OPTIMIZERS, open_executor
from smclab.tuning.costs import TORSO_NAMES, exo_cost, tracking_cost
from smclab.tuning.evaluate import check_start
from smclab.tuning.harmony import HarmonySearch
from smclab.tuning.neighbourhood import check_figures, neighbourhood
from smclab.tuning.pso import PAPER, ParticleSwarm
from smclab.tuning.result import json_float
from smclab.tuning.robust import robust_cost

__all__ = ["optimizer_settings", "parse_torso", "robust_lines", "tune", "tuned_table_markdown"]


def parse_torso(text):
    """``--torso``: ``"none"`` -> ``()`` (the gait's own trunk pitch), ``"offset,amplitude"``
    -> those parameters searched; ``ValueError`` naming an unknown or repeated one."""
    if text is None:
        return None
    if text.strip() == "none":
        return ()
    names = tuple(n.strip() for n in text.split(","))
    unknown = [n for n in names if n not in TORSO_NAMES]
    if unknown or not names:
        raise ValueError(f"--torso names unknown trunk pitch parameter(s) "
                         f"{', '.join(map(repr, unknown))}; valid: none or a comma list of "
                         f"{', '.join(TORSO_NAMES)}")
    if len(set(names)) != len(names):
        raise ValueError(f"--torso repeats a parameter: {text!r}")
    return names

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
         progress=True, out=None, start_at_defaults=None, backend=None, scenario=None,
         disturbance=None, seeds=None, robust=None, cvar_alpha=None, held_out=None,
         torso=None, figures=None, jitter=None, jitter_points=None, jitter_seed=None,
         start=None, spread=None, pitch=None):
    """Run one tuning search and return the ``result.json`` dictionary.

    Parameters mirror ``smclab tune``; ``gains`` is a sequence of gain names (default: the
    paper's tuned set); ``out`` the result folder, created and checked writable before the
    search. Everything is validated before any worker starts or file is written.

    ``start_at_defaults`` puts the untuned defaults (``result["reference"]["x"]``) into the
    first batch, as one harmony of the initial memory or the first particle, so the tuned
    cost is never above the defaults' (default: ``tuning.start_at_defaults`` of the robot's
    ``robot.yaml``). ``backend`` (exo only) runs the law on that back-end in every walk, and
    ``scenario`` (exo only) picks the gait every walk follows (``None``: the flat-footed one;
    ``"huang"``: the paper's Fig. 1 gait); ``disturbance`` (exo only, percent, default 0)
    is the disturbance every walk is scored under, always the cost's walk seed 0 (``seed``
    seeds the search, not the disturbance). ``torso`` (exo only) names the trunk pitch
    parameters searched with the gains (default all of ``offset``, ``amplitude``,
    ``phase``; ``()``: none, every walk at the gait's own pitch, the law x robot matrix's).
    All four are part of the checkpoint's identity. ``start`` (a ``result.json`` or tuned-set
    path) puts that file's point for the law in the first batch in place of the defaults
    (:func:`~smclab.experiments.tune_start.read_start`; ``result["start"]`` names the file);
    ``spread`` (hs, with a start) draws the rest of the initial memory around it, and
    ``pitch`` (hs; ``"range"``, Geem's, or ``"value"``) is what a pitch adjustment's step
    scales with (:class:`~smclab.tuning.harmony.HarmonySearch`; ``None``: the range).

    ``seeds`` (``K``) scores every candidate over the scenario seeds ``0 .. K-1`` (the
    disturbance, terrain and noise draws), aggregated by ``robust`` (``mean``, the default,
    ``worst`` or ``cvar``, the mean of the worst ``ceil(cvar_alpha K)``, ``cvar_alpha``
    default 0.5); the tuned point and the defaults are then walked on those seeds and the
    tuned point on ``held_out`` (default 8) held-out seeds ``100 ..``, and ``result.json``
    holds both scores with every seed's (``result["robust"]``; the defaults' walks:
    ``result["reference"]["robust"]``).

    ``figures`` rounds every candidate's searched gains to that many significant figures
    before it runs, so the best point is scored as it ships (``result["gains"]`` holds the
    rounded set). ``jitter`` and ``jitter_points`` (with ``jitter_seed``, default 0) score each
    candidate also at ``jitter_points`` seeded relative perturbations of up to ``jitter``
    (:mod:`smclab.tuning.neighbourhood`), every walk aggregated by ``robust`` with the seeds'
    (on the cost's own seed when ``seeds`` is not given). Each defaults to the robot's
    ``robot.yaml`` ``tuning`` entry of that name; all off there, the score is one walk at full
    precision.

    Raises
    ------
    ValueError
        For any bad argument or an unreachable Dask scheduler.
    """
    robot = get_robot(setup)  # an unknown robot: ValueError listing the valid ones
    controller = get_law(controller).name  # an unknown law: ValueError listing them
    tuning = robot.data.tuning
    duration = tuning.duration if duration is None else duration
    figures = check_figures(tuning.figures if figures is None else figures)
    around = neighbourhood(*(tuning_value if value is None else value for value, tuning_value in
                             ((jitter, tuning.jitter), (jitter_points, tuning.jitter_points),
                              (jitter_seed, tuning.jitter_seed))))
    if tuning.cost == "eq6":
        cost = exo_cost(controller, gains, duration=duration, backend=backend,
                        scenario=scenario, disturbance=0.0 if disturbance is None else disturbance,
                        torso=TORSO_NAMES if torso is None else torso, figures=figures)
    elif tuning.cost == "mrse":
        if backend is not None:
            raise ValueError(f"--backend is for the exo's tuning; {setup}'s cost runs each "
                             "law's default")
        if disturbance is not None:
            raise ValueError(f"--disturbance is for the exo's tuning; {setup}'s cost is its "
                             "undisturbed tracking")
        if torso is not None:
            raise ValueError(f"--torso is for the exo's tuning; {setup} has no trunk pitch")
        cost = tracking_cost(setup, controller, gains, duration=duration,
                             t_start=tuning.t_start, plan=scenario, figures=figures)
    else:
        raise ValueError(f"{setup}'s robot.yaml names an unknown tuning cost {tuning.cost!r}; "
                         "valid: mrse, eq6")
    robust = robust_setup(seeds, robust, cvar_alpha, held_out, around)
    if robust is not None:
        cost = robust_cost(cost, robust["training"], robust["robust"],
                           robust.get("cvar_alpha", 0.5), around)
    population = tuning.population if population is None else population
    iterations = tuning.iterations if iterations is None else iterations
    names = getattr(cost, "all_names", cost.names)  # the exo's adds the torso's parameters
    bounds = cost.bounds()
    exo = tuning.cost == "eq6"
    default = robot.gains(controller)
    reference_x = cost.default_x() if exo else default.to_vector(cost.names)
    if start_at_defaults is None:
        start_at_defaults = tuning.start_at_defaults
    settings = optimizer_settings(optimizer, population, iterations)
    if start is not None:  # a point outside the box: ValueError naming the gain
        settings["start"] = check_start(read_start(start, controller, names), *bounds, names)
    elif start_at_defaults:  # a default outside the box: ValueError naming the gain
        settings["start"] = check_start(reference_x, *bounds, names)
    if spread is not None:
        if optimizer != "hs":
            raise ValueError(f"--spread is for hs, not {optimizer}")
        settings["spread"] = spread
    if pitch is not None:
        if optimizer != "hs":
            raise ValueError(f"pitch is for hs, not {optimizer}")
        settings["pitch"] = pitch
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
        scores = None
        if robust is not None:  # the tuned point and the defaults, seed by seed
            scores = seed_scores(cost, result.x, reference_x, robust, executor)
    tuned = cost.gains(result.x) if math.isfinite(result.cost) else None
    paper_names = default.TUNABLE
    paper_cost = tuning.paper_costs.get(controller)
    reference_walks = None
    if scores is not None:
        reference_walks = scores.pop("reference")
        reference_cost = reference_walks["score"]
    elif exo:  # the exo's own defaults, per joint as they are, and the gait's torso
        reference_cost = cost.safe_default()
    else:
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
        **({"cost_setup": cost.describe()} if exo else {}),
        "gains": tuned.as_dict() if tuned is not None else None,
        "failure_kinds": result.failure_kinds,
        "start_at_defaults": bool(start_at_defaults) and start is None,
        **({"start": str(start)} if start is not None else {}),
        **({"robust": scores} if scores is not None else {}),
        "reference": {
            "x": dict(zip(names, (float(v) for v in reference_x))),
            "gains": default.as_dict(),
            "cost": None if reference_cost is None else json_float(reference_cost),
            "paper_x": ({n: default.as_dict()[n] for n in paper_names}
                        if paper_cost is not None else None),
            "paper_cost": paper_cost,
            **({"robust": reference_walks} if reference_walks is not None else {}),
        },
    }
