"""The NAO's transmission: its position servo, driven as the stock baseline or by a torque law.

``add_servo`` wires the stock servo on ``q_cmd = q_d`` (held every period); ``add_transformer``
drives the same servo from a torque law through ``TorqueToPositionTransformer``, with the joint
state sampled at the law's instants so the servo returns the law's torque at each sample.
"""

import numpy as np
from pydrake.systems.primitives import MatrixGain, ZeroOrderHold

from smclab.systems.actuators import PdServo, TorqueToPositionTransformer

__all__ = ["add_servo", "add_transformer"]


def _effort_limits(plant):
    return np.array([plant.get_joint_actuator(a).effort_limit()
                     for a in plant.GetJointActuatorIndices()])


def add_servo(builder, plant, names, gains, joint_state, period, desired_state):
    """The stock position servo on ``q_cmd = q_d`` (held every ``period``)."""
    n = len(names)
    servo = builder.AddNamedSystem("servo", PdServo(gains.kp_vector(names), gains.kd,
                                                    _effort_limits(plant)))
    positions = builder.AddNamedSystem("desired_positions", MatrixGain(
        np.hstack([np.eye(n), np.zeros((n, n))])))
    hold = builder.AddNamedSystem("command_hold", ZeroOrderHold(period, n))
    builder.Connect(desired_state, positions.get_input_port())
    builder.Connect(positions.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), servo.GetInputPort("command"))
    builder.Connect(joint_state, servo.GetInputPort("state"))
    return servo.GetOutputPort("control")


def add_transformer(builder, plant, names, servo_gains, joint_state, period, torque):
    """Servo driven by a torque law: ``q_cmd = q_k + Kp^-1 (tau + Kd v_k)`` at the law's ticks."""
    n = len(names)
    kp = servo_gains.kp_vector(names)
    servo = builder.AddNamedSystem("servo", PdServo(kp, servo_gains.kd, _effort_limits(plant)))
    transformer = builder.AddNamedSystem(
        "torque_to_position", TorqueToPositionTransformer(kp, servo_gains.kd))
    sample = builder.AddNamedSystem("state_sample", ZeroOrderHold(period, 2 * n))
    builder.Connect(joint_state, sample.get_input_port())
    builder.Connect(sample.get_output_port(), transformer.GetInputPort("state"))
    builder.Connect(torque, transformer.GetInputPort("torque"))
    builder.Connect(transformer.GetOutputPort("position_command"), servo.GetInputPort("command"))
    builder.Connect(joint_state, servo.GetInputPort("state"))
    return servo.GetOutputPort("control")
