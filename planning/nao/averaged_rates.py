"""The engine's averaged rates: each velocity the mean of its latest two samples on a grid."""

import numpy as np
from pydrake.systems.primitives import MatrixGain, Multiplexer, ZeroOrderHold

__all__ = ["averaged_rates"]


def averaged_rates(builder, plant, period):
    """Add to ``builder`` a filter of the plant's state that the engine reads: the positions as
    they are, each velocity the mean of its value now and at the latest instant ``k period``
    before now (a ``ZeroOrderHold`` of the state on that grid). Returns ``(inputs, output)``:
    the input ports to feed the plant's state and the filtered state's output port.

    On the grid this is the two-tap mean ``(v_k + v_{k-1}) / 2``: a zero at the cycle's Nyquist
    frequency, a gain of ``cos(pi f period)`` and half a cycle's lag below it. A rate term read
    once per cycle and acting a cycle later closes the loop ``u_k = -g (u_{k-1} - u_{k-2})``
    (``g`` the rate gain times the share of a command the body follows within a cycle, over
    the period), stable for ``g < 1/2`` and unstable at the Nyquist frequency above it; on the
    mean rates the loop is ``u_k = -(g / 2) (u_{k-1} - u_{k-3})``, stable up to ``g`` = 1.4.
    """
    nq, nv = plant.num_positions(), plant.num_velocities()
    nx = nq + nv
    previous = builder.AddNamedSystem("previous_state", ZeroOrderHold(period, nx))
    mux = builder.AddNamedSystem("state_and_previous", Multiplexer([nx, nx]))
    gain = np.zeros((nx, 2 * nx))
    gain[:nq, :nq] = np.eye(nq)
    gain[nq:, nq:nx] = gain[nq:, nx + nq:] = 0.5 * np.eye(nv)
    mean = builder.AddNamedSystem("averaged_rates", MatrixGain(gain))
    builder.Connect(previous.get_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), mean.get_input_port())
    return (mux.get_input_port(0), previous.get_input_port()), mean.get_output_port()
