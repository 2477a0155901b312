"""The figures' helpers: the pixel-column envelope of a long line and the fixed layout."""

import numpy as np

from smclab.analysis.plots import envelope, fixed_layout, subplots


def test_envelope_keeps_each_columns_extremes_in_time_order():
    t = np.linspace(0.0, 10.0, 10001)
    y = np.sin(t) + 0.01 * np.sign(np.sin(700.0 * t))  # chattering on a slow wave
    y[4321] = 5.0  # a one-sample spike
    x_kept, y_kept = envelope(t, y, 100)
    assert x_kept.size <= 2 * 100 + 101
    assert np.all(np.diff(x_kept) >= 0)
    assert y_kept.max() == 5.0 and y_kept.min() == y.min()
    for lo, hi in ((0, 101), (4242, 4343), (9898, 9999)):  # whole runs of 101 samples
        inside = (x_kept >= t[lo]) & (x_kept <= t[hi - 1])
        assert y_kept[inside].min() == y[lo:hi].min()
        assert y_kept[inside].max() == y[lo:hi].max()
    assert np.isin(x_kept, t).all()


def test_envelope_leaves_short_lines_and_keeps_gaps():
    t = np.arange(50.0)
    assert np.array_equal(envelope(t, t ** 2, 25)[1], t ** 2)
    t = np.linspace(0.0, 1.0, 1000)
    y = np.cos(t)
    y[200:400] = np.nan  # undefined (a ZMP in flight): the line breaks there
    x_kept, y_kept = envelope(t, y, 50)
    assert np.isnan(y_kept).any()
    assert np.nanmax(y_kept) == np.nanmax(y) and np.nanmin(y_kept) == np.nanmin(y)


def test_fixed_layout_places_the_grid_by_inches():
    fig, _ = subplots(3, 2, figsize=(8, 6))
    fixed_layout(fig, left=1.0, right=0.5, top=0.5, bottom=1.0, hgap=0.25, wgap=0.5)
    params = fig.subplotpars
    assert np.isclose(params.left * 8, 1.0) and np.isclose((1 - params.right) * 8, 0.5)
    assert np.isclose(params.bottom * 6, 1.0) and np.isclose((1 - params.top) * 6, 0.5)
    axes_height = (6 - 1.5 - 2 * 0.25) / 3
    assert np.isclose(params.hspace * axes_height, 0.25)
