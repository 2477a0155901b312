"""The exo paper (seed 000): the 7-link walker's metrics, figures and report section."""

import numpy as np

from smclab.analysis.plots import plot_run, save_figure, subplots
from smclab.diagrams import get_robot, run
from smclab.diagrams.io import atomic_folder
from smclab.experiments import exo_compare
from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_TUNED, load_tuned
from smclab.experiments.setups import Setup, run_metrics
from smclab.experiments.tuned_tables import exo_tuned_table_markdown

__all__ = ["SETUP", "plot_walk", "reproduce_exo", "walk_metrics"]

EXO = get_robot("exo")
DEFAULT_DURATION, DEFAULT_PERIOD, DEFAULT_PLANT_TIME_STEP = (
    EXO.default_duration, EXO.period, EXO.plant_time_step)


def walk_metrics(result):
    """``metrics.json`` of a walk: the common metrics plus the walk's measures."""
    return run_metrics(result)


def plot_walk(result, out_dir):
    """``zmp.png`` (ZMP, CoP and hip x against time) and the joint figures."""
    paths = plot_run(result, out_dir)
    fig, axes = subplots(2, 1, figsize=(8, 5.5), sharex=True)
    axes[0].plot(result.time, result.base_position[:, 0], "k-", lw=1.0, label="hip x")
    axes[0].plot(result.time, result.zmp[:, 0], "C0-", lw=1.0, label="ZMP (multibody)")
    axes[0].plot(result.time, result.cop[:, 0], "C1--", lw=1.0, label="CoP (contact)")
    axes[0].set_ylabel("x (m)")
    axes[0].legend(loc="upper left", fontsize="small")
    axes[0].set_title("exo: ZMP and CoP along the walk")
    gap = np.abs(result.zmp[:, 0] - result.cop[:, 0])
    axes[1].semilogy(result.time, np.maximum(gap, 1e-7), "C3-", lw=0.8)
    axes[1].set_ylabel("|ZMP - CoP| x (m)")
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    paths.append(save_figure(fig, out_dir / "zmp.png"))
    return paths


def reproduce_exo(out_dir, *, quick=False, progress=None):
    """Walk with the PD baseline (and, in full mode, under 10-30 % disturbances); return the
    report's Markdown section."""
    out_dir.mkdir(parents=True, exist_ok=True)
    duration = 4.0 if quick else DEFAULT_DURATION
    levels = (0.0,) if quick else (0.0, 10.0, 20.0, 30.0)
    rows, result = [], None
    for level in levels:
        walk = run("exo", "pd", duration=duration, disturbance=level, seed=0,
                   progress=progress)
        name = "pd" if level == 0 else f"pd_disturbance{level:g}"
        with atomic_folder(out_dir / name) as folder:  # the run's files as one set
            walk.save(folder / "run.npz")
            if level == 0:
                result = walk
                plot_walk(walk, folder)
        m = walk_metrics(walk)
        fell = f"fell at t = {walk.fall_time:.2f} s" if walk.fell else "no"
        rows.append(
            f"| {level:g} % | {duration:g} | {m['distance']:.3f} | {m['steps']} | {fell} | "
            f"{1e3 * m['zmp_cop_gap_mean']:.3f} | {1e3 * m['zmp_cop_gap_p95']:.3f} | "
            f"{m['flat_samples']} | {m['mrse']:.4f} | {m['chattering']:.0f} |")
    gait = result.metadata["gait"]
    return "\n".join([
        "## exo: the 7-link exoskeleton walker, nominal model + PD (seed 000)",
        "",
        f"`exo7.urdf` (Winter's segments for M = 70 kg, H = 1.75 m plus exoskeleton frame "
        f"masses), Huang-style gait: step length {gait['step_length']} m, step period "
        f"{gait['step_period']} s (DS {gait['double_support']} s), D1 = {gait['hip_start']} m, "
        f"D2 = {gait['hip_end']} m, clearance {gait['clearance']} m, {gait['steps']} steps "
        f"planned. Discrete plant (SAP, {DEFAULT_PLANT_TIME_STEP * 1e3:g} ms), controller "
        f"{DEFAULT_PERIOD * 1e3:g} ms: stance-constrained inverse dynamics feed-forward plus "
        "joint PD. Disturbances: seeded multi-sines, a percentage of each joint's peak nominal "
        "torque along the plan.",
        "",
        "| disturbance | horizon (s) | distance (m) | steps | fell | ZMP-CoP gap mean (mm) | "
        "gap 95th pct (mm) | flat-foot samples | MRSE (rad) | chattering (N m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "The ZMP is the multibody formula of DESIGN section 5 on the plant's state and "
        "generalized accelerations; the CoP comes from the plant's contact forces. The gap is "
        "the sagittal (x) distance over samples where a foot has heel and toe loaded (the "
        "planar model's lateral moments are taken by its planar joint, not the ground, so y is "
        "not comparable). Steps count touchdowns at least half a step ahead of the same foot's "
        "previous foothold.",
        "",
        f"![zmp]({out_dir.name}/pd/zmp.png) ![tracking]({out_dir.name}/pd/tracking.png) "
        f"![control]({out_dir.name}/pd/control.png)",
        "",
        *sliding_mode_section(out_dir, quick=quick, progress=progress),
    ])


def sliding_mode_section(out_dir, *, quick=False, progress=None):
    """The paper's SMC vs ASTSMC comparison (with the PD baseline), its figures and the
    tuning table, as Markdown lines."""
    duration = 2.0 if quick else DEFAULT_DURATION
    levels = (0.0, 30.0) if quick else (0.0, 10.0, 20.0, 30.0)
    folder = out_dir / "compare"
    laws = ("smc", "astsmc") if quick else exo_compare.LAWS
    rows, runs = exo_compare.compare(folder, duration=duration, levels=levels, laws=laws,
                                     progress=progress)
    top = max(levels)
    names = {"fig2": f"controls_d{top:g}.png", "fig3": f"zmp_d{top:g}.png", "fig4": "rms.png"}
    exo_compare.plot_controls(runs, top, folder / names["fig2"])
    exo_compare.plot_zmp(runs, top, folder / names["fig3"])
    exo_compare.plot_rms(rows, folder / names["fig4"])
    # The paper's gait, each law with the gains and trunk pitch Harmony Search gave it there
    # (the shipped tuned set): with the defaults SMC falls at every level on it.
    huang_rows, _ = exo_compare.compare(out_dir / "compare_huang", duration=duration,
                                        levels=levels, laws=laws, gait="huang",
                                        tuned=load_tuned(HUANG_TUNED), progress=progress)
    tuned = [*sorted(out_dir.parent.glob("tune-exo-*/result.json")), HUANG_TUNED, HUANG_ROBUST]
    link = f"{out_dir.name}/compare"
    return [*exo_compare.comparison_markdown(rows, folder, duration=duration),
            f"![Fig. 2 control signals]({link}/{names['fig2']}) "
            f"![Fig. 3 ZMP]({link}/{names['fig3']}) ![Fig. 4 RMS]({link}/{names['fig4']})",
            "", *exo_compare.comparison_markdown(huang_rows, out_dir / "compare_huang",
                                                 duration=duration, gait="huang"),
            "**Tuning (eq. 6, Harmony Search over the law's gains and the torso's offset, "
            "amplitude and phase; model 20 % heavier).** From every `smclab tune exo` result "
            f"in `{out_dir.parent.name}/tune-exo-*/` beside this report (the default budget, "
            "for each law: `smclab tune exo --controller smc|astsmc --optimizer hs --workers "
            "2`; its first batch holds the defaults, so the tuned cost is "
            "never above theirs), then the searches shipped with smclab on the Huang gait "
            f"(`experiments/{HUANG_TUNED.name}` at 0 % disturbance, the set the comparison "
            f"above walks, and `experiments/{HUANG_ROBUST.name}` scored at 30 %; each file "
            "names its command):", "", exo_tuned_table_markdown(tuned)]


SETUP = Setup(name="exo", metrics=walk_metrics,
              plots=plot_walk,
              reproduce=reproduce_exo)
