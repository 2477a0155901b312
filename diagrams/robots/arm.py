"""The arm paper's 3-DOF planar manipulator (RISE vs twisting) as a robot description."""

import numpy as np

from smclab.diagrams.disturbance import SineTorque
from smclab.diagrams.robots.base import Plan, Robot
from smclab.models.plants import make_arm_plant
from smclab.systems.disturbances import arm_paper_disturbance
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.references import arm_paper_reference

__all__ = ["Arm"]


class Arm(Robot):
    """``arm3.urdf``, base welded, direct joint torque; ``q(0) = v(0) = 0``.

    Sampling: the controller and the log run at 1 ms, and the discrete plant steps at 1 ms
    (one plant step per control tick, each integrating the held torque). Disturbance sizing:
    a percentage of the paper's ``tau_d = [0.2 sin 2t, 0.1 cos 2t, 0.1 sin t]`` (100 % by
    default, as in the paper).

    Default gains per law: ``models/arm/robot.yaml``.
    """

    name = "arm"
    period = 1e-3
    plant_time_step = 1e-3
    default_duration = 10.0
    default_disturbance = 100.0

    def add_plant(self, builder, scenario, seed, time_step):
        return make_arm_plant(time_step, builder), None

    def kinematics_plant(self):
        return make_arm_plant(0.0)

    def nominal_model(self):
        return NominalModel(make_arm_plant(0.0))

    def plan(self, scenario, duration, terrain):
        return Plan(make_reference=arm_paper_reference)

    def set_initial_state(self, plant, plant_context, plan, terrain):
        plant.SetPositionsAndVelocities(plant_context, np.zeros(plant.num_multibody_states()))

    def disturbance_at(self, percent, plan_name, plan, model):
        if not percent:
            return None
        paper = arm_paper_disturbance(percent / 100.0)
        return SineTorque(amplitude=paper.amplitudes[0].tolist(),
                          frequency=paper.frequencies[0].tolist(), phase=paper.phases[0].tolist())
