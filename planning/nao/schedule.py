"""The walking engine's view of the plan's stance schedule, as smooth weights.

The plan's ``swing`` schedule (0 double support, 1 left foot swinging, 2 right foot swinging)
switches a leg's stance on and off at once; the engine's feedback weights each leg instead
(:func:`stance_weights`, ramped over :data:`RAMP`) and shares the torso between the feet
(:func:`support_share`), so that no correction jumps at a lift-off or touch-down.
"""

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

__all__ = ["RAMP", "smoothed_stance", "stance_weights", "support_share"]

#: Time over which a leg's stance weight ramps at lift-off and touch-down (s). It spans the
#: spread of the contact timing about the plan's switches (on the carpet a foot leaves the
#: ground a few tens of ms after its planned lift-off and touches down before its planned
#: touch-down), so a leg keeps part of its stance feedback while it still carries load.
RAMP = 0.08


def smoothed_stance(times, swing, ramp=RAMP):
    """Per-leg stance weights (K, 2) at ``times``: 0/1 steps turned into ``ramp``-long ramps."""
    times = np.asarray(times, float)
    stance = np.column_stack([swing != 1, swing != 2]).astype(float)
    dt = float(times[1] - times[0]) if times.size > 1 else ramp
    width = max(1, int(round(ramp / dt)))
    kernel = np.ones(width) / width
    padded = np.vstack([np.repeat(stance[:1], width, 0), stance, np.repeat(stance[-1:], width, 0)])
    smooth = np.column_stack([np.convolve(padded[:, j], kernel, "same") for j in range(2)])
    return np.clip(smooth[width:-width], 0.0, 1.0)


def stance_weights(times, swing, ramp=RAMP):
    """Per-leg stance weights ``(2 x 1)`` (left, right) in [0, 1] as a first-order hold.

    ``swing`` is the plan's 0/1/2 schedule; each 0/1 step of a leg's stance becomes a linear
    ramp of ``ramp`` seconds, centred on the switch.
    """
    return PiecewisePolynomial.FirstOrderHold(np.asarray(times, float),
                                              smoothed_stance(times, swing, ramp).T)


def support_share(times, swing):
    """The left foot's share ``l`` (K,) of the support: 1 in left single support, 0 in right,
    linear in time across each double support (from 1/2 at the start and to 1/2 at the end)."""
    times = np.asarray(times, float)
    single = swing > 0
    known_t = np.concatenate([[times[0]], times[single], [times[-1]]])
    known = np.concatenate([[0.5], (swing[single] == 2).astype(float), [0.5]])
    return np.interp(times, known_t, known)
