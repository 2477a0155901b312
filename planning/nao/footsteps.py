"""Footstep plans for the NAO: ``straight``, ``right`` (side-stepping), ``turn`` (turning in
place) and ``stand``, with timing.

A plan is a list of :class:`Step` (which foot swings, from where to where, at which yaw, lift-off
and touch-down times) between two double-support phases. Positions are the ankle frames' x-y in
world, yaws the soles' (rad, counter-clockwise). Only ``turn`` yaws the feet.
"""

import dataclasses

import numpy as np

__all__ = ["MAX_TURN", "SIDE_STEP", "STEP_LENGTH", "TURN_WIDTH", "FootstepPlan", "GaitTiming",
           "Step", "check_reach", "plan_footsteps", "plan_right", "plan_stand", "plan_straight",
           "plan_turn"]

#: Lateral distance between the ankles when standing: twice Aldebaran's HipOffsetY (0.050 m).
STANCE_WIDTH = 0.100
#: Longest forward offset between the feet and widest side step accepted (m). These bound the
#: NAO leg's reach (the step length's at a crouched 0.17 m hip height); the IK checks each
#: plan at its own hip height.
MAX_STEP_LENGTH = 0.11
MAX_SIDE_STEP = 0.06
#: Default forward step (m): the swing foot's offset ahead of the stance foot.
STEP_LENGTH = 0.035
#: Default side step (m): 12 of them cover 0.324 m. With the ZMP at the sole's centre the first
#: swing's RAnkleRoll peaks at 0.377 rad, 0.021 rad inside its 0.398 rad limit; 33 mm needs
#: more than the limit (the IK's check of the planned posture).
SIDE_STEP = 0.027
#: Lateral distance between the ankles of the turning walk (m): 1 cm wider than standing, so
#: that the open V of a turning step keeps its heels apart (:data:`MAX_TURN`).
TURN_WIDTH = 0.110
#: Largest yaw (rad) between the feet in a turning step, 29 deg: the swing foot turns about the
#: midpoint of the ankles, and its inner heel corner, at ``(-0.055, 0.017)`` m from that point
#: before the turn (:data:`~smclab.planning.nao.zmp_reference.SOLE_BOX` at :data:`TURN_WIDTH`),
#: swings towards the other foot; at 29 deg it lies ``-0.055 sin 29 + 0.017 cos 29 = -0.0118`` m
#: across the midpoint, 5 mm short of the other sole's inner edge at -0.017 m.
MAX_TURN = float(np.radians(29.0))


@dataclasses.dataclass(frozen=True)
class Step:
    """One swing: ``foot`` ('left' or 'right') moves from ``start`` to ``target`` (x, y)."""

    foot: str
    start: tuple
    target: tuple
    lift_time: float
    land_time: float
    start_yaw: float = 0.0
    target_yaw: float = 0.0


@dataclasses.dataclass(frozen=True)
class GaitTiming:
    """Durations (s) of the walk's phases.

    Attributes
    ----------
    initial : float
        Standing, then shifting the ZMP onto the first stance foot, before the first lift-off.
    shift : float or None
        The first weight shift, the last ``shift`` of ``initial``: the ZMP reference moves
        onto the first stance foot over it (at most ``initial``; ``None``: half of it).
    single_support, double_support : float
        Per step; a step period is their sum. NAO-like: 0.5 s with about 25 % double support.
    final : float
        Double support after the last touch-down, the ZMP returning between the feet.
    """

    initial: float = 1.0
    shift: float | None = None
    single_support: float = 0.36
    double_support: float = 0.14
    final: float = 1.0

    def __post_init__(self):
        for name in ("initial", "shift", "single_support", "double_support", "final"):
            value = getattr(self, name)
            if value is None and name == "shift":
                continue
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be a finite duration > 0 s, got {value!r}")
        if self.initial < self.double_support:
            raise ValueError(f"initial ({self.initial} s) must be at least double_support "
                             f"({self.double_support} s)")
        if self.shift is not None and self.shift > self.initial:
            raise ValueError(f"shift ({self.shift} s) must be at most initial ({self.initial} s)")

    @property
    def first_shift(self):
        """The first weight shift's duration (s): ``shift``, or half of ``initial``."""
        return self.initial / 2 if self.shift is None else self.shift

    @property
    def period(self):
        """Step period (s)."""
        return self.single_support + self.double_support


@dataclasses.dataclass(frozen=True)
class FootstepPlan:
    """Initial feet, the steps and the timing of one walk."""

    left_start: tuple
    right_start: tuple
    steps: tuple
    timing: GaitTiming
    name: str = ""

    @property
    def duration(self):
        """Time at which the final double support ends (s)."""
        last = self.steps[-1].land_time if self.steps else self.timing.initial
        return last + self.timing.final

    def feet_at_end(self):
        """``(left, right)`` positions after the last step."""
        feet = {"left": self.left_start, "right": self.right_start}
        for step in self.steps:
            feet[step.foot] = step.target
        return feet["left"], feet["right"]

    def yaws_at_end(self):
        """``(left, right)`` yaws (rad) after the last step."""
        yaws = {"left": 0.0, "right": 0.0}
        for step in self.steps:
            yaws[step.foot] = step.target_yaw
        return yaws["left"], yaws["right"]


def check_reach(name, value, low, high):
    """``value`` as a float, or ``ValueError`` naming ``name`` if outside ``[low, high]``."""
    value = float(value)
    if not np.isfinite(value) or not low <= value <= high:
        raise ValueError(f"{name}={value!r} is outside what the NAO legs reach: it must lie in "
                         f"[{low}, {high}]")
    return value


def _schedule(moves, timing, name, width=STANCE_WIDTH):
    """Steps from ``[(foot, target)]`` or ``[(foot, target, yaw)]`` starting at the standing
    feet (``width`` apart), one per step period."""
    feet = {"left": (0.0, width / 2), "right": (0.0, -width / 2)}
    yaws = {"left": 0.0, "right": 0.0}
    start = dict(feet)
    steps = []
    for k, (foot, target, *yaw) in enumerate(moves):
        lift = timing.initial + k * timing.period
        yaw = float(yaw[0]) if yaw else 0.0
        steps.append(Step(foot, tuple(feet[foot]), tuple(target), lift,
                          lift + timing.single_support, yaws[foot], yaw))
        feet[foot], yaws[foot] = tuple(target), yaw
    return FootstepPlan(start["left"], start["right"], tuple(steps), timing, name)


def _checked(name, value, high, num_steps, timing):
    """``value`` checked in ``[0, high]``, ``num_steps`` in ``[1, 1000]``, ``timing`` defaulted."""
    value = check_reach(name, value, 0.0, high)
    num_steps = int(check_reach("num_steps", num_steps, 1, 1000))
    return value, num_steps, GaitTiming() if timing is None else timing


def plan_straight(num_steps=24, step_length=STEP_LENGTH, timing=None):
    """Forward walk: ``num_steps`` alternating steps, right foot first.

    Each step puts the swing foot ``step_length`` ahead of the stance foot (a stride is twice
    that); the first step is a half step and the last one closes the feet side by side.

    Raises
    ------
    ValueError
        If ``step_length`` or ``num_steps`` is outside what the legs reach, naming it.
    """
    step_length, num_steps, timing = _checked("step_length", step_length, MAX_STEP_LENGTH,
                                              num_steps, timing)
    moves, x = [], 0.0
    for k in range(num_steps):
        foot = "right" if k % 2 == 0 else "left"
        y = -STANCE_WIDTH / 2 if foot == "right" else STANCE_WIDTH / 2
        # The first step goes step_length ahead of the stance foot at 0, the last closes.
        x = x + step_length if k < num_steps - 1 else x
        moves.append((foot, (x, y)))
    return _schedule(moves, timing, "straight")


def plan_right(num_steps=24, side_step=SIDE_STEP, timing=None):
    """Side-stepping to the right: the right foot steps out ``side_step``, the left closes.

    Raises
    ------
    ValueError
        If ``side_step`` or ``num_steps`` is outside what the legs reach, naming it.
    """
    side_step, num_steps, timing = _checked("side_step", side_step, MAX_SIDE_STEP, num_steps,
                                            timing)
    moves, y = [], 0.0
    for k in range(num_steps):
        if k % 2 == 0:
            y -= side_step
            moves.append(("right", (0.0, y - STANCE_WIDTH / 2)))
        else:
            moves.append(("left", (0.0, y + STANCE_WIDTH / 2)))
    return _schedule(moves, timing, "right")


def plan_turn(num_steps=12, turn_step=MAX_TURN, timing=None, width=TURN_WIDTH):
    """Turning in place, counter-clockwise for ``turn_step`` > 0: pairs of an opening and a
    closing step about the midpoint of the ankles.

    Each pair turns the feet by ``turn_step`` (rad): the foot on the side of the turn (the
    left one for a left turn) swings out to ``turn_step`` beyond the other, a V open at the toes,
    then the other foot closes beside it, square again. Each foot lands at ``width / 2`` from
    the midpoint, across its own heading. Over a pair the torso turns half of the step while
    each foot is down: the stance foot turns back under it, the swing foot out.

    Raises
    ------
    ValueError
        If ``|turn_step|`` exceeds :data:`MAX_TURN` (the heels would touch) or ``num_steps``
        is outside [2, 1000], naming it.
    """
    turn_step = check_reach("turn_step", turn_step, -MAX_TURN, MAX_TURN)
    num_steps = int(check_reach("num_steps", num_steps, 2, 1000))
    timing = GaitTiming() if timing is None else timing
    first, second = ("left", "right") if turn_step >= 0 else ("right", "left")
    moves, heading = [], 0.0
    for k in range(num_steps):
        if k % 2 == 0:
            heading += turn_step
        foot = first if k % 2 == 0 else second
        side = width / 2 if foot == "left" else -width / 2
        moves.append((foot, (float(-side * np.sin(heading)), float(side * np.cos(heading))),
                      heading))
    return _schedule(moves, timing, "turn", width)


def plan_stand(duration=4.0):
    """Standing still on both feet for ``duration`` seconds: no steps, the ZMP between the feet.

    Raises
    ------
    ValueError
        If ``duration`` is shorter than two double supports of the default timing.
    """
    default = GaitTiming()
    duration = check_reach("duration", duration, 2 * default.double_support, 600.0)
    timing = dataclasses.replace(default, initial=duration / 2, final=duration / 2)
    feet = {"left": (0.0, STANCE_WIDTH / 2), "right": (0.0, -STANCE_WIDTH / 2)}
    return FootstepPlan(feet["left"], feet["right"], (), timing, "stand")


def plan_footsteps(scenario, **kwargs):
    """The plan of a NAO scenario: ``straight`` and ``kicks`` walk forward, ``right`` sideways,
    ``turn`` turns in place, ``stand`` stands still."""
    if scenario in ("straight", "kicks"):
        return plan_straight(**kwargs)
    if scenario == "right":
        return plan_right(**kwargs)
    if scenario == "turn":
        return plan_turn(**kwargs)
    if scenario == "stand":
        return plan_stand(**kwargs)
    raise ValueError(f"unknown scenario {scenario!r}; valid: straight, right, kicks, turn, "
                     "stand")
