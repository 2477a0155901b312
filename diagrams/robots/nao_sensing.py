"""The NAO's sensors between its plant and its walking engine: FSRs, inertial unit, encoders.

:class:`SensedReference` wraps the walking engine (input ``plant_state``) so that it reads
the sensors (or :mod:`~smclab.diagrams.robots.nao_observer`'s estimates) instead of the
plant. Its ``plant_state`` input is the plant's; the engine gets the *engine state*, with

- the joints' positions and velocities from the joint encoders (:class:`~smclab.diagrams.
  sensors.EncoderQuantisation`, velocity by differencing on the engine's cycle; the coupled
  hip yaw-pitch pair reads its one motor's encoder);
- the torso's attitude from the inertial unit's roll and pitch with the plant's heading, and
  its angular velocity from the gyro (turned into the world by that attitude);
- the base's position and linear velocity from the plant: the NAO does not sense them (an
  engine's odometry stands in for them). With encoders that difference their angles, the
  base's velocity is its position's backward difference over the same cycle: a true base
  velocity set against joint rates half a cycle old would read the body's rocking on its
  stance foot as CoM motion. With a delay, every part is of the sensors' sample.

The FSRs (``fsr``) go to an engine with an ``fsr`` input. Every sensor reads the plant at the
engine's instants ``k period`` and is delayed by ``delay`` whole cycles (a
:class:`~smclab.diagrams.sensors.SensingDelay`, C++); the noise of each channel is a C++
``TrajectorySource`` of draws from ``numpy.random.default_rng([seed, 3, channel])`` held over
each cycle. Only the FSRs run Python: once per cycle when delayed (their delay's update
reads them), else once per read, which is once per cycle for the grid feedback but every law
tick for the live attitude terms with a ``support_load`` (a law faster than the cycle then
wants ``sensor_delay`` >= 1).
"""


import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    MatrixGain,
    Multiplexer,
    Saturation,
)

from smclab.diagrams.robots.nao_engine_state import (
    differenced_base,
    engine_state,
    held_noise,
    sensor_chain,
)
from smclab.diagrams.robots.nao_observer import (
    attitude_predictor,
    estimated,
    fsr_filter,
    joint_predictor,
)
from smclab.diagrams.robots.nao_sensor_options import Fsr, Imu, Observer, check_sensing
from smclab.diagrams.sensors import (
    SensingDelay,
    add_ports,
    sample_delay,
)
from smclab.systems.nao_sensors import (
    ForceSensitiveResistors,
    inertial_unit,
)

__all__ = ["Fsr", "Imu", "Observer", "SensedReference", "check_sensing"]


class SensedReference(Diagram):
    """The walking engine ``engine`` reading the NAO's sensors (module doc).

    Input ports ``plant_state``, and ``generalized_acceleration`` (with ``imu``) and
    ``contact_results`` (with ``fsr``), the plant's outputs of those names. Output ports
    ``desired_state`` and ``desired_acceleration`` (the engine's), ``engine_state`` (what the
    engine reads as ``plant_state``), ``imu`` (``[gyro, accelerometer, roll, pitch]``, with
    ``imu``) and ``fsr`` (8, N, with ``fsr``), as the engine reads them.

    Parameters
    ----------
    engine : System
        Input ``plant_state`` (and ``fsr``, read if it has one), outputs ``desired_state``
        and ``desired_acceleration``.
    plant : MultibodyPlant
        A copy of the simulated plant.
    joints : sequence of str
        The actuated joints, in the engine's order.
    fsr : Fsr or None
    imu : Imu or None
    encoders : EncoderQuantisation or None
        ``None``: the plant's joint state.
    delay : int
        Cycles between a sample and its reading.
    period : float
        The engine's cycle (s).
    seed : int
    duration : float
        The run's (s), for the noise's samples.
    observer : Observer or None
        The engine reads the estimates of :mod:`~smclab.diagrams.robots.nao_observer`
        instead of the readings (``None``: the readings).
    servo : PdServoGains or None
        The joints' servo, for the observer's ``joints``.
    posture : array_like or None
        The walk's first leg angles, for the observer's ``joints``.
    """

    def __init__(self, engine, plant, joints, *, fsr=None, imu=None, encoders=None, delay=0,
                 period=0.01, seed=0, duration=10.0, observer=None, servo=None,
                 posture=None):
        super().__init__()
        check_sensing(fsr, imu, encoders, delay, observer)
        builder = DiagramBuilder()
        nx = plant.num_positions() + plant.num_velocities()
        engine = builder.AddNamedSystem("engine", engine)
        state = builder.AddNamedSystem("plant_state", MatrixGain(np.eye(nx)))
        builder.ExportInput(state.get_input_port(), "plant_state")
        x = state.get_output_port()
        delayed = [SensingDelay(delay)] if delay else []

        def chain(port, models, name):
            if not models:
                return port
            system = builder.AddNamedSystem(name, sensor_chain(port.size(), models, seed,
                                                                period, duration))
            builder.Connect(port, system.get_input_port())
            return system.get_output_port()

        selector = builder.AddNamedSystem("joint_selector", MatrixGain(
            plant.MakeStateSelectorMatrix([plant.GetJointByName(j).index() for j in joints])))
        builder.Connect(x, selector.get_input_port())
        models = ([encoders] if encoders is not None else []) + delayed
        encoder = chain(selector.get_output_port(), models, "encoders")
        if observer is not None and observer.joints:
            n = len(joints)
            positions = builder.AddNamedSystem("encoder_positions", MatrixGain(
                np.hstack([np.eye(n), np.zeros((n, n))])))
            builder.Connect(encoder, positions.get_input_port())
            command = builder.AddNamedSystem("servo_command", MatrixGain(
                np.hstack([np.eye(n), np.zeros((n, n))])))
            builder.Connect(engine.GetOutputPort("desired_state"), command.get_input_port())
            predictor = joint_predictor(plant, joints, servo, posture, encoders.counts_per_turn,
                                        observer.load_change, delay, period,
                                        observer.predict)
            encoder = estimated(builder, predictor, positions.get_output_port(),
                                "joint_observer", command.get_output_port())
        # The rest of the state (the base's pose and velocities) of the same sample, so that
        # the engine never combines a delayed joint angle with a newer base attitude.
        parts = [x, encoder]
        if encoders is not None and encoders.velocity == "difference":
            odometry = builder.AddNamedSystem("odometry", differenced_base(plant, period))
            builder.Connect(x, odometry.get_input_port())
            parts[0] = odometry.get_output_port()
        if delay:
            lagged = builder.AddNamedSystem("state_delay", sample_delay(delay, nx, period))
            builder.Connect(parts[0], lagged.get_input_port())
            parts[0] = lagged.get_output_port()
        if imu is not None:
            unit = builder.AddNamedSystem("inertial_unit", inertial_unit(plant))
            reads = builder.AddNamedSystem("imu_inputs", Multiplexer([nx, plant.num_velocities()]))
            builder.Connect(x, reads.get_input_port(0))
            builder.ExportInput(reads.get_input_port(1), "generalized_acceleration")
            builder.Connect(reads.get_output_port(), unit.get_input_port())
            stds = [imu.gyro_std] * 3 + [imu.accelerometer_std] * 3 + [imu.angle_std] * 2
            readout = add_ports(builder, unit.get_output_port(), held_noise(
                builder, "imu_draws", stds, seed, 0, period, duration), "imu_noise")
            readout = chain(readout, delayed, "imu_delay")
            if observer is not None and observer.attitude:
                readout = estimated(builder, attitude_predictor(
                    observer.angular_jerk, observer.angle_std, observer.gyro_std, delay,
                    period, observer.predict), readout, "attitude_observer")
            parts.append(readout)
            builder.ExportOutput(readout, "imu")
        mux = builder.AddNamedSystem("engine_inputs", Multiplexer([p.size() for p in parts]))
        for k, port in enumerate(parts):
            builder.Connect(port, mux.get_input_port(k))
        estimate = builder.AddNamedSystem("engine_state", engine_state(
            plant, joints, imu is not None))
        builder.Connect(mux.get_output_port(), estimate.get_input_port())
        builder.Connect(estimate.get_output_port(), engine.GetInputPort("plant_state"))
        builder.ExportOutput(estimate.get_output_port(), "engine_state")
        if fsr is not None:
            feet = builder.AddNamedSystem("fsr", ForceSensitiveResistors(plant, fsr.fsr_range))
            builder.ExportInput(feet.GetInputPort("contact_results"), "contact_results")
            builder.Connect(x, feet.GetInputPort("plant_state"))
            readout = add_ports(builder, feet.get_output_port(), held_noise(
                builder, "fsr_draws", [fsr.std] * 8, seed, 1, period, duration), "fsr_noise")
            clamp = builder.AddNamedSystem("fsr_range", Saturation(
                np.zeros(8), np.full(8, fsr.fsr_range)))
            builder.Connect(readout, clamp.get_input_port())
            readout = chain(clamp.get_output_port(), delayed, "fsr_delay")
            if observer is not None and observer.fsr_cutoff is not None:
                readout = estimated(builder, fsr_filter(observer.fsr_cutoff, period), readout,
                                    "fsr_observer")
            if engine.HasInputPort("fsr"):
                builder.Connect(readout, engine.GetInputPort("fsr"))
            builder.ExportOutput(readout, "fsr")
        for name in ("desired_state", "desired_acceleration"):
            builder.ExportOutput(engine.GetOutputPort(name), name)
        builder.BuildInto(self)
