"""The thinning of a figure's long lines to what their pixel columns show (M4 aggregation).

:func:`~smclab.analysis.plots.save_figure` thins every figure before it draws it.
"""

import numpy as np

__all__ = ["pixel_envelope", "thin_lines"]


def pixel_envelope(columns, y):
    """Indices of the samples that draw a line, column by column, as its full samples do.

    The samples are cut into stretches of consecutive samples in one pixel column that are all
    finite or all not. A finite stretch keeps its first, lowest, highest and last sample, in
    time order (M4 aggregation), so the drawn line spans the same heights in every column and
    enters and leaves it at the same samples: chattering and one-sample spikes stay visible.
    A stretch of NaN or infinite samples keeps its first, so the line still breaks there.

    Parameters
    ----------
    columns : array_like of int, shape (N,)
        The pixel column of each sample, non-decreasing.
    y : array_like, shape (N,)
        The line's values.

    Returns
    -------
    ndarray of int
        The kept indices, increasing.
    """
    columns, y = np.asarray(columns), np.asarray(y, dtype=float)
    if y.size == 0:
        return np.arange(0)
    finite = np.isfinite(y)
    key_change = (np.diff(columns) != 0) | (finite[1:] != finite[:-1])
    starts = np.concatenate([[0], np.flatnonzero(key_change) + 1])
    ends = np.concatenate([starts[1:], [y.size]]) - 1
    stretch = np.repeat(np.arange(starts.size), np.diff(np.append(starts, y.size)))
    low = np.minimum.reduceat(np.where(finite, y, np.inf), starts)
    high = np.maximum.reduceat(np.where(finite, y, -np.inf), starts)
    first_low = _first_per_stretch(stretch, finite & (y == low[stretch]), starts)
    first_high = _first_per_stretch(stretch, finite & (y == high[stretch]), starts)
    good = finite[starts]
    kept = np.concatenate([starts, ends[good], first_low[good], first_high[good]])
    return np.unique(kept)


def _first_per_stretch(stretch, hit, starts):
    """For each stretch, the first index where ``hit`` holds (its start where none does)."""
    first = starts.copy()
    where = np.flatnonzero(hit)
    found, at = np.unique(stretch[where], return_index=True)
    first[found] = where[at]
    return first


def thin_lines(fig):
    """Thin every long plain line of ``fig`` to :func:`pixel_envelope` of its pixel columns.

    A line is thinned when it lies on rectilinear axes in their data coordinates, without
    markers or steps, its x increases along the samples on screen, and it has more than four
    samples per pixel column of its axes (at the figure's own DPI, the one
    :func:`~smclab.analysis.plots.save_figure` saves at); masked samples count as gaps. Its
    data limits, taken from all its samples when it was added, stay as they were. Call it
    once the figure's layout and view limits are final
    (:func:`~smclab.analysis.plots.save_figure` does).
    """
    for ax in fig.axes:
        if ax.name != "rectilinear":
            continue
        ax.get_xlim()  # settles the view limits the pixel columns depend on
        width = max(1, int(np.ceil(ax.bbox.width)))
        for line in ax.get_lines():
            if (len(line.get_xdata(orig=False)) <= 4 * width
                    or line.get_transform() != ax.transData
                    or line.get_marker() not in ("None", "", " ", None)
                    or line.get_drawstyle() != "default"):
                continue
            x, y = line.get_xydata().T  # converted to floats, masked samples as NaN
            pixels = ax.get_xaxis_transform().transform(
                np.column_stack([x, np.zeros_like(x)]))[:, 0]
            if not (np.all(np.isfinite(pixels)) and np.all(np.diff(pixels) >= 0)):
                continue
            kept = pixel_envelope(np.floor(pixels).astype(np.int64), y)
            line.set_data(x[kept], y[kept])
