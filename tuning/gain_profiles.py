"""A searched gain on its law's per-joint default profile.

A tuner searches a gain that the robot's defaults set per joint (SMC's ``k``, ASTSMC's ``mu``)
as one number, the profile's mean, so the per-joint ratios the defaults state are kept.
"""

import numpy as np

__all__ = ["scaled_gain"]


def scaled_gain(default, value):
    """A searched gain ``value`` for a field whose default is ``default``: the default's
    per-joint profile scaled to mean ``value`` (exactly ``default`` when ``value`` is its
    mean), or ``value`` itself for a scalar default or an all-zero profile."""
    profile = np.asarray(default, dtype=float)
    mean = float(np.mean(profile))
    if profile.ndim == 0 or mean == 0.0:
        return float(value)
    return profile * (float(value) / mean)
