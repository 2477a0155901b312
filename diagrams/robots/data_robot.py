"""A fixed-base arm described by its data alone: its folder's URDF and ``robot.yaml``."""

import numpy as np

from smclab.diagrams.robots.base import Plan, Robot
from smclab.models.plants import make_fixed_base_plant
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.references import SinusoidReference

__all__ = ["DataRobot"]


class DataRobot(Robot):
    """A robot folder with no Python: its URDF's root welded to the world, direct joint
    torque, gravity, the URDF's effort limits, the reference and periods of ``robot.yaml``.

    Any registered law runs on it; the model-based laws take the fixed-base nominal model of
    the URDF. No disturbance unless a scenario gives one (``SineTorque``, ``MultiSineTorque``).
    """

    def __init__(self, options=None, *, name=None, data=None, folder=None):
        super().__init__(options, name=name, data=data, folder=folder)
        if not self.data.urdf:
            raise ValueError(f"robot {self.name!r}: robot.yaml names no urdf")
        self.urdf = folder / self.data.urdf
        if not self.urdf.is_file():
            raise ValueError(f"robot {self.name!r}: {self.urdf} does not exist")
        self.period = self.data.period
        self.plant_time_step = self.data.plant_time_step
        self.default_duration = self.data.duration

    def add_plant(self, builder, scenario, seed, time_step):
        return make_fixed_base_plant(self.urdf, time_step, builder), None

    def kinematics_plant(self):
        return make_fixed_base_plant(self.urdf, 0.0)

    def nominal_model(self):
        return NominalModel(make_fixed_base_plant(self.urdf, 0.0))

    def plan(self, scenario, duration, terrain):
        sines = self.data.reference
        return Plan(make_reference=lambda: SinusoidReference(
            sines.amplitude, sines.frequency, sines.phase, sines.offset or None))

    def initial_positions(self):
        """``q(0)``: ``robot.yaml``'s, or the reference's ``q_d(0)``."""
        if self.data.initial_positions:
            return np.array(self.data.initial_positions, dtype=float)
        sines = self.data.reference
        offset = np.array(sines.offset or np.zeros(len(sines.amplitude)), dtype=float)
        return offset + np.array(sines.amplitude) * np.sin(np.array(sines.phase))

    def set_initial_state(self, plant, plant_context, plan, terrain):
        plant.SetPositions(plant_context, self.initial_positions())
        plant.SetVelocities(plant_context, np.zeros(plant.num_velocities()))
