"""A throwaway distribution for the plugin test: a law (``toy_p``) and a robot
(``pendulum``, a folder of data) reaching smclab through entry points."""

import dataclasses
from pathlib import Path

import numpy as np

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.registry import Law

#: The ``smclab.robots`` entry point: the pendulum's folder (pendulum.urdf, robot.yaml).
PENDULUM = str(Path(__file__).parent / "pendulum")


@dataclasses.dataclass(frozen=True)
class ToyGains(Gains):
    """``u = kp (q_d - q) + kd (v_d - v)``."""

    kp: float = 20.0
    kd: float = 2.0

    BOUNDS = {"kp": (0.0, 100.0), "kd": (0.0, 10.0)}
    TUNABLE = ("kp", "kd")


class ToyController(JointController):
    """A joint PD written as a third party would: one ``_update``."""

    def __init__(self, num_joints, gains=None, period=1e-3):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, ToyGains)
        self._kp = gains.per_joint("kp", self._n)
        self._kd = gains.per_joint("kd", self._n)

    def _update(self, context, x, x_desired, control_out, internal):
        n = self._n
        error = np.asarray(x_desired) - np.asarray(x)
        control_out[:] = self._kp * error[:n] + self._kd * error[n:]


#: The ``smclab.laws`` entry point.
TOY_LAW = Law("toy_p", ToyController, ToyGains, description="a plugin's joint PD")
