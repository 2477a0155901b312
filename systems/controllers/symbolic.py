"""One law, two back-ends: math helpers on floats or expressions, and the C++ builder.

A law written once as :meth:`SymbolicLaw.next_state`, in the paper's notation, on values that
may be floats (numpy arrays) or ``pydrake.symbolic`` expressions, runs two ways with the same
ports, state layout and gains:

- **python**: the law's own :class:`~smclab.systems.controllers.base.JointController`, one
  Python callback per tick (:meth:`SymbolicLaw._update` calls ``next_state`` on numpy arrays),
  for reading, stepping and debugging;
- **cpp**: :func:`make_symbolic_controller`, the same ``next_state`` evaluated once on symbolic
  variables and handed to Drake's C++ ``SymbolicVectorSystem`` (discrete state, ``time_period``
  = the law's period), no Python on the per-tick path.

The helpers :func:`sgn`, :func:`sat`, :func:`sqrt_abs`, :func:`exp` and :func:`abs_` take either
kind of value, so the law never asks which back-end it runs on. The C++ system's discrete state
is ``[control (n), internal (m), initialized (1, only when needed)]``: the control is held
between ticks (a zero-order hold, as in ``JointController``), and the ``initialized`` flag makes
the first tick use the law's initial internal state, latched from the inputs at
initialisation for a law with ``_initialize`` (RISE's ``e2(0)``) by a small Python system whose
only event is that initialisation.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

__all__ = ["SymbolicController", "SymbolicLaw", "abs_", "exp", "is_symbolic",
           "make_symbolic_controller", "sat", "sgn", "sqrt_abs"]

_SYMBOLIC_TYPES = (sym.Expression, sym.Variable)


def is_symbolic(value):
    """Whether ``value`` is a symbolic scalar or an object array (of expressions)."""
    if isinstance(value, np.ndarray):
        return value.dtype == object
    return isinstance(value, _SYMBOLIC_TYPES)


def _elementwise(function, value):
    """``function`` on each entry of a symbolic scalar or object array, as Expressions."""
    if isinstance(value, np.ndarray):
        out = [function(sym.Expression(entry)) for entry in value.flat]
        return np.array(out, dtype=object).reshape(value.shape)
    return function(sym.Expression(value))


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
        ``internal`` the internal state vector (empty for a memoryless law).
        """
        raise NotImplementedError(f"{type(self).__name__} must define next_state")

    def _update(self, context, x, x_desired, control_out, internal):
        # The Python back-end: next_state on the evaluated inputs, written into Drake's state.
        a_desired = (self._desired_acceleration_port.Eval(context)
                     if self.reads_desired_acceleration else None)
        if internal is None:
            control_out[:] = self.next_state(x, x_desired, a_desired, _NO_INTERNAL)[0]
        else:
            control_out[:], internal[:] = self.next_state(x, x_desired, a_desired, internal)

    @classmethod
    def cpp(cls, num_joints, gains=None, period=1e-3, **kwargs):
        """The law as a C++ :class:`SymbolicController` (same ports, gains and period)."""
        return make_symbolic_controller(cls(num_joints, gains, period, **kwargs))


class _InitialInternal(LeafSystem):
    """Holds a law's initial internal state, latched from the inputs by its ``_initialize``
    in an initialization event; its output is that state (C++, no per-tick Python)."""

    def __init__(self, law, default):
        super().__init__()
        n = law.num_joints
        self._law, self._default = law, default
        self._ports = (self.DeclareVectorInputPort("state", 2 * n),
                       self.DeclareVectorInputPort("desired_state", 2 * n))
        self.DeclareVectorInputPort("desired_acceleration", n)
        # NaN until latched: a law stepped without initialisation fails loudly, not silently.
        index = self.DeclareDiscreteState(np.full(default.size, np.nan))
        self.DeclareStateOutputPort("initial_internal", index)
        self.DeclareInitializationDiscreteUpdateEvent(self._latch)

    def _latch(self, context, discrete_state):
        internal = discrete_state.get_mutable_value(0)
        internal[:] = self._default
        self._law._initialize(context, self._ports[0].Eval(context),
                              self._ports[1].Eval(context), internal)


class SymbolicController(Diagram):
    """A law's :meth:`SymbolicLaw.next_state` run by Drake's C++ ``SymbolicVectorSystem``.

    Same ports as the Python law: inputs ``state`` (2n), ``desired_state`` (2n),
    ``desired_acceleration`` (n), output ``control`` (n), held between ticks. Inside: a
    ``Multiplexer`` of the inputs feeding the ``SymbolicVectorSystem`` (discrete state
    ``[control, internal, initialized]``, update every ``period`` from t = 0), and for a law
    with ``_initialize`` the system latching its initial internal state at initialisation.
    :meth:`internal_state` reads the law's internal state with the Python law's names.

    Parameters
    ----------
    law : SymbolicLaw
        A constructed Python law (its gains, period and layout are used; it is not added).
    """

    def __init__(self, law):
        super().__init__()
        if not isinstance(law, SymbolicLaw):
            raise ValueError(f"{type(law).__name__} has no symbolic form (next_state)")
        extra = [law.get_input_port(i).get_name() for i in range(law.num_input_ports())
                 if law.get_input_port(i).get_name()
                 not in ("state", "desired_state", "desired_acceleration")]
        if extra:
            raise ValueError(f"{type(law).__name__} reads {', '.join(extra)}: the symbolic "
                             "back-end takes only state, desired_state, desired_acceleration")
        n = law.num_joints
        self._law, self._n, self._period = law, n, law.period
        self._slices = law.internal_slices
        default = law.internal_state(law.CreateDefaultContext())
        m = default.size
        self._initializes = bool(getattr(law, "_initializes", False))
        self._flagged = self._initializes or bool(np.any(default != 0))
        x = sym.MakeVectorVariable(2 * n, "x")
        x_desired = sym.MakeVectorVariable(2 * n, "x_d")
        a_desired = sym.MakeVectorVariable(n, "a_d")
        control = sym.MakeVectorVariable(n, "u")
        internal = sym.MakeVectorVariable(m, "z") if m else np.zeros(0, dtype=object)
        inputs, states = [x, x_desired, a_desired], [control, internal]
        current = internal
        if self._flagged:
            # Before the first tick the law starts from its initial internal state: latched
            # from the inputs at initialisation (an input) or the law's constant default.
            flag = sym.Variable("initialized")
            if self._initializes:
                initial = sym.MakeVectorVariable(m, "z_0")
                inputs.append(initial)
            else:
                initial = default
            current = np.array([sym.if_then_else(flag > 0.5, sym.Expression(z),
                                                 sym.Expression(z0))
                                for z, z0 in zip(internal, initial)], dtype=object)
            states.append(np.array([flag], dtype=object))
        u, internal_next = law.next_state(x, x_desired, a_desired, current)
        dynamics = list(np.ravel(u)) + list(np.ravel(internal_next))
        if self._flagged:
            dynamics.append(1.0)
        dynamics = np.array([sym.Expression(e) for e in dynamics], dtype=object)
        state = np.concatenate(states)
        if dynamics.size != state.size:
            raise ValueError(f"{type(law).__name__}.next_state returned {dynamics.size} "
                             f"values for a state of {state.size}")
        svs = SymbolicVectorSystem(state=state, input=np.concatenate(inputs),
                                   dynamics=dynamics, output=control,
                                   time_period=self._period)
        builder = DiagramBuilder()
        sizes = [2 * n, 2 * n, n] + ([m] if self._initializes else [])
        mux = builder.AddNamedSystem("inputs", Multiplexer(sizes))
        self._svs = builder.AddNamedSystem("law", svs)
        builder.Connect(mux.get_output_port(0), svs.get_input_port(0))
        for i, name in enumerate(("state", "desired_state", "desired_acceleration")):
            builder.ExportInput(mux.get_input_port(i), name)
        self._latch = None
        if self._initializes:
            self._latch = builder.AddNamedSystem("initial_internal",
                                                 _InitialInternal(law, default))
            for name in ("state", "desired_state", "desired_acceleration"):
                builder.ConnectInput(name, self._latch.GetInputPort(name))
            builder.Connect(self._latch.get_output_port(0), mux.get_input_port(3))
        self._default = default
        builder.ExportOutput(svs.get_output_port(0), "control")
        builder.BuildInto(self)
        self.set_name(f"{type(law).__name__}_cpp")

    @property
    def law(self):
        """The Python law this system was built from (not part of the diagram)."""
        return self._law

    @property
    def num_joints(self):
        """Number of controlled joints."""
        return self._n

    @property
    def period(self):
        """Update period in seconds."""
        return self._period

    @property
    def internal_state_names(self):
        """Names of the entries of the internal state, in order (as the Python law's)."""
        return tuple(self._slices)

    @property
    def internal_slices(self):
        """``{name: slice}``: where each named entry lies in the internal state vector."""
        return dict(self._slices)

    def _state(self, context):
        return self.GetSubsystemContext(self._svs, context).get_discrete_state_vector()

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        return self._state(context).CopyToVector()[:self._n]

    def internal_state(self, context, name=None):
        """The law's internal state (a copy), from this system's context: all of it or the
        entry ``name``. Before the first tick it is the initial one (latched, for a law with
        ``_initialize``, once the context is initialised), as the Python law reports."""
        if name is not None and name not in self._slices:
            raise ValueError(f"no internal state {name!r}; valid: "
                             f"{', '.join(self._slices) or 'none'}")
        value = self._state(context).CopyToVector()
        m = self._default.size
        internal = value[self._n:self._n + m]
        if self._flagged and value[-1] < 0.5:
            internal = (self._default.copy() if self._latch is None else
                        self.GetSubsystemContext(self._latch, context)
                        .get_discrete_state_vector().CopyToVector())
        return internal if name is None else internal[self._slices[name]]

    def set_internal_state(self, context, value, name=None):
        """Overwrite the internal state (or its entry ``name``); it is then used as is."""
        value = np.asarray(value, dtype=float)
        if name is not None:
            full = self.internal_state(context)
            full[self._slices[name]] = value
            value = full
        state = self._state(context).CopyToVector()
        state[self._n:self._n + self._default.size] = value
        if self._flagged:
            state[-1] = 1.0
        self.GetMutableSubsystemContext(self._svs, context).SetDiscreteState(state)


def make_symbolic_controller(law, num_joints=None, gains=None, period=1e-3, **kwargs):
    """The C++ back-end of a law: a :class:`SymbolicController`.

    Parameters
    ----------
    law : SymbolicLaw or type
        A constructed law, or a law class constructed as
        ``law(num_joints, gains, period, **kwargs)``.
    num_joints, gains, period, kwargs
        Only with a law class.
    """
    if isinstance(law, type):
        if num_joints is None:
            raise ValueError("a law class needs num_joints")
        law = law(num_joints, gains, period, **kwargs)
    return SymbolicController(law)
