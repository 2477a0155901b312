"""The C++ back-end of a symbolic law: its ``next_state`` in one ``SymbolicVectorSystem``.

:class:`SymbolicController` evaluates a :class:`~smclab.systems.controllers.symbolic_law.
SymbolicLaw`'s ``next_state`` once on symbolic variables and hands it to Drake's C++
``SymbolicVectorSystem`` (its output the control, held at the law's period; its discrete
state the law's internal entries), behind a
``MatrixGain`` of the signals linear in the inputs
(:mod:`~smclab.systems.controllers.linear_signals`) and, for a law with ``_initialize``, the
latch of its initial inputs (:mod:`~smclab.systems.controllers.symbolic_latch`); the state
layout is :mod:`~smclab.systems.controllers.symbolic_layout`'s.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, SymbolicVectorSystem, ZeroOrderHold

from smclab.systems.controllers.base import LawLayout
from smclab.systems.controllers.law_ports import FlatBuilder, LawPorts
from smclab.systems.controllers.symbolic_inputs import add_law_inputs, split_signals
from smclab.systems.controllers.symbolic_latch import (
    COMMON_PORTS,
    InputLatch,
    add_input_latch,
    latched_initialize,
)
from smclab.systems.controllers.symbolic_law import SymbolicLaw
from smclab.systems.controllers.symbolic_layout import (
    aliased_entries,
    flagged_entries,
    latched_constants,
)
from smclab.systems.controllers.symbolic_math import as_expression
from smclab.systems.controllers.symbolic_state import SymbolicState

__all__ = ["FlatSymbolicController", "SymbolicController", "make_symbolic_controller"]


class _SymbolicAssembly(SymbolicState, InputLatch, LawLayout):
    """The systems of a law's C++ form, added to a builder (a Diagram's own, or the parent's:
    :class:`~smclab.systems.controllers.law_ports.FlatBuilder`); see
    :class:`SymbolicController`."""

    @property
    def law(self):
        """The Python law this system was built from (not part of the diagram)."""
        return self._law

    @property
    def latched_entries(self):
        """The internal-state entries that follow the latched inputs (the law's initial values
        it then keeps, such as RISE's ``e2_initial``): :meth:`set_internal_state` takes them
        only at their latched value."""
        return tuple(sorted(self._constant))

    def _assemble(self, builder, law, shared_signals, held, control_in_state, feed_forward,
                  sinks):
        """Add the law's systems to ``builder`` and export its ports there; ``sinks``: give an
        input no system reads a sink (a Diagram's exported input needs one)."""
        if not isinstance(law, SymbolicLaw):
            raise ValueError(f"{type(law).__name__} has no symbolic form (next_state)")
        extra = [law.get_input_port(i).get_name() for i in range(law.num_input_ports())
                 if law.get_input_port(i).get_name() not in COMMON_PORTS]
        if extra:
            raise ValueError(f"{type(law).__name__} reads {', '.join(extra)}: the symbolic "
                             "back-end takes only state, desired_state, desired_acceleration")
        if control_in_state and not held:
            raise ValueError("control_in_state holds the control: it needs held=True")
        if feed_forward is not None and (shared_signals or not held or control_in_state):
            raise ValueError("a feed_forward needs shared_signals=False, held=True and "
                             "control_in_state=False")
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
            initial = latched_initialize(law, default, x0, x_desired0)
        # An entry starts from a value other than the state's zero: flag it.
        self._flagged = flagged_entries(self._internal_slices, initial)
        aliased = aliased_entries(law, self._internal_slices, x, x_desired, a_desired, default)
        self._aliased = aliased
        if aliased and not held:
            raise ValueError(f"{type(law).__name__} reads its held control back "
                             f"({', '.join(sorted(aliased))}): it needs held=True")
        self._constant = (latched_constants(law, self._internal_slices, self._flagged, x,
                                            x_desired, a_desired, default)
                          if shared_signals and self._latches else set())
        self._flagged -= self._constant
        flag = sym.Variable("initialized")
        # A memoryless SVS needs no periodic update: its control stays in the hold.
        control_in_state = bool(control_in_state) and any(
            name not in aliased and name not in self._constant for name in self._internal_slices)
        self._control_in_state = control_in_state
        # The SVS's state: the internal entries that are neither the held control nor latched
        # constants (and the flag); the control itself is its output, held by a ZeroOrderHold,
        # or the state's first entries (control_in_state).
        start = n if control_in_state else 0
        self._where, states, current = {}, [control] if control_in_state else [], []
        held_inputs = []  # the variables through which the expressions read the held control
        for name, where in self._internal_slices.items():
            size = where.stop - where.start
            if name in aliased:  # the held control itself: no state, no second expression
                z = (control if name not in self._flagged or control_in_state
                     else sym.MakeVectorVariable(size, name))
                if not control_in_state:
                    held_inputs.append(z)
                if name in self._flagged:
                    z = np.array([sym.if_then_else(flag > 0.5, as_expression(a),
                                                   as_expression(b))
                                  for a, b in zip(z, initial[where])], dtype=object)
                current.append(z)
                continue
            if name in self._constant:  # its latched value itself, read from the latch
                current.append(initial[where])
                continue
            z = sym.MakeVectorVariable(size, name)
            self._where[name] = slice(start, start + size)
            start += size
            states.append(z)
            if name in self._flagged:
                z = np.array([sym.if_then_else(flag > 0.5, as_expression(a), as_expression(b))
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
        expressions = list(np.ravel(u))
        for (name, where), part in zip(self._internal_slices.items(), internal_next):
            part = np.ravel(part)
            if part.size != where.stop - where.start:
                raise ValueError(f"{type(law).__name__}.next_state: entry {name!r} has "
                                 f"{part.size} values, its layout {where.stop - where.start}")
            if name not in aliased and name not in self._constant:
                expressions += list(part)
        if self._flagged:
            expressions.append(1.0)
        extra = [x0, x_desired0] if self._latches else []
        inputs = np.concatenate([x, x_desired, a_desired] + extra)
        expressions = [as_expression(e) for e in expressions]
        sizes = [e.size for e in [x, x_desired, a_desired] + extra]
        expressions, inputs, used, gain = split_signals(expressions, inputs, sizes,
                                                        shared_signals)
        states = np.concatenate(states) if states else np.zeros(0, dtype=object)
        output = expressions[:n]
        if control_in_state:  # the control's next value is a state row; the output reads it
            expressions, output = expressions[:n] + expressions, [as_expression(c)
                                                                  for c in control]
        svs = SymbolicVectorSystem(
            state=states, input=np.concatenate([np.array(inputs, dtype=object)] + held_inputs),
            dynamics=np.array(expressions[n:], dtype=object),
            output=np.array(output, dtype=object),
            time_period=self._period if states.size else 0.0)
        self._svs, ports, held_ports = add_law_inputs(builder, svs, sizes, used, gain,
                                                      [n] * len(held_inputs),
                                                      sinks=sinks and not self._latches)
        if feed_forward is not None and (aliased or self._latches):
            raise ValueError(f"{type(law).__name__} reads its control back or latches its "
                             "inputs: a feed_forward would change what it reads")
        self._hold, fan_out = None, {}
        if self._latches:  # (an input no signal reads goes into the latch, unread)
            self._hold, ports[:3], fan_out = add_input_latch(builder, n, ports)
        for i, name in enumerate(COMMON_PORTS):
            builder.ExportInput(ports[i], name)
        for name, port in fan_out.items():
            builder.ConnectInput(name, port)
        # The control, sampled at the law's ticks: its output is the hold's state, so nothing
        # of the law is evaluated between ticks (the SVS's own output would be, every step).
        self._control = None
        control = svs.get_output_port(0)
        if feed_forward is not None:  # the same multiplexer feeds the law and the term
            tau, exported = feed_forward(builder, ports[0].get_system().get_output_port(0))
            for name, port in exported.items():
                builder.ExportInput(port, name)
            total = builder.AddNamedSystem("model_plus_robust", Adder(2, n))
            builder.Connect(tau, total.get_input_port(0))
            builder.Connect(control, total.get_input_port(1))
            control = total.get_output_port()
        if held and not control_in_state:
            self._control = builder.AddNamedSystem("control_hold",
                                                   ZeroOrderHold(self._period, n))
            builder.Connect(control, self._control.get_input_port())
            for port in held_ports:
                builder.Connect(self._control.get_output_port(), port)
            control = self._control.get_output_port()
        builder.ExportOutput(control, "control")


class SymbolicController(_SymbolicAssembly, Diagram):
    """A law's :meth:`SymbolicLaw.next_state` run by Drake's C++ ``SymbolicVectorSystem``.

    Same ports as the Python law: inputs ``state`` (2n), ``desired_state`` (2n),
    ``desired_acceleration`` (n), output ``control`` (n), held between ticks. Inside, all of
    it C++: a ``Multiplexer`` of the inputs feeding the ``SymbolicVectorSystem``, whose output
    is the law's control at the current inputs and whose discrete state (update every
    ``period`` from t = 0) is the law's internal entries (none for a memoryless law); a
    ``ZeroOrderHold`` at the period samples the control at the same ticks and holds it. The
    hold's output is its state, so between ticks (the NAO's law at 10 ms over a 1 ms plant)
    nothing of the law is evaluated: Drake recomputes a ``SymbolicVectorSystem``'s output
    whenever time moves, copying its whole variable table each time. Where the law ticks at
    every plant step (``control_in_state``) and keeps internal entries, the control is instead
    the first entries of the ``SymbolicVectorSystem``'s own state (its next value the
    control's expressions, its output that state), one system fewer per step for the same
    numbers. An entry whose next value is the control itself (TDE's delayed torque) reads the
    held control instead of keeping a copy. An entry that does not start at zero (a nonzero
    default, or one the law's ``_initialize`` sets, as RISE's ``e2(0)``) takes its initial
    value on the first tick through an ``initialized`` flag, the last state entry.

    For a law with ``_initialize``, its inputs at the initial instant are latched, as the
    Python law's initialization event reads them, by an abstract-valued ``ZeroOrderHold``
    (``BusCreator`` -> hold -> ``BusSelector``) that samples once, at t = 0: its unrestricted
    update is computed from the same context as the plant's first step, so it sees the initial
    state, and the law's first tick, a discrete update, comes after both. ``_initialize`` is
    then evaluated symbolically on the latched inputs, inside the same expressions. A run that
    starts at t > 0, or a forced update by hand, needs :meth:`latch` first; a forced update
    by hand is one tick (:meth:`CalcForcedDiscreteVariableUpdate`).
    :meth:`internal_state` reads the law's internal state with the Python law's names
    (:class:`~smclab.systems.controllers.symbolic_state.SymbolicState`).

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
    held : bool
        Hold the control between ticks (``False``: ``control`` is the law's control at the
        current inputs, for a diagram that adds to it and holds the sum itself; refused for a
        law that reads its held control back).
    control_in_state : bool
        Hold the control in the ``SymbolicVectorSystem``'s state instead of a
        ``ZeroOrderHold`` (needs ``held``; a memoryless law keeps the hold, so that its SVS
        needs no periodic update): cheaper where the law ticks at every plant step, dearer
        where the plant steps between ticks (the SVS's output is re-read at every step).
    feed_forward : callable, optional
        ``feed_forward(builder, inputs) -> (tau, ports)``: adds to this diagram's builder a
        term read from ``inputs`` (the multiplexed ``[state; desired_state;
        desired_acceleration]``) and returns its output ``tau``, added to the law's control
        before the hold, and the input ports it exports by name (after the common ones): the
        model-based laws' ``tau_hat``
        (:class:`~smclab.systems.controllers.sliding_mode.ModelBasedDiagram`). Needs
        ``held``, the expressions whole and no entry that reads the control back.
    """

    def __init__(self, law, shared_signals=True, held=True, control_in_state=False,
                 feed_forward=None):
        super().__init__()
        builder = DiagramBuilder()
        self._assemble(builder, law, shared_signals, held, control_in_state, feed_forward,
                       sinks=True)
        builder.BuildInto(self)
        # Where the hold's group lies in this diagram's discrete state (subsystems in order).
        self._control_group = 0
        for system in self.GetSystems():
            if system is self._control:
                break
            self._control_group += system.num_discrete_state_groups()
        self.set_name(f"{type(law).__name__}_cpp")


class FlatSymbolicController(LawPorts, _SymbolicAssembly):
    """:class:`SymbolicController`'s systems added flat into a parent ``builder``, each named
    ``name + "_" + its name``, behind the same named ports
    (:class:`~smclab.systems.controllers.law_ports.LawPorts`): the same trajectory, one level
    of nesting less per step, and no sink for an input no expression reads. Its context is
    the parent's root context; a forced update by hand needs the Diagram form."""

    def __init__(self, law, shared_signals=True, held=True, control_in_state=False,
                 feed_forward=None, *, builder, name="controller"):
        flat = FlatBuilder(builder, f"{name}_")
        self._assemble(flat, law, shared_signals, held, control_in_state, feed_forward,
                       sinks=False)
        self._take_ports(flat, name)


def make_symbolic_controller(law, num_joints=None, gains=None, period=1e-3, *,
                             shared_signals=True, held=True, control_in_state=False,
                             feed_forward=None, builder=None, name="controller", **kwargs):
    """The C++ back-end of a law: a :class:`SymbolicController`, or with ``builder`` a
    :class:`FlatSymbolicController` added into it as ``name``.

    Parameters
    ----------
    law : SymbolicLaw or type
        A constructed law, or a law class constructed as
        ``law(num_joints, gains, period, **kwargs)``.
    num_joints, gains, period, kwargs
        Only with a law class.
    shared_signals, held, control_in_state, feed_forward
        See :class:`SymbolicController`.
    builder : DiagramBuilder, optional
        Add the law's systems flat into this builder instead of a Diagram of their own.
    name : str
        With ``builder``: the law's name there (its systems' prefix).
    """
    if isinstance(law, type):
        if num_joints is None:
            raise ValueError("a law class needs num_joints")
        law = law(num_joints, gains, period, **kwargs)
    if builder is not None:
        return FlatSymbolicController(law, shared_signals, held, control_in_state,
                                      feed_forward, builder=builder, name=name)
    return SymbolicController(law, shared_signals, held, control_in_state, feed_forward)
