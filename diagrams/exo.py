"""The ``exo`` setup: the 7-link exoskeleton walker on flat ground (exo paper, seed 000).

``make_exo_diagram`` wires a discrete, SAP-solved ``MultibodyPlant`` of ``exo7.urdf`` on a
ground half-space, the Huang-style gait's joint references and stance schedule, a controller
(the nominal-model-plus-PD baseline: stance-constrained inverse dynamics of the controller's own
plant copy as feed-forward), the multibody ZMP and the contact CoP, and loggers at the controller
period. ``run_exo`` simulates it, stops early if the walker falls, and measures the walk
(distance, steps, the ZMP-CoP gap while a foot is flat).
"""

import dataclasses
import json
import logging

import numpy as np
from pydrake.geometry import HalfSpace, ProximityProperties
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    CoulombFriction,
    DiscreteContactApproximation,
    MultibodyPlant,
)
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, MatrixGain, TrajectorySource

from smclab.analysis.result import RunResult
from smclab.diagrams.simulation import simulate
from smclab.models import configure_parser, model_url
from smclab.planning.exo.gait import GaitParameters, plan_gait
from smclab.planning.exo.leg_ik import EXO7_LEG
from smclab.systems.controllers.pd import PdController, PdGains
from smclab.systems.disturbances import SineDisturbance
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.references import TrajectoryReference
from smclab.systems.zmp import CenterOfPressure, ZmpCalculator

__all__ = ["EXO_CONTROLLERS", "EXO_PD_GAINS", "ExoDiagram", "FEET", "SOLE_OFFSET",
           "make_exo_diagram", "make_exo_plant", "make_nominal_model", "measure_walk",
           "peak_nominal_torques", "run_exo", "walk_plan"]

EXO_CONTROLLERS = {"pd": (PdController, PdGains)}
# Joint order left hip, knee, ankle, right hip, knee, ankle. The ankle's gains are lower: a
# swinging foot has only ~0.034 kg m^2 about the ankle, and with a 1 ms zero-order hold a
# derivative gain near 2 I / period (68 N m s/rad) makes it ring at every touchdown.
EXO_PD_GAINS = PdGains(kp=np.array([900.0, 900.0, 700.0] * 2),
                       kd=np.array([60.0, 60.0, 35.0] * 2))
FEET = ("left_foot", "right_foot")
# Middle of the sole's contact points, in the foot frame (exo7.urdf: heel -0.040, toe 0.196,
# sole 0.06825 below the ankle).
SOLE_OFFSET = np.array([0.078, 0.0, -0.06825])
DEFAULT_PERIOD = 1e-3
DEFAULT_PLANT_TIME_STEP = 1e-3
DEFAULT_DURATION = 10.0
FALL_HEIGHT = 0.6     # m: hip below this = fallen (standing hip height 0.88 m)
FALL_PITCH = 0.8      # rad: trunk pitched beyond this = fallen
GROUND_FRICTION = 1.0


class _NoDeformableHalfSpaceWarning(logging.Filter):
    """Drops Drake's warning that half spaces get no deformable contact: there are none here."""

    def filter(self, record):
        return "half spaces are not currently supported for deformable" not in record.getMessage()


logging.getLogger("drake").addFilter(_NoDeformableHalfSpaceWarning())


def make_exo_plant(time_step=DEFAULT_PLANT_TIME_STEP, builder=None, ground=True):
    """``MultibodyPlant`` of ``exo7.urdf`` (planar base), on a ground half-space at z = 0.

    With ``builder`` the plant and a scene graph are added to it. A discrete plant uses Drake's
    SAP solver (lagged contact approximation). Returns the finalized plant.
    """
    if builder is None:
        plant = MultibodyPlant(time_step=time_step)
    else:
        plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=time_step)
    configure_parser(Parser(plant)).AddModels(url=model_url("exo7.urdf"))
    if ground:
        props = ProximityProperties()
        props.AddProperty("material", "coulomb_friction",
                          CoulombFriction(GROUND_FRICTION, GROUND_FRICTION))
        props.AddProperty("material", "point_contact_stiffness", 1.0e6)
        props.AddProperty("material", "hunt_crossley_dissipation", 2.0)
        plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(),
                                        "ground", props)
    if time_step > 0:
        plant.set_discrete_contact_approximation(DiscreteContactApproximation.kLagged)
    plant.Finalize()
    return plant


def make_nominal_model(plant=None):
    """The stance-constrained ``NominalModel`` of the walker (a continuous plant copy)."""
    plant = make_exo_plant(0.0, ground=False) if plant is None else plant
    return NominalModel(plant, contacts=[(foot, SOLE_OFFSET) for foot in FEET])


def walk_plan(duration=DEFAULT_DURATION, gait=None, torso=None):
    """A gait plan with as many steps as fit in ``duration`` (at least one)."""
    gait = GaitParameters() if gait is None else gait
    fixed = (gait.start_hold + gait.initial_shift - gait.double_support + gait.final_shift)
    steps = max(1, int((duration - fixed - 0.2) // gait.step_period))
    gait = gait.replace(steps=steps)
    return plan_gait(gait, torso, duration=max(duration, gait.walking_time + 0.1))


def peak_nominal_torques(plan, model=None, sample_period=0.02):
    """Per-joint peak ``|tau_hat|`` along the plan (the 100 % disturbance level)."""
    model = make_nominal_model() if model is None else model
    t = np.arange(0.0, plan.duration, sample_period)
    q, v, a = plan.plant_motion(t)
    stance = plan.stance(t)
    peaks = np.zeros(model.num_actuators)
    for k in range(t.size):
        tau = model(np.concatenate([q[k], v[k]]), a[k, 3:], stance[k])
        peaks = np.maximum(peaks, np.abs(tau))
    return peaks


def exo_disturbance(percent, peaks, seed, terms=3):
    """Seeded multi-sine ``tau_d``: ``percent`` of each joint's peak nominal torque at most.

    ``terms`` sines per joint with amplitudes summing to the level, frequencies in 0.5-3 Hz and
    random phases.
    """
    rng = np.random.default_rng(seed)
    n = len(peaks)
    weights = rng.uniform(0.5, 1.0, (terms, n))
    weights /= weights.sum(axis=0)
    amplitudes = weights * (percent / 100.0) * np.asarray(peaks)[np.newaxis, :]
    frequencies = 2 * np.pi * rng.uniform(0.5, 3.0, (terms, n))
    phases = rng.uniform(-np.pi, np.pi, (terms, n))
    return SineDisturbance(amplitudes, frequencies, phases)


@dataclasses.dataclass
class ExoDiagram:
    """A built exo diagram and handles to its parts."""

    diagram: object
    plant: object
    controller: object
    plan: object
    loggers: dict
    joint_names: tuple
    metadata: dict


def resolve_gains(controller, gains=None):
    """Gains object for ``controller`` from ``None``, a gains instance or ``{name: value}``."""
    if controller not in EXO_CONTROLLERS:
        raise ValueError(f"unknown exo controller {controller!r}; valid: "
                         f"{', '.join(EXO_CONTROLLERS)}")
    gains_class = EXO_CONTROLLERS[controller][1]
    return gains_class.coerce(gains, base=EXO_PD_GAINS if controller == "pd" else None)


def make_exo_diagram(controller="pd", gains=None, *, plan=None, duration=DEFAULT_DURATION,
                     period=DEFAULT_PERIOD, plant_time_step=DEFAULT_PLANT_TIME_STEP,
                     disturbance=0.0, seed=0):
    """Build plant + gait references + controller + ZMP/CoP + loggers for the walker.

    Parameters
    ----------
    controller : {"pd"}
    gains : PdGains or dict, optional
        Default ``EXO_PD_GAINS``; a dict overrides fields (a scalar applies to every joint).
    plan : GaitPlan, optional
        Default :func:`walk_plan` for ``duration``.
    period, plant_time_step : float
        Controller/logging period and plant step (s).
    disturbance : float
        Joint-torque disturbance level, percent of each joint's peak nominal torque.
    seed : int
        Seed of the disturbance's multi-sine.

    Returns
    -------
    ExoDiagram
    """
    gains = resolve_gains(controller, gains)
    plan = walk_plan(duration) if plan is None else plan
    builder = DiagramBuilder()
    plant = make_exo_plant(plant_time_step, builder)
    plant.set_name("plant")
    nq, nv = plant.num_positions(), plant.num_velocities()
    model = make_nominal_model()
    n = model.num_actuators
    B = plant.MakeActuationMatrix()
    joints = np.flatnonzero(B.any(axis=1))
    select = np.zeros((2 * n, nq + nv))
    select[np.arange(n), joints] = 1.0
    select[n + np.arange(n), nq + joints] = 1.0
    selector = builder.AddNamedSystem("joint_state", MatrixGain(select))
    law = builder.AddNamedSystem("controller", PdController(n, gains, period, model=model))
    reference = builder.AddNamedSystem("reference", TrajectoryReference(plan.trajectory))
    stance = builder.AddNamedSystem("stance", TrajectorySource(plan.stance_trajectory(period)))
    zmp = builder.AddNamedSystem("zmp", ZmpCalculator(plant, planar=True))
    cop = builder.AddNamedSystem("cop", CenterOfPressure(plant, feet=FEET))
    state = plant.get_state_output_port()
    builder.Connect(state, selector.get_input_port())
    builder.Connect(selector.get_output_port(), law.GetInputPort("state"))
    builder.Connect(state, law.GetInputPort("plant_state"))
    builder.Connect(stance.get_output_port(), law.GetInputPort("stance"))
    builder.Connect(reference.GetOutputPort("desired_state"), law.GetInputPort("desired_state"))
    builder.Connect(reference.GetOutputPort("desired_acceleration"),
                    law.GetInputPort("desired_acceleration"))
    builder.Connect(law.GetOutputPort("control"), plant.get_actuation_input_port())
    builder.Connect(plant.get_body_poses_output_port(), zmp.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    zmp.GetInputPort("body_spatial_velocities"))
    builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                    zmp.GetInputPort("body_spatial_accelerations"))
    builder.Connect(plant.get_contact_results_output_port(),
                    cop.GetInputPort("contact_results"))
    loggers = {
        "state": LogVectorOutput(state, builder, period),
        "desired_state": LogVectorOutput(reference.GetOutputPort("desired_state"), builder,
                                         period),
        "control": LogVectorOutput(law.GetOutputPort("control"), builder, period),
        "zmp": LogVectorOutput(zmp.GetOutputPort("zmp"), builder, period),
        "cop": LogVectorOutput(cop.GetOutputPort("cop"), builder, period),
        "contact_count": LogVectorOutput(cop.GetOutputPort("contact_count"), builder, period),
    }
    level = float(disturbance or 0.0)
    if level < 0 or not np.isfinite(level):
        raise ValueError(f"disturbance must be a percentage >= 0, got {disturbance!r}")
    if level > 0:
        source = builder.AddNamedSystem(
            "disturbance", exo_disturbance(level, peak_nominal_torques(plan, model), seed))
        to_plant = builder.AddNamedSystem("disturbance_to_plant", MatrixGain(B))
        builder.Connect(source.GetOutputPort("generalized_force"), to_plant.get_input_port())
        builder.Connect(to_plant.get_output_port(),
                        plant.get_applied_generalized_force_input_port())
        loggers["disturbance"] = LogVectorOutput(source.GetOutputPort("disturbance"), builder,
                                                 period)
    diagram = builder.Build()
    diagram.set_name(f"exo_{controller}")
    joint_names = tuple(plant.get_joint_actuator(a).joint().name()
                        for a in plant.GetJointActuatorIndices())
    metadata = {
        "setup": "exo", "controller": controller, "scenario": None, "gains": gains.as_dict(),
        "controller_period": period, "plant_time_step": plant_time_step,
        "disturbance_percent": level, "seed": int(seed),
        "gait": dataclasses.asdict(plan.parameters),
        "torso": {k: getattr(plan.torso, k) for k in ("offset", "amplitude", "phase", "period")},
    }
    return ExoDiagram(diagram, plant, law, plan, loggers, joint_names, metadata)


def fallen(plant, plant_context):
    """Whether the walker has fallen: hip below ``FALL_HEIGHT`` or trunk beyond ``FALL_PITCH``."""
    q = plant.GetPositions(plant_context)
    return bool(q[1] < FALL_HEIGHT or abs(q[2]) > FALL_PITCH)


def run_exo(controller="pd", gains=None, *, duration=DEFAULT_DURATION, plan=None,
            period=DEFAULT_PERIOD, plant_time_step=DEFAULT_PLANT_TIME_STEP, disturbance=0.0,
            seed=0, progress=None):
    """Simulate the walker for ``duration`` s from the plan's initial pose (at rest).

    Returns
    -------
    RunResult
        With ``zmp``, ``cop``, ``base_position`` and, in ``metadata["walk"]``, the measured walk
        (see :func:`measure_walk`). A fall ends the run early (``fell``, ``fall_time``).
    """
    setup = make_exo_diagram(controller, gains, plan=plan, duration=duration, period=period,
                             plant_time_step=plant_time_step, disturbance=disturbance,
                             seed=seed)
    context = setup.diagram.CreateDefaultContext()
    plant_context = setup.plant.GetMyContextFromRoot(context)
    q0 = setup.plan.initial_positions()
    q0[1] += settle_offset(setup.plant, q0)
    setup.plant.SetPositions(plant_context, q0)
    simulate(setup.diagram, context, duration, plant=setup.plant, plant_context=plant_context,
             progress=progress, description=f"exo/{controller}",
             chunks=max(1, int(duration / 0.05)), stop=lambda c: fallen(setup.plant, plant_context))
    return collect_result(setup, context)


def settle_offset(plant, q):
    """Vertical shift putting the lowest sole point of pose ``q`` on the ground (z = 0)."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    lowest = np.inf
    for foot in FEET:
        X = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot))
        for x in (-EXO7_LEG.heel, EXO7_LEG.toe):
            lowest = min(lowest, (X @ np.array([x, 0.0, -EXO7_LEG.ankle_height]))[2])
    return -lowest


def measure_walk(plant, time, state, contact_count, zmp, cop, plan):
    """The walk's numbers from the logs.

    Returns a dict: ``distance`` (hip x travelled, m), ``steps`` (touchdowns of a foot at least
    half a step ahead of its previous foothold), ``footholds`` (time, foot, x), and the
    sagittal ZMP-CoP gap over samples with a foot flat (heel and toe loaded):
    ``zmp_cop_gap_mean``, ``zmp_cop_gap_p95``, ``zmp_cop_gap_max`` (m), ``flat_samples``.
    """
    context = plant.CreateDefaultContext()
    nq = plant.num_positions()
    bodies = [plant.GetBodyByName(f) for f in FEET]

    def foot_x(k, f):
        plant.SetPositions(context, state[k, :nq])
        return plant.EvalBodyPoseInWorld(context, bodies[f]).translation()[0]

    last_x = [foot_x(0, f) for f in range(len(FEET))]
    steps, footholds = 0, []
    on = contact_count > 0
    for k, f in zip(*np.nonzero(on[1:] & ~on[:-1])):  # touchdowns, in time order
        x = foot_x(k + 1, f)
        if x > last_x[f] + 0.5 * plan.parameters.step_length:
            steps += 1
            footholds.append((float(time[k + 1]), FEET[f], float(x)))
        last_x[f] = max(x, last_x[f])
    flat = np.any(contact_count >= 2, axis=1) & np.all(np.isfinite(cop), axis=1)
    gap = np.abs(zmp[flat, 0] - cop[flat, 0])
    return {
        "distance": float(state[-1, 0] - state[0, 0]),
        "steps": steps,
        "footholds": footholds,
        "zmp_cop_gap_mean": float(np.mean(gap)) if gap.size else float("nan"),
        "zmp_cop_gap_p95": float(np.percentile(gap, 95)) if gap.size else float("nan"),
        "zmp_cop_gap_max": float(np.max(gap)) if gap.size else float("nan"),
        "flat_samples": int(gap.size),
    }


def collect_result(setup, context):
    """Assemble a :class:`RunResult` (and the walk's measures) after a run."""
    logs = {name: logger.FindLog(context) for name, logger in setup.loggers.items()}
    plant = setup.plant
    nq = plant.num_positions()
    B = plant.MakeActuationMatrix()
    joints = np.flatnonzero(B.any(axis=1))
    state = logs["state"].data().T
    time = logs["state"].sample_times()
    desired = logs["desired_state"].data().T
    n = len(setup.joint_names)
    control = logs["control"].data().T
    control = np.vstack([control[1:], control[-1:]])  # row k: torque held over [t_k, t_k+1)
    disturbance = (logs["disturbance"].data().T if "disturbance" in logs
                   else np.zeros((time.size, n)))
    zmp, cop = logs["zmp"].data().T, logs["cop"].data().T
    counts = logs["contact_count"].data().T
    fell_mask = (state[:, 1] < FALL_HEIGHT) | (np.abs(state[:, 2]) > FALL_PITCH)
    fell = bool(np.any(fell_mask))
    fall_time = float(time[np.argmax(fell_mask)]) if fell else float("nan")
    walk = measure_walk(plant, time, state, counts, zmp, cop, setup.plan)
    from smclab.analysis.versions import versions

    metadata = dict(setup.metadata, walk=walk, **versions())
    json.dumps(metadata)
    base = np.column_stack([state[:, 0], np.zeros(time.size), state[:, 1]])
    return RunResult(time=time, q=state[:, joints], v=state[:, nq + joints],
                     q_desired=desired[:, :n], v_desired=desired[:, n:], control=control,
                     disturbance=disturbance, joint_names=setup.joint_names, fell=fell,
                     fall_time=fall_time, zmp=zmp, cop=cop, base_position=base,
                     metadata=metadata)
