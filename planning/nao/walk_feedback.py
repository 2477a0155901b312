"""The walking engine's feedback on the joint references, as one Python ``LeafSystem``.

:class:`WalkFeedback` turns the torso's attitude, the CoM's error from the plan, the feet's
offsets from their footholds and the soles' FSRs into joint-reference corrections, with the
terms and signs of :class:`~smclab.planning.nao.balance_gains.BalanceGains`.
"""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from smclab.planning.nao.attitude import attitude_gains, heading_rates, roll_pitch
from smclab.planning.nao.balance_gains import MAX_SHIFT
from smclab.planning.nao.foot_feedback import cop_ankle_gains, measured_support, measured_zmp
from smclab.planning.nao.ik import FOOT_HEIGHT
from smclab.planning.nao.schedule import smoothed_stance, support_share
from smclab.planning.nao.torso_jacobian import torso_jacobian
from smclab.planning.nao.turning import yaw_jacobian

__all__ = ["WalkFeedback"]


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
    lag : float
        The age of the measurements the input holds (s, >= 0; a sensor delay): the CoM,
        foothold and CoP terms compare them with the plan of ``t - lag``, the instant they
        were sampled, so that the plan's own motion over the delay is not read as an error;
        the stance weights and the Jacobians that turn the terms into joint corrections stay
        those of ``t``.
    """

    def __init__(self, walk, gains, plant, offsets=False, lag=0.0):
        super().__init__()
        if not (np.isfinite(lag) and lag >= 0):
            raise ValueError(f"lag must be finite and >= 0 s, got {lag!r}")
        self._lag = float(lag)
        names = walk.joint_names
        n = len(names)
        self._gains, self._plant = gains, plant
        self._context = plant.CreateDefaultContext()
        self._nq = plant.num_positions()
        self._ankles = [plant.GetBodyByName(b) for b in ("l_ankle", "r_ankle")]
        self._gain, self._level_gain = attitude_gains(names, gains)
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
        (:class:`~smclab.planning.nao.balance_gains.BalanceGains`)."""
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
        """Leg corrections (n,) of the foot-force difference control
        (:class:`~smclab.planning.nao.balance_gains.BalanceGains`)."""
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
        signals = np.concatenate([roll_pitch(x[:4]), x[self._nq:self._nq + 2]])
        if self._turning:  # the gyro's rates in the torso's heading
            signals[2:] = heading_rates(x[:4], signals[2:])
        row = self._row(t)
        if self._lag:  # the measured quantities' plan: the one of their sampling instant
            past = self._row(t - self._lag)
            row[2:10] = past[2:10]
            row[11 + 3 * self._n:13 + 3 * self._n] = past[11 + 3 * self._n:13 + 3 * self._n]
            if self._turning:
                row[-2:] = past[-2:]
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
