"""The exo paper's 7-link lower-limb exoskeleton walker as a robot description."""

import dataclasses

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams.disturbance import MultiSineTorque
from smclab.diagrams.robots.base import Plan, Robot
from smclab.models.plants import make_exo_plant
from smclab.models.terrain import Slope
from smclab.planning.exo.gait import GaitParameters, plan_gait
from smclab.planning.exo.leg_ik import EXO7_LEG
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.systems.foot_contact import FootContact
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.references import TrajectoryReference

__all__ = ["DOUBLE_SUPPORT", "FEET", "HUANG_GAIT", "SOLE_OFFSET", "Exo", "ExoOptions",
           "changes_only", "peak_nominal_torques", "settle_offset", "walk_plan"]

FEET = ("left_foot", "right_foot")
# Middle of the sole's contact points, in the foot frame (exo7.urdf: heel -0.040, toe 0.196,
# sole 0.06825 below the ankle).
SOLE_OFFSET = np.array([0.078, 0.0, -0.06825])
#: The toe and heel contact spheres (exo7.urdf): centres in the foot frame and radius.
TOE_CENTRE = np.array([EXO7_LEG.toe, 0.0, -0.05325])
HEEL_CENTRE = np.array([-EXO7_LEG.heel, 0.0, -0.05325])
SPHERE_RADIUS = 0.015
FALL_HEIGHT = 0.6     # m: hip below this = fallen (standing hip height 0.88 m)
FALL_PITCH = 0.8      # rad: trunk pitched beyond this = fallen
#: The ``huang`` scenario: the gait of the exo paper's Fig. 1 after Huang et al. (2001): heel
#: strike, toe-off and a hip that rises over single support. The values are ours (Huang's paper
#: was not available to check its typical values): ``strike_angle`` 0.1 rad, ``hip_rise``
#: 0.02 m, ``lift_off_angle`` 0.1 rad, the rolls splitting each DS (``lift_roll = strike_roll
#: = 0.5``, ``GaitParameters``). Its law's model follows the contacts (:meth:`Exo.stance_source`).
#: Measured, 10 s walks, nominal-model PD with the model 20 % heavier: toe-off 0 walks, 0.05 rad
#: falls at 5.2 s, 0.1 rad at 7.7 s (with the exact model 0.1 rad walks); the comparison's table
#: on this gait is the exo study's (``experiments/studies/exo.yaml``).
HUANG_GAIT = {"strike_angle": 0.1, "hip_rise": 0.02, "lift_off_angle": 0.1}
#: Where :class:`ExoOptions` may put the C++ laws' double-support solve.
DOUBLE_SUPPORT = ("python", "cpp")


def walk_plan(duration=10.0, gait=None, torso=None):
    """A gait plan with as many steps as fit in ``duration`` (at least one)."""
    gait = GaitParameters() if gait is None else gait
    fixed = (gait.start_hold + gait.initial_shift - gait.double_support + gait.final_shift)
    steps = max(1, int((duration - fixed - 0.2) // gait.step_period))
    gait = gait.replace(steps=steps)
    return plan_gait(gait, torso, duration=max(duration, gait.walking_time + 0.1))


def changes_only(hold):
    """The zero-order hold ``hold`` with a break only where its value changes: the same value
    at every time (its breaks are a subset of ``hold``'s, its segments the same constants),
    and a lookup that searches a few breaks instead of one per sample.

    Beyond its last break a hold keeps its last segment's value, so the sample at that break
    is never read; the result ends at the same time with that same segment.
    """
    times = np.asarray(hold.get_segment_times())
    if times.size < 3:
        return hold
    values = hold.vector_values(times[:-1])  # each segment's constant
    keep = np.concatenate([[0], 1 + np.flatnonzero(np.any(np.diff(values, axis=1) != 0,
                                                          axis=0))])
    samples = values[:, keep]
    return PiecewisePolynomial.ZeroOrderHold(np.append(times[keep], times[-1]),
                                             np.column_stack([samples, samples[:, -1]]))


def peak_nominal_torques(plan, model, sample_period=0.02):
    """Per-joint peak ``|tau_hat|`` along the plan (the 100 % disturbance level)."""
    t = np.arange(0.0, plan.duration, sample_period)
    q, v, a = plan.plant_motion(t)
    stance = plan.stance(t)
    peaks = np.zeros(model.num_actuators)
    for k in range(t.size):
        tau = model(np.concatenate([q[k], v[k]]), a[k, 3:], stance[k])
        peaks = np.maximum(peaks, np.abs(tau))
    return peaks


def settle_offset(plant, q, terrain=None):
    """Vertical shift putting the lowest sole point of pose ``q`` on the ground: z = 0, or
    ``terrain.height_at(x, y)`` (a :class:`~smclab.models.terrain.Slope`)."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    lowest = np.inf
    for foot in FEET:
        X = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot))
        for x in (-EXO7_LEG.heel, EXO7_LEG.toe):
            point = X @ np.array([x, 0.0, -EXO7_LEG.ankle_height])
            ground = 0.0 if terrain is None else float(terrain.height_at(point[0], point[1]))
            lowest = min(lowest, point[2] - ground)
    return -lowest


@dataclasses.dataclass(frozen=True)
class ExoOptions:
    """What a scenario may change in the exo's description.

    Attributes
    ----------
    torso : TorsoTrajectory or None
        The trunk pitch reference; ``None``: the gait's default.
    double_support : str
        Where the C++ laws' nominal model solves two flat feet: ``"python"`` (the default,
        ``NominalModel``'s solve, the rounding the shipped tuned sets are scored with) or
        ``"cpp"`` (:class:`~smclab.systems.double_support.DoubleSupportInverseDynamics`, no
        Python in double support, equal to round-off).
    """

    torso: TorsoTrajectory | None = None
    double_support: str = "python"

    def __post_init__(self):
        if self.double_support not in DOUBLE_SUPPORT:
            raise ValueError(f"options.double_support must be one of "
                             f"{', '.join(DOUBLE_SUPPORT)}, got {self.double_support!r}")


class Exo(Robot):
    """``exo7.urdf`` on flat ground: planar floating base, six joints driven by direct torque.

    The Huang-style gait (``planning.exo``) gives the joint references and the stance schedule;
    the nominal model is the stance-constrained inverse dynamics of a continuous plant copy.
    Disturbance sizing: seeded multi-sines, a percentage of each joint's peak nominal torque
    along the plan (0 % by default). It has fallen when the hip drops below 0.6 m or the trunk
    pitches past 0.8 rad.

    Default gains per law: ``models/exo/robot.yaml``.
    """

    name = "exo"
    #: Default (None): the flat-footed, crouched gait; "huang": :data:`HUANG_GAIT`.
    scenarios = ("huang",)
    period = 1e-3
    plant_time_step = 1e-3
    default_duration = 10.0
    feet = FEET
    planar = True
    flat_ground = True
    default_disturbance = 0.0
    min_step = 0.15  # half the default step length
    sole_corners = {foot: np.array([[-EXO7_LEG.heel, 0.0, -EXO7_LEG.ankle_height],
                                    [EXO7_LEG.toe, 0.0, -EXO7_LEG.ankle_height]])
                    for foot in FEET}

    options_class = ExoOptions

    def stance_source(self, scenario):
        """The Huang gait's model follows the contacts: on the plan's stance a front foot
        that the plan has struck while it is still in the air is held "on the ground", and the
        torques peak at 13.0 kN m (PD, toe-off 0.1 rad, model 20 % heavier, 10 s) against
        0.29-0.45 kN m gated (every law and level). The flat gait keeps the plan's stance."""
        return "contact" if scenario == "huang" else "plan"

    def add_plant(self, builder, scenario, seed, time_step, ground=None):
        """The plant on the flat floor, or on ``ground``'s slope (the terrain returned)."""
        if ground is None or not ground.slope:
            return make_exo_plant(time_step, builder), None
        slope = Slope(ground.slope)
        return make_exo_plant(time_step, builder, slope=slope), slope

    def kinematics_plant(self):
        return make_exo_plant(0.0, ground=False)

    def nominal_model(self):
        return NominalModel(make_exo_plant(0.0, ground=False), contacts=[
            FootContact(foot, SOLE_OFFSET, toe=TOE_CENTRE, heel=HEEL_CENTRE,
                        radius=SPHERE_RADIUS) for foot in FEET],
            cpp_double_support=self.options.double_support == "cpp")

    def plan(self, scenario, duration, terrain):
        parameters = GaitParameters(**HUANG_GAIT) if scenario == "huang" else None
        gait = walk_plan(duration, gait=parameters, torso=self.options.torso)
        return Plan(
            make_reference=lambda: TrajectoryReference(gait.trajectory),
            stance=changes_only(gait.stance_trajectory(self.period)),
            zmp_desired=gait.zmp_desired,
            source=gait,
            metadata={"gait": dataclasses.asdict(gait.parameters),
                      "torso": {k: getattr(gait.torso, k)
                                for k in ("offset", "amplitude", "phase", "period")}})

    def set_initial_state(self, plant, plant_context, plan, terrain):
        q0 = plan.source.initial_positions()
        q0[1] += settle_offset(plant, q0, terrain)
        plant.SetPositions(plant_context, q0)

    def fallen(self, plant_q):
        q = np.atleast_2d(plant_q)
        return (q[:, 1] < FALL_HEIGHT) | (np.abs(q[:, 2]) > FALL_PITCH)

    def base_position(self, plant_q):
        q = np.atleast_2d(plant_q)
        return np.column_stack([q[:, 0], np.zeros(q.shape[0]), q[:, 1]])

    def disturbance_at(self, percent, plan_name, plan, model):
        if not percent:
            return None
        model = self.nominal_model() if model is None else model
        peaks = peak_nominal_torques(plan.source, model)
        return MultiSineTorque(amplitude=((percent / 100.0) * peaks).tolist())
