"""The benchmark's scores, a pure function of its rows.

:func:`score`: a law passes a level when it succeeds on at least the ladder's ``pass_share``
(90 %) of the seeds; a category's score is the share of its levels passed, the overall score
the mean over categories. Each comes with a 95 % percentile bootstrap interval over seeds: the
seeds are resampled with replacement (the same resample for every level of a law, as the seeds
are paired across levels), ``resamples`` times, from ``numpy.random.default_rng(rng_seed)``.
"""

import numpy as np

from smclab.experiments.bench_measures import row_success

__all__ = ["percentile_interval", "score", "split_id"]


def split_id(run_id):
    """``(law, category, level)`` of a run id ``LAW-CATEGORY-LEVEL``."""
    law, category, level = run_id.rsplit("-", 2)
    return law, category, int(level)


def percentile_interval(samples):
    """The 95 % percentile interval ``[low, high]`` of bootstrap ``samples``."""
    low, high = np.percentile(samples, [2.5, 97.5])
    return [float(low), float(high)]


def score(rows, ladder, resamples=1000, rng_seed=0):
    """Scores of every law in ``rows`` on ``ladder`` (a pure function of the rows).

    A law's seeds are those of its rows, a category's levels those with a row (a quick
    ladder runs a few); a missing (level, seed) row counts as a failure. Returns ``{law:
    {"overall": {"score", "interval"}, "categories": {category: {"score", "interval",
    "levels": [level indices], "success": [share per level], "passed": [bool per
    level]}}}}``; intervals are 95 % percentile bootstrap intervals over the seeds (see the
    module's description).
    """
    table = {}
    for row in rows:
        if row is None:
            continue
        law, category, level = split_id(row["id"])
        table.setdefault(law, {}).setdefault(category, {})[(level, row["seed"])] = row_success(
            row, ladder.criterion)
    rng = np.random.default_rng(rng_seed)
    out = {}
    for law, by_category in table.items():
        seeds = sorted({seed for cells in by_category.values() for _, seed in cells})
        picks = rng.integers(0, len(seeds), size=(resamples, len(seeds)))
        categories, boot = {}, []
        for category in (c for c in ladder.categories if c in by_category):
            cells = by_category[category]
            levels = sorted({level for level, _ in cells})
            success = np.array([[cells.get((level, seed), False) for seed in seeds]
                                for level in levels], dtype=float)
            passed = success.mean(axis=1) >= ladder.pass_share - 1e-12
            resampled = success[:, picks].mean(axis=2) >= ladder.pass_share - 1e-12
            scores = resampled.mean(axis=0)
            boot.append(scores)
            categories[category] = {"score": float(passed.mean()),
                                    "interval": percentile_interval(scores),
                                    "levels": levels, "success": success.mean(axis=1).tolist(),
                                    "passed": passed.tolist()}
        overall = np.mean([c["score"] for c in categories.values()])
        out[law] = {"overall": {"score": float(overall),
                                "interval": percentile_interval(np.mean(boot, axis=0))},
                    "categories": categories}
    return out
