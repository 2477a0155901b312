"""The C++ back-end of a symbolic law: its ``next_state`` in one ``SymbolicVectorSystem``.

:class:`SymbolicController` evaluates a :class:`~smclab.systems.controllers.symbolic_law.
SymbolicLaw`'s ``next_state`` once on symbolic variables and hands it to Drake's C++
``SymbolicVectorSystem`` (its output the control, held at the law's period; its discrete
state the law's internal entries), behind a
``MatrixGain`` of the signals linear in the inputs
(:mod:`~smclab.systems.controllers.linear_signals`) and, for a law with ``_initialize``, the
latch of its initial inputs (:mod:`~smclab.systems.controllers.symbolic_latch`); the state
layout is :mod:`~smclab.systems.controllers.symbolic_layout`'s, the systems' assembly
:mod:`~smclab.systems.controllers.symbolic_assembly`'s. :class:`FlatSymbolicController` adds
the same systems flat into a parent builder.
"""

from pydrake.systems.framework import Diagram, DiagramBuilder

from smclab.systems.controllers.law_ports import FlatBuilder, LawPorts
from smclab.systems.controllers.symbolic_assembly import SymbolicAssembly

__all__ = ["FlatSymbolicController", "SymbolicController", "make_symbolic_controller"]


class SymbolicController(SymbolicAssembly, Diagram):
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


class FlatSymbolicController(LawPorts, SymbolicAssembly):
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
