"""A declared log layout: named output ports behind one C++ logger per rate.

``LogLayout.add(name, port)`` records a signal (``add_parts`` one port as several, a slice
each); ``finish()`` multiplexes every signal of one
rate into a single ``VectorLogSink`` (one publish event per sample instead of one per signal,
and no Python per sample). After a run, ``read(context)`` returns ``{name: (N, width) array}``
plus the sample times, which :mod:`smclab.diagrams.collect` turns into a ``RunResult``.
"""

import numpy as np
from pydrake.systems.primitives import LogVectorOutput, Multiplexer

__all__ = ["LogLayout"]


class LogLayout:
    """Signals to log at ``period``, by name.

    Parameters
    ----------
    builder : DiagramBuilder
    period : float
        Sample period (s).
    name : str, optional
        Suffix of the logger's and multiplexer's names (default the period), unique per
        diagram: two layouts at the same period (a law at the plant step, beside the
        plant-rate logs) need their own.
    """

    def __init__(self, builder, period, name=None):
        self._builder = builder
        self.period = float(period)
        self._name = f"{self.period:g}" if name is None else str(name)
        self._ports = []  # each logged port and its parts, [(name, size), ...] in order
        self._names = set()
        self._slices = {}
        self._held = set()
        self._negated = set()
        self._logger = None

    def add(self, name, port, held=False, negated=False):
        """Log the vector output ``port`` as ``name``; returns ``self`` for chaining.

        ``held``: ``port`` is a hold sampled at this layout's instants. The logger publishes
        at ``t_k`` before the samples of ``t_k`` are taken, so it reads the hold's sample of
        ``t_k`` at ``t_k+1``; :meth:`read` moves it back to row ``k`` (the last row keeps the
        sample still held when the run ends).

        ``negated``: :meth:`read` returns ``-port`` (exact), so a signal the diagram computes
        only with the opposite sign (the disturbance, applied as ``-tau_d``) is logged without
        a system that negates it every sample.
        """
        self._add_port(port, [(name, port.size())])
        if held:
            self._held.add(name)
        if negated:
            self._negated.add(name)
        return self

    def add_parts(self, port, parts):
        """Log the vector output ``port`` as consecutive named slices; returns ``self``.

        ``parts``: ``[(name, size), ...]``, the sizes summing to ``port``'s. :meth:`read`
        returns each as if logged alone, from one multiplexer input instead of one per part.
        """
        parts = [(str(name), int(size)) for name, size in parts]
        if sum(size for _, size in parts) != port.size():
            raise ValueError(f"parts {parts} do not sum to the port's size {port.size()}")
        self._add_port(port, parts)
        return self

    def _add_port(self, port, parts):
        if self._logger is not None:
            raise RuntimeError("the log layout is finished")
        for name, _ in parts:
            if name in self._names:
                raise ValueError(f"signal {name!r} is already logged")
        self._ports.append((port, parts))
        self._names.update(name for name, _ in parts)

    def __contains__(self, name):
        return name in self._names

    def finish(self):
        """Wire the multiplexer and the logger (call once, before ``builder.Build()``)."""
        entries = self._ports
        mux = self._builder.AddNamedSystem(f"log_mux_{self._name}",
                                           Multiplexer([port.size() for port, _ in entries]))
        start = 0
        for k, (port, parts) in enumerate(entries):
            self._builder.Connect(port, mux.get_input_port(k))
            for name, size in parts:
                self._slices[name] = slice(start, start + size)
                start += size
        self._logger = LogVectorOutput(mux.get_output_port(), self._builder, self.period)
        self._logger.set_name(f"logger_{self._name}")
        return self

    def read(self, context):
        """``(times, {name: (N, width) array})`` from the root ``context`` after a run."""
        log = self._logger.FindLog(context)
        data = log.data().T
        out = {n: -data[:, s] if n in self._negated else data[:, s]
               for n, s in self._slices.items()}
        for name in self._held:
            out[name] = np.vstack([out[name][1:], out[name][-1:]])
        return np.array(log.sample_times()), out
