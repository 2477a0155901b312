"""The NAO's foot and torso sensors as systems: the eight FSRs and the inertial unit.

Both are stateless: they read the plant at the instant their reader evaluates them, and a
reader samples them on the DCM's 10 ms cycle (a delay of whole cycles after them, and their
noise, are C++ primitives wired by :mod:`smclab.diagrams.robots.nao_sensing`).

- :class:`ForceSensitiveResistors`: four per sole at the positions of the NAO V5
  documentation (:data:`FSR_POSITIONS`, in the ankle frame on the sole plane). Each contact
  point's force along the sole's normal goes to the four FSRs of its sole by the
  minimum-norm split that keeps the point's force and its moments about the sole's x and y
  axes (:func:`fsr_split`); each FSR reads the sum over its sole's points, clamped to
  ``[0, fsr_range]``. Unclamped, each sole's FSRs sum to its normal force and their centre of
  pressure is the contact points' (any number of points per sole). Python, from
  ``contact_results``; its reader calls it once per cycle.
- :func:`inertial_unit`: the torso's gyro (angular velocity in the torso frame), accelerometer
  (proper acceleration of the torso origin in the torso frame, ``R^T (a - g)``) and the
  on-board angle (roll and pitch, ZYX), as one C++ ``SymbolicVectorSystem``.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import SymbolicVectorSystem

__all__ = ["FSR_POSITIONS", "FSR_RANGE", "IMU_SIZE", "ForceSensitiveResistors", "fsr_cop",
           "fsr_split", "inertial_unit", "quaternion_rotation", "rotate"]

#: The FSRs of each sole (x, y in the ankle frame, m; front-left, front-right, rear-left,
#: rear-right), NAO V5 documentation.
FSR_POSITIONS = {
    "l_ankle": np.array([[0.07025, 0.0299], [0.07025, -0.0231], [-0.03025, 0.0299],
                         [-0.02965, -0.0191]]),
    "r_ankle": np.array([[0.07025, 0.0231], [0.07025, -0.0299], [-0.03025, 0.0191],
                         [-0.02965, -0.0299]]),
}
#: An FSR's range (N), NAO V5 documentation ("about 0 to 25 N").
FSR_RANGE = 25.0
#: The inertial unit's output: gyro (3), accelerometer (3), roll and pitch.
IMU_SIZE = 8


def fsr_split(positions):
    """The (4, 3) map from a sole's ``[f, x f, y f]`` (normal force and its moments, ``x, y``
    in the ankle frame) to its four FSRs' forces: the minimum-norm forces with that sum and
    those moments (``pinv`` of ``[1; x_j; y_j]``)."""
    positions = np.asarray(positions, float)
    return np.linalg.pinv(np.vstack([np.ones(len(positions)), positions.T]))


def fsr_cop(forces, positions):
    """Centre of pressure (2,) of FSR ``forces`` (4,) at ``positions`` (4, 2); NaN unloaded."""
    forces = np.asarray(forces, float)
    total = forces.sum()
    return forces @ np.asarray(positions, float) / total if total > 0 else np.full(2, np.nan)


class ForceSensitiveResistors(LeafSystem):
    """The eight FSRs (module doc). Inputs ``contact_results`` and ``plant_state``; output
    ``fsr`` (8, N: the left sole's four in :data:`FSR_POSITIONS`' order, then the right's),
    direct feedthrough.

    Parameters
    ----------
    plant : MultibodyPlant
        A copy of the simulated plant (same bodies), for the soles' poses.
    fsr_range : float
        Each FSR's reading is clamped to ``[0, fsr_range]`` (N).
    """

    def __init__(self, plant, fsr_range=FSR_RANGE):
        super().__init__()
        self._plant, self._context = plant, plant.CreateDefaultContext()
        self._feet = [plant.GetBodyByName(name) for name in FSR_POSITIONS]
        self._slot = {int(body.index()): k for k, body in enumerate(self._feet)}
        self._split = [fsr_split(p) for p in FSR_POSITIONS.values()]
        self._range = float(fsr_range)
        self._results = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self.DeclareVectorOutputPort("fsr", BasicVector(8), self._calc)

    def sole_loads(self, contact_results, plant_state):
        """Per sole (2, 3): ``[f, x f, y f]`` of the contact forces along its normal."""
        self._plant.SetPositionsAndVelocities(self._context, plant_state)
        poses = [self._plant.EvalBodyPoseInWorld(self._context, b) for b in self._feet]
        rotations = [p.rotation().matrix() for p in poses]
        origins = [p.translation() for p in poses]
        loads = np.zeros((2, 3))
        for i in range(contact_results.num_point_pair_contacts()):
            info = contact_results.point_pair_contact_info(i)
            a, b = int(info.bodyA_index()), int(info.bodyB_index())
            if a in self._slot:
                k, force = self._slot[a], -info.contact_force()  # the force acts on B
            elif b in self._slot:
                k, force = self._slot[b], info.contact_force()
            else:
                continue
            R = rotations[k]
            point = R.T @ (info.contact_point() - origins[k])
            normal = float(R[:, 2] @ force)
            loads[k] += normal * point[0], normal * point[1], normal
        return loads[:, [2, 0, 1]]

    def _calc(self, context, output):
        loads = self.sole_loads(self._results.Eval(context), self._state.Eval(context))
        forces = np.concatenate([split @ load for split, load in zip(self._split, loads)])
        output.SetFromVector(np.clip(forces, 0.0, self._range))


def quaternion_rotation(w, x, y, z):
    """The rotation matrix (3, 3, of expressions or floats) of the quaternion ``(w, x, y, z)``
    normalised (a simulated state's is unit to round-off only)."""
    s = 2 / (w * w + x * x + y * y + z * z)
    return np.array([[1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
                     [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
                     [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)]])


def rotate(R, v):
    """``R v`` of symbolic expressions, term by term (numpy's object ``@`` warns on them)."""
    return [sum((R[i, j] * v[j] for j in range(3)), sym.Expression(0.0)) for i in range(3)]


def inertial_unit(plant):
    """The torso's inertial unit as a ``SymbolicVectorSystem`` (module doc).

    Input: the plant's state then its generalized acceleration (``nq + 2 nv``; the torso is
    the floating base: its quaternion ``q[0:4]``, its world angular velocity ``v[0:3]`` and
    its origin's world acceleration ``vdot[3:6]``); output :data:`IMU_SIZE` values
    ``[gyro (3), accelerometer (3), roll, pitch]``.
    """
    nq, nv = plant.num_positions(), plant.num_velocities()
    u = sym.MakeVectorVariable(nq + 2 * nv, "u")
    w, qx, qy, qz = u[:4]
    R = quaternion_rotation(w, qx, qy, qz)
    gravity = plant.gravity_field().gravity_vector()
    gyro = rotate(R.T, u[nq:nq + 3])
    accelerometer = rotate(R.T, [a - g for a, g in zip(u[nq + nv + 3:nq + nv + 6], gravity)])
    roll = sym.atan2(R[2, 1], R[2, 2])
    pitch = sym.asin(sym.min(1.0, sym.max(-1.0, -R[2, 0])))
    return SymbolicVectorSystem(input=u, output=[*gyro, *accelerometer, roll, pitch])

