"""An axes' ticks, tick labels and grid lines drawn by one artist (:func:`light_ticks`).

matplotlib draws every tick as an object of its own: two tick lines, a grid line and two
labels, each placed, styled and drawn one by one, and then measures the labels again to place
the axis label. In a figure of many small panels that is most of the drawing. A
:class:`LightTicks` artist draws the same marks from the axes' final view limits: the grid
lines of both axes as one path, the tick marks as another, and each tick label as one text
whose extent is measured once per string; the axis labels are then set beside the widest
tick label. The tick values come from :class:`~matplotlib.ticker.MaxNLocator` (matplotlib's
default locator with a fixed number of bins) or, on a log axis,
:class:`~matplotlib.ticker.LogLocator`, and their labels from matplotlib's own formatters.

The module imports matplotlib: :mod:`smclab.analysis.plots` imports it when it draws.
"""

import numpy as np
from matplotlib.artist import Artist
from matplotlib.font_manager import FontProperties
from matplotlib.path import Path
from matplotlib.ticker import (
    LogFormatterSciNotation,
    LogLocator,
    MaxNLocator,
    NullFormatter,
    NullLocator,
    ScalarFormatter,
)
from matplotlib.transforms import IdentityTransform

__all__ = ["LightTicks", "light_ticks"]

#: Tick mark length and the gap from a mark to its label, in points (matplotlib's defaults).
TICK_LENGTH, TICK_PAD = 3.5, 3.5
#: Gap between the tick labels and the axis label, in points (matplotlib's default).
LABEL_PAD = 4.0
#: The grid lines' colour and width (points), matplotlib's defaults.
GRID_COLOR, GRID_WIDTH, TICK_WIDTH = "#b0b0b0", 0.8, 0.8

#: ``{(text, font properties, dpi, math): (width, height, descent)}`` in pixels, shared by
#: every figure of the process (tick label strings repeat from panel to panel).
_EXTENTS = {}


def light_ticks(ax, nbins=(6, 5), labels=(True, True), grid=0.3):
    """Replace ``ax``'s ticks, tick labels and grid by one :class:`LightTicks` artist.

    The axes' own locators become :class:`~matplotlib.ticker.NullLocator` (so matplotlib
    makes no tick of its own: for shared axes, all the group's) and its axis labels are placed
    by the artist. Call it after the axes' scales are set (a log axis is recognised then).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Rectilinear axes, each axis on a linear or log scale.
    nbins : (int, int), optional
        At most that many intervals between ticks on x and on y.
    labels : (bool, bool), optional
        Whether the x and the y ticks are labelled (an inner panel of a shared grid: not).
    grid : float or None, optional
        The grid lines' opacity; ``None``: no grid.

    Returns
    -------
    LightTicks
        The artist, added to ``ax``.
    """
    if ax.name != "rectilinear":
        raise ValueError(f"light_ticks needs rectilinear axes, got {ax.name!r}")
    scales = (ax.get_xscale(), ax.get_yscale())
    if any(s not in ("linear", "log") for s in scales):
        raise ValueError(f"light_ticks needs linear or log axes, got scales {scales}")
    if not (len(nbins) == 2 and all(isinstance(n, int) and n >= 1 for n in nbins)):
        raise ValueError(f"nbins must be two ints >= 1, got {nbins!r}")
    if grid is not None and not 0.0 <= grid <= 1.0:
        raise ValueError(f"grid must be an opacity in [0, 1] or None, got {grid!r}")
    artist = LightTicks(ax, nbins, labels, grid)
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(NullLocator())
        axis.set_minor_locator(NullLocator())
        axis.set_major_formatter(NullFormatter())
        axis.set_minor_formatter(NullFormatter())
    ax.grid(False)
    ax.add_artist(artist)
    return artist


def _extent(renderer, text, prop, math):
    """``(width, height, descent)`` of ``text`` in pixels, measured once per string."""
    key = (text, prop, renderer.dpi, math)
    found = _EXTENTS.get(key)
    if found is None:
        if len(_EXTENTS) > 4096:
            _EXTENTS.clear()
        found = _EXTENTS[key] = renderer.get_text_width_height_descent(text, prop, math)
    return found


class LightTicks(Artist):
    """The artist :func:`light_ticks` adds: it draws ``ax``'s grid, tick marks and tick
    labels from the view limits at draw time, below the axes' lines.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes it decorates.
    nbins, labels, grid
        As :func:`light_ticks` takes them.
    """

    def __init__(self, ax, nbins, labels, grid):
        super().__init__()
        self.axes = ax
        self.set_zorder(1.5)  # where matplotlib draws its grid and ticks: under the lines
        self._labels, self._grid = tuple(labels), grid
        self._tickers = []
        for n, scale in zip(nbins, (ax.get_xscale(), ax.get_yscale())):
            if scale == "log":
                locator, formatter = LogLocator(numticks=n + 1), LogFormatterSciNotation()
            else:
                locator = MaxNLocator(nbins=n, steps=[1, 2, 2.5, 5, 10])
                formatter = ScalarFormatter()
            formatter.create_dummy_axis()
            self._tickers.append((locator, formatter))
        self._prop = FontProperties(size="medium")  # matplotlib's tick label size

    def ticks(self, which):
        """``(values, labels, offset)`` of the x (``which=0``) or y (1) ticks inside the
        current view limits: the tick values, their label strings and the axis's offset
        text ('' when none)."""
        interval = (self.axes.viewLim.intervalx, self.axes.viewLim.intervaly)[which]
        low, high = sorted(interval)
        locator, formatter = self._tickers[which]
        values = np.asarray(locator.tick_values(low, high), dtype=float)
        slack = 1e-10 * max(abs(high - low), np.finfo(float).tiny)
        values = values[(values >= low - slack) & (values <= high + slack)]
        formatter.axis.set_view_interval(low, high)
        formatter.axis.set_data_interval(low, high)
        labels = formatter.format_ticks(values)
        return values, labels, formatter.get_offset()

    def draw(self, renderer):
        """Draw the grid lines, tick marks and labels; place the axis labels beside them."""
        if not self.get_visible():
            return
        ax, points = self.axes, renderer.points_to_pixels
        box = ax.bbox
        x = self.ticks(0)
        y = self.ticks(1)
        px = ax.transData.transform(np.column_stack([x[0], np.full(x[0].size, 1.0)]))[:, 0]
        py = ax.transData.transform(np.column_stack([np.full(y[0].size, 1.0), y[0]]))[:, 1]
        length = points(TICK_LENGTH)
        marks = np.concatenate([
            np.column_stack([px, np.full(px.size, box.y0), px, np.full(px.size, box.y0 - length)]),
            np.column_stack([np.full(py.size, box.x0), py, np.full(py.size, box.x0 - length), py])])
        lines = np.concatenate([
            np.column_stack([px, np.full(px.size, box.y0), px, np.full(px.size, box.y1)]),
            np.column_stack([np.full(py.size, box.x0), py, np.full(py.size, box.x1), py])])
        gc = renderer.new_gc()
        gc.set_snap(True)
        gc.set_capstyle("butt")
        if self._grid is not None and lines.size:
            gc.set_clip_rectangle(box)
            gc.set_linewidth(GRID_WIDTH)
            gc.set_foreground(GRID_COLOR)
            gc.set_alpha(self._grid)
            renderer.draw_path(gc, _segments(lines), IdentityTransform())
            gc.set_clip_rectangle(None)
            gc.set_alpha(1.0)
        if marks.size:
            gc.set_linewidth(TICK_WIDTH)
            gc.set_foreground("black")
            renderer.draw_path(gc, _segments(marks), IdentityTransform())
        gap = length + points(TICK_PAD)
        if self._labels[0]:
            tall = self._draw_labels(renderer, gc, px, x[1], box.y0 - gap, "x")
            ax.xaxis.set_label_coords(0.5, -(gap + tall + points(LABEL_PAD)) / box.height)
            self._draw_offset(renderer, gc, x[2], box.x1, box.y0 - gap - tall - 2, "x")
        if self._labels[1]:
            wide = self._draw_labels(renderer, gc, py, y[1], box.x0 - gap, "y")
            ax.yaxis.set_label_coords(-(gap + wide + points(LABEL_PAD)) / box.width, 0.5)
            self._draw_offset(renderer, gc, y[2], box.x0, box.y1 + points(2.0), "y")
        gc.restore()
        self.stale = False

    def _draw_labels(self, renderer, gc, at, labels, edge, which):
        """Draw the tick ``labels`` at the pixel positions ``at``: below ``edge`` centred
        (x), or left of it centred on their digits (y); returns their tallest height (x) or
        widest width (y), in pixels."""
        height = renderer.get_canvas_width_height()[1]
        most = 0.0
        for position, text in zip(at, labels):
            if not text:
                continue
            math = "$" in text
            width, tall, descent = _extent(renderer, text, self._prop, math)
            if which == "x":
                left, baseline = position - width / 2, edge - (tall - descent)
                most = max(most, tall)
            else:
                left, baseline = edge - width, position - (tall - descent) / 2
                most = max(most, width)
            renderer.draw_text(gc, left, height - baseline, text, self._prop, 0.0, ismath=math)
        return most

    def _draw_offset(self, renderer, gc, text, x, y, which):
        """The axis's offset text (a common factor or shift of its labels), if any: right
        aligned with its top at ``y`` (x), or left aligned with its bottom at ``y`` (y)."""
        if not text:
            return
        math = "$" in text
        width, tall, descent = _extent(renderer, text, self._prop, math)
        left, baseline = (x - width, y - (tall - descent)) if which == "x" else (x, y + descent)
        height = renderer.get_canvas_width_height()[1]
        renderer.draw_text(gc, left, height - baseline, text, self._prop, 0.0, ismath=math)


def _segments(segments):
    """One path of separate straight segments, a row ``(x0, y0, x1, y1)`` each."""
    codes = np.tile(np.array([Path.MOVETO, Path.LINETO], dtype=Path.code_type), len(segments))
    return Path(segments.reshape(-1, 2), codes)

