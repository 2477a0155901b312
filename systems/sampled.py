"""A stateless system's output computed on a fixed time grid and held between its instants.

A NAO's motion engine reads its sensors once per 10 ms DCM cycle, however fast the joint law
runs. :class:`GridSampled` runs any stateless direct-feedthrough system (the walking engine's
``WalkFeedback``) that way: at each grid instant ``t_k = k period`` its output is the system's
output *in that very context* (the same value, from the same evaluation, as the system wired
in directly), and between instants it is that value held.

Why not a ``ZeroOrderHold`` after the system: all discrete updates at one instant read the
pre-update context, so a law ticking at ``t_k`` would read the hold's sample of ``t_k - period``,
a one-cycle delay (a 10 ms law would walk on last cycle's feedback). Here the output is live
when the held sample is a whole period old, and a discrete update at ``t_k`` keeps the value
every reader of that instant was given. (A latch in the unrestricted-update phase, which runs
first, would not do either: the discrete plant steps there too, so it would read the state
before the step, not the one the law reads.) Drake's lazy ``PortSwitch`` needs an
``InputPortIndex`` selector that no C++ primitive derives from time, so between instants one
cheap Python call per read copies the held vector; the wrapped system (the costly part) runs
only at the grid instants.

Between instants the value may also move (``hold``): ``"zero"`` holds the latest sample;
``"ramp"`` goes linearly from the previous sample to the latest one (a first-order hold one
period late, as the NAO's DCM interpolates joint commands: continuous, but a law on the grid
gets last cycle's value); ``"extrapolate"`` goes on along the slope of the last two samples (no
lag, a jump at each instant by the slope's change, an overshoot where the value turns).
"""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem, PortDataType

__all__ = ["HOLDS", "GridSampled"]

#: The ways to go between grid instants (:class:`GridSampled`'s ``hold``).
HOLDS = ("zero", "ramp", "extrapolate")

#: Share of a period by which a read may fall short of the next grid instant and still be on
#: it (event times are sums of floating-point periods, a few ulp apart).
_SLACK = 1e-9


class GridSampled(LeafSystem):
    """The output of ``system`` at the instants ``k period``, held (or ramped) in between.

    Ports as ``system``'s (one vector input, one vector output, same names and sizes). The
    discrete state is ``[t_sample, value, previous]`` (the latest sample, its time and the
    sample before it); before the first sample ``t_sample = -inf``, so the output is live until
    then, and the first sample's ``previous`` is itself (no slope yet).

    Parameters
    ----------
    system : LeafSystem
        Stateless (no continuous, discrete or abstract state), one vector input port and one
        vector output port; evaluated in a context of its own at ``(t_k, u(t_k))``.
    period : float
        The grid's spacing (s), > 0.
    hold : str
        Between ``t_k`` and ``t_k + period``, with ``f = (t - t_k) / period``, ``y_k`` the
        sample of ``t_k`` and ``y_{k-1}`` the one before: ``"zero"`` (default) ``y_k``, live at
        ``t_k``; ``"ramp"`` ``y_{k-1} + f (y_k - y_{k-1})``, which is ``y_{k-1}`` at ``t_k``
        (one period late); ``"extrapolate"`` ``y_k + f (y_k - y_{k-1})``, live at ``t_k``.

    Raises
    ------
    ValueError
        ``period`` not finite and positive; ``hold`` not one of :data:`HOLDS`; ``system``
        with state or other ports.
    """

    def __init__(self, system, period, hold="zero"):
        super().__init__()
        period = float(period)
        if not math.isfinite(period) or period <= 0:
            raise ValueError(f"period must be finite and > 0, got {period!r}")
        if hold not in HOLDS:
            raise ValueError(f"hold must be one of {HOLDS}, got {hold!r}")
        if (system.num_input_ports() != 1 or system.num_output_ports() != 1
                or system.get_input_port().get_data_type() != PortDataType.kVectorValued
                or system.get_output_port().get_data_type() != PortDataType.kVectorValued):
            raise ValueError("system must have one vector input port and one vector output "
                             f"port, got {system.num_input_ports()} in, "
                             f"{system.num_output_ports()} out")
        if (system.num_continuous_states() or system.num_discrete_state_groups()
                or system.num_abstract_states()):
            raise ValueError("system must be stateless (its outputs are recomputed in a "
                             "context of its own)")
        self._system, self._period, self._hold = system, period, hold
        self._inner = system.CreateDefaultContext()
        inner_in, inner_out = system.get_input_port(), system.get_output_port()
        self._input = self.DeclareVectorInputPort(inner_in.get_name(), inner_in.size())
        self._held = self.DeclareDiscreteState(
            np.concatenate([[-np.inf], np.zeros(2 * inner_out.size())]))
        self._output = self.DeclareVectorOutputPort(
            inner_out.get_name(), BasicVector(inner_out.size()), self._calc,
            prerequisites_of_calc={self.time_ticket(), self.all_input_ports_ticket(),
                                   self.discrete_state_ticket(self._held)})
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._latch)

    @property
    def period(self):
        """The grid's spacing (s)."""
        return self._period

    @property
    def hold(self):
        """How the output goes between grid instants (one of :data:`HOLDS`)."""
        return self._hold

    def _live(self, context):
        """The wrapped system's output at this context's time and input."""
        self._inner.SetTime(context.get_time())
        self._system.get_input_port().FixValue(self._inner, self._input.Eval(context))
        return self._system.get_output_port().Eval(self._inner)

    def _calc(self, context, output):
        held = context.get_discrete_state(self._held).get_value()
        n = (held.size - 1) // 2
        value, previous = held[1:1 + n], held[1 + n:]
        f = (context.get_time() - held[0]) / self._period
        if self._hold == "ramp":
            if held[0] == -np.inf:
                output.SetFromVector(self._live(context))
            elif f >= 1.0 - _SLACK:  # the ramp is over (at t_k: last cycle's sample exactly)
                output.SetFromVector(value)
            else:  # written so that f = 1 gives the sample itself
                output.SetFromVector(value - (1.0 - max(f, 0.0)) * (value - previous))
            return
        if f >= 1.0 - _SLACK:  # a grid instant (or before the first): live
            output.SetFromVector(self._live(context))
        elif self._hold == "zero":
            output.SetFromVector(value)
        else:  # extrapolate
            output.SetFromVector(value + max(f, 0.0) * (value - previous))

    def _latch(self, context, discrete_state):
        held = context.get_discrete_state(self._held).get_value()
        # This instant's sample: for "zero" and "extrapolate" the output every reader at t_k
        # got (cached, not evaluated again); "ramp" outputs last cycle's there, so evaluate.
        value = np.array(self._live(context) if self._hold == "ramp"
                         else self._output.Eval(context))
        n = value.size
        previous = value if held[0] == -np.inf else held[1:1 + n]
        discrete_state.get_mutable_vector(self._held).SetFromVector(
            np.concatenate([[context.get_time()], value, previous]))
