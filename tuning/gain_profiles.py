"""A searched gain on its law's per-joint default profile.

A tuner searches a gain that the robot's defaults set per joint (SMC's ``k``, ASTSMC's ``mu``)
as one number, the profile's mean, so the per-joint ratios the defaults state are kept.
"""

import numpy as np

from smclab.tuning.neighbourhood import round_figures

__all__ = ["scaled_gain"]


def scaled_gain(default, value, figures=None):
    """A searched gain ``value`` for a field whose default is ``default``: the default's
    per-joint profile scaled to mean ``value`` (exactly ``default`` when ``value`` is its
    mean), or ``value`` itself for a scalar default or an all-zero profile; with ``figures``,
    each value rounded to that many significant figures, as a robot's data file ships it."""
    profile = np.asarray(default, dtype=float)
    mean = float(np.mean(profile))
    if profile.ndim == 0 or mean == 0.0:
        return round_figures(float(value), figures)
    return round_figures(profile * (float(value) / mean), figures)
