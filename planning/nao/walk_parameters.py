"""The walk's parameters and the planned walk: what :func:`~smclab.planning.nao.walk.plan_walk`
takes and what it returns.
"""

import dataclasses

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.footsteps import SIDE_STEP, STEP_LENGTH, GaitTiming, check_reach
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.speed import WalkCommand
from smclab.planning.nao.zmp_reference import ZMP_FORWARD, ZMP_INWARD

__all__ = ["ACTUATED_LEG_JOINTS", "WalkParameters", "WalkPlan", "with_coupled"]

#: The 11 actuated leg joints (RHipYawPitch follows LHipYawPitch through the coupler), in the
#: plant's actuator order.
ACTUATED_LEG_JOINTS = tuple(j for j in LEG_JOINTS if j != "RHipYawPitch")


@dataclasses.dataclass(frozen=True)
class WalkParameters:
    """Parameters of the walk (SI units).

    Attributes
    ----------
    step_length : float
        Forward offset of the swing foot ahead of the stance foot (``straight``, ``kicks``).
    side_step : float
        Lateral step of the right foot (``right``; the left foot then closes); default
        :data:`~smclab.planning.nao.footsteps.SIDE_STEP`, 27 mm, within RAnkleRoll's limit.
    num_steps : int
        Steps in the plan.
    clearance : float
        Peak sole height during a swing (NAO-like 15-20 mm; 20 mm clears the servo's sag
        and the carpet's 3 mm bumps).
    swing_lift, swing_land : float
        Fractions of a swing spent rising, and landing (:func:`~smclab.planning.nao.swing.
        lift_profile`). A longer landing brings the foot down more slowly, but the foot then
        meets a tall carpet tile earlier, while the plan still has it in single support.
    zmp_forward, zmp_inward : float
        Where the ZMP reference sits on a stance sole: ahead of the ankle and towards the
        other foot (m). Default: the sole's centre (25 mm ahead, 6 mm outwards), the point
        farthest from every sole edge, which leaves the CoP the most room inside the sole.
    hip_height : float
        Vertical distance from the hip joints to the ankle joints; below the stretched leg's
        0.2029 m so the knees stay bent (NAO walks with bent knees).
    timing : GaitTiming
    dt : float
        Planning sample time: the preview controller's step and the spline's knot spacing.
    com_iterations : int
        Passes refining the torso position with the model's true CoM.
    zmp_iterations : int
        Multibody ZMP correction passes (Kajita 2003, section 4).
    command : WalkCommand or None
        The ``speed`` plan's commanded speed (:mod:`~smclab.planning.nao.speed`); it sets the
        step, the timing and the number of steps, overriding those above.
    keep_leg_length : bool
        In the standing start the torso lowers as the legs tilt, so that they keep their
        length and the pitch joints stay still (:mod:`~smclab.planning.nao.standing_start`;
        the start then stands taller, a posture the joint inertias of the laws that read them
        are taken at); ``False`` (the default): the torso stays at the walk's height and the
        legs lengthen. :func:`~smclab.planning.nao.standing_start.still_start` sets it with a
        slower first weight shift.
    """

    step_length: float = STEP_LENGTH
    side_step: float = SIDE_STEP
    num_steps: int = 24
    clearance: float = 0.02
    swing_lift: float = 0.35
    swing_land: float = 0.35
    hip_height: float = 0.185
    zmp_forward: float = ZMP_FORWARD
    zmp_inward: float = ZMP_INWARD
    timing: GaitTiming = dataclasses.field(default_factory=GaitTiming)
    dt: float = 0.01
    com_iterations: int = 2
    zmp_iterations: int = 2
    command: WalkCommand | None = None
    keep_leg_length: bool = False

    def __post_init__(self):
        # Bounds from the leg geometry: THIGH + TIBIA = 0.2029 m stretched; the knee folds to
        # at most 2.11 rad; the step bounds are those of planning.nao.footsteps.
        check_reach("hip_height", self.hip_height, 0.15, 0.200)
        check_reach("clearance", self.clearance, 0.0, 0.04)
        check_reach("dt", self.dt, 1e-3, 0.05)
        check_reach("swing_lift", self.swing_lift, 0.05, 0.5)
        check_reach("swing_land", self.swing_land, 0.05, 0.5)


@dataclasses.dataclass
class WalkPlan:
    """A planned walk, sampled every ``dt``.

    Attributes
    ----------
    times : (K,) ndarray
    q : (K, 11) ndarray
        Actuated leg joint angles, :data:`ACTUATED_LEG_JOINTS` order.
    trajectory : PiecewisePolynomial
        Cubic spline through ``q`` (11 x 1), zero velocity at both ends.
    com, com_velocity : (K, 3) ndarray
        Planned CoM (x, y from the preview controller; z the LIPM height).
    zmp_reference : (K, 2) ndarray
        The ZMP reference.
    zmp_planned : (K, 2) ndarray
        The cart-table ZMP of the CoM plan; it tracks ``zmp_reference + zmp_correction``.
    zmp_correction : (K, 2) ndarray
        Shift of the reference handed to the preview controller by the multibody passes
        (zero without them).
    zmp_multibody : (K, 2) ndarray
        The ZMP of the planned motion on the full model (it tracks ``zmp_reference``).
    torso : (K, 3) ndarray
        Torso origin in world.
    left_sole, right_sole : (K, 3) ndarray
    swing : (K,) ndarray of int
        0 double support, 1 left foot swinging, 2 right foot swinging.
    footsteps : FootstepPlan
    com_height : float
        LIPM height above the ground.
    yaws : (K, 3) ndarray or None
        Yaws (rad) of the torso, the left and the right sole of a turning plan; ``None``: all
        zero (the torso faces +x).
    """

    times: np.ndarray
    q: np.ndarray
    trajectory: PiecewisePolynomial
    com: np.ndarray
    com_velocity: np.ndarray
    zmp_reference: np.ndarray
    zmp_planned: np.ndarray
    zmp_correction: np.ndarray
    zmp_multibody: np.ndarray
    torso: np.ndarray
    left_sole: np.ndarray
    right_sole: np.ndarray
    swing: np.ndarray
    footsteps: object
    com_height: float
    joint_names: tuple = ACTUATED_LEG_JOINTS
    yaws: np.ndarray | None = None

    @property
    def duration(self):
        """Planned duration (s)."""
        return float(self.times[-1])

    def initial_positions(self):
        """The 12 leg angles at ``t = 0``, :data:`LEG_JOINTS` order."""
        return with_coupled(self.q[:1])[0]


def with_coupled(q11):
    """Insert RHipYawPitch (= LHipYawPitch) into ``q11`` (K, 11) to get the 12 leg angles."""
    return np.insert(q11, 6, q11[:, 0], axis=1)
