"""The claims tables of a robot's benchmark section, and their figure.

:func:`claims_markdown` writes, per claim of the robot (:mod:`smclab.experiments.bench_claims`),
a table of category x level: the held-out seeds on which it holds (``k/n``), the share, its
95 % bootstrap interval and the mean difference A - B, then a sentence evaluated on those
numbers; a claim whose laws have no rows says which command runs them.
:func:`claims_figure` draws ``claims.png``: per claim the share holding against level, a line
per category with its interval. :func:`absent_claims_markdown` names the command of every
claim whose robot has no bench rows in a results folder.
"""

from pathlib import Path

import numpy as np

from smclab.experiments.bench_claims import claim_command, evaluate_claim

__all__ = ["absent_claims_markdown", "claims_figure", "claims_markdown"]


def _fmt(value):
    return "-" if value is None else f"{value:.3g}"


def _verdict(claim, table):
    """One sentence on ``table`` (:func:`evaluate_claim`): at how many levels it holds on
    every seed, on a majority, on none."""
    entries = [e for levels in table.values() for e in levels]
    every = sum(e["k"] == e["n"] for e in entries)
    none = sum(e["k"] == 0 for e in entries)
    majority = sum(2 * e["k"] > e["n"] for e in entries)
    k, n = sum(e["k"] for e in entries), sum(e["n"] for e in entries)
    neither = sum(e["neither_ran"] for e in entries)
    return (f"Over the {len(entries)} (category, level) cells run, the claim holds on every "
            f"seed in {every}, on a majority of the seeds in {majority} and on none in {none}; "
            f"on {k} of {n} paired runs in all"
            + (f" ({neither} where neither law ran the horizon count as not holding)."
               if neither else "."))


def claims_markdown(rows, ladder, claims, prefix="", figures=()):
    """The claims of ``ladder``'s robot among ``claims``, evaluated on the bench ``rows``."""
    lines = []
    for claim in (c for c in claims if c.robot == ladder.robot):
        table = evaluate_claim(claim, rows, ladder)
        lines += ["", f"**Claim: \"{claim.statement}\"** ({claim.source}). {claim.law} against "
                  f"{claim.other} on the same scenario and held-out seed, {claim.measure} "
                  f"({claim.better} is better) over the window the criterion scores; a seed "
                  f"where only {claim.law} ran the horizon (no divergence, no fall) counts as "
                  "holding, one where it did not as not holding."]
        if not table:
            lines += ["", f"No rows of both laws here: `{claim_command(claim)}` runs them."]
            continue
        lines += ["", f"| category | level | holds on | share | 95 % interval | mean "
                  f"{claim.law} - {claim.other} | ran: both / only {claim.law} / only "
                  f"{claim.other} / neither |", "|---|---|---|---|---|---|---|"]
        for category, levels in table.items():
            axis = ladder.categories[category]["axis"]
            for e in levels:
                low, high = e["interval"]
                lines.append(f"| {category} | {e['value']:g} ({axis}) | {e['k']}/{e['n']} | "
                             f"{e['share']:.2f} | [{low:.2f}, {high:.2f}] | "
                             f"{_fmt(e['mean_difference'])} | {e['both_ran']} / "
                             f"{e['only_law_ran']} / {e['only_other_ran']} / "
                             f"{e['neither_ran']} |")
        lines += ["", _verdict(claim, table)]
        missing = [c for c in (claim.categories or ladder.categories) if c not in table]
        if missing:
            lines += ["", f"Not run here: {', '.join(missing)} "
                      f"(`{claim_command(claim, missing)}`)."]
    if lines and "claims.png" in figures:
        lines += ["", f"![share of seeds on which each claim holds]({prefix}claims.png)"]
    return "\n".join(lines)


def absent_claims_markdown(root, claims):
    """Claims whose robot has no ``bench-ROBOT/rows.json`` under ``root``, each with the
    command that runs its rows (empty when every robot has rows)."""
    absent = [c for c in claims if not (Path(root) / f"bench-{c.robot}" / "rows.json").exists()]
    if not absent:
        return ""
    lines = ["", "**Claims without rows here.** Each needs its robot's benchmark rows:", ""]
    lines += [f"- \"{c.statement}\" ({c.source}): `{claim_command(c)}`" for c in absent]
    return "\n".join(lines)


def claims_figure(rows, ladder, claims, folder):
    """Draw ``claims.png`` into ``folder``: a panel per claim of the robot with rows, the
    share of seeds on which it holds against the level index, a line per category with its
    95 % interval; returns its path, or ``None`` when no claim has rows."""
    from smclab.analysis.plots import save_figure, subplots

    tables = [(c, evaluate_claim(c, rows, ladder)) for c in claims if c.robot == ladder.robot]
    tables = [(c, t) for c, t in tables if t]
    if not tables:
        return None
    fig, axes = subplots(1, len(tables), figsize=(4.4 * len(tables) + 1, 3.3), squeeze=False)
    for ax, (claim, table) in zip(axes[0], tables):
        for k, (category, levels) in enumerate(table.items()):
            # Categories that agree are drawn a hair apart, so that none hides another.
            x = np.array([e["level"] for e in levels]) + 0.04 * (k - (len(table) - 1) / 2)
            share = np.array([e["share"] for e in levels])
            interval = np.array([e["interval"] for e in levels])
            ax.errorbar(x, share, yerr=[share - interval[:, 0], interval[:, 1] - share],
                        fmt="o-", lw=1.0, ms=4, capsize=2, label=category)
        ax.set_xticks(sorted({e["level"] for levels in table.values() for e in levels}))
        ax.set_title(f"{claim.law} vs {claim.other}: {claim.measure}", fontsize="medium")
        ax.set_xlabel("level (index on the category's ladder)", fontsize="small")
        ax.set_ylim(-0.08, 1.08)
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_ylabel("share of seeds on which it holds", fontsize="small")
    axes[0, -1].legend(loc="best", fontsize="x-small")
    fig.tight_layout()
    return save_figure(fig, Path(folder) / "claims.png")
