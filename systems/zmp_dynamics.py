"""The multibody ZMP through the floating base's inverse dynamics: one C++ call per sample.

For a walker whose only external forces besides gravity are ground contacts (and pushes), the
unactuated (floating-base) rows of the inverse dynamics ``M vdot + C v - tau_g`` are the
generalized force of the external wrench: ``tau_u = J_u^T F``, with ``F = (tau_B, f)`` the
wrench on the robot at the base body's origin and ``J_u`` the base velocities' Jacobian of that
point. Moved to the world origin (``tau_O = tau_B + p_B x f``), the point of the ground plane
about which ``F`` has no horizontal moment is

``x_zmp = -tau_O,y / f_z``,  ``y_zmp = tau_O,x / f_z``.

This is the multibody formula of DESIGN section 5 (``ZmpCalculator``) rearranged by Newton and
Euler: the rate of the robot's momentum equals gravity plus ``F``. Drake computes the sums
over the bodies in C++ (``CalcInverseDynamics``), so a sample costs a handful of pybind calls
instead of per-body conversions; ``tests/test_zmp_dynamics.py`` checks it against
``zmp_from_accelerations`` to round-off. A planar (sagittal) walker's base has no lateral
rows: its ``y_zmp`` is 0.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces
from pydrake.systems.framework import LeafSystem

__all__ = ["InverseDynamicsZmp"]


class InverseDynamicsZmp(LeafSystem):
    """LeafSystem: the multibody ZMP of ``plant`` from its floating base's inverse dynamics.

    Input ports ``state`` and ``generalized_acceleration`` (the plant's outputs of those names);
    output ``zmp`` (2: world x, y; NaN while the external vertical force is not positive). The
    system keeps its own context of ``plant`` (one ``SetPositionsAndVelocities`` per sample).

    Parameters
    ----------
    plant : MultibodyPlant
        Finalized, gravity along -z, with unactuated base velocities (a walker).

    Raises
    ------
    ValueError
        For a plant without unactuated velocities or with gravity not along -z.
    """

    def __init__(self, plant):
        super().__init__()
        g = np.asarray(plant.gravity_field().gravity_vector())
        if not (g[0] == 0 and g[1] == 0 and g[2] < 0):
            raise ValueError(f"the ZMP needs gravity along -z, got {g.tolist()}")
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        self._base, self._u = _floating_base(plant)
        self._frame = self._base.body_frame()
        self._forces = MultibodyForces(plant)
        self._weight = -g[2] * plant.CalcTotalMass(self._context)
        self._pinv = self._constant_pinv()
        nx = plant.num_positions() + plant.num_velocities()
        self._state = self.DeclareVectorInputPort("state", nx)
        self._vdot = self.DeclareVectorInputPort("generalized_acceleration",
                                                 plant.num_velocities())
        self.DeclareVectorOutputPort("zmp", 2, self._calc)

    def _base_jacobian(self):
        plant = self._plant
        J = plant.CalcJacobianSpatialVelocity(self._context, JacobianWrtVariable.kV,
                                              self._frame, np.zeros(3), plant.world_frame(),
                                              plant.world_frame())
        return J[:, self._u]

    def _constant_pinv(self):
        """``pinv(J_u^T)`` when ``J_u`` does not depend on the configuration (the NAO's
        quaternion joint and the exo's planar one: both are world-aligned), else ``None``."""
        rng = np.random.default_rng(0)
        samples = []
        for _ in range(3):
            q = self._plant.GetPositions(self._context)
            self._plant.SetPositions(self._context, q + rng.uniform(-0.3, 0.3, q.size))
            samples.append(self._base_jacobian())
        self._plant.SetDefaultContext(self._context)
        if all(np.allclose(s, samples[0], atol=1e-12) for s in samples):
            return np.linalg.pinv(samples[0].T)
        return None

    def wrench(self, state, vdot):
        """External wrench on the robot at the world origin, ``(tau_O, f)`` (world frame)."""
        plant, context = self._plant, self._context
        plant.SetPositionsAndVelocities(context, state)
        plant.CalcForceElementsContribution(context, self._forces)  # gravity
        tau_u = plant.CalcInverseDynamics(context, vdot, self._forces)[self._u]
        pinv = self._pinv if self._pinv is not None else np.linalg.pinv(self._base_jacobian().T)
        F = pinv.dot(tau_u)
        p = plant.EvalBodyPoseInWorld(context, self._base).translation()
        # tau_O = tau_B + p x f, written out (np.cross costs more than the rest of a sample).
        f = F[3:]
        cross = np.array([p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2],
                          p[0] * f[1] - p[1] * f[0]])
        return F[:3] + cross, f

    def _calc(self, context, output):
        tau, f = self.wrench(self._state.Eval(context), self._vdot.Eval(context))
        if f[2] <= 1e-9 * self._weight:  # no ground reaction (flight): no ZMP
            output.SetFromVector([np.nan, np.nan])
        else:
            output.SetFromVector([-tau[1] / f[2], tau[0] / f[2]])


def _floating_base(plant):
    """``(base body, its velocity indices)``: the chain of unactuated joints from the world,
    through massless links, to the first body with mass (the NAO's quaternion joint to its
    torso; the exo's prismatic x, prismatic z and pitch joints to its trunk).

    Raises
    ------
    ValueError
        When no unactuated joint leaves the world (a fixed base).
    """
    context = plant.CreateDefaultContext()
    actuated = {int(plant.get_joint_actuator(a).joint().index())
                for a in plant.GetJointActuatorIndices()}
    joints = [plant.get_joint(j) for j in plant.GetJointIndices()]
    body, velocities = plant.world_body(), []
    while True:
        step = next((j for j in joints if j.parent_body().index() == body.index()
                     and int(j.index()) not in actuated and j.num_velocities() > 0), None)
        if step is None:
            break
        velocities.extend(range(step.velocity_start(),
                                step.velocity_start() + step.num_velocities()))
        body = step.child_body()
        if body.CalcSpatialInertiaInBodyFrame(context).get_mass() > 0:
            break
    if not velocities:
        raise ValueError("the inverse-dynamics ZMP needs a floating (unactuated) base")
    return body, np.array(velocities)
