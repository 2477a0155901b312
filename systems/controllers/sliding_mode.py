"""Boundary-layer sliding-mode control on the nominal model (exo paper eq. 2).

Shared by :mod:`.sliding_mode` and :mod:`.super_twisting`: the sliding variable
``S = de/dt + lambda e`` with ``e = q - q_d`` (exo paper eq. 2) and the nominal-model term
``tau_hat = M (a_d - lambda de/dt) + C + G``, evaluated by a
:class:`~smclab.systems.inverse_dynamics.NominalModel` (stance-constrained on a walker).
"""

import dataclasses

import numpy as np
from pydrake.systems.primitives import MatrixGain

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.feed_forward import add_feed_forward, feed_forward_reasons
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.symbolic import (
    FlatSymbolicController,
    SymbolicController,
    SymbolicLaw,
    make_symbolic_controller,
    sat,
    sgn,
)

__all__ = ["ModelBasedDiagram", "ModelBasedFlat", "ModelBasedLaw", "SlidingModeController",
           "SlidingModeGains", "check_model_damping"]


@dataclasses.dataclass(frozen=True)
class SlidingModeGains(Gains):
    """Gains of ``u = tau_hat - K sat(S / phi)``, ``S = de/dt + lam e``, ``e = q - q_d``.

    The paper prints no gain values. With the nominal model exact, ``tau_hat``
    makes ``dS/dt = M^-1 (w + tau_d)``: inside the layer the law is a first-order loop on
    ``S`` at rate ``K / (phi M_ii)``, i.e. a PD with ``kd = K / phi`` and ``kp = lam K / phi``.
    The defaults match the exo's PD baseline on the hips and knees (``kd = 60``,
    ``kp = 900``: ``lam = 15``, ``K / phi = 60`` with ``K = 30 N m, phi = 0.5 rad/s``);
    a swinging foot's 0.034 kg m^2 at a 1 ms hold needs ``K / phi < 2 M / T = 68``.
    ``phi = 0`` is the pure ``sgn`` law.

    ``model_damping`` (``nu`` in ``[0, 1]``) is the share of ``lam de/dt`` that goes through
    the model: ``tau_hat = M (a_d - nu lam de/dt) + C + G``. ``nu = 1`` (the default) is eq. 2
    as printed. On a walker the stance-constrained ``M`` is the inertia of the whole body
    about the stance joints, far more than a foot rocking on its heel or toe presents, so the
    printed term is a derivative gain the plant cannot take, and the exo walker falls with it
    even at ``lam = 5`` and ``K = 0``. The exo's description therefore uses ``nu = 0``
    (``tau_hat`` at ``a_d``, the PD baseline's feed-forward): ``lam de/dt`` is then a bounded
    term the switching part handles.
    """

    lam: float | np.ndarray = 15.0   # 1/s: slope of the sliding surface
    k: float | np.ndarray = 30.0     # N m: switching gain K
    phi: float | np.ndarray = 0.5    # rad/s: boundary-layer width (0: sgn)
    model_damping: float | np.ndarray = 1.0  # nu: 1 = eq. 2 as printed

    BOUNDS = {"lam": (1.0, 40.0), "k": (0.0, 300.0), "phi": (0.0, 5.0),
              "model_damping": (0.0, 1.0)}
    POSITIVE = ("lam",)
    TUNABLE = ("lam", "k", "phi")

    def check(self):
        check_model_damping(self)


def check_model_damping(gains):
    """``model_damping`` must lie in ``[0, 1]`` (``ValueError`` naming it)."""
    if np.any(np.asarray(gains.model_damping) > 1.0):
        raise ValueError(f"gain 'model_damping' must be in [0, 1], got "
                         f"{gains.model_damping!r}")


class ModelBasedLaw(SymbolicLaw, JointController):
    """A law ``u = tau_hat + w(S, internal)`` with the robust part ``w`` as ``next_state``.

    ``next_state`` (floats or expressions) gives ``w`` and the next internal state; the
    Python back-end adds ``tau_hat(plant_state, a_d - lam de/dt, stance)`` when the law has a
    ``model``. Without one (``tau_hat = 0``: the NAO, which has no nominal model, or a test)
    the law reads only the common ports and runs as Drake's C++ ``SymbolicVectorSystem``;
    with one, :meth:`cpp_system` adds the model's C++ feed-forward to it. Subclasses set
    ``self._lam`` (per joint) and call
    :meth:`_attach_model` with the gains' ``model_damping``.
    """

    def _attach_model(self, model, gains):
        self._model_lam = gains.per_joint("model_damping", self._n) * self._lam
        self._declare_model_inputs(model)

    @property
    def model(self):
        """The nominal model (``None``: ``tau_hat = 0``)."""
        return self._model

    def robust_law(self):
        """The law's model-free twin (same gains and period): its robust part ``w`` alone."""
        return type(self)(self._n, self.gains, self.period)

    def sliding_variable(self, x, x_desired):
        """``S = de/dt + lam e`` with ``e = q - q_d`` (floats or expressions)."""
        n = self._n
        error = x - x_desired  # (e, de/dt)
        return error[n:] + self._lam * error[:n]

    def model_term(self, context, x, x_desired):
        """``tau_hat = M (a_d - nu lam de/dt) + C + G`` from the model (zeros without one)."""
        if self._model is None:
            return np.zeros(self._n)
        n = self._n
        a_star = (self._desired_acceleration_port.Eval(context)
                  - self._model_lam * (x[n:] - x_desired[n:]))
        stance = self._stance.Eval(context) if self._stance is not None else None
        return self._model(self._plant_state.Eval(context), a_star, stance)

    def _update(self, context, x, x_desired, control_out, internal):
        super()._update(context, x, x_desired, control_out, internal)  # w, internal_next
        if self._model is not None:
            control_out += self.model_term(context, x, x_desired)

    def cpp_reasons(self):
        """Why :meth:`cpp_system` cannot build this law (empty when it can)."""
        return feed_forward_reasons(self._model)

    def cpp_system(self, control_in_state=False, builder=None, name="controller"):
        """The same law, all C++: ``w`` by the ``SymbolicVectorSystem`` of ``next_state``,
        plus the model's C++ feed-forward at ``a* = a_d - nu lam (v - v_d)``, held at the
        law's ticks (:class:`ModelBasedDiagram`: a ``ZeroOrderHold`` after the sum); without a
        model, the symbolic law alone (``control_in_state``: see ``SymbolicController``).
        With ``builder``, the same systems added flat into it as ``name``
        (:class:`ModelBasedFlat`, or a ``FlatSymbolicController`` without a model).

        Its expressions stay whole (``shared_signals=False``): the exo's shipped tuned sets
        (``experiments/exo_tuned_*.json``) are scored with their rounding, which splitting
        off the linear signals moves."""
        if self._model is None:
            return make_symbolic_controller(self, shared_signals=False,
                                            control_in_state=control_in_state,
                                            builder=builder, name=name)
        if self.cpp_reasons():
            raise ValueError(f"{type(self).__name__} has no C++ form: it "
                             f"{self.cpp_reasons()[0]}")
        if builder is not None:
            return ModelBasedFlat(self, builder=builder, name=name)
        return ModelBasedDiagram(self)


class _ModelBased:
    """Mixin: ``u = tau_hat + w`` on a symbolic controller's form (a Diagram, or flat).

    The robust part ``w`` is the law's model-free twin's ``SymbolicVectorSystem`` (its internal
    state is this system's: :meth:`internal_state`); the model's C++ feed-forward at
    ``a* = a_d - nu lam (v - v_d)`` (a ``MatrixGain`` on the twin's own multiplexed inputs)
    is added to it, and one ``ZeroOrderHold`` samples ``tau_hat + w`` at the law's ticks, so
    the sum is the Python law's control to round-off
    (:class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`'s
    ``feed_forward``).
    """

    def __init__(self, law, **where):
        n, model = law.num_joints, law.model
        damping = np.diag(law._model_lam)
        zero = np.zeros((n, n))

        def model_term(builder, inputs):
            a_star = builder.AddNamedSystem("a_star", MatrixGain(  # a_d - nu lam (v - v_d)
                np.hstack([zero, -damping, zero, damping, np.eye(n)])))
            builder.Connect(inputs, a_star.get_input_port())
            tau_hat, ports = add_feed_forward(builder, model)
            builder.Connect(a_star.get_output_port(), ports.pop("desired_acceleration"))
            return tau_hat, ports

        super().__init__(law.robust_law(), shared_signals=False, feed_forward=model_term,
                         **where)
        self.gains, self._model = law.gains, model  # the model's plant must outlive the diagram

    @property
    def model(self):
        """The nominal model of the feed-forward."""
        return self._model


class ModelBasedDiagram(_ModelBased, SymbolicController):
    """:meth:`ModelBasedLaw.cpp_system`: ``u = tau_hat + w`` as one Diagram, with the ports of
    the Python law (see :class:`_ModelBased`)."""


class ModelBasedFlat(_ModelBased, FlatSymbolicController):
    """:meth:`ModelBasedLaw.cpp_system` with a ``builder``: :class:`ModelBasedDiagram`'s
    systems added flat into it, behind the same named ports."""


class SlidingModeController(ModelBasedLaw):
    """Boundary-layer SMC, eq. 2 of the exo paper: ``u = tau_hat - K sat(S / phi)``.

    ``S = de/dt + lam e`` with ``e = q - q_d`` and ``tau_hat = M (a_d - lam de/dt) + C + G``;
    ``phi = 0`` gives ``-K sgn(S)``. The paper's ``+tau_d`` is a *measured* human-robot
    interaction torque (its reference [3]); in the disturbance study the disturbance is unknown
    to the controller, so the term is left out. Memoryless apart from the zero-order hold of
    ``control``.

    Ports per :class:`~smclab.systems.controllers.base.JointController`; with a ``model``
    also ``plant_state`` and, for a walker, ``stance``.

    Parameters
    ----------
    num_joints : int
    gains : SlidingModeGains
    period : float
        Update period (s).
    model : NominalModel, optional
        The controller's nominal model (may differ from the plant); ``None``: ``tau_hat = 0``.
    """

    def __init__(self, num_joints, gains=None, period=1e-3, model=None):
        super().__init__(num_joints, period)
        gains = self._set_gains(gains, SlidingModeGains)
        self._lam = gains.per_joint("lam", self._n)
        self._k = gains.per_joint("k", self._n)
        phi = gains.per_joint("phi", self._n)
        self._pure = phi == 0.0
        # 1/phi where there is a layer; sgn where phi = 0 (so S / 0 is never formed).
        self._inverse_phi = np.where(self._pure, 0.0, 1.0 / np.where(self._pure, 1.0, phi))
        self._attach_model(model, gains)

    def next_state(self, x, x_desired, a_desired, internal):
        """One tick's robust part ``w = -K sat(S / phi)`` (``-K sgn S`` where ``phi = 0``)."""
        s = self.sliding_variable(x, x_desired)
        switch = sat(s * self._inverse_phi)
        if np.any(self._pure):
            switch = np.where(self._pure, sgn(s), switch)
        return -self._k * switch, ()
