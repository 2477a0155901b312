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
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.curves import minimum_jerk
from smclab.planning.nao.com_model import ComModel
from smclab.planning.nao.footsteps import plan_footsteps
from smclab.planning.nao.ik import FOOT_HEIGHT, HIP_OFFSET, check_leg_limits, nao_legs_ik
from smclab.planning.nao.ik_turning import coupled_torso_yaw
from smclab.planning.nao.preview import PreviewController
from smclab.planning.nao.speed import SPEED_PLANS, speed_parameters, turn_footsteps
from smclab.planning.nao.standing_start import start_heights
from smclab.planning.nao.swing import feet_trajectories
from smclab.planning.nao.walk_margins import reference_offset, zmp_margins, zmp_planner_com
from smclab.planning.nao.walk_parameters import ACTUATED_LEG_JOINTS, WalkParameters, WalkPlan
from smclab.planning.nao.zmp_reference import zmp_reference

__all__ = ["ACTUATED_LEG_JOINTS", "PLAN_CACHE_SIZE", "WalkParameters", "WalkPlan", "plan_walk",
           "reference_offset", "zmp_margins", "zmp_planner_com"]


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
    model = ComModel()
    turning = bool(np.any(feet["left_yaw"]) or np.any(feet["right_yaw"]))
    heading = np.zeros(times.size)

    def refused(error):
        speed = "" if command is None else (
            f"forward={command.forward} m/s, sideways={command.sideways} m/s, turn="
            f"{command.turn} deg/s is beyond reach: ")
        return ValueError(
            f"{speed}the plan is out of the legs' reach (step_length={params.step_length}, "
            f"side_step={params.side_step}, clearance={params.clearance}, hip_height="
            f"{params.hip_height}): {error}")

    # The joint limits bind the posture the plan ends with; the passes before it (the torso on
    # the nominal CoM offset, the reference before its multibody correction) are iterates that
    # no walk commands, so only their reach is checked.
    def solve(torso, rows=slice(None)):
        try:
            if turning:  # the torso's yaw where the coupled hip yaw-pitch pair agrees
                heading[rows], q = coupled_torso_yaw(torso, feet["left"][rows],
                                                     feet["right"][rows],
                                                     feet["left_yaw"][rows],
                                                     feet["right_yaw"][rows], check_limits=False)
                return q
            return nao_legs_ik(torso, feet["left"][rows], feet["right"][rows], check_limits=False)
        except ValueError as error:
            raise refused(error) from None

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
    try:
        check_leg_limits(q12)
    except ValueError as error:
        raise refused(error) from None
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

