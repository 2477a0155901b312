"""The robustness benchmark's section, rendered from a ``bench-ROBOT`` study's rows.

:func:`bench_markdown` writes the leaderboard (laws x categories: the score and its 95 %
bootstrap interval, :func:`smclab.experiments.bench.score`), per category the success share
against level, and the chattering against level of the noise-like categories, each table
beside its figure (:func:`bench_figures`: ``leaderboard.png``, ``success.png``,
``chattering.png`` and ``claims.png`` in the study's folder), and the robot's papers' claims
(:mod:`smclab.experiments.report_claims`). The ladder is the study folder's ``ladder.yaml``
(the one the bench ran), else the robot's shipped one.
"""

from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load_data

from smclab.experiments.bench import (
    ladder_from_text,
    load_ladder,
    row_success,
    score,
    split_id,
    window,
)
from smclab.experiments.bench_claims import load_claims
from smclab.experiments.report_claims import absent_claims_markdown, claims_figure, claims_markdown

#: The figures :func:`bench_figures` draws, in the order the section shows them.
FIGURES = ("leaderboard.png", "success.png", "chattering.png", "claims.png")

__all__ = ["FIGURES", "bench_figures", "bench_markdown", "chattering_table", "render_bench",
           "study_ladder"]


def study_ladder(folder, rows):
    """The ladder of the bench whose rows are ``rows``: ``folder/ladder.yaml``, else the
    shipped ladder of the rows' robot."""
    path = Path(folder) / "ladder.yaml"
    if path.exists():
        return ladder_from_text(path.read_text(), where=str(path))
    return load_ladder(_robot(rows))


def _robot(rows):
    return str(yaml_load_data(rows[0]["request"])["robot"])


def _laws(rows):
    return list(dict.fromkeys(split_id(row["id"])[0] for row in rows))


def chattering_table(rows, ladder):
    """``{category: {law: [mean over seeds per level, or None]}}`` of the chattering index
    (N m/s) over the criterion's window, for the ladder's chattering categories; runs that
    failed or diverged are left out."""
    cells = {}
    for row in rows:
        law, category, level = split_id(row["id"])
        if (category not in ladder.chattering_categories or row.get("measures") is None
                or row.get("diverged") or row.get("failure")):
            continue
        value = window(row, ladder.criterion.settling_time)["chattering"]
        cells.setdefault(category, {}).setdefault(law, {}).setdefault(level, []).append(value)
    out = {}
    for category, by_law in cells.items():
        count = len(ladder.categories[category]["levels"])
        out[category] = {law: [float(np.mean(levels[i])) if i in levels else None
                               for i in range(count)] for law, levels in by_law.items()}
    return out


def bench_figures(rows, folder):
    """Draw ``leaderboard.png`` (laws x categories, the scores with their intervals as a heat
    map), ``success.png`` (success share against level, a panel per category) and
    ``chattering.png`` (chattering index against level, a panel per chattering category)
    and ``claims.png`` (:func:`~smclab.experiments.report_claims.claims_figure`) into
    ``folder``; returns their paths."""
    from smclab.analysis.plots import save_figure, subplots

    rows = [row for row in rows if row is not None]
    if not rows:
        return []
    ladder = study_ladder(folder, rows)
    scores = score(rows, ladder)
    categories = [c for c in ladder.categories
                  if any(c in s["categories"] for s in scores.values())]
    paths = [_leaderboard(scores, categories, ladder, folder)]
    columns = min(3, len(categories))
    rows_count = -(-len(categories) // columns)
    fig, axes = subplots(rows_count, columns, figsize=(3.6 * columns + 1, 2.9 * rows_count),
                         squeeze=False)
    for ax in axes.ravel()[len(categories):]:
        ax.set_visible(False)
    for ax, category in zip(axes.ravel(), categories):
        values = ladder.categories[category]["values"]
        for k, (law, s) in enumerate(scores.items()):
            if category in s["categories"]:
                entry = s["categories"][category]
                # Laws that score alike are drawn a hair apart, so that none hides another.
                share = np.asarray(entry["success"]) + 0.012 * (k - (len(scores) - 1) / 2)
                ax.plot(entry["levels"], share, "o-", lw=1.0, ms=4, label=law)
        ax.axhline(ladder.pass_share, color="k", lw=0.6, ls=":")
        ax.set_xticks(range(len(values)), [f"{v:g}" for v in values], fontsize="x-small")
        ax.set_xlabel(ladder.categories[category]["axis"], fontsize="small")
        ax.set_title(category, fontsize="medium")
        ax.set_ylim(-0.08, 1.08)
        ax.grid(True, alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("share of seeds that succeed", fontsize="small")
    axes[0, 0].legend(loc="lower left", fontsize="x-small")
    fig.tight_layout()
    paths.append(save_figure(fig, Path(folder) / "success.png"))
    chattering = chattering_table(rows, ladder)
    if chattering:
        names = [c for c in ladder.chattering_categories if c in chattering]
        fig, axes = subplots(1, len(names), figsize=(3.4 * len(names) + 1, 3.2), squeeze=False)
        for ax, category in zip(axes[0], names):
            values = ladder.categories[category]["values"]
            for law, series in chattering[category].items():
                points = [(i, v) for i, v in enumerate(series) if v is not None and v > 0]
                if points:
                    ax.semilogy(*zip(*points), "o-", lw=1.0, label=law)
            ax.set_xticks(range(len(values)), [f"{v:g}" for v in values], fontsize="x-small")
            ax.set_xlabel(ladder.categories[category]["axis"], fontsize="small")
            ax.set_title(category, fontsize="medium")
            ax.grid(True, which="both", alpha=0.3)
        axes[0, 0].set_ylabel("chattering (N m/s)")
        axes[0, -1].legend(loc="upper left", fontsize="x-small")
        fig.tight_layout()
        paths.append(save_figure(fig, Path(folder) / "chattering.png"))
    claims = claims_figure(rows, ladder, load_claims(), folder)
    return paths if claims is None else [*paths, claims]


def _leaderboard(scores, categories, ladder, folder):
    """Draw ``leaderboard.png``: laws (rows, best overall first) x categories and the overall
    score (columns), coloured by score, each cell with its score and 95 % interval."""
    from smclab.analysis.plots import save_figure, subplots

    ranked = sorted(scores, key=lambda law: -scores[law]["overall"]["score"])
    columns = [*categories, "overall"]
    entries = [[scores[law]["overall"] if c == "overall" else scores[law]["categories"].get(c)
                for c in columns] for law in ranked]
    grid = np.array([[np.nan if e is None else e["score"] for e in row] for row in entries])
    fig, ax = subplots(figsize=(1.25 * len(columns) + 1.6, 0.55 * len(ranked) + 1.3))
    image = ax.imshow(grid, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
    for i, row in enumerate(entries):
        for j, entry in enumerate(row):
            if entry is not None:
                low, high = entry["interval"]
                ax.text(j, i, f"{entry['score']:.2f}\n[{low:.2f}, {high:.2f}]", ha="center",
                        va="center", fontsize="x-small")
    ax.set_xticks(range(len(columns)), columns, rotation=30, ha="right", fontsize="small")
    ax.set_yticks(range(len(ranked)), ranked, fontsize="small")
    ax.axvline(len(categories) - 0.5, color="k", lw=1.0)
    ax.set_title(f"{ladder.robot}: share of levels passed (95 % interval)", fontsize="medium")
    fig.colorbar(image, ax=ax, fraction=0.04, pad=0.02)
    fig.tight_layout()
    return save_figure(fig, Path(folder) / "leaderboard.png")


def _cell(entry):
    low, high = entry["interval"]
    return f"{entry['score']:.2f} [{low:.2f}, {high:.2f}]"


def bench_markdown(rows, ladder, prefix="", figures=(), heading="##"):
    """The benchmark's markdown from its rows; ``figures`` the names of the figures drawn
    (linked as ``prefix + name``)."""
    rows = [row for row in rows if row is not None]
    scores = score(rows, ladder)
    categories = [c for c in ladder.categories
                  if any(c in s["categories"] for s in scores.values())]
    seeds = sorted({row["seed"] for row in rows})
    duration = max((row["measures"] or {}).get("duration", 0.0) for row in rows)
    ranked = sorted(scores, key=lambda law: -scores[law]["overall"]["score"])
    lines = [
        f"{heading} {ladder.title or 'Robustness benchmark: ' + ladder.robot}", "",
        f"**Success.** {ladder.criterion.description} Horizon {duration:g} s; "
        f"{len(seeds)} held-out seed{'s' if len(seeds) > 1 else ''} per level "
        f"({', '.join(map(str, seeds))}). A law passes a level when at least "
        f"{ladder.pass_share:.0%} of the seeds succeed; a category's score is the share of "
        "its levels passed, the overall score their mean over categories. In brackets: 95 % "
        "bootstrap intervals over seeds (1000 resamples of the seeds with replacement, the "
        "same resample for every level of a law).", "",
        "| law | overall | " + " | ".join(categories) + " |",
        "|---|---|" + "---|" * len(categories),
    ]
    for law in ranked:
        s = scores[law]
        lines.append(f"| {law} | {_cell(s['overall'])} | " + " | ".join(
            _cell(s["categories"][c]) if c in s["categories"] else "-" for c in categories)
            + " |")
    if "leaderboard.png" in figures:
        lines += ["", f"![leaderboard: score per law and category]({prefix}leaderboard.png)"]
    best = [law for law in ranked
            if scores[law]["overall"]["score"] == scores[ranked[0]]["overall"]["score"]]
    lines += ["", f"Highest overall score: {', '.join(best)} "
              f"({scores[ranked[0]]['overall']['score']:.2f})."]
    if "success.png" in figures:
        lines += ["", f"![success against level]({prefix}success.png)"]
    for category in categories:
        spec = ladder.categories[category]
        values = spec["values"]
        shown = sorted({i for law in ranked if category in scores[law]["categories"]
                        for i in scores[law]["categories"][category]["levels"]})
        lines += ["", f"**{category}.** {spec['description']} Share of seeds that succeed per "
                  f"level ({spec['axis']}; a passed level in bold):", "",
                  "| law | " + " | ".join(f"{values[i]:g}" for i in shown) + " |",
                  "|---|" + "---|" * len(shown)]
        for law in ranked:
            entry = scores[law]["categories"].get(category)
            if entry is None:
                continue
            cells = {i: f"**{v:.1f}**" if p else f"{v:.1f}"
                     for i, v, p in zip(entry["levels"], entry["success"], entry["passed"])}
            lines.append(f"| {law} | " + " | ".join(cells.get(i, "-") for i in shown) + " |")
    chattering = chattering_table(rows, ladder)
    if chattering:
        lines += ["", "**Chattering against level.** The control's total variation per second "
                  "(N m/s) over the scored window, mean over the seeds that did not diverge:"]
        for category in (c for c in ladder.chattering_categories if c in chattering):
            values = ladder.categories[category]["values"]
            lines += ["", f"{category} ({ladder.categories[category]['axis']}):", "",
                      "| law | " + " | ".join(f"{v:g}" for v in values) + " |",
                      "|---|" + "---|" * len(values)]
            for law in (law for law in ranked if law in chattering[category]):
                lines.append(f"| {law} | " + " | ".join(
                    "-" if v is None else f"{v:.3g}" for v in chattering[category][law]) + " |")
        if "chattering.png" in figures:
            lines += ["", f"![chattering against level]({prefix}chattering.png)"]
    claims = claims_markdown(rows, ladder, load_claims(), prefix, figures)
    if claims:
        lines.append(claims)
    failed = [row for row in rows if not row_success(row, ladder.criterion)
              and (row.get("diverged") or row.get("failure"))]
    if failed:
        lines += ["", f"{len(failed)} of {len(rows)} runs diverged or could not be built "
                  "(counted as failures)."]
    return "\n".join(lines)


def render_bench(rows, links):
    """The benchmark section of ``smclab report`` from a ``bench-ROBOT`` study's rows."""
    rows = [row for row in rows if row is not None]
    name = f"bench-{_robot(rows)}"
    folder = links.root / name
    ladder = study_ladder(folder, rows)
    figures = [f for f in FIGURES if (folder / f).exists()]
    text = bench_markdown(rows, ladder, prefix=f"{name}/", figures=figures)
    # The first benchmark section names the commands of the claims without rows.
    if links.glob("bench-*/rows.json")[0].parent.name == name:
        text += absent_claims_markdown(links.root, load_claims())
    return text
