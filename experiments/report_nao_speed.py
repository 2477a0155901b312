"""The NAO's walking-speed table in the report: the speed plans' runs against the targets.

:func:`speed_table` prints speed rows (:func:`smclab.experiments.nao_walk.speed_measures`
beside the walk quality); :func:`speed_section` is the stock PD's subsection, with the figure
of :func:`smclab.experiments.nao_speeds.speed_figure` where it was drawn.
"""

import numpy as np

from smclab.analysis.walk_quality import meets_targets
from smclab.experiments.report_nao_rows import FULL, cell

__all__ = ["SPEED_COLUMNS", "speed_section", "speed_table"]

#: Speed table columns beside the speeds: (measure, header, scale, format).
SPEED_COLUMNS = (
    ("zmp_rms", "ZMP RMS (mm)", 1e3, "{:.1f}"),
    ("cop_inside_share", "CoP >= 1 cm inside (% SS)", 100.0, "{:.1f}"),
    ("torso_roll_max", "torso roll (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_pitch_max", "torso pitch (deg)", np.degrees(1.0), "{:.2f}"),
    ("clearance_min", "min clearance (mm)", 1e3, "{:.1f}"),
)


def speed_table(rows):
    """Markdown lines: one row per speed run, with the targets it meets.

    ``rows``: walk-quality measures with ``scenario``, ``seed``, ``commanded_speed``,
    ``planned_speed``, ``achieved_speed`` (m/s, or deg/s for a turning plan, as the row's unit
    column says; :func:`smclab.experiments.nao_walk.speed_measures`), ``torque_rms_ratio``,
    ``torque_rms_joint`` and ``saturated_share``."""
    from smclab.planning.nao.speed import SPEED_PLANS

    header = ["plan", "seed", "fell", "commanded", "planned", "achieved", "unit",
              *(c[1] for c in SPEED_COLUMNS), "targets met", "worst RMS torque / nominal",
              "at an effort limit (% of samples)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        met = meets_targets(r)
        fell = f"at {r['fall_time']:.2f} s" if r["fell"] else "no"
        cells = [cell(r.get(c[0]), c[2], c[3]) for c in SPEED_COLUMNS]
        unit = "deg/s" if SPEED_PLANS[r["scenario"]].turn else "m/s"
        lines.append(f"| {r['scenario']} | {r['seed']} | {fell} | {r['commanded_speed']:.3f} | "
                     f"{r['planned_speed']:.3f} | {r['achieved_speed']:.3f} | {unit} | "
                     + " | ".join(cells) + f" | {sum(met.values())} of {len(met)} | "
                     f"{r['torque_rms_ratio']:.2f} ({r['torque_rms_joint']}) | "
                     f"{100 * r['saturated_share']:.1f} |")
    return lines


def speed_section(rows, links):
    """The stock PD's walking-speed subsection from the NAO study's ``rows``."""
    from smclab.experiments.nao_speeds import study_speed_rows
    from smclab.planning.nao.footsteps import MAX_TURN
    from smclab.planning.nao.speed import CROUCH, FORWARD_REACH, MIN_PERIOD, SPEED_PLANS

    side = SPEED_PLANS["side_10"]
    speeds = study_speed_rows(rows)
    title = "### Walking speed (pd)"
    if not speeds:
        return [title, "", "Not in these results: " + FULL.format(what="the speed plans")]
    falls = [r for r in speeds if r["fell"]]
    met = [r for r in speeds if all(meets_targets(r).values())]
    lines = [
        f"{title}", "",
        "Speed plans (`planning/nao/speed.py`): the step grows at the default 0.5 s period up "
        f"to the leg's reach ({FORWARD_REACH} m; {CROUCH[1]} m crouched at a {CROUCH[0]} m "
        "hip height, the 0.20 and 0.25 m/s plans), then the period shortens down to "
        f"{MIN_PERIOD} s; sideways, {side.sideways * 2 * MIN_PERIOD:.2f} m side steps at "
        f"{MIN_PERIOD} s with {100 * side.double_support:.0f} % double support. Speeds over "
        "the stepping time (first lift-off to last touchdown): planned from the feet (the "
        "first and last steps move their midpoint half a step, so below the commanded), "
        "achieved from the "
        "torso's travel. Turning in place (`turn_45`): pairs of steps, the feet's V opening "
        f"by up to {np.degrees(MAX_TURN):.0f} deg and closing, at the period that gives the "
        "rate; its speeds in deg/s, from the torso's yaw (its heading drift per metre, a "
        "target of the walks, cannot be met turning on the spot). Targets as in the "
        "walk-quality table.", "", *speed_table(speeds), "",
        f"{len(speeds) - len(falls)} of {len(speeds)} speed runs walk without falling; "
        f"{len(met)} meet every target."]
    if (links.root / "nao" / "speeds.png").exists():
        lines += ["", "![achieved vs commanded speed, ZMP RMS per plan](nao/speeds.png)"]
    return lines
