"""The arm paper (seed 002): RISE vs twisting, its metrics, figures and report section."""

import numpy as np

from smclab.analysis.metrics import compute_metrics, mrse
from smclab.analysis.plots import overlay_errors, plot_run
from smclab.analysis.stability import rise_stability_summary
from smclab.diagrams import get_robot, run
from smclab.diagrams.io import atomic_folder
from smclab.experiments.setups import Setup
from smclab.experiments.tune import tuned_table_markdown
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers import TwistingGains
from smclab.systems.disturbances import arm_paper_disturbance

__all__ = ["PAPER_MRSE", "SETUP", "gravity_along_reference", "reproduce_arm"]

ARM = get_robot("arm")
PAPER_MRSE = ARM.data.tuning.paper_costs  # arm paper Tables 3 and 4
DEFAULT_DURATION, DEFAULT_PERIOD = ARM.default_duration, ARM.period

#: Metrics skip nothing by default; the report adds the MRSE after the first second.
TRANSIENT = 1.0


def _metrics(result):
    metrics = compute_metrics(result)
    if result.time[-1] > TRANSIENT:
        metrics["mrse_after_1s"] = mrse(result, TRANSIENT)
    return metrics


def _plots(result, out_dir):
    return plot_run(result, out_dir)


def _reference(t):
    """The paper's q_d, v_d, a_d at time ``t``."""
    phase = np.array([0.0, np.pi / 2, np.pi / 3])
    return np.sin(t + phase), np.cos(t + phase), -np.sin(t + phase)


def gravity_along_reference(times):
    """Gravity torques ``G(q_d(t))`` of ``arm3.urdf`` (N m), shape ``(len(times), 3)``."""
    plant = make_arm_plant(0.0)
    context = plant.CreateDefaultContext()
    gravity = np.empty((len(times), 3))
    for k, t in enumerate(times):
        plant.SetPositions(context, _reference(t)[0])
        gravity[k] = -plant.CalcGravityGeneralizedForces(context)
    return gravity


def required_torque_along_reference(times):
    """Torque that follows the reference exactly: ``M a_d + C v_d + G + tau_d`` (N m)."""
    from pydrake.multibody.tree import MultibodyForces

    plant = make_arm_plant(0.0)
    context = plant.CreateDefaultContext()
    forces = MultibodyForces(plant)
    disturbance = arm_paper_disturbance()
    torque = np.empty((len(times), 3))
    for k, t in enumerate(times):
        q, v, a = _reference(t)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        forces.SetZero()
        plant.CalcForceElementsContribution(context, forces)  # gravity
        torque[k] = plant.CalcInverseDynamics(context, a, forces) + disturbance.value(t)
    return torque


def twisting_analysis(result, gains=None):
    """Numbers behind the twisting loop's behaviour under gravity, as a dict of arrays."""
    gains = TwistingGains() if gains is None else gains
    low = float(np.min(np.asarray(gains.c1) - np.asarray(gains.c2)))
    gravity = np.abs(gravity_along_reference(result.time))
    required = np.abs(required_torque_along_reference(result.time))
    late = result.time >= TRANSIENT
    error = result.error
    seconds = np.floor(result.time).astype(int)
    return {
        "c1_minus_c2": low,
        "c1_plus_c2": float(np.max(np.asarray(gains.c1) + np.asarray(gains.c2))),
        "gravity_peak": gravity.max(axis=0),
        "gravity_above_low": (gravity > low).mean(axis=0),
        "required_peak": required.max(axis=0),
        "required_above_low": (required > low).mean(axis=0),
        "rms_after_1s": np.sqrt(np.mean(error[late] ** 2, axis=0)),
        "joint1_mean_per_second": np.array(
            [error[seconds == s, 0].mean() for s in range(int(result.time[-1]))]),
    }


def _fmt(values, spec=".3f"):
    return ", ".join(format(float(v), spec) for v in values)


def reproduce_arm(out_dir, *, quick=False, progress=None):
    """Run both controllers with the paper's gains; return the report's Markdown section."""
    out_dir.mkdir(parents=True, exist_ok=True)
    duration = 3.0 if quick else DEFAULT_DURATION
    windows = (0.0, TRANSIENT) if quick else (0.0, TRANSIENT, 5.0)
    results, rows = {}, []
    for controller in ("rise", "twisting"):
        result = run("arm", controller, duration=duration, progress=progress)
        results[controller] = result
        with atomic_folder(out_dir / controller) as folder:  # the run's files as one set
            result.save(folder / "run.npz")
            plot_run(result, folder)
        late = compute_metrics(result, TRANSIENT)
        rows.append(
            f"| {controller} | " + " | ".join(f"{mrse(result, t0):.6f}" for t0 in windows)
            + f" | {PAPER_MRSE[controller]:.6f} | "
            + " | ".join(f"{v:.2e}" for v in late["rms"].values())
            + f" | {compute_metrics(result)['chattering']:.1f} |")
    overlay_errors(results, out_dir / "error_norm.png", "arm: ||q_d - q||, paper gains")
    ratio = (compute_metrics(results["twisting"])["chattering"]
             / compute_metrics(results["rise"])["chattering"])
    tw = twisting_analysis(results["twisting"])
    rise_gains = results["rise"].metadata["gains"]
    lines = [
        "## arm: RISE vs twisting on the 3-DOF manipulator (seed 002)",
        "",
        f"Paper gains (Tables 3-4): twisting `c1 = 32, c2 = 18.2`; RISE `ks = "
        f"{rise_gains['ks']}, beta1 = {rise_gains['beta1']}, alpha2 = {rise_gains['alpha2']}` "
        f"and our `alpha1 = {rise_gains['alpha1']}` (the paper gives none; about two "
        f"thirds of the stability bound of the whole arm, see `RiseGains` and below). "
        f"Horizon {duration:g} s from `q(0) = v(0) = 0`, "
        f"the paper's `tau_d`; controller and sampling period {DEFAULT_PERIOD * 1e3:g} ms, "
        "the MRSE (eq. 12) is the mean over every 1 ms sample in the window; discrete plant "
        "step 1 ms.",
        "",
        "| controller | " + " | ".join(f"MRSE t >= {t0:g} s" for t0 in windows)
        + " | paper MRSE | RMS j1 (t >= 1 s) | RMS j2 | RMS j3 | chattering (N m/s) |",
        "|---|" + "---|" * (len(windows) + 5),
        *rows,
        "",
        f"Chattering index (total variation of the control per second), twisting / RISE: "
        f"**{ratio:.0f}x**: RISE's control is continuous, twisting's switches between "
        f"`+-(c1 + c2)` and `+-(c1 - c2)` at the 1 kHz sampling rate.",
        "",
        rise_stability_summary(),
        "",
        f"**Twisting vs gravity.** `c1 - c2 = {tw['c1_minus_c2']:.1f}` N m and "
        f"`c1 + c2 = {tw['c1_plus_c2']:.1f}` N m. Along the reference the gravity torques "
        f"peak at ({_fmt(tw['gravity_peak'], '.1f')}) N m on joints 1-3 and exceed `c1 - c2` "
        f"for ({_fmt(100 * tw['gravity_above_low'], '.0f')}) % of the horizon; the whole "
        "torque that following the reference needs (inverse dynamics `M a_d + C v_d + G + "
        f"tau_d`) peaks at ({_fmt(tw['required_peak'], '.1f')}) N m and exceeds `c1 - c2` for "
        f"({_fmt(100 * tw['required_above_low'], '.0f')}) %. The twisting control has only two "
        "magnitudes per joint: `c1 + c2` while `e` and `de/dt` have the same sign, `c1 - c2` "
        "while they differ. The error shrinks only in the second case, and there the joint "
        "gets `c1 - c2`: when it needs more than that, it decelerates relative to the "
        "reference, `de/dt` turns back, and the error cannot be worked off. Joint 1 needs "
        "more for most of the reference, so it falls behind while the arm first sags from "
        "rest and stays behind until the reference itself swings back towards it: its mean "
        "error over each second of the run is "
        f"({_fmt(tw['joint1_mean_per_second'], '+.3f')}) rad (RMS after 1 s "
        f"{tw['rms_after_1s'][0]:.3f} rad). Joints 2 and 3 need more than `c1 - c2` over "
        "less of the reference (joint 3 never), work their errors off in between, and track "
        f"(RMS after 1 s {_fmt(tw['rms_after_1s'][1:], '.4f')} rad). The "
        "paper's gains satisfy its condition `c1 > c2 > 0` but not the twisting algorithm's "
        "convergence condition (`c1 - c2` above the bound on the drift torque) on joint 1 of "
        "its own Table 1 arm.",
    ]
    if not quick:
        lines += ["", "**Plant step.** The same runs on a continuous plant (error-controlled "
                  "RK3 instead of the 1 ms discrete step), MRSE over the whole horizon:"]
        for controller, result in results.items():
            continuous = run("arm", controller, duration=duration, plant_time_step=0.0,
                             progress=progress)
            lines.append(f"{controller} {mrse(continuous):.6f} (discrete: "
                         f"{mrse(result):.6f}).")
    tuned = sorted(out_dir.parent.glob("tune-arm-*/result.json"))
    lines += ["", "**Tuned gains (Tables 3-4).** From every `smclab tune arm ... --out "
              "tune-arm-NAME` result beside this report (e.g. `--controller twisting|rise "
              "--optimizer pso`, Table 2 settings):", "", tuned_table_markdown(tuned)]
    figures = [f"![convergence {path.parent.name}]({path.parent.name}/convergence.png)"
               for path in tuned if (path.parent / "convergence.png").exists()]
    if figures:
        lines += ["", " ".join(figures)]
    lines += [
        "",
        "**Why our MRSE differs from the paper's.** The paper does not state its horizon, "
        "sampling, solver or `alpha1`. Starting from `q(0) = 0`, joint 2 starts 1 rad and "
        "joint 3 0.87 rad off the reference; under RISE the error then decays at the rate "
        "`alpha1` once `e2` is small, so the first seconds dominate a mean over the whole "
        "horizon; the steady-state window (t >= 5 s) comes closest to the paper's value. For "
        "twisting, the paper's gains cannot hold joint 1 against gravity in a model of its "
        "own Table 1 (above), so its 0.001629 does not reproduce with these gains. We report "
        "our numbers as measured and do not tune the metric.",
        "",
        f"![error norm]({out_dir.name}/error_norm.png)",
        "",
        f"RISE: ![tracking]({out_dir.name}/rise/tracking.png) "
        f"![control]({out_dir.name}/rise/control.png) ![error]({out_dir.name}/rise/error.png)",
        "",
        f"Twisting: ![tracking]({out_dir.name}/twisting/tracking.png) "
        f"![control]({out_dir.name}/twisting/control.png) "
        f"![error]({out_dir.name}/twisting/error.png)",
    ]
    return "\n".join(lines)


SETUP = Setup(name="arm", metrics=_metrics, plots=_plots,
              reproduce=reproduce_arm)
