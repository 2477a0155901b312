"""Joint reference sources giving ``desired_state`` (q_d then v_d) and ``desired_acceleration``.

Both sources are small diagrams of Drake's C++ primitives, so the reference costs no Python in
the simulation loop. :func:`add_reference` adds either one's primitives flat into a parent
builder instead (the same systems, so the same values): a nested Diagram costs the simulator
one more level of contexts, ports and events to walk on every step.
"""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Multiplexer,
    Sine,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["FlatReference", "SinusoidReference", "TrajectoryReference", "add_reference",
           "arm_paper_reference"]


def _vector(name, value, n=None):
    array = np.atleast_1d(np.asarray(value, dtype=float))
    if array.ndim != 1 or (n is not None and array.size != n):
        raise ValueError(f"{name} must be a 1-D array of {n} values, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return array


class SinusoidReference(Diagram):
    """``q_d = offset + amplitude sin(frequency t + phase)`` per joint, with exact derivatives.

    Parameters
    ----------
    amplitudes, frequencies, phases : array_like
        Per-joint amplitude (rad), angular frequency (rad/s) and phase (rad).
    offsets : array_like, optional
        Per-joint constant offset (rad); default zero.
    """

    def __init__(self, amplitudes, frequencies, phases, offsets=None):
        super().__init__()
        amplitudes = _vector("amplitudes", amplitudes)
        n = amplitudes.size
        frequencies = _vector("frequencies", frequencies, n)
        phases = _vector("phases", phases, n)
        offsets = np.zeros(n) if offsets is None else _vector("offsets", offsets, n)
        self.num_joints = n
        self._parameters = amplitudes, frequencies, phases, offsets
        builder = DiagramBuilder()
        for name, port in self._add_systems(builder, "").items():
            builder.ExportOutput(port, name)
        builder.BuildInto(self)

    def _add_systems(self, builder, prefix):
        """Add the reference's systems to ``builder`` (names prefixed); returns its outputs."""
        amplitudes, frequencies, phases, offsets = self._parameters
        n = self.num_joints
        sine = builder.AddNamedSystem(f"{prefix}sine", Sine(amplitudes, frequencies, phases))
        mux = builder.AddNamedSystem(f"{prefix}mux", Multiplexer([n, n]))
        if np.any(offsets != 0):
            offset = builder.AddNamedSystem(f"{prefix}offset", ConstantVectorSource(offsets))
            adder = builder.AddNamedSystem(f"{prefix}add_offset", Adder(2, n))
            builder.Connect(sine.get_output_port(0), adder.get_input_port(0))
            builder.Connect(offset.get_output_port(), adder.get_input_port(1))
            builder.Connect(adder.get_output_port(), mux.get_input_port(0))
        else:
            builder.Connect(sine.get_output_port(0), mux.get_input_port(0))
        builder.Connect(sine.get_output_port(1), mux.get_input_port(1))
        return {"desired_state": mux.get_output_port(),
                "desired_acceleration": sine.get_output_port(2)}


class TrajectoryReference(Diagram):
    """Reference from a Drake ``PiecewisePolynomial`` of joint positions.

    The trajectory must be at least twice differentiable where it is sampled (a cubic spline
    is); beyond its end, Drake holds the last polynomial's value.

    Parameters
    ----------
    trajectory : pydrake.trajectories.PiecewisePolynomial
        Joint positions, ``n x 1``.
    """

    def __init__(self, trajectory):
        super().__init__()
        if not isinstance(trajectory, PiecewisePolynomial):
            raise ValueError(f"trajectory must be a PiecewisePolynomial, got "
                             f"{type(trajectory).__name__}")
        if trajectory.cols() != 1:
            raise ValueError(f"trajectory must be a column (n x 1), got {trajectory.rows()} x "
                             f"{trajectory.cols()}")
        self.num_joints = trajectory.rows()
        self._trajectory = trajectory
        builder = DiagramBuilder()
        for name, port in self._add_systems(builder, "").items():
            builder.ExportOutput(port, name)
        builder.BuildInto(self)

    def _add_systems(self, builder, prefix):
        """Add the reference's systems to ``builder`` (names prefixed); returns its outputs."""
        trajectory = self._trajectory
        state = builder.AddNamedSystem(
            f"{prefix}position_velocity",
            TrajectorySource(trajectory, output_derivative_order=1))
        accel = builder.AddNamedSystem(
            f"{prefix}acceleration", TrajectorySource(trajectory.derivative(2)))
        return {"desired_state": state.get_output_port(),
                "desired_acceleration": accel.get_output_port()}


class FlatReference:
    """A reference whose systems sit flat in a parent diagram, seen by its output ports.

    ``outputs``: ``{name: output port of the parent's system}``; it has no inputs.
    """

    def __init__(self, name, outputs):
        self._name, self._outputs = name, dict(outputs)

    def get_name(self):
        """The reference's name (the prefix of its systems' names)."""
        return self._name

    def HasInputPort(self, name):
        """Always ``False``: a flat reference reads nothing."""
        return False

    def HasOutputPort(self, name):
        """Whether the reference has an output ``name``."""
        return name in self._outputs

    def GetOutputPort(self, name):
        """The output ``name``: a port of one of the reference's systems in the parent."""
        if name not in self._outputs:
            raise ValueError(f"{self._name} has no output port {name!r}; valid: "
                             f"{', '.join(self._outputs)}")
        return self._outputs[name]


def add_reference(builder, reference, name="reference"):
    """Add ``reference`` to ``builder`` as ``name``.

    A :class:`SinusoidReference` or :class:`TrajectoryReference` is added as its primitives,
    flat (named ``name + "_" + part``), and returned as a :class:`FlatReference`; any other
    system (a walking engine) is added whole and returned itself.
    """
    if isinstance(reference, (SinusoidReference, TrajectoryReference)):
        return FlatReference(name, reference._add_systems(builder, f"{name}_"))
    return builder.AddNamedSystem(name, reference)


def arm_paper_reference():
    """The arm paper's ``q_d = [sin t, cos t, sin(t + pi/3)]`` (section 5)."""
    return SinusoidReference(amplitudes=[1.0, 1.0, 1.0], frequencies=[1.0, 1.0, 1.0],
                             phases=[0.0, np.pi / 2, np.pi / 3])  # arm paper, section 5
