"""A planned exo walk (:class:`GaitPlan`): its curves, joint references, stance and ZMP.

:func:`~smclab.planning.exo.gait.plan_gait` makes it; its methods read the task-space curves,
the stance codes, the support edges and the desired ZMP at any time.
"""

import dataclasses
import math

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.exo.foot_path import _edge_contact_x
from smclab.planning.exo.gait_parameters import GaitParameters
from smclab.planning.exo.leg_ik import planar_leg_ik
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.systems.foot_contact import FLAT, HEEL, OFF, TOE

__all__ = ["FOOT_Y", "JOINT_NAMES", "GaitPlan"]

JOINT_NAMES = ("left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle")
FOOT_Y = {"left": 0.09, "right": -0.09}  # exo7.urdf: hips 0.09 m either side of the trunk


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
