"""The symbolic law: one ``next_state``, written on floats or expressions, for both back-ends.

:class:`SymbolicLaw` gives a ``JointController`` its Python back-end's update (``next_state``
on numpy arrays, one callback per tick) and :meth:`SymbolicLaw.cpp`, the same ``next_state``
evaluated once on symbolic variables in Drake's C++ ``SymbolicVectorSystem``
(:class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`).
"""

import numpy as np

__all__ = ["SymbolicLaw"]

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
        """The law as a C++
        :class:`~smclab.systems.controllers.symbolic_controller.SymbolicController` (same
        ports, gains and period)."""
        # Imported here: the controller's module imports this one for its type check.
        from smclab.systems.controllers.symbolic_controller import make_symbolic_controller

        return make_symbolic_controller(cls(num_joints, gains, period, **kwargs))
