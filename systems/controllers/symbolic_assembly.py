"""The systems of a symbolic law's C++ form, added to a builder.

:class:`SymbolicAssembly` evaluates a :class:`~smclab.systems.controllers.symbolic_law.
SymbolicLaw`'s ``next_state`` once on symbolic variables, hands it to Drake's C++
``SymbolicVectorSystem`` and adds it to a builder with its inputs (the linear signals'
``MatrixGain``, :mod:`~smclab.systems.controllers.symbolic_inputs`; the latch of the initial
inputs, :mod:`~smclab.systems.controllers.symbolic_latch`) and its control hold, exporting the
law's ports there: a Diagram's own builder
(:class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`) or the parent's
(:class:`~smclab.systems.controllers.law_ports.FlatBuilder`).
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.primitives import Adder, SymbolicVectorSystem, ZeroOrderHold

from smclab.systems.controllers.base import LawLayout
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

__all__ = ["SymbolicAssembly"]


class SymbolicAssembly(SymbolicState, InputLatch, LawLayout):
    """Mixin: the systems of a law's C++ form, added to a builder by :meth:`_assemble`; what
    they compute is :class:`~smclab.systems.controllers.symbolic_controller.
    SymbolicController`'s."""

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
