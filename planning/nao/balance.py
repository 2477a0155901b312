"""The walking engine's online part: torso-attitude and CoM feedback on the joint references.

The plan keeps the torso level. A position-servoed NAO that rocks on its sole edges tilts as
one rigid body with its stance foot, which the joint servos cannot see (the joint angles stay
on the plan). Aldebaran's and B-Human's NAO walks close that loop in the engine with the
torso's inertial unit; so does this one. Every law runs behind it alike: it changes the joint
*references* (``desired_state``) that any law tracks, never a law's torque.

With the torso's roll and pitch (the inertial unit's angles) and its angular velocity (the
gyro), :class:`WalkFeedback` gives each leg planned on the ground, weighted by its ramped stance
share, the ankle and hip strategies against the tilt (the legs sharing the gyro terms when both
are down); shifts the torso against the CoM's error
from the plan; puts the feet down on their planned footholds and heading; and keeps the swing
foot level. :class:`BalanceGains` states each term and its sign.

The feedback reads the plant's state, or the state its sensors give
(:mod:`smclab.diagrams.robots.nao_sensing`), and, for its FSR terms, the soles' FSRs: in
:class:`BalancedReference` with a ``period``, at the instants of that cycle, held (or
extrapolated) between them, optionally with the attitude terms at every sample in C++
(:class:`AttitudeFeedback`); without one, at every sample of the law. Its only state is the
optional held sample of the plant's state for the averaged rates (:func:`averaged_rates`).
"""

import dataclasses
import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    MatrixGain,
    Multiplexer,
    SymbolicVectorSystem,
    TrajectorySource,
    ZeroOrderHold,
)
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.foot_feedback import (
    cop_ankle_gains,
    measured_support,
    measured_zmp,
    support_system,
)
from smclab.planning.nao.ik import FOOT_HEIGHT
from smclab.planning.nao.ik_turning import plan_legs_ik
from smclab.planning.nao.schedule import smoothed_stance, support_share
from smclab.planning.nao.step_adjustment import add_step_adjustment
from smclab.planning.nao.turning import yaw_jacobian
from smclab.systems.references import TrajectoryReference
from smclab.systems.sampled import GridSampled

__all__ = ["MAX_SHIFT", "AttitudeFeedback", "BalanceGains", "BalancedReference", "WalkFeedback",
           "averaged_rates", "torso_jacobian"]

#: The gains of the torso-attitude terms (the inertial unit's angles and rates, a few products
#: per call); the others need the plant's kinematics (CoM, feet: the costly part).
_ATTITUDE_TERMS = ("k_ankle", "d_ankle", "k_hip", "d_hip", "k_level")

#: Largest torso shift the CoM feedback asks for (m); beyond it the robot is falling anyway.
MAX_SHIFT = 0.02


@dataclasses.dataclass(frozen=True)
class BalanceGains:
    """Gains of the engine's feedback: torso attitude (``k_*`` rad of joint reference per rad,
    ``d_*`` per rad/s), CoM (``k_com`` m of torso shift per m, ``d_com`` per m/s) and
    footholds (``k_foot``, the share of each foot's measured offset from its plan corrected,
    and ``k_yaw``, of its measured yaw) and the swing foot's levelling (``k_level`` rad of
    swing ankle per rad of torso tilt).

    With the torso's roll ``phi`` and pitch ``theta`` (from the floating base's orientation, the
    inertial unit's angles) and its angular velocity ``w`` (the gyro, world frame; the torso stays
    within a few degrees of level), each leg ``i`` planned on the ground with weight ``s_i`` (0..1,
    ramped over :data:`~smclab.planning.nao.schedule.RAMP` at lift-off and touch-down) gets

    - ankle pitch ``+= s_i k_ankle theta + r_i d_ankle w_y``, ankle roll ``+= s_i k_ankle phi +
      r_i d_ankle w_x``: with the foot on the ground, a positive ankle pitch (roll) turns the
      body backwards (to its left), against the measured tilt, and moves the CoP towards the
      side the body leans to (the ankle strategy);
    - hip pitch ``+= s_i k_hip theta + r_i d_hip w_y``, hip roll ``+= s_i k_hip phi + r_i d_hip
      w_x``: the same turn of the torso on the stance leg (the hip strategy);
    - the rate terms' weights ``r_i = s_i / max(1, s_left + s_right)``: the stance legs share
      them. Both feet down, the legs act on the body in parallel, so the gyro loop's gain
      would double against single support's; the engine reads the gyro once per cycle and
      the servo acts on it a cycle later, and that loop goes unstable at the cycle's Nyquist
      frequency above a gain bound that the walk's single-support ``d_ankle`` sits close to;
    - the torso's planned position, shifted by ``-(k_com e + d_com e_dot)`` with ``e`` the CoM's
      horizontal error from the plan relative to the stance feet (at most :data:`MAX_SHIFT`),
      through the leg IK's Jacobian along the plan (:func:`torso_jacobian`);
    - the feet put down where the plan has them in the world (footholds): with
      ``o_f = k_foot s_f (p_f - p_f^plan)`` each foot's measured horizontal offset from its plan
      (0 in the air) and ``o = l o_left + (1 - l) o_right`` the torso's share of them (``l`` = 1
      on the left stance foot, 0 on the right, linear in time across each double support,
      :func:`~smclab.planning.nao.schedule.support_share`), leg ``f`` gets ``T_f (o - o_f)``,
      ``T_f`` its rows of the IK Jacobian. In single support that is zero on the stance leg and
      moves the swing foot by ``-o_stance`` against the torso, so it lands on its planned
      foothold instead of on the plan carried along with the stance foot's drift; in double
      support each leg's reference agrees with where its foot actually is, so the legs do not
      fight over the offset;
    - the swing foot kept level (``k_level``): each leg's ankle pitch and roll get
      ``-(1 - s_i) k_level (theta, phi)``. In the air the foot hangs on the leg's joints, so it
      turns with the torso and would land on one sole edge; turned back by the torso's measured
      tilt it lands flat. The sign is the stance term's opposite: with the foot free, a positive
      ankle roll turns the foot, not the body;
    - the feet put down at the plan's heading (zero yaw): with ``psi_f = k_yaw s_f yaw_f`` (0 in the
      air), the legs get ``Y (psi_right - psi_left)``, ``Y`` the joint direction that yaws the right
      foot against the left (:func:`~smclab.planning.nao.turning.yaw_jacobian`, mostly the coupled
      hip yaw-pitch pair). In single support the swing foot turns by ``-psi_stance`` and lands
      square to the plan's heading; in double support the legs agree with the feet's measured
      relative yaw.

    - with the soles' FSRs (:mod:`~smclab.planning.nao.foot_feedback`): ``support_load``
      (N) > 0 makes each leg's stance weight ``s_i`` in the ankle, hip and levelling terms
      its foot's measured load over ``support_load`` (at most 1) instead of the plan's
      schedule; ``k_cop_pitch``, ``k_cop_roll`` (rad per m) turn each leg's ankle by
      ``r_i (k_cop_pitch e_x, -k_cop_roll e_y)``, ``e`` the plan's ZMP minus the FSRs' CoP
      in the stance feet's heading (``r_i`` the shared stance weights of the rate terms);
      ``k_force`` (m) is Kajita's foot-force-difference control: with both feet down
      (weight ``min(s_left, s_right)``), the left foot's wanted share of the load is where
      the plan's ZMP lies between the soles (0..1), and the left leg lengthens, the right
      shortens, by ``k_force / 2`` per unit of the share's error (through the IK's
      Jacobian of the torso's height, per leg).

    The signs follow the NAO's joint axes (its V5 description: the pitch axes along +y, the roll
    axes along +x).

    All zero turns the feedback off: the references are the plan's.
    """

    k_ankle: float = 0.0
    d_ankle: float = 0.0
    k_hip: float = 0.0
    d_hip: float = 0.0
    k_com: float = 0.0
    d_com: float = 0.0
    k_foot: float = 0.0
    k_yaw: float = 0.0
    k_level: float = 0.0
    support_load: float = 0.0
    k_cop_pitch: float = 0.0
    k_cop_roll: float = 0.0
    k_force: float = 0.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{field.name} must be finite and >= 0, got {value!r}")

    @property
    def active(self):
        """Whether any gain is non-zero."""
        return any(getattr(self, f.name) for f in dataclasses.fields(self))

    @property
    def reads_fsr(self):
        """Whether the feedback reads the soles' FSRs (``support_load`` or a CoP gain)."""
        return bool(self.support_load or self.k_cop_pitch or self.k_cop_roll or self.k_force)


def torso_jacobian(walk, step=1e-4, axes=(0, 1)):
    """``d q / d (torso x, y)`` of the leg IK along the plan: (K, n, 2), the feet held
    (``axes``: other torso axes, 2 for its height).

    Central differences of :func:`~smclab.planning.nao.ik.nao_legs_ik` over the whole plan,
    once, so the engine's torso shift costs one small product per tick instead of an IK.
    """
    out = np.empty((walk.times.size, len(walk.joint_names), len(axes)))
    for k, axis in enumerate(axes):
        delta = np.zeros(3)
        delta[axis] = step
        plus, minus = (plan_legs_ik(walk, walk.torso + sign * delta) for sign in (1.0, -1.0))
        out[:, :, k] = np.delete(plus - minus, 6, axis=1) / (2 * step)
    return out


def _roll_pitch(quaternion):
    """Roll and pitch (ZYX Euler angles) of a unit quaternion ``(w, x, y, z)``, as floats."""
    w, x, y, z = (float(c) for c in quaternion)
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(min(1.0, max(-1.0, 2 * (w * y - z * x))))
    return roll, pitch


def _heading_rates(quaternion, rates, cos=math.cos, sin=math.sin, atan2=math.atan2):
    """World roll and pitch rates ``(w_x, w_y)`` turned into the heading of the unit
    quaternion ``(w, x, y, z)``, as the torso's gyro reads them (with ``cos``, ``sin`` and
    ``atan2`` of :mod:`pydrake.symbolic`, symbolically)."""
    w, x, y, z = quaternion
    yaw = atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    c, s = cos(yaw), sin(yaw)
    return np.array([c * rates[0] + s * rates[1], -s * rates[0] + c * rates[1]])


def _attitude_gains(names, gains):
    """The attitude terms' gains per leg (2, n, 4), rad of joint per ``[roll, pitch, w_x,
    w_y]``: the stance legs' (ankle and hip) and the swing foot's levelling (module doc)."""
    n = len(names)
    index = {name: k for k, name in enumerate(names)}
    stance, level = np.zeros((2, n, 4)), np.zeros((2, n, 4))
    for leg, side in ((0, "L"), (1, "R")):
        for joint, axis, k, d in (("AnklePitch", 1, gains.k_ankle, gains.d_ankle),
                                  ("AnkleRoll", 0, gains.k_ankle, gains.d_ankle),
                                  ("HipPitch", 1, gains.k_hip, gains.d_hip),
                                  ("HipRoll", 0, gains.k_hip, gains.d_hip)):
            if side + joint in index:
                stance[leg, index[side + joint], axis] = k
                stance[leg, index[side + joint], 2 + axis] = d
        for joint, axis in (("AnkleRoll", 0), ("AnklePitch", 1)):
            if side + joint in index:
                level[leg, index[side + joint], axis] = -gains.k_level
    return stance, level


class WalkFeedback(LeafSystem):
    """Joint-reference corrections (2n: positions, then zero velocities) from the torso's
    attitude and the CoM. Input ``plant_state``; output ``correction`` (direct feedthrough,
    no state; recomputed only when time or the input changes).

    Parameters
    ----------
    walk : WalkPlan
        The plan (its joint names in actuator order, torso, soles, CoM and swing schedule).
    gains : BalanceGains
    plant : MultibodyPlant
        A bare copy of the robot's plant, for the measured CoM (its state is ``q`` then ``v``;
        the base quaternion is ``q[0:4]``, its angular velocity ``v[0:3]``).
    offsets : bool
        The input ends with the step adjustment's world offsets of the plan (6: left foot,
        right foot, torso; :mod:`~smclab.planning.nao.step_adjustment`): the CoM, foothold
        and CoP terms then refer to the plan moved by them.
    """

    def __init__(self, walk, gains, plant, offsets=False):
        super().__init__()
        names = walk.joint_names
        n = len(names)
        self._gains, self._plant = gains, plant
        self._context = plant.CreateDefaultContext()
        self._nq = plant.num_positions()
        self._ankles = [plant.GetBodyByName(b) for b in ("l_ankle", "r_ankle")]
        self._gain, self._level_gain = _attitude_gains(names, gains)
        self._uses_com = bool(gains.k_com or gains.d_com)
        self._uses_feet = bool(gains.k_foot or gains.k_yaw)
        self._uses_cop = bool(gains.k_cop_pitch or gains.k_cop_roll)
        self._cop_gain = cop_ankle_gains(names, gains.k_cop_pitch, gains.k_cop_roll)
        self._nx = plant.num_positions() + plant.num_velocities()
        # Per leg, which joints are its own (HipYawPitch: the coupled pair; its IK rows are 0).
        self._leg = np.array([[name.startswith(side) for name in names] for side in "LR"],
                             float)
        # The plan, one row per sample: weights, CoM, CoM velocity, ankles (x, y), the left
        # foot's support share, the torso Jacobian (2n) and the yaw direction (n).
        size = walk.times.size
        share = support_share(walk.times, walk.swing)
        jacobian = (torso_jacobian(walk).reshape(size, -1) if self._uses_com or gains.k_foot
                    else np.zeros((size, 2 * n)))
        yaw = yaw_jacobian(walk, plant, share) if gains.k_yaw else np.zeros((size, n))
        columns = [smoothed_stance(walk.times, walk.swing), walk.com[:, :2],
                   walk.com_velocity[:, :2], walk.left_sole[:, :2], walk.right_sole[:, :2],
                   share, jacobian, yaw, walk.zmp_reference[:, :2]]
        if gains.k_force:  # each leg's joints per m of its length: the torso's height
            columns.append(torso_jacobian(walk, axes=(2,))[:, :, 0])
        self._turning = walk.yaws is not None
        if self._turning:  # the feet's planned yaws, last
            columns.append(walk.yaws[:, 1:])
        self._table = np.column_stack(columns)
        self._t0, self._dt = float(walk.times[0]), float(walk.times[1] - walk.times[0])
        self._n = n
        # The input: the plant's state, the eight FSRs (reading them), the plan's offsets.
        self._offsets = bool(offsets)
        self.DeclareVectorInputPort("plant_state", self._nx + (8 if gains.reads_fsr else 0)
                                    + (6 if offsets else 0))
        self.DeclareVectorOutputPort(
            "correction", BasicVector(2 * n), self._calc,
            prerequisites_of_calc={self.time_ticket(), self.all_input_ports_ticket()})

    def _row(self, t):
        s = (t - self._t0) / self._dt
        i = min(max(int(math.floor(s)), 0), self._table.shape[0] - 2)
        f = min(max(s - i, 0.0), 1.0)
        return self._table[i] + f * (self._table[i + 1] - self._table[i])

    def _feet(self):
        """Measured (x, y, yaw) of the feet (2, 3), left then right (the context holds the
        state). The point is on the sole under the ankle, not at the ankle 45 mm above it: a
        foot rocking on a sole edge barely moves it, so rocking is not read as an offset."""
        out = np.empty((2, 3))
        for k, body in enumerate(self._ankles):
            pose = self._plant.EvalBodyPoseInWorld(self._context, body)
            rotation = pose.rotation().matrix()
            out[k, :2] = (pose.translation() - FOOT_HEIGHT * rotation[:, 2])[:2]
            out[k, 2] = math.atan2(rotation[1, 0], rotation[0, 0])
        return out

    def _footholds(self, row, weight, feet):
        """Leg corrections (n,) putting the feet on their planned footholds and heading
        (module doc)."""
        n, gains = self._n, self._gains
        offsets = gains.k_foot * weight[:, np.newaxis] * (feet[:, :2] - row[6:10].reshape(2, 2))
        offsets = np.minimum(np.maximum(offsets, -MAX_SHIFT), MAX_SHIFT)
        torso = row[10] * offsets[0] + (1.0 - row[10]) * offsets[1]
        jacobian = row[11:11 + 2 * n].reshape(n, 2)
        measured = feet[:, 2]
        if self._turning:  # against the plan's yaws, wrapped to (-pi, pi]
            measured = (measured - row[-2:] + math.pi) % (2 * math.pi) - math.pi
        yaw = gains.k_yaw * weight * measured
        return (self._leg[0] * (jacobian @ (torso - offsets[0]))
                + self._leg[1] * (jacobian @ (torso - offsets[1]))
                + row[11 + 2 * n:11 + 3 * n] * (yaw[1] - yaw[0]))

    def _force_difference(self, row, support, fsr, feet):
        """Leg corrections (n,) of the foot-force difference control (module doc)."""
        loads = np.asarray(fsr, float).reshape(2, 4).sum(axis=1)
        if not loads.sum() > 0:
            return np.zeros(self._n)
        left, right = feet[0, :2], feet[1, :2]
        span = left - right
        target = row[11 + 3 * self._n:13 + 3 * self._n]
        wanted = min(max(float((target - right) @ span / (span @ span)), 0.0), 1.0)
        error = wanted - loads[0] / loads.sum()
        lengthen = 0.5 * self._gains.k_force * min(support[0], support[1]) * error
        return row[13 + 3 * self._n:13 + 4 * self._n] * (lengthen * (self._leg[0] - self._leg[1]))

    def _com_shift(self, row, weight, ankles):
        """Torso shift (2,) against the CoM's error from the plan, relative to the stance feet
        (the plant context already holds the state)."""
        plant, context = self._plant, self._context
        com = plant.CalcCenterOfMassPositionInWorld(context)[:2]
        vcom = plant.CalcCenterOfMassTranslationalVelocityInWorld(context)[:2]
        share = weight / max(weight[0] + weight[1], 1e-9)
        feet = share[0] * ankles[0] + share[1] * ankles[1]
        planned_feet = share[0] * row[6:8] + share[1] * row[8:10]
        error = (com - feet) - (row[2:4] - planned_feet)
        rate = vcom - row[4:6]
        return -(self._gains.k_com * error + self._gains.d_com * rate)

    def correction(self, t, plant_state, fsr=None, offsets=None):
        """The position corrections (n,) at time ``t`` for ``plant_state`` (and the eight
        ``fsr`` readings, N, when the gains read them; the plan's ``offsets`` (6,), m), in
        numpy."""
        x = np.asarray(plant_state)
        signals = np.concatenate([_roll_pitch(x[:4]), x[self._nq:self._nq + 2]])
        if self._turning:  # the gyro's rates in the torso's heading
            signals[2:] = _heading_rates(x[:4], signals[2:])
        row = self._row(t)
        if offsets is not None:  # the plan moved by the step adjustment
            zmp = slice(11 + 3 * self._n, 13 + 3 * self._n)
            row[2:4] += offsets[4:6]
            row[6:10] += offsets[:4]
            row[zmp] += offsets[4:6]
        weight = row[:2]
        support = (measured_support(fsr, self._gains.support_load)
                   if self._gains.support_load else weight)
        rates = support / max(1.0, support[0] + support[1])  # the legs share the rate terms
        out = (support @ (self._gain[:, :, :2] @ signals[:2])
               + rates @ (self._gain[:, :, 2:] @ signals[2:])
               + (1.0 - support) @ (self._level_gain @ signals))
        if self._uses_com or self._uses_feet or self._uses_cop or self._gains.k_force:
            self._plant.SetPositionsAndVelocities(self._context, x)
            feet = self._feet()
        if self._uses_cop:
            zmp = measured_zmp(fsr, feet)
            if zmp is not None:
                heading = (support @ feet[:, 2]) / max(support[0] + support[1], 1e-9)
                c, s = math.cos(heading), math.sin(heading)
                ex, ey = row[11 + 3 * self._n:13 + 3 * self._n] - zmp
                error = np.array([c * ex + s * ey, -s * ex + c * ey])
                out = out + rates @ (self._cop_gain @ error)
        if self._gains.k_force:
            out = out + self._force_difference(row, support, fsr, feet)
        if self._uses_com:
            shift = np.minimum(np.maximum(self._com_shift(row, weight, feet[:, :2]),
                                          -MAX_SHIFT), MAX_SHIFT)
            out = out + row[11:11 + 2 * self._n].reshape(self._n, 2) @ shift
        if self._uses_feet:
            out = out + self._footholds(row, weight, feet)
        return out

    def _calc(self, context, output):
        x = self.get_input_port(0).Eval(context)
        value = np.zeros(2 * self._n)
        extra = {}
        if self._gains.reads_fsr:
            extra["fsr"] = x[self._nx:self._nx + 8]
        if self._offsets:
            extra["offsets"] = x[x.size - 6:]
        value[:self._n] = self.correction(context.get_time(), x[:self._nx], **extra)
        output.SetFromVector(value)


class AttitudeFeedback(Diagram):
    """:class:`WalkFeedback`'s torso-attitude terms alone, in C++ (no Python per read).

    The stance legs' ankle and hip terms and the swing foot's levelling (``k_ankle``,
    ``d_ankle``, ``k_hip``, ``d_hip``, ``k_level``; the CoM and foot gains are ignored): the
    plan's stance weights from a ``TrajectorySource`` (linear between the plan's samples, as
    :class:`WalkFeedback` reads them) and the inertial unit's angles and rates from the base's
    quaternion and angular velocity, in one ``SymbolicVectorSystem``; with a ``support_load``,
    the weights the soles' FSRs measure (input ``fsr``, :func:`~smclab.planning.nao.
    foot_feedback.support_system`). Equal to
    :class:`WalkFeedback` with the CoM and foot gains zeroed, to round-off. Input
    ``plant_state``, output ``correction`` (2n: positions, then zero velocities).

    Parameters
    ----------
    walk, gains, plant
        As :class:`WalkFeedback`.
    """

    def __init__(self, walk, gains, plant):
        super().__init__()
        names = walk.joint_names
        n, nq = len(names), plant.num_positions()
        stance, level = _attitude_gains(names, gains)
        x = np.array([sym.Variable(f"x{i}") for i in range(nq + plant.num_velocities())])
        weight = np.array([sym.Variable("s_left"), sym.Variable("s_right")])
        w, qx, qy, qz = x[:4]
        roll = sym.atan2(2 * (w * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
        pitch = sym.asin(sym.min(1.0, sym.max(-1.0, 2 * (w * qy - qz * qx))))
        signals = np.array([roll, pitch, x[nq], x[nq + 1]])
        if walk.yaws is not None:  # turning: the gyro's rates in the torso's heading
            signals[2:] = _heading_rates(x[:4], signals[2:], sym.cos, sym.sin, sym.atan2)
        total = sym.max(1.0, weight[0] + weight[1])
        share = [weight[0] / total, weight[1] / total]
        out = [sym.Expression(0.0)] * (2 * n)
        def dot(coefficients, part=slice(None)):  # the non-zero terms only: small trees
            return sum((c * z for c, z in zip(coefficients[part], signals[part]) if c),
                       sym.Expression(0.0))

        angles, rates = slice(0, 2), slice(2, 4)
        for j in range(n):
            terms = [weight[leg] * dot(stance[leg, j], angles)
                     + share[leg] * dot(stance[leg, j], rates)
                     + (1 - weight[leg]) * dot(level[leg, j])
                     for leg in range(2) if stance[leg, j].any() or level[leg, j].any()]
            if terms:
                out[j] = sum(terms[1:], terms[0])
        builder = DiagramBuilder()
        if gains.support_load:  # the stance weights the FSRs measure
            weights = builder.AddNamedSystem("stance_weights",
                                             support_system(gains.support_load))
            builder.ExportInput(weights.get_input_port(), "fsr")
        else:
            weights = builder.AddNamedSystem("stance_weights", TrajectorySource(
                PiecewisePolynomial.FirstOrderHold(
                    walk.times, smoothed_stance(walk.times, walk.swing).T)))
        mux = builder.AddNamedSystem("mux", Multiplexer([x.size, 2]))
        law = builder.AddNamedSystem("attitude", SymbolicVectorSystem(
            input=np.concatenate([x, weight]), output=out))
        builder.Connect(weights.get_output_port(), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(), law.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "plant_state")
        builder.ExportOutput(law.get_output_port(), "correction")
        builder.BuildInto(self)


def averaged_rates(builder, plant, period):
    """Add to ``builder`` a filter of the plant's state that the engine reads: the positions as
    they are, each velocity the mean of its value now and at the latest instant ``k period``
    before now (a ``ZeroOrderHold`` of the state on that grid). Returns ``(inputs, output)``:
    the input ports to feed the plant's state and the filtered state's output port.

    On the grid this is the two-tap mean ``(v_k + v_{k-1}) / 2``: a zero at the cycle's Nyquist
    frequency, a gain of ``cos(pi f period)`` and half a cycle's lag below it. A rate term read
    once per cycle and acting a cycle later closes the loop ``u_k = -g (u_{k-1} - u_{k-2})``
    (``g`` the rate gain times the share of a command the body follows within a cycle, over
    the period), stable for ``g < 1/2`` and unstable at the Nyquist frequency above it; on the
    mean rates the loop is ``u_k = -(g / 2) (u_{k-1} - u_{k-3})``, stable up to ``g`` = 1.4.
    """
    nq, nv = plant.num_positions(), plant.num_velocities()
    nx = nq + nv
    previous = builder.AddNamedSystem("previous_state", ZeroOrderHold(period, nx))
    mux = builder.AddNamedSystem("state_and_previous", Multiplexer([nx, nx]))
    gain = np.zeros((nx, 2 * nx))
    gain[:nq, :nq] = np.eye(nq)
    gain[nq:, nq:nx] = gain[nq:, nx + nq:] = 0.5 * np.eye(nv)
    mean = builder.AddNamedSystem("averaged_rates", MatrixGain(gain))
    builder.Connect(previous.get_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), mean.get_input_port())
    return (mux.get_input_port(0), previous.get_input_port()), mean.get_output_port()


class BalancedReference(Diagram):
    """The plan's joint reference plus :class:`WalkFeedback`.

    Input port ``plant_state`` (and ``fsr``, the soles' eight FSRs, when ``gains`` read
    them); output ports ``desired_state`` (2n) and
    ``desired_acceleration`` (n, the plan's). Parameters as :class:`WalkFeedback`, and
    ``rate_period`` (s, optional): given, the feedback reads the plant's velocities (the gyro,
    the CoM's rate) as their mean over the latest two instants of that grid
    (:func:`averaged_rates`), its positions as they are; and ``period`` (s, optional): the
    engine's cycle. Given, the feedback runs at the instants
    ``k period`` and is held between them (:class:`~smclab.systems.sampled.GridSampled`,
    ``hold`` its way between the instants: ``"zero"``, ``"ramp"`` or ``"extrapolate"``) while
    the plan moves at the law's rate; with ``hold="zero"`` at those instants the reference is
    the one without a period. Default: the feedback at every read. With a period and
    ``live_attitude``, only the CoM and foot terms (the kinematics, the costly Python) go on
    the grid; the torso-attitude terms run at every read in C++ (:class:`AttitudeFeedback`),
    and the sum at the grid instants is the whole engine's to round-off (with ``"zero"`` or
    ``"extrapolate"``). With ``step_adjustment`` (a :class:`~smclab.planning.nao.
    step_adjustment.StepAdjustment`; needs a ``period``), the step adjustment's joint
    corrections are added and the grid feedback refers to the plan it moves.
    """

    def __init__(self, walk, gains, plant, period=None, hold="zero", live_attitude=False,
                 rate_period=None, step_adjustment=None):
        super().__init__()
        if step_adjustment is not None and period is None:
            raise ValueError("step_adjustment runs on the engine's cycle: set feedback_period")
        n = walk.trajectory.rows()
        builder = DiagramBuilder()
        plan = builder.AddNamedSystem("plan", TrajectoryReference(walk.trajectory))
        systems, grid_gains = [], gains
        if period is not None and live_attitude:  # the attitude terms at every read, in C++
            systems.append(builder.AddNamedSystem(
                "attitude_feedback", AttitudeFeedback(walk, gains, plant)))
            grid_gains = dataclasses.replace(gains, **{f: 0.0 for f in _ATTITUDE_TERMS})
        feedback = WalkFeedback(walk, grid_gains, plant, offsets=step_adjustment is not None)
        if period is not None:
            feedback = GridSampled(feedback, period, hold)
        systems.append(builder.AddNamedSystem("walk_feedback", feedback))
        corrections = [system.get_output_port() for system in systems]
        nx = plant.num_positions() + plant.num_velocities()
        state_ports, fsr_ports, offsets = [], [], None
        if step_adjustment is not None:
            state, fsr, correction, offsets = add_step_adjustment(
                builder, walk, step_adjustment, plant, period, torso_jacobian(walk))
            corrections.append(correction)
            state_ports.append(state)
            fsr_ports.extend([fsr] if fsr is not None else [])
        adder = builder.AddNamedSystem("add_correction", Adder(1 + len(corrections), 2 * n))
        builder.Connect(plan.GetOutputPort("desired_state"), adder.get_input_port(0))
        for k, correction in enumerate(corrections):
            builder.Connect(correction, adder.get_input_port(1 + k))
        for feedback in systems:
            port = feedback.GetInputPort("plant_state")
            if port.size() > nx:  # the grid feedback reads the state, the FSRs, the offsets
                sizes = [nx] + ([8] if grid_gains.reads_fsr else []) + ([6] if offsets else [])
                mux = builder.AddNamedSystem("state_and_fsr", Multiplexer(sizes))
                builder.Connect(mux.get_output_port(), port)
                port = mux.get_input_port(0)
                if grid_gains.reads_fsr:
                    fsr_ports.append(mux.get_input_port(1))
                if offsets is not None:
                    builder.Connect(offsets, mux.get_input_port(len(sizes) - 1))
            if feedback.HasInputPort("fsr"):
                fsr_ports.append(feedback.GetInputPort("fsr"))
            state_ports.append(port)
        if rate_period is not None:
            inputs, read = averaged_rates(builder, plant, rate_period)
            for port in state_ports:
                builder.Connect(read, port)
            state_ports = list(inputs)
        for name, ports in (("plant_state", state_ports), ("fsr", fsr_ports)):
            for k, port in enumerate(ports):
                if k:
                    builder.ConnectInput(name, port)
                else:
                    builder.ExportInput(port, name)
        builder.ExportOutput(adder.get_output_port(), "desired_state")
        builder.ExportOutput(plan.GetOutputPort("desired_acceleration"), "desired_acceleration")
        builder.BuildInto(self)
