"""The parameters of the exo's Huang-style gait, validated at construction.

After Huang et al., "Planning walking patterns for a biped robot" (IEEE T-RA 17(3), 2001), as the
exo paper does (section 2, Fig. 1): the step length ``D``, the hip's position ahead of
the stance ankle at the start and at the end of single support (``D1``, ``D2``), the foot angles
at lift-off (``q_b``, about the toe) and at strike (``q_f``, about the heel), the swing clearance
and the step period. In a periodic gait the hip's position at the end of double support,
measured from the rear ankle, is ``D3 = D + D1`` (it is the next step's ``D1`` seen from the
foot that is about to swing), so two of the paper's three hip numbers are free. The planner is
:func:`smclab.planning.exo.gait.plan_gait`.
"""

import dataclasses
import math

__all__ = ["GaitParameters"]


@dataclasses.dataclass(frozen=True)
class GaitParameters:
    """Parameters of the Huang-style gait (SI units); validated at construction.

    Attributes
    ----------
    step_length : float
        ``D``, the distance between consecutive footholds of opposite feet.
    step_period : float
        ``Tc``, SS plus DS duration of one step.
    double_support : float
        ``Td``, DS duration, in ``(0, step_period)``.
    hip_start, hip_end : float
        ``D1``, ``D2``: hip ahead of the stance ankle at the start and at the end of SS.
    hip_height : float
        Hip height above the ground in double support (and throughout, with ``hip_rise = 0``).
    hip_rise : float
        How far (m, >= 0) the hip rises above ``hip_height`` at mid single support (Huang's
        hip height, highest in SS and lowest in DS); it follows ``hip_rise sin^4(pi s)`` over
        each SS, ``s`` the phase's fraction, so height, speed and acceleration are continuous.
    clearance : float
        Rise of the swing ankle above its standing height at mid-swing (>= 0).
    lift_off_angle, strike_angle : float
        ``q_b``, ``q_f`` (rad, >= 0): foot pitch about the toe at lift-off, about the heel at
        strike.
    lift_roll, strike_roll : float
        Fractions of each DS, in ``(0, 1]``, over which the rear foot rolls onto its toe (the
        DS's last part, ending at lift-off) and the front foot rolls from its heel to flat (the
        DS's first part, starting at strike). Huang et al. roll both over the whole DS; with
        both at 0.5 (ours) one foot is always flat in DS, so the support polygon never shrinks
        to the gap between the rear toe and the front heel.
    steps : int
        Number of steps.
    stand_hip, stop_hip : float
        Hip ahead of the rear ankle while standing before and after the walk.
    start_lead, stop_lead : float
        Where the hip is halfway through the first (last) DS, as a fraction of the way from
        its standing (last SS) position to its first SS (standing) position; 0.5 is a straight
        line. They shape how the walk starts and stops (Huang's margin criterion picks them).
    start_hold, initial_shift, final_shift : float
        Standing time before walking, and the durations of the first and the last DS.
    """

    step_length: float = 0.30
    step_period: float = 0.9
    double_support: float = 0.25
    hip_start: float = -0.05
    hip_end: float = 0.12
    hip_height: float = 0.88
    hip_rise: float = 0.0
    clearance: float = 0.06
    lift_off_angle: float = 0.0
    strike_angle: float = 0.0
    lift_roll: float = 0.5
    strike_roll: float = 0.5
    steps: int = 8
    # Start and stop shapes: chosen by maximising the planned ZMP's worst sagittal margin
    # (planning.exo.stability.planned_zmp) over a grid, Huang's criterion.
    stand_hip: float = 0.10
    stop_hip: float = 0.25
    start_lead: float = 0.2
    stop_lead: float = 0.8
    start_hold: float = 0.3
    initial_shift: float = 0.6
    final_shift: float = 0.5

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise ValueError(f"gait parameter {field.name!r} must be a finite number, got "
                                 f"{value!r}")
        positive = ("step_length", "step_period", "double_support", "hip_height",
                    "initial_shift", "final_shift")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f"gait parameter {name!r} must be > 0, got "
                                 f"{getattr(self, name)!r}")
        for name in ("clearance", "lift_off_angle", "strike_angle", "start_hold", "hip_rise"):
            if getattr(self, name) < 0:
                raise ValueError(f"gait parameter {name!r} must be >= 0, got "
                                 f"{getattr(self, name)!r}")
        for name in ("lift_roll", "strike_roll"):
            if not 0 < getattr(self, name) <= 1:
                raise ValueError(f"gait parameter {name!r} must be in (0, 1], got "
                                 f"{getattr(self, name)!r}")
        if int(self.steps) != self.steps or self.steps < 1:
            raise ValueError(f"gait parameter 'steps' must be an integer >= 1, got "
                             f"{self.steps!r}")
        if self.double_support >= self.step_period:
            raise ValueError(f"gait parameter 'double_support' ({self.double_support!r} s) must "
                             f"be shorter than 'step_period' ({self.step_period!r} s)")
        if self.hip_end <= self.hip_start:
            raise ValueError(f"gait parameter 'hip_end' (D2 = {self.hip_end!r}) must exceed "
                             f"'hip_start' (D1 = {self.hip_start!r}): the hip moves forward in SS")
        if self.hip_end - self.hip_start >= self.step_length:
            raise ValueError(f"gait parameter 'step_length' ({self.step_length!r} m) must exceed "
                             f"'hip_end' - 'hip_start' ({self.hip_end - self.hip_start:g} m): "
                             "the hip moves forward in DS too")
        for name in ("lift_off_angle", "strike_angle"):
            if getattr(self, name) > 0.6:
                raise ValueError(f"gait parameter {name!r} must be <= 0.6 rad, got "
                                 f"{getattr(self, name)!r}")

    @property
    def hip_end_double_support(self):
        """``D3 = D + D1``: the hip ahead of the rear ankle at the end of DS."""
        return self.step_length + self.hip_start

    @property
    def single_support(self):
        """SS duration ``Tc - Td``."""
        return self.step_period - self.double_support

    @property
    def walking_time(self):
        """Time at which the walker is standing still again."""
        return (self.start_hold + self.initial_shift + self.steps * self.step_period
                - self.double_support + self.final_shift)

    def replace(self, **changes):
        """A validated copy with ``changes``."""
        return dataclasses.replace(self, **changes)
