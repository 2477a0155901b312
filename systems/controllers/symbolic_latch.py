"""The C++ latch of a symbolic law's initial inputs, and the initial internal state from them.

A law's ``_initialize`` (RISE's latch of ``e2(0)``) reads the inputs at the initial instant. In
the C++ back-end they are held by an abstract-valued ``ZeroOrderHold`` (``BusCreator`` -> hold
-> ``BusSelector``, :func:`add_input_latch`) that samples once, at t = 0, and ``_initialize`` is
evaluated on them (:func:`latched_initialize`), symbolically inside the law's expressions or
on the latched numbers (:class:`InputLatch`, the controller's reading of them).
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, BusValue
from pydrake.systems.primitives import BusCreator, BusSelector, ZeroOrderHold

from smclab.systems.controllers.symbolic_math import is_symbolic

__all__ = ["COMMON_PORTS", "LATCH_PERIOD", "InputLatch", "add_input_latch",
           "latched_initialize"]

#: The input ports of a law the symbolic back-end takes, in the multiplexer's order.
COMMON_PORTS = ("state", "desired_state", "desired_acceleration")

#: The latch samples once, at t = 0 (its next sample would come after 30000 years).
LATCH_PERIOD = 1e12


def latched_initialize(law, default, x0, x_desired0):
    """The law's initial internal state: its default, then its ``_initialize`` (if it has one)
    on the inputs ``x0, x_desired0`` (numbers or expressions)."""
    symbolic = is_symbolic(x0)
    internal = (np.array([sym.Expression(float(d)) for d in default], dtype=object) if symbolic
                else default.copy())
    if getattr(law, "_initializes", False):
        law._initialize(None, x0, x_desired0, internal)
    return internal


def add_input_latch(builder, n, ports):
    """Add to ``builder`` the latch of the inputs ``state`` and ``desired_state`` (2n each)
    feeding ``ports[3]`` and ``ports[4]`` (the latched inputs' ports; None: not read).

    ``ports[:3]`` are the law's input ports in :data:`COMMON_PORTS` order, None for one that
    no signal reads: it becomes an input of the latch's ``BusCreator`` (which carries it
    unread: no sink system per tick). Returns ``(hold, exported, fan_out)``: the
    ``ZeroOrderHold``, the port to export under each common name, and the latch's ports that
    the exported ``state`` and ``desired_state`` also feed (``{name: port}``, for
    ``builder.ConnectInput`` once exported).
    """
    bus = builder.AddNamedSystem("initial_inputs", BusCreator())
    hold = builder.AddNamedSystem("latch", ZeroOrderHold(
        LATCH_PERIOD, AbstractValue.Make(BusValue()), 0.0))
    split = builder.AddNamedSystem("latched_inputs", BusSelector())
    exported, fan_out = list(ports[:3]), {}
    for k, (name, size) in enumerate(zip(COMMON_PORTS, (2 * n, 2 * n, n))):
        if k < 2 or ports[k] is None:
            port = bus.DeclareVectorInputPort(name, size)
            if ports[k] is None:
                exported[k] = port
            else:
                fan_out[name] = port
    for k, name in enumerate(COMMON_PORTS[:2]):
        split.DeclareVectorOutputPort(name, 2 * n)
        if ports[3 + k] is not None:
            builder.Connect(split.get_output_port(k), ports[3 + k])
    builder.Connect(bus.get_output_port(0), hold.get_input_port())
    builder.Connect(hold.get_output_port(), split.get_input_port(0))
    return hold, exported, fan_out


class InputLatch:
    """Mixin of :class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`:
    its latch read and set by hand. Reads ``self._hold`` (the latch, or None for a law without
    ``_initialize``), ``self._law``, ``self._default`` and ``self._n``."""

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
        found = [bus.Find(name) for name in COMMON_PORTS[:2]]
        if any(f is None for f in found):
            return self._default.copy()
        return latched_initialize(self._law, self._default,
                                  *(np.array(f.get_value(), float) for f in found))

    def _fill_unlatched(self, context):
        """Give an empty latch (unused) finite inputs: the ``initialized`` flag skips the
        initial values, but the expressions still read the latched inputs."""
        if self._hold is not None and not self._is_latched(context):
            bus = BusValue()
            for name in COMMON_PORTS[:2]:
                bus.Set(name, AbstractValue.Make(BasicVector(np.zeros(2 * self._n))))
            self.GetMutableSubsystemContext(self._hold, context).SetAbstractState(0, bus)

    def _is_latched(self, context):
        bus = self.GetSubsystemContext(self._hold, context).get_abstract_state(0).get_value()
        return bus.Find(COMMON_PORTS[0]) is not None
