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

import dataclasses
import math

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.exo.foot_path import _edge_contact_x, _Foot, _footholds, _rotated_about
from smclab.planning.exo.gait_parameters import GaitParameters
from smclab.planning.exo.leg_ik import EXO7_LEG, planar_leg_ik
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.systems.foot_contact import FLAT, HEEL, OFF, TOE

__all__ = ["GaitParameters", "GaitPlan", "plan_gait"]

JOINT_NAMES = ("left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle")
FOOT_Y = {"left": 0.09, "right": -0.09}  # exo7.urdf: hips 0.09 m either side of the trunk
REACH_MARGIN = 0.005  # m: the knee never straightens completely (a singular IK)


@dataclasses.dataclass
class GaitPlan:
    """A planned walk: task-space curves, joint references, stance schedule and ``zmp_des``.

    Attributes
    ----------
    parameters : GaitParameters
    torso : TorsoTrajectory
    trajectory : PiecewisePolynomial
        Joint positions (6 x 1), ``JOINT_NAMES`` order; ``derivative(1)``, ``derivative(2)`` give
        ``v_d`` and ``a_d``.
    joint_names : tuple of str
    switch_times : ndarray
        Times of every phase switch (SS/DS boundaries).
    duration : float
        End of the plan (standing still from ``parameters.walking_time`` on).
    footholds : dict
        ``{"left": [x, ...], "right": [x, ...]}``, the planned ankle x of every foothold.
    hip_x : PiecewisePolynomial
        The hip's x (clamped C2 cubic spline through the gait's knots).
    feet : dict
        Per foot, its piecewise pose (flat, toe-off, swing, heel-down phases).
    geometry : LegGeometry
    single_support_starts : tuple of float
        Start of every single support (each lasts ``parameters.single_support``).
    """

    parameters: GaitParameters
    torso: TorsoTrajectory
    trajectory: PiecewisePolynomial
    joint_names: tuple
    switch_times: np.ndarray
    duration: float
    footholds: dict
    hip_x: PiecewisePolynomial
    feet: dict
    geometry: object
    single_support_starts: tuple = ()

    def hip(self, t):
        """Hip ``(x, z)`` at ``t`` (shape ``t.shape + (2,)``) and its velocity."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tc = np.clip(t, self.hip_x.start_time(), self.hip_x.end_time())
        x = self.hip_x.vector_values(tc)[0]
        xd = self.hip_x.derivative(1).vector_values(tc)[0]
        xd[(t < self.hip_x.start_time()) | (t > self.hip_x.end_time())] = 0.0
        z, zd, _ = self.hip_height(t)
        return np.stack([x, z], axis=-1), np.stack([xd, zd], axis=-1)

    def hip_height(self, t):
        """Hip height, its rate and acceleration at ``t``: ``hip_height`` plus
        ``hip_rise sin^4(pi s)`` over each single support (``s`` its fraction)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        p = self.parameters
        z, zd, zdd = np.full(t.shape, p.hip_height), np.zeros(t.shape), np.zeros(t.shape)
        if p.hip_rise == 0:
            return z, zd, zdd
        for start in self.single_support_starts:
            T = p.single_support
            inside = (t > start) & (t < start + T)
            w = math.pi / T
            S, C = np.sin(w * (t[inside] - start)), np.cos(w * (t[inside] - start))
            z[inside] += p.hip_rise * S ** 4
            zd[inside] = p.hip_rise * 4 * S ** 3 * C * w
            zdd[inside] = p.hip_rise * (12 * S ** 2 * C ** 2 - 4 * S ** 4) * w * w
        return z, zd, zdd

    def task(self, t):
        """Task-space curves at ``t``: hip, trunk pitch, each foot's ankle and pitch."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        hip, _ = self.hip(t)
        out = {"hip": hip, "theta": self.torso(t)[0]}
        for side, foot in self.feet.items():
            ankle, psi, heel_on, toe_on = foot.pose(t)
            out[f"{side}_ankle"], out[f"{side}_psi"] = ankle, psi
            out[f"{side}_heel_on"], out[f"{side}_toe_on"] = heel_on, toe_on
        return out

    def joint_positions(self, t):
        """Joint angles from the IK of the task curves at ``t`` (N x 6), no interpolation."""
        task = self.task(t)
        legs = [planar_leg_ik(task["hip"], task[f"{side}_ankle"], task["theta"],
                              task[f"{side}_psi"], self.geometry) for side in ("left", "right")]
        return np.concatenate(legs, axis=-1)

    def stance(self, t):
        """How each foot is on the ground per the plan, ``(N, 2)`` stance codes
        ``[left, right]`` (:mod:`smclab.systems.foot_contact`): 0 in the air, 1 flat, 2 on the
        toe (toe-off), 3 on the heel (heel strike)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        codes = []
        for side in ("left", "right"):
            heel, toe = self.feet[side].pose(t)[2:]
            codes.append(np.select([heel & toe, toe, heel], [FLAT, TOE, HEEL], OFF))
        return np.stack(codes, axis=-1)

    def support_edges(self, t):
        """Planned edge contact points at times ``t``: the heel and toe of the left foot, then
        of the right.

        Returns
        -------
        x : ndarray, shape (N, 4)
            World x of each edge's ground point.
        y : ndarray, shape (4,)
            World y of each edge (its foot's).
        on : ndarray of bool, shape (N, 4)
            Whether the edge is on the ground per the plan.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        g, xs, ys, ons = self.geometry, [], [], []
        for side in ("left", "right"):
            ankle, psi, heel_on, toe_on = self.feet[side].pose(t)
            for lever, on in ((-g.heel, heel_on), (g.toe, toe_on)):
                xs.append(_edge_contact_x(ankle[:, 0], psi, lever, g))
                ys.append(FOOT_Y[side])
                ons.append(on)
        return np.stack(xs, axis=-1), np.array(ys), np.stack(ons, axis=-1)

    def support_points(self, t):
        """Planned ground contact points ``(x, y)`` at one time ``t`` (list of pairs)."""
        x, y, on = self.support_edges([t])
        return [(x[0, i], float(y[i])) for i in np.flatnonzero(on[0])]

    def zmp_desired(self, t):
        """``zmp_des``: middle of the planned support polygon, ``(N, 2)`` world x-y.

        Raises
        ------
        ValueError
            If the plan has no foot on the ground at some time of ``t``.
        """
        x, y, on = self.support_edges(t)
        if not np.all(np.any(on, axis=1)):
            raise ValueError("the plan has no support point at some of the times asked for")
        y = np.broadcast_to(y, x.shape)
        lower = [np.where(on, c, np.inf).min(axis=1) for c in (x, y)]
        upper = [np.where(on, c, -np.inf).max(axis=1) for c in (x, y)]
        return 0.5 * (np.column_stack(lower) + np.column_stack(upper))

    def stance_trajectory(self, sample_period=1e-3):
        """The stance codes as a zero-order-hold ``PiecewisePolynomial`` (2 x 1)."""
        t = np.arange(0.0, self.duration + sample_period, sample_period)
        return PiecewisePolynomial.ZeroOrderHold(t, self.stance(t).T.astype(float))

    def plant_motion(self, t):
        """Planned plant positions, velocities and accelerations at ``t`` (each N x 9).

        Columns: base ``(x, z, pitch)`` then the six joints, the order of ``exo7.urdf``.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        hip, hip_v = self.hip(t)
        inside = (t >= self.hip_x.start_time()) & (t <= self.hip_x.end_time())
        dd = self.hip_x.derivative(2)
        hip_a = np.array([dd.value(s)[0, 0] for s in np.clip(t, self.hip_x.start_time(),
                                                              self.hip_x.end_time())]) * inside
        theta = self.torso(t)
        d1, d2 = self.trajectory.derivative(1), self.trajectory.derivative(2)
        q = np.array([self.trajectory.value(s).ravel() for s in t])
        v = np.array([d1.value(s).ravel() for s in t])
        a = np.array([d2.value(s).ravel() for s in t])
        hip_z_a = self.hip_height(t)[2]
        return (np.column_stack([hip[:, 0], hip[:, 1], theta[0], q]),
                np.column_stack([hip_v[:, 0], hip_v[:, 1], theta[1], v]),
                np.column_stack([hip_a, hip_z_a, theta[2], a]))

    def initial_positions(self):
        """Plant positions at ``t = 0``: base ``(x, z, pitch)`` then the six joints."""
        hip, _ = self.hip([0.0])
        theta = self.torso(0.0)[0]
        return np.concatenate([[hip[0, 0], hip[0, 1], float(theta)],
                               self.trajectory.value(0.0).ravel()])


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
