"""The inputs of a symbolic law's C++ system: the linear signals and the ports they read.

With the signals linear in the inputs split off
(:func:`~smclab.systems.controllers.linear_signals.split_linear`), the
``SymbolicVectorSystem`` reads one ``MatrixGain`` of the multiplexed input ports, and a port
that no signal reads is not multiplexed (a sink that never evaluates it takes its place).
"""

import numpy as np
from pydrake.systems.primitives import MatrixGain, Multiplexer

from smclab.systems.controllers.linear_signals import split_linear

__all__ = ["add_law_inputs", "split_signals"]


def split_signals(dynamics, inputs, sizes, shared_signals):
    """``(dynamics, inputs, used, gain)``: the expressions ``dynamics`` of the variables
    ``inputs`` (blocks of ``sizes``, one per input port) on their linear signals, those
    signals, which blocks they read and their gain on the read blocks; without
    ``shared_signals`` (or for expressions that read no input) the raw ``dynamics`` and
    ``inputs``, every block read and no gain."""
    used, gain = [True] * len(sizes), None
    rest, variables, signals_gain = (split_linear(dynamics, inputs) if shared_signals
                                     else (None, [], None))
    if variables:  # (a law that reads no input at all keeps the raw ports)
        dynamics, inputs = rest, variables
        # An input port no signal reads is not multiplexed, so it is never evaluated.
        blocks = np.split(signals_gain, np.cumsum(sizes)[:-1], axis=1)
        used = [bool(np.any(block)) for block in blocks]
        gain = np.hstack([block for block, u in zip(blocks, used) if u])
    return dynamics, inputs, used, gain


def add_law_inputs(builder, svs, sizes, used, gain, raw_sizes=(), sinks=True):
    """Add the ``SymbolicVectorSystem`` ``svs`` to ``builder`` (named ``law``) behind the
    multiplexer of the used blocks (and the ``MatrixGain`` ``gain``, when not None), as
    :func:`split_signals` gives them, followed by blocks of ``raw_sizes`` that ``svs`` reads
    as they are (the held control). Returns ``(law, ports, raw_ports)``: the added system,
    each block's input port (the multiplexer's; for an unused block a sink's, or None
    without ``sinks``: the latch's bus carries it, or, added flat, nothing reads it) and each
    raw block's port."""
    read = [size for size, u in zip(sizes, used) if u]
    raw_sizes = list(raw_sizes)
    # Without a gain the raw blocks join the inputs' multiplexer; behind one, a second
    # multiplexer puts them after the signals.
    mux = builder.AddNamedSystem("inputs", Multiplexer(
        read + (raw_sizes if gain is None else [])))
    law = builder.AddNamedSystem("law", svs)
    if gain is None:
        builder.Connect(mux.get_output_port(0), law.get_input_port(0))
        raw_ports = [mux.get_input_port(len(read) + k) for k in range(len(raw_sizes))]
    else:
        signals = builder.AddNamedSystem("linear_signals", MatrixGain(gain))
        builder.Connect(mux.get_output_port(0), signals.get_input_port())
        if raw_sizes:
            joined = builder.AddNamedSystem("signals_and_held", Multiplexer(
                [gain.shape[0]] + raw_sizes))
            builder.Connect(signals.get_output_port(), joined.get_input_port(0))
            builder.Connect(joined.get_output_port(0), law.get_input_port(0))
            raw_ports = [joined.get_input_port(1 + k) for k in range(len(raw_sizes))]
        else:
            builder.Connect(signals.get_output_port(), law.get_input_port(0))
            raw_ports = []
    ports = []  # each input's port: the multiplexer's, or a sink that never reads it
    for size, u in zip(sizes, used):
        if u:
            ports.append(mux.get_input_port(sum(used[:len(ports)])))
        elif not sinks:
            ports.append(None)
        else:
            sink = builder.AddNamedSystem(f"unused_{len(ports)}",
                                          MatrixGain(np.zeros((1, size))))
            ports.append(sink.get_input_port())
    return law, ports, raw_ports
