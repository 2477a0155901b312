"""The NAO's speed plans in the report: their rows from the NAO study and their figure.

The study's speed runs are ``pd-PLAN`` and ``pd-PLAN-carpets`` for each plan of
:data:`~smclab.planning.nao.speed.SPEED_PLANS` (``experiments/studies/nao.yaml``, default
options). :func:`speed_figure` draws, per plan, the achieved speed against the commanded one
(the turning plans' rate in deg/s on a panel of their own) and the ZMP's RMS error against the
20 mm target, one point per carpet seed. A turning plan's travel is the floating base's turn
(:func:`turned_angle`, deg), its speeds in deg/s.
"""

import numpy as np

from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.walk import result_robot
from smclab.analysis.walk_quality import TARGETS
from smclab.planning.nao.speed import SPEED_PLANS, planned_speed
from smclab.planning.nao.walk import WalkParameters

__all__ = ["speed_figure", "study_speed_rows", "turned_angle"]


def turned_angle(result):
    """The floating base's yaw change over the run (deg, counter-clockwise > 0), unwrapped from
    sample to sample (a turn beyond 180 deg counts in full)."""
    yaw = np.unwrap(result_robot(result)[0].base_yaw(result.plant_q))
    return float(np.degrees(yaw[-1] - yaw[0]))


def study_speed_rows(rows):
    """Speed-table rows (:func:`~smclab.experiments.report_nao.speed_table`) of the NAO
    study's stock-PD speed runs, by plan and seed."""
    out = []
    for plan, command in SPEED_PLANS.items():
        ids = (f"pd-{plan}", f"pd-{plan}-carpets")
        found = sorted(((r["seed"] or 0), r) for r in rows
                       if r is not None and r.get("measures") and r["id"] in ids)
        stepping, travel = planned_speed(command, WalkParameters())
        for seed, row in found:
            m = row["measures"]
            if command.turn:
                achieved = m["turned"]
            else:
                achieved = m["distance_right"] if command.sideways else m["distance_forward"]
            out.append(dict(m["quality"], scenario=plan, seed=seed,
                            commanded_speed=command.turn or command.sideways or command.forward,
                            planned_speed=travel / stepping,
                            achieved_speed=achieved / stepping))
    return out


def speed_figure(rows, path):
    """Achieved vs commanded speed and ZMP RMS per plan, from speed-table ``rows``; the figure
    is saved at ``path`` (nothing is drawn without rows)."""
    if not rows:
        return None
    plans = list(dict.fromkeys(r["scenario"] for r in rows))
    turning = [p for p in plans if SPEED_PLANS[p].turn]
    fig, axes = subplots(1, 3 if turning else 2, figsize=(15 if turning else 10, 4))
    left, right = axes[0], axes[-1]
    for k, plan in enumerate(plans):
        group = [r for r in rows if r["scenario"] == plan]
        panel = axes[1] if plan in turning else left
        fell = np.array([bool(r["fell"]) for r in group])
        commanded = np.array([r["commanded_speed"] for r in group])
        achieved = np.array([r["achieved_speed"] for r in group])
        zmp = 1e3 * np.array([r["zmp_rms"] for r in group])
        colour = f"C{k}"
        labelled = False
        for keep, marker in ((~fell, "o"), (fell, "x")):
            if not np.any(keep):
                continue
            panel.scatter(commanded[keep], achieved[keep], color=colour, marker=marker,
                          label=None if labelled else plan)
            labelled = True
            right.scatter(np.full(np.count_nonzero(keep), k), zmp[keep], color=colour,
                          marker=marker)
    linear = [p for p in plans if p not in turning]
    for panel, group, what, unit in ((left, linear, "speed", "m/s"),
                                     (axes[1], turning, "turning rate", "deg/s")):
        if not group:
            continue
        speeds = [r[k] for r in rows if r["scenario"] in group
                  for k in ("commanded_speed", "achieved_speed")]
        span = [1.1 * min(0.0, *speeds), 1.1 * max(0.0, *speeds)]
        panel.plot(span, span, "k--", lw=0.8, label="achieved = commanded")
        panel.set(xlabel=f"commanded {what} ({unit})", ylabel=f"achieved {what} ({unit})",
                  title=f"{what} over the stepping time (x: fell)")
        panel.legend(fontsize=7)
    right.axhline(1e3 * TARGETS["zmp_rms"][0], color="k", ls="--", lw=0.8, label="target")
    right.set_xticks(range(len(plans)), plans, rotation=20)
    right.set(ylabel="ZMP RMS from plan (mm)", yscale="log",
              title="ZMP error per plan, one point per carpet seed")
    right.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)
