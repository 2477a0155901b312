"""The NAO paper: the humanoid's metrics, figures and study measures.

The study is ``experiments/studies/nao.yaml``; its report section is rendered from the rows
by :func:`smclab.experiments.report_nao.render_nao`."""

import functools

import numpy as np

from smclab.analysis.plots import (
    drawn_here,
    fixed_layout,
    plot_run,
    save_figure,
    side_by_side,
    subplots,
)
from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.robots.nao import KICK
from smclab.experiments.setups import Setup, run_metrics
from smclab.planning.nao.walk import plan_walk, zmp_margins, zmp_planner_com
from smclab.systems.actuators import PdServoGains
from smclab.systems.controllers import TdeSmcGains

__all__ = ["SETUP", "plan_checks", "study_figures", "study_measures"]

NAO = get_robot("nao")
#: Metrics skip the first second (standing, the ZMP shifting onto the first stance foot).
TRANSIENT = 1.0


def _metrics(result):
    return run_metrics(result, TRANSIENT)


def _walk_figure(result):
    """Torso path, ZMP reference, multibody ZMP and contact CoP: top view and against time."""
    from smclab.analysis.plot_ticks import light_ticks

    fig, (top, middle, bottom) = subplots(3, 1, figsize=(8, 8.5))
    base = result.base_position
    reference = result.zmp_desired
    top.plot(base[:, 0], base[:, 1], "C0-", lw=1.2, label="torso (simulated)")
    top.plot(reference[:, 0], reference[:, 1], "k--", lw=0.8, label="ZMP reference (plan)")
    top.plot(result.zmp[:, 0], result.zmp[:, 1], "C3.", ms=1.5, label="ZMP (multibody)")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(fontsize="small")
    for axis, ax in ((1, middle), (0, bottom)):
        for data, style, lw, label in ((reference, "k--", 0.8, "ZMP reference"),
                                       (result.zmp, "C3-", 0.8, "ZMP"),
                                       (result.cop, "C2:", 0.8, "CoP"),
                                       (base, "C0-", 1.0, "torso")):
            ax.plot(result.time, data[:, axis], style, lw=lw, label=label)
        ax.set_ylabel(f"{'xy'[axis]} (m)")
    bottom.set_xlabel("time (s)")
    middle.legend(fontsize="small", loc="upper right", ncol=4)
    for ax in (top, middle, bottom):
        light_ticks(ax)
    scenario = result.metadata.get("scenario")
    status = f"fell at {result.fall_time:.2f} s" if result.fell else "no fall"
    top.set_title(f"nao/{result.metadata.get('controller')}/{scenario}: {status}")
    fixed_layout(fig, left=0.8, hgap=0.6)
    return fig


def _plots(result, out_dir):
    paths = plot_run(result, out_dir)  # inside a figure share, another share's is not built
    return paths + [save_figure(_walk_figure(result) if drawn_here() else None,
                                out_dir / "walk.png")]


def plan_checks(scenario):
    """``(max |CoM_preview - CoM_ZmpPlanner|, min ZMP margin)`` of the default plan, in m."""
    plan = plan_walk(scenario)
    deviation = float(np.max(np.abs(zmp_planner_com(plan) - plan.com[:, :2])))
    return deviation, float(np.min(zmp_margins(plan)))


@functools.cache
def _effort_limits():
    """The NAO's servo torque limits (N m) in actuator order, the closed loop's joint order,
    from its URDF alone (no closed loop built)."""
    return NAO.effort_limits(NAO.kinematics_plant())


@functools.cache
def _model_facts(plan):
    """What the report states of the robot, the walking engine and the TDE law's view of the
    joints, with the plan ``plan``'s own checks (built, not simulated; once per process)."""
    from smclab.experiments.nao_tde_limits import abar_ratios, body_stiffness
    from smclab.planning.nao.walk import reference_offset

    loop = build_closed_loop(make_scenario("nao", "pd", duration=1.0))
    names = loop.joint_names
    gains, balance, paper = PdServoGains(), NAO.options.balance, TdeSmcGains()
    walk_plan = plan_walk(plan)
    deviation, margin = plan_checks(plan)
    return {
        "servo": {"kp": gains.kp, "kp_ankle_pitch": gains.kp_ankle_pitch, "kd": gains.kd,
                  "kp_joints": NAO.servo.kp_vector(names).tolist()},
        "balance": {k: getattr(balance, k) for k in ("k_ankle", "d_ankle", "d_com", "k_foot",
                                                     "k_level")},
        "kick": dict(KICK),
        "robot_period": NAO.period, "effort_limits": NAO.effort_limits(loop.plant).tolist(),
        "inertia": abar_ratios()[0].tolist(), "inertia_1ms": abar_ratios(1e-3)[0].tolist(),
        "paper_tde": {"abar": paper.abar, "k2": paper.k2, "beta": paper.beta},
        "body_stiffness": body_stiffness(),
        "plan": {"com_deviation": deviation, "zmp_margin_min": margin,
                 "reference_offset": reference_offset(walk_plan)},
    }


def study_measures(result):
    """The NAO study's measures of one run (``experiments/studies/nao.yaml``).

    Tracking (RMS per joint after :data:`TRANSIENT`, up to the fall), distances, steps, the
    kick's impulse and recovery, torque saturation and steps per tick, joint speeds, the walk
    quality (:func:`~smclab.analysis.walk_quality.walk_quality` and the torques' use), the
    stillness of its double-support windows
    (:func:`~smclab.analysis.standing.standing_measures`); a PD
    run adds the model's facts of its plan (:func:`_model_facts`).
    """
    from smclab.analysis.standing import standing_measures
    from smclab.analysis.walk_quality import walk_quality
    from smclab.experiments.nao_speeds import turned_angle
    from smclab.experiments.nao_tde import kick_recovery
    from smclab.experiments.nao_tde_limits import torque_steps
    from smclab.experiments.nao_walk import T_START, torque_use

    meta = result.metadata
    metrics = run_metrics(result, TRANSIENT)
    base = result.base_position
    late = result.time > TRANSIENT
    walked = np.count_nonzero(late) > 1  # a run that falls within the transient has none
    median, p95 = torque_steps(result) if walked else (None, None)
    limits = _effort_limits()
    quality = walk_quality(result, T_START)
    ratio, joint, saturated = torque_use(result)
    quality.update(torque_rms_ratio=ratio, torque_rms_joint=joint, saturated_share=saturated)
    kick = meta.get("kick")
    out = {
        "law": meta["controller"], "plan": meta["scenario"], "seed": int(meta["seed"]),
        "period": meta["controller_period"], "gains": meta["gains"],
        "horizon": float(result.time[-1]), "joint_names": list(result.joint_names),
        "fell": bool(result.fell), "fall_time": float(result.fall_time),
        "rms": metrics["rms"], "distance_forward": metrics["distance_forward"],
        "distance_right": metrics["distance_right"], "steps": metrics["steps"],
        "planned_steps": metrics["planned_steps"],
        "coupler_max_error": metrics["coupler_max_error"],
        "kick_impulse": kick["impulse"] if kick else None,
        "base_forward": float(base[-1, 0] - base[0, 0]),
        "base_left": float(base[-1, 1] - base[0, 1]),
        "saturated": (float(np.mean(np.abs(result.control[late]) >= 0.99 * limits))
                      if walked else None),
        "kick_recovery": kick_recovery(result),
        "torque_steps_median": median, "torque_steps_p95": p95,
        "speed_p95": np.percentile(np.abs(result.v[late]), 95, axis=0) if walked else None,
        "carpet": meta.get("carpet"), "quality": quality, "turned": turned_angle(result),
        "standing": standing_measures(result),
    }
    if meta["controller"] == "pd":
        out["model"] = _model_facts(meta["scenario"])
    return _plain(out)


def _plain(data):
    """``data`` with NumPy scalars and arrays as Python numbers and lists (for JSON)."""
    if isinstance(data, dict):
        return {k: _plain(v) for k, v in data.items()}
    if isinstance(data, (list, tuple, np.ndarray)):
        return [_plain(v) for v in data]
    if isinstance(data, np.generic):
        return data.item()
    return data


def study_figures(rows, folder):
    """The study's cross-run figures: the speed plans' (``speeds.png``) and, from the saved
    runs of carpet seed 0, per plan, the variants' tracking and tracking error side by side
    (``tde/PLAN_tracking.png``, ``tde/PLAN_error.png``), the 1 ms variants' error
    (``tde/PLAN_1ms_error.png``), and the walk-quality and standing figures
    (:func:`~smclab.experiments.report_nao_figures.quality_figures`)."""
    from smclab.diagrams.result import RunResult
    from smclab.experiments.nao_speeds import speed_figure, study_speed_rows
    from smclab.experiments.nao_tde import FIGURE_JOINTS, LABELS
    from smclab.experiments.report_nao_figures import quality_figures
    from smclab.experiments.report_nao_rows import PLANS

    speed_figure(study_speed_rows(rows), folder / "speeds.png")
    quality_figures(rows, folder)
    saved = {r["id"]: r for r in rows if r and r["folder"] and r["seed"] is None}
    out = folder / "tde"
    out.mkdir(parents=True, exist_ok=True)
    for plan in PLANS:  # the plans whose figures the report links (not the stands)
        for suffix, kinds, what in (("", ("tracking", "error"), ""),
                                    ("-1ms", ("error",), ", 1 ms period")):
            runs = {LABELS[v]: RunResult.load(folder.parent / saved[f"{v}-{plan}{suffix}"]
                                              ["folder"] / "run.npz")
                    for v in LABELS if f"{v}-{plan}{suffix}" in saved}
            if f"pd-{plan}{suffix}" not in saved:
                continue
            for kind in kinds:
                name = f"{plan}{suffix.replace('-', '_')}_{kind}.png"
                save_figure(side_by_side(runs, FIGURE_JOINTS, kind,
                                         f"nao/{plan}: joint {kind}{what}"), out / name)


SETUP = Setup(name="nao", metrics=_metrics, plots=_plots)
