"""The ``exo`` entry of the setup registry: run, metrics, plots and the report section."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from smclab.analysis.metrics import compute_metrics  # noqa: E402
from smclab.analysis.plots import plot_run, save_figure  # noqa: E402
from smclab.diagrams.exo import (  # noqa: E402
    DEFAULT_DURATION,
    DEFAULT_PERIOD,
    DEFAULT_PLANT_TIME_STEP,
    EXO_CONTROLLERS,
    run_exo,
)
from smclab.diagrams.setups import Setup  # noqa: E402

__all__ = ["SETUP", "plot_walk", "reproduce_exo", "walk_metrics"]


def _run(controller, *, scenario=None, duration=DEFAULT_DURATION, gains=None, disturbance=None,
         seed=0, progress=None):
    return run_exo(controller, gains or None, duration=duration,
                   disturbance=0.0 if disturbance is None else disturbance, seed=seed,
                   progress=progress)


def walk_metrics(result):
    """``metrics.json`` of a walk: the common metrics plus the walk's measures."""
    metrics = compute_metrics(result)
    walk = result.metadata.get("walk", {})
    for key in ("distance", "steps", "zmp_cop_gap_mean", "zmp_cop_gap_p95", "zmp_cop_gap_max",
                "flat_samples"):
        if key in walk:
            metrics[key] = walk[key]
    return metrics


def plot_walk(result, out_dir):
    """``zmp.png`` (ZMP, CoP and hip x against time) and the joint figures."""
    paths = plot_run(result, out_dir)
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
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
        run = run_exo("pd", duration=duration, disturbance=level, seed=0, progress=progress)
        folder = out_dir / ("pd" if level == 0 else f"pd_disturbance{level:g}")
        folder.mkdir(parents=True, exist_ok=True)
        run.save(folder / "run.npz")
        if level == 0:
            result = run
            plot_walk(run, folder)
        m = walk_metrics(run)
        fell = f"fell at t = {run.fall_time:.2f} s" if run.fell else "no"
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
    ])


SETUP = Setup(
    name="exo",
    description="7-link exoskeleton walker, Huang gait, ZMP/CoP (seed 000)",
    controllers={name: gains for name, (_, gains) in EXO_CONTROLLERS.items()},
    scenarios=(),
    default_controller="pd",
    default_scenario=None,
    default_duration=DEFAULT_DURATION,
    run=_run,
    metrics=walk_metrics,
    plots=plot_walk,
    reproduce=reproduce_exo,
)
