"""The report's tuning tables, read from ``smclab tune`` result files (``result.json``).

:func:`tuned_table_markdown` is the arm paper's Tables 3/4 (our gains and MRSE beside the
paper's); :func:`exo_tuned_table_markdown` is the exo's, which has no printed gains to compare
with: per law, the tuned gains and torso parameters with their eq. 6 cost beside the untuned
defaults and theirs; :func:`exo_seed_table_markdown` puts a seed-robust search's training and
held-out scores side by side.
"""

import json
from pathlib import Path

import numpy as np

__all__ = ["exo_seed_table_markdown", "exo_tuned_table_markdown", "tuned_table_markdown"]

OPTIMIZER_NAMES = {"pso": "PSO", "hs": "harmony search"}


def _results(paths):
    """The parsed result files that exist, in order."""
    return [json.loads(Path(p).read_text()) for p in paths if Path(p).exists()]


def _records(paths):
    """Each law's result in the files that exist, in order: a ``result.json`` holds one, a
    tuned set (``experiments/exo_tuned_*.json``) one per law."""
    for data in _results(paths):
        laws = data.get("laws")
        yield from (laws.values() if isinstance(laws, dict) else [data])


def _gain_text(values):
    return ", ".join(f"{k} = {v:.4g}" for k, v in values.items())


def _cost_text(value):
    return "inf" if value is None else f"{value:.6f}"


def _search_text(r):
    start = {True: ", from the defaults", False: ", random start"}.get(
        r.get("start_at_defaults"), "")
    seeds = r.get("robust", {}).get("seeds")
    scored = (f", each over seeds {_seed_span(seeds['training'])} ({_aggregate_text(seeds)})"
              if seeds else "")
    return (f"{OPTIMIZER_NAMES[r['optimizer']]} ({r['evaluations']} evals{scored}, "
            f"{len(r['history'])} iterations, {r['failed']} failed, seed {r['seed']}{start})")


def _seed_span(seeds):
    if len(seeds) > 1 and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def _aggregate_text(seeds):
    if seeds["robust"] == "cvar":
        return f"CVaR at {seeds['cvar_alpha']:g}"
    return {"mean": "mean", "worst": "worst case"}[seeds["robust"]]


def tuned_table_markdown(result_json_paths, metric="MRSE",
                         hint="smclab tune arm --controller twisting|rise --optimizer pso"):
    """A Tables 3/4-style Markdown table from ``smclab tune`` result files.

    Parameters
    ----------
    result_json_paths : iterable of path-like
        ``result.json`` files; paths that do not exist are skipped.
    metric : str
        The cost's name in the header.
    hint : str
        The command to suggest when no result is found.

    Returns
    -------
    str
        The table (one row per result, with the paper's gains and cost beside ours, and our
        model's cost at the paper's gains), or one sentence saying no result was found.
    """
    rows = []
    for r in _results(result_json_paths):
        ref = r["reference"]
        paper_cost = ("none printed" if ref["paper_cost"] is None
                      else f"{ref['paper_cost']:.6f}")
        paper_x = _gain_text(ref["paper_x"]) if ref["paper_x"] else "none printed"
        rows.append(f"| {r['controller']} | {_search_text(r)} | {_gain_text(r['x'])} | "
                    f"{_cost_text(r['cost'])} | {paper_x} | {paper_cost} | "
                    f"{_cost_text(ref['cost'])} | {r['duration']:g} s |")
    if not rows:
        return f"No tuning results found; run `{hint}`."
    return "\n".join([
        f"| controller | search | tuned gains (ours) | {metric} (ours) | paper gains | paper "
        f"{metric} | our {metric} at the default (paper) gains | horizon |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
    ])


def _value_text(value):
    """A gain as it is set: a scalar, one leg's values when both legs agree, or all six."""
    array = np.atleast_1d(np.asarray(value, dtype=float))
    if array.size == 1:
        return f"{array[0]:.4g}"
    half = array.size // 2
    if array.size % 2 == 0 and np.array_equal(array[:half], array[half:]):
        return "/".join(f"{v:.4g}" for v in array[:half]) + " per leg"
    return "/".join(f"{v:.4g}" for v in array)


def _exo_columns(gains, x, names, torso):
    """``(gain text, torso text)`` of one gain set and its searched vector ``x``."""
    gain_text = ", ".join(f"{n} = {_value_text(gains[n])}" for n in names)
    torso_text = ", ".join(f"{n} = {x[f'torso_{n}']:.4g}" for n in torso)
    return gain_text, torso_text


def exo_tuned_table_markdown(result_json_paths,
                             hint="smclab tune exo --controller smc|astsmc --optimizer hs"):
    """The exo's tuning table from ``smclab tune exo`` result files.

    One row per result: the search, the tuned gains as set per joint (a per-joint default
    scaled to the searched mean) and torso parameters with their eq. 6 cost, then the exo's
    untuned defaults and their eq. 6 cost over the same walk.

    Parameters
    ----------
    result_json_paths : iterable of path-like
        ``result.json`` files of ``smclab tune exo`` or tuned sets of them
        (:func:`~smclab.experiments.exo_tuned.tuned_set`); paths that do not exist are skipped.
    hint : str
        The command to suggest when no result is found.

    Returns
    -------
    str
        The table, or one sentence saying no result was found.
    """
    rows = []
    for r in _records(result_json_paths):
        ref, setup = r["reference"], r["cost_setup"]
        names, torso = setup["gains"], setup["torso"]
        tuned = (_exo_columns(r["gains"], r["x"], names, torso) if r["gains"] is not None
                 else ("none (every walk failed)", ""))
        default = _exo_columns(ref.get("gains") or ref["x"], ref["x"], names, torso)
        extras = "".join(f", {text}" for text in (
            setup.get("backend"), setup.get("scenario") and f"{setup['scenario']} gait") if text)
        rows.append(f"| {r['controller']} | {_search_text(r)} | {tuned[0]} | {tuned[1]} | "
                    f"{_cost_text(r['cost'])} | {default[0]} | {default[1]} | "
                    f"{_cost_text(ref['cost'])} | {setup['duration']:g} s, "
                    f"{setup['disturbance']:g} % disturbance, model "
                    f"{100 * setup['model_mass_error']:+g} %{extras} |")
    if not rows:
        return f"No tuning results found; run `{hint}`."
    return "\n".join([
        "| law | search | tuned gains | tuned torso (rad) | eq. 6 cost, tuned | default gains "
        "| default torso (rad) | eq. 6 cost, defaults | walk |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
    ])


def _per_seed_text(part):
    """``seed: cost`` per seed, a fall marked with its time."""
    cells = []
    for row in part["per_seed"]:
        cost = _cost_text(row["cost"])
        fall = f" (fell {row['fall_time']:.2f} s)" if row.get("fell") else ""
        cells.append(f"{row['seed']}: {cost}{fall}")
    return "; ".join(cells)


def exo_seed_table_markdown(result_json_paths):
    """Training and held-out scores, side by side, of the seed-robust searches among
    ``result_json_paths`` (those tuned with ``--seeds``): per law the aggregate, the eq. 6 score
    and the walks that did not fall on each seed set, then every seed's cost.

    Returns
    -------
    str
        The table, or ``""`` when no result was tuned over seeds.
    """
    rows = []
    for r in _records(result_json_paths):
        robust = r.get("robust")
        if robust is None:
            continue
        seeds, train = robust["seeds"], robust["training"]
        held = robust.get("held_out", {"score": None, "walked": 0, "of": 0, "per_seed": []})
        setup = r["cost_setup"]
        rows.append(f"| {r['controller']} | {setup['disturbance']:g} % | "
                    f"{_aggregate_text(seeds)} | {_seed_span(seeds['training'])} | "
                    f"{_cost_text(train['score'])} | {train['walked']} of {train['of']} | "
                    f"{_seed_span(seeds['held_out'])} | {_cost_text(held['score'])} | "
                    f"{held['walked']} of {held['of']} | {_per_seed_text(train)} | "
                    f"{_per_seed_text(held)} |")
    if not rows:
        return ""
    return "\n".join([
        "| law | disturbance | aggregate | training seeds | eq. 6, training | walked, training "
        "| held-out seeds | eq. 6, held-out | walked, held-out | training, per seed "
        "| held-out, per seed |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
        *rows,
    ])
