"""The C++ form of the TDE law that reads the applied torque (its gain ``applied_torque = 1``).

:class:`AppliedTorqueTde` evaluates :meth:`TdeSlidingModeController.next_state
<smclab.systems.controllers.tde_sliding_mode.TdeSlidingModeController.next_state>` once on
symbolic variables, the applied torque among its inputs, and runs it in Drake's C++
``SymbolicVectorSystem``: the generic
:class:`~smclab.systems.controllers.symbolic_controller.SymbolicController` takes only the
three common inputs.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem, ZeroOrderHold

from smclab.systems.controllers.base import LawLayout
from smclab.systems.controllers.symbolic_math import as_expression

__all__ = ["AppliedTorqueTde"]


class AppliedTorqueTde(LawLayout, Diagram):
    """A TDE law with ``applied_torque = 1`` as C++ primitives, the same ports as the Python law.

    Inputs ``state`` (2n), ``desired_state`` (2n), ``desired_acceleration`` (n) and
    ``applied_torque`` (n), multiplexed into one ``SymbolicVectorSystem`` whose discrete state
    (updated every period from t = 0, zero at the start as the Python law's) is the law's
    internal entries and whose output is the law's torque at the current inputs; a
    ``ZeroOrderHold`` at the period samples it at the same ticks and holds it as ``control``.
    The expressions are whole (no shared linear signals), as the law's own C++ form.

    Parameters
    ----------
    law : TdeSlidingModeController
        A constructed law with ``applied_torque = 1`` (its gains, period and layout are used;
        it is not added).
    """

    def __init__(self, law):
        super().__init__()
        if not law.HasInputPort("applied_torque"):
            raise ValueError("AppliedTorqueTde needs a TDE law with the gain applied_torque = 1")
        n = law.num_joints
        self._n, self._period = n, law.period
        self._internal_slices = law.internal_slices
        x = sym.MakeVectorVariable(2 * n, "x")
        x_desired = sym.MakeVectorVariable(2 * n, "x_d")
        a_desired = sym.MakeVectorVariable(n, "a_d")
        applied = sym.MakeVectorVariable(n, "tau_a")
        internal = np.concatenate([sym.MakeVectorVariable(where.stop - where.start, name)
                                   for name, where in self._internal_slices.items()])
        with np.errstate(all="ignore"):  # object arithmetic may leave a meaningless flag
            torque, parts = law.next_state(x, x_desired, a_desired, internal, applied)
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("inputs", Multiplexer([2 * n, 2 * n, n, n]))
        self._svs = builder.AddNamedSystem("law", SymbolicVectorSystem(
            state=internal, input=np.concatenate([x, x_desired, a_desired, applied]),
            dynamics=[as_expression(e) for e in np.concatenate([np.ravel(p) for p in parts])],
            output=[as_expression(e) for e in np.ravel(torque)], time_period=self._period))
        hold = builder.AddNamedSystem("control_hold", ZeroOrderHold(self._period, n))
        builder.Connect(mux.get_output_port(0), self._svs.get_input_port(0))
        builder.Connect(self._svs.get_output_port(0), hold.get_input_port())
        for i, name in enumerate(("state", "desired_state", "desired_acceleration",
                                  "applied_torque")):
            builder.ExportInput(mux.get_input_port(i), name)
        builder.ExportOutput(hold.get_output_port(), "control")
        builder.BuildInto(self)

    def internal_state(self, context, name=None):
        """The law's internal state (a copy), from this system's context: all of it or the
        entry ``name``, named as the Python law's."""
        if name is not None and name not in self._internal_slices:
            raise ValueError(f"no internal state {name!r}; valid: "
                             f"{', '.join(self._internal_slices)}")
        state = (self.GetSubsystemContext(self._svs, context).get_discrete_state_vector()
                 .CopyToVector())
        return state if name is None else state[self._internal_slices[name]]
