"""A long line is thinned to its pixel columns' first, lowest, highest and last samples."""

import numpy as np

from smclab.analysis.plot_thin import pixel_envelope, thin_lines
from smclab.analysis.plots import save_figure, subplots


def _brute_force(columns, y):
    """Per pixel column, per stretch of finite samples: (first, min, max, last) values, and
    for each stretch of non-finite samples one marker, from a plain loop over the samples."""
    out, k = [], 0
    while k < y.size:
        end = k
        while (end + 1 < y.size and columns[end + 1] == columns[k]
               and np.isfinite(y[end + 1]) == np.isfinite(y[k])):
            end += 1
        stretch = y[k:end + 1]
        if np.isfinite(y[k]):
            out.append((columns[k], stretch[0], stretch.min(), stretch.max(), stretch[-1]))
        else:
            out.append((columns[k], "gap"))
        k = end + 1
    return out


def _chattering_line(samples=20001):
    t = np.linspace(0.0, 10.0, samples)
    y = np.sin(t) + 0.02 * np.sign(np.sin(900.0 * t)) + 0.003 * np.cos(37.0 * t)
    y[4321] = 5.0  # a one-sample spike
    y[9000] = -4.0
    y[12000:12500] = np.nan  # undefined (a ZMP in flight): the line breaks there
    y[15000] = np.inf
    return t, y


def test_pixel_envelope_keeps_each_columns_first_extremes_and_last_and_the_gaps():
    t, y = _chattering_line()
    columns = np.floor(t * 73.3).astype(int)  # about 27 samples per column
    kept = pixel_envelope(columns, y)
    assert np.all(np.diff(kept) > 0) and kept[0] == 0 and kept[-1] == y.size - 1
    assert kept.size <= 4 * (columns[-1] + 1) + 10
    assert _brute_force(columns[kept], y[kept]) == _brute_force(columns, y)


def test_thinning_on_a_figure_keeps_what_each_pixel_column_shows():
    t, y = _chattering_line()
    fig, ax = subplots(figsize=(6, 3))
    (line,) = ax.plot(t, y, "C0-", lw=1.0)
    (dots,) = ax.plot(t, 0.5 * y, "C1.", ms=1)  # markers: every sample is drawn, none thinned
    limits = ax.dataLim.frozen()
    thin_lines(fig)
    x_kept, y_kept = line.get_data()
    assert x_kept.size < y.size / 3  # thinned
    assert dots.get_xdata().size == t.size
    pixels = ax.get_xaxis_transform().transform(np.column_stack([t, 0 * t]))[:, 0]
    columns = np.floor(pixels).astype(int)
    kept_columns = columns[np.searchsorted(t, x_kept)]
    assert np.isin(x_kept, t).all()
    assert _brute_force(kept_columns, y_kept) == _brute_force(columns, y)
    assert np.array_equal(ax.dataLim.get_points(), limits.get_points())


def test_short_lines_and_saved_figures(tmp_path):
    fig, ax = subplots(figsize=(6, 3))
    t = np.arange(50.0)
    (short,) = ax.plot(t, t ** 2)
    t_long, y_long = _chattering_line()
    (long,) = ax.plot(t_long, y_long)
    masked = np.ma.masked_where((t_long > 2.0) & (t_long < 3.0), np.cos(t_long))
    (gapped,) = ax.plot(t_long, masked)
    steps = ax.step(t_long, np.cos(t_long))[0]  # steps are drawn as they are
    path = save_figure(fig, tmp_path / "f.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert np.array_equal(short.get_ydata(), t ** 2)
    assert long.get_xdata().size < t_long.size
    kept_t, kept_y = gapped.get_xydata().T
    assert kept_t.size < t_long.size and np.isnan(kept_y[(kept_t > 2.0) & (kept_t < 3.0)]).all()
    assert np.isfinite(kept_y[kept_t < 2.0]).all()
    assert steps.get_xdata().size == t_long.size
    drawn = long.get_ydata()[np.isfinite(long.get_ydata())]
    assert drawn.max() == 5.0 and drawn.min() == -4.0
