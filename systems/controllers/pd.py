"""Nominal-model-plus-PD baseline: ``u = tau_hat(x, a_d, stance) + Kp (q_d - q) + Kd (v_d - v)``.

The feed-forward ``tau_hat`` is a :class:`~smclab.systems.inverse_dynamics.NominalModel`
evaluated at the desired joint accelerations (stance-constrained for a walker); without a model
the law is a plain joint PD.
"""

import dataclasses

import numpy as np

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains

__all__ = ["PdController", "PdGains"]


@dataclasses.dataclass(frozen=True)
class PdGains(Gains):
    """Joint PD gains (scalars or per-joint arrays).

    The scalar defaults suit the exo walker's hips and knees (about 90 kg walker, the nominal
    model carrying the dynamics); the exo's description (``smclab.diagrams.robots.exo.Exo``)
    softens the ankles.
    """

    kp: float | np.ndarray = 900.0   # N m / rad
    kd: float | np.ndarray = 60.0    # N m s / rad

    BOUNDS = {"kp": (0.0, 5000.0), "kd": (0.0, 500.0)}
    TUNABLE = ("kp", "kd")


class PdController(JointController):
    """PD on the joints plus a nominal-model feed-forward.

    Ports per :class:`~smclab.systems.controllers.base.JointController`; with a ``model`` also
    ``plant_state`` (the full plant state) and, for a walker model, ``stance`` (one entry per
    foot, > 0.5 = on the ground, from the gait plan).

    Parameters
    ----------
    num_joints : int
    gains : PdGains
    period : float
        Update period (s).
    model : NominalModel, optional
        Feed-forward ``tau_hat(plant_state, a_d, stance)``.
    """

    def __init__(self, num_joints, gains=None, period=1e-3, model=None):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, PdGains)
        self._kp = gains.per_joint("kp", self._n)
        self._kd = gains.per_joint("kd", self._n)
        self._model = model
        if model is not None:
            if model.num_actuators != self._n:
                raise ValueError(f"model has {model.num_actuators} actuators, the controller "
                                 f"{self._n} joints")
            plant = model.plant
            self._plant_state = self.DeclareVectorInputPort(
                "plant_state", plant.num_positions() + plant.num_velocities())
            self._stance = (self.DeclareVectorInputPort("stance", model.num_contacts)
                            if model.num_contacts else None)

    def _update(self, context, x, x_desired, control_out, internal):
        n = self._n
        error = x_desired - x  # (q_d - q, v_d - v): one subtraction for both
        u = self._kp * error[:n] + self._kd * error[n:]
        if self._model is not None:
            a_d = self._desired_acceleration_port.Eval(context)
            stance = self._stance.Eval(context) if self._stance is not None else None
            u += self._model(self._plant_state.Eval(context), a_d, stance)
        control_out[:] = u
