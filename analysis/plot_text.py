"""Text drawn from a cache of rendered strings: the Agg canvas of every smclab figure.

Agg lays a string out and renders it glyph by glyph each time it is drawn, about a
millisecond a string; a run's figures draw the same tick labels, units and joint names
dozens of times. :class:`CachedTextRenderer` renders each distinct string (with its font,
angle and colour) once, on a scratch canvas, keeps the pixels it covers, and then draws a
string by compositing those pixels, its anchor rounded to the nearest whole pixel (the
glyphs' outlines are those Agg renders). The cache is the process's, shared by all figures.

The module imports matplotlib: :mod:`smclab.analysis.plots` imports it when it draws.
"""

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg

__all__ = ["CachedTextCanvas", "CachedTextRenderer"]

#: At most this many rendered strings are kept; the cache starts afresh beyond it.
CACHE_SIZE = 4096
#: Blank pixels around a string on its scratch canvas (its glyphs may reach past its box).
PAD = 8
#: Bounds, in ems, of a plain string's advance per character and of its reach above and
#: below the baseline: its scratch canvas is sized by them, without measuring it.
EM_WIDTH, EM_ABOVE, EM_BELOW = 1.25, 1.5, 0.6

#: ``{key: (pixels (h, w, 4) bottom row first, left offset, top offset)}`` of drawn strings
#: (``None``: one drawn by Agg itself, its glyphs reaching past the bounds).
_RENDERED = {}


class CachedTextRenderer(RendererAgg):
    """A :class:`~matplotlib.backends.backend_agg.RendererAgg` whose :meth:`draw_text`
    composites each string from its cached rendering (module doc)."""

    def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        """Draw the string ``s`` with its baseline's left end at ``(x, y)`` (pixels, ``y``
        from the top), rotated by ``angle`` degrees: from the cache, or rendered into it
        first. TeX text (``ismath="TeX"``) is drawn by Agg itself."""
        if ismath == "TeX" or not s:
            return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
        features = (mtext.get_fontfeatures(), mtext.get_language()) if (
            mtext is not None and hasattr(mtext, "get_fontfeatures")) else (None, None)
        key = (s, prop, float(angle), bool(ismath), tuple(gc.get_rgb()),
               bool(gc.get_antialiased()),
               self.dpi, features)
        found = _RENDERED.get(key)
        if found is None:
            if len(_RENDERED) >= CACHE_SIZE:
                _RENDERED.clear()
            found = _RENDERED[key] = self._render(gc, s, prop, angle, ismath, mtext)
        if found is None:
            return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
        pixels, left, top = found
        if pixels.size:  # the colour's opacity is in the pixels: composited at opacity 1
            opaque = self.new_gc()
            opaque.copy_properties(gc)
            opaque.set_alpha(1.0)
            self.draw_image(opaque, round(x) + left, int(self.height) - (round(y) + top)
                            - pixels.shape[0], pixels)
            opaque.restore()

    def _render(self, gc, s, prop, angle, ismath, mtext):
        """``(pixels, left, top)`` of ``s`` drawn by Agg on a scratch canvas: the pixels it
        covers (bottom row first, as :meth:`draw_image` takes them) and their top-left
        corner's offset from the string's anchor.

        The canvas holds the string's box turned by ``angle``: a plain string's bounded by
        :data:`EM_WIDTH` per character, :data:`EM_ABOVE` and :data:`EM_BELOW`, a math
        string's measured."""
        if ismath:
            width, height, descent = self.get_text_width_height_descent(s, prop, ismath)
            above, below = height - descent + 2, descent + 2
        else:
            em = prop.get_size_in_points() * self.dpi / 72
            width, above, below = EM_WIDTH * em * len(s), EM_ABOVE * em, EM_BELOW * em
        turn = math.radians(angle)
        x = np.array([0.0, width, width, 0.0])  # the box's corners, y upwards
        y = np.array([-below, -below, above, above])
        across = x * math.cos(turn) - y * math.sin(turn)
        up = x * math.sin(turn) + y * math.cos(turn)
        left, top = PAD - math.floor(across.min()), PAD + math.ceil(up.max())
        scratch = RendererAgg(left + math.ceil(across.max()) + PAD,
                              top - math.floor(up.min()) + PAD, self.dpi)
        ink = scratch.new_gc()
        ink.copy_properties(gc)
        ink.set_clip_rectangle(None)
        ink.set_clip_path(None)
        RendererAgg.draw_text(scratch, ink, left, top, s, prop, angle, ismath, mtext)
        ink.restore()
        buffer = np.asarray(scratch.buffer_rgba())
        rows = np.flatnonzero(buffer[..., 3].any(axis=1))
        columns = np.flatnonzero(buffer[..., 3].any(axis=0))
        if rows.size == 0:
            return np.zeros((0, 0, 4), np.uint8), 0, 0
        if (rows[0] == 0 or columns[0] == 0 or rows[-1] == buffer.shape[0] - 1
                or columns[-1] == buffer.shape[1] - 1):
            return None  # its glyphs reach past the bounds: drawn by Agg itself each time
        crop = buffer[rows[0]:rows[-1] + 1, columns[0]:columns[-1] + 1]
        return np.ascontiguousarray(crop[::-1]), int(columns[0]) - left, int(rows[0]) - top


class CachedTextCanvas(FigureCanvasAgg):
    """An Agg canvas that draws on a :class:`CachedTextRenderer`, kept from one draw to the
    next while the figure's size and DPI stay the same.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure it draws.
    """

    def get_renderer(self):
        """The renderer: a new :class:`CachedTextRenderer` when the figure's size or DPI
        changed since the last draw."""
        w, h = self.get_width_height(physical=True)
        key = (w, h, self.figure.dpi)
        if getattr(self, "_cached_key", None) != key:
            self.renderer = CachedTextRenderer(w, h, self.figure.dpi)
            self._cached_key = key
        return self.renderer
