"""Time-delay-estimation sliding mode with an exponential reaching law (NAO paper).

The law needs no model of the robot (the paper's point): the lumped dynamics ``H`` of eq. 5,
``Abar qdd + H = tau``, are estimated from the previous tick's torque and measured velocities
(eqs. 6-7), and a sliding mode with a variable linear term and an exponential reaching law
(eqs. 8-11) drives ``sigma = dq~/dt + beta q~`` to zero. :class:`TdeSlidingModeController`
states the resolved forms.
"""

import dataclasses

import numpy as np

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains, as_joint_vector
from smclab.systems.controllers.symbolic import SymbolicLaw, abs_, clip, exp, sgn
from smclab.systems.controllers.tde_inertia import model_abar, servo_hold_inertia

__all__ = ["TdeSlidingModeController", "TdeSmcGains", "model_abar", "servo_hold_inertia"]


@dataclasses.dataclass(frozen=True)
class TdeSmcGains(Gains):
    """Gains of the TDE sliding mode (scalars or per-joint arrays).

    Defaults are the NAO paper's (section 5): ``beta = 7, Abar = 0.001, K1 = 20,
    sigma0 = 1e-4, K2 = 3, d = 0.01, l = 1``. Two options the paper leaves open:

    - ``abar_model``: 0 (default) uses ``abar`` as given. A value ``c > 0`` replaces it by
      the per-joint ``Abar_i = c A_i`` (:func:`model_abar`), ``A_i`` the joint's inertia as
      the law sees it at the robot's initial pose (``Robot.joint_inertia``): the apparent
      inertia ``1 / (M^-1)_ii``, every other coordinate free (reflected rotor inertia
      included), and on a servo robot that inertia loaded by the servo over one hold
      (:func:`servo_hold_inertia`). It is the small end of what the joint sees (a stance
      ankle carrying the body sees far more), so ``Abar`` stays below the joint's own side of
      eq. 4's ``||I - A0^-1 Abar|| < 1``; ``M_ii`` itself (the others held) breaks eq. 4 on
      the coupled arm. Why ``c = 0.5``: on one joint ``A0 qdd = tau`` the estimation loop
      with eq. 7's pairing is ``a_k - a_{k-1} + r a_{k-2} = r u``, ``r = Abar / A0``, stable
      for ``r < 1`` (with the alternative pairing ``a_k = (1 - r) a_{k-1} + r u``, for
      ``r < 2``); ``c = 0.5`` sits half way to the tighter bound where ``A0`` is smallest.
      The paper's 0.001 is in its motor-side units; against ``A_i`` (0.025 to 0.079 kg m^2
      on the NAO behind its servos, 0.018 to 0.24 on the arm) it gives ``r`` of 0.013 to
      0.04 on the NAO, 0.004 to 0.055 on the arm, at best: a slow estimate.
    - ``current_acceleration``: 0 (default) pairs ``tau(t - delta)`` with the acceleration
      over ``[t - 2 delta, t - delta]`` as eq. 7 prints; 1 uses ``(v(t) - v(t - delta)) /
      delta``, the acceleration that ``tau(t - delta)`` itself produced under the zero-order
      hold.
    - ``applied_torque``: 0 (default) takes ``tau(t - delta)`` to be the law's own torque of
      the last tick, as the paper does; 1 reads it on the input port ``applied_torque``: the
      torque the joints were given over the last hold. Behind a servo it is the hold's mean
      actuation (:func:`~smclab.diagrams.transmission.add_applied_torque`), which differs
      from the law's own torque wherever the servo saturates or pulls the joint back over the
      hold; the estimate then pairs the velocity change with the torque that caused it.
      Only a servo robot's transmission feeds that port (``add_transformer``); on a robot
      driven in torque the law's own clamped torque is what the joints get.
    """

    beta: float | np.ndarray = 7.0  # NAO paper section 5
    abar: float | np.ndarray = 0.001  # NAO paper section 5 (motor-side units there)
    k1: float | np.ndarray = 20.0  # NAO paper section 5
    sigma0: float | np.ndarray = 1e-4  # NAO paper section 5
    k2: float | np.ndarray = 3.0  # NAO paper section 5
    d: float | np.ndarray = 0.01  # NAO paper section 5
    l: float | np.ndarray = 1.0  # noqa: E741  (the paper's name) NAO paper section 5
    abar_model: float = 0.0  # not in the paper; see the class docstring
    current_acceleration: float = 0.0  # not in the paper; see the class docstring
    applied_torque: float = 0.0  # not in the paper; see the class docstring

    BOUNDS = {"beta": (0.0, 50.0), "abar": (1e-4, 1.0), "k1": (0.0, 100.0),
              "sigma0": (1e-6, 1.0), "k2": (0.0, 50.0), "d": (1e-3, 0.999), "l": (0.1, 3.0),
              "abar_model": (0.0, 1.0), "current_acceleration": (0.0, 1.0),
              "applied_torque": (0.0, 1.0)}
    POSITIVE = ("beta", "abar", "sigma0", "d", "l")
    TUNABLE = ("beta", "abar", "k1", "k2")

    def check(self):
        if np.any(np.asarray(self.d) >= 1):
            raise ValueError(f"gain 'd' must lie in (0, 1), got {self.d!r}")
        for name in ("abar_model", "current_acceleration", "applied_torque"):
            if np.ndim(getattr(self, name)):
                raise ValueError(f"gain {name!r} must be a scalar, got {getattr(self, name)!r}")
        if self.current_acceleration not in (0.0, 1.0):
            raise ValueError("gain 'current_acceleration' must be 0 (eq. 7's pairing) or 1, "
                             f"got {self.current_acceleration!r}")
        if self.applied_torque not in (0.0, 1.0):
            raise ValueError("gain 'applied_torque' must be 0 (the law's own torque) or 1 (the "
                             f"applied torque), got {self.applied_torque!r}")


class TdeSlidingModeController(SymbolicLaw, JointController):
    """TDE-based sliding mode with the exponential reaching law (NAO paper eqs. 6-11).

    Per joint, with ``q~ = q - q_d`` and ``sigma = dq~/dt + beta q~`` (eq. 8)::

        K1(sigma) = K1 sigma0 / (sigma0 + |sigma|)
        D(sigma)  = 1 / (d + (1 - d) exp(-|sigma|^l))
        tau       = Abar [a_d - beta dq~/dt - K1(sigma) sigma - K2 D(sigma) sgn(sigma)] + H_hat
        H_hat     = tau(t - delta) - Abar qdd(t - delta)                          (eq. 6)

    with ``qdd(t - delta) = (v(t - delta) - v(t - 2 delta)) / delta``, zero for the first two
    ticks (eq. 7, whose ``t >= delta`` needs ``t >= 2 delta``), or, with
    ``current_acceleration = 1``, ``(v(t) - v(t - delta)) / delta``, zero on the first tick.
    ``delta`` is the period. The torque is clamped to the joints' effort limits before it is
    output and before it enters ``H_hat``: the estimate then holds what the joint can give,
    and does not wind up while the joint saturates. ``|K1(sigma) sigma| <= K1 sigma0``, 0.002
    rad/s^2 with the paper's gains, so the linear term is negligible there; it is implemented
    as printed.

    Internal discrete state (named entries, :attr:`internal_state_names`): ``tau_delayed``
    (the clamped torque of the last tick), ``v_delayed`` (``v(t - delta)``), ``v_delayed2``
    (``v(t - 2 delta)``), and two flags saying which of them hold data: ``armed`` (0 on the
    first tick, then 1) and ``ready`` (``armed`` one tick later). Flags multiply rather than
    compare, so the per-tick expressions stay short on both back-ends. The law is
    :meth:`next_state`, so it also runs in C++ (``TdeSlidingModeController.cpp(...)``).

    With the gain ``applied_torque = 1``, ``tau(t - delta)`` is the input port
    ``applied_torque`` (n) from the second tick on, ``initial_torque`` on the first, and the
    internal state has no ``tau_delayed``; the C++ form is then
    :class:`~smclab.systems.controllers.tde_applied.AppliedTorqueTde`. The clamp still bounds
    the output; the servo's own saturation reaches the estimate through the applied torque.

    Parameters
    ----------
    num_joints : int
        Number of joints.
    gains : TdeSmcGains, optional
        Default the paper's.
    period : float
        ``delta`` (s), default 10 ms (the NAO's DCM cycle); any period > 0.
    effort_limits : array_like, optional
        Per-joint torque limits (N m, > 0, ``inf`` for none); default none.
    joint_inertia : array_like, optional
        The joints' inertias ``A_i`` as the law sees them (kg m^2, ``Robot.joint_inertia``),
        needed when ``gains.abar_model > 0``.
    initial_torque : array_like, optional
        ``tau(-delta)``, the torque ``H_hat`` starts from (the paper's ``tau_M(0)``, which it
        leaves open); default zero. ``build_closed_loop`` passes the robot's
        ``Robot.holding_torque``: the torques that hold the initial pose at rest, so that
        ``H_hat(0)`` is the lumped dynamics ``H(0)`` of a robot starting at rest (eq. 5 with
        ``qdd = 0``) and the first ticks do not let the joints sag while the estimate builds
        up (at the paper's ``Abar`` it gains only ``Abar / A_i``, 1-4 %, per tick).
    """

    reads_desired_acceleration = True

    def __init__(self, num_joints, gains=None, period=0.01, effort_limits=None,
                 joint_inertia=None, initial_torque=None):
        if np.ndim(num_joints) or int(num_joints) != num_joints or num_joints < 1:
            raise ValueError(f"num_joints must be a positive integer, got {num_joints!r}")
        n = int(num_joints)
        initial = np.zeros(n) if initial_torque is None else as_joint_vector(
            initial_torque, n, "initial_torque")
        applied = gains is not None and getattr(gains, "applied_torque", 0.0) == 1.0
        layout = {} if applied else {"tau_delayed": initial}
        super().__init__(num_joints, period, internal_layout={
            **layout, "v_delayed": n, "v_delayed2": n, "armed": 1, "ready": 1})
        gains = self._set_gains(gains, TdeSmcGains)
        # Where v_delayed starts in the internal state: after tau_delayed, if the law keeps it.
        self._applied, self._initial, self._at = applied, initial, 0 if applied else n
        self._applied_port = (self.DeclareVectorInputPort("applied_torque", n) if applied
                              else None)
        self._beta = gains.per_joint("beta", n)
        if gains.abar_model > 0:
            if joint_inertia is None:
                raise ValueError("gain 'abar_model' > 0 needs joint_inertia (the joints' "
                                 "apparent inertias)")
            self._abar = as_joint_vector(model_abar(gains.abar_model, joint_inertia), n,
                                         "joint_inertia")
        else:
            self._abar = gains.per_joint("abar", n)
        self._k1_sigma0 = gains.per_joint("k1", n) * gains.per_joint("sigma0", n)
        self._sigma0 = gains.per_joint("sigma0", n)
        self._k2 = gains.per_joint("k2", n)
        self._d = gains.per_joint("d", n)
        self._l = gains.per_joint("l", n)
        self._unit_l = bool(np.all(self._l == 1.0))
        self._current = gains.current_acceleration == 1.0
        # eq. 11 with Abar folded into the gains: one product per term on the hot path.
        self._c_beta = self._abar * self._beta
        self._c_k1 = self._abar * self._k1_sigma0
        self._c_k2 = self._abar * self._k2
        self._one_minus_d = 1.0 - self._d
        self._abar_rate = self._abar / self._period
        limits = (np.full(n, np.inf) if effort_limits is None
                  else as_joint_vector(effort_limits, n, "effort_limits"))
        if np.any(np.isnan(limits)) or np.any(limits <= 0):
            raise ValueError(f"effort_limits must be > 0 (inf for none), got {effort_limits!r}")
        self._limits = limits
        self._clamps = bool(np.any(np.isfinite(limits)))

    @property
    def abar(self):
        """The per-joint ``Abar`` in use (the paper's, or the model-derived one)."""
        return self._abar.copy()

    @property
    def effort_limits(self):
        """The per-joint torque limits the law clamps to (N m)."""
        return self._limits.copy()

    def cpp_system(self, control_in_state=False, builder=None, name="controller"):
        """The same law as a C++
        :class:`~smclab.systems.controllers.symbolic_controller.SymbolicController`, its
        expressions whole (``shared_signals=False``): the NAO study's TDE rows are scored with
        their rounding, and a sign-switching law at the robot's 10 ms turns a rounding change
        into another walk. ``control_in_state``: see ``SymbolicController`` (with
        ``applied_torque``, :class:`~smclab.systems.controllers.tde_applied.AppliedTorqueTde`,
        which holds the control in a ``ZeroOrderHold`` either way). With ``builder``, the
        systems are added into it as ``name``: flat behind a ``LawPorts`` view, or the applied
        form as one subsystem (the transformer finds its ``applied_torque`` input on it)."""
        if self._applied:
            from smclab.systems.controllers.tde_applied import AppliedTorqueTde

            law = AppliedTorqueTde(self)
            return law if builder is None else builder.AddNamedSystem(name, law)
        from smclab.systems.controllers.symbolic_controller import make_symbolic_controller

        return make_symbolic_controller(self, shared_signals=False,
                                        control_in_state=control_in_state, builder=builder,
                                        name=name)

    @classmethod
    def cpp(cls, num_joints, gains=None, period=1e-3, **kwargs):
        """The law as a C++ system (same ports, gains and period): ``SymbolicLaw.cpp``'s
        ``SymbolicController``, or with ``applied_torque`` :meth:`cpp_system`'s form."""
        from smclab.systems.controllers.symbolic_controller import make_symbolic_controller

        law = cls(num_joints, gains, period, **kwargs)
        return law.cpp_system() if law._applied else make_symbolic_controller(law)

    def sliding_variable(self, x, x_desired):
        """``sigma = dq~/dt + beta q~`` (eq. 8), with ``q~ = q - q_d``."""
        error = x - x_desired
        return error[self._n:] + self._beta * error[:self._n]

    def gain_functions(self, sigma):
        """``(K1(sigma), D(sigma))`` of eq. 9, per joint, on floats or expressions."""
        size = abs_(sigma)
        k1 = self._k1_sigma0 / (self._sigma0 + size)
        power = size if self._unit_l else size ** self._l
        return k1, 1.0 / (self._d + (1.0 - self._d) * exp(-power))

    def estimate(self, v, internal, applied=None):
        """``H_hat = tau(t - delta) - Abar qdd(t - delta)`` (eqs. 6-7) from the current
        velocity ``v`` and the internal state, before this tick updates it; ``applied``: the
        ``applied_torque`` input, with that gain."""
        n, at = self._n, self._at
        armed, ready = internal[at + 2 * n], internal[at + 2 * n + 1]
        if self._current:  # (v(t) - v(t - delta)) / delta, from the second tick
            change = (v - internal[at:at + n]) * armed
        else:  # (v(t - delta) - v(t - 2 delta)) / delta, from the third tick
            change = (internal[at:at + n] - internal[at + n:at + 2 * n]) * ready
        if self._applied:  # the applied torque once a hold has passed, tau(-delta) before
            torque = applied * armed + self._initial * (1.0 - armed)
        else:
            torque = internal[:n]
        return torque - self._abar_rate * change

    def _update(self, context, x, x_desired, control_out, internal):
        # SymbolicLaw's update, with the applied torque read where the law takes it.
        if not self._applied:
            return super()._update(context, x, x_desired, control_out, internal)
        control_out[:], parts = self.next_state(
            x, x_desired, self._desired_acceleration_port.Eval(context), internal,
            self._applied_port.Eval(context))
        for where, part in zip(self._internal_slices.values(), parts):
            internal[where] = part

    def next_state(self, x, x_desired, a_desired, internal, applied=None):
        """One tick: the clamped torque of eq. 11 and the delayed entries shifted by one
        (``applied``: the ``applied_torque`` input, with that gain)."""
        n, at = self._n, self._at
        v = x[n:]
        error_rate = v - x_desired[n:]
        sigma = error_rate + self._beta * (x[:n] - x_desired[:n])
        size = abs_(sigma)
        power = size if self._unit_l else size ** self._l
        # Abar [a_d - beta dq~ - K1(sigma) sigma - K2 D(sigma) sgn(sigma)] + H_hat
        tau = (self._abar * a_desired - self._c_beta * error_rate
               - self._c_k1 * sigma / (self._sigma0 + size)
               - self._c_k2 * sgn(sigma) / (self._d + self._one_minus_d * exp(-power))
               + self.estimate(v, internal, applied))
        if self._clamps:
            tau = clip(tau, self._limits)
        # Shifted entries are copies: the Python back-end writes the entries in order, so
        # v_delayed's and armed's slots are overwritten before v_delayed2 and ready read them.
        shifted = (v, np.copy(internal[at:at + n]), self._ONE,
                   np.copy(internal[at + 2 * n:at + 2 * n + 1]))
        return tau, shifted if self._applied else (tau, *shifted)

    _ONE = np.ones(1)
