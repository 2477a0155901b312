"""The nominal model term ``tau_hat`` of the model-based laws (DESIGN section 4).

``NominalModel`` wraps a ``MultibodyPlant`` (the controller's own copy, which may carry deliberate
parameter errors) and its own context, and returns the actuator torques that produce the
requested joint accelerations ``a*``:

- fixed base: ``tau_hat = M a* + C v - tau_g`` (``CalcMassMatrix``, ``CalcBiasTerm``,
  ``CalcGravityGeneralizedForces``);
- floating, unactuated base with feet on the ground: every stance foot is a constraint
  ``J_c vdot + Jdot_c v = 0`` on its contact frame. With the joint accelerations fixed to
  ``a*``, the constraint gives the base accelerations (least squares when two feet over-determine
  them), the unactuated rows of ``M vdot + h = B tau + J_c^T lambda`` give the contact wrenches
  (minimum norm when two feet share the load), and the actuated rows give ``tau``.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

__all__ = ["NominalModel"]


class NominalModel:
    """Inverse dynamics of ``plant`` for the controllers' ``tau_hat``.

    Parameters
    ----------
    plant : MultibodyPlant
        Finalized; its actuators define the order of ``a*`` and of the returned torques.
    contacts : list of (str or Body, array_like), optional
        Walkers: per foot, the body and the contact frame's origin in it (e.g. the middle of
        the sole). ``stance[k]`` then says whether foot ``k`` is held on the ground. Without
        ``contacts`` every velocity must be actuated (a fixed-base robot).

    Raises
    ------
    ValueError
        For a fixed-base model whose velocities are not all actuated.
    """

    def __init__(self, plant, contacts=None):
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        B = plant.MakeActuationMatrix()
        self._B = B
        self._actuated = np.array([int(np.flatnonzero(B[:, k])[0]) for k in range(B.shape[1])])
        self._unactuated = np.setdiff1d(np.arange(plant.num_velocities()), self._actuated)
        self._frames = []
        for body, offset in contacts or ():
            body = plant.GetBodyByName(body) if isinstance(body, str) else body
            self._frames.append((body.body_frame(), np.asarray(offset, float).reshape(3, 1)))
        if not self._frames and self._unactuated.size:
            raise ValueError(f"a fixed-base NominalModel needs every velocity actuated; "
                             f"{self._unactuated.size} are not (give contacts for a walker)")
        self._world = plant.world_frame()
        self._vdot = np.zeros(plant.num_velocities())

    @property
    def num_actuators(self):
        """Length of ``a*`` and of ``tau``."""
        return self._actuated.size

    @property
    def num_contacts(self):
        """Number of feet (entries of ``stance``)."""
        return len(self._frames)

    def set_state(self, plant_state):
        """Load the plant state ``(q, v)`` into the model's context."""
        self.plant.SetPositionsAndVelocities(self.context, plant_state)

    def fixed_base(self, plant_state, a_star):
        """``M a* + C v - tau_g`` in actuator order (every velocity actuated)."""
        self.set_state(plant_state)
        vdot = self._vdot
        vdot[self._actuated] = a_star
        tau = self._dynamics(vdot)
        return tau[self._actuated]

    def _dynamics(self, vdot):
        plant, ctx = self.plant, self.context
        return (plant.CalcMassMatrix(ctx) @ vdot + plant.CalcBiasTerm(ctx)
                - plant.CalcGravityGeneralizedForces(ctx))

    def constraint(self, stance):
        """Stacked ``(J_c, Jdot_c v)`` of the feet with ``stance[k]`` true (current state)."""
        rows, bias = [], []
        for (frame, offset), on in zip(self._frames, stance):
            if on:
                rows.append(self.plant.CalcJacobianSpatialVelocity(
                    self.context, JacobianWrtVariable.kV, frame, offset, self._world,
                    self._world))
                bias.append(self.plant.CalcBiasSpatialAcceleration(
                    self.context, JacobianWrtVariable.kV, frame, offset, self._world,
                    self._world).get_coeffs())
        if not rows:
            return np.zeros((0, self.plant.num_velocities())), np.zeros(0)
        return np.vstack(rows), np.concatenate(bias)

    def solve(self, plant_state, a_star, stance=None):
        """Torques, generalized accelerations and contact wrenches for joint accelerations ``a*``.

        Returns
        -------
        tau : ndarray (num_actuators,)
        vdot : ndarray (nv,)
        wrenches : ndarray (6 per stance foot: torque then force, world frame, at the contact
            frame's origin)
        """
        self.set_state(plant_state)
        plant, ctx = self.plant, self.context
        a_star = np.asarray(a_star, float)
        u, j = self._unactuated, self._actuated
        M = plant.CalcMassMatrix(ctx)
        h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx)
        vdot = np.zeros(plant.num_velocities())
        vdot[j] = a_star
        stance = np.zeros(self.num_contacts, bool) if stance is None else np.asarray(stance) > 0.5
        J, bias = self.constraint(stance)
        if u.size == 0:
            wrenches = np.zeros(0)
        elif J.shape[0] == 0:  # flight: the base moves as the free dynamics dictate
            vdot[u] = -np.linalg.solve(M[np.ix_(u, u)], M[np.ix_(u, j)] @ a_star + h[u])
            wrenches = np.zeros(0)
        else:
            vdot[u] = np.linalg.lstsq(J[:, u], -bias - J[:, j] @ a_star, rcond=None)[0]
            wrenches = np.linalg.lstsq(J[:, u].T, M[u] @ vdot + h[u], rcond=None)[0]
        generalized = M @ vdot + h - (J.T @ wrenches if J.shape[0] else 0.0)
        return generalized[j], vdot, wrenches

    def __call__(self, plant_state, a_star, stance=None):
        """``tau_hat``: fixed base when the model has no contacts, else stance-constrained."""
        if not self._frames:
            return self.fixed_base(plant_state, a_star)
        return self.solve(plant_state, a_star, stance)[0]

