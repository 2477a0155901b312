"""The NAO's walk quality in the report: the tables, the best TDE variant and the figures.

:func:`quality_table` prints walk-quality rows against
:data:`~smclab.analysis.walk_quality.TARGETS`; :func:`pd_walk_quality` is the stock PD's
subsection (over carpet seeds 0-4 where the full tier ran, else at carpet seed 0), with its
figures; :func:`best_tde` names the TDE variant the figures show beside the PD
(:func:`tde_walk_quality`);
:func:`figure_lines` links a run's figures
(:func:`~smclab.experiments.report_nao_figures.quality_figures` draws them).
"""

import numpy as np

from smclab.analysis.walk_quality import TARGETS, meets_targets
from smclab.experiments.report_nao_rows import FULL, PLANS, carpets, cell, median, seeds

__all__ = ["COLUMNS", "FIGURES", "best_tde", "figure_lines", "pd_walk_quality",
           "quality_table", "tde_walk_quality"]

#: Walk-quality table columns: (measure, header, scale, format).
COLUMNS = (
    ("zmp_rms", "ZMP RMS from plan (mm)", 1e3, "{:.1f}"),
    ("cop_inside_share", "CoP >= 1 cm inside sole (% of SS)", 100.0, "{:.1f}"),
    ("stance_tilt_p95", "stance tilt p95 (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_roll_max", "max abs torso roll (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_pitch_max", "max abs torso pitch (deg)", np.degrees(1.0), "{:.2f}"),
    ("heading_drift_per_metre", "heading drift (deg/m)", np.degrees(1.0), "{:.2f}"),
    ("clearance_min", "min mid-swing clearance (mm)", 1e3, "{:.1f}"),
    ("scuff_share", "scuffing (% of swing)", 100.0, "{:.1f}"),
    ("steps", "steps (touchdowns)", 1.0, "{:.0f}"),
)
#: The walk-quality figures of a run, ``nao/quality/ID_KIND.png``: kind -> what it shows.
FIGURES = {"zmp_support": "ZMP per step in its support polygon",
           "cop_soles": "CoP in the stance soles"}


def quality_table(rows):
    """Markdown lines: one row per run, a median row per plan, and the targets' count.

    ``rows``: walk-quality measures with ``scenario``, ``seed``, ``torque_rms_ratio`` and
    ``torque_rms_joint`` (:func:`smclab.experiments.nao_walk.quality_rows`)."""
    header = ["scenario", "seed", "fell"] + [c[1] for c in COLUMNS] + ["worst RMS torque / "
                                                                       "nominal"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    met = {name: 0 for name in ["no_fall", *TARGETS]}
    for scenario in dict.fromkeys(r["scenario"] for r in rows):
        group = [r for r in rows if r["scenario"] == scenario]
        for r in group:
            fell = f"at {r['fall_time']:.2f} s" if r["fell"] else "no"
            cells = [cell(r.get(c[0]), c[2], c[3]) for c in COLUMNS]
            lines.append(f"| {scenario} | {r['seed']} | {fell} | " + " | ".join(cells)
                         + f" | {r['torque_rms_ratio']:.2f} ({r['torque_rms_joint']}) |")
            for name, ok in meets_targets(r).items():
                met[name] += int(ok)
        medians = [cell(median(group, c[0]), c[2], c[3]) for c in COLUMNS]
        falls = sum(bool(r["fell"]) for r in group)
        seeds = f"{len(group)} seed" + "s" * (len(group) != 1)
        lines.append(f"| **{scenario}, median** | {seeds} | {falls} fell | "
                     + " | ".join(medians) + f" | {max(r['torque_rms_ratio'] for r in group):.2f}"
                     " (worst) |")
    count = len(rows)
    lines += ["", f"Runs meeting each target (of {count}): " + ", ".join(
        f"{name} {n}" for name, n in met.items()) + "."]
    falls = count - met["no_fall"]
    if falls:
        lines.append(f"{falls} of the {count} runs fell.")
    else:
        lines.append(f"No run fell in the {count} runs." if count != 1 else "The run did not fall.")
    return lines


def best_tde(runs, variants):
    """The id of the TDE variant (of ``variants``, ids) whose carpet-0 runs of the plans fall
    least, then have the smallest median ZMP RMS; ``None`` where none has a run."""
    scores = {}
    for v in variants:
        found = [runs.m(f"{v}-{p}") for p in PLANS if runs.m(f"{v}-{p}")]
        if found:
            zmp = median([m["quality"] for m in found], "zmp_rms")
            scores[v] = (sum(bool(m["fell"]) for m in found),
                         zmp if np.isfinite(zmp) else np.inf)
    return min(scores, key=scores.get) if scores else None


def figure_lines(run_id, links):
    """A line of image links to ``run_id``'s walk-quality figures beside the report, or none."""
    names = {kind: f"nao/quality/{run_id}_{kind}.png" for kind in FIGURES}
    found = [f"![{run_id}: {FIGURES[kind]}]({name})" for kind, name in names.items()
             if (links.root / name).exists()]
    return [f"{run_id}: " + " ".join(found), ""] if found else []


def _figures(runs, variant, links):
    return [line for p in PLANS if runs.m(f"{variant}-{p}")
            for line in figure_lines(f"{variant}-{p}", links)]


def pd_walk_quality(runs, links):
    """The stock PD's walk-quality subsection, with its figures."""
    rows = runs.walk("pd")
    figures = _figures(runs, "pd", links)
    if not carpets(rows):
        return ["### Walk quality (pd, carpet seed 0)", "", *quality_table(rows), "",
                "Not in these results: " + FULL.format(
                    what="the walk-quality table over carpet seeds 0-4"), "", *figures]
    model = runs.m("pd-straight")["model"]
    balance = model["balance"]
    offsets = {p: runs.m(f"pd-{p}")["model"]["plan"]["reference_offset"] for p in PLANS
               if runs.m(f"pd-{p}")}
    worst = max(rows, key=lambda r: r["torque_rms_ratio"])
    return [
        f"### Walk quality (pd, carpet seeds {seeds(rows)})",
        "",
        "Targets: no fall; ZMP within 20 mm RMS of the plan; CoP at least 1 cm inside "
        "the stance sole for 90 % of single support; stance-foot tilt under 2 deg (95th "
        "percentile); torso roll and pitch within 3 deg; heading drift under 3 deg/m; mid-swing "
        "clearance at least 10 mm; the ZMP reference on the sole's centre line. Measures: "
        "`smclab.analysis.walk_quality`, from 1 s on. The walking engine's feedback "
        f"(`planning/nao/balance.py`): ankles k = {balance['k_ankle']:g} rad/rad, d = "
        f"{balance['d_ankle']:g} rad/(rad/s) on the torso's attitude; torso shift d = "
        f"{balance['d_com']:g} s on the CoM velocity error; footholds k = "
        f"{balance['k_foot']:g} (the share of each foot's measured offset from its plan that "
        f"the next swing puts back); swing ankles turned back by {balance['k_level']:g} "
        "rad/rad of the torso's tilt (the swing foot lands level); every law runs behind it.",
        "",
        *quality_table(rows),
        "",
        "ZMP reference's largest distance from the stance sole's centre line (plan): "
        + ", ".join(f"{p} {cell(v, 1e3, '{:.2f}')} mm" for p, v in offsets.items()) + ".",
        "",
        f"ZMP error, medians over the runs: {1e3 * median(rows, 'zmp_rms_single'):.1f} mm RMS "
        f"in single support, {1e3 * median(rows, 'zmp_rms_double'):.1f} mm in double support. "
        "Torques: a joint may give its URDF effort limit (3.0-3.35 N m, Aldebaran's maximum "
        "torque, about twice the motors' nominal torque at the joint) for short peaks, and no "
        "more than its nominal torque as an RMS over the walk (the winding's thermal rating). "
        f"Worst RMS torque: {worst['torque_rms_ratio']:.2f} x nominal "
        f"({worst['torque_rms_joint']}, {worst['scenario']} seed {worst['seed']}); largest "
        f"share of samples at an effort limit: {100 * max(r['saturated_share'] for r in rows):.1f}"
        " %.",
        "",
        *figures,
    ]


def tde_walk_quality(runs, labels, links):
    """The best TDE variant's (:func:`best_tde`) carpet-0 walk quality and figures."""
    best = best_tde(runs, [v for v in labels if v != "pd"])
    if best is None:
        return []
    rows = [dict(runs.m(f"{best}-{p}")["quality"], scenario=p, seed=0) for p in PLANS
            if runs.m(f"{best}-{p}")]
    return [f"Walk quality of the best TDE variant at carpet seed 0, {labels[best]} (the "
            "variant whose runs fall least, then have the smallest median ZMP RMS), with "
            "the PD's figures' counterparts:", "", *quality_table(rows), "",
            *_figures(runs, best, links)]
