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

    Subclasses call ``__init__`` with their internal discrete state and implement
    ``_update(context, x, x_desired, control_out, internal)``: ``x`` and ``x_desired`` are the
    evaluated ``state`` and ``desired_state`` inputs; ``control_out`` is the mutable control;
    ``internal`` is the mutable internal state: ``None`` without one, the group's array when
    there is one group, or a tuple of the groups' arrays in their declared order when there are
    several. Drake hands the update a copy of the current discrete state, so on
    entry ``internal`` holds the current values and the law overwrites it with the next ones.

    A law whose state starts from the first inputs (RISE's ``e2(0)``) also defines
    ``_initialize(context, x, x_desired, internal)``, run by an initialization event (Drake's
    ``Simulator.Initialize``), and ``_is_initialized(internal)``. The periodic update then
    tests nothing. An update forced with ``CalcForcedDiscreteVariableUpdate`` (tests, manual
    stepping, no Simulator) runs ``_initialize`` first while ``_is_initialized`` is false, so a
    fresh context stepped by hand behaves as one initialised by a Simulator.

    Parameters
    ----------
    num_joints : int
        Number of controlled joints ``n``.
    period : float
        Update period in seconds.
    internal_size : int
        Size of the law's own discrete state (integrators, latches, delayed signals), one
        unnamed group ``"internal"`` of zeros.
    internal_groups : dict, optional
        Instead of ``internal_size``: ``{name: initial value (array) or size (zeros)}``, one
        named discrete state group each (see :attr:`internal_state_names`).
    """

    def __init__(self, num_joints, period, internal_size=0, *, internal_groups=None):
        super().__init__()
        if not callable(getattr(self, "_update", None)):
            raise TypeError(f"{type(self).__name__} must define the control law's _update")
        if int(num_joints) != num_joints or num_joints < 1:
            raise ValueError(f"num_joints must be a positive integer, got {num_joints!r}")
        if internal_groups is not None and internal_size:
            raise ValueError("give internal_size or internal_groups, not both")
        n = int(num_joints)
        self._n = n
        self._period = check_period(period)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n)
        self._desired_state_port = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._desired_acceleration_port = self.DeclareVectorInputPort("desired_acceleration", n)
        self._control_index = self.DeclareDiscreteState(n)
        if internal_groups is None:
            internal_groups = {"internal": internal_size} if internal_size > 0 else {}
        self._internal_groups = {}  # name -> discrete state group index, declaration order
        for name, value in internal_groups.items():
            initial = (np.zeros(int(value)) if np.ndim(value) == 0
                       else np.asarray(value, dtype=float))
            if initial.ndim != 1 or initial.size == 0:
                raise ValueError(f"internal group {name!r} must be a size > 0 or a 1-D array")
            self._internal_groups[name] = self.DeclareDiscreteState(initial)
        self._internal_indices = tuple(self._internal_groups.values())
        self._single_group = len(self._internal_indices) == 1
        self.DeclareStateOutputPort("control", self._control_index)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._discrete_update)
        # The same update on demand (CalcForcedDiscreteVariableUpdate), for tests and stepping.
        self.DeclareForcedDiscreteUpdateEvent(self._forced_update)
        self._initializes = callable(getattr(self, "_initialize", None))
        if self._initializes:
            self.DeclareInitializationDiscreteUpdateEvent(self._initialization_update)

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

    @property
    def internal_state_names(self):
        """Names of the internal discrete state groups, in the order :meth:`internal_state`
        concatenates them."""
        return tuple(self._internal_groups)

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        return context.get_discrete_state(self._control_index).CopyToVector()

    def internal_state(self, context, name=None):
        """The law's internal discrete state (a copy), from this system's context.

        With ``name``, that group only; otherwise every group concatenated in the order of
        :attr:`internal_state_names` (an empty array if there are none).
        """
        if name is not None:
            if name not in self._internal_groups:
                raise ValueError(f"no internal state {name!r}; valid: "
                                 f"{', '.join(self._internal_groups) or 'none'}")
            return context.get_discrete_state(self._internal_groups[name]).CopyToVector()
        if not self._internal_indices:
            return np.zeros(0)
        return np.concatenate([context.get_discrete_state(i).CopyToVector()
                               for i in self._internal_indices])

    def set_internal_state(self, context, value, name=None):
        """Overwrite the internal discrete state (tests and warm starts): one group by
        ``name``, or all of them from one concatenated vector."""
        value = np.asarray(value, dtype=float)
        if name is not None:
            self.internal_state(context, name)  # checks the name
            context.SetDiscreteState(self._internal_groups[name], value)
            return
        sizes = [context.get_discrete_state(i).size() for i in self._internal_indices]
        if value.shape != (sum(sizes),):
            raise ValueError(f"internal state has {sum(sizes)} entries "
                             f"({', '.join(self._internal_groups)}), got shape {value.shape}")
        for index, part in zip(self._internal_indices, np.split(value, np.cumsum(sizes)[:-1])):
            context.SetDiscreteState(index, part)

    def _internal_views(self, discrete_state):
        if not self._internal_indices:
            return None
        if self._single_group:
            return discrete_state.get_mutable_value(self._internal_indices[0])
        return tuple(discrete_state.get_mutable_value(i) for i in self._internal_indices)

    def _discrete_update(self, context, discrete_state):
        # The hot path: two input evaluations and a few numpy views, nothing else.
        self._update(context, self._state_port.Eval(context),
                     self._desired_state_port.Eval(context),
                     discrete_state.get_mutable_value(self._control_index),
                     self._internal_views(discrete_state))

    def _initialization_update(self, context, discrete_state):
        self._initialize(context, self._state_port.Eval(context),
                         self._desired_state_port.Eval(context),
                         self._internal_views(discrete_state))

    def _forced_update(self, context, discrete_state):
        if self._initializes and not self._is_initialized(self._internal_views(discrete_state)):
            self._initialization_update(context, discrete_state)
        self._discrete_update(context, discrete_state)
