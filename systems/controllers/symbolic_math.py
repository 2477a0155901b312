"""The math of a symbolic law: helpers that take floats (numpy arrays) or expressions.

:func:`sgn`, :func:`sat`, :func:`clip`, :func:`sqrt_abs`, :func:`exp` and :func:`abs_` give
numpy's result on numbers and a ``pydrake.symbolic`` expression on expressions, so a law's
``next_state`` never asks which back-end it runs on.
"""

import numpy as np
import pydrake.symbolic as sym

__all__ = ["abs_", "as_expression", "clip", "exp", "is_symbolic", "sat", "sgn", "sqrt_abs"]

_SYMBOLIC_TYPES = (sym.Expression, sym.Variable)


def is_symbolic(value):
    """Whether ``value`` is a symbolic scalar or an object array (of expressions)."""
    if isinstance(value, np.ndarray):
        return value.dtype == object
    return isinstance(value, _SYMBOLIC_TYPES)


def as_expression(value):
    """``value`` (a number, Variable or Expression) as an Expression."""
    return value if isinstance(value, sym.Expression) else sym.Expression(value)


def _elementwise(function, value):
    """``function`` on each entry of a symbolic scalar or object array, as Expressions."""
    if isinstance(value, np.ndarray):
        out = [function(as_expression(entry)) for entry in value.flat]
        return np.array(out, dtype=object).reshape(value.shape)
    return function(as_expression(value))


def _sgn_expression(e):
    return sym.if_then_else(e > 0, 1.0, sym.if_then_else(e < 0, -1.0, 0.0))


def sgn(value):
    """Sign, ``sgn(0) = 0``: ``np.sign`` on numbers, nested ``if_then_else`` on expressions."""
    if is_symbolic(value):
        return _elementwise(_sgn_expression, value)
    return np.sign(value)


def sat(value):
    """Saturation to ``[-1, 1]`` (``sat(s / phi)`` is a boundary layer of width ``phi``)."""
    if is_symbolic(value):
        return _elementwise(lambda e: sym.min(sym.max(e, -1.0), 1.0), value)
    return np.minimum(np.maximum(value, -1.0), 1.0)


def sqrt_abs(value):
    """``sqrt(|value|)`` (super-twisting's ``|s|^(1/2)``)."""
    if is_symbolic(value):
        return _elementwise(lambda e: sym.sqrt(sym.abs(e)), value)
    return np.sqrt(np.abs(value))


def exp(value):
    """Exponential on numbers or expressions."""
    if is_symbolic(value):
        return _elementwise(sym.exp, value)
    return np.exp(value)


def abs_(value):
    """Absolute value on numbers or expressions (``abs`` is Python's builtin)."""
    if is_symbolic(value):
        return _elementwise(sym.abs, value)
    return np.abs(value)


def clip(value, limit):
    """``value`` clamped to ``[-limit, limit]`` per entry (an infinite limit leaves its entry
    alone); ``limit`` is a scalar or an array the size of ``value``."""
    if not is_symbolic(value):
        return np.minimum(np.maximum(value, -limit), limit)
    limits = np.broadcast_to(np.asarray(limit, dtype=float), np.shape(value))
    out = [as_expression(e) if not np.isfinite(b)
           else sym.min(sym.max(as_expression(e), -float(b)), float(b))
           for e, b in zip(np.ravel(value), limits.flat)]
    return np.array(out, dtype=object).reshape(np.shape(value))
