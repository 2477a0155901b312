"""Kajita's foot-force-difference control as a discrete C++ system on the engine's cycle.

With both feet down, the plan's ZMP between the soles says which share of the load each foot
should carry; the soles' FSRs say which share it does. Kajita et al. (2010, "Biped walking
stabilization based on linear inverted pendulum tracking", section III-C) close that loop on
the legs' lengths with a damping law: the length difference ``delta`` integrates the load's
error and leaks back to zero,

``delta[k+1] = clip(delta[k] + T (w k_force_rate (l_wanted - l_measured) - force_decay
delta[k]), +-MAX_LENGTH_DIFFERENCE)``,

``T`` the engine's cycle, ``w = min(s_left, s_right)`` the plan's double-support weight
(:func:`~smclab.planning.nao.schedule.smoothed_stance`), ``l`` the left foot's share of the
load. The left leg lengthens by ``delta / 2`` and the right one shortens by as much (through
the leg IK's Jacobian of the torso's height, per leg), which moves load onto the left foot.
Integrating the error instead of acting on it at once keeps the loop's gain low at the
cycle's Nyquist frequency, where a proportional length command on a stiff contact and a servo
a cycle late oscillates; the leak returns the legs to the plan in single support.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.schedule import smoothed_stance
from smclab.planning.nao.torso_jacobian import torso_jacobian

__all__ = ["MAX_LENGTH_DIFFERENCE", "ForceDifference", "wanted_share"]

#: Largest leg-length difference the control commands (m).
MAX_LENGTH_DIFFERENCE = 0.01
#: Below this total FSR load (N) the feet carry nothing to distribute.
_MIN_LOAD = 1.0


def wanted_share(walk):
    """The left foot's wanted share of the load (K,): where the plan's ZMP lies on the line
    from the right sole to the left one (0 on the right sole, 1 on the left), clipped to
    ``[0, 1]``."""
    left, right = walk.left_sole[:, :2], walk.right_sole[:, :2]
    span = left - right
    along = np.einsum("ki,ki->k", walk.zmp_reference[:, :2] - right, span)
    return np.clip(along / np.einsum("ki,ki->k", span, span), 0.0, 1.0)


class ForceDifference(Diagram):
    """The foot-force-difference control (module doc). Input ``fsr`` (the eight FSRs, N, left
    foot first); output ``correction`` (2n: the joint-position corrections, then zero
    velocities). Its state is ``delta`` (m), zero at the start.

    Parameters
    ----------
    walk : WalkPlan
    rate : float
        ``k_force_rate``, m/s of length difference per unit of the load share's error (> 0).
    decay : float
        ``force_decay``, 1/s (>= 0; 0: a pure integrator).
    period : float
        The engine's cycle (s, > 0).
    lag : float
        The age of the FSRs' reading (s, >= 0): the wanted share is the plan's of that instant.
    """

    def __init__(self, walk, rate, decay, period, lag=0.0):
        super().__init__()
        for name, value, low in (("rate", rate, 0.0), ("period", period, 0.0)):
            if not (np.isfinite(value) and value > low):
                raise ValueError(f"ForceDifference {name} must be finite and > 0, got {value!r}")
        for name, value in (("decay", decay), ("lag", lag)):
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"ForceDifference {name} must be finite and >= 0, got "
                                 f"{value!r}")
        names = walk.joint_names
        n = len(names)
        legs = np.array([1.0 if name.startswith("L") else -1.0 for name in names])
        height = torso_jacobian(walk, axes=(2,))[:, :, 0] * legs  # left longer, right shorter
        stance = smoothed_stance(walk.times, walk.swing)
        both = np.minimum(stance[:, 0], stance[:, 1])
        # The wanted share at the FSRs' sampling instant; the weight and Jacobian at t.
        wanted = np.interp(walk.times - lag, walk.times, wanted_share(walk))
        plan = np.column_stack([wanted, both, height])

        fsr = sym.MakeVectorVariable(8, "fsr")
        u = sym.MakeVectorVariable(2 + n, "plan")
        delta = sym.Variable("delta")
        left = sum(fsr[:4], sym.Expression(0.0))
        total = left + sum(fsr[4:], sym.Expression(0.0))
        error = sym.if_then_else(total > _MIN_LOAD, u[0] - left / sym.max(total, _MIN_LOAD),
                                 sym.Expression(0.0))
        step = delta + period * (u[1] * rate * error - decay * delta)
        update = sym.min(MAX_LENGTH_DIFFERENCE, sym.max(-MAX_LENGTH_DIFFERENCE, step))
        out = [0.5 * delta * u[2 + j] for j in range(n)] + [sym.Expression(0.0)] * n
        builder = DiagramBuilder()
        source = builder.AddNamedSystem("force_plan", TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(walk.times, plan.T)))
        law = builder.AddNamedSystem("force_difference", SymbolicVectorSystem(
            state=[delta], input=np.concatenate([fsr, u]), dynamics=[update], output=out,
            time_period=period))
        mux = builder.AddNamedSystem("fsr_and_plan", Multiplexer([8, 2 + n]))
        builder.Connect(source.get_output_port(), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(), law.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "fsr")
        builder.ExportOutput(law.get_output_port(), "correction")
        builder.BuildInto(self)
