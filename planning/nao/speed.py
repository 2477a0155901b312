"""Walks at a commanded speed: the step and its timing from a forward, sideways or turning speed.

A :class:`WalkCommand` asks for a forward or sideways speed, or a turning rate in place, over a
walking time. Its plan is the ``straight``, ``right`` or ``turn`` one with the step, the step
period and the number of steps chosen by one rule, longer steps before faster ones:

- the step grows with the speed at the default step period (0.5 s) up to the longest step the
  legs reach at that period (forward the command's ``max_step``, by default
  :data:`FORWARD_REACH` at the default hip height; sideways
  :data:`~smclab.planning.nao.footsteps.SIDE_STEP`, where the default period's sway leaves
  RAnkleRoll inside its limit);
- faster, the cadence rises instead: the period shortens, keeping that step, down to
  :data:`MIN_PERIOD` (the 0.25 s steps of B-Human's and rUNSWift's walks);
- faster still, the step grows at :data:`MIN_PERIOD` up to the reach there (sideways
  :data:`SIDE_REACH`: the shorter sway of a quicker step leaves RAnkleRoll more room; forward
  the reach does not change); beyond it the command is refused, naming the speed.

A command may crouch (a lower ``hip_height`` lengthens the legs' reach: a longer
``max_step``); the leg IK checks every plan and a step out of reach is refused naming the
speed. A shorter period costs the hip-pitch motors more than a longer step (the swing's
acceleration grows as ``1 / T^2``). Double support takes the command's share of the period
(default 28 %; the sideways preset's 10 % leaves the quick side swing more time). Forward a
step ``L`` per period ``T`` moves the robot ``L / T``; sideways a pair (out, close) ``s / 2T``;
turning a pair (the V opening, then closing: :func:`~smclab.planning.nao.footsteps.plan_turn`)
turns by ``a / 2T``, ``a`` up to :data:`~smclab.planning.nao.footsteps.MAX_TURN` at any period.
"""

import dataclasses

import numpy as np

from smclab.planning.nao.footsteps import (
    MAX_STEP_LENGTH,
    MAX_TURN,
    SIDE_STEP,
    GaitTiming,
    check_reach,
    plan_turn,
)

__all__ = ["CROUCH", "FORWARD_REACH", "MIN_PERIOD", "SIDE_REACH", "SPEED_PLANS",
           "WalkCommand", "planned_speed", "speed_parameters", "turn_footsteps"]

#: Shortest step period (s): B-Human's and rUNSWift's 0.25 s steps.
MIN_PERIOD = 0.25
#: Longest forward step (m) the leg IK reaches at the default hip height (0.185 m): 0.078 m
#: already stretches the stance leg beyond its 0.2029 m. (At 0.17 m: 0.105 m; 0.11 m is out
#: of reach.)
FORWARD_REACH = 0.075
#: The crouched walk of the fastest presets: hip height (m) and its forward step (m).
CROUCH = (0.17, 0.10)
#: Widest side step (m) the speed rule takes at :data:`MIN_PERIOD` with the default 28 % double
#: support: RAnkleRoll peaks at 0.342 rad in the first swing, 0.056 rad inside its 0.398 rad
#: limit (the footsteps' bound, 0.06 m, peaks at 0.377 rad).
SIDE_REACH = 0.05


@dataclasses.dataclass(frozen=True)
class WalkCommand:
    """A commanded walk.

    Attributes
    ----------
    forward, sideways : float
        The speed (m/s), forward or to the right.
    turn : float
        The turning rate in place (deg/s, counter-clockwise > 0). Exactly one of ``forward``,
        ``sideways`` and ``turn`` is non-zero.
    walking_time : float
        Seconds of stepping (the standing start and end are added).
    hip_height : float or None
        The walk's hip height (m; ``None``: the walk parameters').
    max_step : float
        Forward: the longest step (m), taken at the default period before the cadence rises.
    double_support : float
        Double support's share of the step period.
    swing_land : float or None
        The swing's landing fraction (``WalkParameters.swing_land``; ``None``: the walk
        parameters'). The slower landing of the forward presets (0.5) brings the foot down
        with less of an impact at touch-down, where the measured ZMP swings across the plan's.
    """

    forward: float = 0.0
    sideways: float = 0.0
    turn: float = 0.0
    walking_time: float = 6.0
    hip_height: float | None = None
    max_step: float = FORWARD_REACH
    double_support: float = GaitTiming().double_support / GaitTiming().period
    swing_land: float | None = None

    def __post_init__(self):
        check_reach("double_support", self.double_support, 0.05, 0.5)
        if self.swing_land is not None:
            check_reach("swing_land", self.swing_land, 0.05, 0.5)
        check_reach("walking_time", self.walking_time, 1.0, 120.0)
        check_reach("max_step", self.max_step, 0.0, MAX_STEP_LENGTH)
        forward = check_reach("forward", self.forward, 0.0, np.inf)
        sideways = check_reach("sideways", self.sideways, 0.0, np.inf)
        turn = check_reach("turn", self.turn, -np.inf, np.inf)
        if (forward > 0) + (sideways > 0) + (turn != 0) != 1:
            raise ValueError(f"a WalkCommand moves forward, sideways or turns, one speed "
                             f"non-zero: got forward={forward!r}, sideways={sideways!r}, "
                             f"turn={turn!r}")


#: The named speed plans.
SPEED_PLANS = {
    "forward_10": WalkCommand(forward=0.10, swing_land=0.5),
    "forward_15": WalkCommand(forward=0.15, swing_land=0.5),
    "forward_20": WalkCommand(forward=0.20, hip_height=CROUCH[0], max_step=CROUCH[1]),
    "forward_25": WalkCommand(forward=0.25, hip_height=CROUCH[0], max_step=CROUCH[1]),
    "side_10": WalkCommand(sideways=0.10, double_support=0.10),
    "turn_45": WalkCommand(turn=45.0),
}


def _step_and_period(speed, comfort, reach, per_period, name):
    """``(step, period)`` for ``speed`` by the module's rule: ``comfort`` is the reach at the
    default period, ``reach`` the one at :data:`MIN_PERIOD`; ``per_period`` steps per stride
    (1 forward, 2 sideways)."""
    default = GaitTiming().period
    period = float(np.clip(comfort / (per_period * speed), MIN_PERIOD, default))
    step = per_period * speed * period
    if step > reach + 1e-12:
        raise ValueError(f"{name}={speed!r} m/s is beyond the NAO legs' reach: it needs a "
                         f"{step:.4f} m step at {period} s, over the {reach} m reach (at most "
                         f"{reach / (per_period * MIN_PERIOD):.3f} m/s)")
    return step, period


def speed_parameters(command, params):
    """``(scenario, params)`` of a commanded walk: ``straight``, ``right`` or ``turn`` and
    ``params`` with the step, the timing and the number of steps of the rule (the turn's
    angle: :func:`turn_footsteps`).

    Parameters
    ----------
    command : WalkCommand
    params : WalkParameters
        The walk's other parameters (clearance, hip height, ZMP offsets, ...) and the standing
        start and end (``timing.initial``, ``timing.final``).

    Raises
    ------
    ValueError
        If the speed is beyond the legs' reach, naming it.
    """
    if command.forward > 0:
        step, period = _step_and_period(command.forward, command.max_step, command.max_step, 1,
                                        "forward")
    elif command.turn:
        rate = np.radians(abs(command.turn))
        step, period = _step_and_period(rate, MAX_TURN, MAX_TURN, 2, "turn")
    else:
        step, period = _step_and_period(command.sideways, SIDE_STEP, SIDE_REACH, 2,
                                        "sideways")
    if command.hip_height is not None:
        params = dataclasses.replace(params, hip_height=command.hip_height)
    if command.swing_land is not None:
        params = dataclasses.replace(params, swing_land=command.swing_land)
    share = command.double_support
    timing = dataclasses.replace(params.timing, single_support=(1 - share) * period,
                                 double_support=share * period)
    # An even number of steps: the feet end side by side (sideways: after a closing step).
    num_steps = 2 * max(1, int(round(command.walking_time / period / 2)))
    if command.forward > 0:
        return "straight", dataclasses.replace(params, step_length=step, num_steps=num_steps,
                                               timing=timing)
    if command.turn:
        return "turn", dataclasses.replace(params, num_steps=num_steps, timing=timing)
    return "right", dataclasses.replace(params, side_step=step, num_steps=num_steps,
                                        timing=timing)


def turn_footsteps(command, params):
    """The turning plan (:func:`~smclab.planning.nao.footsteps.plan_turn`) of a turning
    ``command``: the rule's angle per pair of steps, its timing and number of steps."""
    rate = np.radians(abs(command.turn))
    angle, period = _step_and_period(rate, MAX_TURN, MAX_TURN, 2, "turn")
    _, params = speed_parameters(command, params)
    return plan_turn(params.num_steps, float(np.copysign(angle, command.turn)), params.timing)


def planned_speed(command, params):
    """``(stepping time (s), planned travel)`` of ``command``'s plan.

    The stepping time runs from the first lift-off to the last touchdown, ``N T - T_ds``; the
    travel is that of the feet's midpoint: ``(N - 1) L`` forward (the last step closes the
    feet), ``N s / 2`` sideways (m); turning, the feet's turn ``N a / 2`` (deg).
    """
    scenario, params = speed_parameters(command, params)
    n, timing = params.num_steps, params.timing
    if scenario == "turn":
        angle = np.degrees(_step_and_period(np.radians(abs(command.turn)), MAX_TURN, MAX_TURN,
                                            2, "turn")[0])
        travel = n * angle / 2
    elif scenario == "straight":
        travel = (n - 1) * params.step_length
    else:
        travel = n * params.side_step / 2
    return n * timing.period - timing.double_support, travel
