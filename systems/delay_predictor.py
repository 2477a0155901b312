"""A steady-state Kalman filter of delayed measurements and its prediction over the delay.

A linear model ``z_{k+1} = A z_k + B u_k`` on a cycle, measured as ``y_k = C z_{k-D} +
noise``: the measurement that arrives at tick ``k`` is of the state ``D`` ticks before. The
filter runs on the measurements' own timeline (the Kalman gain of the undelayed problem,
:func:`kalman_gain`), and the estimate it gives at tick ``k`` is its posterior of ``z_{k-D}``
carried over the delay by the model and the ``D`` commands ``u_{k-D} .. u_{k-1}`` since:
``A^D e + sum_i A^(D-1-i) B u_{k-D+i}`` (or over fewer ticks, ``horizon``, the first
commands of the delay). It is the Kalman predictor of a system whose
measurement passes through ``D`` delay states, without those states in the Riccati equation.

:class:`DelayedKalmanPredictor` is two C++ ``SymbolicVectorSystem``\\ s: the filter's state
(the prior of ``z_{k-D}`` and the commands of the delay, updated on the cycle) and the
estimate, a function of that state and the measurement alone, so the command, which a
reader may compute from the estimate, feeds no output of the same tick.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.math import DiscreteAlgebraicRiccatiEquation
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

__all__ = ["DelayedKalmanPredictor", "kalman_gain"]


def kalman_gain(A, C, Q, R):
    """The steady-state Kalman gain ``L = P C^T (C P C^T + R)^-1`` of ``z_{k+1} = A z_k + w``,
    ``y_k = C z_k + v`` (covariances ``Q`` of ``w``, ``R`` of ``v``, positive definite), ``P``
    the prior covariance of the discrete algebraic Riccati equation: the posterior is
    ``e = p + L (y - C p)``."""
    A, C = np.atleast_2d(A), np.atleast_2d(C)
    P = DiscreteAlgebraicRiccatiEquation(A.T, C.T, np.atleast_2d(Q), np.atleast_2d(R))
    return P @ C.T @ np.linalg.inv(C @ P @ C.T + R)


def _linear(matrix, values):
    """``matrix @ values`` of symbolic values, the non-zero terms only."""
    return [sum((a * v for a, v in zip(row, values) if a), sym.Expression(0.0))
            for row in np.atleast_2d(matrix)]


class DelayedKalmanPredictor(Diagram):
    """The estimate of a linear model's state now from measurements ``delay`` ticks old
    (module doc).

    Input ports ``measurement`` (``y``, of ``C``'s rows) and, when ``B`` has columns,
    ``command`` (``u``, the model's input held over each cycle, read at its ticks); output
    ``estimate``, ``E`` times the predicted state (``E``: the identity by default). Before the
    first tick's update the filter knows no past: the first measurement gives the state
    ``Z y`` (``Z`` maps a measurement to the state it implies, e.g. a position at rest) and
    the delay's commands are the first tick's.

    Parameters
    ----------
    A, B, C : array_like
        The model on the cycle: ``(nz, nz)``, ``(nz, nu)`` (``nu`` may be 0), ``(ny, nz)``.
    L : array_like
        The filter's gain ``(nz, ny)`` (:func:`kalman_gain`).
    Z : array_like
        ``(nz, ny)``: the state the first measurement implies.
    delay : int
        Ticks between a measurement's sample and its arrival (>= 0).
    period : float
        The cycle (s).
    E : array_like, optional
        The estimate's rows, ``(ne, nz)``.
    horizon : int, optional
        The ticks the posterior is carried over, ``0 .. delay`` (default ``delay``: the state
        now; 0: the filtered state of the measured instant).
    """

    def __init__(self, A, B, C, L, Z, delay, period, E=None, horizon=None):
        super().__init__()
        A, C, L, Z = (np.atleast_2d(np.asarray(m, float)) for m in (A, C, L, Z))
        nz, ny = A.shape[0], C.shape[0]
        B = np.asarray(B, float).reshape(nz, -1)
        nu = B.shape[1]
        E = np.eye(nz) if E is None else np.atleast_2d(np.asarray(E, float))
        if isinstance(delay, bool) or not isinstance(delay, int) or delay < 0:
            raise ValueError(f"delay must be an integer >= 0 (ticks), got {delay!r}")
        horizon = delay if horizon is None else horizon
        if isinstance(horizon, bool) or not isinstance(horizon, int) or not (
                0 <= horizon <= delay):
            raise ValueError(f"horizon must be an integer in 0 .. delay ({delay}), got "
                             f"{horizon!r}")
        stored = delay if nu else 0  # the commands of the delay, oldest first
        prior = sym.MakeVectorVariable(nz, "p")
        buffer = [sym.MakeVectorVariable(nu, f"b{i}") for i in range(stored)]
        seen = sym.MakeVectorVariable(1, "seen")[0]
        y, u = sym.MakeVectorVariable(ny, "y"), sym.MakeVectorVariable(nu, "u")
        state = [*prior, *(v for b in buffer for v in b), seen]
        innovation = [yi - ci for yi, ci in zip(y, _linear(C, prior))]
        posterior = [p + g for p, g in zip(prior, _linear(L, innovation))]
        start = _linear(Z, y)
        # The filter's state: the next prior and the delay's commands shifted by one; at the
        # first tick, the prior from the first measurement and the delay's commands its own.
        known = [seen * a + (1 - seen) * b for a, b in zip(posterior, start)]
        past = [[seen * b[j] + (1 - seen) * u[j] for j in range(nu)] for b in buffer]
        first = past[0] if stored else list(u)
        next_prior = [a + b for a, b in zip(_linear(A, known), _linear(B, first))]
        dynamics = [*next_prior, *(v for b in past[1:] for v in b),
                    *(u if stored else []), 1.0]
        filt = SymbolicVectorSystem(state=state, input=[*y, *u], dynamics=dynamics,
                                    output=state, time_period=period)
        # The estimate: the posterior carried over the delay by the model and its commands
        # (the first measurement's state before the first update).
        estimate = posterior
        for i in range(horizon):
            pushed = _linear(B, buffer[i]) if stored else [0.0] * nz
            estimate = [a + b for a, b in zip(_linear(A, estimate), pushed)]
        output = [seen * a + (1 - seen) * b for a, b in zip(_linear(E, estimate),
                                                             _linear(E, start))]
        readout = SymbolicVectorSystem(input=[*state, *y], output=output)
        builder = DiagramBuilder()
        filt = builder.AddNamedSystem("filter", filt)
        readout = builder.AddNamedSystem("prediction", readout)
        reads = builder.AddNamedSystem("prediction_inputs", Multiplexer([len(state), ny]))
        builder.Connect(filt.get_output_port(), reads.get_input_port(0))
        builder.Connect(reads.get_output_port(), readout.get_input_port())
        builder.ExportInput(reads.get_input_port(1), "measurement")
        if nu:
            inputs = builder.AddNamedSystem("filter_inputs", Multiplexer([ny, nu]))
            builder.Connect(inputs.get_output_port(), filt.get_input_port())
            builder.ConnectInput("measurement", inputs.get_input_port(0))
            builder.ExportInput(inputs.get_input_port(1), "command")
        else:
            builder.ConnectInput("measurement", filt.get_input_port())
        builder.ExportOutput(readout.get_output_port(), "estimate")
        builder.BuildInto(self)
