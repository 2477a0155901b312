"""Nominal-model-plus-PD baseline: ``u = tau_hat(x, a_d, stance) + Kp (q_d - q) + Kd (v_d - v)``.

The feed-forward ``tau_hat`` is a :class:`~smclab.systems.inverse_dynamics.NominalModel`
evaluated at the desired joint accelerations (stance-constrained for a walker); without a model
the law is a plain joint PD. :meth:`PdController.cpp_system` builds the same law from Drake's
C++ primitives and the model's C++ feed-forward
(:mod:`~smclab.systems.controllers.feed_forward`).
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, ZeroOrderHold

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.feed_forward import add_feed_forward, feed_forward_reasons
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.law_ports import FlatBuilder, LawPorts

__all__ = ["PdController", "PdGains"]


@dataclasses.dataclass(frozen=True)
class PdGains(Gains):
    """Joint PD gains (scalars or per-joint arrays).

    The scalar defaults suit the exo walker's hips and knees (about 90 kg walker, the nominal
    model carrying the dynamics); the exo's description (``smclab.diagrams.robots.exo.Exo``)
    softens the ankles.
    """

    kp: float | np.ndarray = 900.0   # N m / rad
    kd: float | np.ndarray = 60.0    # N m s / rad

    BOUNDS = {"kp": (0.0, 5000.0), "kd": (0.0, 500.0)}
    TUNABLE = ("kp", "kd")


class PdController(JointController):
    """PD on the joints plus a nominal-model feed-forward.

    Ports per :class:`~smclab.systems.controllers.base.JointController`; with a ``model`` also
    ``plant_state`` (the full plant state) and, for a walker model, ``stance`` (one entry per
    foot, > 0.5 = on the ground, from the gait plan).

    Parameters
    ----------
    num_joints : int
    gains : PdGains
    period : float
        Update period (s).
    model : NominalModel, optional
        Feed-forward ``tau_hat(plant_state, a_d, stance)``.
    """

    def __init__(self, num_joints, gains=None, period=1e-3, model=None):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, PdGains)
        self._kp = gains.per_joint("kp", self._n)
        self._kd = gains.per_joint("kd", self._n)
        self._declare_model_inputs(model)

    def _update(self, context, x, x_desired, control_out, internal):
        n = self._n
        error = x_desired - x  # (q_d - q, v_d - v): one subtraction for both
        u = self._kp * error[:n] + self._kd * error[n:]
        if self._model is not None:
            a_d = self._desired_acceleration_port.Eval(context)
            stance = self._stance.Eval(context) if self._stance is not None else None
            u += self._model(self._plant_state.Eval(context), a_d, stance)
        control_out[:] = u

    def cpp_reasons(self):
        """Why :meth:`cpp_system` cannot build this law (empty when it can)."""
        return feed_forward_reasons(self._model)

    def cpp_system(self, control_in_state=False, builder=None, name="controller"):
        """The same law as a Diagram of Drake's C++ systems, with the same ports.

        ``Kp (q_d - q) + Kd (v_d - v)`` is a ``MatrixGain`` on ``[state; desired_state]``; the
        fixed-base feed-forward ``M a_d + C v - tau_g`` is Drake's ``InverseDynamics`` on the
        model's plant, added by the same gain (a third input block, the identity); a
        ``ZeroOrderHold`` at the period samples the sum at the law's ticks and holds it, as
        the Python law's discrete state does.

        Parameters
        ----------
        control_in_state : bool
            Accepted for the closed loop's one call to every law's C++ form; the PD holds its
            control in that ``ZeroOrderHold`` either way (its gain has no state to share).
        builder : DiagramBuilder, optional
            Add the same systems flat into this builder instead, behind the same named ports
            (:class:`~smclab.systems.controllers.law_ports.LawPorts`; ``desired_acceleration``
            without a model reads nothing).
        name : str
            With ``builder``: the law's name there (its systems' prefix).

        Raises
        ------
        ValueError
            For a model without a C++ feed-forward (a non-planar walker's).
        """
        if self.cpp_reasons():
            raise ValueError(f"PdController has no C++ form: it {self.cpp_reasons()[0]}")
        if builder is not None:
            return _PdFlat(self, builder, name)
        return _PdDiagram(self)


def _add_pd(builder, law, sinks):
    """Add :meth:`PdController.cpp_system`'s systems to ``builder`` and export its ports there
    (``sinks``: an unread ``desired_acceleration`` feeds a sink, as a Diagram's input must)."""
    n, model = law.num_joints, law._model
    kp, kd = np.diag(law._kp), np.diag(law._kd)
    pd = np.hstack([-kp, -kd, kp, kd])
    hold = builder.AddNamedSystem("control_hold", ZeroOrderHold(law.period, n))
    if model is None:
        states = builder.AddNamedSystem("state_and_desired", Multiplexer([2 * n, 2 * n]))
        unused = (builder.AddNamedSystem("unused", MatrixGain(np.zeros((1, n))))
                  .get_input_port() if sinks else None)
        builder.ExportInput(unused, "desired_acceleration")
    else:
        # The feed-forward at a* = a_d enters the PD's gain as a third block (identity): the
        # same sum as adding it to the PD's output, one system fewer per step.
        states = builder.AddNamedSystem("state_desired_and_model",
                                        Multiplexer([2 * n, 2 * n, n]))
        pd = np.hstack([pd, np.eye(n)])
        tau_hat, inputs = add_feed_forward(builder, model)
        builder.Connect(tau_hat, states.get_input_port(2))
        for name, port in inputs.items():
            builder.ExportInput(port, name)
    gain = builder.AddNamedSystem("pd", MatrixGain(pd))
    builder.Connect(states.get_output_port(), gain.get_input_port())
    builder.Connect(gain.get_output_port(), hold.get_input_port())
    builder.ExportInput(states.get_input_port(0), "state")
    builder.ExportInput(states.get_input_port(1), "desired_state")
    builder.ExportOutput(hold.get_output_port(), "control")


class _PdDiagram(Diagram):
    """:meth:`PdController.cpp_system`'s diagram."""

    def __init__(self, law):
        super().__init__()
        self.gains, self._model = law.gains, law._model  # the model's plant must outlive it
        builder = DiagramBuilder()
        _add_pd(builder, law, sinks=True)
        builder.BuildInto(self)


class _PdFlat(LawPorts):
    """:meth:`PdController.cpp_system` with a ``builder``: its systems flat in the parent."""

    def __init__(self, law, builder, name):
        self.gains, self._model = law.gains, law._model  # the model's plant must outlive it
        flat = FlatBuilder(builder, f"{name}_")
        _add_pd(flat, law, sinks=False)
        self._take_ports(flat, name)
