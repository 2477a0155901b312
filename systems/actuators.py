"""The NAO joint position servo and its inverse (NAO paper eqs. 16-17, signs corrected).

``tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`` per joint, evaluated at the plant rate, and the
torque-to-position transformer ``q_cmd = q + Kp^-1 (tau_M + Kd v)`` that lets a torque law drive
the servo.

It is a diagram of Drake's C++ primitives (``Multiplexer`` -> ``MatrixGain`` -> ``Saturation``),
so it costs no Python per plant step, and it has direct feedthrough: a discrete plant reads it
at every step with that step's state, exactly the formula above. It does not use Drake's
plant-internal PD (``JointActuator.set_controller_gains``): SAP evaluates that implicitly at the
next step's state, so its torque is not this formula for a given sample, and the
torque-to-position transformer of the TDE controller must invert the servo exactly.
"""

import dataclasses

import numpy as np
from pydrake.symbolic import Variable
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, Saturation, SymbolicVectorSystem

from smclab.systems.controllers.gains import Gains, as_joint_vector

__all__ = ["PdServo", "PdServoGains", "TorqueToPositionTransformer"]


@dataclasses.dataclass(frozen=True)
class PdServoGains(Gains):
    """Gains of the stock NAO servo.

    Aldebaran publishes none (its H25 motor documentation leaves the servo loop a black box);
    ours give a stiff, well-damped position loop on the leg joints with their gear-reflected
    rotor inertia (1.7e-3 to 4.1e-3 kg m^2 plus the links):

    - ``kp = 300 N m/rad`` on the hips, knees and ankle rolls: the 3 N m effort limits are
      reached at 10 mrad of error, and the stance hip roll, which carries about 2.6 N m in
      single support, sags by under 9 mrad;
    - ``kp_ankle_pitch = 100 N m/rad``: softer, because in double support both feet are servoed
      to one kinematic plan and any mismatch (carpet bumps, a small body tilt) is fought hardest
      by the joints next to the ground, which a stiff ankle pitch drives into its 3 N m limit;
    - ``kd = 1.5 N m s/rad`` everywhere: ``kd / kp`` of 5-15 ms of velocity lag, damping ratio
      0.3-1.8 over the joints' inertias, and ``kd h / J < 1`` keeps the explicit 1 ms plant step
      stable.

    Attributes
    ----------
    kp : float or array
        Proportional gain (N m/rad), scalar or per joint.
    kd : float or array
        Derivative gain on the joint velocity (N m s/rad).
    kp_ankle_pitch : float
        Proportional gain of the two ankle-pitch joints (N m/rad).
    """

    kp: float = 300.0
    kd: float = 1.5
    kp_ankle_pitch: float = 100.0

    BOUNDS = {"kp": (1.0, 1000.0), "kd": (0.0, 4.0), "kp_ankle_pitch": (1.0, 1000.0)}
    POSITIVE = ("kp", "kp_ankle_pitch")
    TUNABLE = ("kp", "kd", "kp_ankle_pitch")

    def kp_vector(self, joint_names):
        """Per-joint ``Kp`` for ``joint_names``: ``kp_ankle_pitch`` on the ``*AnklePitch``."""
        kp = as_joint_vector(self.kp, len(joint_names), "kp").copy()
        for k, name in enumerate(joint_names):
            if name.endswith("AnklePitch"):
                kp[k] = self.kp_ankle_pitch
        return kp


class PdServo(Diagram):
    """``tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`` from C++ primitives.

    Input ports ``command`` (n) and ``state`` (2n: q then v of the servoed joints); output port
    ``control`` (n).

    Parameters
    ----------
    kp, kd : float or array_like
        Gains, scalar or per joint (N m/rad, N m s/rad).
    effort_limits : array_like, shape (n,)
        ``tau_max`` per joint (N m), > 0.
    """

    def __init__(self, kp, kd, effort_limits):
        super().__init__()
        limits = np.asarray(effort_limits, dtype=float)
        if limits.ndim != 1 or limits.size == 0:
            raise ValueError(f"effort_limits must be a 1-D array, got shape {limits.shape}")
        if not np.all(np.isfinite(limits)) or np.any(limits <= 0):
            raise ValueError(f"effort_limits must be finite and > 0, got {effort_limits!r}")
        n = limits.size
        gains = PdServoGains(kp=kp, kd=kd)  # validates both, naming the field
        self.kp = as_joint_vector(gains.kp, n, "kp")
        self.kd = as_joint_vector(gains.kd, n, "kd")
        self.effort_limits = limits
        self.num_joints = n
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("command_and_state", Multiplexer([n, 2 * n]))
        gain = builder.AddNamedSystem("pd", MatrixGain(np.hstack(
            [np.diag(self.kp), -np.diag(self.kp), -np.diag(self.kd)])))
        saturation = builder.AddNamedSystem("effort_limit", Saturation(-limits, limits))
        builder.Connect(mux.get_output_port(0), gain.get_input_port())
        builder.Connect(gain.get_output_port(), saturation.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "command")
        builder.ExportInput(mux.get_input_port(1), "state")
        builder.ExportOutput(saturation.get_output_port(), "control")
        builder.BuildInto(self)

    def torque(self, command, q, v):
        """The servo law in numpy, for checks: ``sat(Kp (command - q) - Kd v, tau_max)``."""
        raw = self.kp * (np.asarray(command) - q) - self.kd * np.asarray(v)
        return np.clip(raw, -self.effort_limits, self.effort_limits)


class TorqueToPositionTransformer(Diagram):
    """``q_cmd = q + Kp^-1 (tau + Kd v)``: the exact inverse of :class:`PdServo` (NAO eq. 17).

    Input ports ``torque`` (n, the law's ``tau_M``) and ``state`` (2n: q then v of the servoed
    joints); output port ``position_command`` (n). A ``Multiplexer`` and one ``MatrixGain``
    ``[Kp^-1, I, Kp^-1 Kd]`` (C++ primitives, direct feedthrough, no Python per step). With the
    servo's gains, ``servo(transformer(tau, q, v), q, v) == tau`` whenever the servo does not
    saturate and both read the same ``(q, v)``.

    Between samples it is not exact. The servo runs at the plant step on a command held for the
    controller period, so over the hold it outputs
    ``tau(t) = tau_M - Kp (q(t) - q_k) - Kd (v(t) - v_k)``: ``tau_M`` at the sample instant, then
    a drift that grows with the joint's motion since the sample. With a 1 ms plant step, a
    10 ms hold, ``Kp = 300`` and ``Kd = 1.5``, a joint at 2 rad/s drifts by about
    ``Kp v_k 9 ms = 5.4 N m`` by the hold's last plant step when it is heavy (0.3 kg m^2, a
    stance ankle carrying the body, which barely slows), and by less when it is light (0.01 kg
    m^2, a swinging shank, which the drift itself brakes within the hold), against NAO effort
    limits near 3 N m; ``tests/test_actuators.py`` checks both on a 1-DOF pendulum.

    Option ``hold_period`` (default off; not in the NAO paper): the held
    command moves on at the sampled speed, ``q_cmd(t) = q_k + v_k s + Kp^-1 (tau_M + Kd v_k)``
    with ``s`` the time since the sampled state. Over the hold the servo then gives
    ``Kp (q_cmd - q) - Kd v = tau_M - Kp x - Kd x'`` with ``x = q - q_k - v_k s``, which starts
    at ``x = x' = 0``: the joint's own motion costs nothing, only its acceleration does
    (``x = a s^2 / 2`` at constant ``a``), and the pull back to ``q_k`` is gone. The velocity
    change per unit ``tau_M`` over the hold is unchanged (the same ``J x'' + Kd x' + Kp x``), so
    :func:`~smclab.systems.controllers.tde_sliding_mode.servo_hold_inertia` holds for both.
    The identity ``servo(transformer(tau)) == tau`` at the sample is kept. A real NAO could
    send this as a timed command pair, which its DCM interpolates linearly. ``s`` comes from a
    discrete state set to ``t + plant_step`` each ``hold_period`` (the state is sampled just
    after the plant has stepped to it), in one C++ ``SymbolicVectorSystem``.
    ``build_closed_loop`` turns it on with the NAO's ``transformer`` option ``ramp``
    (:class:`~smclab.diagrams.transmission.TransformerOptions`).

    Parameters
    ----------
    kp, kd : float or array_like
        The servo's gains, scalar or per joint (``kp > 0`` N m/rad, ``kd >= 0`` N m s/rad).
    num_joints : int, optional
        ``n``; needed only when both gains are scalars.
    hold_period : float, optional
        The command hold (s, > 0, the state sample's period): turns on the ramped command.
    plant_step : float
        The discrete plant's step (s, >= 0), for ``s`` with ``hold_period``.

    Raises
    ------
    ValueError
        Naming ``kp``, ``kd``, ``num_joints``, ``hold_period`` or ``plant_step`` when one is
        missing, impossible or of the wrong size.
    """

    def __init__(self, kp, kd, num_joints=None, *, hold_period=None, plant_step=0.0):
        super().__init__()
        gains = PdServoGains(kp=kp, kd=kd)  # validates both, naming the field
        sizes = {np.size(gains.kp), np.size(gains.kd)} - {1}
        if num_joints is not None:
            if int(num_joints) != num_joints or num_joints < 1:
                raise ValueError(f"num_joints must be a positive integer, got {num_joints!r}")
            sizes.add(int(num_joints))
        if not sizes:
            raise ValueError("num_joints is needed when kp and kd are both scalars")
        n = max(sizes)  # a mismatch is reported by as_joint_vector, naming the gain
        self.kp = as_joint_vector(gains.kp, n, "kp")
        self.kd = as_joint_vector(gains.kd, n, "kd")
        if num_joints is not None and n != num_joints:
            raise ValueError(f"num_joints is {num_joints}, the gains have {n} entries")
        self.num_joints = n
        if hold_period is not None and not (np.ndim(hold_period) == 0
                                            and 0 < float(hold_period) < np.inf):
            raise ValueError(f"hold_period must be a time > 0 (s), got {hold_period!r}")
        if not (np.ndim(plant_step) == 0 and 0 <= float(plant_step) < np.inf):
            raise ValueError(f"plant_step must be a time >= 0 (s), got {plant_step!r}")
        self.hold_period = None if hold_period is None else float(hold_period)
        self.plant_step = float(plant_step)
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("torque_and_state", Multiplexer([n, 2 * n]))
        if self.hold_period is None:
            gain = builder.AddNamedSystem("inverse_pd", MatrixGain(np.hstack(
                [np.diag(1.0 / self.kp), np.eye(n), np.diag(self.kd / self.kp)])))
        else:
            gain = builder.AddNamedSystem("inverse_pd", self._ramp(n))
        builder.Connect(mux.get_output_port(0), gain.get_input_port(0))
        builder.ExportInput(mux.get_input_port(0), "torque")
        builder.ExportInput(mux.get_input_port(1), "state")
        builder.ExportOutput(gain.get_output_port(0), "position_command")
        builder.BuildInto(self)

    def _ramp(self, n):
        """``q_k + v_k (t - w) + Kp^-1 (tau + Kd v_k)`` as one C++ ``SymbolicVectorSystem``
        whose discrete state ``w`` is set to ``t + plant_step`` at every ``hold_period``: the
        sampled state is the one the plant has just stepped to (see the class docstring), so
        ``t - w`` is the time the joint has moved since it. ``w(0) = 0``: sampled as at
        ``t = 0``."""
        t, w = Variable("t"), Variable("w")
        u = [Variable(f"u{i}") for i in range(3 * n)]
        output = [u[n + i] + u[2 * n + i] * (t - w)
                  + (u[i] + float(self.kd[i]) * u[2 * n + i]) / float(self.kp[i])
                  for i in range(n)]
        return SymbolicVectorSystem(time=t, state=[w], input=u, dynamics=[t + self.plant_step],
                                    output=output, time_period=self.hold_period)

    def position_command(self, torque, q, v, elapsed=0.0):
        """The transformer in numpy, for checks: ``q + v elapsed + (torque + Kd v) / Kp``
        (``elapsed``, the time since the sample, counts only with ``hold_period``)."""
        ramp = 0.0 if self.hold_period is None else np.asarray(v) * elapsed
        return (np.asarray(q) + ramp
                + (np.asarray(torque) + self.kd * np.asarray(v)) / self.kp)
