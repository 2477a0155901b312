"""The pieces of the NAO's engine state read from its sensors: the encoders' joint state in
the plant's layout (a coupled joint reads its driving motor's encoder), the attitude from the
inertial unit with the plant's heading, the base's differenced velocity, held noise draws and
a sensor chain as one diagram. :class:`~smclab.diagrams.robots.nao_sensing.SensedReference`
wires them.
"""

import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, SymbolicVectorSystem

from smclab.diagrams.sensors import add_sensors, held_samples
from smclab.systems.nao_sensors import IMU_SIZE, quaternion_rotation, rotate

__all__ = ["differenced_base", "engine_state", "held_noise", "sensor_chain"]


def held_noise(builder, name, stds, seed, stream, period, duration):
    """Gaussian draws scaled by ``stds``, one per tick of ``period`` (:func:`held_samples`)."""
    ticks = int(math.ceil(duration / period)) + 2
    draws = np.random.default_rng([seed, 3, stream]).standard_normal((ticks, len(stds)))
    return held_samples(builder, name, draws * np.asarray(stds, float), period)


def sensor_chain(size, models, seed, period, duration):
    """``models`` (:mod:`~smclab.diagrams.sensors`' joint-state models) on a vector of
    ``size`` as one diagram (input and output ports of that size)."""
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("input", MatrixGain(np.eye(size)))
    builder.ExportInput(source.get_input_port(), "input")
    builder.ExportOutput(add_sensors(builder, source.get_output_port(), models, seed=seed,
                                     period=period, duration=duration), "output")
    return builder.Build()


#: A joint without a motor of its own reads the encoder of the one that drives it.
_COUPLED = {"RHipYawPitch": "LHipYawPitch"}


def engine_state(plant, joints, with_imu):
    """The engine state (module doc) as a ``SymbolicVectorSystem`` of ``[plant state, joint
    encoders (2 n), inertial unit (IMU_SIZE, if with_imu)]``."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    n = len(joints)
    u = sym.MakeVectorVariable(nq + nv + 2 * n + (IMU_SIZE if with_imu else 0), "u")
    x, encoder, imu = u[:nq + nv], u[nq + nv:nq + nv + 2 * n], u[nq + nv + 2 * n:]
    out = [sym.Expression(value) for value in x]
    column = {name: k for k, name in enumerate(joints)}
    coupled = [(other, source) for other, source in _COUPLED.items()
               if plant.HasJointNamed(other) and other not in column and source in column]
    for name, source in [*((j, j) for j in joints), *coupled]:
        joint = plant.GetJointByName(name)
        out[joint.position_start()] = sym.Expression(encoder[column[source]])
        out[nq + joint.velocity_start()] = sym.Expression(encoder[n + column[source]])
    if with_imu:
        w, qx, qy, qz = x[:4]
        yaw = sym.atan2(2 * (w * qz + qx * qy), w * w + qx * qx - qy * qy - qz * qz)
        half = [0.5 * imu[6], 0.5 * imu[7], 0.5 * yaw]
        (cr, cp, cy), (sr, sp, sy) = [sym.cos(a) for a in half], [sym.sin(a) for a in half]
        quaternion = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                      cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
        rates = rotate(quaternion_rotation(*quaternion), imu[:3])
        out[:4], out[nq:nq + 3] = quaternion, list(rates)
    return SymbolicVectorSystem(input=u, output=out)


def differenced_base(plant, period):
    """The plant's state with the base's linear velocity replaced by the backward difference
    of its position over ``period`` (zero at the first tick), a discrete
    ``SymbolicVectorSystem``: the odometry that goes with encoders' differenced rates."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    x = sym.MakeVectorVariable(nq + nv, "x")
    last, seen = sym.MakeVectorVariable(3, "last"), sym.MakeVectorVariable(1, "seen")[0]
    out = [sym.Expression(value) for value in x]
    out[nq + 3:nq + 6] = [seen * (x[4 + i] - last[i]) / period for i in range(3)]
    return SymbolicVectorSystem(state=[*last, seen], input=x, dynamics=[*x[4:7], 1.0],
                                output=out, time_period=period)
