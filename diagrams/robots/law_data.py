"""The robot data a law may read (:class:`RobotLawData`): effort limits, apparent joint
inertias and the torques that hold the initial pose, each from the robot's own plant."""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from smclab.diagrams.transmission import TransformerOptions, hold_clamp
from smclab.systems.controllers.tde_sliding_mode import servo_hold_inertia
from smclab.systems.inverse_dynamics import set_body_masses

__all__ = ["RobotLawData"]


class RobotLawData:
    """The law-data part of :class:`~smclab.diagrams.robots.base.Robot` (``ROBOT_DATA``
    names of :mod:`smclab.systems.controllers.registry`)."""

    def effort_limits(self, plant):
        """Per actuator, the torque it can give (N m; ``inf`` where the URDF sets none).

        The URDF's effort limits: what the NAO's servos saturate at, the exo's motors'
        ratings; the arm's joints have none.
        """
        limits = np.array([plant.get_joint_actuator(a).effort_limit()
                           for a in plant.GetJointActuatorIndices()], dtype=float)
        return np.where(limits > 0, limits, np.inf)

    def transformer_options(self):
        """How a torque law drives this robot's servo: its options' ``transformer``, or
        :class:`~smclab.diagrams.transmission.TransformerOptions`' defaults."""
        return getattr(getattr(self, "options", None), "transformer", TransformerOptions())

    def law_clamp(self, plant, plan, terrain, period, masses=None):
        """Per actuator, the torque a law clamps its output at (N m): :meth:`effort_limits`,
        or behind a servo what :meth:`transformer_options` ``law_clamp`` says (``"hold"``:
        :func:`~smclab.diagrams.transmission.hold_clamp` with :meth:`held_inertia`,
        ``"none"``: ``inf``)."""
        limits = self.effort_limits(plant)
        rule = self.transformer_options().law_clamp if self.servo is not None else "effort"
        if rule == "none":
            return np.full(limits.shape, np.inf)
        if rule == "hold":
            joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
            inertia = self.held_inertia(plant, plan, terrain, masses)
            return hold_clamp(limits, inertia, self.servo.kp_vector([j.name() for j in joints]),
                              self.servo.kd, period, plant.time_step())
        return limits

    def held_inertia(self, plant, plan, terrain, masses=None):
        """Each actuated joint's inertia ``M_ii`` (kg m^2) at :meth:`set_initial_state`'s pose
        with every other coordinate held: what a joint accelerates against over one servo
        cycle while the other joints' servos hold them and the stance foot holds the base.
        ``masses``: a scenario's body masses (``{name: kg}``)."""
        context = plant.CreateDefaultContext()
        set_body_masses(plant, context, masses or {})
        self.set_initial_state(plant, context, plan, terrain)
        joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
        return np.diag(plant.CalcMassMatrix(context))[[j.velocity_start() for j in joints]]

    def joint_inertia(self, plant, plan, terrain, period=None, masses=None):
        """Each actuated joint's apparent inertia ``1 / (M^-1)_ii`` (kg m^2) at the initial
        state, as a torque law sees it through this robot's transmission.

        From the plant's own ``CalcMassMatrix`` at :meth:`set_initial_state`'s pose, with every
        other coordinate free (a floating base included): the smallest inertia the joint can
        see in that pose (reflected rotor inertia included). ``M_ii`` itself (everything else
        held) is larger where the joints are coupled: on the arm at ``q = 0`` a diagonal
        ``Abar = 0.5 M_ii`` puts an eigenvalue of ``I - M^-1 Abar`` at -22 (eq. 4 broken),
        ``0.5 / (M^-1)_ii`` keeps them inside (-1, 1) over 200 random poses (worst 0.99).
        With a servo and a ``period``, the servo's pull back to the sampled state over one hold
        loads it (:func:`~smclab.systems.controllers.tde_sliding_mode.servo_hold_inertia`).
        ``masses``: a scenario's body masses (``{name: kg}``).
        """
        context = plant.CreateDefaultContext()
        set_body_masses(plant, context, masses or {})
        self.set_initial_state(plant, context, plan, terrain)
        mobility = np.linalg.inv(plant.CalcMassMatrix(context))
        joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
        inertia = 1.0 / np.diag(mobility)[[j.velocity_start() for j in joints]]
        if self.servo is None or period is None:
            return inertia
        kp = self.servo.kp_vector([j.name() for j in joints])
        return servo_hold_inertia(inertia, kp, self.servo.kd, period)

    def holding_torque(self, plant, plan, terrain, masses=None):
        """The actuator torques that hold :meth:`set_initial_state`'s pose at rest (N m).

        At rest ``M vdot + C v = 0``, so the actuators ``B tau`` and the feet's contact
        wrenches ``J_c^T lambda`` (walkers: every foot of ``feet`` on the ground, wrenches at
        the foot frames) balance gravity: ``B tau + J_c^T lambda = -tau_g``. The least-norm
        ``tau`` of it: ``(Q B)^+ Q (-tau_g)`` with ``Q = I - J_c^T (J_c^T)^+``, the part of
        the generalized forces no contact wrench can give. On a fixed base it is
        ``-tau_g``'s actuated rows. In double support the load's split between the feet is
        open; the least norm picks the one that asks the joints least. ``masses``: a
        scenario's body masses (``{name: kg}``).
        """
        context = plant.CreateDefaultContext()
        set_body_masses(plant, context, masses or {})
        self.set_initial_state(plant, context, plan, terrain)
        load = -plant.CalcGravityGeneralizedForces(context)
        actuation = plant.MakeActuationMatrix()
        if self.feet:
            world = plant.world_frame()
            contact = np.vstack([plant.CalcJacobianSpatialVelocity(
                context, JacobianWrtVariable.kV, plant.GetBodyByName(foot).body_frame(),
                np.zeros(3), world, world) for foot in self.feet]).T
            free = np.eye(plant.num_velocities()) - contact @ np.linalg.pinv(contact)
            actuation, load = free @ actuation, free @ load
        # rcond: Q B is rank-deficient in double support; round-off must not count as rank.
        return np.linalg.lstsq(actuation, load, rcond=1e-10)[0]

    def law_data(self, needs, plant, plan, terrain, period, masses=None):
        """``{name: value}`` of the robot data a law ``needs`` (``ROBOT_DATA`` names), for a
        law running at ``period`` on the robot with the scenario's body ``masses``."""
        data = {}
        if "effort_limits" in needs:
            data["effort_limits"] = self.law_clamp(plant, plan, terrain, period, masses)
        if "joint_inertia" in needs:
            data["joint_inertia"] = self.joint_inertia(plant, plan, terrain, period, masses)
        if "initial_torque" in needs:
            data["initial_torque"] = self.holding_torque(plant, plan, terrain, masses)
        return data
