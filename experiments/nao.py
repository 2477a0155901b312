"""The NAO paper (seed 001): the humanoid's metrics, figures and report section."""

import numpy as np

from smclab.analysis.plots import plot_run, save_figure, subplots
from smclab.diagrams import get_robot, run
from smclab.diagrams.io import atomic_folder
from smclab.diagrams.robots.nao import KICK
from smclab.experiments.nao_tde import comparison_section
from smclab.experiments.nao_walk import SEEDS, walk_quality_section
from smclab.experiments.setups import Setup, run_metrics
from smclab.planning.nao.walk import plan_walk, zmp_margins, zmp_planner_com
from smclab.systems.actuators import PdServoGains

__all__ = ["SETUP", "plan_checks", "reproduce_nao"]

NAO = get_robot("nao")
DEFAULT_DURATION, SCENARIOS = NAO.default_duration, NAO.scenarios
#: Metrics skip the first second (standing, the ZMP shifting onto the first stance foot).
TRANSIENT = 1.0


def _metrics(result):
    return run_metrics(result, TRANSIENT)


def _walk_figure(result, path):
    """Torso path, ZMP reference, multibody ZMP and contact CoP: top view and against time."""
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
    top.grid(True, alpha=0.3)
    for axis, ax in ((1, middle), (0, bottom)):
        ax.plot(result.time, reference[:, axis], "k--", lw=0.8, label="ZMP reference")
        ax.plot(result.time, result.zmp[:, axis], "C3-", lw=0.8, label="ZMP")
        ax.plot(result.time, result.cop[:, axis], "C2:", lw=0.8, label="CoP")
        ax.plot(result.time, base[:, axis], "C0-", lw=1.0, label="torso")
        ax.set_ylabel(f"{'xy'[axis]} (m)")
        ax.grid(True, alpha=0.3)
    bottom.set_xlabel("time (s)")
    middle.legend(fontsize="small", loc="upper right", ncol=4)
    scenario = result.metadata.get("scenario")
    status = f"fell at {result.fall_time:.2f} s" if result.fell else "no fall"
    top.set_title(f"nao/{result.metadata.get('controller')}/{scenario}: {status}")
    fig.tight_layout()
    return save_figure(fig, path)


def _plots(result, out_dir):
    return plot_run(result, out_dir) + [_walk_figure(result, out_dir / "walk.png")]


def plan_checks(scenario):
    """``(max |CoM_preview - CoM_ZmpPlanner|, min ZMP margin)`` of the default plan, in m."""
    plan = plan_walk(scenario)
    deviation = float(np.max(np.abs(zmp_planner_com(plan) - plan.com[:, :2])))
    return deviation, float(np.min(zmp_margins(plan)))


def reproduce_nao(out_dir, *, quick=False, progress=None):
    """Run the three scenarios with the stock PD servo, then the TDE comparison
    (:mod:`smclab.experiments.nao_tde`); return the report's Markdown sections."""
    out_dir.mkdir(parents=True, exist_ok=True)
    duration = 3.0 if quick else DEFAULT_DURATION
    rows, figures, pd_runs, results = [], [], {}, {}
    for scenario in SCENARIOS:
        result = run("nao", "pd", scenario=scenario, duration=duration, progress=progress)
        pd_runs[scenario] = {"pd": result}
        results[(scenario, 0)] = result
        with atomic_folder(out_dir / scenario) as folder:  # the run's files as one set
            result.save(folder / "run.npz")
            _plots(result, folder)
        m = _metrics(result)
        rms = np.array(list(m["rms"].values()))
        fell = f"yes, at {result.fall_time:.2f} s" if result.fell else "no"
        kick = result.metadata["kick"]
        impulse = f"{kick['impulse']:.3f}" if kick else "-"
        rows.append(f"| {scenario} | {m['distance_forward']:.3f} | {m['distance_right']:.3f} | "
                    f"{m['steps']} / {m['planned_steps']} | {fell} | {1e3 * rms.mean():.1f} | "
                    f"{1e3 * rms.max():.1f} ({max(m['rms'], key=m['rms'].get)}) | "
                    f"{m['coupler_max_error']:.1e} | {impulse} |")
        figures.append(f"{scenario}: ![walk]({out_dir.name}/{scenario}/walk.png) "
                       f"![tracking]({out_dir.name}/{scenario}/tracking.png) "
                       f"![error]({out_dir.name}/{scenario}/error.png)")
    checks = {s: plan_checks(s) for s in ("straight", "right")}
    gains = PdServoGains()
    return "\n".join([
        "## nao: NAO V5 walking with its stock PD servos (seed 001, first half)",
        "",
        "Our own walking engine replaces Aldebaran's: footsteps -> ZMP reference -> Kajita 2003 "
        "preview control on the cart-table model -> CoM; swing-foot arcs; analytic leg IK -> 11 "
        f"joint trajectories. Servo `tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`, Kp = {gains.kp:g}"
        f" N m/rad ({gains.kp_ankle_pitch:g} on the ankle pitches), Kd = {gains.kd:g} N m s/rad, "
        "at the 1 ms plant step; `q_cmd = q_d` every "
        f"10 ms. Carpet: tiles 0-3 mm (seed 0). Horizon {duration:g} s.",
        "",
        "| scenario | forward (m) | right (m) | steps done / planned | fell | mean RMS (mrad) | "
        "worst RMS (mrad) | max coupler error (rad) | kick impulse (N s) |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "Walking-engine checks: the preview controller's CoM agrees with Drake's "
        f"`ZmpPlanner` on the same ZMP reference to {1e3 * checks['straight'][0]:.2f} mm "
        f"(straight) and {1e3 * checks['right'][0]:.2f} mm (right); the planned ZMP stays "
        f"{1e3 * min(c[1] for c in checks.values()):.1f} mm or more inside the support polygon.",
        "",
        f"Kicks: a {KICK['ball_mass']} kg ball at {KICK['speed']} m/s, restitution "
        f"{KICK['restitution']} (J = m (1 + e) v), over {1e3 * KICK['duration']:g} ms on the "
        f"torso's back at t = {', '.join(f'{t:g}' for t in KICK['times'])} s.",
        "",
        *figures,
        "",
        *walk_quality_section("pd", (0,) if quick else SEEDS, duration, results, progress),
        "",
        comparison_section(out_dir / "tde", quick=quick, progress=progress,
                           link=f"{out_dir.name}/tde", given=pd_runs),
    ])


SETUP = Setup(name="nao", metrics=_metrics, plots=_plots,
              reproduce=reproduce_nao)
