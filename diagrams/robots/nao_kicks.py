"""The NAO's disturbance: the ``kicks`` scenario's ball hits on the torso (a mixin of
:class:`~smclab.diagrams.robots.nao.Nao`)."""

import dataclasses

from smclab.diagrams.disturbance import BallKicks, RobotDefault
from smclab.systems.disturbances import BallKick, FloatingBaseKick

__all__ = ["KICK", "KICK_FROM", "PAPER_SPEED", "NaoKicks", "kick_from"]

#: The kicks scenario: a 450 g ball (NAO paper, section 5) hits the torso from behind at
#: t = 4 s and 10 s (paper); speed, restitution, contact time and point are our choices.
KICK = {
    "times": (4.0, 10.0),  # NAO paper, section 5
    "ball_mass": 0.45,  # NAO paper, section 5: "an official soccer ball that weighs 450 g"
    "speed": 1.5,
    "restitution": 0.5,
    "duration": 0.01,
    "body": "torso",
    "point": (-0.055, 0.0, 0.05),
    "direction": (1.0, 0.0, 0.0),
}

#: The NAO paper's ball speed (m/s): twice :data:`KICK`'s default, an impulse of
#: ``0.45 kg x 1.5 x 3 m/s = 2.025 N s``.
PAPER_SPEED = 3.0
#: Where a ball from each side strikes the torso (point in the torso frame, m, at
#: :data:`KICK`'s height and depth) and the direction it pushes (world).
KICK_FROM = {
    "behind": ((-0.055, 0.0, 0.05), (1.0, 0.0, 0.0)),
    "front": ((0.055, 0.0, 0.05), (-1.0, 0.0, 0.0)),
    "left": ((0.0, 0.055, 0.05), (0.0, -1.0, 0.0)),
    "right": ((0.0, -0.055, 0.05), (0.0, 1.0, 0.0)),
}


def kick_from(side, speed, times=(4.0,)):
    """:data:`KICK`'s ball from ``side`` (a key of :data:`KICK_FROM`) at ``speed`` (m/s) and
    ``times`` (s), as a :class:`~smclab.diagrams.disturbance.BallKicks`."""
    if side not in KICK_FROM:
        raise ValueError(f"side must be one of {', '.join(KICK_FROM)}, got {side!r}")
    point, direction = KICK_FROM[side]
    return BallKicks(**dict(KICK, times=list(times), speed=float(speed), point=list(point),
                            direction=list(direction)))


class NaoKicks:
    """The NAO's disturbance sizing and wiring: :data:`KICK`'s ball, in percent of its speed
    (kicks only)."""

    def disturbance_at(self, percent, plan_name, plan, model):
        if plan_name != "kicks":
            raise ValueError("a nao disturbance in percent scales the ball's speed and applies "
                             "to the kicks scenario only")
        kick = dict(KICK, times=list(KICK["times"]), point=list(KICK["point"]),
                    direction=list(KICK["direction"]))
        if percent is not None:
            kick["speed"] = KICK["speed"] * percent / 100.0
        return BallKicks(**kick)

    def resolve_disturbance(self, disturbance, plan_name, plan, model):
        if isinstance(disturbance, RobotDefault):
            return (self.disturbance_at(None, plan_name, plan, model) if plan_name == "kicks"
                    else None), None
        return super().resolve_disturbance(disturbance, plan_name, plan, model)

    def check_disturbance(self, disturbance, plan_name):
        if disturbance is None:
            return
        if not isinstance(disturbance, BallKicks) or plan_name != "kicks":
            raise ValueError("the nao's disturbance is the kicks scenario's BallKicks")

    def add_disturbance(self, builder, plant, plan, disturbance, seed):
        if disturbance is None:
            return None, {"kick": None}, {}
        kick = dataclasses.asdict(disturbance)
        hits = BallKick(
            plant.GetBodyByName(kick["body"]).index(), kick["point"], kick["direction"],
            kick["times"], ball_mass=kick["ball_mass"], speed=kick["speed"],
            restitution=kick["restitution"], duration=kick["duration"],
            sample_period=plant.time_step())
        # The torso is the floating base: its hits as generalized forces, all C++.
        system = builder.AddNamedSystem("ball_kick", FloatingBaseKick(plant, hits))
        builder.Connect(plant.get_state_output_port(), system.GetInputPort("state"))
        builder.Connect(system.GetOutputPort("generalized_force"),
                        plant.get_applied_generalized_force_input_port())
        kick["impulse"] = hits.impulse
        return None, {"kick": kick}, {"kick_force": system.GetOutputPort("force")}
