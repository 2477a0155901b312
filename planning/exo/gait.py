"""Huang-style walking pattern for the planar exo walker (exo paper, section 2, Fig. 1).

After Huang et al., "Planning walking patterns for a biped robot" (IEEE T-RA 17(3), 2001), as the
exo paper does: each step is a single-support phase (SS, one foot swings) followed by a
double-support phase (DS, weight moves to the front foot), with the parameters of
:class:`~smclab.planning.exo.gait_parameters.GaitParameters` (re-exported here).

Every task-space curve (hip, trunk pitch, both feet) is continuous in position and velocity at
every phase switch: the feet start and stop each phase at rest (minimum-jerk profiles; each
foot's piecewise path is in :mod:`smclab.planning.exo.foot_path`) and the hip follows one
clamped C2 cubic spline through its knots. The joint references come from the planar leg IK
(:mod:`smclab.planning.exo.leg_ik`) sampled on a fine grid, with velocities from the IK's
derivative, as a cubic Hermite ``PiecewisePolynomial``.

A foot on its toe or heel rolls on that edge's contact sphere (``LegGeometry.edge_radius``)
without slipping, and the plan's stance codes (:mod:`smclab.systems.foot_contact`: 0 air, 1 flat,
2 toe, 3 heel) say so. Huang et al. roll the rear foot onto its toe and the front foot down from
its heel over the whole DS, which leaves as support only the gap between the rear toe and the
front heel (64 mm at ``D = 0.3 m``) while the planned ZMP crosses the whole step. Here the front
foot comes down in the DS's first half and the rear foot rolls onto its toe in its second
(``strike_roll = lift_roll = 0.5``, ours), so one foot is always flat.

The walk starts and ends at rest in a staggered stance (right foot behind): ``start_hold``
seconds standing, an ``initial_shift`` DS that moves the hip over the left foot, ``steps`` steps,
a ``final_shift`` DS that brings the hip between the feet, then standing until ``duration``.
"""

import math

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.exo.foot_path import _Foot, _footholds, _rotated_about
from smclab.planning.exo.gait_parameters import GaitParameters
from smclab.planning.exo.gait_plan import FOOT_Y, JOINT_NAMES, GaitPlan
from smclab.planning.exo.leg_ik import EXO7_LEG
from smclab.planning.exo.torso import TorsoTrajectory

__all__ = ["FOOT_Y", "JOINT_NAMES", "GaitParameters", "GaitPlan", "plan_gait"]

REACH_MARGIN = 0.005  # m: the knee never straightens completely (a singular IK)


def plan_gait(parameters=None, torso=None, *, duration=None, sample_period=5e-3,
              geometry=EXO7_LEG):
    """Plan a walk; all checks run before anything is simulated.

    Parameters
    ----------
    parameters : GaitParameters, optional
    torso : TorsoTrajectory, optional
        Trunk pitch; default a 0.05 rad lean at the step period.
    duration : float, optional
        Length of the plan (default: the walking time plus 0.5 s of standing).
    sample_period : float
        Grid of the IK samples behind the joint splines (s).
    geometry : LegGeometry

    Returns
    -------
    GaitPlan

    Raises
    ------
    ValueError
        Naming the parameter: a step longer than the legs reach, a hip too high, bad durations.
    """
    p = GaitParameters() if parameters is None else parameters
    if not isinstance(p, GaitParameters):
        raise ValueError(f"parameters must be GaitParameters, got {type(p).__name__}")
    torso = TorsoTrajectory(period=p.step_period) if torso is None else torso
    if p.hip_height > geometry.reach + geometry.ankle_height - REACH_MARGIN:
        raise ValueError(f"gait parameter 'hip_height' ({p.hip_height!r} m) is above what the "
                         f"straight leg reaches ({geometry.reach + geometry.ankle_height:.4f} m)")
    _check_reach(p, geometry)
    end = p.walking_time + 0.5 if duration is None else float(duration)
    if not math.isfinite(end) or end <= 0:
        raise ValueError(f"duration must be > 0, got {duration!r}")

    D, Tss, Td = p.step_length, p.single_support, p.double_support
    feet = {"left": _Foot(D, geometry), "right": _Foot(0.0, geometry)}
    stance, swing = "left", "right"
    t = p.start_hold + p.initial_shift
    knots_t, knots_x = [p.start_hold], [p.stand_hip]
    first = feet[stance].x + p.hip_start
    knots_t.append(p.start_hold + 0.5 * p.initial_shift)
    knots_x.append(p.stand_hip + p.start_lead * (first - p.stand_hip))
    switches = [p.start_hold, t]
    feet[swing].hold_until(t - p.lift_roll * min(Td, p.initial_shift))
    feet[swing].toe_off(t, p.lift_off_angle)
    ss_starts = []
    for k in range(p.steps):
        x_stance = feet[stance].x
        ss_starts.append(t)
        knots_t.append(t)
        knots_x.append(x_stance + p.hip_start)
        feet[swing].swing(t + Tss, x_stance + D, p.lift_off_angle, p.strike_angle, p.clearance)
        t += Tss
        knots_t.append(t)
        knots_x.append(x_stance + p.hip_end)
        switches.append(t)
        last = k == p.steps - 1
        shift = p.final_shift if last else Td
        feet[swing].heel_down(t + p.strike_roll * min(Td, shift), p.strike_angle)
        if not last:
            feet[stance].hold_until(t + (1 - p.lift_roll) * Td)
            feet[stance].toe_off(t + Td, p.lift_off_angle)
        t += shift
        switches.append(t)
        stance, swing = swing, stance
    rest = min(feet["left"].x, feet["right"].x) + p.stop_hip
    knots_t.append(t - 0.5 * p.final_shift)
    knots_x.append(knots_x[-1] + p.stop_lead * (rest - knots_x[-1]))
    knots_t.append(t)
    knots_x.append(rest)
    for foot in feet.values():
        foot.hold_until(max(end, t) + 1.0)
    hip_x = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        np.array(knots_t), np.array(knots_x)[np.newaxis, :], np.zeros(1), np.zeros(1))

    plan = GaitPlan(parameters=p, torso=torso, trajectory=None, joint_names=JOINT_NAMES,
                    switch_times=np.array(switches), duration=end,
                    footholds={s: _footholds(f) for s, f in feet.items()},
                    hip_x=hip_x, feet=feet, geometry=geometry,
                    single_support_starts=tuple(ss_starts))
    grid = np.arange(0.0, end + 0.5 * sample_period, sample_period)
    grid[-1] = end
    q = plan.joint_positions(grid)
    h = 1e-6  # central difference of the (smooth) IK for exact-to-round-off velocities
    v = (plan.joint_positions(grid + h) - plan.joint_positions(grid - h)) / (2 * h)
    plan.trajectory = PiecewisePolynomial.CubicHermite(grid, q.T, v.T)
    return plan


def _check_reach(p, g):
    """Raise ``ValueError`` if a planned stance is beyond the legs' reach."""
    limit = g.reach - REACH_MARGIN
    # Rear leg at the end of DS (about to lift off, pitched about its toe) and front leg at the
    # start of DS (just struck, pitched about its heel), seen from the hip.
    rear_x, rear_z = _rotated_about(g.toe, -p.lift_off_angle, g.toe, g)
    front_x, front_z = _rotated_about(-g.heel, p.strike_angle, -g.heel, g)
    worst = max(math.hypot(p.hip_end_double_support - rear_x, p.hip_height - rear_z),
                math.hypot(p.step_length - p.hip_end - front_x, p.hip_height - front_z),
                # In SS the hip rises by up to hip_rise over the stance ankle (conservative:
                # the highest hip at either end of the SS's hip travel).
                math.hypot(p.hip_start, p.hip_height + p.hip_rise - g.ankle_height),
                math.hypot(p.hip_end, p.hip_height + p.hip_rise - g.ankle_height))
    if worst > limit:
        raise ValueError(f"gait parameter 'step_length' ({p.step_length!r} m) is longer than the "
                         f"legs reach at hip height {p.hip_height!r} m: a hip-ankle distance of "
                         f"{worst:.4f} m exceeds {limit:.4f} m")
