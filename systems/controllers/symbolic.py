"""One law, two back-ends: math helpers on floats or expressions, and the C++ builder.

A law written once as :meth:`SymbolicLaw.next_state`, in the paper's notation, on values that
may be floats (numpy arrays) or ``pydrake.symbolic`` expressions, runs two ways with the same
ports, state layout and gains:

- **python**: the law's own :class:`~smclab.systems.controllers.base.JointController`, one
  Python callback per tick (:meth:`SymbolicLaw._update` calls ``next_state`` on numpy arrays),
  for reading, stepping and debugging;
- **cpp**: :func:`make_symbolic_controller`, the same ``next_state`` evaluated once on symbolic
  variables and handed to Drake's C++ ``SymbolicVectorSystem`` (discrete state, ``time_period``
  = the law's period), no Python on the per-tick path; the signals linear in the inputs
  (errors, sliding variables) are computed once per tick by a ``MatrixGain`` before it.

The helpers :func:`sgn`, :func:`sat`, :func:`clip`, :func:`sqrt_abs`, :func:`exp` and
:func:`abs_` take either kind of value, so the law never asks which back-end it runs on. The
C++ system's discrete state is the control (held between ticks, a zero-order hold as in
``JointController``) and the law's internal entries; an entry whose next value is the control
itself (TDE's delayed torque) reads the held control instead of keeping a copy. A law's
``_initialize`` (RISE's latch of ``e2(0)``) is evaluated symbolically on its inputs at t = 0,
held by a C++ ``ZeroOrderHold`` that samples once, so no Python ``LeafSystem`` sits in the C++
back-end at all (pydrake costs any Python system a few microseconds per simulator step, even
one with no per-step callback).
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, BusValue, Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    BusCreator,
    BusSelector,
    MatrixGain,
    Multiplexer,
    SymbolicVectorSystem,
    ZeroOrderHold,
)

from smclab.systems.controllers.base import LawLayout
from smclab.systems.controllers.linear_signals import split_linear

__all__ = ["SymbolicController", "SymbolicLaw", "abs_", "clip", "exp", "is_symbolic",
           "make_symbolic_controller", "sat", "sgn", "sqrt_abs"]

_SYMBOLIC_TYPES = (sym.Expression, sym.Variable)


def is_symbolic(value):
    """Whether ``value`` is a symbolic scalar or an object array (of expressions)."""
    if isinstance(value, np.ndarray):
        return value.dtype == object
    return isinstance(value, _SYMBOLIC_TYPES)


def _expression(value):
    """``value`` (a number, Variable or Expression) as an Expression."""
    return value if isinstance(value, sym.Expression) else sym.Expression(value)


def _elementwise(function, value):
    """``function`` on each entry of a symbolic scalar or object array, as Expressions."""
    if isinstance(value, np.ndarray):
        out = [function(_expression(entry)) for entry in value.flat]
        return np.array(out, dtype=object).reshape(value.shape)
    return function(_expression(value))


def _sgn_expression(e):
    return sym.if_then_else(e > 0, 1.0, sym.if_then_else(e < 0, -1.0, 0.0))


def sgn(value):
    """Sign, ``sgn(0) = 0``: ``np.sign`` on numbers, nested ``if_then_else`` on expressions."""
    if is_symbolic(value):
        return _elementwise(_sgn_expression, value)
    return np.sign(value)


def sat(value):
    """Saturation to ``[-1, 1]`` (``sat(s / phi)`` is a boundary layer of width ``phi``)."""
    if is_symbolic(value):
        return _elementwise(lambda e: sym.min(sym.max(e, -1.0), 1.0), value)
    return np.minimum(np.maximum(value, -1.0), 1.0)


def sqrt_abs(value):
    """``sqrt(|value|)`` (super-twisting's ``|s|^(1/2)``)."""
    if is_symbolic(value):
        return _elementwise(lambda e: sym.sqrt(sym.abs(e)), value)
    return np.sqrt(np.abs(value))


def exp(value):
    """Exponential on numbers or expressions."""
    if is_symbolic(value):
        return _elementwise(sym.exp, value)
    return np.exp(value)


def abs_(value):
    """Absolute value on numbers or expressions (``abs`` is Python's builtin)."""
    if is_symbolic(value):
        return _elementwise(sym.abs, value)
    return np.abs(value)


def clip(value, limit):
    """``value`` clamped to ``[-limit, limit]`` per entry (an infinite limit leaves its entry
    alone); ``limit`` is a scalar or an array the size of ``value``."""
    if not is_symbolic(value):
        return np.minimum(np.maximum(value, -limit), limit)
    limits = np.broadcast_to(np.asarray(limit, dtype=float), np.shape(value))
    out = [_expression(e) if not np.isfinite(b)
           else sym.min(sym.max(_expression(e), -float(b)), float(b))
           for e, b in zip(np.ravel(value), limits.flat)]
    return np.array(out, dtype=object).reshape(np.shape(value))


_NO_INTERNAL = np.zeros(0)


class SymbolicLaw:
    """Mixin for a :class:`~smclab.systems.controllers.base.JointController` whose update is
    written once, as :meth:`next_state`, on floats or expressions.

    List it before ``JointController`` (``class Law(SymbolicLaw, JointController)``): it
    supplies the Python back-end's ``_update`` and the :meth:`cpp` constructor of the C++ one.
    A law that reads ``desired_acceleration`` sets ``reads_desired_acceleration = True`` (the
    Python back-end then evaluates that port each tick; otherwise ``next_state`` gets None).
    """

    reads_desired_acceleration = False

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick of the law: ``(control, internal_next)`` from the inputs and the current
        internal state (all numpy arrays, or all object arrays of expressions).

        ``x`` and ``x_desired`` are (q, v), ``a_desired`` the desired acceleration, and
        ``internal`` the internal state vector (empty for a memoryless law). ``internal_next``
        is the tuple of the next values of the named entries, in the layout's order (``()``
        for a memoryless law).
        """
        raise NotImplementedError(f"{type(self).__name__} must define next_state")

    def _update(self, context, x, x_desired, control_out, internal):
        # The Python back-end: next_state on the evaluated inputs, written into Drake's state
        # entry by entry (no concatenation on the hot path).
        a_desired = (self._desired_acceleration_port.Eval(context)
                     if self.reads_desired_acceleration else None)
        if internal is None:
            control_out[:] = self.next_state(x, x_desired, a_desired, _NO_INTERNAL)[0]
            return
        control_out[:], parts = self.next_state(x, x_desired, a_desired, internal)
        for where, part in zip(self._internal_slices.values(), parts):
            internal[where] = part

    @classmethod
    def cpp(cls, num_joints, gains=None, period=1e-3, **kwargs):
        """The law as a C++ :class:`SymbolicController` (same ports, gains and period)."""
        return make_symbolic_controller(cls(num_joints, gains, period, **kwargs))


_COMMON_PORTS = ("state", "desired_state", "desired_acceleration")

# The latch samples once, at t = 0 (its next sample would come after 30000 years).
_LATCH_PERIOD = 1e12


def _latched_initialize(law, default, x0, x_desired0):
    """The law's initial internal state: its default, then its ``_initialize`` (if it has one)
    on the inputs ``x0, x_desired0`` (numbers or expressions)."""
    symbolic = is_symbolic(x0)
    internal = (np.array([sym.Expression(float(d)) for d in default], dtype=object) if symbolic
                else default.copy())
    if getattr(law, "_initializes", False):
        law._initialize(None, x0, x_desired0, internal)
    return internal


class SymbolicController(LawLayout, Diagram):
    """A law's :meth:`SymbolicLaw.next_state` run by Drake's C++ ``SymbolicVectorSystem``.

    Same ports as the Python law: inputs ``state`` (2n), ``desired_state`` (2n),
    ``desired_acceleration`` (n), output ``control`` (n), held between ticks. Inside, all of
    it C++: a ``Multiplexer`` of the inputs feeding the ``SymbolicVectorSystem`` (update every
    ``period`` from t = 0), whose discrete state is the control and the law's internal
    entries. An entry that does not start at zero (a nonzero default, or one the law's
    ``_initialize`` sets, as RISE's ``e2(0)``) takes its initial value on the first tick
    through an ``initialized`` flag, the last state entry.

    For a law with ``_initialize``, its inputs at the initial instant are latched, as the
    Python law's initialization event reads them, by an abstract-valued ``ZeroOrderHold``
    (``BusCreator`` -> hold -> ``BusSelector``) that samples once, at t = 0: its unrestricted
    update is computed from the same context as the plant's first step, so it sees the initial
    state, and the law's first tick, a discrete update, comes after both. ``_initialize`` is
    then evaluated symbolically on the latched inputs, inside the same expressions. A run that
    starts at t > 0, or a forced update by hand, needs :meth:`latch` first.
    :meth:`internal_state` reads the law's internal state with the Python law's names.

    With ``shared_signals`` (the default), the parts of the expressions that are linear in
    the inputs (errors, sliding variables, the latched ``e2(0)``) are one C++ ``MatrixGain``
    between the ``Multiplexer`` and the ``SymbolicVectorSystem``, which reads each such signal
    once (:func:`~smclab.systems.controllers.linear_signals.split_linear`); the result equals
    the unsplit expressions' up to the order of floating-point operations. An entry that
    ``_initialize`` sets and the law then keeps as it is (RISE's ``e2(0)``) is then no state
    and needs no flag: the expressions read it from the latched inputs, a linear signal.

    Parameters
    ----------
    law : SymbolicLaw
        A constructed Python law (its gains, period and layout are used; it is not added).
    shared_signals : bool
        Split off the linear signals (``False``: one ``SymbolicVectorSystem`` on the raw
        inputs, for comparison).
    """

    def __init__(self, law, shared_signals=True):
        super().__init__()
        if not isinstance(law, SymbolicLaw):
            raise ValueError(f"{type(law).__name__} has no symbolic form (next_state)")
        extra = [law.get_input_port(i).get_name() for i in range(law.num_input_ports())
                 if law.get_input_port(i).get_name() not in _COMMON_PORTS]
        if extra:
            raise ValueError(f"{type(law).__name__} reads {', '.join(extra)}: the symbolic "
                             "back-end takes only state, desired_state, desired_acceleration")
        n = law.num_joints
        self._law, self._n, self._period = law, n, law.period
        self._internal_slices = law.internal_slices
        default = law.internal_state(law.CreateDefaultContext())
        self._default = default
        x = sym.MakeVectorVariable(2 * n, "x")
        x_desired = sym.MakeVectorVariable(2 * n, "x_d")
        a_desired = sym.MakeVectorVariable(n, "a_d")
        control = sym.MakeVectorVariable(n, "u")
        self._latches = bool(getattr(law, "_initializes", False))
        x0 = sym.MakeVectorVariable(2 * n, "x_0")
        x_desired0 = sym.MakeVectorVariable(2 * n, "x_d_0")
        with np.errstate(all="ignore"):
            initial = _latched_initialize(law, default, x0, x_desired0)
        # An entry starts from a value other than the state's zero: flag it.
        self._flagged = {name for name, where in self._internal_slices.items()
                         if not all(_expression(e).EqualTo(sym.Expression(0.0))
                                    for e in initial[where])}
        aliased = self._aliased_entries(law, x, x_desired, a_desired, default)
        self._aliased = aliased
        self._constant = (self._latched_constants(law, x, x_desired, a_desired, default)
                          if shared_signals and self._latches else set())
        self._flagged -= self._constant
        flag = sym.Variable("initialized")
        self._where, states, current, start = {}, [control], [], n
        for name, where in self._internal_slices.items():
            if name in aliased:  # the held control itself: no state, no second expression
                self._where[name] = slice(0, n)
                current.append(control)
                continue
            if name in self._constant:  # its latched value itself, read from the latch
                current.append(initial[where])
                continue
            size = where.stop - where.start
            z = sym.MakeVectorVariable(size, name)
            self._where[name] = slice(start, start + size)
            start += size
            states.append(z)
            if name in self._flagged:
                z = np.array([sym.if_then_else(flag > 0.5, _expression(a), _expression(b))
                              for a, b in zip(z, initial[where])], dtype=object)
            current.append(z)
        if self._flagged:
            states.append(np.array([flag], dtype=object))
        current = np.concatenate(current) if current else np.zeros(0, dtype=object)
        with np.errstate(all="ignore"):
            # Object-array arithmetic: Drake's symbolic internals may leave a floating-point
            # flag that numpy would report as a (meaningless) warning on the expressions.
            u, internal_next = law.next_state(x, x_desired, a_desired, current)
        if len(internal_next) != len(self._internal_slices):
            raise ValueError(f"{type(law).__name__}.next_state returned {len(internal_next)} "
                             f"internal entries, its layout has {len(self._internal_slices)}")
        dynamics = list(np.ravel(u))
        for (name, where), part in zip(self._internal_slices.items(), internal_next):
            part = np.ravel(part)
            if part.size != where.stop - where.start:
                raise ValueError(f"{type(law).__name__}.next_state: entry {name!r} has "
                                 f"{part.size} values, its layout {where.stop - where.start}")
            if name not in aliased and name not in self._constant:
                dynamics += list(part)
        if self._flagged:
            dynamics.append(1.0)
        extra = [x0, x_desired0] if self._latches else []
        inputs = np.concatenate([x, x_desired, a_desired] + extra)
        dynamics = [_expression(e) for e in dynamics]
        sizes = [e.size for e in [x, x_desired, a_desired] + extra]
        used, gain = [True] * len(sizes), None
        rest, variables, signals_gain = (split_linear(dynamics, inputs) if shared_signals
                                         else (None, [], None))
        if variables:  # (a law that reads no input at all keeps the raw ports)
            dynamics, inputs = rest, variables
            # An input port no signal reads is not multiplexed, so it is never evaluated.
            blocks = np.split(signals_gain, np.cumsum(sizes)[:-1], axis=1)
            used = [bool(np.any(block)) for block in blocks]
            gain = np.hstack([block for block, u in zip(blocks, used) if u])
        svs = SymbolicVectorSystem(
            state=np.concatenate(states), input=np.array(inputs, dtype=object),
            dynamics=np.array(dynamics, dtype=object), output=control,
            time_period=self._period)
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("inputs", Multiplexer(
            [size for size, u in zip(sizes, used) if u]))
        self._svs = builder.AddNamedSystem("law", svs)
        if gain is None:
            builder.Connect(mux.get_output_port(0), svs.get_input_port(0))
        else:
            signals = builder.AddNamedSystem("linear_signals", MatrixGain(gain))
            builder.Connect(mux.get_output_port(0), signals.get_input_port())
            builder.Connect(signals.get_output_port(), svs.get_input_port(0))
        ports = []  # each input's port: the multiplexer's, or a sink that never reads it
        for size, u in zip(sizes, used):
            if u:
                ports.append(mux.get_input_port(sum(used[:len(ports)])))
            else:
                sink = builder.AddNamedSystem(f"unused_{len(ports)}",
                                              MatrixGain(np.zeros((1, size))))
                ports.append(sink.get_input_port())
        for i, name in enumerate(_COMMON_PORTS):
            builder.ExportInput(ports[i], name)
        self._hold = None
        if self._latches:
            bus = builder.AddNamedSystem("initial_inputs", BusCreator())
            self._hold = builder.AddNamedSystem("latch", ZeroOrderHold(
                _LATCH_PERIOD, AbstractValue.Make(BusValue()), 0.0))
            split = builder.AddNamedSystem("latched_inputs", BusSelector())
            for k, name in enumerate(_COMMON_PORTS[:2]):
                bus.DeclareVectorInputPort(name, 2 * n)
                split.DeclareVectorOutputPort(name, 2 * n)
                builder.ConnectInput(name, bus.get_input_port(k))
                builder.Connect(split.get_output_port(k), ports[3 + k])
            builder.Connect(bus.get_output_port(0), self._hold.get_input_port())
            builder.Connect(self._hold.get_output_port(), split.get_input_port(0))
        builder.ExportOutput(svs.get_output_port(0), "control")
        builder.BuildInto(self)
        self.set_name(f"{type(law).__name__}_cpp")

    def _aliased_entries(self, law, x, x_desired, a_desired, default):
        """The entries, starting at zero, whose next value is the control itself (TDE's
        delayed torque): they read the held control instead of keeping a copy of it, so the
        control's expressions are evaluated once per tick (writing such an entry with
        :meth:`set_internal_state` also sets the held control)."""
        internal = (sym.MakeVectorVariable(default.size, "z") if default.size
                    else np.zeros(0, dtype=object))
        with np.errstate(all="ignore"):
            u, parts = law.next_state(x, x_desired, a_desired, internal)
        u = np.ravel(u)
        aliased = set()
        for name, part in zip(self._internal_slices, parts):
            part = np.ravel(part)
            if (name not in self._flagged and part.size == u.size
                    and all(_expression(a).EqualTo(_expression(b)) for a, b in zip(part, u))):
                aliased.add(name)
        return aliased

    def _latched_constants(self, law, x, x_desired, a_desired, default):
        """The entries ``_initialize`` sets that the law then keeps as they are (RISE's
        ``e2(0)``): the expressions read their latched value from the latch's inputs, so they
        need no state, no ``initialized`` flag and no update."""
        internal = sym.MakeVectorVariable(default.size, "z")
        with np.errstate(all="ignore"):
            _, parts = law.next_state(x, x_desired, a_desired, internal)
        constant = set()
        for (name, where), part in zip(self._internal_slices.items(), parts):
            part = np.ravel(part)
            if name in self._flagged and all(
                    _expression(a).EqualTo(sym.Expression(z))
                    for a, z in zip(part, internal[where])):
                constant.add(name)
        return constant

    @property
    def law(self):
        """The Python law this system was built from (not part of the diagram)."""
        return self._law

    def _state(self, context):
        return self.GetSubsystemContext(self._svs, context).get_discrete_state_vector()

    def latch(self, context):
        """Latch the law's initial inputs from ``context``'s current inputs, as the hold does
        at t = 0 (for stepping by hand, or a run that starts later)."""
        if self._hold is not None:
            hold_context = self.GetMutableSubsystemContext(self._hold, context)
            value = self._hold.get_input_port().Eval(hold_context)
            hold_context.SetAbstractState(0, value)

    def _initial(self, context):
        """The initial internal state: latched (or the default before the latch)."""
        if self._hold is None:
            return self._default.copy()
        bus = (self.GetSubsystemContext(self._hold, context).get_abstract_state(0)
               .get_value())
        found = [bus.Find(name) for name in _COMMON_PORTS[:2]]
        if any(f is None for f in found):
            return self._default.copy()
        return _latched_initialize(self._law, self._default,
                                   *(np.array(f.get_value(), float) for f in found))

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        return self._state(context).CopyToVector()[:self._n]

    def internal_state(self, context, name=None):
        """The law's internal state (a copy), from this system's context: all of it or the
        entry ``name``. Before the first tick it is the initial one (latched, for a law with
        ``_initialize``, once latched), as the Python law reports."""
        if name is not None and name not in self._internal_slices:
            raise ValueError(f"no internal state {name!r}; valid: "
                             f"{', '.join(self._internal_slices) or 'none'}")
        state = self._state(context).CopyToVector()
        internal = self._initial(context)
        ticked = not self._flagged or state[-1] > 0.5
        for entry, where in self._where.items():
            if entry not in self._flagged or ticked:
                internal[self._internal_slices[entry]] = state[where]
        return internal if name is None else internal[self._internal_slices[name]]

    def set_internal_state(self, context, value, name=None):
        """Overwrite the internal state (or its entry ``name``); it is then used as is."""
        value = np.asarray(value, dtype=float)
        if name is not None:
            full = self.internal_state(context)
            full[self._internal_slices[name]] = value
            value = full
        if self._constant:
            latched = self.internal_state(context)
            for entry in self._constant:
                where = self._internal_slices[entry]
                if not np.array_equal(value[where], latched[where], equal_nan=True):
                    raise ValueError(f"internal state {entry!r} is the law's latched initial "
                                     "value: it follows the inputs latch() reads, and cannot "
                                     "be set")
        state = self._state(context).CopyToVector()
        for entry, where in self._where.items():
            state[where] = value[self._internal_slices[entry]]
        if self._flagged:
            state[-1] = 1.0
        self.GetMutableSubsystemContext(self._svs, context).SetDiscreteState(state)
        if self._hold is not None and not self._is_latched(context):
            # The flag now skips the initial values, but the expressions still read the
            # latched inputs: give them (unused) finite values.
            bus = BusValue()
            for name in _COMMON_PORTS[:2]:
                bus.Set(name, AbstractValue.Make(BasicVector(np.zeros(2 * self._n))))
            self.GetMutableSubsystemContext(self._hold, context).SetAbstractState(0, bus)

    def _is_latched(self, context):
        bus = self.GetSubsystemContext(self._hold, context).get_abstract_state(0).get_value()
        return bus.Find(_COMMON_PORTS[0]) is not None


def make_symbolic_controller(law, num_joints=None, gains=None, period=1e-3, *,
                             shared_signals=True, **kwargs):
    """The C++ back-end of a law: a :class:`SymbolicController`.

    Parameters
    ----------
    law : SymbolicLaw or type
        A constructed law, or a law class constructed as
        ``law(num_joints, gains, period, **kwargs)``.
    num_joints, gains, period, kwargs
        Only with a law class.
    shared_signals : bool
        See :class:`SymbolicController`.
    """
    if isinstance(law, type):
        if num_joints is None:
            raise ValueError("a law class needs num_joints")
        law = law(num_joints, gains, period, **kwargs)
    return SymbolicController(law, shared_signals)
