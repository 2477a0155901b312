"""Sensor models on the actuated joints' ``(q, v)`` that the law (or the robot's servo) reads.

Each is made of Drake's C++ primitives (a ``TrajectorySource`` of precomputed samples and an
``Adder``; a discrete ``SymbolicVectorSystem`` ticking with the law), so it adds no Python to a
simulation step. The stateful models tick with the law: their discrete updates and the law's
at tick ``k`` read their inputs together (a discrete plant has already taken its own step of
that instant), so the law reads a model's output from the sample of tick ``k`` and the model's
state, which the updates of ticks ``0 .. k - 1`` set.
"""

import dataclasses
import math

import numpy as np
from pydrake.symbolic import MakeVectorVariable, floor
from pydrake.systems.primitives import Adder, SymbolicVectorSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["EncoderQuantisation", "JointNoise", "SensingDelay", "add_sensors", "check_periods",
           "check_sensors", "finite_number", "noise_samples", "sample_delay"]


@dataclasses.dataclass
class JointNoise:
    """Gaussian noise on the measured joint positions (rad or m) and velocities (rad/s or
    m/s), standard deviations ``position_std`` and ``velocity_std``, drawn afresh at every
    tick of the law from the scenario's seed and held in between."""

    position_std: float = 0.0
    velocity_std: float = 0.0


@dataclasses.dataclass
class EncoderQuantisation:
    """Incremental encoders of ``counts_per_turn`` counts on the revolute joints.

    A position reads ``h floor(q / h + 1/2)``, ``h = 2 pi / counts_per_turn`` (the nearest
    count, halves up). ``velocity="difference"``: the velocity is the backward difference of
    the quantised positions over the law's period, ``(Q_k - Q_{k-1}) / T``, zero at the first
    tick (one sample only), optionally low-passed at ``filter_cutoff`` Hz by the exact
    discretisation of a first-order lag, ``w_k = w_{k-1} + a (d_k - w_{k-1})``,
    ``a = 1 - exp(-2 pi filter_cutoff T)``, ``w_{-1} = 0``. ``velocity="true"``: the velocity
    is the plant's. Prismatic joints pass unchanged (a linear encoder is no turn's fraction:
    model it with :class:`JointNoise`). The NAO's 12-bit encoders are 4096 counts.
    """

    counts_per_turn: int = 4096
    velocity: str = "difference"
    filter_cutoff: float | None = None


@dataclasses.dataclass
class SensingDelay:
    """The law reads, at its tick ``k``, the joint state it would have read undelayed at tick
    ``k - periods``; the ticks before the ``periods``-th read the first tick's (not zeros)."""

    periods: int = 1


SENSORS = (JointNoise, EncoderQuantisation, SensingDelay)
VELOCITIES = ("difference", "true")


def finite_number(value):
    """Whether ``value`` is a finite int or float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(
        value)


def check_sensors(sensors):
    """``sensors`` as a list, each checked; ``ValueError`` naming the culprit."""
    sensors = list(sensors or [])
    for i, model in enumerate(sensors):
        where = f"sensors[{i}]"
        if not isinstance(model, SENSORS):
            raise ValueError(f"{where} must be a JointNoise, EncoderQuantisation or "
                             f"SensingDelay, got {type(model).__name__}")
        if isinstance(model, JointNoise):
            for name in ("position_std", "velocity_std"):
                value = getattr(model, name)
                if not (finite_number(value) and value >= 0):
                    raise ValueError(f"{where}.{name} must be a finite number >= 0, got "
                                     f"{value!r}")
        elif isinstance(model, EncoderQuantisation):
            counts = model.counts_per_turn
            if isinstance(counts, bool) or not isinstance(counts, int) or counts < 1:
                raise ValueError(f"{where}.counts_per_turn must be an integer >= 1, got "
                                 f"{counts!r}")
            if model.velocity not in VELOCITIES:
                raise ValueError(f"{where}.velocity must be one of {', '.join(VELOCITIES)}, "
                                 f"got {model.velocity!r}")
            cutoff = model.filter_cutoff
            if cutoff is not None and not (finite_number(cutoff) and cutoff > 0):
                raise ValueError(f"{where}.filter_cutoff must be a finite frequency > 0 (Hz) "
                                 f"or None, got {cutoff!r}")
            if cutoff is not None and model.velocity != "difference":
                raise ValueError(f"{where}.filter_cutoff filters the difference velocity; "
                                 f"velocity is {model.velocity!r}")
        else:
            check_periods(model.periods, where)
    return sensors


def check_periods(periods, where):
    """``ValueError`` unless ``periods`` is an integer >= 0."""
    if isinstance(periods, bool) or not isinstance(periods, int) or periods < 0:
        raise ValueError(f"{where}.periods must be an integer >= 0, got {periods!r}")


def noise_samples(model, n, ticks, seed, index):
    """The ``(ticks, 2 n)`` noise ``model`` (a :class:`JointNoise`, the ``index``-th sensor)
    adds at ticks ``0 .. ticks - 1``: standard normals from
    ``numpy.random.default_rng([seed, 1, index])``, scaled per column."""
    scale = np.r_[np.full(n, model.position_std), np.full(n, model.velocity_std)]
    return np.random.default_rng([seed, 1, index]).standard_normal((ticks, 2 * n)) * scale


def add_sensors(builder, joint_state, sensors, *, seed, period, duration, revolute=None):
    """Wire ``sensors`` after ``joint_state`` (an output port of ``(q, v)``); return the
    port the law reads (``joint_state`` itself for no sensor). ``revolute``: per joint,
    whether an encoder quantises it (default: all)."""
    port = joint_state
    n = joint_state.size() // 2
    revolute = np.ones(n, bool) if revolute is None else np.asarray(revolute, bool)
    for index, model in enumerate(sensors):
        name = f"sensor_{index}"
        if isinstance(model, JointNoise):
            port = _noise(builder, port, model, seed, index, period, duration, name)
        elif isinstance(model, EncoderQuantisation):
            port = _connect(builder, port, _encoder(model, revolute, period), name)
        elif model.periods > 0:
            port = _connect(builder, port, sample_delay(model.periods, 2 * n, period), name)
    return port


def _connect(builder, port, system, name):
    system = builder.AddNamedSystem(name, system)
    builder.Connect(port, system.get_input_port())
    return system.get_output_port()


def _noise(builder, port, model, seed, index, period, duration, name):
    ticks = int(math.ceil(duration / period)) + 2
    samples = noise_samples(model, port.size() // 2, ticks, seed, index)
    return add_ports(builder, port, held_samples(builder, f"{name}_noise", samples, period),
                     name)


def held_samples(builder, name, samples, period):
    """Add a ``TrajectorySource`` ``name`` that holds row ``k`` of ``samples`` over
    ``[(k - 1/2) period, (k + 1/2) period)``, so that a tick at ``k period`` reads it whatever
    the round-off of the simulator's event times; return its output port."""
    breaks = (np.arange(samples.shape[0] + 1) - 0.5) * period
    held = PiecewisePolynomial.ZeroOrderHold(breaks, np.vstack([samples, samples[-1:]]).T)
    return builder.AddNamedSystem(name, TrajectorySource(held)).get_output_port()


def add_ports(builder, port, other, name):
    """Add an ``Adder`` ``name`` of the output ports ``port`` and ``other``; return its
    output port."""
    adder = builder.AddNamedSystem(name, Adder(2, port.size()))
    builder.Connect(port, adder.get_input_port(0))
    builder.Connect(other, adder.get_input_port(1))
    return adder.get_output_port()


def _encoder(model, revolute, period):
    """The encoder as a ``SymbolicVectorSystem``: state ``(Q_{k-1}, ticks seen > 0, w)``."""
    n = revolute.size
    step = 2 * math.pi / model.counts_per_turn
    u = MakeVectorVariable(2 * n, "x")
    quantised = [floor(u[j] / step + 0.5) * step if revolute[j] else u[j] for j in range(n)]
    if model.velocity == "true":
        return SymbolicVectorSystem(input=u, output=quantised + list(u[n:]))
    last, seen = MakeVectorVariable(n, "last"), MakeVectorVariable(1, "seen")[0]
    difference = [seen * (quantised[j] - last[j]) / period if revolute[j] else u[n + j]
                  for j in range(n)]
    state, dynamics, velocity = [*last, seen], [*quantised, 1.0], difference
    if model.filter_cutoff is not None:
        gain = 1.0 - math.exp(-2 * math.pi * model.filter_cutoff * period)
        lag = MakeVectorVariable(n, "lag")
        velocity = [lag[j] + gain * (difference[j] - lag[j]) if revolute[j] else u[n + j]
                    for j in range(n)]
        state, dynamics = [*state, *lag], [*dynamics, *velocity]
    return SymbolicVectorSystem(state=state, input=u, dynamics=dynamics,
                                output=quantised + velocity, time_period=period)


def sample_delay(periods, size, period):
    """A :class:`SensingDelay` of ``periods`` (>= 1) ticks of ``period`` (s) on a vector of
    ``size``, as a ``SymbolicVectorSystem``: a buffer of ``periods`` samples, newest first,
    and a flag that the first tick (which fills the buffer) has passed."""
    u = MakeVectorVariable(size, "x")
    seen = MakeVectorVariable(1, "seen")[0]
    buffer = [MakeVectorVariable(size, f"b{i}") for i in range(periods)]
    dynamics = list(u)
    for i in range(1, periods):
        dynamics += [seen * buffer[i - 1][j] + (1 - seen) * u[j] for j in range(size)]
    output = [seen * buffer[-1][j] + (1 - seen) * u[j] for j in range(size)]
    state = [x for b in buffer for x in b]
    return SymbolicVectorSystem(state=[*state, seen], input=u, dynamics=[*dynamics, 1.0],
                                output=output, time_period=period)
