"""Actuator models on the command between the law and the plant, applied in order.

Each is made of Drake's C++ primitives (``ZeroOrderHold``, ``DiscreteTimeDelay``, a
``TrajectorySource`` of precomputed samples and an ``Adder``), so it adds no Python to a
simulation step. The law's command changes at its ticks and holds in between; a model held
per tick (a delay, the torque noise) changes at the same instants, through the same kind of
discrete update, so the plant sees both change together.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.primitives import DiscreteTimeDelay, TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams.sensors import add_ports, check_periods, finite_number, held_samples

__all__ = ["ActuationDelay", "TorqueNoise", "TorqueStep", "add_actuators", "check_actuators",
           "torque_noise_samples"]


@dataclasses.dataclass
class ActuationDelay:
    """The plant receives, during the law's tick ``k``, the command the law output during tick
    ``k - periods`` (zero before the first ``periods`` ticks)."""

    periods: int = 1


@dataclasses.dataclass
class TorqueNoise:
    """Gaussian torque of standard deviation ``std`` (N m) added to every joint's command,
    drawn afresh at every tick of the law from the scenario's seed and held over the tick."""

    std: float = 0.0


@dataclasses.dataclass
class TorqueStep:
    """Torque pulses: over ``[times[i], times[i] + durations[i])`` (s) the plant receives
    ``magnitudes`` (N m, one per actuated joint) on top of its command; pulses that overlap
    add up. A step is a pulse that lasts past the run's end."""

    times: list[float] = dataclasses.field(default_factory=list)
    durations: list[float] = dataclasses.field(default_factory=list)
    magnitudes: list[float] = dataclasses.field(default_factory=list)


ACTUATORS = (ActuationDelay, TorqueNoise, TorqueStep)


def check_actuators(actuators):
    """``actuators`` as a list, each checked; ``ValueError`` naming the culprit."""
    actuators = list(actuators or [])
    for i, model in enumerate(actuators):
        where = f"actuators[{i}]"
        if not isinstance(model, ACTUATORS):
            raise ValueError(f"{where} must be an ActuationDelay, TorqueNoise or TorqueStep, "
                             f"got {type(model).__name__}")
        if isinstance(model, ActuationDelay):
            check_periods(model.periods, where)
        elif isinstance(model, TorqueNoise):
            if not (finite_number(model.std) and model.std >= 0):
                raise ValueError(f"{where}.std must be a finite number >= 0 (N m), got "
                                 f"{model.std!r}")
        else:
            _check_step(model, where)
    return actuators



def _check_step(model, where):
    for name in ("times", "durations", "magnitudes"):
        values = getattr(model, name)
        if not isinstance(values, (list, tuple)) or not all(finite_number(v) for v in values):
            raise ValueError(f"{where}.{name} must be a list of finite numbers, got {values!r}")
    if len(model.times) != len(model.durations):
        raise ValueError(f"{where}.durations must have one value per time "
                         f"({len(model.times)}), got {len(model.durations)}")
    if any(t < 0 for t in model.times):
        raise ValueError(f"{where}.times must be >= 0 s, got {model.times!r}")
    if any(d <= 0 for d in model.durations):
        raise ValueError(f"{where}.durations must be > 0 s, got {model.durations!r}")


def torque_noise_samples(model, n, ticks, seed, index):
    """The ``(ticks, n)`` torques ``model`` (a :class:`TorqueNoise`, the ``index``-th
    actuator) adds at ticks ``0 .. ticks - 1``: standard normals from
    ``numpy.random.default_rng([seed, 2, index])`` times ``std``."""
    return np.random.default_rng([seed, 2, index]).standard_normal((ticks, n)) * model.std


def add_actuators(builder, control, actuators, *, period, seed=0, duration=0.0):
    """Wire ``actuators`` after ``control`` (the law's command port); return the port that
    drives the plant (``control`` itself for no actuator)."""
    port = control
    n = control.size()
    for index, model in enumerate(actuators):
        name = f"actuator_{index}"
        if isinstance(model, ActuationDelay):
            port = _delay(builder, port, model.periods, period, name)
        elif isinstance(model, TorqueNoise) and model.std > 0:
            ticks = int(math.ceil(duration / period)) + 2
            samples = torque_noise_samples(model, n, ticks, seed, index)
            # The hold takes sample k at k P, when the law's command changes too.
            held = _delay(builder, held_samples(builder, f"{name}_noise", samples, period), 1,
                          period, f"{name}_hold")
            port = add_ports(builder, port, held, name)
        elif isinstance(model, TorqueStep) and model.times:
            if len(model.magnitudes) != n:
                raise ValueError(f"actuators[{index}].magnitudes must have one torque per "
                                 f"actuated joint ({n}), got {len(model.magnitudes)}")
            source = builder.AddNamedSystem(f"{name}_pulses",
                                            TrajectorySource(pulse_train(model)))
            port = add_ports(builder, port, source.get_output_port(), name)
    return port


def pulse_train(model):
    """``model``'s pulses (a :class:`TorqueStep`) as a zero-order-hold trajectory."""
    magnitudes = np.asarray(model.magnitudes, dtype=float)
    edges = [(t, d) for t, d in zip(model.times, model.durations)]
    breaks = np.unique([-1.0, *(t for t, _ in edges), *(t + d for t, d in edges)])
    breaks = np.r_[breaks, breaks[-1] + 1.0]
    values = np.zeros((magnitudes.size, breaks.size))
    for t, d in edges:
        values[:, (breaks >= t) & (breaks < t + d)] += magnitudes[:, None]
    return PiecewisePolynomial.ZeroOrderHold(breaks, values)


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
