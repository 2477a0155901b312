"""The NAO's speed plans in the report: their rows from the NAO study and their figure.

The study's speed runs are ``pd-PLAN`` and ``pd-PLAN-carpets`` for each plan of
:data:`~smclab.planning.nao.speed.SPEED_PLANS` (``experiments/studies/nao.yaml``, default
options). :func:`speed_figure` draws, per plan, the achieved speed against the commanded one
and the ZMP's RMS error against the 20 mm target, one point per carpet seed.
"""

import numpy as np

from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.walk_quality import TARGETS
from smclab.planning.nao.speed import SPEED_PLANS, planned_speed
from smclab.planning.nao.walk import WalkParameters

__all__ = ["speed_figure", "study_speed_rows"]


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
            achieved = m["distance_right"] if command.sideways else m["distance_forward"]
            out.append(dict(m["quality"], scenario=plan, seed=seed,
                            commanded_speed=command.sideways or command.forward,
                            planned_speed=travel / stepping,
                            achieved_speed=achieved / stepping))
    return out


def speed_figure(rows, path):
    """Achieved vs commanded speed and ZMP RMS per plan, from speed-table ``rows``; the figure
    is saved at ``path`` (nothing is drawn without rows)."""
    if not rows:
        return None
    fig, (left, right) = subplots(1, 2, figsize=(10, 4))
    plans = list(dict.fromkeys(r["scenario"] for r in rows))
    for k, plan in enumerate(plans):
        group = [r for r in rows if r["scenario"] == plan]
        fell = np.array([bool(r["fell"]) for r in group])
        commanded = np.array([r["commanded_speed"] for r in group])
        achieved = np.array([r["achieved_speed"] for r in group])
        zmp = 1e3 * np.array([r["zmp_rms"] for r in group])
        colour = f"C{k}"
        labelled = False
        for keep, marker in ((~fell, "o"), (fell, "x")):
            if not np.any(keep):
                continue
            left.scatter(commanded[keep], achieved[keep], color=colour, marker=marker,
                         label=None if labelled else plan)
            labelled = True
            right.scatter(np.full(np.count_nonzero(keep), k), zmp[keep], color=colour,
                          marker=marker)
    top = max(max(r["commanded_speed"] for r in rows), max(r["achieved_speed"] for r in rows))
    left.plot([0, 1.1 * top], [0, 1.1 * top], "k--", lw=0.8, label="achieved = commanded")
    left.set(xlabel="commanded speed (m/s)", ylabel="achieved speed (m/s)",
             title="speed over the stepping time (x: fell)")
    left.legend(fontsize=7)
    right.axhline(1e3 * TARGETS["zmp_rms"][0], color="k", ls="--", lw=0.8, label="target")
    right.set_xticks(range(len(plans)), plans, rotation=20)
    right.set(ylabel="ZMP RMS from plan (mm)", yscale="log",
              title="ZMP error per plan, one point per carpet seed")
    right.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)
