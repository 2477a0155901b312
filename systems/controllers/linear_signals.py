"""A law's expressions split into shared linear signals and a small nonlinear rest.

Drake's ``Expression::Evaluate`` interprets a tree, and a sliding variable ``sigma = de/dt +
beta e`` that a law uses five times is five copies of its subtree per tick. :func:`split_linear`
finds, in every expression, each maximal subexpression that is linear in the inputs alone (no
constant, no state) with power-of-two coefficients, and replaces it by one variable per
distinct linear function (functions that are power-of-two multiples of one another share one).
A product by a power of two rounds nothing, so each signal is zero exactly where its
subexpression is, and a sign of it switches where the unsplit law's does; in
``de/dt + beta e`` the differences are signals and ``beta e`` stays in the rest. The linear
signals are then one matrix product of the inputs (a C++ ``MatrixGain``), and the nonlinear
rest reads them as inputs, each evaluated once per tick. The terms of a sum that are linear in
the inputs are gathered into one signal before the rest of the sum is rewritten, so
``v - v_d`` inside a longer sum is one signal, not two.
"""

import math

import numpy as np
import pydrake.symbolic as sym

__all__ = ["split_linear"]

_LEAVES = (sym.ExpressionKind.Constant, sym.ExpressionKind.Var)


def _power_of_two(c):
    """Whether ``c`` is +-2^k: a product by it rounds nothing."""
    return math.frexp(c)[0] in (0.5, -0.5)


class _Signals:
    """The distinct linear functions of the inputs met so far, each with its variable."""

    def __init__(self, inputs):
        self.inputs = list(inputs)
        self.index = {v.get_id(): k for k, v in enumerate(self.inputs)}
        self.input_set = sym.Variables(self.inputs)
        self.rows, self.variables, self._keys = [], [], {}

    def linear_part(self, e):
        """``(row, constant)`` when ``e`` is affine in the inputs alone, else ``None``."""
        variables = e.GetVariables()
        if variables.empty() or not variables.IsSubsetOf(self.input_set):
            return None
        if not e.is_polynomial() or sym.Polynomial(e).TotalDegree() > 1:
            return None
        row, constant = sym.DecomposeAffineExpression(e, self.index)
        row = np.asarray(row, dtype=float).ravel()
        if not all(_power_of_two(c) for c in row[row != 0.0]):
            return None  # alpha (q_d - q): the difference is a signal, its product stays
        return row, float(constant)

    def signal(self, row):
        """The expression of the linear signal ``row @ inputs``: a bare input where ``row``
        picks one input with gain 1, else a multiple of one signal variable (a new one unless
        ``row`` is an earlier row times a power of two). Only a power of two scales every
        product exactly, so a shared signal is zero exactly where its own row's product is,
        and a sign of it switches where the unsplit expression's does."""
        nonzero = np.flatnonzero(row)
        if nonzero.size == 1 and row[nonzero[0]] == 1.0:
            return sym.Expression(self.inputs[nonzero[0]])
        pivot = row[nonzero[0]]
        key = (np.round(row / pivot, 9) + 0.0).tobytes()
        for k in self._keys.get(key, ()):
            scale = pivot / self.rows[k][nonzero[0]]
            if _power_of_two(scale) and np.array_equal(scale * self.rows[k], row):
                variable = self.variables[k]
                return sym.Expression(variable) if scale == 1.0 else scale * variable
        variable = sym.Variable(f"linear_{len(self.rows)}")
        self._keys.setdefault(key, []).append(len(self.rows))
        self.rows.append(row)
        self.variables.append(variable)
        return sym.Expression(variable)

    def affine(self, row, constant):
        e = self.signal(row)
        return e + constant if constant != 0.0 else e


def _rewrite(e, signals):
    if e.get_kind() in _LEAVES:
        return e
    found = signals.linear_part(e)
    if found is not None:
        return signals.affine(*found)
    function, args = e.Unapply()
    if e.get_kind() == sym.ExpressionKind.Add:
        # args: the constant, then the terms; the terms linear in the inputs become one signal.
        linear, rest = np.zeros(len(signals.inputs)), []
        for term in args[1:]:
            part = signals.linear_part(term)
            if part is None:
                rest.append(_rewrite(term, signals))
            else:
                linear += part[0]
        total = sym.Expression(args[0])
        if np.any(linear):
            total = total + signals.signal(linear)
        for term in rest:
            total = total + term
        return total
    return function(*(_rewrite_argument(a, signals) for a in args))


def _rewrite_argument(a, signals):
    if isinstance(a, sym.Expression):
        return _rewrite(a, signals)
    if isinstance(a, sym.Formula):
        if a.get_kind() in (sym.FormulaKind.True_, sym.FormulaKind.False_):
            return a
        function, args = a.Unapply()
        return function(*(_rewrite_argument(b, signals) for b in args))
    return a


def split_linear(expressions, inputs):
    """Split ``expressions`` into shared linear signals of ``inputs`` and a nonlinear rest.

    Parameters
    ----------
    expressions : sequence of Expression
        The law's expressions (its next state), in the inputs and its state variables.
    inputs : sequence of Variable
        The variables that come from the law's inputs (the others are its state).

    Returns
    -------
    rest : list of Expression
        ``expressions`` with each linear-in-``inputs`` subexpression replaced by a signal
        variable; equal to ``expressions`` up to the order of floating-point operations.
    variables : list of Variable
        The variables ``rest`` reads in place of ``inputs``: the signals, then the inputs it
        still reads directly.
    gain : ndarray
        ``(len(variables), len(inputs))``: ``variables = gain @ inputs``.
    """
    signals = _Signals(inputs)
    with np.errstate(all="ignore"):
        rest = [_rewrite(sym.Expression(e) if not isinstance(e, sym.Expression) else e,
                         signals) for e in expressions]
    used = set()
    for e in rest:
        used.update(v.get_id() for v in e.GetVariables())
    direct = [k for k, v in enumerate(signals.inputs) if v.get_id() in used]
    eye = np.eye(len(signals.inputs))
    rows = [r for r, v in zip(signals.rows, signals.variables) if v.get_id() in used]
    variables = ([v for v in signals.variables if v.get_id() in used]
                 + [signals.inputs[k] for k in direct])
    gain = np.array(rows + [eye[k] for k in direct]).reshape(len(variables), len(inputs))
    return rest, variables, gain
