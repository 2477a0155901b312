"""A NAO walk's balance, drawn from its saved run: the ZMP per step, each foot's CoP in its sole.

:func:`zmp_support_figure` draws, one panel per step, the measured ZMP and the planned ZMP
inside each phase's support polygon: the planned stance soles (the plan's footsteps, the
soles' contact hull of the URDF, :attr:`~smclab.diagrams.robots.nao.Nao.sole_corners`), their
convex hull in double support. :func:`cop_sole_figure` draws each foot's CoP over its planned
single support in that foot's sole frame, against the sole's outline and the margin
``cop_inside_share`` asks for, each sample coloured as
:func:`~smclab.analysis.walk_quality.stance_cop` counts it.
"""

import numpy as np
from matplotlib.ticker import MaxNLocator

from smclab.analysis.plots import fixed_layout, save_figure, subplots
from smclab.analysis.walk import result_robot
from smclab.analysis.walk_quality import stance_cop
from smclab.systems.support import stability_margin, support_polygon

__all__ = ["SIDES", "cop_sole_figure", "feet_at", "phase_polygon", "planned_footsteps",
           "sole_frame", "step_groups", "support_phases", "zmp_support_figure"]

#: The plan's name of each of the result's feet, in ``result.feet`` order.
SIDES = ("left", "right")


def planned_footsteps(result):
    """The :class:`~smclab.planning.nao.footsteps.FootstepPlan` ``result`` walked: its plan
    rebuilt from its scenario, walk parameters and carpet (planned on its mean height)."""
    from smclab.planning.nao.walk import plan_walk

    robot = result_robot(result)[0]
    carpet = result.metadata.get("carpet") or {}
    walk = plan_walk(result.metadata["scenario"], robot.options.walk,
                     ground_height=float(carpet.get("max_height", 0.0)) / 2,
                     duration=float(result.time[-1]))
    return walk.footsteps


def feet_at(footsteps, t):
    """``{"left": (x, y), "right": (x, y)}``: the planned feet (ankle frames, m) at ``t`` (s);
    a step's foot is at its target from its touchdown on."""
    feet = {"left": np.asarray(footsteps.left_start, float),
            "right": np.asarray(footsteps.right_start, float)}
    for step in footsteps.steps:
        if step.land_time <= t:
            feet[step.foot] = np.asarray(step.target, float)
    return feet


def support_phases(stance):
    """``[(first row, last row, stance sides)]``: the runs of one planned stance pattern in
    ``stance`` (N, 2), a row per sample, a column per foot of :data:`SIDES` (> 0.5: down)."""
    down = np.asarray(stance) > 0.5
    change = np.flatnonzero(np.any(down[1:] != down[:-1], axis=1)) + 1
    starts, ends = np.r_[0, change], np.r_[change, down.shape[0]] - 1
    return [(int(a), int(b), tuple(s for s, d in zip(SIDES, down[a]) if d))
            for a, b in zip(starts, ends)]


def phase_polygon(feet, sides, sole_corners):
    """Counter-clockwise support polygon (k, 2) of the soles of ``sides`` placed at ``feet``
    (:func:`feet_at`): the convex hull of their corners (``sole_corners``: per side, (m, 2 or
    3) in the ankle frame; the plan's feet keep the world's heading)."""
    corners = [np.asarray(sole_corners[s])[:, :2] + feet[s] for s in sides]
    return support_polygon(np.vstack(corners)) if corners else np.empty((0, 2))


def step_groups(phases):
    """Phases grouped per step: a group opens at each single-support phase (the first at the
    run's start) and holds the double support that follows."""
    groups = []
    for phase in phases:
        if not groups or len(phase[2]) == 1:
            groups.append([])
        groups[-1].append(phase)
    return groups


def sole_frame(points, rotation, position):
    """World ``points`` (N, 2) in the sole frame of a foot at ``rotation`` (N, 3, 3) and
    ``position`` (N, 3): turned by minus the foot's heading about its ankle's ground point."""
    heading = np.arctan2(rotation[:, 1, 0], rotation[:, 0, 0])
    d = np.asarray(points, float) - position[:, :2]
    c, s = np.cos(heading), np.sin(heading)
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])


def _title(result):
    status = f"fell at {result.fall_time:.2f} s" if result.fell else "no fall"
    return f"nao/{result.metadata.get('controller')}/{result.metadata.get('scenario')}: {status}"


def zmp_support_figure(result, path, columns=7, footsteps=None):
    """The ZMP per step in its support polygons (module doc), saved to ``path``; returns
    ``(path, [(group's polygons, ZMP margins)])``: per panel, the drawn polygons and the
    measured ZMP's signed margins (m) in its phase's polygon."""
    footsteps = planned_footsteps(result) if footsteps is None else footsteps
    corners = {s: result_robot(result)[0].sole_corners[f] for s, f in zip(SIDES, result.feet)}
    end = np.searchsorted(result.time, result.fall_time, "right") if result.fell else None
    groups = step_groups(support_phases(result.stance[:end]))
    columns = max(1, min(columns, len(groups)))
    rows = -(-len(groups) // columns)
    fig, axes = subplots(rows, columns, figsize=(2.1 * columns, 2.3 * rows + 0.6),
                         squeeze=False)
    drawn, half = [], 0.0
    for group in groups:
        polygons, margins = [], []
        for first, last, sides in group:
            t = 0.5 * (result.time[first] + result.time[last])
            polygon = phase_polygon(feet_at(footsteps, t), sides, corners)
            zmp = result.zmp[first:last + 1]
            polygons.append(polygon)
            margins.append(np.array([stability_margin(z, polygon) if np.all(np.isfinite(z))
                                     else np.nan for z in zmp]))
        drawn.append((polygons, margins))
        points = np.vstack(polygons)
        half = max(half, float(np.max(np.ptp(points, axis=0))) / 2 + 0.01)
    for k, (ax, group, (polygons, margins)) in enumerate(zip(axes.flat, groups, drawn)):
        for (first, last, sides), polygon, margin in zip(group, polygons, margins):
            single = len(sides) == 1
            closed = np.vstack([polygon, polygon[:1]])
            ax.fill(closed[:, 0], closed[:, 1], color="C1" if single else "C0",
                    alpha=0.18 if single else 0.08)
            ax.plot(closed[:, 0], closed[:, 1], "C1-" if single else "C0-", lw=0.8)
            zmp = result.zmp[first:last + 1]
            ax.plot(zmp[:, 0], zmp[:, 1], "C3-" if single else "C2-", lw=0.8)
            out = margin < 0
            ax.plot(zmp[out, 0], zmp[out, 1], "kx", ms=3)
            plan = result.zmp_desired[first:last + 1]
            ax.plot(plan[:, 0], plan[:, 1], "k--", lw=0.8)
        centre = 0.5 * (np.min(np.vstack(polygons), axis=0) + np.max(np.vstack(polygons), axis=0))
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.xaxis.set_major_locator(MaxNLocator(3))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        inside = np.concatenate(margins)
        inside = inside[np.isfinite(inside)]
        share = f", {100 * np.mean(inside >= 0):.0f} % in" if inside.size else ""
        ax.set_title(f"{'start' if k == 0 else f'step {k}'}: {result.time[group[0][0]]:.2f}-"
                     f"{result.time[group[-1][1]]:.2f} s{share}", fontsize=7)
    for ax in list(axes.flat)[len(groups):]:
        ax.set_axis_off()
    fig.suptitle(f"{_title(result)}. Orange: single support (stance sole), blue: double "
                 "support (hull); red, green: measured ZMP in them (x: outside); dashed: "
                 "planned ZMP", fontsize=8)
    fixed_layout(fig, left=0.45, right=0.1, top=0.6, bottom=0.3, hgap=0.4, wgap=0.45)
    return save_figure(fig, path), drawn


def cop_sole_figure(result, path, inside=0.01, t_start=1.0):
    """Each foot's CoP in its sole frame over its planned single support (module doc), saved
    to ``path``; returns ``(path, {side: (N, 2) points drawn})``."""
    robot = result_robot(result)[0]
    cop = stance_cop(result, t_start)
    local = sole_frame(cop["cop"], cop["rotation"], cop["position"])
    fig, axes = subplots(1, 2, figsize=(8, 4.6), sharey=True)
    drawn = {}
    for ax, side, foot in zip(axes, SIDES, result.feet):
        hull = support_polygon(robot.sole_corners[foot][:, :2])
        low, high = hull.min(axis=0), hull.max(axis=0)
        for (a, b), style in (((low, high), "k-"), ((low + inside, high - inside), "k:")):
            ax.plot([a[0], b[0], b[0], a[0], a[0]], [a[1], a[1], b[1], b[1], a[1]], style,
                    lw=1.0)
        mine = np.array([f == foot for f in cop["feet"]], dtype=bool)
        points, margin = local[mine], cop["margin"][mine]
        ok = margin >= inside
        ax.plot(points[ok, 0], points[ok, 1], "C2.", ms=2)
        ax.plot(points[~ok, 0], points[~ok, 1], "C3.", ms=2)
        drawn[side] = points
        share = f"{100 * np.mean(ok):.1f} %" if ok.size else "-"
        ax.set_title(f"{side} sole: {share} of its single support >= {1e3 * inside:g} mm "
                     "inside", fontsize=8)
        ax.set_xlabel("x, sole frame (m)")
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("y, sole frame (m)")
    fig.suptitle(f"{_title(result)}: CoP in single support from {t_start:g} s (solid: contact "
                 "hull, dotted: the margin; red: short of it)", fontsize=8)
    fixed_layout(fig, left=0.75, right=0.15, top=0.6, bottom=0.55, wgap=0.3)
    return save_figure(fig, path), drawn
