"""Sensor and actuator models between the plant and the law, as scenario fields.

A scenario's ``sensors`` act, in order, on the actuated joints' ``(q, v)`` that the law (or
the robot's servo) reads; its ``actuators`` act, in order, on the command between the law
and the plant. Logs keep the plant's true state and the law's command. Every model is made
of Drake's C++ primitives, so it adds no Python to a simulation step, and an empty list adds
no system at all.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.primitives import Adder, DiscreteTimeDelay, TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["ActuationDelay", "JointNoise", "add_actuators", "add_sensors", "check_actuators",
           "check_sensors", "noise_samples"]


@dataclasses.dataclass
class JointNoise:
    """Gaussian noise on the measured joint positions (rad or m) and velocities (rad/s or
    m/s), standard deviations ``position_std`` and ``velocity_std``, drawn afresh at every
    tick of the law from the scenario's seed and held in between."""

    position_std: float = 0.0
    velocity_std: float = 0.0


@dataclasses.dataclass
class ActuationDelay:
    """The plant receives, during the law's tick ``k``, the command the law output during tick
    ``k - periods`` (zero before the first ``periods`` ticks)."""

    periods: int = 1


#: Tag name -> class, for reading the scenario's lists.
TAGGED = {cls.__name__: cls for cls in (JointNoise, ActuationDelay)}


def check_sensors(sensors):
    """``sensors`` as a list, each checked; ``ValueError`` naming the culprit."""
    sensors = list(sensors or [])
    for i, model in enumerate(sensors):
        if not isinstance(model, JointNoise):
            raise ValueError(f"sensors[{i}] must be a JointNoise, got {type(model).__name__}")
        for name in ("position_std", "velocity_std"):
            value = getattr(model, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"sensors[{i}].{name} must be a finite number >= 0, got "
                                 f"{value!r}")
    return sensors


def check_actuators(actuators):
    """``actuators`` as a list, each checked; ``ValueError`` naming the culprit."""
    actuators = list(actuators or [])
    for i, model in enumerate(actuators):
        if not isinstance(model, ActuationDelay):
            raise ValueError(f"actuators[{i}] must be an ActuationDelay, got "
                             f"{type(model).__name__}")
        _check_periods(model.periods, f"actuators[{i}]")
    return actuators


def _check_periods(periods, where):
    if isinstance(periods, bool) or not isinstance(periods, int) or periods < 0:
        raise ValueError(f"{where}.periods must be an integer >= 0, got {periods!r}")


def noise_samples(model, n, ticks, seed, index):
    """The ``(ticks, 2 n)`` noise ``model`` (a :class:`JointNoise`, the ``index``-th sensor)
    adds at ticks ``0 .. ticks - 1``: standard normals from
    ``numpy.random.default_rng([seed, 1, index])``, scaled per column."""
    scale = np.r_[np.full(n, model.position_std), np.full(n, model.velocity_std)]
    return np.random.default_rng([seed, 1, index]).standard_normal((ticks, 2 * n)) * scale


def add_sensors(builder, joint_state, sensors, *, seed, period, duration):
    """Wire ``sensors`` after ``joint_state`` (an output port of ``(q, v)``); return the
    port the law reads (``joint_state`` itself for no sensor)."""
    port = joint_state
    size = joint_state.size()
    for index, model in enumerate(sensors):
        ticks = int(math.ceil(duration / period)) + 2
        samples = noise_samples(model, size // 2, ticks, seed, index)
        # Sample k holds over [(k - 1/2) P, (k + 1/2) P): the tick at k P reads it whatever
        # the round-off of the simulator's event times.
        breaks = (np.arange(ticks + 1) - 0.5) * period
        held = PiecewisePolynomial.ZeroOrderHold(breaks, np.vstack([samples, samples[-1:]]).T)
        noise = builder.AddNamedSystem(f"sensor_{index}_noise", TrajectorySource(held))
        adder = builder.AddNamedSystem(f"sensor_{index}", Adder(2, size))
        builder.Connect(port, adder.get_input_port(0))
        builder.Connect(noise.get_output_port(), adder.get_input_port(1))
        port = adder.get_output_port()
    return port


def add_actuators(builder, control, actuators, *, period):
    """Wire ``actuators`` after ``control`` (the law's command port); return the port that
    drives the plant (``control`` itself for no actuator)."""
    port = control
    for index, model in enumerate(actuators):
        port = _delay(builder, port, model.periods, period, f"actuator_{index}")
    return port


def _delay(builder, port, periods, period, name):
    """``port`` ``periods`` ticks of ``period`` late. A sample taken at a tick reads its input
    before the tick's updates, that is as of the previous tick: a hold is one period, each
    buffered step of ``DiscreteTimeDelay`` one more."""
    if periods == 0:
        return port
    size = port.size()
    delay = builder.AddNamedSystem(name, ZeroOrderHold(period, size) if periods == 1 else
                                   DiscreteTimeDelay(update_sec=period,
                                                     delay_time_steps=periods - 1,
                                                     vector_size=size))
    builder.Connect(port, delay.get_input_port())
    return delay.get_output_port()
