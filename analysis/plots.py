"""Figures of a run, one PNG per quantity with one panel per joint (arm paper figs. 4-6, 8-10).

matplotlib is imported by the first figure, not with this module, so a process that only
imports the setups (``smclab run``, whose figures are drawn in other processes) never loads it.
"""

import contextlib
import contextvars

import numpy as np

from smclab.analysis.plot_thin import thin_lines
from smclab.diagrams.io import atomic_path

__all__ = ["drawn_here", "figure_share", "fixed_layout", "joint_figure", "overlay_errors",
           "plot_run", "prepare_joint_figure", "save_figure", "side_by_side", "subplots"]

DPI = 110  # of every figure, drawn and saved
#: At most this many intervals between ticks on a joint panel's time and value axes.
JOINT_BINS = (6, 6)

#: ``{panels: (figure, axes)}``: joint figures laid out before their run
#: (:func:`prepare_joint_figure`), each taken by the next :func:`plot_run` of that many joints.
_PREPARED = {}

#: ``[index, count, figures seen]`` inside :func:`figure_share`, else ``None``.
_SHARE = contextvars.ContextVar("smclab_figure_share", default=None)


def subplots(*args, figsize=None, **kwargs):
    """``(figure, axes)`` on a bare ``matplotlib.figure.Figure`` at :data:`DPI`: no pyplot, so
    no global backend or figure registry is touched (importing smclab has no side effects).

    The figure keeps an Agg canvas of its own, so each save draws on the same renderer, whose
    pixel buffer and measured texts are kept from one save to the next (a bare figure's save
    makes a new canvas each time); its texts are drawn from the process's cache of rendered
    strings (:class:`~smclab.analysis.plot_text.CachedTextCanvas`)."""
    from matplotlib.figure import Figure

    from smclab.analysis.plot_text import CachedTextCanvas

    fig = Figure(figsize=figsize, dpi=DPI)
    CachedTextCanvas(fig)
    return fig, fig.subplots(*args, **kwargs)


@contextlib.contextmanager
def figure_share(index, count):
    """Within the block, :func:`save_figure` draws and writes only the figures ``index``,
    ``index + count``, ``index + 2 count``, ... of those it is given, counted in call order,
    and returns the others' paths unwritten.

    ``count`` processes that run the same plotting code, each in its own share, so write every
    figure exactly once between them, each drawing about ``1 / count`` of the figures.

    Parameters
    ----------
    index : int
        This process's share, ``0 <= index < count``.
    count : int
        The number of shares, at least 1.
    """
    if not (isinstance(count, int) and isinstance(index, int) and 0 <= index < count):
        raise ValueError(f"figure_share needs 0 <= index < count, got index={index!r}, "
                         f"count={count!r}")
    token = _SHARE.set([index, count, 0])
    try:
        yield
    finally:
        _SHARE.reset(token)


def drawn_here(ahead=0):
    """Whether the figure ``ahead`` :func:`save_figure` calls from now (0: the next) is drawn
    and written by this process: always, outside :func:`figure_share`.

    A figure function that finds its figure drawn elsewhere skips building it, and passes
    ``None`` to :func:`save_figure`, which counts it and returns its path.

    Parameters
    ----------
    ahead : int, optional
        How many :func:`save_figure` calls come before the one asked about.
    """
    share = _SHARE.get()
    return share is None or (share[2] + ahead) % share[1] == share[0]


def save_figure(fig, path):
    """Save ``fig`` to ``path`` atomically as PNG at :data:`DPI`, its long lines thinned
    first (:func:`~smclab.analysis.plot_thin.thin_lines`); returns ``path``. ``fig`` stays
    usable, so one figure can be redrawn and saved again. Inside :func:`figure_share`, a
    figure of another share is neither drawn nor written (``fig`` may then be ``None``:
    :func:`drawn_here`).

    A figure of :func:`subplots` is drawn on its own canvas and its pixels written by
    :func:`~smclab.analysis.plot_png.write_png`; any other goes through ``savefig``."""
    here, share = drawn_here(), _SHARE.get()
    if share is not None:
        share[2] += 1
    if not here:
        return path
    from smclab.analysis.plot_text import CachedTextCanvas

    thin_lines(fig)
    with atomic_path(path, suffix=".png") as tmp:
        if isinstance(fig.canvas, CachedTextCanvas) and fig.dpi == DPI:
            from smclab.analysis.plot_png import write_png

            fig.canvas.draw()
            with open(tmp, "wb") as file:
                write_png(file, fig.canvas.buffer_rgba(), DPI)
        else:
            fig.savefig(tmp, dpi=DPI, format="png", pil_kwargs={"compress_level": 3})
    return path


def fixed_layout(fig, left=1.05, right=0.2, top=0.4, bottom=0.55, hgap=0.15, wgap=0.6):
    """Place ``fig``'s grid of axes by margins and gaps in inches: one ``subplots_adjust``,
    without the text-measuring pass of ``tight_layout``."""
    rows, cols = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    width, height = fig.get_size_inches()
    axes_height = (height - top - bottom - (rows - 1) * hgap) / rows
    axes_width = (width - left - right - (cols - 1) * wgap) / cols
    fig.subplots_adjust(left=left / width, right=1 - right / width, bottom=bottom / height,
                        top=1 - top / height, hspace=hgap / axes_height,
                        wspace=wgap / axes_width)


def _joint_axes(n):
    """An empty figure of ``n`` joint panels, the time axis shared and laid out, their ticks
    and grid drawn by :func:`~smclab.analysis.plot_ticks.light_ticks` (time labels on the
    bottom panel only): ``(figure, axes)``."""
    from smclab.analysis.plot_ticks import light_ticks

    fig, axes = subplots(n, 1, figsize=(8, 1.9 * n + 0.8), sharex=True, squeeze=False)
    for k, ax in enumerate(axes[:, 0]):
        light_ticks(ax, JOINT_BINS, labels=(k == n - 1, True))
    axes[-1, 0].set_xlabel("time (s)")
    fixed_layout(fig)
    return fig, axes[:, 0]


def _draw_joints(axes, result, series, ylabel, title):
    """Draw ``series`` (a list of ``(label, N x n array, style)``) on the joint panels
    ``axes``, replacing what they showed: the lines, the legend, the labels and the title;
    each panel's limits come from the new lines alone."""
    for j, ax in enumerate(axes):
        for line in list(ax.get_lines()):
            line.remove()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.relim()
        for label, data, style in series:
            ax.plot(result.time, data[:, j], style, label=label, lw=1.0)
        ax.set_ylabel(f"{result.joint_names[j]}\n{ylabel}")
    axes[0].set_title(title)
    if len(series) > 1:
        axes[0].legend(loc="upper right", fontsize="small")


def joint_figure(result, series, ylabel, title):
    """One panel per joint; ``series`` is a list of ``(label, N x n array, style)``."""
    fig, axes = _joint_axes(len(result.joint_names))
    _draw_joints(axes, result, series, ylabel, title)
    return fig


def prepare_joint_figure(panels):
    """Lay out the figure of :func:`plot_run` for a run of ``panels`` joints before the run
    exists, its renderer's pixel buffer allocated, so the next :func:`plot_run` of such a run
    only draws its lines and saves.

    A process that draws a run's figures calls it while the run is simulated. The figures
    come out byte for byte as on a fresh figure.

    Parameters
    ----------
    panels : int
        The run's joint count, at least 1.
    """
    if not (isinstance(panels, int) and panels >= 1):
        raise ValueError(f"panels must be an int >= 1, got {panels!r}")
    fig, axes = _joint_axes(panels)
    fig.canvas.get_renderer()  # its pixel buffer, allocated ahead
    _PREPARED[panels] = (fig, axes)


def plot_run(result, out_dir, prefix=""):
    """Write ``tracking.png``, ``control.png`` and ``error.png`` for ``result`` into ``out_dir``.

    The three are drawn in turn on one figure (their panels, ticks and layout are alike):
    the figure :func:`prepare_joint_figure` laid out, if any. Inside :func:`figure_share`,
    only this share's are drawn. Returns the list of written paths.
    """
    name = f"{result.metadata.get('setup', '')}/{result.metadata.get('controller', '')}"
    figures = {
        "tracking": ([("desired", result.q_desired, "k--"), ("actual", result.q, "C0-")],
                     "q (rad)", f"{name}: joint tracking"),
        "control": ([("control", result.control, "C1-")], "u (N m)", f"{name}: control input"),
        "error": ([("error", result.error, "C3-")], "q_d - q (rad)",
                  f"{name}: tracking error"),
    }
    prepared = _PREPARED.pop(len(result.joint_names), None)
    here = [drawn_here(k) for k in range(len(figures))]
    fig, axes = (prepared or _joint_axes(len(result.joint_names))) if any(here) else (None, ())
    paths = []
    for drawn, (key, (series, ylabel, title)) in zip(here, figures.items()):
        if drawn:  # a figure of another share is skipped: redrawn lines replace all others
            _draw_joints(axes, result, series, ylabel, title)
        paths.append(save_figure(fig, out_dir / f"{prefix}{key}.png"))
    return paths


def overlay_errors(results, path, title="tracking error"):
    """Overlay the tracking-error norm of several runs (``{label: RunResult}``) on log axes."""
    fig, ax = subplots(figsize=(8, 3.2))
    for label, result in results.items():
        ax.semilogy(result.time, np.maximum(np.linalg.norm(result.error, axis=1), 1e-9),
                    lw=1.0, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("||q_d - q|| (rad)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fixed_layout(fig, left=0.9)
    return save_figure(fig, path)


def side_by_side(results, joints, kind, title):
    """One column per run (``{label: RunResult}``), one row per joint name in ``joints``: the
    tracking (``kind="tracking"``: ``q_d`` dashed, ``q``) or the error ``q - q_d``
    (``kind="error"``), as the NAO paper's figs. 4-15 show them. Rows share the y axis, so
    the columns compare at a glance; a run that fell is marked at its fall time."""
    if kind not in ("tracking", "error"):
        raise ValueError(f"kind must be 'tracking' or 'error', got {kind!r}")
    labels = list(results)
    fig, axes = subplots(len(joints), len(labels), figsize=(4.2 * len(labels),
                         1.8 * len(joints) + 0.9), sharex=True, sharey="row", squeeze=False)
    for c, label in enumerate(labels):
        result = results[label]
        names = list(result.joint_names)
        for r, joint in enumerate(joints):
            ax, j = axes[r, c], names.index(joint)
            if kind == "tracking":
                ax.plot(result.time, result.q_desired[:, j], "k--", lw=0.8, label="desired")
                ax.plot(result.time, result.q[:, j], "C0-", lw=0.9, label="actual")
            else:
                ax.plot(result.time, -result.error[:, j], "C3-", lw=0.9, label="q - q_d")
            if result.fell:
                ax.axvline(result.fall_time, color="k", lw=0.6, ls=":")
            ax.grid(True, alpha=0.3)
            if c == 0:
                ax.set_ylabel(f"{joint}\n{'q' if kind == 'tracking' else 'q - q_d'} (rad)")
        status = f"fell at {result.fall_time:.2f} s" if result.fell else "no fall"
        axes[0, c].set_title(f"{label} ({status})", fontsize="medium")
        axes[-1, c].set_xlabel("time (s)")
    axes[0, 0].legend(loc="upper right", fontsize="x-small")
    fig.suptitle(title)
    fixed_layout(fig, top=0.8, wgap=0.25)
    return fig
