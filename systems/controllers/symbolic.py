"""One law, two back-ends: math helpers on floats or expressions, and the C++ builder.

A law written once as :meth:`SymbolicLaw.next_state`, in the paper's notation, on values that
may be floats (numpy arrays) or ``pydrake.symbolic`` expressions, runs two ways with the same
ports, state layout and gains:

- **python**: the law's own :class:`~smclab.systems.controllers.base.JointController`, one
  Python callback per tick (:meth:`SymbolicLaw._update` calls ``next_state`` on numpy arrays),
  for reading, stepping and debugging;
- **cpp**: :func:`make_symbolic_controller`, the same ``next_state`` evaluated once on symbolic
  variables and handed to Drake's C++ ``SymbolicVectorSystem`` (discrete state, ``time_period``
  = the law's period), no Python on the per-tick path; the signals linear in the inputs
  (errors, sliding variables) are computed once per tick by a ``MatrixGain`` before it.

The helpers :func:`sgn`, :func:`sat`, :func:`clip`, :func:`sqrt_abs`, :func:`exp` and
:func:`abs_` (:mod:`~smclab.systems.controllers.symbolic_math`) take either kind of value, so
the law (:mod:`~smclab.systems.controllers.symbolic_law`) never asks which back-end it runs
on. The C++ system (:mod:`~smclab.systems.controllers.symbolic_controller`) holds the control
and the law's internal entries (:mod:`~smclab.systems.controllers.symbolic_layout`); a law's
``_initialize`` (RISE's latch of ``e2(0)``) is evaluated symbolically on its inputs at t = 0,
held by a C++ ``ZeroOrderHold`` that samples once (:mod:`~smclab.systems.controllers.
symbolic_latch`), so no Python ``LeafSystem`` sits in the C++ back-end at all (pydrake costs
any Python system a few microseconds per simulator step, even one with no per-step callback).
"""

from smclab.systems.controllers.symbolic_controller import (
    FlatSymbolicController,
    SymbolicController,
    make_symbolic_controller,
)
from smclab.systems.controllers.symbolic_law import SymbolicLaw
from smclab.systems.controllers.symbolic_math import (
    abs_,
    clip,
    exp,
    is_symbolic,
    sat,
    sgn,
    sqrt_abs,
)

__all__ = ["FlatSymbolicController", "SymbolicController", "SymbolicLaw", "abs_", "clip", "exp",
           "is_symbolic", "make_symbolic_controller", "sat", "sgn", "sqrt_abs"]
