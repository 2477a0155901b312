"""The gains of the walking engine's online feedback (:class:`BalanceGains`) and its bounds.

:class:`BalanceGains` states each term of :class:`~smclab.planning.nao.walk_feedback.WalkFeedback`
and its sign; :data:`MAX_SHIFT` bounds the torso shift and the foothold offsets.
"""

import dataclasses

import numpy as np

__all__ = ["MAX_SHIFT", "BalanceGains"]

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
      Jacobian of the torso's height, per leg);
    - ``k_force_rate`` (m/s per unit of the share's error) and ``force_decay`` (1/s): the same
      control in Kajita's damping form, the length difference integrating the share's error
      and leaking back at ``force_decay``, on the engine's cycle in C++
      (:class:`~smclab.planning.nao.force_difference.ForceDifference`; needs the engine's
      ``period``).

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
    k_force_rate: float = 0.0
    force_decay: float = 0.0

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
        """Whether the feedback reads the soles' FSRs (``support_load``, a CoP or a force
        gain)."""
        return bool(self.support_load or self.k_cop_pitch or self.k_cop_roll or self.k_force
                    or self.k_force_rate)
