"""The stock NAO servo ``tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`` and its inverse, the
torque-to-position transformer (DESIGN section 3)."""

import numpy as np
import pytest

from smclab.systems.actuators import PdServo, PdServoGains, TorqueToPositionTransformer


def _output(servo, command, q, v):
    context = servo.CreateDefaultContext()
    servo.GetInputPort("command").FixValue(context, command)
    servo.GetInputPort("state").FixValue(context, np.concatenate([q, v]))
    return servo.GetOutputPort("control").Eval(context)


def test_servo_torque_equals_the_formula_for_a_fixed_context():
    kp, kd = np.array([300.0, 120.0, 50.0]), np.array([1.5, 1.0, 0.5])
    limits = np.array([3.348, 3.023, 1.0])
    servo = PdServo(kp, kd, limits)
    command = np.array([0.10, -0.20, 0.30])
    q = np.array([0.095, -0.19, 0.0])
    v = np.array([0.4, -1.0, 0.2])
    expected = np.array([
        300.0 * 0.005 - 1.5 * 0.4,  # 0.9: linear
        120.0 * -0.01 - 1.0 * -1.0,  # -0.2: linear
        1.0,  # 50 * 0.3 - 0.1 = 14.9, saturated at +1
    ])
    np.testing.assert_allclose(_output(servo, command, q, v), expected, atol=1e-12)
    np.testing.assert_allclose(servo.torque(command, q, v), expected, atol=1e-12)


def test_servo_saturates_symmetrically():
    servo = PdServo(300.0, 1.5, [2.0, 2.0])
    out = _output(servo, [1.0, -1.0], [0.0, 0.0], [0.0, 0.0])
    np.testing.assert_allclose(out, [2.0, -2.0])


def test_servo_has_no_python_in_its_diagram():
    servo = PdServo(300.0, 1.5, [3.0] * 11)
    names = {type(system).__name__ for system in servo.GetSystems()}
    assert names == {"Multiplexer", "MatrixGain", "Saturation"}


@pytest.mark.parametrize("kwargs,culprit", [
    ({"kp": -1.0, "kd": 1.0, "effort_limits": [1.0]}, "kp"),
    ({"kp": 1.0, "kd": float("nan"), "effort_limits": [1.0]}, "kd"),
    ({"kp": 1.0, "kd": 1.0, "effort_limits": [0.0]}, "effort_limits"),
    ({"kp": [1.0, 2.0], "kd": 1.0, "effort_limits": [1.0, 1.0, 1.0]}, "kp"),
])
def test_bad_servo_parameters_raise_naming_them(kwargs, culprit):
    with pytest.raises(ValueError, match=culprit):
        PdServo(**kwargs)


def test_gains_defaults_vector_round_trip_and_ankle_pitch_gain():
    gains = PdServoGains()
    assert (gains.kp, gains.kd, gains.kp_ankle_pitch) == (300.0, 1.5, 100.0)
    assert PdServoGains.from_vector(gains.to_vector()) == gains
    kp = gains.kp_vector(["LHipRoll", "LAnklePitch", "RAnkleRoll", "RAnklePitch"])
    np.testing.assert_array_equal(kp, [300.0, 100.0, 300.0, 100.0])
    with pytest.raises(ValueError, match="kp_ankle_pitch"):
        PdServoGains(kp_ankle_pitch=0.0)


# --- TorqueToPositionTransformer -------------------------------------------------------------

KP, KD = 300.0, 1.5
HOLD, STEP = 0.01, 1e-3


def _command(transformer, torque, q, v):
    context = transformer.CreateDefaultContext()
    transformer.GetInputPort("torque").FixValue(context, torque)
    transformer.GetInputPort("state").FixValue(context, np.concatenate([q, v]))
    return transformer.GetOutputPort("position_command").Eval(context)


def test_transformer_inverts_the_servo_through_the_ports():
    rng = np.random.default_rng(11)
    n = 11
    kp, kd = rng.uniform(50.0, 400.0, n), rng.uniform(0.0, 3.0, n)
    limits = np.full(n, 1e3)
    servo, transformer = PdServo(kp, kd, limits), TorqueToPositionTransformer(kp, kd)
    assert {type(s).__name__ for s in transformer.GetSystems()} == {"Multiplexer",
                                                                     "MatrixGain"}
    for _ in range(20):
        tau = rng.uniform(-3.0, 3.0, n)
        q, v = rng.uniform(-1.0, 1.0, n), rng.normal(0.0, 3.0, n)
        command = _command(transformer, tau, q, v)
        np.testing.assert_allclose(command, transformer.position_command(tau, q, v),
                                   rtol=1e-15, atol=1e-15)
        np.testing.assert_allclose(_output(servo, command, q, v), tau, rtol=1e-12, atol=1e-12)


def test_transformer_with_scalar_gains_needs_num_joints():
    transformer = TorqueToPositionTransformer(100.0, 2.0, num_joints=2)
    np.testing.assert_allclose(_command(transformer, [1.0, -2.0], [0.1, 0.2], [0.5, 0.0]),
                               [0.1 + (1.0 + 1.0) / 100, 0.2 - 2.0 / 100])


@pytest.mark.parametrize("kwargs,culprit", [
    ({"kp": 0.0, "kd": 1.0, "num_joints": 1}, "kp"),
    ({"kp": 1.0, "kd": -1.0, "num_joints": 1}, "kd"),
    ({"kp": float("inf"), "kd": 1.0, "num_joints": 1}, "kp"),
    ({"kp": [1.0, 2.0], "kd": [1.0, 1.0, 1.0]}, "kp"),
    ({"kp": 1.0, "kd": 1.0}, "num_joints"),
    ({"kp": [1.0, 2.0], "kd": 1.0, "num_joints": 3}, "kp"),
    ({"kp": 1.0, "kd": 1.0, "num_joints": 0}, "num_joints"),
])
def test_bad_transformer_gains_raise_naming_them(kwargs, culprit):
    with pytest.raises(ValueError, match=culprit):
        TorqueToPositionTransformer(**kwargs)


def held_loop(inertia, v0, torque, duration=0.1, ramp=False, gravity=True):
    """1-DOF pendulum (1 ms SAP-free discrete plant) driven by ``PdServo`` at the plant step,
    its command ``transformer(tau_M, x_k)`` with ``tau_M`` and the joint state ``x_k`` held
    by ``ZeroOrderHold(HOLD)`` (``ramp``: the transformer's ``hold_period`` option; without
    ``gravity``, a free rotor). Logs at the plant step: servo torque, the state the servo
    reads, the held state and the held ``tau_M``."""
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import RevoluteJoint, RotationalInertia, SpatialInertia
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, ZeroOrderHold

    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(STEP))
    mass, arm = 0.5, 0.1  # kg, m: CoM below the pivot
    central = inertia - mass * arm**2
    link = plant.AddRigidBody("link", SpatialInertia.MakeFromCentralInertia(
        mass, [0.0, 0.0, -arm], RotationalInertia(central, central, 1e-4)))
    pivot = plant.AddJoint(RevoluteJoint("pivot", plant.world_frame(), link.body_frame(),
                                         [0.0, 1.0, 0.0]))
    plant.AddJointActuator("pivot", pivot)
    if not gravity:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    servo = builder.AddSystem(PdServo(KP, KD, [1e6]))  # limits large: never saturates
    options = {"hold_period": HOLD, "plant_step": STEP} if ramp else {}
    transformer = builder.AddSystem(TorqueToPositionTransformer(KP, KD, num_joints=1,
                                                                **options))
    hold_state = builder.AddSystem(ZeroOrderHold(HOLD, 2))
    hold_torque = builder.AddSystem(ZeroOrderHold(HOLD, 1))
    source = builder.AddSystem(torque)
    builder.Connect(plant.get_state_output_port(), hold_state.get_input_port())
    builder.Connect(source.get_output_port(0), hold_torque.get_input_port())
    builder.Connect(hold_torque.get_output_port(), transformer.GetInputPort("torque"))
    builder.Connect(hold_state.get_output_port(), transformer.GetInputPort("state"))
    builder.Connect(transformer.GetOutputPort("position_command"),
                    servo.GetInputPort("command"))
    builder.Connect(plant.get_state_output_port(), servo.GetInputPort("state"))
    builder.Connect(servo.GetOutputPort("control"), plant.get_actuation_input_port())
    loggers = {name: LogVectorOutput(port, builder, STEP) for name, port in (
        ("tau", servo.GetOutputPort("control")), ("x", plant.get_state_output_port()),
        ("x_k", hold_state.get_output_port()), ("tau_M", hold_torque.get_output_port()))}
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetVelocities(plant.GetMyContextFromRoot(context), [v0])
    # Start as if sampled just before t = 0, so the first plant step is exact as well.
    hold_state.SetVectorState(hold_state.GetMyContextFromRoot(context), [0.0, v0])
    hold_torque.SetVectorState(hold_torque.GetMyContextFromRoot(context), source.get_output_port(
        0).Eval(source.GetMyContextFromRoot(context)))
    Simulator(diagram, context).AdvanceTo(duration)
    logs = {name: logger.FindLog(context) for name, logger in loggers.items()}
    out = {name: log.data() for name, log in logs.items()}
    out["t"] = logs["tau"].sample_times()
    return out


def hold_starts(log):
    """Samples at which the servo reads the state the transformer was given (each hold's
    first plant step), after the initial one.

    Drake timing, as observed here: the discrete plant steps in an unrestricted update (it
    also samples its output ports), which runs before the holds' discrete updates at the same
    instant; so a hold samples the state the plant has just stepped to, and the servo reads
    that same state during the next plant step. A logger's row at ``t`` shows the values held
    over ``[t - STEP, t)``, hence the one-step offset of the sample times below.
    """
    return np.flatnonzero(np.all(log["x"] == log["x_k"], axis=0))[1:]


@pytest.mark.parametrize("inertia", [0.3, 0.01])
def test_transformer_is_exact_at_the_samples_and_drifts_over_the_hold(inertia):
    """(i) the servo's torque equals tau_M on each hold's first plant step; (ii) over the rest
    of the hold it is ``tau_M - Kp (q - q_k) - Kd (v - v_k)``; the drift from about 2 rad/s
    is the size stated in the TorqueToPositionTransformer docstring."""
    from pydrake.systems.primitives import Sine

    log = held_loop(inertia, 2.0, Sine([0.8], [9.0], [0.4]))
    tau, tau_m = log["tau"][0], log["tau_M"][0]
    q, v = log["x"]
    q_k, v_k = log["x_k"]
    starts = hold_starts(log)
    assert starts.size >= 9
    np.testing.assert_array_equal(np.diff(starts), round(HOLD / STEP))  # one per hold
    # The held tau_M is the source's value at the sample instant, one plant step earlier.
    np.testing.assert_allclose(tau_m[starts], 0.8 * np.sin(9.0 * (log["t"][starts] - STEP)
                                                           + 0.4), rtol=1e-12)
    np.testing.assert_allclose(tau[starts], tau_m[starts], rtol=1e-12, atol=1e-12)  # (i)
    np.testing.assert_allclose(tau, tau_m - KP * (q - q_k) - KD * (v - v_k),
                               rtol=1e-12, atol=1e-10)  # (ii)
    first = slice(starts[0], starts[1])
    drift = np.abs(tau - tau_m)[first].max()
    assert v_k[starts[0]] == pytest.approx(2.0, abs=0.1)
    if inertia == 0.3:
        # Heavy: the joint keeps its speed, drift ~ Kp v_k (9 plant steps) = 5.4 N m.
        assert drift == pytest.approx(5.25, abs=0.1)
        assert drift == pytest.approx(KP * v_k[starts[0]] * 9 * STEP, rel=0.05)
    else:
        # Light: the drift torque itself brakes the joint within the hold.
        assert drift == pytest.approx(2.4, abs=0.15)
        assert v[starts[1] - 1] < 0.5 * v_k[starts[0]]


def test_the_ramped_transformer_leaves_only_the_acceleration_drift_over_the_hold():
    """With ``hold_period`` the held command moves on at the sampled speed, so over the hold
    the servo gives ``tau_M - Kp (q - q_k - v_k s) - Kd (v - v_k)``, ``s`` the time since the
    sampled state: the pull back to ``q_k`` (``Kp v_k s``, 5.3 N m above) is gone."""
    from pydrake.systems.primitives import Sine

    log = held_loop(0.3, 2.0, Sine([0.8], [9.0], [0.4]), ramp=True)
    tau, tau_m = log["tau"][0], log["tau_M"][0]
    q, v = log["x"]
    q_k, v_k = log["x_k"]
    starts = hold_starts(log)
    assert starts.size >= 9
    np.testing.assert_allclose(tau[starts], tau_m[starts], rtol=1e-12, atol=1e-12)
    since = np.full(tau.size, np.nan)
    for start in starts:
        since[start:start + round(HOLD / STEP)] = STEP * np.arange(round(HOLD / STEP))
    rows = np.isfinite(since)
    expected = tau_m - KP * (q - q_k - v_k * since) - KD * (v - v_k)
    np.testing.assert_allclose(tau[rows], expected[rows], rtol=1e-12, atol=1e-9)
    assert np.abs(tau - tau_m)[rows].max() < 0.1


def test_a_coasting_rotor_sees_no_torque_through_the_ramped_transformer():
    """A free rotor at 2 rad/s, tau_M = 0: the ramped command moves with it, so the servo
    gives 0 at every plant step and the speed stays 2 rad/s; the held command brakes it."""
    from pydrake.systems.primitives import ConstantVectorSource

    ramped = held_loop(0.01, 2.0, ConstantVectorSource([0.0]), ramp=True, gravity=False)
    np.testing.assert_allclose(ramped["tau"][0], 0.0, atol=1e-9)
    np.testing.assert_allclose(ramped["x"][1], 2.0, rtol=1e-9)
    held = held_loop(0.01, 2.0, ConstantVectorSource([0.0]), gravity=False)
    assert np.abs(held["tau"][0]).max() > 1.0


@pytest.mark.parametrize("kwargs,culprit", [
    ({"hold_period": 0.0}, "hold_period"), ({"hold_period": float("nan")}, "hold_period"),
    ({"hold_period": 0.01, "plant_step": -1e-3}, "plant_step"),
])
def test_bad_hold_options_raise_naming_them(kwargs, culprit):
    with pytest.raises(ValueError, match=culprit):
        TorqueToPositionTransformer(300.0, 1.5, num_joints=1, **kwargs)
