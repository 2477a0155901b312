"""The CoM's position and rate relative to the support foot, estimated from a robot's sensors.

:class:`ComEstimator` reads a state vector in the plant's layout (a walking engine's state:
the joint encoders' angles and rates and the inertial unit's attitude and gyro in place of the
plant's own) and gives, relative to the support point ``s`` (the feet's sole points under
their ankles, weighted by an input ``support``),

- ``c - s``: the CoM by forward kinematics. The base's position and linear velocity, which a
  walker does not sense, cancel in the difference;
- ``cdot``: the CoM's rate relative to ``s``, a complementary filter on the engine's cycle
  ``h``. The kinematic rate ``v_k = d(c - s)/dt`` (from the joint rates and the gyro) is
  blended with the linear inverted pendulum's prediction from the soles' FSRs' centre of
  pressure ``p`` (``cddot = omega^2 (c - p)``, ``omega^2 = g / z_c``)::

      cdot_k = a (cdot_{k-1} + h omega^2 (c_{k-1} - p_{k-1})) + (1 - a) v_k

  ``a`` = 0 (or no FSR input) is the kinematic rate alone; the pendulum's prediction damps the
  encoders' differencing noise, the kinematic rate keeps the prediction from drifting;
- ``c - p``: the CoM's offset from the FSRs' CoP (0 without FSRs).

The capture point (divergent component of motion) relative to ``s`` is then
``xi = (c - s) + cdot / omega``.
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from smclab.systems.nao_sensors import FSR_POSITIONS

__all__ = ["GRAVITY", "ComEstimator"]

GRAVITY = 9.81


class ComEstimator(LeafSystem):
    """CoM position and rate relative to the support point (module doc), on a cycle.

    Input ports ``state`` (the plant's layout), ``support`` (2: each foot's weight, >= 0) and,
    with ``fsr``, ``fsr`` (8, N: each sole's four FSRs at :data:`~smclab.systems.nao_sensors.
    FSR_POSITIONS`). Output ``com_state`` (6): ``[c - s, cdot, c - p]``, horizontal (m, m/s,
    m), direct feedthrough of the inputs at ``t`` and the estimate of the latest cycle; the
    discrete state ``[cdot, c - p]`` (4) is updated at ``k period``.

    Parameters
    ----------
    plant : MultibodyPlant
        A bare copy of the robot's plant (for its kinematics).
    com_height : float
        The pendulum's height ``z_c`` (m, > 0).
    period : float
        The cycle ``h`` (s, > 0).
    blend : float
        The filter's ``a``, in ``[0, 1)``.
    fsr : bool
        Whether the estimator reads the FSRs (else ``a`` is taken as 0).
    feet : tuple of str
        The feet's bodies, left then right (their frames the FSRs' ankle frames).
    sole_depth : float
        The sole plane below each foot's frame (m).

    Raises
    ------
    ValueError
        ``com_height`` or ``period`` not finite and positive, ``blend`` outside ``[0, 1)``.
    """

    def __init__(self, plant, com_height, period, blend=0.0, fsr=False,
                 feet=("l_ankle", "r_ankle"), sole_depth=0.04511):
        super().__init__()
        for name, value in (("com_height", com_height), ("period", period)):
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if not (np.isfinite(blend) and 0.0 <= blend < 1.0):
            raise ValueError(f"blend must lie in [0, 1), got {blend!r}")
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        self._bodies = [plant.GetBodyByName(name) for name in feet]
        self._omega2 = GRAVITY / float(com_height)
        self._period = float(period)
        self._fsr = bool(fsr)
        self._blend = float(blend) if fsr else 0.0
        self._sole = np.array([0.0, 0.0, -float(sole_depth)])
        # Each sole's FSRs in its foot frame (3 x 4), on the sole plane.
        self._fsr_points = [np.vstack([FSR_POSITIONS[name].T, np.full(4, -sole_depth)])
                            for name in ("l_ankle", "r_ankle")]
        self._out = np.zeros(6)
        self._points = np.zeros((2, 3))
        self._rates = np.zeros((2, 3))
        self._state = self.DeclareVectorInputPort(
            "state", plant.num_positions() + plant.num_velocities())
        self._support = self.DeclareVectorInputPort("support", 2)
        self._fsr_port = self.DeclareVectorInputPort("fsr", 8) if fsr else None
        self._estimate = self.DeclareDiscreteState(4)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        self._output = self.DeclareVectorOutputPort("com_state", BasicVector(6), self._calc)

    def _feet(self):
        """Each foot's sole point under its frame (2, 3) and its velocity (2, 3), the plant
        context holding the state."""
        plant, context = self._plant, self._context
        for k, body in enumerate(self._bodies):
            pose = plant.EvalBodyPoseInWorld(context, body)
            velocity = plant.EvalBodySpatialVelocityInWorld(context, body)
            lever = pose.rotation().multiply(self._sole)
            self._points[k] = pose.translation() + lever
            self._rates[k] = velocity.translational() + np.cross(velocity.rotational(), lever)
        return self._points, self._rates

    def _cop(self, fsr):
        """The FSRs' centre of pressure in the world (2,), ``None`` with no load."""
        forces = np.asarray(fsr).reshape(2, 4)
        total = forces.sum()
        if not total > 0:
            return None
        cop = np.zeros(2)
        for k, body in enumerate(self._bodies):
            points = self._plant.EvalBodyPoseInWorld(self._context, body).multiply(
                self._fsr_points[k])
            cop += points[:2] @ forces[k]
        return cop / total

    def _calc(self, context, output):
        plant, inner = self._plant, self._context
        plant.SetPositionsAndVelocities(inner, self._state.Eval(context))
        weight = np.maximum(self._support.Eval(context), 0.0)
        share = weight / max(weight[0] + weight[1], 1e-9)
        points, rates = self._feet()
        support = share @ points
        com = plant.CalcCenterOfMassPositionInWorld(inner)
        rate = plant.CalcCenterOfMassTranslationalVelocityInWorld(inner) - share @ rates
        out = self._out
        out[:2] = com[:2] - support[:2]
        previous = context.get_discrete_state(self._estimate).get_value()
        out[2:4] = ((1.0 - self._blend) * rate[:2] + self._blend * (
            previous[:2] + self._period * self._omega2 * previous[2:]))
        cop = self._cop(self._fsr_port.Eval(context)) if self._fsr else None
        out[4:] = 0.0 if cop is None else com[:2] - cop
        output.SetFromVector(out)

    def _update(self, context, state):
        value = self._output.Eval(context)
        state.get_mutable_vector(self._estimate).SetFromVector(value[2:])
