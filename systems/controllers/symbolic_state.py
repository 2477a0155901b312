"""The C++ back-end's state read and set by hand: the held control and the internal entries.

:class:`SymbolicState` gives :class:`~smclab.systems.controllers.symbolic_controller.
SymbolicController` the Python law's view of its state, spread over the
``SymbolicVectorSystem``'s discrete state (the control, where it holds it, the entries it
keeps, then the ``initialized`` flag), the control hold (the control, and the entries that
are the control itself) and the latch (the entries that follow the latched inputs), and one
tick by hand.
"""

import numpy as np

__all__ = ["SymbolicState"]


class SymbolicState:
    """Mixin of :class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`.

    Reads ``self._svs`` (the ``SymbolicVectorSystem``), ``self._control`` (the control hold,
    or None when not held or held in the SVS's state: ``self._control_in_state``, its first
    ``self._n`` entries), ``self._control_group`` (the hold's group in the diagram's
    discrete state), ``self._where`` (entry -> slice of the SVS's state), ``self._aliased``,
    ``self._flagged``, ``self._constant`` and ``self._internal_slices``.
    """

    def CalcForcedDiscreteVariableUpdate(self, context, discrete_state):
        """One tick by hand: the law's forced update, with the control hold latching the
        law's control as its periodic update does (Drake's ``ZeroOrderHold`` declares no
        forced update of its own). Overrides the C++ method for Python callers only."""
        super().CalcForcedDiscreteVariableUpdate(context, discrete_state)
        if self._control is None:
            return
        control = self._control.get_input_port().Eval(self.GetSubsystemContext(self._control,
                                                                                context))
        discrete_state.get_mutable_vector(self._control_group).SetFromVector(control)

    def _state(self, context):
        """The SVS's state (the entries it keeps, then the flag), a copy."""
        if not self._svs.num_discrete_state_groups():
            return np.zeros(0)
        return (self.GetSubsystemContext(self._svs, context).get_discrete_state_vector()
                .CopyToVector())

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        if self._control_in_state:
            return self._state(context)[:self._n]
        if self._control is None:
            raise ValueError("this law's control is not held (held=False)")
        return (self.GetSubsystemContext(self._control, context).get_discrete_state_vector()
                .CopyToVector())

    def internal_state(self, context, name=None):
        """The law's internal state (a copy), from this system's context: all of it or the
        entry ``name``. Before the first tick it is the initial one (latched, for a law with
        ``_initialize``, once latched), as the Python law reports."""
        if name is not None and name not in self._internal_slices:
            raise ValueError(f"no internal state {name!r}; valid: "
                             f"{', '.join(self._internal_slices) or 'none'}")
        state = self._state(context)
        internal = self._initial(context)
        ticked = not self._flagged or state[-1] > 0.5
        for entry, where in self._where.items():
            if entry not in self._flagged or ticked:
                internal[self._internal_slices[entry]] = state[where]
        for entry in self._aliased:
            if entry not in self._flagged or ticked:
                internal[self._internal_slices[entry]] = self.control_state(context)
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
        state = self._state(context)
        for entry, where in self._where.items():
            state[where] = value[self._internal_slices[entry]]
        if self._flagged:
            state[-1] = 1.0
        for entry in self._aliased:  # the held control itself
            if self._control_in_state:
                state[:self._n] = value[self._internal_slices[entry]]
            else:
                self.GetMutableSubsystemContext(self._control, context).SetDiscreteState(
                    value[self._internal_slices[entry]])
        if state.size:
            self.GetMutableSubsystemContext(self._svs, context).SetDiscreteState(state)
        self._fill_unlatched(context)
