"""Walks at a commanded speed: the step and its timing from a forward or sideways speed.

A :class:`WalkCommand` asks for a forward or a sideways speed over a walking time. Its plan is
the ``straight`` or ``right`` one with the step length (or side step), the step period and the
number of steps chosen by one rule:

- the step grows with the speed at the default step period (0.5 s) up to a comfortable step
  (:data:`COMFORT_STEP` forward, :data:`~smclab.planning.nao.footsteps.SIDE_STEP` sideways,
  where the default period's sway leaves RAnkleRoll inside its limit);
- faster, the cadence rises instead: the period shortens, keeping that step, down to
  :data:`MIN_PERIOD` (the 0.25 s steps of B-Human's and rUNSWift's walks);
- faster still, the step grows again at :data:`MIN_PERIOD` up to the legs' reach
  (:data:`FORWARD_REACH`, :data:`SIDE_REACH`); beyond it the command is refused, naming the
  speed.

Double support keeps the default timing's share of the period (28 %). Forward, one step of
length ``L`` per period ``T`` moves the robot ``L / T``; sideways, the right foot steps out ``s``
and the left closes, so a pair of steps moves it ``s / (2 T)``.
"""

import dataclasses

import numpy as np

from smclab.planning.nao.footsteps import SIDE_STEP, GaitTiming, check_reach

__all__ = ["COMFORT_STEP", "FORWARD_REACH", "MIN_PERIOD", "SIDE_REACH", "SPEED_PLANS",
           "WalkCommand", "speed_parameters"]

#: Forward step (m) up to which the default period is kept.
COMFORT_STEP = 0.05
#: Shortest step period (s): B-Human's and rUNSWift's 0.25 s steps.
MIN_PERIOD = 0.25
#: Longest forward step (m) the leg IK reaches at the default hip height (0.185 m): 0.078 m
#: already stretches the stance leg beyond its 0.2029 m.
FORWARD_REACH = 0.075
#: Widest side step (m) the leg IK accepts at :data:`MIN_PERIOD`: at 0.06 m RAnkleRoll leaves
#: its 0.398 rad limit in the first swing.
SIDE_REACH = 0.05


@dataclasses.dataclass(frozen=True)
class WalkCommand:
    """A commanded walk: ``forward`` or ``sideways`` (to the right) speed (m/s), for
    ``walking_time`` seconds of stepping (the standing start and end are added)."""

    forward: float = 0.0
    sideways: float = 0.0
    walking_time: float = 6.0

    def __post_init__(self):
        check_reach("walking_time", self.walking_time, 1.0, 120.0)
        forward = check_reach("forward", self.forward, 0.0, np.inf)
        sideways = check_reach("sideways", self.sideways, 0.0, np.inf)
        if (forward > 0) == (sideways > 0):
            raise ValueError(f"a WalkCommand moves forward or sideways, one speed > 0: got "
                             f"forward={forward!r}, sideways={sideways!r}")


#: The named speed plans.
SPEED_PLANS = {
    "forward_10": WalkCommand(forward=0.10),
    "forward_15": WalkCommand(forward=0.15),
    "forward_20": WalkCommand(forward=0.20),
    "forward_25": WalkCommand(forward=0.25),
    "side_10": WalkCommand(sideways=0.10),
}


def _step_and_period(speed, comfort, reach, per_period, name):
    """``(step, period)`` for ``speed`` by the module's rule; ``per_period`` steps per stride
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
    """``(scenario, params)`` of a commanded walk: ``straight`` or ``right`` and ``params``
    with the step, the timing and the number of steps of the rule.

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
        step, period = _step_and_period(command.forward, COMFORT_STEP, FORWARD_REACH, 1,
                                        "forward")
    else:
        step, period = _step_and_period(command.sideways, SIDE_STEP, SIDE_REACH, 2,
                                        "sideways")
    share = GaitTiming().double_support / GaitTiming().period
    timing = dataclasses.replace(params.timing, single_support=(1 - share) * period,
                                 double_support=share * period)
    # An even number of steps: the feet end side by side (sideways: after a closing step).
    num_steps = 2 * max(1, int(round(command.walking_time / period / 2)))
    if command.forward > 0:
        return "straight", dataclasses.replace(params, step_length=step, num_steps=num_steps,
                                               timing=timing)
    return "right", dataclasses.replace(params, side_step=step, num_steps=num_steps,
                                        timing=timing)
