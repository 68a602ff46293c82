"""Pictures of maps and plan results, built on matplotlib's object API.

Every function here only *reads* a :class:`~navlab.core.grid.GridMap` and
:class:`~navlab.core.result.PlanResult` objects; planners never plot. Figures are
made with :class:`matplotlib.figure.Figure` directly, so no GUI backend is needed and
no pyplot state leaks between calls.

Drawing conventions:

* Axes are in cell units with pixel centres at integer coordinates, ``(0, 0)`` the
  top-left cell (``imshow(origin="upper")``), so the picture looks like the map file.
* Obstacles are dark, free cells light, a cost layer is a light tint on free cells.
  Unknown cells (``grid.unknown``, grey in a ROS PGM) have their own shade: mid grey
  where they were planned as blocked (``--unknown blocked``), light grey where they
  were planned as free; the legend names which.
* A picture frames a *view* of the map (:mod:`navlab.viz.view`): by default the known
  region (free and occupied cells) with the start, goal and path, plus a margin;
  ``view="path"`` frames the path, ``view="full"`` the whole map.
* Every figure's legend sits below its panels in as many columns as fit the figure's
  width, and titles wrap to their panel, so nothing is cut at the figure's edges.
* Expanded cells are shaded by expansion order (light = early, dark = late) as one
  RGBA overlay image, never one patch per cell, so 1024x1024 maps draw quickly.
* The path is a line through cell centres (any-angle, sampling and roadmap planners:
  through their waypoints, which may be fractional); the start is a green circle and
  the goal a red star.
* A tree or roadmap that a planner kept (``result.roadmap``, with ``record=True``) is
  drawn as thin grey segments under the path, in one line collection; a potential
  field's trail is drawn the same way, with a cross where it stalled.
* An (x, y, theta) result (``result.poses``, e.g. ``hybrid-astar``) shows its robot:
  the footprint's outline (``result.options["footprint"]``) at poses along the path,
  faint, about one footprint length (at least 2 cells) apart along it, always at the
  first and last pose and at every cusp, the start's outline green and the goal's red;
  a heading arrow at the start and the goal; the parts driven forward solid in the
  path colour, those in reverse dashed purple, a white diamond at each cusp. A point
  footprint (``disc:0``) gets the arrows only. A pose search that found nothing still
  shows the start's (and a goal with a heading's) footprint and arrow.
"""

from __future__ import annotations

import math
import os
import secrets
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import colormaps
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap, Normalize, to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Patch, Polygon
from matplotlib.ticker import MaxNLocator
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.result import PlanResult
from navlab.geometry.footprint import Footprint
from navlab.viz._layout import (
    DOCS_WIDTH_PX,
    MIN_TEXT_PT,
    UNKNOWN_BLOCKED_COLOR,
    fit_legend,
    fit_titles,
    font_pt,
    unknown_colors,
    unknown_handles,
)
from navlab.viz.view import View, view_box

__all__ = [
    "EXPANSION_CMAP",
    "PATH_COLOR",
    "draw_map",
    "draw_result",
    "expansion_image",
    "outline_indices",
    "outline_spacing",
    "plot_comparison",
    "plot_result",
    "save_figure",
]

#: Default colour of the path line.
PATH_COLOR = "#ff6a00"
#: Colours of the map layers.
FREE_COLOR = "#f7f7f7"
OBSTACLE_COLOR = "#262626"
UNKNOWN_COLOR = UNKNOWN_BLOCKED_COLOR
START_COLOR = "#1a9e3a"
GOAL_COLOR = "#e41a1c"
GRID_LINE_COLOR = "#c8c8c8"
ROADMAP_COLOR = "#5b7fa6"
#: Width and opacity of a tree's or roadmap's edges.
ROADMAP_LW = 0.3
ROADMAP_ALPHA = 0.25
#: Sequential colormap for expansion order and the part of it used (early, late).
EXPANSION_CMAP = "Blues"
_EXPANSION_RANGE = (0.18, 0.95)
_EXPANSION_ALPHA = 0.75
#: Light colormap for the cost layer and the part of it used (cheapest, dearest).
_COST_CMAP = "YlOrBr"
_COST_RANGE = (0.0, 0.28)
#: Maps up to this many cells a side get a cell grid and path markers.
_SMALL = 40
#: (x, y, theta) results: the footprints' outlines, the reverse parts, the cusps.
FOOTPRINT_COLOR = "#2f4a6b"
REVERSE_COLOR = "#8e3ab0"
CUSP_COLOR = "#ffffff"
#: Opacity of the outlines along the path (face, edge) and of the start's and goal's.
_FOOTPRINT_ALPHA = (0.07, 0.45)
_END_FOOTPRINT_ALPHA = (0.22, 0.95)
#: Outlines along the path are at least this far apart (cells), and at most this many.
_MIN_OUTLINE_SPACING = 2.0
_MAX_OUTLINES = 50
#: Legend labels of the pose pictures.
FORWARD_LABEL = "path, forward"
REVERSE_LABEL = "path, reverse"
CUSP_LABEL = "cusp (forward ⇄ reverse)"
FOOTPRINT_LABEL = "footprint (start, goal bold)"
HEADING_LABEL = "heading at start, goal"


# --------------------------------------------------------------------- helpers
def _as_cells(cells: ArrayLike | None, what: str) -> NDArray[np.int64]:
    """Cells as an int64 ``(n, 2)`` array (empty for ``None``)."""
    if cells is None:
        return np.zeros((0, 2), dtype=np.int64)
    a = np.asarray(cells)
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidOption(f"{what} must be an array of (x, y) cells, shape (n, 2); got {a.shape}")
    return a.astype(np.int64, copy=False)


def _as_points(points: ArrayLike | None, what: str) -> NDArray[np.float64]:
    """Points (cells or fractional waypoints) as a float ``(n, 2)`` array."""
    if points is None:
        return np.zeros((0, 2))
    a = np.asarray(points, dtype=np.float64)
    if a.size == 0:
        return np.zeros((0, 2))
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidOption(f"{what} must be an array of (x, y) points, shape (n, 2); "
                            f"got {a.shape}")
    return a


def _is_small(grid: GridMap | View) -> bool:
    return max(grid.width, grid.height) <= _SMALL


def _as_view(grid: GridMap, view: str | View, points: Sequence[Any] = ()) -> View:
    return view if isinstance(view, View) else view_box(grid, view, points=points)


def _result_points(results: Sequence[PlanResult]) -> list[Any]:
    pts: list[Any] = []
    for r in results:
        pts += [r.start, r.goal]
        if r.found:
            pts.append(r.path)
        stall = (r.stats or {}).get("stall_at")
        if stall is not None:
            pts.append(stall)
        parts = _pose_parts(r)
        if parts is not None and parts.footprint is not None:
            # the outlines drawn stay in view (a car's nose reaches past its pose point)
            pts += [parts.footprint.outline(q) for q in parts.outline_poses()]
    return pts


# --------------------------------------------------------------------- poses
@dataclass(frozen=True)
class _PoseParts:
    """What a picture draws of an (x, y, theta) result.

    ``footprint`` is ``None`` for a point (``disc:0``); ``poses`` and ``directions``
    are empty when nothing was found (the start and goal poses then come from the
    options; the goal's is ``None`` when it takes any heading).
    """

    footprint: Footprint | None
    poses: NDArray[np.float64]
    directions: NDArray[np.int8]
    cusps: tuple[int, ...]
    start: NDArray[np.float64] | None
    goal: NDArray[np.float64] | None
    outlines: tuple[int, ...]

    def outline_poses(self) -> list[NDArray[np.float64]]:
        """The poses whose footprint is drawn (start and goal included)."""
        return [pose for pose, _ in self.outline_roles()]

    def outline_roles(self) -> list[tuple[NDArray[np.float64], str]]:
        """The poses whose footprint is drawn, each with ``"start"``, ``"goal"`` or ``""``."""
        if len(self.poses):
            last = len(self.poses) - 1
            return [(self.poses[i], "start" if i == 0 else "goal" if i == last else "")
                    for i in self.outlines]
        return [(p, role) for p, role in ((self.start, "start"), (self.goal, "goal"))
                if p is not None]

    def runs(self) -> list[tuple[int, int, int]]:
        """``(first, last, direction)`` of each part driven one way (cusps shared)."""
        n = len(self.poses)
        if n < 2:
            return []
        ends = [0, *self.cusps, n - 1]
        return [(a, b, int(self.directions[b])) for a, b in pairwise(ends) if b > a]


def _option_pose(value: Any) -> NDArray[np.float64] | None:
    try:
        x, y, th = value
        if th is None:
            return None
        return np.array([float(x), float(y), float(th)])
    except (TypeError, ValueError):
        return None


def outline_spacing(footprint: Footprint, arc_length: float = 0.0) -> float:
    """How far apart (cells, along the path) the footprints along a path are drawn.

    The footprint's length (its extent along the robot's ``x``; a disc's diameter), at
    least 2 cells, and at least ``arc_length / 50`` so a long path gets about 50.
    """
    if footprint.is_disc:
        extent = 2.0 * footprint.radius
    else:
        extent = float(np.ptp(footprint.vertices[:, 0]))
    return max(extent, _MIN_OUTLINE_SPACING, arc_length / _MAX_OUTLINES)


def outline_indices(poses: ArrayLike, cusps: Sequence[int], footprint: Footprint) -> list[int]:
    """Indices of the poses whose footprint a picture draws.

    The first and last pose and every cusp; between two of these, the part of the
    path is cut into ``k = max(1, round(L / spacing))`` equal lengths (``L`` its
    length, ``spacing`` from :func:`outline_spacing` for the whole path's length) and
    the pose nearest each cut is drawn too. Length here is how far the footprint
    moves: the step's length, or its turn times the footprint's circumscribed radius
    when that is more (a turn on the spot).

    Examples
    --------
    >>> import numpy as np
    >>> line = np.stack([np.arange(0, 12.5, 0.5), np.zeros(25), np.zeros(25)], axis=1)
    >>> outline_indices(line, [], Footprint.parse("rect:3,1"))  # 12 cells, 3 apart
    [0, 6, 12, 18, 24]
    >>> outline_indices(line, [10], Footprint.parse("rect:3,1"))  # 5 cells, then 7
    [0, 5, 10, 17, 24]
    """
    p = np.asarray(poses, dtype=np.float64)
    n = len(p)
    if n == 0:
        return []
    step = np.hypot(*np.diff(p[:, :2], axis=0).T)
    if not footprint.is_disc and n > 1:
        turn = np.abs(np.angle(np.exp(1j * np.diff(p[:, 2]))))
        step = np.maximum(step, turn * footprint.circumscribed_radius)
    s = np.concatenate([[0.0], np.cumsum(step)])
    spacing = outline_spacing(footprint, float(s[-1]))
    ends = sorted({0, n - 1, *(int(c) for c in cusps if 0 <= c < n)})
    out = set(ends)
    for a, b in pairwise(ends):
        length = float(s[b] - s[a])
        k = max(1, round(length / spacing))
        for j in range(1, k):
            target = s[a] + length * j / k
            out.add(a + int(np.argmin(np.abs(s[a:b + 1] - target))))
    return sorted(out)


def _pose_parts(result: PlanResult) -> _PoseParts | None:
    """The footprint, poses and cusps of an (x, y, theta) result; ``None`` for others."""
    opts = result.options or {}
    if result.poses is None and "start_pose" not in opts:
        return None
    footprint: Footprint | None = None
    spec = opts.get("footprint")
    if spec is not None:
        try:
            footprint = Footprint.parse(spec)
        except InvalidOption:
            footprint = None
    if footprint is not None and footprint.is_disc and footprint.radius <= 0:
        footprint = None  # a point: headings only
    if result.poses is not None and len(result.poses):
        poses = np.asarray(result.poses, dtype=np.float64)
        n = len(poses)
        if result.directions is not None and len(result.directions) == n:
            directions = np.asarray(result.directions, dtype=np.int8)
        else:
            directions = np.ones(n, dtype=np.int8)
        cusps = tuple(int(c) for c in result.cusps if 0 < c < n - 1)
        outlines = tuple(outline_indices(poses, cusps, footprint)) if footprint else ()
        return _PoseParts(footprint, poses, directions, cusps, poses[0], poses[-1], outlines)
    return _PoseParts(footprint, np.zeros((0, 3)), np.zeros(0, dtype=np.int8), (),
                      _option_pose(opts.get("start_pose")), _option_pose(opts.get("goal_pose")),
                      ())


def _heading_length(parts: _PoseParts, view: View) -> float:
    """Length (cells) of a heading arrow: past the footprint's nose, visible on the view."""
    nose = 0.0
    if parts.footprint is not None:
        fp = parts.footprint
        nose = fp.radius if fp.is_disc else float(max(fp.vertices[:, 0].max(), 0.0))
    return max(nose + 0.06 * max(view.width, view.height), 0.08 * max(view.width, view.height))


def _draw_poses(ax: Axes, parts: _PoseParts, view: View, *, path_color: str, found: bool,
                show_footprints: bool = True) -> None:
    """Footprints, forward and reverse parts, cusps and heading arrows of a pose result."""
    small = _is_small(view)
    if show_footprints and parts.footprint is not None:
        fp = parts.footprint
        for pose, end in parts.outline_roles():
            if not end:
                face, edge, lw, gid = (to_rgba(FOOTPRINT_COLOR, _FOOTPRINT_ALPHA[0]),
                                       to_rgba(FOOTPRINT_COLOR, _FOOTPRINT_ALPHA[1]), 0.8,
                                       "footprint")
            else:
                color = START_COLOR if end == "start" else GOAL_COLOR
                face, edge, lw, gid = (to_rgba(color, _END_FOOTPRINT_ALPHA[0]),
                                       to_rgba(color, _END_FOOTPRINT_ALPHA[1]), 1.6,
                                       f"footprint {end}")
            ax.add_patch(Polygon(fp.outline(pose), closed=True, facecolor=face, edgecolor=edge,
                                 linewidth=lw, zorder=2.6 if end else 2.5, gid=gid))
    if found and len(parts.poses) > 1:
        xy = parts.poses[:, :2]
        for a, b, direction in parts.runs():
            forward = direction >= 0
            ax.plot(xy[a:b + 1, 0], xy[a:b + 1, 1],
                    color=path_color if forward else REVERSE_COLOR,
                    linewidth=2.5 if small else 1.8,
                    linestyle="solid" if forward else "dashed",
                    solid_capstyle="round", solid_joinstyle="round", dash_capstyle="butt",
                    zorder=3, label=FORWARD_LABEL if forward else REVERSE_LABEL)
        if parts.cusps:
            c = xy[list(parts.cusps)]
            ax.plot(c[:, 0], c[:, 1], linestyle="none", marker="D", markersize=6.5,
                    color=CUSP_COLOR, markeredgecolor="black", markeredgewidth=1.0, zorder=3.6,
                    label=CUSP_LABEL)
    length = _heading_length(parts, view)
    for end_pose, color, gid in ((parts.start, START_COLOR, "heading start"),
                                 (parts.goal, GOAL_COLOR, "heading goal")):
        if end_pose is None:
            continue
        x, y, th = (float(v) for v in end_pose)
        tip = (x + length * math.cos(th), y - length * math.sin(th))  # y down the rows
        ax.add_patch(FancyArrowPatch((x, y), tip, arrowstyle="-|>", mutation_scale=14,
                                     linewidth=2.0, color=color, shrinkA=0, shrinkB=0,
                                     zorder=4.5, gid=gid, path_effects=None))


def _expansion_colors(alpha_blend: bool) -> NDArray[np.float64]:
    """256 RGBA colours of the expansion shading.

    With ``alpha_blend`` the colours are pre-composited over the free-cell colour,
    which is what the overlay looks like on a free cell (for colorbars).
    """
    lo, hi = _EXPANSION_RANGE
    rgba = np.asarray(colormaps[EXPANSION_CMAP](np.linspace(lo, hi, 256)), dtype=np.float64)
    if alpha_blend:
        bg = np.asarray(to_rgba(FREE_COLOR), dtype=np.float64)
        rgba[:, :3] = _EXPANSION_ALPHA * rgba[:, :3] + (1 - _EXPANSION_ALPHA) * bg[:3]
        rgba[:, 3] = 1.0
    else:
        rgba[:, 3] = _EXPANSION_ALPHA
    return rgba


def _expansion_mappable() -> ScalarMappable:
    """Return a mappable whose colours match the overlay on free cells (colorbars)."""
    cmap = ListedColormap(_expansion_colors(alpha_blend=True), name="navlab_expansion")
    return ScalarMappable(norm=Normalize(0.0, 1.0), cmap=cmap)


def _add_expansion_colorbar(fig: Figure, axes: Axes | list[Axes]) -> None:
    cbar = fig.colorbar(
        _expansion_mappable(), ax=axes, shrink=0.8, aspect=30, pad=0.02, ticks=[0.0, 1.0]
    )
    cbar.ax.set_yticklabels(["first", "last"])
    cbar.ax.tick_params(labelsize=font_pt(fig))
    cbar.set_label("expansion order", fontsize=font_pt(fig))


def _imshow_kw(grid: GridMap, view: View | None = None) -> dict[str, Any]:
    v = view if view is not None else view_box(grid, "full")
    kw: dict[str, Any] = {"origin": "upper", "extent": v.cell_extent}
    # Nearest keeps cells crisp when each cell is many pixels; large views keep the
    # default (anti-aliased) resampling so thin walls do not vanish when shrunk.
    if max(v.width, v.height) <= 256:
        kw["interpolation"] = "nearest"
    return kw


def _order_count(result: PlanResult) -> int:
    if result.expanded:
        return int(result.expanded)
    order = result.expansion_order
    return 0 if order is None else len(order)


def _default_title(result: PlanResult) -> str:
    expanded = _order_count(result)
    stats = result.stats or {}
    if result.found and result.poses is not None:
        k = len(result.cusps)
        return (f"{result.algorithm}: cost {result.cost:.2f}, {k} cusp{'' if k == 1 else 's'}, "
                f"{expanded} expanded")
    if not result.path_is_cells or "samples" in stats:
        extra = ""
        if "samples" in stats and "roadmap_nodes" in stats:
            # a roadmap of samples kept per map (PRM): "samples" counts this call's new
            # ones (0 when the roadmap was reused), the roadmap holds them all
            n, new = int(stats["roadmap_nodes"]), int(stats["samples"])
            extra = f", {n} samples"
            if new < n:
                extra += f" (roadmap reused, {new} new)" if new else " (roadmap reused)"
        elif "samples" in stats:
            extra = f", {stats['samples']} samples"
        elif "roadmap_nodes" in stats:
            extra = f", roadmap {stats['roadmap_nodes']} nodes"
        elif expanded:
            extra = f", {expanded} expanded"
        if result.found:
            return f"{result.algorithm}: cost {result.cost:.2f}, {result.steps} segments{extra}"
        return f"{result.algorithm}: {result.status.value.replace('_', ' ')}{extra}"
    if result.found:
        return (
            f"{result.algorithm}: cost {result.cost:.2f}, {result.steps} steps, {expanded} expanded"
        )
    return f"{result.algorithm}: {result.status.value.replace('_', ' ')}, {expanded} expanded"


def _panel_size(grid: GridMap | View, width: float) -> tuple[float, float]:
    """Inches of one map panel ``width`` wide, keeping the view's aspect (clamped)."""
    aspect = grid.height / grid.width
    aspect = min(max(aspect, 0.35), 2.0)
    return width, width * aspect


def _line_in(width_in: float, dpi: float) -> float:
    """Height in inches of a line of text in a figure ``width_in`` wide (see font_pt)."""
    return 1.25 * MIN_TEXT_PT * max(1.0, width_in * dpi / DOCS_WIDTH_PX) / 72.0


def _default_dpi(grid: GridMap | View) -> float:
    # Large views get more pixels so single-cell walls stay visible.
    return 100.0 if max(grid.width, grid.height) <= 256 else 150.0


# --------------------------------------------------------------------- images
def expansion_image(grid: GridMap, order: ArrayLike | None) -> NDArray[np.float64]:
    """Each expanded cell's normalised expansion rank, as an image.

    Parameters
    ----------
    grid : GridMap
        The map, for its shape.
    order : array_like of int, shape (k, 2), or None
        Cells ``(x, y)`` in the order they were expanded
        (:attr:`PlanResult.expansion_order`). A cell listed more than once (a
        bidirectional search expands some cells from both sides) keeps its first
        position.

    Returns
    -------
    ndarray of float, shape (H, W)
        Indexed ``[row, col]``: ``0`` for the first expanded cell, ``1`` for the last,
        evenly spaced ranks between (over distinct cells), ``NaN`` where nothing was
        expanded. A single expanded cell gets ``0``.

    Raises
    ------
    InvalidOption
        If ``order`` is not an ``(k, 2)`` array or names a cell off the map.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab.core.grid import GridMap
    >>> grid = GridMap.from_occupancy(np.zeros((2, 3), dtype=bool))
    >>> expansion_image(grid, [(0, 0), (1, 0), (0, 0), (2, 1)])
    array([[0. , 0.5, nan],
           [nan, nan, 1. ]])

    """
    img = np.full(grid.shape, np.nan, dtype=np.float64)
    cells = _as_cells(order, "expansion order")
    if len(cells) == 0:
        return img
    x, y = cells[:, 0], cells[:, 1]
    off = (x < 0) | (x >= grid.width) | (y < 0) | (y >= grid.height)
    if off.any():
        bx, by = cells[int(np.argmax(off))]
        raise InvalidOption(
            f"expansion order names cell {bx},{by}, off the {grid.width}x{grid.height} map"
        )
    flat = y * grid.width + x
    _, first = np.unique(flat, return_index=True)
    first.sort()  # positions of first occurrences, in expansion order
    n = len(first)
    ranks = np.arange(n, dtype=np.float64) / (n - 1) if n > 1 else np.zeros(1)
    img.reshape(-1)[flat[first]] = ranks
    return img


def _map_rgba(grid: GridMap, show_cost: bool, view: View | None = None) -> NDArray[np.float64]:
    """Return the map (the part in ``view``; all of it by default) as RGBA ``(h, w, 4)``."""
    sl = view.slices if view is not None else (slice(None), slice(None))
    occupancy = grid.occupancy[sl]
    h, w = occupancy.shape
    rgba = np.empty((h, w, 4), dtype=np.float64)
    rgba[...] = to_rgba(FREE_COLOR)
    free = ~occupancy
    if show_cost and grid.cost is not None:
        every = grid.cost
        anywhere = ~grid.occupancy & np.isfinite(every)
        c = every[sl]
        finite = free & np.isfinite(c)
        if finite.any():
            lo, hi = float(every[anywhere].min()), float(every[anywhere].max())
            if hi > lo:
                t = np.zeros((h, w))
                t[finite] = (c[finite] - lo) / (hi - lo)
                a, b = _COST_RANGE
                tinted = np.asarray(colormaps[_COST_CMAP](a + (b - a) * t[finite]))
                rgba[finite] = tinted
    rgba[occupancy] = to_rgba(OBSTACLE_COLOR)
    if grid.unknown is not None:
        unk = grid.unknown[sl]
        rgba[unk] = unknown_colors(grid)[sl][unk]
    return rgba


def _cost_shown(grid: GridMap, view: View) -> bool:
    if grid.cost is None:
        return False
    c = grid.cost
    ok = ~grid.occupancy & np.isfinite(c)
    if not ok.any() or float(c[ok].min()) == float(c[ok].max()):
        return False
    return bool(ok[view.slices].any())


def _legend_handles(grid: GridMap, results: Sequence[PlanResult], view: View, *,
                    show_cost: bool = True, show_roadmap: bool = True,
                    show_footprints: bool = True) -> list[Artist]:
    """Legend entries for what the panels show."""
    handles: list[Artist] = [Patch(color=OBSTACLE_COLOR, label="obstacle")]
    mask = np.zeros(grid.shape, dtype=bool)
    mask[view.slices] = True
    handles += unknown_handles(grid, mask)
    if show_cost and _cost_shown(grid, view):
        handles.append(Patch(color=colormaps[_COST_CMAP](_COST_RANGE[1]),
                             label="cell cost (darker = dearer)"))
    kinds = {r.roadmap.kind for r in results
             if show_roadmap and r.roadmap is not None and len(r.roadmap.edges)}
    if kinds - {"trail"}:
        name = " / ".join(sorted({"tree" if k == "trees" else k for k in kinds - {"trail"}}))
        handles.append(Line2D([], [], color=ROADMAP_COLOR, lw=0.8, alpha=0.6, marker=".",
                              markersize=5, markeredgewidth=0,
                              label=f"{name} kept by the planner"))
    if "trail" in kinds:
        handles.append(Line2D([], [], color=PATH_COLOR, lw=1.0, ls="dotted",
                              label="descent trail"))
    if any((r.stats or {}).get("stall_at") is not None for r in results):
        handles.append(Line2D([], [], ls="none", marker="X", markersize=8, color=GOAL_COLOR,
                              markeredgecolor="black", markeredgewidth=0.6,
                              label="local minimum"))
    parts = [(r, _pose_parts(r)) for r in results]
    posed = [(r, q) for r, q in parts if q is not None]
    if show_footprints and any(q.footprint is not None and q.outline_poses() for _, q in posed):
        handles.append(Patch(facecolor=to_rgba(FOOTPRINT_COLOR, 0.15),
                             edgecolor=to_rgba(FOOTPRINT_COLOR, 0.8), linewidth=0.8,
                             label=FOOTPRINT_LABEL))
    if any(r.found and q is None for r, q in parts):
        handles.append(Line2D([], [], color=PATH_COLOR, lw=2.0, label="path"))
    runs = [d for r, q in posed if r.found for _, _, d in q.runs()]
    if any(d >= 0 for d in runs):
        handles.append(Line2D([], [], color=PATH_COLOR, lw=2.0, label=FORWARD_LABEL))
    if any(d < 0 for d in runs):
        handles.append(Line2D([], [], color=REVERSE_COLOR, lw=2.0, ls="dashed",
                              label=REVERSE_LABEL))
    if any(r.found and q.cusps for r, q in posed):
        handles.append(Line2D([], [], ls="none", marker="D", markersize=6, color=CUSP_COLOR,
                              markeredgecolor="black", markeredgewidth=1.0, label=CUSP_LABEL))
    if any(q.start is not None or q.goal is not None for _, q in posed):
        handles.append(Line2D([], [], ls="none", marker=r"$\rightarrow$", markersize=12,
                              color=FOOTPRINT_COLOR, markeredgewidth=0, label=HEADING_LABEL))
    handles += [
        Line2D([], [], ls="none", marker="o", markersize=7, color=START_COLOR,
               markeredgecolor="black", markeredgewidth=0.8, label="start"),
        Line2D([], [], ls="none", marker="*", markersize=10, color=GOAL_COLOR,
               markeredgecolor="black", markeredgewidth=0.8, label="goal"),
    ]
    return handles


# --------------------------------------------------------------------- drawing
def draw_map(ax: Axes, grid: GridMap, *, show_cost: bool = True,
             view: str | View = "known", points: Sequence[Any] = ()) -> Axes:
    """Draw a map on ``ax``: obstacles dark, free cells light, unknown cells grey.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : GridMap
        The map.
    show_cost : bool, default True
        Tint free cells by the cost layer (light = cheap, darker = dear), if the map
        has one.
    view : {"known", "full", "path"} or View, default "known"
        The part of the map to draw (:func:`navlab.viz.view.view_box`): the known
        region (all of a map without unknown cells), the ``points``, or everything.
    points : sequence of array_like
        Points the view must include (start, goal, path), cell coordinates.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, in cell units with pixel centres at integer coordinates, equal
        aspect, ``(0, 0)`` top-left, limited to the view. Views of at most 40 cells a
        side get a faint cell grid. Unknown cells (``grid.unknown``) are mid grey
        where they are blocked, light grey where they are free.

    """
    v = _as_view(grid, view, points)
    ax.imshow(_map_rgba(grid, show_cost, v), **_imshow_kw(grid, v))
    left, right, bottom, top = v.cell_extent
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal")
    ax.xaxis.set_major_locator(MaxNLocator(nbins=8, integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=8, integer=True))
    ax.tick_params(labelsize=font_pt(ax), length=2, pad=1.5)
    # the ticks are cells: x the column, y the row (down), as everywhere in navlab
    ax.set_xlabel("x (cells)", fontsize=font_pt(ax))
    ax.set_ylabel("y (cells)", fontsize=font_pt(ax))
    if _is_small(v):
        ax.set_xticks(np.arange(left, right + 0.5, 1.0), minor=True)
        ax.set_yticks(np.arange(top, bottom + 0.5, 1.0), minor=True)
        ax.tick_params(which="minor", length=0)
        ax.grid(which="minor", color=GRID_LINE_COLOR, linewidth=0.5, alpha=0.6)
        ax.grid(which="major", visible=False)
        ax.set_axisbelow(False)
    return ax


def draw_result(
    ax: Axes,
    grid: GridMap,
    result: PlanResult,
    *,
    show_expanded: bool = True,
    title: str | None = None,
    path_color: str = PATH_COLOR,
    show_roadmap: bool = True,
    view: str | View = "known",
    show_footprints: bool = True,
) -> Axes:
    """Draw a map with one plan result on it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : GridMap
        The map the result was planned on.
    result : PlanResult
        What to draw: expanded cells (if recorded), the path (if found), the start
        and goal.
    show_expanded : bool, default True
        Shade expanded cells by expansion order (light = early, dark = late).
    title : str, optional
        Panel title; default like ``"astar: cost 23.56, 18 steps, 140 expanded"``,
        ``"hybrid-astar: cost 17.02, 2 cusps, 8 expanded"`` or
        ``"bfs: no path, 96 expanded"``.
    path_color : color, default :data:`PATH_COLOR`
        Colour of the path line (of the parts driven forward, for poses).
    show_roadmap : bool, default True
        Draw the tree, roadmap or trail the result kept (``result.roadmap``).
    view : {"known", "full", "path"} or View, default "known"
        The part of the map to frame (:func:`navlab.viz.view.view_box`); the start,
        goal and path are always in view.
    show_footprints : bool, default True
        For an (x, y, theta) result, draw the footprint's outline along the path
        (:func:`outline_indices`), at the start and at the goal; its heading arrows,
        the reverse parts (dashed) and the cusps are drawn either way.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    """
    v = _as_view(grid, view, _result_points([result]))
    draw_map(ax, grid, view=v)
    kw = _imshow_kw(grid, v)
    if show_expanded and result.expansion_order is not None and len(result.expansion_order):
        ranks = expansion_image(grid, result.expansion_order)[v.slices]
        done = ~np.isnan(ranks)
        if done.any():
            overlay = np.zeros((*ranks.shape, 4), dtype=np.float64)
            colors = _expansion_colors(alpha_blend=False)
            idx = np.rint(ranks[done] * (len(colors) - 1)).astype(np.intp)
            overlay[done] = colors[idx]
            ax.imshow(overlay, **kw)

    small = _is_small(v)
    rm = result.roadmap
    if show_roadmap and rm is not None and len(rm.edges):
        trail = rm.kind == "trail"
        # a tree or roadmap thin and light, so the path over it stays visible (fainter
        # as the edges pile up: a PRM* roadmap of 500 nodes has some 15000; a visibility
        # graph's few edges a little stronger)
        m = len(rm.edges)
        alpha = ROADMAP_ALPHA * min(2.0, max(0.25, (2000.0 / m) ** 0.5))
        lw = ROADMAP_LW * (2.0 if m <= 300 else 1.0)
        ax.add_collection(LineCollection(
            list(rm.segments()), colors=PATH_COLOR if trail else ROADMAP_COLOR,
            linewidths=1.0 if trail else lw, alpha=0.8 if trail else alpha,
            linestyles="dotted" if trail else "solid", zorder=2))
        if not trail and len(rm.nodes) <= 5000:
            ax.plot(rm.nodes[:, 0], rm.nodes[:, 1], linestyle="none", marker=".",
                    markersize=2.0, markeredgewidth=0, color=ROADMAP_COLOR, alpha=0.8,
                    zorder=2)
    stall = (result.stats or {}).get("stall_at")
    if stall is not None:
        ax.plot([stall[0]], [stall[1]], linestyle="none", marker="X", markersize=10,
                color=GOAL_COLOR, markeredgecolor="black", markeredgewidth=0.6, zorder=5,
                label="local minimum")
    path = _as_points(result.path, "path")
    parts = _pose_parts(result)
    if parts is not None:
        _draw_poses(ax, parts, v, path_color=path_color, found=result.found,
                    show_footprints=show_footprints)
    elif result.found and len(path):
        ax.plot(
            path[:, 0],
            path[:, 1],
            color=path_color,
            linewidth=2.5 if small else 1.6,
            solid_capstyle="round",
            solid_joinstyle="round",
            marker="o" if small else None,
            markersize=3.5,
            markerfacecolor=path_color,
            markeredgewidth=0,
            zorder=3,
            label="path",
        )
    sx, sy = result.start
    gx, gy = result.goal
    for (x, y), marker, size, color, label in (
        ((sx, sy), "o", 9, START_COLOR, "start"),
        ((gx, gy), "*", 14, GOAL_COLOR, "goal"),
    ):
        ax.plot(
            [x],
            [y],
            linestyle="none",
            marker=marker,
            markersize=size,
            color=color,
            markeredgecolor="black",
            markeredgewidth=0.8,
            zorder=4,
            clip_on=False,
            label=label,
        )
    # Markers near the border must not change the view.
    left, right, bottom, top = v.cell_extent
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_title(_default_title(result) if title is None else title, fontsize=font_pt(ax, 11))
    return ax


# --------------------------------------------------------------------- figures
def plot_result(
    grid: GridMap,
    result: PlanResult,
    path: str | os.PathLike[str] | None = None,
    *,
    figsize: tuple[float, float] | None = None,
    dpi: float | None = None,
    colorbar: bool = True,
    view: str | View = "known",
    legend: bool = True,
    **kw: Any,
) -> Figure:
    r"""One figure with one panel: the map and a plan result on it.

    Parameters
    ----------
    grid : GridMap
        The map.
    result : PlanResult
        The result to draw.
    path : str or PathLike, optional
        Save the figure there (format from the suffix, e.g. ``.png``), atomically,
        via :func:`save_figure`.
    figsize : (float, float), optional
        Inches; default sized from the view's aspect (and taller by the legend).
    dpi : float, optional
        Dots per inch; default 100, 150 for views over 256 cells a side.
    colorbar : bool, default True
        Add an "expansion order" colorbar when expanded cells are shaded.
    view : {"known", "full", "path"} or View, default "known"
        The part of the map to frame (:mod:`navlab.viz.view`).
    legend : bool, default True
        A legend below the panel: obstacles, unknown cells (and what they were
        planned as), cell costs, tree or roadmap, path, start, goal; for an (x, y,
        theta) result the footprint, the parts driven forward and in reverse, the
        cusps and the heading arrows, those drawn.
    **kw
        Passed to :func:`draw_result` (``show_expanded``, ``title``, ``path_color``,
        ``show_roadmap``, ``show_footprints``).

    Returns
    -------
    matplotlib.figure.Figure
        Not attached to any GUI; ``fig.savefig`` or :func:`save_figure` to write it.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from navlab.core.grid import GridMap
    >>> from navlab.core.result import PlanResult, PlanStatus
    >>> grid = GridMap.from_occupancy(np.zeros((4, 5), dtype=bool))
    >>> result = PlanResult("bfs", PlanStatus.FOUND, (0, 0), (3, 0),
    ...                     path=np.array([(0, 0), (1, 0), (2, 0), (3, 0)]), cost=3.0,
    ...                     expansion_order=np.array([(0, 0), (1, 0), (0, 1), (2, 0)]))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     fig = plot_result(grid, result, Path(d) / "bfs.png")
    ...     (Path(d) / "bfs.png").read_bytes()[:4]
    b'\x89PNG'
    >>> fig.axes[0].get_title()
    'bfs: cost 3.00, 3 steps, 4 expanded'

    """
    v = _as_view(grid, view, _result_points([result]))
    show_expanded = kw.get("show_expanded", True)
    shaded = show_expanded and result.expansion_order is not None and len(result.expansion_order)
    with_cbar = bool(colorbar and shaded)
    grow = figsize is None
    dpi = dpi or _default_dpi(v)
    if figsize is None:
        pw, ph = _panel_size(v, 6.0)
        w = pw + (1.3 if with_cbar else 0.5)
        # title (two lines), tick labels and axis label
        figsize = (w, ph + 5.0 * _line_in(w, dpi))
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    ax = fig.add_subplot()
    draw_result(ax, grid, result, view=v, **kw)
    if with_cbar:
        _add_expansion_colorbar(fig, ax)
    fit_titles(fig)
    if legend:
        handles = _legend_handles(grid, [result], v,
                                  show_roadmap=kw.get("show_roadmap", True),
                                  show_footprints=kw.get("show_footprints", True))
        if "path_color" in kw:
            for h in handles:
                if h.get_label() in ("path", FORWARD_LABEL) and isinstance(h, Line2D):
                    h.set_color(kw["path_color"])
        fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=4, grow=grow)
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_comparison(
    grid: GridMap,
    results: Sequence[PlanResult],
    path: str | os.PathLike[str] | None = None,
    *,
    ncols: int | None = None,
    suptitle: str | None = None,
    show_expanded: bool = True,
    figsize: tuple[float, float] | None = None,
    dpi: float | None = None,
    view: str | View = "known",
    legend: bool = True,
) -> Figure:
    """One figure, one panel per result on the same map, side by side.

    Parameters
    ----------
    grid : GridMap
        The map all results were planned on.
    results : sequence of PlanResult
        One panel each, in order, filling rows of ``ncols`` panels.
    path : str or PathLike, optional
        Save the figure there, atomically, via :func:`save_figure`.
    ncols : int, optional
        Panels per row; default ``min(len(results), 3)``.
    suptitle : str, optional
        Figure title; default the map's name and size and the query ``start → goal``
        (when all results share it).
    show_expanded : bool, default True
        Shade expanded cells by expansion order. When any panel is shaded, one
        figure-level "expansion order" colorbar explains the shading.
    figsize : (float, float), optional
        Inches; default sized from the view's aspect and the panel layout (and
        taller by the legend).
    dpi : float, optional
        Dots per inch; default 100, 150 for views over 256 cells a side.
    view : {"known", "full", "path"} or View, default "known"
        The part of the map every panel frames (the same for all; with ``"path"``,
        every result's path, start and goal).
    legend : bool, default True
        One legend below the panels for what they show.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig.axes`` holds the panels in order, then the colorbar axes if any.

    """
    results = list(results)
    if not results:
        raise InvalidOption("plot_comparison needs at least one result")
    n = len(results)
    if ncols is None:
        ncols = min(n, 3)
    if int(ncols) != ncols or ncols < 1:
        raise InvalidOption(f"ncols must be a positive integer, got {ncols!r}")
    ncols = min(int(ncols), n)
    nrows = -(-n // ncols)
    v = _as_view(grid, view, _result_points(results))
    shaded = show_expanded and any(
        r.expansion_order is not None and len(r.expansion_order) for r in results
    )
    grow = figsize is None
    if figsize is None:
        # panels of about 340 px: three in a row and the colour bar make about 1100 px,
        # which the docs show at 800 (the fonts grow by the ratio, see _layout.font_pt)
        pw = 3.4 if ncols <= 3 else 3.0
        w = ncols * pw + (1.3 if shaded else 0.5)
        line = _line_in(w, dpi or _default_dpi(v))
        # a row: its maps (as wide as the slot less the y tick labels), titles (two
        # lines), tick labels and axis label; the suptitle
        _, ph = _panel_size(v, pw - 2.5 * line)
        figsize = (w, nrows * (ph + 4.0 * line) + 1.5 * line)
    fig = Figure(figsize=figsize, dpi=dpi or _default_dpi(v), layout="constrained")
    grid_axes = fig.subplots(nrows, ncols, squeeze=False)
    panels: list[Axes] = []
    for i, ax in enumerate(grid_axes.ravel()):
        if i < n:
            draw_result(ax, grid, results[i], show_expanded=show_expanded, view=v)
            panels.append(ax)
        else:
            fig.delaxes(ax)
    if shaded:
        _add_expansion_colorbar(fig, panels)
    if suptitle is None:
        label = grid.name or "map"
        suptitle = f"{label} ({grid.width}x{grid.height}"
        if not v.is_full:
            suptitle += f"; shown: x {v.col0}-{v.col1 - 1}, y {v.row0}-{v.row1 - 1}"
        suptitle += ")"
        queries = {(tuple(r.start), tuple(r.goal)) for r in results}
        if len(queries) == 1:
            ((s, g),) = queries
            suptitle += f": ({s[0]}, {s[1]}) → ({g[0]}, {g[1]})"
    fig.suptitle(suptitle, fontsize=font_pt(fig, 12))
    # axis labels (cells) on the lowest panel of each column and the first of each row
    for i, ax in enumerate(panels):
        if i + ncols < n:
            ax.set_xlabel("")
        if i % ncols:
            ax.set_ylabel("")
    fit_titles(fig, ncols)
    if legend:
        fit_legend(fig, _legend_handles(grid, results, v), fontsize=font_pt(fig), max_ncols=6,
                   grow=grow)
    engine = fig.get_layout_engine()
    if engine is not None:
        # the constrained layout of equal-aspect panels over a legend settles in its
        # second pass: one here, so the one a save (or a draw) runs keeps the legend
        # off the x labels and the suptitle off the panels' titles
        engine.execute(fig)
    if path is not None:
        save_figure(fig, path)
    return fig


# --------------------------------------------------------------------- saving
def save_figure(fig: Figure, path: str | os.PathLike[str], *, dpi: float | None = None) -> Path:
    """Write a figure to a file, atomically.

    The figure is written to a temporary file in the same directory (same suffix)
    and moved over ``path`` with :func:`os.replace`, so an interrupted save never
    leaves a half-written file. Parent directories are created.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or PathLike
        Target file; the suffix picks the format (``.png``, ``.svg``, ``.pdf``, ...).
    dpi : float, optional
        Dots per inch; default the figure's own, so a PNG is
        ``fig.get_size_inches() * fig.dpi`` pixels.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InvalidOption
        If matplotlib cannot write the suffix's format.

    """
    target = Path(path)
    fmt = target.suffix[1:].lower()
    supported = fig.canvas.get_supported_filetypes()
    if fmt not in supported:
        known = ", ".join("." + k for k in sorted(supported))
        what = f"suffix {target.suffix!r}" if fmt else "no suffix"
        raise InvalidOption(f"cannot save figure to {target}: {what}; use one of {known}")
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.stem}.{secrets.token_hex(4)}.tmp{target.suffix}")
    # os.open with 0o666 honours the umask, like a normal file creation.
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=fig.dpi if dpi is None else dpi)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target
