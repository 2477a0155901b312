"""The stock NAO servo ``tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`` (DESIGN section 3)."""

import numpy as np
import pytest

from smclab.systems.actuators import PdServo, PdServoGains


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
