"""The port and timing contract every smclab control law shares (DESIGN section 2).

A controller for ``n`` joints reads ``state`` (q then v, 2n), ``desired_state`` (2n) and
``desired_acceleration`` (n), and writes ``control`` (n). It runs at a fixed ``period`` through a
periodic discrete update, and ``control`` is a discrete state group (a zero-order hold), so no
controller has direct feedthrough and no algebraic loop can form.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

__all__ = ["JointController", "check_period"]


def check_period(period):
    """Validate a controller period (seconds) and return it as a float."""
    try:
        value = float(period)
    except (TypeError, ValueError):
        raise ValueError(f"period must be a number of seconds, got {period!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"period must be a finite number of seconds > 0, got {period!r}")
    return value


class JointController(LeafSystem):
    """Base of the control laws: ports, discrete state groups and the periodic update.

    Subclasses call ``__init__`` with the size of their internal discrete state and implement
    ``_update(context, x, x_desired, control_out, internal)``: ``x`` and ``x_desired`` are the
    evaluated ``state`` and ``desired_state`` inputs; ``control_out`` is the mutable control;
    ``internal`` is the mutable internal state (``None`` if it has none). Drake hands the update
    a copy of the current discrete state, so on entry ``internal`` holds the current values and
    the law overwrites it with the next ones.

    Parameters
    ----------
    num_joints : int
        Number of controlled joints ``n``.
    period : float
        Update period in seconds.
    internal_size : int
        Size of the law's own discrete state (integrators, latches, delayed signals).
    """

    def __init__(self, num_joints, period, internal_size=0):
        super().__init__()
        if not callable(getattr(self, "_update", None)):
            raise TypeError(f"{type(self).__name__} must define the control law's _update")
        if int(num_joints) != num_joints or num_joints < 1:
            raise ValueError(f"num_joints must be a positive integer, got {num_joints!r}")
        n = int(num_joints)
        self._n = n
        self._period = check_period(period)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n)
        self._desired_state_port = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._desired_acceleration_port = self.DeclareVectorInputPort("desired_acceleration", n)
        self._control_index = self.DeclareDiscreteState(n)
        self._internal_index = (
            self.DeclareDiscreteState(internal_size) if internal_size > 0 else None
        )
        self.DeclareStateOutputPort("control", self._control_index)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._discrete_update)
        # The same update on demand (CalcForcedDiscreteVariableUpdate), for tests and stepping.
        self.DeclareForcedDiscreteUpdateEvent(self._discrete_update)

    def _set_gains(self, gains, gains_class):
        """Store ``gains`` (default ``gains_class()``) as ``self.gains``, checking its type."""
        gains = gains_class() if gains is None else gains
        if not isinstance(gains, gains_class):
            raise ValueError(f"gains must be {gains_class.__name__}, got {type(gains).__name__}")
        self.gains = gains
        return gains

    @property
    def num_joints(self):
        """Number of controlled joints."""
        return self._n

    @property
    def period(self):
        """Update period in seconds."""
        return self._period

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        return context.get_discrete_state(self._control_index).CopyToVector()

    def internal_state(self, context):
        """The law's internal discrete state (a copy), from this system's context."""
        if self._internal_index is None:
            return np.zeros(0)
        return context.get_discrete_state(self._internal_index).CopyToVector()

    def set_internal_state(self, context, value):
        """Overwrite the internal discrete state (tests and warm starts)."""
        context.SetDiscreteState(self._internal_index, np.asarray(value, dtype=float))

    def _discrete_update(self, context, discrete_state):
        # The hot path: two input evaluations and one or two numpy views, nothing else.
        internal = (None if self._internal_index is None
                    else discrete_state.get_mutable_value(self._internal_index))
        self._update(context, self._state_port.Eval(context),
                     self._desired_state_port.Eval(context),
                     discrete_state.get_mutable_value(self._control_index), internal)
