"""The NAO walking engine: footsteps -> ZMP reference -> preview-control CoM -> feet -> leg IK.

:func:`plan_walk` computes the whole walk before any simulation: 11 actuated leg-joint
trajectories (a cubic spline with continuous second derivatives, so ``q``, ``v`` and ``a`` are
all available), the stance schedule, the planned CoM and ZMP. The torso is kept level at a
constant height; its horizontal position is the CoM plan minus the CoM's offset from the torso,
which depends on the legs' posture and is refined by re-evaluating the model's true CoM on the
IK solution (``com_iterations`` fixed-point passes).

The cart-table model leaves out the legs' own motion: the swing leg's angular momentum and the
difference between the CoM's and the cart's accelerations. With ``zmp_iterations`` passes the
plan is corrected as in Kajita 2003 (section 4): the multibody ZMP of the planned motion is
computed on the model, and the preview controller runs again on the reference shifted by the
multibody ZMP's error from the cart-table one, so that the whole robot's ZMP (not the cart's)
tracks the reference.
"""

import copy
import dataclasses
import functools

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.planning import ZmpPlanner
from pydrake.trajectories import PiecewisePolynomial

from smclab.models import configure_parser, model_url
from smclab.planning.curves import minimum_jerk
from smclab.planning.nao.footsteps import (
    SIDE_STEP,
    STEP_LENGTH,
    GaitTiming,
    check_reach,
    plan_footsteps,
)
from smclab.planning.nao.ik import FOOT_HEIGHT, HIP_OFFSET, LEG_JOINTS, nao_legs_ik
from smclab.planning.nao.ik_turning import coupled_torso_yaw
from smclab.planning.nao.preview import GRAVITY, PreviewController
from smclab.planning.nao.speed import (
    SPEED_PLANS,
    WalkCommand,
    speed_parameters,
    turn_footsteps,
)
from smclab.planning.nao.standing_start import start_heights
from smclab.planning.nao.swing import feet_trajectories
from smclab.planning.nao.zmp_reference import (
    SOLE_CENTRE,
    ZMP_FORWARD,
    ZMP_INWARD,
    sole_support_polygon,
    zmp_reference,
)
from smclab.systems.support import stability_margin

__all__ = ["ACTUATED_LEG_JOINTS", "WalkParameters", "WalkPlan", "plan_walk", "reference_offset",
           "zmp_margins", "zmp_planner_com"]

#: The 11 actuated leg joints (RHipYawPitch follows LHipYawPitch through the coupler), in the
#: plant's actuator order.
ACTUATED_LEG_JOINTS = tuple(j for j in LEG_JOINTS if j != "RHipYawPitch")


@dataclasses.dataclass(frozen=True)
class WalkParameters:
    """Parameters of the walk (SI units).

    Attributes
    ----------
    step_length : float
        Forward offset of the swing foot ahead of the stance foot (``straight``, ``kicks``).
    side_step : float
        Lateral step of the right foot (``right``; the left foot then closes); default
        :data:`~smclab.planning.nao.footsteps.SIDE_STEP`, 27 mm, within RAnkleRoll's limit.
    num_steps : int
        Steps in the plan.
    clearance : float
        Peak sole height during a swing (NAO-like 15-20 mm; 20 mm clears the servo's sag
        and the carpet's 3 mm bumps).
    swing_lift, swing_land : float
        Fractions of a swing spent rising, and landing (:func:`~smclab.planning.nao.swing.
        lift_profile`). A longer landing brings the foot down more slowly, but the foot then
        meets a tall carpet tile earlier, while the plan still has it in single support.
    zmp_forward, zmp_inward : float
        Where the ZMP reference sits on a stance sole: ahead of the ankle and towards the
        other foot (m). Default: the sole's centre (25 mm ahead, 6 mm outwards), the point
        farthest from every sole edge, which leaves the CoP the most room inside the sole.
    hip_height : float
        Vertical distance from the hip joints to the ankle joints; below the stretched leg's
        0.2029 m so the knees stay bent (NAO walks with bent knees).
    timing : GaitTiming
    dt : float
        Planning sample time: the preview controller's step and the spline's knot spacing.
    com_iterations : int
        Passes refining the torso position with the model's true CoM.
    zmp_iterations : int
        Multibody ZMP correction passes (Kajita 2003, section 4).
    command : WalkCommand or None
        The ``speed`` plan's commanded speed (:mod:`~smclab.planning.nao.speed`); it sets the
        step, the timing and the number of steps, overriding those above.
    keep_leg_length : bool
        In the standing start the torso lowers as the legs tilt, so that they keep their
        length and the pitch joints stay still (:mod:`~smclab.planning.nao.standing_start`;
        the start then stands taller, a posture the joint inertias of the laws that read them
        are taken at); ``False`` (the default): the torso stays at the walk's height and the
        legs lengthen.
    """

    step_length: float = STEP_LENGTH
    side_step: float = SIDE_STEP
    num_steps: int = 24
    clearance: float = 0.02
    swing_lift: float = 0.35
    swing_land: float = 0.35
    hip_height: float = 0.185
    zmp_forward: float = ZMP_FORWARD
    zmp_inward: float = ZMP_INWARD
    timing: GaitTiming = dataclasses.field(default_factory=GaitTiming)
    dt: float = 0.01
    com_iterations: int = 2
    zmp_iterations: int = 2
    command: WalkCommand | None = None
    keep_leg_length: bool = False

    def __post_init__(self):
        # Bounds from the leg geometry: THIGH + TIBIA = 0.2029 m stretched; the knee folds to
        # at most 2.11 rad; the step bounds are those of planning.nao.footsteps.
        check_reach("hip_height", self.hip_height, 0.15, 0.200)
        check_reach("clearance", self.clearance, 0.0, 0.04)
        check_reach("dt", self.dt, 1e-3, 0.05)
        check_reach("swing_lift", self.swing_lift, 0.05, 0.5)
        check_reach("swing_land", self.swing_land, 0.05, 0.5)


@dataclasses.dataclass
class WalkPlan:
    """A planned walk, sampled every ``dt``.

    Attributes
    ----------
    times : (K,) ndarray
    q : (K, 11) ndarray
        Actuated leg joint angles, :data:`ACTUATED_LEG_JOINTS` order.
    trajectory : PiecewisePolynomial
        Cubic spline through ``q`` (11 x 1), zero velocity at both ends.
    com, com_velocity : (K, 3) ndarray
        Planned CoM (x, y from the preview controller; z the LIPM height).
    zmp_reference : (K, 2) ndarray
        The ZMP reference.
    zmp_planned : (K, 2) ndarray
        The cart-table ZMP of the CoM plan; it tracks ``zmp_reference + zmp_correction``.
    zmp_correction : (K, 2) ndarray
        Shift of the reference handed to the preview controller by the multibody passes
        (zero without them).
    zmp_multibody : (K, 2) ndarray
        The ZMP of the planned motion on the full model (it tracks ``zmp_reference``).
    torso : (K, 3) ndarray
        Torso origin in world.
    left_sole, right_sole : (K, 3) ndarray
    swing : (K,) ndarray of int
        0 double support, 1 left foot swinging, 2 right foot swinging.
    footsteps : FootstepPlan
    com_height : float
        LIPM height above the ground.
    yaws : (K, 3) ndarray or None
        Yaws (rad) of the torso, the left and the right sole of a turning plan; ``None``: all
        zero (the torso faces +x).
    """

    times: np.ndarray
    q: np.ndarray
    trajectory: PiecewisePolynomial
    com: np.ndarray
    com_velocity: np.ndarray
    zmp_reference: np.ndarray
    zmp_planned: np.ndarray
    zmp_correction: np.ndarray
    zmp_multibody: np.ndarray
    torso: np.ndarray
    left_sole: np.ndarray
    right_sole: np.ndarray
    swing: np.ndarray
    footsteps: object
    com_height: float
    joint_names: tuple = ACTUATED_LEG_JOINTS
    yaws: np.ndarray | None = None

    @property
    def duration(self):
        """Planned duration (s)."""
        return float(self.times[-1])

    def initial_positions(self):
        """The 12 leg angles at ``t = 0``, :data:`LEG_JOINTS` order."""
        return _with_coupled(self.q[:1])[0]


def _with_coupled(q11):
    """Insert RHipYawPitch (= LHipYawPitch) to get the 12 leg angles."""
    return np.insert(q11, 6, q11[:, 0], axis=1)


class _ComModel:
    """The NAO plant and a context, to evaluate the true CoM of leg postures."""

    def __init__(self):
        self.plant = MultibodyPlant(0.0)
        configure_parser(Parser(self.plant)).AddModels(url=model_url("nao/nao_v5.urdf"))
        self.plant.Finalize()
        self.context = self.plant.CreateDefaultContext()
        self.joints = [self.plant.GetJointByName(name) for name in LEG_JOINTS]
        self.torso = self.plant.GetBodyByName("torso")
        self.mass = self.plant.CalcTotalMass(self.context)

    def offsets(self, q12):
        """CoM minus torso origin (K, 3) for level-torso postures ``q12`` (K, 12)."""
        out = np.empty((q12.shape[0], 3))
        for k, q in enumerate(q12):
            for joint, angle in zip(self.joints, q):
                joint.set_angle(self.context, angle)
            out[k] = self.plant.CalcCenterOfMassPositionInWorld(self.context)
        # The default floating-base pose is the identity, so the world CoM is the offset.
        return out

    def zmp(self, torso, q12, dt, ground_height, yaw=None):
        """Multibody ZMP (K, 2) of the level-torso motion ``torso`` (K, 3), ``q12`` (K, 12).

        ``p = c - (c_z - z_g) c_dd / (g + c_zdd) + (-Ldot_y, Ldot_x) / (m (g + c_zdd))`` with
        ``c`` the CoM and ``L`` the angular momentum about it, by central differences.
        """
        plant = self.plant
        context = plant.CreateDefaultContext()  # offsets() relies on the identity base pose
        q = np.empty((torso.shape[0], plant.num_positions()))
        for k in range(torso.shape[0]):
            pose = (RigidTransform(torso[k]) if yaw is None else
                    RigidTransform(RotationMatrix.MakeZRotation(yaw[k]), torso[k]))
            plant.SetFreeBodyPose(context, self.torso, pose)
            for joint, angle in zip(self.joints, q12[k]):
                joint.set_angle(context, angle)
            q[k] = plant.GetPositions(context)
        qdot = np.gradient(q, dt, axis=0)
        com, momentum = np.empty((q.shape[0], 3)), np.empty((q.shape[0], 3))
        for k in range(q.shape[0]):
            plant.SetPositions(context, q[k])
            plant.SetVelocities(context, plant.MapQDotToVelocity(context, qdot[k]))
            com[k] = plant.CalcCenterOfMassPositionInWorld(context)
            momentum[k] = plant.CalcSpatialMomentumInWorldAboutPoint(context, com[k]).rotational()
        accel = np.gradient(np.gradient(com, dt, axis=0), dt, axis=0)
        rate = np.gradient(momentum, dt, axis=0)
        weight = self.mass * (GRAVITY + accel[:, 2])
        height = com[:, 2] - ground_height
        return np.column_stack([
            com[:, 0] - height * accel[:, 0] * self.mass / weight - rate[:, 1] / weight,
            com[:, 1] - height * accel[:, 1] * self.mass / weight + rate[:, 0] / weight])


def plan_walk(scenario="straight", params=None, ground_height=0.0, duration=None):
    """Plan a NAO walk for ``scenario`` (``straight``, ``right``, ``kicks``, ``stand``, a
    speed plan of :data:`~smclab.planning.nao.speed.SPEED_PLANS`, or ``speed``: the walk at
    ``params.command``).

    Parameters
    ----------
    scenario : str
    params : WalkParameters, optional
    ground_height : float
        Height of the nominal ground (sole plane at rest), m.
    duration : float, optional
        The ``stand`` plan's length (s; default 4); the walks' follows from their steps.

    Returns
    -------
    WalkPlan
        Its arrays are read-only: the plan is a pure function of the arguments, computed once
        per process for each (the latest :data:`PLAN_CACHE_SIZE`) and shared by every call
        with equal arguments; each call gets its own ``WalkPlan`` and its own copy of the
        ``trajectory``. ``plan_walk.cache_clear()`` empties the cache.

    Raises
    ------
    ValueError
        If a step length, side step, speed, clearance or hip height is outside what the legs
        reach (the message names the parameter), before anything is simulated.
    """
    params = WalkParameters() if params is None else params
    if not isinstance(params, WalkParameters):
        raise ValueError(f"params must be a WalkParameters, got {type(params).__name__}")
    plan = _cached_plan(str(scenario), params, float(ground_height),
                        None if duration is None else float(duration))
    return dataclasses.replace(plan, trajectory=copy.copy(plan.trajectory))


#: How many walk plans (a few hundred kB each) a process keeps.
PLAN_CACHE_SIZE = 8


@functools.lru_cache(maxsize=PLAN_CACHE_SIZE)
def _cached_plan(scenario, params, ground_height, duration):
    """:func:`_plan`'s walk with every array made read-only."""
    plan = _plan(scenario, params, ground_height, duration)
    for field in dataclasses.fields(plan):
        value = getattr(plan, field.name)
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return plan


plan_walk.cache_clear = _cached_plan.cache_clear


def _plan(scenario, params, ground_height, duration):
    """:func:`plan_walk`'s computation, on validated arguments."""
    command = params.command if scenario == "speed" else SPEED_PLANS.get(scenario)
    if scenario == "speed" and command is None:
        raise ValueError("the speed plan needs a commanded speed: set walk.command")
    if command is not None:
        scenario, params = speed_parameters(command, params)
    if scenario == "stand":
        footsteps = plan_footsteps("stand", duration=4.0 if duration is None else duration)
    elif scenario == "turn":
        footsteps = turn_footsteps(command, params)
    elif scenario == "right":
        footsteps = plan_footsteps("right", num_steps=params.num_steps,
                                   side_step=params.side_step, timing=params.timing)
    else:
        footsteps = plan_footsteps(scenario, num_steps=params.num_steps,
                                   step_length=params.step_length, timing=params.timing)
    dt = params.dt
    times = np.arange(0.0, footsteps.duration + dt / 2, dt)
    feet = feet_trajectories(footsteps, times, params.clearance, ground_height,
                             params.swing_lift, params.swing_land)
    zmp_ref = zmp_reference(footsteps, times, params.zmp_forward, params.zmp_inward)
    torso_z = ground_height + FOOT_HEIGHT + params.hip_height - HIP_OFFSET["left"][2]
    model = _ComModel()
    turning = bool(np.any(feet["left_yaw"]) or np.any(feet["right_yaw"]))
    heading = np.zeros(times.size)

    def solve(torso, rows=slice(None)):
        try:
            if turning:  # the torso's yaw where the coupled hip yaw-pitch pair agrees
                heading[rows], q = coupled_torso_yaw(torso, feet["left"][rows],
                                                     feet["right"][rows],
                                                     feet["left_yaw"][rows],
                                                     feet["right_yaw"][rows])
                return q
            return nao_legs_ik(torso, feet["left"][rows], feet["right"][rows])
        except ValueError as error:
            speed = "" if command is None else (
                f"forward={command.forward} m/s, sideways={command.sideways} m/s, turn="
                f"{command.turn} deg/s is beyond reach: ")
            raise ValueError(
                f"{speed}the plan is out of the legs' reach (step_length={params.step_length}, "
                f"side_step={params.side_step}, clearance={params.clearance}, hip_height="
                f"{params.hip_height}): {error}") from None

    # Nominal posture: standing on the initial feet, torso above their midpoint.
    mid = (feet["left"][0] + feet["right"][0]) / 2
    stand = np.array([[mid[0], mid[1], torso_z]])
    offset0 = model.offsets(solve(stand, slice(0, 1)))[0]
    com_height = torso_z + offset0[2] - ground_height
    preview = PreviewController(dt=dt, com_height=com_height)
    start = np.array([zmp_ref[0], [0.0, 0.0], [0.0, 0.0]])
    swinging = np.flatnonzero(feet["swing"] > 0)
    # The first lift-off's sample, up to which the legs keep their length (-1: they do not).
    lift = int(swinging[0]) - 1 if swinging.size and params.keep_leg_length else -1
    correction = np.zeros_like(zmp_ref)
    fade_in = minimum_jerk(times / (params.timing.initial / 2))[0]
    for npass in range(int(params.zmp_iterations) + 1):
        com_xy, com_v, _, zmp_planned = preview.plan(zmp_ref + correction, start)
        torso = np.column_stack([com_xy - offset0[:2], np.full(times.size, torso_z)])
        torso[:, 2] = start_heights(torso, feet["left"], feet["right"], lift)
        q12 = solve(torso)
        for _ in range(int(params.com_iterations)):
            offsets = model.offsets(q12)
            if turning:  # offsets() is in the torso's frame
                c, s = np.cos(heading), np.sin(heading)
                offsets[:, :2] = np.column_stack([c * offsets[:, 0] - s * offsets[:, 1],
                                                  s * offsets[:, 0] + c * offsets[:, 1]])
            torso[:, :2] = com_xy - offsets[:, :2]
            torso[:, 2] = torso_z
            torso[:, 2] = start_heights(torso, feet["left"], feet["right"], lift)
            q12 = solve(torso)
        zmp_multibody = model.zmp(torso, q12, dt, ground_height, heading if turning else None)
        if npass < params.zmp_iterations:
            # Kajita 2003, section 4: shift the reference by the multibody ZMP's error; blended
            # in over the first half of the standing start, which begins at rest.
            correction -= (zmp_multibody - zmp_ref) * fade_in[:, np.newaxis]
    q11 = np.delete(q12, 6, axis=1)
    zero = np.zeros((11, 1))
    trajectory = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times, q11.T, zero,
                                                                          zero)
    com = np.column_stack([com_xy, np.full(times.size, ground_height + com_height)])
    com_velocity = np.column_stack([com_v, np.zeros(times.size)])
    return WalkPlan(times=times, q=q11, trajectory=trajectory, com=com,
                    com_velocity=com_velocity, zmp_reference=zmp_ref, zmp_planned=zmp_planned,
                    zmp_correction=correction, zmp_multibody=zmp_multibody,
                    torso=torso, left_sole=feet["left"], right_sole=feet["right"],
                    swing=feet["swing"], footsteps=footsteps, com_height=float(com_height),
                    yaws=np.column_stack([heading, feet["left_yaw"], feet["right_yaw"]])
                    if turning else None)


def zmp_margins(plan, zmp=None):
    """Signed distance (m, > 0 inside) of the planned ZMP to the support polygon, per sample.

    ``zmp`` defaults to the multibody ZMP of the planned motion (``plan.zmp_multibody``).
    """
    zmp = plan.zmp_multibody if zmp is None else zmp
    margins = np.empty(plan.times.size)
    for k in range(plan.times.size):
        feet = {"left": plan.left_sole[k, :2], "right": plan.right_sole[k, :2]}
        yaws = None if plan.yaws is None else {"left": plan.yaws[k, 1], "right": plan.yaws[k, 2]}
        margins[k] = stability_margin(zmp[k], sole_support_polygon(feet, plan.swing[k], yaws))
    return margins


def reference_offset(plan):
    """Largest lateral distance (m) of the ZMP reference from the stance sole's centre line
    during single support (the feet never turn, so that line runs along x)."""
    single = plan.swing > 0
    if not np.any(single):
        return float("nan")
    sign = np.where(plan.swing[single] == 2, 1.0, -1.0)  # left stance: centre outwards at +y
    stance_y = np.where(plan.swing[single] == 2, plan.left_sole[single, 1],
                        plan.right_sole[single, 1])
    centre = stance_y + sign * SOLE_CENTRE[1]
    return float(np.max(np.abs(plan.zmp_reference[single, 1] - centre)))


def zmp_planner_com(plan, r=1e-5):
    """CoM (K, 2) that Drake's ``pydrake.planning.ZmpPlanner`` plans for ``plan``'s ZMP reference.

    The reference the preview controller tracked (``zmp_reference + zmp_correction``) is handed
    over as a first-order hold through the same samples, with the same initial CoM (at rest)
    and height; ``r`` is the weight of the CoM acceleration in Drake's LQR cost (small: close
    ZMP tracking, as in the preview controller).
    """
    planner = ZmpPlanner()
    reference = PiecewisePolynomial.FirstOrderHold(
        plan.times, (plan.zmp_reference + plan.zmp_correction).T)
    x0 = np.concatenate([plan.com[0, :2], plan.com_velocity[0, :2]])
    planner.Plan(reference, x0, plan.com_height, 9.81, np.eye(2), r * np.eye(2))
    return np.array([planner.get_nominal_com(t).ravel() for t in plan.times])
