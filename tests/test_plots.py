"""The figures' fixed layout and prepared joint figure (the thinning of long lines:
``test_plot_decimation.py``)."""

import numpy as np
import pytest

from smclab.analysis.plots import fixed_layout, plot_run, prepare_joint_figure, subplots


def test_fixed_layout_places_the_grid_by_inches():
    fig, _ = subplots(3, 2, figsize=(8, 6))
    fixed_layout(fig, left=1.0, right=0.5, top=0.5, bottom=1.0, hgap=0.25, wgap=0.5)
    params = fig.subplotpars
    assert np.isclose(params.left * 8, 1.0) and np.isclose((1 - params.right) * 8, 0.5)
    assert np.isclose(params.bottom * 6, 1.0) and np.isclose((1 - params.top) * 6, 0.5)
    axes_height = (6 - 1.5 - 2 * 0.25) / 3
    assert np.isclose(params.hspace * axes_height, 0.25)


def _joint_result(n=2, samples=2001):
    from smclab.diagrams.result import RunResult

    t = np.linspace(0.0, 2.0, samples)
    q = np.column_stack([np.sin((3 + j) * t) * 10.0**j for j in range(n)])
    return RunResult(time=t, q=q, v=q, q_desired=q + 0.01, v_desired=q, control=2 * q,
                     disturbance=0 * q, joint_names=tuple(f"j{j}" for j in range(n)),
                     metadata={"setup": "toy", "controller": "pd"})


def test_a_prepared_joint_figure_draws_the_fresh_figures_bytes(tmp_path):
    from smclab.analysis import plots

    result = _joint_result()
    fresh = plot_run(result, tmp_path / "fresh")
    prepare_joint_figure(3)  # another joint count: left for a run of 3 joints
    prepare_joint_figure(2)
    prepared = plot_run(result, tmp_path / "prepared")
    assert set(plots._PREPARED) == {3}  # taken by the run of 2 joints, once
    plots._PREPARED.clear()
    assert [p.name for p in prepared] == [p.name for p in fresh]
    for a, b in zip(fresh, prepared):
        assert a.read_bytes() == b.read_bytes()
    with pytest.raises(ValueError, match="panels must be an int >= 1, got 0"):
        prepare_joint_figure(0)


def test_a_figure_on_its_own_canvas_saves_the_same_pixels_as_savefig_each_time(tmp_path):
    from PIL import Image

    from smclab.analysis.plot_text import CachedTextCanvas
    from smclab.analysis.plots import DPI, save_figure

    def draw():
        fig, ax = subplots(figsize=(4, 3))
        ax.semilogy(np.linspace(0, 1, 50), np.exp(np.linspace(0, 5, 50)), "C0-", label="e^5t")
        ax.set_title("title")
        ax.legend()
        fixed_layout(fig)
        return fig

    own, fresh = draw(), draw()
    assert isinstance(own.canvas, CachedTextCanvas)
    renderer = own.canvas.get_renderer()
    saved = [save_figure(fig, tmp_path / name) for fig, name in
             ((fresh, "fresh.png"), (own, "own.png"), (own, "again.png"))]
    assert saved[0].read_bytes() == saved[1].read_bytes() == saved[2].read_bytes()
    assert own.canvas.get_renderer() is renderer  # both saves drew on it
    own.savefig(tmp_path / "savefig.png", dpi=DPI, format="png")  # PIL's writer, same canvas
    with Image.open(saved[1]) as ours, Image.open(tmp_path / "savefig.png") as theirs:
        assert ours.mode == "RGBA" and np.isclose(ours.info["dpi"][0], DPI, atol=0.01)
        assert np.array_equal(np.asarray(ours.convert("RGBA")), np.asarray(theirs.convert("RGBA")))
