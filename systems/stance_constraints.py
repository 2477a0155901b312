"""The stance constraint of a walker's feet on the ground, for :class:`NominalModel`.

A foot flat on the ground holds its contact frame: ``J_c vdot + Jdot_c v = 0`` on all six rows
of the frame's spatial velocity (angular then translational, world frame), or, for a planar
(sagittal) plant, on the three that can be non-zero (rotation about y, translation along x and
z). A foot rolling on its toe or heel edge (stance codes of :mod:`~smclab.systems.foot_contact`)
constrains only the edge sphere's rolling, two planar rows ``[v_x - r w_y, v_z]`` of the
sphere's centre, and leaves its pitch free. :class:`StanceConstraints` builds those rows for
the feet a stance puts on the ground, finds whether a model is planar, and lays the solved
contact multipliers out as per-foot wrenches.

The solve that uses them (least squares, minimum norm, the KKT system of a foot alone on an
edge) is :class:`smclab.systems.inverse_dynamics.NominalModel`'s, which mixes this class in.
"""

import numpy as np

from smclab.systems.foot_contact import FLAT, stance_code

__all__ = ["StanceConstraints"]

# Rows of a spatial velocity [w; v] that planar (x-z) motion can make non-zero: w_y, v_x, v_z.
_PLANAR_ROWS = slice(1, 6, 2)


class StanceConstraints:
    """Mixin of :class:`~smclab.systems.inverse_dynamics.NominalModel`: the constraint rows of
    the feet on the ground and the layout of their wrenches.

    It holds no state of its own; it reads the model's ``plant`` and ``context``, and
    ``contacts``, ``num_contacts``, ``_frames`` (per foot: the body frame and the flat contact
    point), ``_edges`` (per foot: ``{code: (frame, sphere centre, radius)}``), ``_world``,
    ``_kv``, ``_rows`` (the constraint rows kept per flat foot) and ``_stances`` (the cache of
    stance patterns), all set by ``NominalModel.__init__``.
    """

    def _is_planar(self):
        rng = np.random.default_rng(0)
        nq, nv = self.plant.num_positions(), self.plant.num_velocities()
        q0 = self.plant.GetPositions(self.context)
        try:
            for _ in range(3):
                q = q0 + rng.normal(0.0, 0.5, nq)
                self.plant.SetPositions(self.context, q)
                self.plant.SetPositions(self.context, self.plant.GetPositions(self.context))
                self.plant.SetVelocities(self.context, rng.normal(0.0, 1.0, nv))
                J, bias = self.constraint(np.ones(self.num_contacts, bool))
                off = np.ones(6, bool)
                off[_PLANAR_ROWS] = False
                off = np.tile(off, self.num_contacts)
                scale = max(1.0, np.abs(J).max(), np.abs(bias).max())
                if np.abs(J[off]).max() > 1e-12 * scale or np.abs(bias[off]).max() > 1e-12 * scale:
                    return False
            return True
        finally:
            self.plant.SetDefaultContext(self.context)

    def _foot(self, k):
        frame, offset = self._frames[k]
        plant, ctx, world, kv = self.plant, self.context, self._world, self._kv
        return (plant.CalcJacobianSpatialVelocity(ctx, kv, frame, offset, world, world),
                plant.CalcBiasSpatialAcceleration(ctx, kv, frame, offset, world, world)
                .get_coeffs())

    def constraint(self, stance):
        """Stacked ``(J_c, Jdot_c v)`` of the feet with ``stance[k]`` true (current state).

        All six rows per foot (angular then translational, world frame).
        """
        feet = [self._foot(k) for k, on in enumerate(stance) if on]
        if not feet:
            return np.zeros((0, self.plant.num_velocities())), np.zeros(0)
        return np.vstack([J for J, _ in feet]), np.concatenate([b for _, b in feet])

    def _feet_on(self, stance):
        """``((foot, code), ...)`` of the feet on the ground (a cached lookup)."""
        if stance is None:
            return ()
        # The stance schedule repeats a few patterns: look them up by the raw bytes (cheaper
        # than any elementwise test on a two-entry array).
        stance = np.asarray(stance, dtype=float)
        key = stance.tobytes()
        feet = self._stances.get(key)
        if feet is None:
            feet = tuple((k, stance_code(v)) for k, v in enumerate(stance) if v > 0.5)
            for k, code in feet:
                if code != FLAT and code not in self._edges[k]:
                    raise ValueError(f"stance code {code} for foot {self.contacts[k].body!r}, "
                                     "which has no such edge contact")
            if len(self._stances) < 64:  # a schedule of a few codes; never grow without bound
                self._stances[key] = feet
        return feet

    def _edge(self, k, code):
        """Rows ``[v_x - r w_y, v_z]`` of foot ``k``'s rolling edge sphere, and their bias."""
        frame, centre, radius = self._edges[k][code]
        plant, ctx, world, kv = self.plant, self.context, self._world, self._kv
        J6 = plant.CalcJacobianSpatialVelocity(ctx, kv, frame, centre, world, world)
        b6 = plant.CalcBiasSpatialAcceleration(ctx, kv, frame, centre, world, world).get_coeffs()
        return (np.array([J6[3] - radius * J6[1], J6[5]]),
                np.array([b6[3] - radius * b6[1], b6[5]]))

    def _rows_of(self, k, code):
        if code != FLAT:
            return self._edge(k, code)
        J6, bias6 = self._foot(k)
        return J6[self._rows], bias6[self._rows]

    @staticmethod
    def _wrenches(feet, lam):
        """Per foot on the ground, the wrench ``[torque; force]`` (world frame) on it: a flat
        foot's at its sole frame, an edge's at the sphere's ground point (no torque there)."""
        wrenches, start = np.zeros((len(feet), 6)), 0
        for row, (_, code) in enumerate(feet):
            if code == FLAT:
                wrenches[row, _PLANAR_ROWS] = lam[start:start + 3]
                start += 3
            else:
                wrenches[row, 3], wrenches[row, 5] = lam[start:start + 2]
                start += 2
        return wrenches.ravel()
