"""The NAO's whole-body model for the walk planner: the true CoM of leg postures under a level
torso, and the multibody ZMP of a planned motion (Kajita 2003, section 4).
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from smclab.models import configure_parser, model_url
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.preview import GRAVITY

__all__ = ["ComModel"]


class ComModel:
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
