"""``smclab tune``'s robust score: the seeds and neighbourhood a candidate is scored over, the
tuned point's and the defaults' walks on them after the search, and those scores in words.

A search is robust when it names ``--seeds K`` (training seeds ``0 .. K-1``, then held-out
seeds ``100 ..``) or a neighbourhood (``--jitter REL --jitter-points K``, on the cost's own seed
alone unless ``--seeds`` is given too); ``--robust`` then aggregates every walk of a candidate.
"""

from smclab.tuning.robust import (
    AGGREGATES,
    HELD_OUT_START,
    check_alpha,
    evaluate_seeds,
    held_out_seeds,
    seed_summary,
)
from smclab.tuning.search import check_count

__all__ = ["robust_lines", "robust_setup", "seed_scores"]


def robust_setup(seeds, robust, cvar_alpha, held_out, around=None):
    """The training and held-out seeds, the aggregate and the neighbourhood ``around`` (a
    :class:`~smclab.tuning.neighbourhood.Neighbourhood` or ``None``), validated; ``None``
    when the score is one walk (no ``seeds``, no ``around``).

    Raises
    ------
    ValueError
        For an option that needs ``--seeds`` or a neighbourhood without one, an unknown
        aggregate, a ``--cvar-alpha`` without ``--robust cvar``, or bad counts.
    """
    if seeds is None and around is None:
        for name, value in (("--robust", robust), ("--cvar-alpha", cvar_alpha),
                            ("--held-out", held_out)):
            if value is not None:
                raise ValueError(f"{name} needs --seeds K (or --jitter REL --jitter-points K)")
        return None
    if seeds is None:  # the neighbourhood on the cost's own seed
        if held_out is not None:
            raise ValueError("--held-out needs --seeds K")
        training, held = [0], []
    else:
        count = check_count("--seeds", seeds, 1)
        if count > HELD_OUT_START:
            raise ValueError(f"--seeds must be at most {HELD_OUT_START} (the held-out seeds "
                             f"start there), got {count}")
        held = check_count("--held-out", 8 if held_out is None else held_out, 0)
        training, held = list(range(count)), list(held_out_seeds(held))
    robust = "mean" if robust is None else robust
    if robust not in AGGREGATES:
        raise ValueError(f"unknown --robust aggregate {robust!r}; valid: {', '.join(AGGREGATES)}")
    if cvar_alpha is not None and robust != "cvar":
        raise ValueError(f"--cvar-alpha is for --robust cvar, not {robust}")
    described = {"training": training, "held_out": held, "robust": robust}
    if robust == "cvar":
        described["cvar_alpha"] = check_alpha(0.5 if cvar_alpha is None else cvar_alpha)
    if around is not None:
        described.update(around.describe())
    return described


def seed_scores(cost, x, reference_x, setup, executor):
    """The tuned ``x`` on the training seeds (at each point of its neighbourhood) and the
    held-out seeds (at ``x``), and ``reference_x`` as ``x`` on the training seeds, every walk
    at once on ``executor``: ``{"seeds", "training", "held_out", "reference"}``, each score
    ``cost``'s aggregate with its per-walk rows (a neighbourhood's rows name their ``point``,
    0 the candidate itself, and the ``x`` walked)."""
    training, held = tuple(setup["training"]), tuple(setup["held_out"])
    tuned_points, reference_points = cost.points(x), cost.points(reference_x)
    requests = ([(p, training) for p in tuned_points] + [(x, held)]
                + [(p, training) for p in reference_points])
    rows = evaluate_seeds(cost, requests, executor)
    n = len(tuned_points)
    tuned_train, tuned_held, reference = rows[:n], rows[n], rows[n + 1:]
    around = cost.neighbourhood is not None
    summary = {"seeds": setup,
               "training": seed_summary(_by_seed(tuned_train, tuned_points, around),
                                        cost.robust, cost.alpha, cost.falls_first),
               "reference": seed_summary(_by_seed(reference, reference_points, around),
                                         cost.robust, cost.alpha, cost.falls_first)}
    if held:
        summary["held_out"] = seed_summary(tuned_held, cost.robust, cost.alpha,
                                           cost.falls_first)
    return summary


def _by_seed(rows_per_point, points, around):
    """Per-point rows, one list per point, as one list seed by seed, each seed's points in
    order (the order :meth:`~smclab.tuning.robust.RobustCost.tasks` walks them in)."""
    if not around:
        return rows_per_point[0]
    return [{**rows[i], "point": k, "x": [float(v) for v in points[k]]}
            for i in range(len(rows_per_point[0]))
            for k, rows in enumerate(rows_per_point)]


def robust_lines(robust):
    """The training and held-out scores of ``result["robust"]``, side by side, in words."""
    seeds = robust["seeds"]
    how = seeds["robust"] + (f" alpha {seeds['cvar_alpha']:g}" if "cvar_alpha" in seeds else "")
    if "jitter" in seeds:
        how += (f", each seed at the point and {seeds['jitter_points']} neighbours within "
                f"{seeds['jitter']:g} relative")

    def score(part):
        value = part["score"]
        return (f"{'inf' if value is None else f'{value:.6g}'} ({how}), walked "
                f"{part['walked']} of {part['of']}")

    lines = [f"training seeds {_span(seeds['training'])}: {score(robust['training'])}"]
    if "held_out" in robust:
        lines.append(f"held-out seeds {_span(seeds['held_out'])}: {score(robust['held_out'])}")
    for name in ("training", "held_out"):
        for row in robust.get(name, {}).get("per_seed", []):
            cost = "inf" if row["cost"] is None else f"{row['cost']:.6g}"
            fall = (f"fell at {row['fall_time']:.2f} s" if row.get("fell")
                    else row.get("failure", "walked"))
            point = f" point {row['point']}" if "point" in row else ""
            lines.append(f"  {name.replace('_', '-')} seed {row['seed']}{point}: {cost}, {fall}")
    return "\n".join(lines)


def _span(seeds):
    """``0-3`` for consecutive seeds, else ``0, 2, 5``."""
    if len(seeds) > 1 and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))
