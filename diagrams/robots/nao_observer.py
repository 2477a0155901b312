"""The NAO engine's state estimate from its delayed sensors: Kalman predictors over the delay.

Three estimates, each a :class:`~smclab.systems.delay_predictor.DelayedKalmanPredictor` on
the engine's cycle (C++), selected by :class:`~smclab.diagrams.robots.nao_sensor_options.
Observer`:

- the joints (:func:`joint_predictor`): each joint behind its PD servo, ``J q'' = Kp (u - q) -
  Kd q' + J d``, stepped as the discrete plant steps it (the servo's torque from the state at
  the start of each plant step, then the velocity, then the position), with the load ``d``
  (gravity, contact, the other joints) a random walk of ``observer.load_change`` per cycle.
  ``J`` is the joint's inertia with every other coordinate held, at the walk's first
  posture; ``u`` is the engine's own position reference, the stock servo's command. The
  encoders' quantisation is the measurement noise (a uniform count: ``h^2 / 12``);
- the torso's roll and pitch and the gyro's three rates (:func:`attitude_predictor`): per
  axis an angle whose rate is the gyro's (the torso stays within a few degrees of level),
  the angular acceleration a random walk of ``observer.angular_jerk`` per cycle; yaw's rate
  alone. The accelerometer passes as it arrives;
- the soles' FSRs (:func:`fsr_filter`): a first-order low-pass at ``observer.fsr_cutoff`` Hz,
  the filter of a random walk, from the first reading.
"""

import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

from smclab.planning.nao.ik import LEG_JOINTS
from smclab.systems.delay_predictor import DelayedKalmanPredictor, kalman_gain

__all__ = ["attitude_predictor", "estimated", "fsr_filter", "joint_predictor",
           "kinematic_model", "servo_model"]


def servo_model(kp, kd, inertia, period, plant_step):
    """``(A, B)`` of one joint's ``[q, v, d]`` over a ``period`` of plant steps of
    ``plant_step`` behind the PD servo (module doc), command ``u`` held over the period."""
    steps = max(1, round(period / plant_step))
    h = period / steps
    step = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    # v+ = v + h (Kp (u - q) - Kd v) / J + h d; q+ = q + h v+; d+ = d.
    velocity = np.array([-h * kp / inertia, 1.0 - h * kd / inertia, h])
    step[1] = velocity
    step[0] = [1.0, 0.0, 0.0] + h * velocity
    drive = np.array([h * h * kp / inertia, h * kp / inertia, 0.0])
    A, B = np.eye(3), np.zeros(3)
    for _ in range(steps):
        A, B = step @ A, step @ B + drive
    return A, B


def kinematic_model(period):
    """``A`` of ``[angle, rate, acceleration]`` over ``period``, the acceleration held."""
    return np.array([[1.0, period, period * period / 2], [0.0, 1.0, period], [0.0, 0.0, 1.0]])


def _inertias(plant, names, posture):
    """Each joint's inertia (kg m^2) with every other coordinate held, at ``posture`` (the
    legs' angles in :data:`~smclab.planning.nao.ik.LEG_JOINTS`' order)."""
    context = plant.CreateDefaultContext()
    for name, angle in zip(LEG_JOINTS, posture):
        plant.GetJointByName(name).set_angle(context, angle)
    index = [plant.GetJointByName(name).velocity_start() for name in names]
    return np.diag(plant.CalcMassMatrix(context))[index]


def joint_predictor(plant, names, servo, posture, counts_per_turn, load_change, delay, period,
                    horizon=None):
    """The joints' predictor (module doc): input ``measurement`` (the ``n`` quantised
    positions, ``delay`` cycles old) and ``command`` (the servo's ``n`` position commands);
    output ``estimate``, ``[q (n), v (n)]`` ``horizon`` cycles after the sample (default: now).
    ``servo``: a ``PdServoGains``; ``posture``: the walk's first leg angles, for the
    inertias."""
    n = len(names)
    kp = servo.kp_vector(names)
    kd = np.broadcast_to(np.asarray(servo.kd, float), (n,))
    inertia = _inertias(plant, names, posture)
    A, B = np.zeros((3 * n, 3 * n)), np.zeros((3 * n, n))
    L, C, Z, E = np.zeros((3 * n, n)), np.zeros((n, 3 * n)), np.zeros((3 * n, n)), np.zeros(
        (2 * n, 3 * n))
    step = 2 * math.pi / counts_per_turn
    for j in range(n):
        rows = slice(3 * j, 3 * j + 3)
        A[rows, rows], B[rows, j] = servo_model(kp[j], kd[j], inertia[j], period,
                                                plant.time_step())
        c = np.array([[1.0, 0.0, 0.0]])
        L[rows, j] = kalman_gain(A[rows, rows], c, np.diag([0.0, 0.0, load_change ** 2]),
                                 np.array([[step * step / 12]]))[:, 0]
        C[j, 3 * j] = Z[3 * j, j] = E[j, 3 * j] = E[n + j, 3 * j + 1] = 1.0
    return DelayedKalmanPredictor(A, B, C, L, Z, delay, period, E, horizon)


#: The inertial unit's channels the attitude predictor reads, per axis: ``(angle, rate)``
#: indices in ``[gyro (3), accelerometer (3), roll, pitch]`` (yaw: its rate only).
_AXES = ((6, 0), (7, 1))


def attitude_predictor(angular_jerk, angle_std, gyro_std, delay, period, horizon=None):
    """The inertial unit's predictor (module doc) as a diagram: input ``imu`` (8, ``delay``
    cycles old), output ``imu`` (8: the rates and angles ``horizon`` cycles after the sample,
    default now, the accelerometer as it came)."""
    A1 = kinematic_model(period)
    Q1 = np.diag([0.0, 0.0, angular_jerk ** 2])
    R1 = np.diag([angle_std ** 2, gyro_std ** 2])
    C1 = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    L1 = kalman_gain(A1, C1, Q1, R1)
    Ay = A1[1:, 1:]
    Ly = kalman_gain(Ay, np.array([[1.0, 0.0]]), Q1[1:, 1:], np.array([[gyro_std ** 2]]))
    # States: roll [3], pitch [3], yaw rate [2]; measurements: roll, wx, pitch, wy, wz.
    A, C, L, Z = np.zeros((8, 8)), np.zeros((5, 8)), np.zeros((8, 5)), np.zeros((8, 5))
    for k in range(2):
        rows = slice(3 * k, 3 * k + 3)
        A[rows, rows], C[2 * k:2 * k + 2, rows], L[rows, 2 * k:2 * k + 2] = A1, C1, L1
        Z[3 * k, 2 * k] = Z[3 * k + 1, 2 * k + 1] = 1.0
    A[6:, 6:], C[4, 6], L[6:, 4:5], Z[6, 4] = Ay, 1.0, Ly, 1.0
    select = np.zeros((5, 8))
    for k, (angle, rate) in enumerate(_AXES):
        select[2 * k, angle] = select[2 * k + 1, rate] = 1.0
    select[4, 2] = 1.0
    # Output: gyro (wx, wy, wz), accelerometer (from the measurement), roll, pitch.
    E = np.zeros((8, 8))
    E[0, 1], E[1, 4], E[2, 6], E[6, 0], E[7, 3] = 1.0, 1.0, 1.0, 1.0, 1.0
    builder = DiagramBuilder()
    picked = builder.AddNamedSystem("imu_channels", MatrixGain(select))
    predictor = builder.AddNamedSystem("attitude_predictor", DelayedKalmanPredictor(
        A, np.zeros((8, 0)), C, L, Z, delay, period, E, horizon))
    passed = np.zeros((8, 8))
    passed[3:6, 3:6] = np.eye(3)
    mux = builder.AddNamedSystem("imu_parts", Multiplexer([8, 8]))
    readout = builder.AddNamedSystem("imu_estimate", MatrixGain(np.hstack([np.eye(8), passed])))
    builder.ExportInput(picked.get_input_port(), "imu")
    builder.ConnectInput("imu", mux.get_input_port(1))
    builder.Connect(picked.get_output_port(), predictor.GetInputPort("measurement"))
    builder.Connect(predictor.GetOutputPort("estimate"), mux.get_input_port(0))
    builder.Connect(mux.get_output_port(), readout.get_input_port())
    builder.ExportOutput(readout.get_output_port(), "imu")
    return builder.Build()


def fsr_filter(cutoff, period):
    """The FSRs' low-pass (module doc): input ``measurement`` (8, N), output ``estimate``."""
    gain = 1.0 - math.exp(-2 * math.pi * cutoff * period)
    eye = np.eye(8)
    return DelayedKalmanPredictor(eye, np.zeros((8, 0)), eye, gain * eye, eye, 0, period)


def estimated(builder, system, port, name, command=None):
    """Add ``system`` as ``name``, feed ``port`` (and ``command``) to it, return its output."""
    system = builder.AddNamedSystem(name, system)
    builder.Connect(port, system.get_input_port(0))
    if command is not None:
        builder.Connect(command, system.GetInputPort("command"))
    return system.get_output_port(0)


