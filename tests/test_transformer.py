"""TorqueToPositionTransformer: the exact inverse of PdServo at a sample; its drift over a hold."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, ZeroOrderHold

from smclab.systems.actuators import PdServo, TorqueToPositionTransformer

KP, KD = 300.0, 1.5


def _eval(system, inputs, output):
    context = system.CreateDefaultContext()
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    return system.GetOutputPort(output).Eval(context)


def test_servo_of_transformer_returns_the_torque_at_the_sample_instant():
    rng = np.random.default_rng(3)
    n = 11
    kp, kd = rng.uniform(100, 400, n), rng.uniform(0.5, 2.0, n)
    transformer = TorqueToPositionTransformer(kp, kd)
    servo = PdServo(kp, kd, np.full(n, 3.0))
    for _ in range(20):
        tau, q, v = rng.uniform(-2.5, 2.5, n), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        command = _eval(transformer, {"torque": tau, "state": np.concatenate([q, v])},
                        "position_command")
        np.testing.assert_allclose(command, transformer.position_command(tau, q, v), atol=1e-15)
        torque = _eval(servo, {"command": command, "state": np.concatenate([q, v])}, "control")
        np.testing.assert_allclose(torque, tau, atol=1e-12)


def test_bad_gains_name_the_field():
    with pytest.raises(ValueError, match="'kp'"):
        TorqueToPositionTransformer(0.0, 1.0, num_joints=1)
    with pytest.raises(ValueError, match="'kd'"):
        TorqueToPositionTransformer(300.0, -1.0, num_joints=1)


def _spinning_joint(torque, hold=0.01, step=1e-3, speed=2.0, duration=0.2):
    """A free 1-DOF rotor (no gravity) spun at ``speed``, servoed through the transformer on
    a command held for ``hold``; returns the servo torque and joint state at every step."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(step))
    body = plant.AddRigidBody("rotor", SpatialInertia(1.0, np.zeros(3),
                                                      UnitInertia.SolidSphere(0.1)))
    joint = plant.AddJoint(RevoluteJoint("spin", plant.world_frame(), body.body_frame(),
                                         [0, 0, 1]))
    plant.AddJointActuator("motor", joint)
    plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
    plant.Finalize()
    servo = builder.AddSystem(PdServo(KP, KD, [1e3]))
    transformer = builder.AddSystem(TorqueToPositionTransformer(KP, KD, num_joints=1))
    sample = builder.AddSystem(ZeroOrderHold(hold, 2))
    law = builder.AddSystem(ConstantVectorSource([torque]))
    builder.Connect(plant.get_state_output_port(), sample.get_input_port())
    builder.Connect(sample.get_output_port(), transformer.GetInputPort("state"))
    builder.Connect(law.get_output_port(), transformer.GetInputPort("torque"))
    builder.Connect(transformer.GetOutputPort("position_command"), servo.GetInputPort("command"))
    builder.Connect(plant.get_state_output_port(), servo.GetInputPort("state"))
    builder.Connect(servo.GetOutputPort("control"), plant.get_actuation_input_port())
    torque_log = LogVectorOutput(servo.GetOutputPort("control"), builder, step)
    sample_log = LogVectorOutput(sample.get_output_port(), builder, step)
    state_log = LogVectorOutput(plant.get_state_output_port(), builder, step)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetVelocities(plant.GetMyContextFromRoot(context), [speed])
    simulator.AdvanceTo(duration)
    return (torque_log.FindLog(context).data()[0], sample_log.FindLog(context).data(),
            state_log.FindLog(context).data())


def test_the_drift_over_a_held_command_is_the_servo_formula_and_is_measured():
    tau_m = 0.5
    torque, sample, state = _spinning_joint(tau_m)
    # Over the hold the servo sees the command made from the held sample (q_k, v_k):
    # tau = tau_M - Kp (q - q_k) - Kd (v - v_k), at every plant step.
    formula = tau_m - KP * (state[0] - sample[0]) - KD * (state[1] - sample[1])
    np.testing.assert_allclose(torque[20:], formula[20:], atol=1e-9)
    # Where the servo's state is the sample itself, it returns the law's torque exactly.
    at_sample = np.isclose(state[0], sample[0], atol=0) & np.isclose(state[1], sample[1],
                                                                     atol=0)
    assert np.any(at_sample[20:])
    np.testing.assert_allclose(torque[20:][at_sample[20:]], tau_m, atol=1e-9)
    # The measured drift of the class docstring: 0.66 N m on this rotor (started at 2 rad/s),
    # far under the open-loop bound Kp |v| T = 6 N m because the servo pulls the joint back
    # towards q_k within each hold.
    drift = np.max(np.abs(torque[20:] - tau_m))
    assert 0.6 < drift < 0.7, drift
    assert drift < KP * 2.0 * 0.01
