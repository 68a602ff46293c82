"""Pictures of robot plans: C-space, safety costs and paths, side by side, in metres.

Each panel shows one :class:`~navlab.cspace.RobotPlan`: obstacles dark, the band the
robot's radius rules out (inflated cells) in red, the safety cost of the free cells as
a light orange tint, the planned path of cells as a thin line, the post-processed
waypoints (if given) as a thick line with dots, and the robot's footprint at the
path's tightest point with a dashed line to the obstacle it is closest to. Unknown
cells (grey in a ROS PGM) keep their own shade, mid grey where they were planned as
blocked, light grey where free, with a legend entry saying which. Maps with a
resolution and no origin yaw are drawn in world metres, others in cells.

Each panel frames a view of the map (:mod:`navlab.viz.view`): by default the known
region with the start, goal and path, plus a margin.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.viz._layout import (
    DOCS_WIDTH_PX,
    MIN_TEXT_PT,
    fit_legend,
    fit_titles,
    font_pt,
    unknown_colors,
    unknown_handles,
)
from navlab.viz.plot import (
    FREE_COLOR,
    GOAL_COLOR,
    OBSTACLE_COLOR,
    START_COLOR,
    save_figure,
)
from navlab.viz.view import View, view_box

if TYPE_CHECKING:  # pragma: no cover
    from navlab.path.postprocess import ProcessedPath
    from navlab.planners.objectives import RobotPlan

__all__ = ["OBJECTIVE_COLORS", "plot_robot_plans"]

#: Line colour per objective.
OBJECTIVE_COLORS = {"shortest": "#d62728", "balanced": "#9467bd", "safest": "#1f77b4"}
INFLATED_COLOR = "#f2a3a3"
NARROW_COLOR = "#f9d9d9"
_COST_RGB = np.array(to_rgba("#f39c3c")[:3])


def _frame(plan: RobotPlan, view: View) -> tuple[bool, tuple[float, float, float, float]]:
    """Whether to draw in metres, and the view's image extent (left, right, bottom, top)."""
    g = plan.space.grid
    if g.resolution is not None and g.origin[2] == 0.0:
        return True, view.world_extent(g)
    return False, view.cell_extent


def _plan_points(plan: RobotPlan, processed: ProcessedPath | None) -> list[Any]:
    pts: list[Any] = [plan.result.start, plan.result.goal]
    if plan.found:
        pts.append(plan.result.path)
    if processed is not None and len(processed.points):
        pts.append(processed.points)
    return pts


def _to_axes(plan: RobotPlan, pts: NDArray[np.float64], metres: bool) -> NDArray[np.float64]:
    if len(pts) == 0:
        return np.zeros((0, 2))
    return plan.space.grid.cell_to_world(pts) if metres else np.asarray(pts, dtype=float)


def _background(plan: RobotPlan, view: View | None = None) -> NDArray[np.float64]:
    space = plan.space
    grid = space.grid
    sl = view.slices if view is not None else (slice(None), slice(None))
    occupancy = grid.occupancy[sl]
    h, w = occupancy.shape
    rgba = np.empty((h, w, 4))
    rgba[...] = to_rgba(FREE_COLOR)
    if grid.resolution is not None:
        try:
            s = space.safety_cost(inflation_radius=plan.inflation_radius)
        except InvalidOption:
            s = None
        if s is not None:
            t = np.clip(s[sl], 0.0, 1.0)[..., None] * 0.85
            rgba[..., :3] = (1 - t) * rgba[..., :3] + t * _COST_RGB
    inflated = space.inflated.occupancy[sl]
    narrow = plan.planning_grid.occupancy[sl] & ~inflated
    rgba[narrow] = to_rgba(NARROW_COLOR)
    rgba[inflated] = to_rgba(INFLATED_COLOR)
    rgba[occupancy] = to_rgba(OBSTACLE_COLOR)
    if grid.unknown is not None:
        unk = grid.unknown[sl]
        rgba[unk] = unknown_colors(grid)[sl][unk]
    return rgba


def _fmt_m(v: float | None) -> str:
    return "-" if v is None or not np.isfinite(v) else f"{v:.2f} m"


def _draw(ax: Any, plan: RobotPlan, processed: ProcessedPath | None, title: str | None,
          view: View) -> None:
    from navlab.cspace.clearance import nearest_obstacle_points
    from navlab.path.metrics import clearance_profile

    metres, extent = _frame(plan, view)
    ax.imshow(_background(plan, view), origin="upper", extent=extent,
              interpolation="nearest" if max(view.width, view.height) <= 400 else "antialiased")
    color = OBJECTIVE_COLORS.get(plan.objective, "#ff7f0e")
    space = plan.space
    if plan.found:
        raw = _to_axes(plan, plan.result.path.astype(float), metres)
        ax.plot(raw[:, 0], raw[:, 1], color=color, lw=1.2, alpha=0.55 if processed else 1.0,
                ls="--" if processed else "-", zorder=3)
    if processed is not None and len(processed.points):
        pts = _to_axes(plan, processed.points, metres)
        ax.plot(pts[:, 0], pts[:, 1], color=color, lw=2.4, marker="o", ms=3.2, zorder=4)
    shown = processed.points if processed is not None else (
        plan.result.path.astype(float) if plan.found else np.zeros((0, 2)))
    if len(shown):
        cells, _, values = clearance_profile(shown, space.clearance_cells)
        k = int(np.argmin(values))
        cell = cells[k]
        centre = _to_axes(plan, cell[None].astype(float), metres)[0]
        near = nearest_obstacle_points(space.grid, cell[None], edge_is_wall=space.edge_is_wall)
        scale = space.grid.resolution if metres and space.grid.resolution else 1.0
        ax.add_patch(Circle(tuple(centre), space.radius_cells * scale, fill=False,
                            ec="black", lw=1.0, zorder=5))
        if np.all(np.isfinite(near)):
            q = _to_axes(plan, near, metres)[0]
            ax.plot([centre[0], q[0]], [centre[1], q[1]], color="black", lw=0.9, ls=":",
                    zorder=5)
    s_xy = _to_axes(plan, np.array([plan.result.start], float), metres)[0]
    g_xy = _to_axes(plan, np.array([plan.result.goal], float), metres)[0]
    ax.plot(*s_xy, marker="o", ms=9, color=START_COLOR, mec="black", mew=0.8, zorder=6,
            ls="none")
    ax.plot(*g_xy, marker="*", ms=14, color=GOAL_COLOR, mec="black", mew=0.8, zorder=6,
            ls="none")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(min(extent[2], extent[3]), max(extent[2], extent[3]))
    if not metres:
        ax.invert_yaxis()
    ax.set_aspect("equal")
    unit = "m" if metres else "cells"
    ax.set_xlabel(f"x ({unit})", fontsize=font_pt(ax))
    ax.set_ylabel(f"y ({unit})", fontsize=font_pt(ax))
    ax.tick_params(labelsize=font_pt(ax))
    if title is None:
        m = processed.metrics if processed is not None else plan.metrics
        if m is None:
            title = f"{plan.objective}: {plan.result.status.value.replace('_', ' ')}"
        else:
            title = (f"{plan.objective}: {_fmt_m(m.length_m)} long\n"
                     f"clearance min {_fmt_m(m.min_clearance_m)}, "
                     f"mean {_fmt_m(m.mean_clearance_m)}")
    ax.set_title(title, fontsize=font_pt(ax, 11))


def plot_robot_plans(
    plans: Sequence[RobotPlan],
    path: str | os.PathLike[str] | None = None,
    *,
    processed: Sequence[ProcessedPath | None] | None = None,
    titles: Sequence[str | None] | None = None,
    suptitle: str | None = None,
    panel_width: float = 4.0,
    dpi: float = 100.0,
    view: str | View = "known",
) -> Figure:
    """One panel per robot plan, side by side (e.g. the shortest and the safest path).

    Parameters
    ----------
    plans : sequence of RobotPlan
        From :func:`navlab.cspace.plan_robot`, usually on the same map.
    path : str or PathLike, optional
        Save there (atomically, format from the suffix).
    processed : sequence of ProcessedPath or None, optional
        Post-processed waypoints to draw over each plan (same order).
    titles : sequence of str, optional
        Panel titles; default the objective, length and clearance.
    suptitle : str, optional
        Figure title.
    panel_width : float
        Inches per panel (two panels at 100 dpi: 800 pixels, the docs' width).
    dpi : float
    view : {"known", "full", "path"} or View, default "known"
        The part of the map every panel frames (:func:`navlab.viz.view.view_box`, on
        the first plan's map): by default the known region and every plan's start,
        goal and path, plus a margin.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from navlab.core.grid import GridMap
    >>> from navlab.planners.objectives import plan_robot
    >>> occ = np.zeros((20, 20), bool); occ[8:12, 8:12] = True
    >>> grid = GridMap.from_occupancy(occ, resolution=0.1)
    >>> plans = [plan_robot(grid, (0, 19), (19, 0), radius=0.2, objective=o)
    ...          for o in ("shortest", "safest")]
    >>> fig = plot_robot_plans(plans)
    >>> len(fig.axes), fig.axes[0].get_title().splitlines()[0]
    (2, 'shortest: 3.16 m long')
    """
    plans = list(plans)
    if not plans:
        raise InvalidOption("plot_robot_plans needs at least one plan")
    procs = list(processed) if processed is not None else [None] * len(plans)
    heads = list(titles) if titles is not None else [None] * len(plans)
    if len(procs) != len(plans) or len(heads) != len(plans):
        raise InvalidOption("processed and titles must have one entry per plan")
    g = plans[0].space.grid
    pts: list[Any] = []
    for p, proc in zip(plans, procs, strict=True):
        pts += _plan_points(p, proc)
    v = view if isinstance(view, View) else view_box(g, view, points=pts)
    aspect = min(max(v.height / v.width, 0.35), 2.0)
    width = panel_width * len(plans)
    line = 1.3 * MIN_TEXT_PT * max(1.0, width * dpi / DOCS_WIDTH_PX) / 72.0
    # a panel: the map (less its y tick labels), a title of two lines, tick labels and
    # the x label; a suptitle of a line or two
    height = (panel_width - 3 * line) * aspect + 5.5 * line + (2.5 * line if suptitle else 0)
    fig = Figure(figsize=(width, height), dpi=dpi, layout="constrained")
    axes = fig.subplots(1, len(plans), squeeze=False)[0]
    for ax, plan, proc, head in zip(axes, plans, procs, heads, strict=True):
        _draw(ax, plan, proc, head, v)
    mask = np.zeros(g.shape, dtype=bool)
    mask[v.slices] = True
    handles: list[Artist] = [
        Patch(color=OBSTACLE_COLOR, label="obstacle"),
        *unknown_handles(g, mask),
        Patch(color=INFLATED_COLOR, label=f"inflated by the robot radius "
              f"({plans[0].space.radius:g} m)"),
        Patch(color=tuple(0.15 * np.array(to_rgba(FREE_COLOR)[:3]) + 0.85 * _COST_RGB),
              label="safety cost (darker = nearer)"),
    ]
    narrow = [p for p in plans
              if (p.planning_grid.occupancy & ~p.space.inflated.occupancy).any()]
    if narrow:
        b = narrow[0].bottleneck_m
        what = f" {b:.3g} m" if b is not None else ""
        handles.append(Patch(color=NARROW_COLOR,
                             label=f"avoided by safest: below its bottleneck{what}"))
    handles += [
        Line2D([], [], color="grey", lw=1.2, ls="--" if processed else "-",
               label="planned path (cells)"),
    ]
    if processed is not None:
        handles.append(Line2D([], [], color="grey", lw=2.4, marker="o", ms=3.2,
                              label="post-processed waypoints"))
    handles.append(Line2D([], [], color="black", lw=0.9, ls=":",
                          label="robot at its tightest point"))
    handles += [
        Line2D([], [], marker="o", ms=7, color=START_COLOR, mec="black", mew=0.8, ls="none",
               label="start"),
        Line2D([], [], marker="*", ms=10, color=GOAL_COLOR, mec="black", mew=0.8, ls="none",
               label="goal"),
    ]
    if suptitle:
        fig.suptitle(suptitle, fontsize=font_pt(fig, 11))
    fit_titles(fig, len(plans))
    fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=3)
    if path is not None:
        save_figure(fig, path)
    return fig
