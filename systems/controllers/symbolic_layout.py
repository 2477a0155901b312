"""Which of a symbolic law's internal entries its C++ form keeps as discrete state.

An entry that starts at a value other than zero is *flagged* (it takes its initial value on
the first tick through an ``initialized`` flag); one whose next value is the control itself is
*aliased* to the held control (TDE's delayed torque); one that ``_initialize`` sets and the
law then keeps as it is is *constant*: the expressions read it from the latched inputs
(RISE's ``e2(0)``). Each test compares expressions, so it holds for every input.
"""

import numpy as np
import pydrake.symbolic as sym

from smclab.systems.controllers.symbolic_math import as_expression

__all__ = ["aliased_entries", "flagged_entries", "latched_constants"]


def flagged_entries(slices, initial):
    """The names of ``slices`` (name -> slice of the internal state) whose ``initial`` values
    (expressions) are not all zero."""
    return {name for name, where in slices.items()
            if not all(as_expression(e).EqualTo(sym.Expression(0.0)) for e in initial[where])}


def aliased_entries(law, slices, x, x_desired, a_desired, default):
    """The entries whose next value is the control itself (TDE's delayed torque): they read
    the held control instead of keeping a copy of it, so the control's expressions are
    evaluated once per tick (writing such an entry with ``set_internal_state`` also sets the
    held control). One that does not start at zero (a flagged entry: TDE's ``tau(-delta)``)
    takes its initial value until the first tick, through the ``initialized`` flag."""
    internal = (sym.MakeVectorVariable(default.size, "z") if default.size
                else np.zeros(0, dtype=object))
    with np.errstate(all="ignore"):
        u, parts = law.next_state(x, x_desired, a_desired, internal)
    u = np.ravel(u)
    aliased = set()
    for name, part in zip(slices, parts):
        part = np.ravel(part)
        if (part.size == u.size
                and all(as_expression(a).EqualTo(as_expression(b)) for a, b in zip(part, u))):
            aliased.add(name)
    return aliased


def latched_constants(law, slices, flagged, x, x_desired, a_desired, default):
    """The entries ``_initialize`` sets that the law then keeps as they are (RISE's
    ``e2(0)``): the expressions read their latched value from the latch's inputs, so they
    need no state, no ``initialized`` flag and no update."""
    internal = sym.MakeVectorVariable(default.size, "z")
    with np.errstate(all="ignore"):
        _, parts = law.next_state(x, x_desired, a_desired, internal)
    constant = set()
    for (name, where), part in zip(slices.items(), parts):
        part = np.ravel(part)
        if name in flagged and all(
                as_expression(a).EqualTo(sym.Expression(z))
                for a, z in zip(part, internal[where])):
            constant.add(name)
    return constant
