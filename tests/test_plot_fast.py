"""The run figures' cheap parts: ticks drawn by one artist (``analysis/plot_ticks.py``), text
from a cache of rendered strings (``analysis/plot_text.py``), the PNG writer
(``analysis/plot_png.py``)."""

import io

import numpy as np
import pytest

from smclab.analysis.plots import subplots


def test_light_ticks_are_matplotlibs_locator_and_formatter_values():
    from matplotlib.ticker import LogFormatterSciNotation, LogLocator, MaxNLocator

    from smclab.analysis.plot_ticks import light_ticks

    t = np.linspace(0.0, 10.0, 500)
    for scale, y, reference in (
            ("linear", 0.0031 * np.sin(t) - 0.0007, (MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]),
                                                     None)),
            ("log", np.exp(-t) + 1e-6, (LogLocator(numticks=6), LogFormatterSciNotation()))):
        fig, (ax, ref) = subplots(1, 2, figsize=(8, 3))
        for a in (ax, ref):
            a.plot(t, y)
            a.set_yscale(scale)
        ref.yaxis.set_major_locator(reference[0])
        if reference[1] is not None:
            ref.yaxis.set_major_formatter(reference[1])
        artist = light_ticks(ax)
        fig.canvas.draw()
        values, labels, _ = artist.ticks(1)
        low, high = sorted(ref.get_ylim())
        locs = ref.yaxis.get_majorticklocs()
        inside = (locs >= low - 1e-12) & (locs <= high + 1e-12)
        expected = [label.get_text() for label, keep in zip(ref.get_yticklabels(), inside) if keep]
        assert np.allclose(values, locs[inside]) and list(labels) == expected
        assert len(ax.yaxis.get_majorticklocs()) == 0  # matplotlib made no tick of its own
        # the y label sits beside the widest tick label, clear of it
        label_right = ax.yaxis.label.get_window_extent().x1
        assert label_right < ax.bbox.x0 - 7 * fig.dpi / 72


def test_light_ticks_draw_matplotlibs_grid_and_tick_marks_but_at_crossings():
    from matplotlib.ticker import MaxNLocator

    from smclab.analysis.plot_ticks import light_ticks

    images = []
    for light in (True, False):
        fig, ax = subplots(figsize=(4, 3))
        ax.plot([0.0, 10.0], [0.0, 1.0], lw=0)
        if light:
            light_ticks(ax, labels=(False, False))
        else:
            for axis, n in ((ax.xaxis, 6), (ax.yaxis, 5)):
                axis.set_major_locator(MaxNLocator(nbins=n, steps=[1, 2, 2.5, 5, 10]))
            ax.tick_params(labelbottom=False, labelleft=False)
            ax.grid(True, alpha=0.3)
        fig.canvas.draw()
        images.append(np.asarray(fig.canvas.buffer_rgba()).astype(int))
    inked = (images[1][..., :3] != 255).any(axis=2)
    assert inked.sum() > 1000  # grid, ticks and frame drawn
    rows, columns = inked.mean(axis=1) > 0.5, inked.mean(axis=0) > 0.5  # grid lines, frame
    ys, xs = np.nonzero(np.abs(images[0] - images[1]).max(axis=2) > 0)
    # the same pixels but where two grid lines cross: one path's are blended once
    assert 0 < ys.size <= 6 * 7 * 9 and rows[ys].all() and columns[xs].all()


def test_light_ticks_name_bad_input():
    from smclab.analysis.plot_ticks import light_ticks

    fig, ax = subplots()
    with pytest.raises(ValueError, match="nbins must be two ints >= 1"):
        light_ticks(ax, nbins=(0, 5))
    with pytest.raises(ValueError, match="grid must be an opacity"):
        light_ticks(ax, grid=2.0)
    ax.set_yscale("symlog")
    with pytest.raises(ValueError, match="linear or log axes"):
        light_ticks(ax)
    polar = fig.add_subplot(projection="polar")
    with pytest.raises(ValueError, match="rectilinear axes, got 'polar'"):
        light_ticks(polar)


@pytest.mark.parametrize("text, angle, math", [
    ("−0.004", 0.0, False), ("LHipYawPitch", 90.0, False), ("Wg_|ÅÉ", 30.0, False),
    (r"$\mathdefault{10^{-3}}$", 0.0, True), (r"$\frac{a}{b}\sum_i x_i^2$", 0.0, True)])
def test_cached_text_is_aggs_own_pixels_and_moves_with_its_anchor(text, angle, math):
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties

    from smclab.analysis import plot_text

    prop = FontProperties(size=10)

    def drawn(cls, x, y):
        renderer = cls(300, 300, 110)
        renderer.clear()
        gc = renderer.new_gc()
        gc.set_foreground("C1")
        gc.set_alpha(0.7)
        renderer.draw_text(gc, x, y, text, prop, angle, ismath=math)
        return np.asarray(renderer.buffer_rgba()).astype(int)

    agg = drawn(RendererAgg, 100, 150)
    plot_text._RENDERED.clear()
    assert np.array_equal(drawn(plot_text.CachedTextRenderer, 100, 150), agg)
    assert len(plot_text._RENDERED) == 1 and None not in plot_text._RENDERED.values()
    moved = drawn(plot_text.CachedTextRenderer, 110.3, 141.6)  # from the cache, anchor rounded
    assert len(plot_text._RENDERED) == 1
    assert np.array_equal(moved[:292, 110:], agg[8:, 100:290])
    assert (agg[..., 3] > 0).sum() > 100


def test_text_past_its_bounds_is_drawn_by_agg(monkeypatch):
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties

    from smclab.analysis import plot_text

    monkeypatch.setattr(plot_text, "EM_WIDTH", 0.1)  # a canvas too narrow for the string
    plot_text._RENDERED.clear()
    images = []
    for cls in (RendererAgg, plot_text.CachedTextRenderer):
        renderer = cls(200, 100, 110)
        renderer.clear()
        renderer.draw_text(renderer.new_gc(), 20.4, 50.2, "wide words", FontProperties(), 0.0)
        images.append(np.asarray(renderer.buffer_rgba()))
    assert list(plot_text._RENDERED.values()) == [None]
    assert np.array_equal(images[0], images[1])


@pytest.mark.parametrize("alpha", [255, 128])
def test_write_png_decodes_to_its_pixels(alpha):
    from PIL import Image

    from smclab.analysis.plot_png import write_png

    rng = np.random.default_rng(3)
    rgba = rng.integers(0, 256, size=(37, 53, 4), dtype=np.uint8)
    rgba[..., 3] = alpha
    rgba[0, 0, 3] = 255
    file = io.BytesIO()
    write_png(file, rgba, 110)
    file.seek(0)
    with Image.open(file) as image:
        image.load()  # checks every chunk's CRC and the data's checksum
        assert image.mode == "RGBA"
        assert np.isclose(image.info["dpi"][0], 110, atol=0.01)
        decoded = np.asarray(image.convert("RGBA"))
    assert np.array_equal(decoded, rgba)
    with pytest.raises(ValueError, match=r"\(height, width, 4\) uint8 image, got shape \(2, 2\)"):
        write_png(io.BytesIO(), np.zeros((2, 2), np.uint8), 110)
    with pytest.raises(ValueError, match="dpi must be a positive number"):
        write_png(io.BytesIO(), rgba, 0)
