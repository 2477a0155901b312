"""Figures of a run, one PNG per quantity with one panel per joint (arm paper figs. 4-6, 8-10)."""

import numpy as np
from matplotlib.figure import Figure

from smclab.diagrams.io import atomic_path

__all__ = ["envelope", "fixed_layout", "joint_figure", "overlay_errors", "plot_run",
           "save_figure", "side_by_side", "subplots", "time_line"]

DPI = 110  # of every saved figure


def subplots(*args, figsize=None, **kwargs):
    """``(figure, axes)`` on a bare ``matplotlib.figure.Figure``: no pyplot, so no global
    backend or figure registry is touched (importing smclab has no side effects)."""
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(*args, **kwargs)


def save_figure(fig, path):
    """Save ``fig`` to ``path`` atomically and close it."""
    with atomic_path(path, suffix=".png") as tmp:
        # zlib level 3: quicker than the default 6, for files a few percent larger
        fig.savefig(tmp, dpi=DPI, format="png", pil_kwargs={"compress_level": 3})
    return path


def envelope(x, y, columns):
    """``(x, y)`` thinned to at most about two points per pixel column, spikes kept.

    The samples are cut into ``columns`` runs of equal length; each run is replaced by its
    lowest and highest finite samples, in time order, so the drawn line covers the same pixels
    as the full one (chattering and spikes stay visible). A run with no finite sample keeps a
    NaN, so the line still breaks there. Inputs of at most ``2 * columns`` samples come back
    unchanged.

    Parameters
    ----------
    x, y : array_like, shape (N,)
        The line's samples, ``x`` increasing (time).
    columns : int
        Pixel columns the line spans.

    Returns
    -------
    x, y : ndarray
        The samples kept.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size <= 2 * columns:
        return x, y
    k = -(-x.size // columns)  # samples per run
    n = x.size // k * k
    runs = y[:n].reshape(-1, k)
    finite = np.isfinite(runs)
    low = np.argmin(np.where(finite, runs, np.inf), axis=1)
    high = np.argmax(np.where(finite, runs, -np.inf), axis=1)
    starts = np.arange(runs.shape[0]) * k
    kept = np.column_stack([starts + np.minimum(low, high), starts + np.maximum(low, high)])
    kept = np.concatenate([kept.ravel(), np.arange(n, x.size)])
    return x[kept], y[kept]


def time_line(ax, t, y, *args, **kwargs):
    """``ax.plot(t, y, *args, **kwargs)`` with the line thinned to the figure's pixel columns
    (:func:`envelope`); returns the plotted lines."""
    columns = int(ax.figure.get_figwidth() * DPI)
    return ax.plot(*envelope(t, y, columns), *args, **kwargs)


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


def joint_figure(result, series, ylabel, title):
    """One panel per joint; ``series`` is a list of ``(label, N x n array, style)``."""
    n = len(result.joint_names)
    fig, axes = subplots(n, 1, figsize=(8, 1.9 * n + 0.8), sharex=True, squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        for label, data, style in series:
            time_line(ax, result.time, data[:, j], style, label=label, lw=1.0)
        ax.set_ylabel(f"{result.joint_names[j]}\n{ylabel}")
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_title(title)
    if len(series) > 1:
        axes[0, 0].legend(loc="upper right", fontsize="small")
    axes[-1, 0].set_xlabel("time (s)")
    fixed_layout(fig)
    return fig


def plot_run(result, out_dir, prefix=""):
    """Write ``tracking.png``, ``control.png`` and ``error.png`` for ``result`` into ``out_dir``.

    Returns the list of written paths.
    """
    name = f"{result.metadata.get('setup', '')}/{result.metadata.get('controller', '')}"
    figures = {
        "tracking": joint_figure(result, [("desired", result.q_desired, "k--"),
                                          ("actual", result.q, "C0-")],
                                 "q (rad)", f"{name}: joint tracking"),
        "control": joint_figure(result, [("control", result.control, "C1-")],
                                "u (N m)", f"{name}: control input"),
        "error": joint_figure(result, [("error", result.error, "C3-")],
                              "q_d - q (rad)", f"{name}: tracking error"),
    }
    return [save_figure(fig, out_dir / f"{prefix}{key}.png") for key, fig in figures.items()]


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
    fig.tight_layout()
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
    fig.tight_layout()
    return fig
