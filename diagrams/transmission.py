"""The NAO's transmission: its position servo, driven as the stock baseline or by a torque law.

``add_servo`` wires the stock servo on ``q_cmd = q_d`` (held every period); ``add_transformer``
drives the same servo from a torque law through ``TorqueToPositionTransformer``, with the joint
state sampled at the law's instants so the servo returns the law's torque at each sample.
:class:`TransformerOptions` says how: whether the held command ramps at the sampled speed, and
where a law behind the servo clamps its torque (:func:`hold_clamp`). A law with an input
``applied_torque`` (TDE with that gain) reads :func:`add_applied_torque`: the torque the joints
were given over the last hold.
"""

import dataclasses

import numpy as np
from pydrake.systems.primitives import LinearSystem, MatrixGain, Multiplexer, ZeroOrderHold

from smclab.systems.actuators import PdServo, TorqueToPositionTransformer

__all__ = ["LAW_CLAMPS", "TransformerOptions", "add_applied_torque", "add_servo", "add_transformer",
           "hold_clamp"]

#: Where a law behind the transformer clamps its torque (:class:`TransformerOptions`).
LAW_CLAMPS = ("effort", "hold", "none")


@dataclasses.dataclass(frozen=True)
class TransformerOptions:
    """How a torque law drives the position servo.

    Attributes
    ----------
    law_clamp : str
        The torque a law clamps its own output at (the laws with an ``effort_limits`` need):

        - ``"effort"``: the joints' effort limits, the servo's own saturation;
        - ``"hold"``: :func:`hold_clamp`, the torque whose ramped command keeps the servo at
          its effort limit to the end of the cycle (needs ``ramp``);
        - ``"none"``: no clamp in the law; the servo's saturation is the only limit.
    ramp : bool
        The held command moves on at the sampled speed
        (:class:`~smclab.systems.actuators.TorqueToPositionTransformer`'s ``hold_period``).

    Raises
    ------
    ValueError
        Naming ``law_clamp`` or ``ramp`` when it is not one of its values.
    """

    law_clamp: str = "effort"
    ramp: bool = False

    def __post_init__(self):
        if self.law_clamp not in LAW_CLAMPS:
            raise ValueError(f"transformer.law_clamp must be one of {', '.join(LAW_CLAMPS)}, "
                             f"got {self.law_clamp!r}")
        if not isinstance(self.ramp, bool):
            raise ValueError(f"transformer.ramp must be true or false, got {self.ramp!r}")
        if self.law_clamp == "hold" and not self.ramp:
            raise ValueError("transformer.law_clamp 'hold' needs transformer.ramp: true (without "
                             "the ramp the servo's pull back to the sample depends on the "
                             "joint's speed)")


def hold_clamp(effort_limits, inertia, kp, kd, period, plant_step):
    """Per joint, the law's torque ``tau_c`` at which the servo behind a ramped transformer
    stays at its effort limit ``tau_max`` to the cycle's last plant step.

    Saturated, the servo gives ``tau_max`` and the joint (inertia ``J``, the others held by
    their servos: :meth:`~smclab.diagrams.robots.law_data.RobotLawData.held_inertia`) leaves
    the ramp at ``a = tau_max / J``: ``x = a s^2 / 2``, ``x' = a s`` after ``s``. The servo's
    unclamped torque ``tau_c - Kp x - Kd x'`` falls to ``tau_max`` at ``s = period -
    plant_step`` when ``tau_c = tau_max (1 + (Kp s^2 / 2 + Kd s) / J)``. A clamp at
    ``tau_max`` leaves the servo saturated only at the sample; a larger one asks more than the
    limit at the cycle's end, which a law that takes its own last torque for the applied one
    (TDE) reads as torque the joint did not get.

    Parameters
    ----------
    effort_limits, inertia, kp, kd : array_like
        Per joint: ``tau_max`` (N m, > 0, ``inf`` stays ``inf``), ``J`` (kg m^2, > 0), the
        servo's gains (N m/rad, N m s/rad).
    period, plant_step : float
        The command hold and the plant's step (s; ``period > plant_step >= 0``).
    """
    s = float(period) - float(plant_step)
    if not s > 0:
        raise ValueError(f"hold_clamp needs period > plant_step, got {period!r} and "
                         f"{plant_step!r}")
    inertia = np.asarray(inertia, dtype=float)
    return np.asarray(effort_limits, dtype=float) * (
        1.0 + (np.asarray(kp) * s * s / 2 + np.asarray(kd) * s) / inertia)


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


def add_transformer(builder, plant, names, servo_gains, joint_state, period, torque,
                    ramp=False):
    """Servo driven by a torque law: ``q_cmd = q_k + Kp^-1 (tau + Kd v_k)`` at the law's ticks
    (``ramp``: plus ``v_k`` times the time since the sample, :class:`TransformerOptions`)."""
    n = len(names)
    kp = servo_gains.kp_vector(names)
    servo = builder.AddNamedSystem("servo", PdServo(kp, servo_gains.kd, _effort_limits(plant)))
    hold = {"hold_period": period, "plant_step": plant.time_step()} if ramp else {}
    transformer = builder.AddNamedSystem(
        "torque_to_position", TorqueToPositionTransformer(kp, servo_gains.kd, **hold))
    sample = builder.AddNamedSystem("state_sample", ZeroOrderHold(period, 2 * n))
    builder.Connect(joint_state, sample.get_input_port())
    builder.Connect(sample.get_output_port(), transformer.GetInputPort("state"))
    builder.Connect(torque, transformer.GetInputPort("torque"))
    builder.Connect(transformer.GetOutputPort("position_command"), servo.GetInputPort("command"))
    builder.Connect(joint_state, servo.GetInputPort("state"))
    law = torque.get_system()
    if law.HasInputPort("applied_torque"):
        builder.Connect(add_applied_torque(builder, plant, period),
                        law.GetInputPort("applied_torque"))
    return servo.GetOutputPort("control")


def add_applied_torque(builder, plant, period):
    """The actuation the plant applied over the last hold of ``period``, its mean per actuator,
    as a law ticking at that period reads it: the torque that ``tau(t - period)`` produced.

    The discrete plant's sampled ``net_actuation`` reports the actuation of the step that
    produced its state (the servo's torque at that step, after any actuator model). A
    ``LinearSystem`` at the plant's step ``h`` sums ``h`` times it, its output including the
    current step (``y = z + h u``, ``z+ = y``); a ``ZeroOrderHold`` at ``period`` keeps the sum at
    the last tick, and a ``MatrixGain`` returns ``(y - y_held) / period``. A tick at ``t_k``
    reads the state after the plant's step of ``t_k``, which the steps of ``(t_{k-1}, t_k]``
    produced: those are the steps the mean is over, the same that give the velocity change
    ``v(t_k) - v(t_{k-1})``. At the first tick it is not yet a hold's mean (the law reads its
    ``initial_torque`` there). C++ primitives; ``period`` must be a multiple of ``h``.

    Raises
    ------
    ValueError
        Naming ``period`` when it is not a multiple of the plant's step, or the plant when it
        is continuous.
    """
    h = plant.time_step()
    if not h > 0:
        raise ValueError("the applied torque needs a discrete plant (plant_time_step > 0)")
    steps = round(period / h)
    if steps < 1 or abs(steps * h - period) > 1e-9 * period:
        raise ValueError(f"the applied torque needs a period that is a multiple of the plant "
                         f"step {h:g} s, got {period!r}")
    n = plant.num_actuated_dofs()
    eye = np.eye(n)
    total = builder.AddNamedSystem("applied_torque_sum", LinearSystem(
        eye, h * eye, eye, h * eye, time_period=h))
    held = builder.AddNamedSystem("applied_torque_held", ZeroOrderHold(period, n))
    both = builder.AddNamedSystem("applied_torque_sums", Multiplexer([n, n]))
    mean = builder.AddNamedSystem("applied_torque", MatrixGain(
        np.hstack([eye, -eye]) / period))
    builder.Connect(plant.get_net_actuation_output_port(), total.get_input_port())
    builder.Connect(total.get_output_port(), held.get_input_port())
    builder.Connect(total.get_output_port(), both.get_input_port(0))
    builder.Connect(held.get_output_port(), both.get_input_port(1))
    builder.Connect(both.get_output_port(), mean.get_input_port())
    return mean.get_output_port()
