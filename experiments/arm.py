"""The arm paper: RISE vs twisting, its metrics, figures and study measures.

The study is ``experiments/studies/arm.yaml``; its report section is rendered from the rows
by :func:`smclab.experiments.report.render_arm`."""

import numpy as np

from smclab.analysis.metrics import compute_metrics, mrse
from smclab.analysis.plots import overlay_errors, plot_run
from smclab.diagrams import get_robot
from smclab.experiments.setups import Setup
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers import TwistingGains
from smclab.systems.disturbances import arm_paper_disturbance

__all__ = ["PAPER_MRSE", "SETUP", "gravity_along_reference", "required_torque_along_reference",
           "rise_stability", "study_figures", "study_measures", "twisting_analysis"]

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
    late = result.time >= min(TRANSIENT, float(result.time[-1]) / 2)  # short runs: 2nd half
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


def rise_stability(gains, period):
    """The numbers of the RISE stability paragraph (:mod:`smclab.analysis.stability`):
    ``alpha1`` bounds with joint 1 alone and the whole arm free, Routh's, and the spectral
    radius at ``gains``."""
    from smclab.analysis.stability import (
        STRETCHED_OUT,
        routh_bound,
        spectral_radius,
        stability_bound,
    )

    plant = make_arm_plant(period)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, STRETCHED_OUT)
    mass = plant.CalcMassMatrix(context)
    m11, m_max = float(mass[0, 0]), float(np.linalg.eigvalsh(mass)[-1])
    return {
        "period": period, "m11": m11, "m_max": m_max,
        "alone": float(stability_bound("alpha1", gains, period=period, free_joints=[0],
                                       bracket=(1.0, 35.0))),
        "coupled": float(stability_bound("alpha1", gains, period=period, bracket=(1.0, 35.0))),
        "routh_alone": float(routh_bound(gains, m11)),
        "routh_coupled": float(routh_bound(gains, m_max)),
        "radius": float(spectral_radius(gains, period=period)),
    }


def study_measures(result):
    """The arm study's measures of one run (``experiments/studies/arm.yaml``): MRSE windows,
    RMS after the transient, chattering; the twisting analysis for a twisting run and the
    RISE stability numbers for a RISE run, both from the run's own gains."""
    law, gains = result.metadata["controller"], result.metadata["gains"]
    end = float(result.time[-1])
    out = {
        "law": law, "gains": gains, "horizon": end, "period": result.metadata["controller_period"],
        "plant_time_step": result.metadata["plant_time_step"],
        "mrse": {f"{t0:g}": mrse(result, t0) for t0 in (0.0, TRANSIENT, 5.0) if t0 < end},
        "rms_after_1s": list(compute_metrics(result, min(TRANSIENT, end / 2))["rms"].values()),
        "chattering": compute_metrics(result)["chattering"],
    }
    if law == "twisting":
        out["twisting"] = {k: np.asarray(v).tolist() for k, v in twisting_analysis(
            result, TwistingGains(**gains)).items()}
    if law == "rise" and not result.metadata["plant_time_step"] == 0.0:
        from smclab.systems.controllers import RiseGains

        out["stability"] = rise_stability(RiseGains(**gains), result.metadata["controller_period"])
    return out


def study_figures(rows, folder):
    """The study's cross-run figure: ``error_norm.png``, RISE's and twisting's error norms
    overlaid (from their saved runs)."""
    from smclab.diagrams.result import RunResult

    runs = {r["id"]: RunResult.load(folder.parent / r["folder"] / "run.npz") for r in rows
            if r["id"] in ("rise", "twisting") and r["folder"]}
    if runs:
        overlay_errors(runs, folder / "error_norm.png", "arm: ||q_d - q||, paper gains")

SETUP = Setup(name="arm", metrics=_metrics, plots=_plots)
