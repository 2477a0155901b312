"""The port and timing contract every smclab control law shares.

A controller for ``n`` joints reads ``state`` (q then v, 2n), ``desired_state`` (2n) and
``desired_acceleration`` (n), and writes ``control`` (n). It runs at a fixed ``period`` through a
periodic discrete update, and ``control`` is a discrete state group (a zero-order hold), so no
controller has direct feedthrough and no algebraic loop can form.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

__all__ = ["JointController", "LawLayout", "check_period"]


def check_period(period):
    """Validate a controller period (seconds) and return it as a float."""
    try:
        value = float(period)
    except (TypeError, ValueError):
        raise ValueError(f"period must be a number of seconds, got {period!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"period must be a finite number of seconds > 0, got {period!r}")
    return value


class LawLayout:
    """What every back-end of a law shares: its size, period and named internal entries.

    Mixed into the Python :class:`JointController` and the C++ ``SymbolicController``; both
    set ``_n``, ``_period`` and ``_internal_slices`` (``{name: slice}``).
    """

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
        """Names of the entries of the internal state, in order."""
        return tuple(self._internal_slices)

    @property
    def internal_slices(self):
        """``{name: slice}``: where each named entry lies in the internal state vector."""
        return dict(self._internal_slices)


class JointController(LawLayout, LeafSystem):
    """Base of the control laws: ports, discrete state groups and the periodic update.

    Subclasses call ``__init__`` with the layout of their internal discrete state and implement
    ``_update(context, x, x_desired, control_out, internal)``: ``x`` and ``x_desired`` are the
    evaluated ``state`` and ``desired_state`` inputs; ``control_out`` is the mutable control;
    ``internal`` is the mutable internal state (``None`` if it has none), one vector whose named
    entries are the slices :attr:`internal_slices` (one group keeps the update at two numpy
    views). Drake hands the update a copy of the current discrete state, so on entry
    ``internal`` holds the current values and the law overwrites it with the next ones.

    A law whose state starts from the first inputs (RISE's ``e2(0)``) also defines
    ``_initialize(context, x, x_desired, internal)``, run by an initialization event (Drake's
    ``Simulator.Initialize`` or ``ExecuteInitializationEvents``), and
    ``_is_initialized(internal)``. The periodic update then tests nothing. An update forced
    with ``CalcForcedDiscreteVariableUpdate`` (tests, manual stepping, no Simulator) runs
    ``_initialize`` first while ``_is_initialized`` is false, so a fresh context stepped by
    hand behaves as one initialised by a Simulator.

    Parameters
    ----------
    num_joints : int
        Number of controlled joints ``n``.
    period : float
        Update period in seconds.
    internal_size : int
        Size of the law's own discrete state (integrators, latches, delayed signals): one
        entry ``"internal"`` of zeros.
    internal_layout : dict, optional
        Instead of ``internal_size``: ``{name: initial value (1-D array) or size (zeros)}``,
        the named entries of the internal state in order (see :attr:`internal_state_names`).
    """

    def __init__(self, num_joints, period, internal_size=0, *, internal_layout=None):
        super().__init__()
        if not callable(getattr(self, "_update", None)):
            raise TypeError(f"{type(self).__name__} must define the control law's _update")
        if int(num_joints) != num_joints or num_joints < 1:
            raise ValueError(f"num_joints must be a positive integer, got {num_joints!r}")
        if internal_layout is not None and internal_size:
            raise ValueError("give internal_size or internal_layout, not both")
        n = int(num_joints)
        self._n = n
        self._period = check_period(period)
        self._state_port = self.DeclareVectorInputPort("state", 2 * n)
        self._desired_state_port = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._desired_acceleration_port = self.DeclareVectorInputPort("desired_acceleration", n)
        self._control_index = self.DeclareDiscreteState(n)
        if internal_layout is None:
            internal_layout = {"internal": internal_size} if internal_size > 0 else {}
        self._internal_slices, initial, start = {}, [], 0
        for name, value in internal_layout.items():
            part = (np.zeros(int(value)) if np.ndim(value) == 0
                    else np.asarray(value, dtype=float))
            if part.ndim != 1 or part.size == 0:
                raise ValueError(f"internal entry {name!r} must be a size > 0 or a 1-D array")
            self._internal_slices[name] = slice(start, start + part.size)
            initial.append(part)
            start += part.size
        self._internal_index = (self.DeclareDiscreteState(np.concatenate(initial))
                                if initial else None)
        self.DeclareStateOutputPort("control", self._control_index)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._discrete_update)
        # The same update on demand (CalcForcedDiscreteVariableUpdate), for tests and stepping.
        self.DeclareForcedDiscreteUpdateEvent(self._forced_update)
        self._initializes = callable(getattr(self, "_initialize", None))
        if self._initializes:
            self.DeclareInitializationDiscreteUpdateEvent(self._initialization_update)

    def _declare_model_inputs(self, model):
        """For a law on a nominal ``model``: check its size and declare ``plant_state`` and,
        for a walker's model, ``stance`` (``self._plant_state``, ``self._stance``)."""
        self._model = model
        if model is None:
            return
        if model.num_actuators != self._n:
            raise ValueError(f"model has {model.num_actuators} actuators, the controller "
                             f"{self._n} joints")
        plant = model.plant
        self._plant_state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self._stance = (self.DeclareVectorInputPort("stance", model.num_contacts)
                        if model.num_contacts else None)

    def _set_gains(self, gains, gains_class):
        """Store ``gains`` (default ``gains_class()``) as ``self.gains``, checking its type."""
        gains = gains_class() if gains is None else gains
        if not isinstance(gains, gains_class):
            raise ValueError(f"gains must be {gains_class.__name__}, got {type(gains).__name__}")
        self.gains = gains
        return gains

    def control_state(self, context):
        """The held control (a copy), from this system's context."""
        return context.get_discrete_state(self._control_index).CopyToVector()

    def _slice(self, name):
        if name not in self._internal_slices:
            raise ValueError(f"no internal state {name!r}; valid: "
                             f"{', '.join(self._internal_slices) or 'none'}")
        return self._internal_slices[name]

    def internal_state(self, context, name=None):
        """The law's internal discrete state (a copy), from this system's context: all of it
        (an empty array if there is none), or the entry ``name``."""
        if self._internal_index is None:
            if name is not None:
                self._slice(name)  # raises
            return np.zeros(0)
        value = context.get_discrete_state(self._internal_index).CopyToVector()
        return value if name is None else value[self._slice(name)]

    def set_internal_state(self, context, value, name=None):
        """Overwrite the internal discrete state (tests and warm starts), or its entry
        ``name``."""
        value = np.asarray(value, dtype=float)
        if name is not None:
            full = self.internal_state(context)
            full[self._slice(name)] = value
            value = full
        context.SetDiscreteState(self._internal_index, value)

    def _internal(self, discrete_state):
        return (None if self._internal_index is None
                else discrete_state.get_mutable_value(self._internal_index))

    def _discrete_update(self, context, discrete_state):
        # The hot path: two input evaluations and two numpy views, nothing else.
        self._update(context, self._state_port.Eval(context),
                     self._desired_state_port.Eval(context),
                     discrete_state.get_mutable_value(self._control_index),
                     self._internal(discrete_state))

    def _is_initialized(self, internal):
        """Whether ``internal`` has been initialised (laws with ``_initialize`` override it;
        the default never re-initialises in a forced update)."""
        return True

    def _initialization_update(self, context, discrete_state):
        self._initialize(context, self._state_port.Eval(context),
                         self._desired_state_port.Eval(context), self._internal(discrete_state))

    def _forced_update(self, context, discrete_state):
        if self._initializes and not self._is_initialized(self._internal(discrete_state)):
            self._initialization_update(context, discrete_state)
        self._discrete_update(context, discrete_state)
