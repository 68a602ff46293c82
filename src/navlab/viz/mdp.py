"""Pictures of value iteration: expected cost-to-go, policy arrows, executions.

:func:`plot_policy` draws the values (a colour map over free cells, obstacles dark)
with the greedy policy as arrows (every cell on small views, a regular subsample on
large ones) and, with a start, the most likely path. :func:`plot_execution` adds a
second panel with seeded Monte Carlo runs: A*'s path replayed open loop and the MDP
policy, in the same slipping world.

Both frame a view of the map (:mod:`navlab.viz.view`; by default the known region with
the goal, start and paths, plus a margin). Unknown cells keep their own shade: mid grey
where they were planned as blocked; where planned as free their values show through a
light grey veil. The legend sits below the panels, in as many columns as fit.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from navlab.core.grid import GridMap
from navlab.mdp.model import DIRECTIONS
from navlab.mdp.value_iteration import ValueIterationResult
from navlab.viz._layout import (
    UNKNOWN_FREE_COLOR,
    fit_legend,
    fit_titles,
    font_pt,
    unknown_colors,
    unknown_handles,
)
from navlab.viz.plot import GOAL_COLOR, OBSTACLE_COLOR, START_COLOR, draw_map, save_figure
from navlab.viz.view import View, view_box

__all__ = ["draw_values", "plot_execution", "plot_policy"]

_ARROW_COLOR = "#333333"
_MDP_COLOR = "#1f5fbf"
_ASTAR_COLOR = "#ff6a00"
_VEIL_ALPHA = 0.55


def _as_view(grid: GridMap, view: str | View, points: Sequence[Any]) -> View:
    return view if isinstance(view, View) else view_box(grid, view, points=points)


def draw_values(ax: Axes, vi: ValueIterationResult, *, arrows: bool = True,
                title: str | None = None, view: str | View = "known",
                points: Sequence[Any] = ()) -> Any:
    """Values as a colour map, obstacles dark, and (optionally) the policy's arrows.

    ``view`` frames a part of the map (:func:`navlab.viz.view.view_box`; the goal and
    ``points`` are always in it). Returns the values' image (for a colour bar).
    """
    grid = vi.mdp.grid
    v = _as_view(grid, view, [vi.mdp.goal, *points])
    sl = v.slices
    kw: dict[str, Any] = {"interpolation": "nearest", "origin": "upper",
                          "extent": v.cell_extent}
    draw_map(ax, grid, show_cost=False, view=v)
    im = ax.imshow(np.ma.masked_invalid(vi.values[sl]), cmap="viridis_r", **kw)
    layer = np.zeros((v.height, v.width, 4))
    known_obstacle = grid.occupancy if grid.unknown is None else grid.occupancy & ~grid.unknown
    layer[known_obstacle[sl]] = to_rgba(OBSTACLE_COLOR)
    if grid.unknown is not None:
        unk = unknown_colors(grid)[sl]
        blocked = (grid.unknown & grid.occupancy)[sl]
        layer[blocked] = unk[blocked]
        veil = (grid.unknown & ~grid.occupancy)[sl]
        layer[veil] = to_rgba(UNKNOWN_FREE_COLOR, _VEIL_ALPHA)
    ax.imshow(layer, **kw)
    if arrows:
        step = max(1, -(-max(v.height, v.width) // 25))  # about 25 arrows across
        ys, xs = np.mgrid[v.row0:v.row1:step, v.col0:v.col1:step]
        k = vi.policy[ys, xs]
        ok = k >= 0
        d = np.array(DIRECTIONS, dtype=float)[np.where(ok, k, 0)]
        ax.quiver(xs[ok], ys[ok], d[ok][:, 0], -d[ok][:, 1], color=_ARROW_COLOR,
                  angles="xy", scale_units="xy", scale=1.0 / (0.6 * step), width=0.003,
                  headwidth=3.5, headlength=3.5, headaxislength=3, pivot="middle")
    gx, gy = vi.mdp.goal
    ax.plot([gx], [gy], marker="*", color=GOAL_COLOR, markersize=12, markeredgecolor="white")
    if title:
        ax.set_title(title, fontsize=font_pt(ax, 11))
    return im


def _map_handles(grid: GridMap, v: View) -> list[Artist]:
    mask = np.zeros(grid.shape, dtype=bool)
    mask[v.slices] = True
    return [Patch(color=OBSTACLE_COLOR, label="obstacle"), *unknown_handles(grid, mask)]


def _marker_handles(start: bool) -> list[Artist]:
    out: list[Artist] = []
    if start:
        out.append(Line2D([], [], ls="none", marker="o", color=START_COLOR,
                          markeredgecolor="white", label="start"))
    out.append(Line2D([], [], ls="none", marker="*", markersize=10, color=GOAL_COLOR,
                      markeredgecolor="white", label="goal"))
    return out


def _colorbar(fig: Figure, im: Any, ax: Axes) -> None:
    cb = fig.colorbar(im, ax=ax, shrink=0.8)
    cb.set_label("expected cost-to-go", fontsize=font_pt(fig))
    cb.ax.tick_params(labelsize=font_pt(fig))


def _height(width: float, v: View, extra: float) -> float:
    aspect = min(max(v.height / v.width, 0.35), 1.6)
    return width * aspect + extra


def _policy_figure(vi: ValueIterationResult, *, start: tuple[int, int] | None = None,
                   likely: Any = None, title: str | None = None,
                   view: str | View = "known") -> Figure:
    m = vi.mdp
    pts: list[Any] = [m.goal]
    if start is not None:
        pts.append(start)
    if likely is not None and len(likely):
        pts.append(likely)
    v = _as_view(m.grid, view, pts)
    fig = Figure(figsize=(6.4, _height(5.0, v, 1.0)), dpi=100, layout="constrained")
    ax = fig.add_subplot()
    im = draw_values(ax, vi, view=v, title=title or (
        f"expected cost to the goal: slip {m.slip:g}, collision cost {m.collision_cost:g}"))
    _colorbar(fig, im, ax)
    handles = _map_handles(m.grid, v)
    handles.append(Line2D([], [], color=_ARROW_COLOR, lw=0, marker=r"$\rightarrow$",
                          markersize=9, label="policy: the move to aim"))
    if start is not None:
        if likely is not None and len(likely) > 1:
            ax.plot(likely[:, 0], likely[:, 1], color=_MDP_COLOR, linewidth=2,
                    label="most likely path")
            handles.append(Line2D([], [], color=_MDP_COLOR, lw=2, label="most likely path"))
        ax.plot([start[0]], [start[1]], "o", color=START_COLOR, markeredgecolor="white")
    handles += _marker_handles(start is not None)
    fit_titles(fig)
    fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=3)
    return fig


def plot_policy(vi: ValueIterationResult, path: str | os.PathLike[str], *,
                start: tuple[int, int] | None = None, likely: Any = None,
                title: str | None = None, view: str | View = "known") -> Path:
    """Write values, policy arrows and (with ``start``) the most likely path to a file.

    ``view`` frames a part of the map (:mod:`navlab.viz.view`).
    """
    return save_figure(_policy_figure(vi, start=start, likely=likely, title=title,
                                      view=view), path)


def _execution_figure(cmp: Any, *, traces: int = 20, view: str | View = "known") -> Figure:
    m = cmp.mdp
    by = {s.name: s for s in cmp.stats}
    pts: list[Any] = [m.goal, cmp.start]
    if cmp.astar.found:
        pts.append(cmp.astar.path)
    for st in cmp.stats:
        pts += [tr for tr in st.traces[:traces] if len(tr)]
    v = _as_view(m.grid, view, pts)
    # 900 pixels wide: the docs show it at 800, its text 12.5 % larger to stay readable
    fig = Figure(figsize=(9.0, _height(3.6, v, 1.1)), dpi=100, layout="constrained")
    left, right = fig.subplots(1, 2)
    im = draw_values(left, cmp.optimal, view=v, title=(
        f"MDP values and policy (slip {m.slip:g}, collision {m.collision_cost:g})"))
    _colorbar(fig, im, left)
    handles = _map_handles(m.grid, v)
    handles.append(Line2D([], [], color=_ARROW_COLOR, lw=0, marker=r"$\rightarrow$",
                          markersize=9, label="policy: the move to aim"))
    if cmp.astar.found:
        left.plot(cmp.astar.path[:, 0], cmp.astar.path[:, 1], color=_ASTAR_COLOR,
                  linewidth=2)
        handles.append(Line2D([], [], color=_ASTAR_COLOR, lw=2, label="A* path"))
    draw_map(right, m.grid, show_cost=False, view=v)
    right.set_ylabel("")  # the left panel's says it
    for name, colour in (("astar-open-loop", _ASTAR_COLOR), ("mdp-policy", _MDP_COLOR)):
        st = by.get(name)
        if st is None:
            continue
        for tr in st.traces[:traces]:
            right.plot(tr[:, 0], tr[:, 1], color=colour, alpha=0.35, linewidth=1.2)
        handles.append(Line2D([], [], color=colour, alpha=0.6, lw=1.2, label=(
            f"{name}: {st.success_rate:.0%} arrive, mean cost {st.mean_cost:.1f}, "
            f"{st.mean_bumps:.2f} bumps")))
    sx, sy = cmp.start
    gx, gy = m.goal
    for ax in (left, right):
        ax.plot([sx], [sy], "o", color=START_COLOR, markeredgecolor="white", markersize=8)
        ax.plot([gx], [gy], marker="*", color=GOAL_COLOR, markersize=12,
                markeredgecolor="white")
    right.set_title(f"{traces} executions each, same seeded world", fontsize=font_pt(fig, 11))
    handles += _marker_handles(True)
    fit_titles(fig, 2)
    fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=2)
    return fig


def plot_execution(cmp: Any, path: str | os.PathLike[str], *, traces: int = 20,
                   view: str | View = "known") -> Path:
    """Two panels: the MDP's values and arrows; then A* open loop vs the policy, executed.

    ``view`` frames a part of the map (:mod:`navlab.viz.view`), the same in both panels.
    """
    return save_figure(_execution_figure(cmp, traces=traces, view=view), path)
