"""The NAO paper's humanoid (NAO V5) as a robot description."""

import dataclasses
import functools

import numpy as np
from pydrake.math import RigidTransform
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams.robots.base import Plan, Robot
from smclab.diagrams.robots.nao_kicks import KICK, NaoKicks
from smclab.diagrams.robots.nao_options import NaoOptions
from smclab.diagrams.robots.nao_sensing import SensedReference
from smclab.diagrams.robots.nao_sensor_options import check_sensing
from smclab.models.plants import make_nao_plant
from smclab.models.terrain import Carpet
from smclab.planning.nao.balance import BalancedReference
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.speed import SPEED_PLANS, speed_parameters
from smclab.planning.nao.walk import plan_walk
from smclab.systems.actuators import PdServoGains
from smclab.systems.references import TrajectoryReference
from smclab.systems.sampled import HOLDS

__all__ = ["KICK", "Nao", "NaoOptions"]

#: The robot has fallen when the torso origin (0.315 m high when walking) drops below this (m)
#: or the torso tilts more than FALL_TILT (rad) from upright.
FALL_HEIGHT = 0.22
FALL_TILT = 0.8
SOLE_DEPTH = 0.04511  # the sole plane below the ankle frame (NAO V5 documentation)
SOLE_SPHERE = 0.005  # the radius of the sole's contact spheres (nao_v5.urdf)

def _sole(y_sign):
    """The foot's ground contact points in its ankle frame: its four sole spheres' lowest
    points (nao_v5.urdf: x -0.05 and 0.10, y -0.033 and 0.045 on the left foot, mirrored on
    the right, on the sole plane)."""
    ys = (-0.033, 0.045) if y_sign > 0 else (-0.045, 0.033)
    return np.array([[x, y, -SOLE_DEPTH] for x in (-0.05, 0.10) for y in ys])


@functools.cache
def _shared_kinematics_plant(time_step):
    """A bare NAO plant shared within the process (read by contexts of its own, never changed)."""
    return make_nao_plant(None, time_step)


class Nao(NaoKicks, Robot):
    """NAO V5 on a seeded, slightly uneven carpet, joints behind position servos.

    Timing: plant step 1 ms; the controller (and the log) at 10 ms, the
    NAO's DCM cycle; the servo ``tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`` acts at every
    plant step on the held command. The transmission is that servo (``PdServoGains``): the
    PD law is the stock servo itself (``q_cmd = q_d``); any other law drives it through the
    torque-to-position transformer. Disturbance sizing: the ``kicks`` scenario's ball speed,
    as a percentage of :data:`KICK`'s (kicks only). Scenarios ``straight``, ``right`` (side
    steps), ``kicks`` (straight, hit by a ball at 4 s and 10 s), ``stand`` (both feet down,
    still, for the run's duration), and the speed plans of
    :data:`~smclab.planning.nao.speed.SPEED_PLANS` (``forward_10`` ... ``forward_25``,
    ``side_10``: the speed in cm/s) and ``speed`` (the walk at ``options.walk.command``).

    Default gains per law: ``models/nao/robot.yaml`` (the PD: the servo's
    ``PdServoGains``).
    """

    name = "nao"
    scenarios = ("straight", "right", "kicks", "stand", "speed", *SPEED_PLANS)
    default_scenario = "straight"
    period = 0.01  # the NAO DCM cycle
    # Logged at the DCM cycle whatever the law's period: a 1 ms law's walk is measured on the
    # same samples as the stock servo's, and its Python ZMP/CoP loggers run 10 times less.
    log_period = 0.01
    plant_time_step = 1e-3
    needs_discrete_plant = True  # the hip yaw-pitch coupler constraint
    default_duration = 14.0
    feet = ("l_ankle", "r_ankle")
    servo = PdServoGains()

    @property
    def min_step(self):
        """Touchdowns count as steps this far (m) from the foot's last foothold: half the
        walk's step length."""
        return self.options.walk.step_length / 2
    sole_corners = {"l_ankle": _sole(+1), "r_ankle": _sole(-1)}

    def add_plant(self, builder, scenario, seed, time_step, ground=None, duration=None,
                  visual=True):
        """The plant on the seeded carpet; ``ground.roughness``: its tallest tile (m). The
        carpet holds the tiles of :meth:`carpet_tiles` for a run of ``duration`` s (``None``:
        the whole plan), with their visual geometry if ``visual`` (only a visualizer draws it;
        contact reads the collision geometry alone)."""
        rough = ground is not None and ground.roughness is not None
        carpet = Carpet(seed=seed, max_height=ground.roughness) if rough else Carpet(seed=seed)
        return make_nao_plant(builder, time_step, carpet,
                              carpet_tiles=self.carpet_tiles(scenario, carpet, duration),
                              carpet_visual=visual), carpet

    def carpet_margin(self):
        """``robot.yaml``'s ``carpet_margin`` (m), or ``None`` (every tile) for a walk with
        step adjustment, whose feet land off the plan."""
        margin = self.data.carpet_margin
        if margin is not None and not (np.isfinite(margin) and margin >= 0):
            raise ValueError(f"carpet_margin must be finite and >= 0 m, got {margin!r}")
        return None if self.options.step_adjustment is not None else margin

    def carpet_tiles(self, scenario, carpet, duration=None):
        """The tiles of ``carpet`` (a boolean mask; ``None``: all) within
        :meth:`carpet_margin` of the area the plan of ``scenario`` puts its soles on up to
        ``duration`` s (``None``: the whole plan; the first plan sample after it included):
        of a disc around each planned sole origin holding its contact spheres at any yaw."""
        margin = self.carpet_margin()
        if margin is None:
            return None
        if duration is not None and not (np.isfinite(duration) and duration > 0):
            raise ValueError(f"duration must be finite and > 0 s, got {duration!r}")
        walk, _ = self._walk(scenario, carpet.max_height, duration)
        radius = SOLE_SPHERE + max(float(np.max(np.hypot(c[:, 0], c[:, 1])))
                                   for c in self.sole_corners.values())
        rows = walk.times.size if duration is None else min(
            walk.times.size, int(np.searchsorted(walk.times, duration, side="right")) + 1)
        soles = np.vstack([walk.left_sole[:rows, :2], walk.right_sole[:rows, :2]])
        return carpet.tiles_near(soles, radius + margin)

    def _walk(self, scenario, max_height, duration=None):
        """The walk of ``scenario`` and its parameters (a speed plan's from its rule), planned
        on the carpet's mean height, so the feet land on average neither high nor low."""
        params = self.options.walk
        command = params.command if scenario == "speed" else SPEED_PLANS.get(scenario)
        if command is not None:  # the metadata report the speed rule's step and timing
            _, params = speed_parameters(command, params)
        # Only the stand plan's length is the run's; a walk's follows from its steps, so the
        # carpet's footprint and the run share one cached plan.
        walk = plan_walk(scenario, params, ground_height=max_height / 2,
                         duration=duration if scenario == "stand" else None)
        return walk, params

    def kinematics_plant(self):
        return make_nao_plant(None, self.plant_time_step)

    def _engine_plant(self):
        """The walking engine's bare plant: one per process and time step for this class's
        :meth:`kinematics_plant`, so that what the engine derives from the plan alone (its yaw
        Jacobian) is computed once per plan (a subclass's own ``kinematics_plant``: a new one)."""
        if type(self).kinematics_plant is not Nao.kinematics_plant:
            return self.kinematics_plant()
        return _shared_kinematics_plant(self.plant_time_step)

    options_class = NaoOptions

    def check_options(self, options):
        if options.feedback_hold not in HOLDS:
            raise ValueError(f"feedback_hold must be one of {', '.join(HOLDS)}, got "
                             f"{options.feedback_hold!r}")
        period = options.feedback_period
        if period is not None and not (np.isfinite(period) and period > 0):
            raise ValueError(f"feedback_period must be > 0 s or None, got {period!r}")
        check_sensing(options.fsr, options.imu, options.encoders, options.sensor_delay,
                      options.observer)
        if options.balance.reads_fsr and options.fsr is None:
            raise ValueError("balance.support_load, k_cop_pitch, k_cop_roll, k_force and "
                             "k_force_rate read the soles' FSRs: set fsr")
        adjustment = options.step_adjustment
        if adjustment is not None and period is None:
            raise ValueError("step_adjustment runs on the engine's cycle: set feedback_period")
        if adjustment is not None and adjustment.blend > 0 and options.fsr is None:
            raise ValueError("step_adjustment.blend > 0 reads the soles' FSRs: set fsr")

    def _reference(self, walk, duration, seed):
        options = self.options
        if not options.balance.active and options.step_adjustment is None:
            return TrajectoryReference(walk.trajectory)
        cycle = options.feedback_period or self.period
        sensed = not (options.fsr is None and options.imu is None and options.encoders is None)
        engine = BalancedReference(walk, options.balance, self._engine_plant(),
                                   period=options.feedback_period, hold=options.feedback_hold,
                                   live_attitude=options.live_attitude,
                                   rate_period=cycle if options.average_rates else None,
                                   step_adjustment=options.step_adjustment,
                                   lag=options.sensor_delay * cycle if sensed else 0.0)
        if not sensed:
            return engine
        return SensedReference(engine, self.kinematics_plant(), walk.joint_names,
                               fsr=options.fsr, imu=options.imu, encoders=options.encoders,
                               delay=options.sensor_delay, period=cycle, seed=seed,
                               duration=duration, observer=options.observer,
                               servo=self.servo, posture=walk.initial_positions())

    def plan(self, scenario, duration, terrain):
        walk, params = self._walk(scenario, terrain.max_height, duration)
        stance = np.column_stack([walk.swing != 1, walk.swing != 2]).astype(float)
        return Plan(
            make_reference=lambda: self._reference(walk, duration, terrain.seed),
            stance=PiecewisePolynomial.ZeroOrderHold(walk.times, stance.T),
            zmp_desired=lambda t: np.column_stack(
                [np.interp(t, walk.times, walk.zmp_reference[:, i]) for i in range(2)]),
            source=walk,
            metadata={
                "carpet": {"max_height": terrain.max_height, "tile": terrain.tile,
                           "seed": terrain.seed, "margin": self.carpet_margin()},
                "walk": {"step_length": params.step_length, "side_step": params.side_step,
                         "num_steps": len(walk.footsteps.steps), "clearance": params.clearance,
                         "hip_height": params.hip_height, "step_period": params.timing.period,
                         "zmp_forward": params.zmp_forward, "zmp_inward": params.zmp_inward,
                         "swing_lift": params.swing_lift, "swing_land": params.swing_land,
                         "zmp_iterations": params.zmp_iterations,
                         "double_support": params.timing.double_support,
                         "com_height": walk.com_height,
                         "land_times": [s.land_time for s in walk.footsteps.steps]},
                "balance": dataclasses.asdict(self.options.balance)})

    def set_initial_state(self, plant, plant_context, plan, terrain):
        """Stand on the plan's first posture, soles just touching the carpet."""
        walk = plan.source
        for name, angle in zip(LEG_JOINTS, walk.initial_positions()):
            plant.GetJointByName(name).set_angle(plant_context, angle)
        feet = np.array([walk.left_sole[0, :2], walk.right_sole[0, :2]])
        # Highest tile under any sole corner, so no sphere starts inside the carpet.
        corners = np.array([[dx, dy] for dx in (-0.055, 0.105) for dy in (-0.05, 0.05)])
        top = max(float(np.max(terrain.height_at(*(foot + corners).T))) for foot in feet)
        torso = walk.torso[0].copy()
        torso[2] += top - terrain.max_height / 2 + 5e-4
        plant.SetFreeBodyPose(plant_context, plant.GetBodyByName("torso"),
                              RigidTransform(torso))
        plant.SetVelocities(plant_context, np.zeros(plant.num_velocities()))

    def fallen(self, plant_q):
        q = np.atleast_2d(plant_q)
        tilt = np.arccos(np.clip(1 - 2 * (q[:, 1] ** 2 + q[:, 2] ** 2), -1, 1))
        return (q[:, 6] < FALL_HEIGHT) | (tilt > FALL_TILT)

    def base_position(self, plant_q):
        return np.atleast_2d(plant_q)[:, 4:7]

    def base_yaw(self, plant_q):
        w, x, y, z = np.atleast_2d(plant_q)[:, :4].T
        return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y**2 + z**2))

    def diagnostics(self, plant_q, plan, plant_rate_logs, time_step):
        plant = self.kinematics_plant()
        left = plant.GetJointByName("LHipYawPitch").position_start()
        right = plant.GetJointByName("RHipYawPitch").position_start()
        out = {"coupler_max_error": float(np.max(np.abs(plant_q[:, left] - plant_q[:, right]))),
               "planned_steps": len(plan.source.footsteps.steps)}
        if plant_rate_logs and "kick_force" in plant_rate_logs:
            # Total over the run, as the discrete plant received it (held over each step).
            force = plant_rate_logs["kick_force"]
            out["applied_impulse"] = float(np.sum(np.linalg.norm(force, axis=1)) * time_step)
        return out
