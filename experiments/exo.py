"""The exo paper: the 7-link walker's metrics, figures and study measures.

The study is ``experiments/studies/exo.yaml``; its report section is rendered from the rows
by :func:`smclab.experiments.report_exo.render_exo`."""

import numpy as np

from smclab.analysis.plots import drawn_here, fixed_layout, plot_run, save_figure, subplots
from smclab.diagrams import get_robot
from smclab.experiments.setups import Setup, run_metrics

__all__ = ["FIGURES", "SETUP", "WALK_KEYS", "comparison_rows", "plot_walk", "row_level",
           "study_figures", "study_measures", "walk_metrics"]

EXO = get_robot("exo")
DEFAULT_DURATION, DEFAULT_PERIOD, DEFAULT_PLANT_TIME_STEP = (
    EXO.default_duration, EXO.period, EXO.plant_time_step)


def walk_metrics(result):
    """``metrics.json`` of a walk: the common metrics plus the walk's measures."""
    return run_metrics(result)


def plot_walk(result, out_dir):
    """``zmp.png`` (ZMP, CoP and hip x against time) and the joint figures. Inside
    :func:`~smclab.analysis.plots.figure_share`, a figure of another share is not built."""
    paths = plot_run(result, out_dir)
    paths.append(save_figure(_zmp_figure(result) if drawn_here() else None,
                             out_dir / "zmp.png"))
    return paths


def _zmp_figure(result):
    """The figure of ``zmp.png``: ZMP, CoP and hip x against time, and the ZMP-CoP gap."""
    from smclab.analysis.plot_ticks import light_ticks

    fig, axes = subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for data, style, label in ((result.base_position[:, 0], "k-", "hip x"),
                               (result.zmp[:, 0], "C0-", "ZMP (multibody)"),
                               (result.cop[:, 0], "C1--", "CoP (contact)")):
        axes[0].plot(result.time, data, style, lw=1.0, label=label)
    axes[0].set_ylabel("x (m)")
    axes[0].legend(loc="upper left", fontsize="small")
    axes[0].set_title("exo: ZMP and CoP along the walk")
    gap = np.abs(result.zmp[:, 0] - result.cop[:, 0])
    axes[1].plot(result.time, np.maximum(gap, 1e-7), "C3-", lw=0.8)
    axes[1].set_yscale("log")
    axes[1].set_ylabel("|ZMP - CoP| x (m)")
    axes[1].set_xlabel("time (s)")
    for k, ax in enumerate(axes):
        light_ticks(ax, labels=(k == 1, True))
    fixed_layout(fig, left=0.8)
    return fig


def study_measures(result):
    """The exo study's measures of one run (``experiments/studies/exo.yaml``).

    The walk's metrics (:func:`walk_metrics`: distance, steps, ZMP-CoP gap, flat-foot
    samples, MRSE, chattering) under ``walk``, and the comparison's: the RMS tracking error
    over the six joints (and per joint), the chattering index, the minimum margin of the
    measured ZMP to the measured support polygon (every 10 ms), the peak torque, eq. 6 over the
    requested horizon, the fall and the time walked; with the run's law, gait, periods and
    model error.
    """
    from pydrake.common.yaml import yaml_load_data

    from smclab.analysis.metrics import chattering_index
    from smclab.analysis.walk import zmp_margin
    from smclab.experiments import exo_compare
    from smclab.planning.exo.torso import TorsoTrajectory
    from smclab.tuning.costs import eq6_terms

    meta = result.metadata
    duration = float(yaml_load_data(meta["scenario_file"])["duration"])
    metrics = walk_metrics(result)
    margin = zmp_margin(result, every=10)
    finite = margin[np.isfinite(margin)]
    eq6 = eq6_terms(result, TorsoTrajectory(**meta["torso"]), duration)
    return {
        "law": meta["controller"], "plan": meta["scenario"], "gait": meta["gait"],
        "torso": meta["torso"], "period": meta["controller_period"],
        "plant_time_step": meta["plant_time_step"], "model_mass_error": meta["model_mass_error"],
        "duration": duration,
        "walk": {k: metrics[k] for k in WALK_KEYS},
        "rms": exo_compare.overall_rms(result),
        "rms_joints": dict(zip(result.joint_names,
                               np.sqrt(np.mean(result.error ** 2, axis=0)).tolist())),
        "chattering": chattering_index(result),
        "zmp_margin_min": float(finite.min()) if finite.size else float("nan"),
        "peak_torque": float(np.abs(result.control).max()),
        "eq6": eq6["cost"], "eq6_skipped": eq6["zmp_skipped"],
        "fell": bool(result.fell),
        "fall_time": float(result.fall_time) if result.fell else None,
        "walked": float(result.time[-1]),
    }


#: The walk metrics :func:`study_measures` keeps (the PD table's columns).
WALK_KEYS = ("distance", "steps", "zmp_cop_gap_mean", "zmp_cop_gap_p95", "flat_samples",
             "mrse", "chattering")


def row_level(row):
    """The disturbance level (%) a study row requested (0 without a disturbance)."""
    from pydrake.common.yaml import yaml_load_data

    disturbance = yaml_load_data(row["request"]).get("disturbance")
    if not isinstance(disturbance, dict) or disturbance.get("_tag") != "!Percent":
        return 0.0
    return float(disturbance["percent"])


def comparison_rows(rows, gait):
    """The rows of one gait's comparison (ids ``GAIT-LAW-dLEVEL``) in the shape of
    :func:`~smclab.experiments.exo_compare.compare`'s, in study order; a diverged run counts
    as a fall at the time it diverged, a run without measures is left out. ``tuned``: the run
    sets gains of its own (the tuned set's)."""
    from pydrake.common.yaml import yaml_load_data

    out = []
    for row in rows:
        if row is None or not row["id"].startswith(f"{gait}-") or row["measures"] is None:
            continue
        m, diverged = row["measures"], row.get("diverged")
        out.append({
            "id": row["id"], "law": m["law"],
            "tuned": bool(yaml_load_data(row["request"]).get("gains")),
            "level": row_level(row), "rms": m["rms"], "rms_joints": m["rms_joints"],
            "chattering": m["chattering"], "zmp_margin_min": m["zmp_margin_min"],
            "peak_torque": m["peak_torque"], "eq6": m["eq6"],
            "eq6_skipped": m.get("eq6_skipped"),
            "fell": bool(m["fell"]) or diverged is not None,
            "fall_time": m["fall_time"] if diverged is None else float(diverged["time"]),
            "diverged": diverged is not None, "walked": m["walked"],
            "duration": m["duration"], "model_mass_error": m["model_mass_error"],
            "folder": row["folder"]})
    return out


#: The study's cross-run figures: the paper's figure -> file name in the study's folder,
#: drawn from the flat gait's comparison at its highest level (``{level}``).
FIGURES = {"fig2": "controls_d{level:g}.png", "fig3": "zmp_d{level:g}.png", "fig4": "rms.png"}


def study_figures(rows, folder):
    """The paper's Figs. 2-4 from the flat gait's comparison: control signals and ZMP of
    SMC and ASTSMC at the highest level (from their saved runs), RMS error against the level
    (:data:`FIGURES` names the files)."""
    from smclab.diagrams.result import RunResult
    from smclab.experiments import exo_compare

    flat = comparison_rows(rows, "flat")
    if not flat:
        return
    top = max(r["level"] for r in flat)
    runs = {(r["law"], top): RunResult.load(folder.parent / r["folder"] / "run.npz")
            for r in flat if r["level"] == top and r["folder"]
            and r["law"] in ("smc", "astsmc")}
    if runs:
        exo_compare.plot_controls(runs, top, folder / FIGURES["fig2"].format(level=top))
        exo_compare.plot_zmp(runs, top, folder / FIGURES["fig3"].format(level=top))
    exo_compare.plot_rms(flat, folder / FIGURES["fig4"])


SETUP = Setup(name="exo", metrics=walk_metrics, plots=plot_walk)
