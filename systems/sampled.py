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
"""

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem, PortDataType

__all__ = ["GridSampled"]

#: Share of a period by which a read may fall short of the next grid instant and still be on
#: it (event times are sums of floating-point periods, a few ulp apart).
_SLACK = 1e-9


class GridSampled(LeafSystem):
    """The output of ``system`` at the instants ``k period``, held in between.

    Ports as ``system``'s (one vector input, one vector output, same names and sizes). The
    discrete state is ``[t_sample, value]``; before the first sample ``t_sample = -inf``, so
    the output is live until then.

    Parameters
    ----------
    system : LeafSystem
        Stateless (no continuous, discrete or abstract state), one vector input port and one
        vector output port; evaluated in a context of its own at ``(t_k, u(t_k))``.
    period : float
        The grid's spacing (s), > 0.

    Raises
    ------
    ValueError
        ``period`` not finite and positive; ``system`` with state or other ports.
    """

    def __init__(self, system, period):
        super().__init__()
        period = float(period)
        if not math.isfinite(period) or period <= 0:
            raise ValueError(f"period must be finite and > 0, got {period!r}")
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
        self._system, self._period = system, period
        self._inner = system.CreateDefaultContext()
        inner_in, inner_out = system.get_input_port(), system.get_output_port()
        self._input = self.DeclareVectorInputPort(inner_in.get_name(), inner_in.size())
        self._held = self.DeclareDiscreteState(
            np.concatenate([[-np.inf], np.zeros(inner_out.size())]))
        self._output = self.DeclareVectorOutputPort(
            inner_out.get_name(), BasicVector(inner_out.size()), self._calc,
            prerequisites_of_calc={self.time_ticket(), self.all_input_ports_ticket(),
                                   self.discrete_state_ticket(self._held)})
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._latch)

    @property
    def period(self):
        """The grid's spacing (s)."""
        return self._period

    def _calc(self, context, output):
        held = context.get_discrete_state(self._held).get_value()
        t = context.get_time()
        if t - held[0] < self._period * (1.0 - _SLACK):  # this cycle's sample: hold it
            output.SetFromVector(held[1:])
            return
        self._inner.SetTime(t)
        self._system.get_input_port().FixValue(self._inner, self._input.Eval(context))
        output.SetFromVector(self._system.get_output_port().Eval(self._inner))

    def _latch(self, context, discrete_state):
        # The output of this instant (cached: what every reader at t_k got), kept for the cycle.
        value = self._output.Eval(context)
        discrete_state.get_mutable_vector(self._held).SetFromVector(
            np.concatenate([[context.get_time()], value]))
