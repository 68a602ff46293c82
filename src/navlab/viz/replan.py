"""Animated GIF of a re-planning session (``navlab replan --gif``).

One frame per step, on one matplotlib figure drawn once (only the data change from
frame to frame, so long sessions on large maps stay quick): obstacles dark, the cells
this re-plan expanded light blue, cells blocked in this step magenta and freed light
green, unknown cells of the map grey (mid grey where planned as blocked, light where
free), the path an orange line, the robot a green circle and the goal a red star. The
axes are in cells (metres for a map with a resolution and no origin yaw), a legend
below names every colour in view, and the title counts the steps and says what
changed: ``step 1 of 2: 32 cells blocked``, then the cost and the expansions beside
A*'s from scratch.

Frames show a view of the map (:mod:`navlab.viz.view`): by default the known region
with every position, path and changed cell of the session, plus a margin.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.viz._layout import fit_legend, font_pt, unknown_handles, wrap_text
from navlab.viz.plot import GOAL_COLOR, PATH_COLOR, START_COLOR
from navlab.viz.view import View, view_box

__all__ = ["replay_frames", "write_replay_gif"]

_FREE = (247, 247, 247)
_OBST = (38, 38, 38)
_EXPANDED = (158, 202, 225)
_BLOCKED = (197, 27, 125)
_FREED = (166, 219, 160)
_UNKNOWN_BLOCKED = (163, 163, 163)
_UNKNOWN_FREE = (214, 214, 214)
#: Default frame width (inches, at 100 dpi: 640 pixels).
_WIDTH = 6.4
_DPI = 100.0


def _hex(rgb: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def _session_view(steps: Sequence[Any], grid: GridMap | None, view: str | View) -> View | None:
    if isinstance(view, View):
        return view
    if not steps:
        return None
    occ = steps[0].occupancy
    base = grid if grid is not None else GridMap.from_occupancy(occ)
    pts: list[Any] = []
    for st in steps:
        pts += [st.position, st.result.goal]
        if st.result.found:
            pts.append(st.result.path)
        if st.blocked:
            pts.append(np.asarray(st.blocked))
        if st.freed:
            pts.append(np.asarray(st.freed))
    return view_box(base, view, points=pts)


def _cells_image(st: Any, unknown: NDArray[np.bool_] | None) -> NDArray[np.uint8]:
    """The step's map as RGB cells: obstacles, unknown, expanded, blocked and freed."""
    occ = st.occupancy
    h, w = occ.shape
    img = np.empty((h, w, 3), dtype=np.uint8)
    img[:] = _FREE
    img[occ] = _OBST
    if unknown is not None:
        img[unknown & occ] = _UNKNOWN_BLOCKED
        img[unknown & ~occ] = _UNKNOWN_FREE
    r = st.result
    if r.expansion_order is not None and len(r.expansion_order):
        e = r.expansion_order
        img[e[:, 1], e[:, 0]] = _EXPANDED
    for cells, colour in ((st.blocked, _BLOCKED), (st.freed, _FREED)):
        for x, y in cells:
            img[y, x] = colour
    return img


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _title(st: Any, last: int) -> str:
    """``step 1 of 2: 32 cells blocked`` and a line with the cost and the expansions."""
    r = st.result
    if st.step == 0:
        head = f"step 0 of {last}: the first plan"
    else:
        what = []
        if st.blocked:
            what.append(_plural(len(st.blocked), "cell") + " blocked")
        if st.freed:
            n = len(st.freed)
            what.append(f"{n} freed" if what else _plural(n, "cell") + " freed")
        head = f"step {st.step} of {last}: " + (", ".join(what) if what else "no cell changed")
    cost = f"cost {r.cost:.2f}" if r.found else "no path"
    body = f"{cost}, {_plural(int(r.expanded), 'cell')} expanded"
    if st.astar is not None:
        body += f" (A* from scratch: {st.astar.expanded})"
    return f"{head}\n{body}"


class _ReplayFigure:
    """The GIF's figure: ``draw(i)`` shows step ``i``; every frame has the same layout."""

    def __init__(self, steps: Sequence[Any], *, grid: GridMap | None, view: str | View,
                 width: float = _WIDTH, dpi: float = _DPI) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        self.steps = list(steps)
        if not self.steps:
            raise InvalidOption("a replay GIF needs at least one step")
        v = _session_view(self.steps, grid, view)
        assert v is not None
        self.view = v
        self.grid = grid
        self.unknown = grid.unknown if grid is not None else None
        self.metres = bool(grid is not None and grid.resolution is not None
                           and grid.origin[2] == 0.0)
        extent = v.world_extent(grid) if self.metres and grid is not None else v.cell_extent
        self.extent = extent
        aspect = min(max(v.height / v.width, 0.35), 1.6)
        fig = Figure(figsize=(width, width), dpi=dpi, layout="constrained")
        line = 1.3 * font_pt(fig) / 72.0
        fig.set_size_inches(width, (width - 4.0 * line) * aspect + 6.0 * line)
        self.fig = fig
        self.canvas = FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        self.ax = ax
        first = _cells_image(self.steps[0], self.unknown)[v.slices]
        big = max(v.width, v.height) > 256
        self.image = ax.imshow(first, origin="upper", extent=extent,
                               interpolation="antialiased" if big else "nearest")
        (self.path,) = ax.plot([], [], color=PATH_COLOR, lw=2.2, solid_capstyle="round",
                               zorder=3)
        (self.robot,) = ax.plot([], [], ls="none", marker="o", ms=9, color=START_COLOR,
                                mec="black", mew=0.8, zorder=5, clip_on=False)
        (self.goal,) = ax.plot([], [], ls="none", marker="*", ms=14, color=GOAL_COLOR,
                               mec="black", mew=0.8, zorder=5, clip_on=False)
        # (in cells the extent's "bottom" is the last row: y grows down, as in the file)
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_aspect("equal")
        unit = "m" if self.metres else "cells"
        fs = font_pt(fig)
        ax.set_xlabel(f"x ({unit})", fontsize=fs)
        ax.set_ylabel(f"y ({unit})", fontsize=fs)
        ax.tick_params(labelsize=fs)
        # titles wrapped to the figure, all as many lines as the longest (a fixed layout)
        last = self.steps[-1].step
        probe = ax.set_title("", fontsize=font_pt(fig, 11))
        texts = []
        for st in self.steps:
            probe.set_text(_title(st, last))
            wrap_text(fig, probe, fig.bbox.width * 0.94)
            texts.append(probe.get_text())
        most = max(t.count("\n") for t in texts)
        self.titles = ["\n" * (most - t.count("\n")) + t for t in texts]
        ax.set_title(self.titles[0], fontsize=font_pt(fig, 11))
        fit_legend(fig, self._handles(), fontsize=fs, max_ncols=4)
        self._show(0)  # (the layout measures the markers: never empty lines)
        self.canvas.draw()
        fig.set_layout_engine("none")  # the first frame's layout holds for all

    def _handles(self) -> list[Artist]:
        v = self.view
        sl = v.slices
        out: list[Artist] = []
        occ_any = any(st.occupancy[sl].any() for st in self.steps)
        if occ_any:
            out.append(Patch(color=_hex(_OBST), label="obstacle"))
        if self.grid is not None:
            mask = np.zeros(self.grid.shape, dtype=bool)
            mask[sl] = True
            out += unknown_handles(self.grid, mask)
        if any(st.result.expansion_order is not None and len(st.result.expansion_order)
               for st in self.steps):
            out.append(Patch(color=_hex(_EXPANDED), label="expanded by this re-plan"))
        if any(st.blocked for st in self.steps):
            out.append(Patch(color=_hex(_BLOCKED), label="blocked in this step"))
        if any(st.freed for st in self.steps):
            out.append(Patch(color=_hex(_FREED), label="freed in this step"))
        if any(st.result.found for st in self.steps):
            out.append(Line2D([], [], color=PATH_COLOR, lw=2.2, label="path"))
        out += [
            Line2D([], [], ls="none", marker="o", ms=9, color=START_COLOR, mec="black",
                   mew=0.8, label="robot"),
            Line2D([], [], ls="none", marker="*", ms=13, color=GOAL_COLOR, mec="black",
                   mew=0.8, label="goal"),
        ]
        return out

    def _xy(self, cells: Any) -> NDArray[np.float64]:
        pts = np.asarray(cells, dtype=np.float64).reshape(-1, 2)
        if self.metres and self.grid is not None:
            return self.grid.cell_to_world(pts)
        return pts

    def draw(self, i: int) -> NDArray[np.uint8]:
        """Show step ``i`` and return the frame (RGB ``uint8``, ``[row, col, 3]``)."""
        self._show(i)
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

    def _show(self, i: int) -> None:
        st = self.steps[i]
        self.image.set_data(_cells_image(st, self.unknown)[self.view.slices])
        r = st.result
        if r.found and len(r.path):
            p = self._xy(r.path)
            self.path.set_data(p[:, 0], p[:, 1])
        else:
            self.path.set_data([], [])
        q = self._xy(st.position)
        self.robot.set_data(q[:, 0], q[:, 1])
        g = self._xy(r.goal)
        self.goal.set_data(g[:, 0], g[:, 1])
        self.ax.title.set_text(self.titles[i])


def replay_frames(steps: Sequence[Any], *, grid: GridMap | None = None,
                  view: str | View = "known") -> list[NDArray[np.uint8]]:
    """RGB frames (``uint8``, ``[row, col, 3]``) of :func:`~navlab.planners.incremental.replay.replay`'s steps.

    ``grid`` (the map replayed on) gives the unknown cells, the known region and the
    resolution (axes in metres when it has one and no origin yaw, else in cells);
    ``view`` frames a part of the map (:func:`navlab.viz.view.view_box`), the same in
    every frame. All frames have the same size (640 pixels wide).
    """  # noqa: E501
    if not steps:
        return []
    fig = _ReplayFigure(steps, grid=grid, view=view)
    return [fig.draw(i) for i in range(len(fig.steps))]


def write_replay_gif(steps: Sequence[Any], path: str | os.PathLike[str], *,
                     ms_per_frame: int = 700, grid: GridMap | None = None,
                     view: str | View = "known") -> Path:
    """Write the session as an animated GIF (atomically) and return its path.

    ``grid`` and ``view`` as in :func:`replay_frames`.
    """
    from PIL import Image

    p = Path(path)
    if p.suffix.lower() != ".gif":
        raise InvalidOption(f"--gif {p}: use a .gif file name")
    frames = [Image.fromarray(f) for f in replay_frames(steps, grid=grid, view=view)]
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + ".tmp.gif")
    frames[0].save(tmp, save_all=True, append_images=frames[1:], duration=ms_per_frame,
                   loop=0)
    os.replace(tmp, p)
    return p
