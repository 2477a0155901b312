"""The papers' claims as benchmark results: law A against law B, paired per held-out seed.

A :class:`Claim` (``experiments/bench_claims.yaml``) names a robot, two laws, a measure of a
benchmark row (:data:`MEASURES`: the joint tracking RMS, a chattering measure or a walk
measure, over the window the robot's criterion scores), the direction that makes the claim
hold, and the ladder categories it is read on. :func:`evaluate_claim` pairs the two laws'
rows of the same category, level and seed: on a seed where both ran the horizon (measured,
not diverged, not fallen) the claim holds when A's measure is strictly better than B's; where
only A ran it, it holds (B's failure is the worse outcome); where A did not, it does not.
Per level it gives ``k`` of ``n`` seeds, the share ``k / n`` with a 95 % percentile
bootstrap interval over the seeds (``resamples`` resamples with replacement from
``numpy.random.default_rng(rng_seed)``, as :func:`smclab.experiments.bench.score`), and the
mean of A - B over the seeds where both ran.
"""

import dataclasses
import difflib
import math
from importlib import resources

import numpy as np
from pydrake.common.yaml import yaml_load_data

from smclab.experiments.bench_measures import WALK_MEASURES, window
from smclab.experiments.bench_score import percentile_interval, split_id
from smclab.experiments.study import check_keys

__all__ = ["MEASURES", "Claim", "claim_command", "claims_from_text", "evaluate_claim",
           "load_claims", "measure_value"]

#: The measures a claim compares: ``joint_rms`` (rad or m: the root mean square over the
#: joints of each joint's RMS error), the three chattering measures of a window, and the
#: walk measures.
MEASURES = ("joint_rms", "chattering", "chattering_power_share", "sign_changes_per_s",
            *WALK_MEASURES)
_KEYS = ("name", "robot", "statement", "source", "law", "other", "measure", "better",
         "categories")


@dataclasses.dataclass(frozen=True)
class Claim:
    """``statement`` (from ``source``): on ``robot``, ``law`` has a ``better`` (``lower`` or
    ``higher``) ``measure`` than ``other``, read on the ladder's ``categories`` (empty:
    every category)."""

    name: str
    robot: str
    statement: str
    law: str
    other: str
    measure: str
    better: str = "lower"
    source: str = ""
    categories: tuple = ()


def claims_from_text(text, where="claims", ladders=None):
    """The :class:`Claim` s of YAML ``text`` (``claims: [...]``); ``ValueError`` with one
    line naming the culprit: an unknown key, law or measure, and, given ``ladders`` (robot
    name -> :class:`~smclab.experiments.bench.Ladder`), an unknown robot or category."""
    from smclab.systems.controllers.registry import laws as registered

    try:
        data = yaml_load_data(text)
    except Exception as error:  # noqa: BLE001 - PyYAML's scanner and parser errors
        raise ValueError(f"{where} is not valid YAML: {str(error).splitlines()[0]}") from None
    check_keys(data, ("claims",), where)
    items = data.get("claims")
    if not isinstance(items, list) or not items:
        raise ValueError(f"{where}.claims must be a non-empty list of claims")
    out, names = [], set()
    for i, item in enumerate(items):
        here = f"{where} claims[{i}]"
        check_keys(item, _KEYS, here)
        missing = [k for k in ("name", "robot", "statement", "law", "other", "measure")
                   if k not in item]
        if missing:
            raise ValueError(f"{here} has no {missing[0]!r}")
        claim = Claim(**{k: str(v) for k, v in item.items() if k != "categories"},
                      categories=tuple(item.get("categories") or ()))
        if claim.name in names:
            raise ValueError(f"{here}: the name {claim.name!r} is used twice")
        names.add(claim.name)
        for key in ("law", "other"):
            if getattr(claim, key) not in registered():
                raise ValueError(f"{here}.{key}: unknown law {getattr(claim, key)!r}; valid: "
                                 f"{', '.join(registered())}")
        if claim.law == claim.other:
            raise ValueError(f"{here}: law and other are both {claim.law!r}")
        if claim.measure not in MEASURES:
            near = difflib.get_close_matches(claim.measure, MEASURES, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(f"{here}.measure: unknown measure {claim.measure!r}{hint}; valid: "
                             f"{', '.join(MEASURES)}")
        if claim.better not in ("lower", "higher"):
            raise ValueError(f"{here}.better must be lower or higher, got {claim.better!r}")
        if ladders is not None:
            _check_ladder(claim, ladders, here)
        out.append(claim)
    return out


def _check_ladder(claim, ladders, here):
    if claim.robot not in ladders:
        raise ValueError(f"{here}.robot: no benchmark ladder for {claim.robot!r}; valid: "
                         f"{', '.join(ladders)}")
    categories = ladders[claim.robot].categories
    unknown = [c for c in claim.categories if c not in categories]
    if unknown:
        raise ValueError(f"{here}.categories: unknown category {unknown[0]!r}; valid: "
                         f"{', '.join(categories)}")


def load_claims():
    """The shipped claims, ``experiments/bench_claims.yaml``."""
    text = (resources.files("smclab.experiments") / "bench_claims.yaml").read_text()
    return claims_from_text(text, where="bench_claims.yaml")


def claim_command(claim, categories=None):
    """The ``smclab bench`` command line that runs the rows ``claim`` reads (of
    ``categories`` only, if given)."""
    categories = claim.categories if categories is None else categories
    extra = f" --categories {','.join(categories)}" if categories else ""
    return f"smclab bench {claim.robot} --laws {claim.law},{claim.other}{extra} --out RESULTS"


def _ran(row):
    """Whether ``row`` ran the horizon: measured, not diverged, not fallen."""
    if row is None or row.get("measures") is None or row.get("diverged") or row.get("failure"):
        return False
    return not (row["measures"].get("walk") or {}).get("fell", False)


def measure_value(row, measure, settling_time):
    """``measure`` of ``row`` over the window a criterion with ``settling_time`` scores
    (:func:`~smclab.experiments.bench_measures.window`); ``None`` where it has none."""
    if measure in WALK_MEASURES:
        value = (row["measures"].get("walk") or {}).get(measure)
    elif measure == "joint_rms":
        rms = np.asarray(window(row, settling_time)["rms"], dtype=float)
        value = float(np.sqrt(np.mean(rms ** 2))) if rms.size else None
    else:
        value = window(row, settling_time).get(measure)
    return None if value is None or not math.isfinite(value) else float(value)


def evaluate_claim(claim, rows, ladder, resamples=1000, rng_seed=0):
    """``claim`` on ``rows`` of ``ladder``'s bench: ``{category: [per level {"level",
    "value", "k", "n", "share", "interval", "mean_difference", "both_ran", "only_law_ran",
    "only_other_ran", "neither_ran"}]}``, over the (category, level)s where both laws have
    rows, on the seeds where both do. ``value``: the level's size on the category's axis;
    ``mean_difference``: mean of A - B where both ran (``None`` where none did); the last four
    count the seeds by which of the two ran the horizon."""
    cells = {}
    for row in rows:
        if row is None:
            continue
        law, category, level = split_id(row["id"])
        if law in (claim.law, claim.other) and (not claim.categories
                                                or category in claim.categories):
            cells.setdefault((category, level), {}).setdefault(row["seed"], {})[law] = row
    sign = 1.0 if claim.better == "lower" else -1.0
    settling = ladder.criterion.settling_time
    out = {}
    for category in ladder.categories:
        for level in sorted(lv for c, lv in cells if c == category):
            pairs = {s: p for s, p in cells[(category, level)].items() if len(p) == 2}
            if not pairs:
                continue
            holds, differences, ran = [], [], {"law": 0, "other": 0, "neither": 0}
            for seed in sorted(pairs):
                a, b = pairs[seed][claim.law], pairs[seed][claim.other]
                va = measure_value(a, claim.measure, settling) if _ran(a) else None
                vb = measure_value(b, claim.measure, settling) if _ran(b) else None
                if va is not None and vb is not None:
                    differences.append(va - vb)
                    holds.append(sign * (va - vb) < 0)
                else:
                    holds.append(va is not None)
                    ran["law" if va is not None else "other" if vb is not None
                        else "neither"] += 1
            holds = np.asarray(holds, dtype=float)
            picks = np.random.default_rng(rng_seed).integers(
                0, holds.size, size=(resamples, holds.size))
            out.setdefault(category, []).append({
                "level": level, "value": ladder.categories[category]["values"][level],
                "k": int(holds.sum()), "n": int(holds.size), "share": float(holds.mean()),
                "interval": percentile_interval(holds[picks].mean(axis=1)),
                "mean_difference": float(np.mean(differences)) if differences else None,
                "both_ran": len(differences), "only_law_ran": ran["law"],
                "only_other_ran": ran["other"], "neither_ran": ran["neither"]})
    return out
