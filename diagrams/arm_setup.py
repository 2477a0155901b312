"""The ``arm`` entry of the setup registry: run, metrics, plots and the report section."""

import numpy as np

from smclab.diagrams.arm import (
    ARM_CONTROLLERS,
    DEFAULT_DURATION,
    DEFAULT_PERIOD,
    PAPER_MRSE,
    make_arm_plant,
    run_arm,
)
from smclab.diagrams.metrics import compute_metrics, mrse
from smclab.diagrams.plots import overlay_errors, plot_run
from smclab.diagrams.setups import Setup
from smclab.systems.controllers import TwistingGains

__all__ = ["SETUP", "gravity_along_reference", "reproduce_arm"]

#: Metrics skip nothing by default; the report adds the MRSE after the first second.
TRANSIENT = 1.0


def _run(controller, *, scenario=None, duration=DEFAULT_DURATION, gains=None, disturbance=None,
         seed=0, progress=None):
    scale = 1.0 if disturbance is None else disturbance / 100.0
    return run_arm(controller, gains or None, duration=duration, disturbance=scale,
                   progress=progress)


def _metrics(result):
    metrics = compute_metrics(result)
    if result.time[-1] > TRANSIENT:
        metrics["mrse_after_1s"] = mrse(result, TRANSIENT)
    return metrics


def _plots(result, out_dir):
    return plot_run(result, out_dir)


def gravity_along_reference(times):
    """Joint-1 gravity torque ``G1(q_d(t))`` of ``arm3.urdf`` (N m) at ``times``."""
    plant = make_arm_plant(0.0)
    context = plant.CreateDefaultContext()
    g1 = np.empty(len(times))
    for k, t in enumerate(times):
        plant.SetPositions(context, [np.sin(t), np.cos(t), np.sin(t + np.pi / 3)])
        g1[k] = -plant.CalcGravityGeneralizedForces(context)[0]
    return g1


def twisting_analysis(result, gains=None):
    """Numbers behind the twisting loop's joint-1 behaviour, as a dict."""
    gains = TwistingGains() if gains is None else gains
    low, high = float(gains.c1 - gains.c2), float(gains.c1 + gains.c2)
    g1 = gravity_along_reference(result.time)
    u1 = result.control[:, 0]
    e1 = result.error[:, 0]
    return {
        "c1_minus_c2": low,
        "c1_plus_c2": high,
        "gravity_peak": float(np.max(np.abs(g1))),
        "fraction_gravity_above_low": float(np.mean(np.abs(g1) > low)),
        "fraction_low_branch": float(np.mean(np.isclose(np.abs(u1), low))),
        "joint1_rms": float(np.sqrt(np.mean(e1**2))),
        "joint1_max": float(np.max(np.abs(e1))),
        "joint1_mean_error_when_gravity_high": float(np.mean(e1[np.abs(g1) > low])),
    }


def reproduce_arm(out_dir, *, quick=False, progress=None):
    """Run both controllers with the paper's gains; return the report's Markdown section."""
    out_dir.mkdir(parents=True, exist_ok=True)
    duration = 3.0 if quick else DEFAULT_DURATION
    results, rows = {}, []
    for controller in ("rise", "twisting"):
        result = run_arm(controller, duration=duration, progress=progress)
        results[controller] = result
        folder = out_dir / controller
        folder.mkdir(parents=True, exist_ok=True)
        result.save(folder / "run.npz")
        plot_run(result, folder)
        m = _metrics(result)
        rows.append(
            f"| {controller} | {m['mrse']:.6f} | {m['mrse_after_1s']:.6f} | "
            f"{PAPER_MRSE[controller]:.6f} | "
            + " | ".join(f"{v:.2e}" for v in compute_metrics(result, TRANSIENT)["rms"].values())
            + f" | {m['chattering']:.1f} |")
    overlay_errors({k: r for k, r in results.items()}, out_dir / "error_norm.png",
                   "arm: ||q_d - q||, paper gains")
    ratio = (compute_metrics(results["twisting"])["chattering"]
             / compute_metrics(results["rise"])["chattering"])
    tw = twisting_analysis(results["twisting"])
    rise_gains = results["rise"].metadata["gains"]
    return "\n".join([
        "## arm: RISE vs twisting on the 3-DOF manipulator (seed 002)",
        "",
        f"Paper gains (Tables 3-4): twisting `c1 = 32, c2 = 18.2`; RISE `ks = "
        f"{rise_gains['ks']}, beta1 = {rise_gains['beta1']}, alpha2 = {rise_gains['alpha2']}` "
        f"and our `alpha1 = {rise_gains['alpha1']}` (the paper gives none; see `RiseGains`). "
        f"Horizon {duration:g} s from `q(0) = v(0) = 0`, paper disturbance `tau_d`, controller "
        f"and sampling period {DEFAULT_PERIOD * 1e3:g} ms (MRSE over every sample, eq. 12), "
        "plant step 1 ms.",
        "",
        "| controller | MRSE (all) | MRSE (t >= 1 s) | paper MRSE | RMS j1 (t >= 1 s) | "
        "RMS j2 | RMS j3 | chattering (N m/s) |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        f"Chattering index twisting / RISE: **{ratio:.0f}x**.",
        "",
        "**Twisting vs gravity.** `c1 - c2 = "
        f"{tw['c1_minus_c2']:.1f}` N m, while the gravity torque on joint 1 along the reference "
        f"peaks at {tw['gravity_peak']:.1f} N m and exceeds `c1 - c2` for "
        f"{100 * tw['fraction_gravity_above_low']:.0f} % of the horizon. The twisting control "
        "only takes two magnitudes, `c1 + c2` when `e` and `de/dt` agree in sign and `c1 - c2` "
        "when they disagree; whenever gravity exceeds the smaller one, the joint cannot be "
        "held on the surface: it sags until `e` and `de/dt` agree, is pushed back with "
        "`c1 + c2`, and repeats. Joint 1 therefore lags the reference with a sustained error "
        f"(RMS {tw['joint1_rms']:.3f} rad, max {tw['joint1_max']:.3f} rad; mean error "
        f"{tw['joint1_mean_error_when_gravity_high']:+.3f} rad while gravity is above `c1 - c2`"
        f"), and {100 * tw['fraction_low_branch']:.0f} % of its control samples sit on the "
        "weak branch. Joints 2 and 3, whose gravity torques stay below `c1 - c2`, track to "
        "a few milliradians.",
        "",
        "**Why our MRSE differs from the paper's.** The paper does not state its horizon, "
        "sampling, solver or `alpha1`; its MRSE values are far below what a start from "
        "`q(0) = 0` allows here, where joint 2 starts 1 rad and joint 3 0.87 rad off the "
        "reference: under RISE the error then decays at the rate `alpha1` set by `e2`, so the "
        "first seconds dominate the mean. For twisting, the paper's gains cannot hold joint 1 "
        "against gravity in our model of its own Table 1 (above), so its 0.001629 does not "
        "reproduce. We report our numbers as measured and do not tune the metric.",
        "",
        f"![error norm]({out_dir.name}/error_norm.png)",
        "",
        f"RISE: ![tracking]({out_dir.name}/rise/tracking.png) "
        f"![control]({out_dir.name}/rise/control.png) ![error]({out_dir.name}/rise/error.png)",
        "",
        f"Twisting: ![tracking]({out_dir.name}/twisting/tracking.png) "
        f"![control]({out_dir.name}/twisting/control.png) "
        f"![error]({out_dir.name}/twisting/error.png)",
    ])


SETUP = Setup(
    name="arm",
    description="3-DOF planar arm, RISE vs twisting (seed 002)",
    controllers={name: gains for name, (_, gains) in ARM_CONTROLLERS.items()},
    scenarios=(),
    default_controller="rise",
    default_scenario=None,
    default_duration=DEFAULT_DURATION,
    run=_run,
    metrics=_metrics,
    plots=_plots,
    reproduce=reproduce_arm,
)
