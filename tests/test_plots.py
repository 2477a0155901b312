"""The figures' fixed layout (the thinning of long lines: ``test_plot_decimation.py``)."""

import numpy as np

from smclab.analysis.plots import fixed_layout, subplots


def test_fixed_layout_places_the_grid_by_inches():
    fig, _ = subplots(3, 2, figsize=(8, 6))
    fixed_layout(fig, left=1.0, right=0.5, top=0.5, bottom=1.0, hgap=0.25, wgap=0.5)
    params = fig.subplotpars
    assert np.isclose(params.left * 8, 1.0) and np.isclose((1 - params.right) * 8, 0.5)
    assert np.isclose(params.bottom * 6, 1.0) and np.isclose((1 - params.top) * 6, 0.5)
    axes_height = (6 - 1.5 - 2 * 0.25) / 3
    assert np.isclose(params.hspace * axes_height, 0.25)
