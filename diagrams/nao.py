"""The ``nao`` setup: NAO V5 walking on a slightly uneven carpet with its stock PD servos.

``make_nao_plant`` builds the discrete plant (``nao_v5.urdf``, SAP solver, the hip yaw-pitch
coupler, the carpet); ``make_nao_diagram`` wires plant, walk reference, servo, optional ball
kicks and loggers; ``run_nao`` simulates one scenario and returns a :class:`RunResult`.

Timing (DESIGN section 6): plant step 1 ms; the joint command ``q_cmd = q_d`` is refreshed every
10 ms (the NAO's DCM cycle, a C++ ``ZeroOrderHold``); the servo acts at every plant step on the
held command; loggers (and the Python ZMP and CoP systems they read) sample at 10 ms. The
per-step path is C++ only, except for the ball kick's
force (one short Python call per step, only in the ``kicks`` scenario).
"""

import dataclasses
import json

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    DiscreteContactApproximation,
    MultibodyPlant,
)
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, MatrixGain, ZeroOrderHold

from smclab.analysis.result import RunResult
from smclab.diagrams.simulation import simulate
from smclab.models import configure_parser, model_url
from smclab.models.terrain import Carpet, add_carpet
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.walk import ACTUATED_LEG_JOINTS, WalkParameters, plan_walk
from smclab.systems.actuators import PdServo, PdServoGains
from smclab.systems.disturbances import BallKick
from smclab.systems.references import TrajectoryReference
from smclab.systems.zmp import CenterOfPressure, ZmpCalculator

__all__ = ["KICK", "NaoDiagram", "make_nao_diagram", "make_nao_plant", "run_nao"]

PLANT_TIME_STEP = 1e-3  # DESIGN section 6
CONTROL_PERIOD = 0.01  # NAO DCM cycle, nao_v5.md "Motors"
DEFAULT_DURATION = 14.0
#: The robot has fallen when the torso origin (0.315 m high when walking) drops below this (m)
#: or the torso tilts more than FALL_TILT (rad) from upright.
FALL_HEIGHT = 0.22
FALL_TILT = 0.8
SCENARIOS = ("straight", "right", "kicks")

#: The kicks scenario: a 450 g ball (NAO paper, section 5) hits the torso from behind at
#: t = 4 s and 10 s (paper); speed, restitution, contact time and point are our choices.
KICK = {
    "times": (4.0, 10.0),  # NAO paper, section 5
    "ball_mass": 0.45,  # NAO paper, section 5: "an official soccer ball that weighs 450 g"
    "speed": 1.5,
    "restitution": 0.5,
    "duration": 0.01,
    "body": "torso",
    "point": (-0.055, 0.0, 0.05),
    "direction": (1.0, 0.0, 0.0),
}


def make_nao_plant(builder=None, time_step=PLANT_TIME_STEP, carpet=None):
    """The NAO V5 plant: floating torso, coupled hip yaw-pitch joints, optional carpet.

    Parameters
    ----------
    builder : DiagramBuilder, optional
        If given, the plant and a scene graph are added to it (needed for contact).
    time_step : float
        Discrete step (s); the coupler constraint needs a discrete SAP plant.
    carpet : Carpet, optional
        Ground tiles to register (requires ``builder``).

    Returns
    -------
    MultibodyPlant
        Finalized.
    """
    if builder is None:
        if carpet is not None:
            raise ValueError("a carpet needs a builder (the scene graph holds its geometry)")
        plant = MultibodyPlant(time_step)
    else:
        plant, _ = AddMultibodyPlantSceneGraph(builder, time_step)
    # kLagged is a SAP approximation: SAP is what supports the coupler constraint.
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kLagged)
    configure_parser(Parser(plant)).AddModels(url=model_url("nao_v5.urdf"))
    if carpet is not None:
        add_carpet(plant, carpet)
    # One motor drives both hip yaw-pitch joints (nao_v5.md): q_R = 1.0 q_L.
    plant.AddCouplerConstraint(plant.GetJointByName("RHipYawPitch"),
                               plant.GetJointByName("LHipYawPitch"), 1.0, 0.0)
    plant.Finalize()
    return plant


@dataclasses.dataclass
class NaoDiagram:
    """A built NAO diagram and handles to its parts."""

    diagram: object
    plant: object
    servo: object
    plan: object
    kick: object
    loggers: dict
    carpet: object
    joint_names: tuple
    metadata: dict


def resolve_gains(gains=None):
    """``PdServoGains`` from ``None``, an instance or a ``{name: value}`` dict."""
    return PdServoGains.coerce(gains)


def make_nao_diagram(scenario="straight", gains=None, *, seed=0, params=None, carpet=None,
                     kick=None, period=CONTROL_PERIOD, plant_time_step=PLANT_TIME_STEP,
                     log_balance=True):
    """Plant + carpet + walk reference + stock PD servo (+ ball kicks) + loggers.

    Parameters
    ----------
    scenario : {"straight", "right", "kicks"}
    gains : PdServoGains or dict, optional
    seed : int
        Seeds the carpet.
    params : WalkParameters, optional
    carpet : Carpet, optional
        Default: ``Carpet(seed=seed)`` (tiles 0-3 mm high).
    kick : dict, optional
        Overrides of :data:`KICK` (the ``kicks`` scenario only).
    log_balance : bool
        Log the multibody ZMP (``ZmpCalculator``) and the contact CoP (``CenterOfPressure``)
        every ``period``; both are Python systems evaluated only at those samples.

    Raises
    ------
    ValueError
        For an unknown scenario, bad gains, or a walk out of the legs' reach (before anything
        is simulated).
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown nao scenario {scenario!r}; valid: {', '.join(SCENARIOS)}")
    gains = resolve_gains(gains)
    params = WalkParameters() if params is None else params
    carpet = Carpet(seed=seed) if carpet is None else carpet
    # Plan on the carpet's mean height, so the feet land on average neither high nor low.
    plan = plan_walk(scenario, params, ground_height=carpet.max_height / 2)
    builder = DiagramBuilder()
    plant = make_nao_plant(builder, plant_time_step, carpet)
    n = plant.num_actuators()
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    joint_names = tuple(j.name() for j in joints)
    if joint_names != ACTUATED_LEG_JOINTS:
        raise RuntimeError(f"actuator order {joint_names} differs from the plan's")
    limits = np.array([plant.get_joint_actuator(a).effort_limit()
                       for a in plant.GetJointActuatorIndices()])
    servo = builder.AddNamedSystem("servo", PdServo(gains.kp_vector(joint_names), gains.kd,
                                                    limits))
    selector = builder.AddNamedSystem("joint_state", MatrixGain(
        plant.MakeStateSelectorMatrix([j.index() for j in joints])))
    reference = builder.AddNamedSystem("reference", TrajectoryReference(plan.trajectory))
    positions = builder.AddNamedSystem("desired_positions", MatrixGain(
        np.hstack([np.eye(n), np.zeros((n, n))])))
    hold = builder.AddNamedSystem("dcm", ZeroOrderHold(period, n))
    builder.Connect(plant.get_state_output_port(), selector.get_input_port())
    builder.Connect(selector.get_output_port(), servo.GetInputPort("state"))
    builder.Connect(reference.GetOutputPort("desired_state"), positions.get_input_port())
    builder.Connect(positions.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), servo.GetInputPort("command"))
    builder.Connect(servo.GetOutputPort("control"), plant.get_actuation_input_port())
    loggers = {
        "state": LogVectorOutput(plant.get_state_output_port(), builder, period),
        "desired_state": LogVectorOutput(reference.GetOutputPort("desired_state"), builder,
                                         period),
        "control": LogVectorOutput(servo.GetOutputPort("control"), builder, period),
    }
    kick_system, kick_settings = None, None
    if scenario == "kicks":
        kick_settings = dict(KICK, **(kick or {}))
        kick_system = builder.AddNamedSystem("ball_kick", BallKick(
            plant.GetBodyByName(kick_settings["body"]).index(), kick_settings["point"],
            kick_settings["direction"], kick_settings["times"],
            ball_mass=kick_settings["ball_mass"], speed=kick_settings["speed"],
            restitution=kick_settings["restitution"], duration=kick_settings["duration"],
            sample_period=plant_time_step))
        builder.Connect(kick_system.GetOutputPort("spatial_forces"),
                        plant.get_applied_spatial_force_input_port())
        loggers["kick_force"] = LogVectorOutput(kick_system.GetOutputPort("force"), builder,
                                                plant_time_step)
        kick_settings["impulse"] = kick_system.impulse
    if log_balance:
        zmp = builder.AddNamedSystem("zmp", ZmpCalculator(plant))
        builder.Connect(plant.get_body_poses_output_port(), zmp.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        zmp.GetInputPort("body_spatial_velocities"))
        builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                        zmp.GetInputPort("body_spatial_accelerations"))
        cop = builder.AddNamedSystem("cop", CenterOfPressure(plant))
        builder.Connect(plant.get_contact_results_output_port(),
                        cop.GetInputPort("contact_results"))
        loggers["zmp"] = LogVectorOutput(zmp.GetOutputPort("zmp"), builder, period)
        loggers["cop"] = LogVectorOutput(cop.GetOutputPort("cop"), builder, period)
    diagram = builder.Build()
    diagram.set_name(f"nao_pd_{scenario}")
    metadata = {
        "setup": "nao",
        "controller": "pd",
        "scenario": scenario,
        "gains": gains.as_dict(),
        "controller_period": period,
        "plant_time_step": plant_time_step,
        "seed": int(seed),
        "carpet": {"max_height": carpet.max_height, "tile": carpet.tile, "seed": carpet.seed},
        "walk": {"step_length": params.step_length, "side_step": params.side_step,
                 "num_steps": params.num_steps, "clearance": params.clearance,
                 "hip_height": params.hip_height,
                 "step_period": params.timing.period,
                 "double_support": params.timing.double_support,
                 "com_height": plan.com_height,
                 "land_times": [s.land_time for s in plan.footsteps.steps]},
        "kick": kick_settings,
    }
    return NaoDiagram(diagram, plant, servo, plan, kick_system, loggers, carpet, joint_names,
                      metadata)


def initial_state(setup, plant_context):
    """Stand the robot on the plan's first posture, soles just touching the carpet."""
    plant, plan = setup.plant, setup.plan
    for name, angle in zip(LEG_JOINTS, plan.initial_positions()):
        plant.GetJointByName(name).set_angle(plant_context, angle)
    feet = np.array([plan.left_sole[0, :2], plan.right_sole[0, :2]])
    # Highest tile under any sole corner, so no sphere starts inside the carpet.
    corners = np.array([[dx, dy] for dx in (-0.055, 0.105) for dy in (-0.05, 0.05)])
    top = max(float(np.max(setup.carpet.height_at(*(foot + corners).T))) for foot in feet)
    torso = plan.torso[0].copy()
    torso[2] += top - setup.carpet.max_height / 2 + 5e-4
    plant.SetFreeBodyPose(plant_context, plant.GetBodyByName("torso"), RigidTransform(torso))
    plant.SetVelocities(plant_context, np.zeros(plant.num_velocities()))


def _fallen(position, rotation):
    """Fall test on the torso pose."""
    return position[2] < FALL_HEIGHT or np.arccos(np.clip(rotation[2, 2], -1, 1)) > FALL_TILT


def run_nao(scenario="straight", gains=None, *, duration=DEFAULT_DURATION, seed=0, params=None,
            carpet=None, kick=None, progress=None, log_balance=True):
    """Simulate the stock-PD NAO walk of ``scenario`` for ``duration`` seconds.

    The run stops early when the robot falls (torso below :data:`FALL_HEIGHT` or tilted past
    :data:`FALL_TILT`); ``fell`` and ``fall_time`` record it.

    Returns
    -------
    RunResult
        Sampled every 10 ms; ``base_position`` is the torso origin, ``zmp`` the multibody ZMP
        and ``cop`` the contact forces' centre of pressure (NaN without ``log_balance``);
        ``disturbance`` is zero (the ball kicks are spatial forces, described under
        ``metadata["kick"]``); ``metadata`` adds the plan's ZMP reference (``zmp_reference``),
        and under ``result``
        the walked distances, completed steps, the coupler's largest violation and the RMS
        distance of the ZMP from its reference.
    """
    setup = make_nao_diagram(scenario, gains, seed=seed, params=params, carpet=carpet,
                             kick=kick, log_balance=log_balance)
    context = setup.diagram.CreateDefaultContext()
    plant_context = setup.plant.GetMyContextFromRoot(context)
    initial_state(setup, plant_context)
    torso = setup.plant.GetBodyByName("torso")

    def stop(_):
        pose = setup.plant.EvalBodyPoseInWorld(plant_context, torso)
        return _fallen(pose.translation(), pose.rotation().matrix())

    simulate(setup.diagram, context, duration, plant=setup.plant, plant_context=plant_context,
             progress=progress, description=f"nao/pd/{scenario}", chunks=max(1, int(duration * 20)),
             stop=stop)
    return collect_result(setup, context)


def collect_result(setup, context):
    """Assemble the :class:`RunResult` of a NAO run from its loggers."""
    plant = setup.plant
    logs = {name: logger.FindLog(context) for name, logger in setup.loggers.items()}
    times = logs["state"].sample_times()
    state = logs["state"].data().T
    nq = plant.num_positions()
    joints = [plant.GetJointByName(name) for name in setup.joint_names]
    q_idx = [j.position_start() for j in joints]
    v_idx = [nq + j.velocity_start() for j in joints]
    desired = logs["desired_state"].data().T
    n = len(setup.joint_names)
    control = logs["control"].data().T
    # Floating base: quaternion (w x y z) then position, the first 7 positions.
    base = state[:, 4:7]
    quaternion = state[:, 0:4]
    tilt = np.arccos(np.clip(1 - 2 * (quaternion[:, 1] ** 2 + quaternion[:, 2] ** 2), -1, 1))
    fallen = (base[:, 2] < FALL_HEIGHT) | (tilt > FALL_TILT)
    fell = bool(np.any(fallen))
    fall_time = float(times[np.argmax(fallen)]) if fell else float("nan")
    left = plant.GetJointByName("LHipYawPitch").position_start()
    right = plant.GetJointByName("RHipYawPitch").position_start()
    coupler = float(np.max(np.abs(state[:, left] - state[:, right])))
    plan = setup.plan
    end = fall_time if fell else float(times[-1])
    land_times = np.array([s.land_time for s in plan.footsteps.steps])
    zmp = logs["zmp"].data().T if "zmp" in logs else np.full((times.size, 2), np.nan)
    cop = logs["cop"].data().T if "cop" in logs else np.full((times.size, 2), np.nan)
    reference = np.column_stack([np.interp(times, plan.times, plan.zmp_reference[:, i])
                                 for i in range(2)])
    walking = times <= end
    zmp_error = np.linalg.norm(zmp[walking] - reference[walking], axis=1)
    from smclab.analysis.versions import versions

    metadata = dict(setup.metadata, **versions())
    metadata["result"] = {
        "distance_forward": float(base[-1, 0] - base[0, 0]),
        "distance_right": float(base[0, 1] - base[-1, 1]),
        "steps": int(np.count_nonzero(land_times <= end + 1e-9)),
        "planned_steps": int(land_times.size),
        "coupler_max_error": coupler,
        "simulated_time": float(times[-1]),
        "zmp_rms_from_reference": float(np.sqrt(np.nanmean(zmp_error**2)))
        if np.any(np.isfinite(zmp_error)) else None,
    }
    metadata["zmp_reference"] = np.round(reference, 5).tolist()
    if "kick_force" in logs:
        force = logs["kick_force"].data().T
        # Total over the run, as the discrete plant received it (force held over each step).
        metadata["result"]["applied_impulse"] = float(
            np.sum(np.linalg.norm(force, axis=1)) * setup.metadata["plant_time_step"])
    json.dumps(metadata)
    return RunResult(time=times, q=state[:, q_idx], v=state[:, v_idx], q_desired=desired[:, :n],
                     v_desired=desired[:, n:], control=control,
                     disturbance=np.zeros((times.size, n)), joint_names=setup.joint_names,
                     fell=fell, fall_time=fall_time, zmp=zmp, cop=cop, base_position=base,
                     metadata=metadata)
