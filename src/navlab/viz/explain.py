"""Pictures of a traced search, one per step (``navlab explain --out DIR / --gif FILE``).

Each frame shows the map (as :func:`navlab.viz.plot.draw_map` draws it), CLOSED
cells blue, OPEN cells yellow with the next node to expand outlined, the node just
taken orange, an arrow from every node the step generated (or updated, purple) to its
parent, and, where they fit at a readable size (10 pt at 800 pixels, on maps of up to
about 12 cells a side), ``g``, ``h`` and ``f`` written in the cells, one a line; the
last frame adds the path traced back through the parents.

The labels sit in the middle of their cells and the arrows in the margins between
them: an arrow to a neighbour is a short one across the edge (or the corner) the two
cells share, so it never crosses a label. Without labels the arrows run from centre to
centre.
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Patch, Rectangle

from navlab.core.errors import InvalidOption
from navlab.explain import Entry, Trace
from navlab.viz._layout import font_pt
from navlab.viz.plot import draw_map

__all__ = ["step_figure", "write_pictures"]

_CLOSED = (0.62, 0.79, 0.88, 1.0)
_OPEN = (1.0, 0.89, 0.45, 1.0)
_CURRENT = (1.0, 0.42, 0.0, 1.0)
_PATH = "#d62728"
_ARROW = "0.2"
_UPDATED = "purple"
_LABELS_MAX_SIDE = 16
#: Gap (cell widths) kept between an arrow and the text box of a cell's label.
_GAP = 0.06
#: Shortest arrow (points) worth drawing between the labels; else no labels.
_MIN_ARROW_PT = 9.0


def _fmt(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return s


def _label_text(e: Entry, informed: bool) -> str:
    """A cell's label: ``g``, ``h`` and ``f``, one a line (``g`` alone when uninformed)."""
    return f"{_fmt(e.g)}\n{_fmt(e.h)}\n{_fmt(e.f)}" if informed else _fmt(e.g)


def _entries(trace: Trace) -> list[Entry]:
    out = list(trace.initial_open)
    for st in trace.steps:
        out += [st.node, *st.generated, *st.open]
    return out


@dataclass
class _Layout:
    """What every frame of a trace shares: the font size and where labels and arrows go.

    ``tx``, ``ty`` are the half width and half height of the widest label, in cells
    (labels are centred in their cells); ``None`` when labels are not drawn.
    """

    fontsize: float
    informed: bool
    tx: float | None = None
    ty: float | None = None


def _measure_labels(fig: Figure, trace: Trace, lay: _Layout, cell_px: float) -> None:
    """Decide whether labels fit their cells (at ``lay.fontsize``) with room for arrows."""
    g = trace.grid
    if max(g.width, g.height) > _LABELS_MAX_SIDE:
        return
    entries = _entries(trace)
    if not entries:
        return
    lines = [_label_text(e, lay.informed).split("\n") for e in entries]
    widest = "\n".join(max((ln[i] for ln in lines), key=len) for i in range(len(lines[0])))
    probe = fig.text(0, 0, widest, ha="center", va="center", fontsize=lay.fontsize,
                     linespacing=1.0)
    box = probe.get_window_extent(fig._get_renderer())  # type: ignore[attr-defined]
    probe.remove()
    tx, ty = box.width / 2 / cell_px, box.height / 2 / cell_px
    # the arrows cross the cells' edges (and corners) in the margin the labels leave
    shortest = 2 * (0.5 - max(tx, ty) - _GAP) * cell_px * 72.0 / fig.dpi
    if shortest >= _MIN_ARROW_PT:
        lay.tx, lay.ty = tx, ty


def _arrow_ends(cell: tuple[int, int], parent: tuple[int, int],
                lay: _Layout) -> tuple[tuple[float, float], tuple[float, float]]:
    """Where the arrow from ``cell`` to ``parent`` starts and ends (data coordinates).

    With labels, a neighbour's arrow is a short one across the edge (or corner) the two
    cells share, in the margins the labels leave: it never crosses a label. A parent
    further away (a jump point) gets an arrow from the cell's margin to the parent's.
    Without labels, from centre to centre, shortened at both ends.
    """
    x, y = cell
    px, py = parent
    dx, dy = px - x, py - y
    n = max(abs(dx), abs(dy))
    if n == 0:
        return (x, y), (px, py)
    ux, uy = dx / n, dy / n  # one step along the move (straight or diagonal)
    if lay.tx is None or lay.ty is None:
        s = 0.22
        return (x + s * ux, y + s * uy), (px - s * ux, py - s * uy)
    # a point c + s * (ux, uy) is clear of c's label beyond s = m (|x| > tx or |y| > ty)
    m = min(lay.tx, lay.ty) if ux and uy else (lay.tx if ux else lay.ty)
    s0 = m + _GAP
    return (x + s0 * ux, y + s0 * uy), (px - s0 * ux, py - s0 * uy)


def _label(ax: Any, e: Entry, lay: _Layout) -> Any:
    x, y = e.cell
    return ax.text(x, y, _label_text(e, lay.informed), ha="center", va="center",
                   fontsize=lay.fontsize, color="black", linespacing=1.0, zorder=4)


def _base_figure(trace: Trace, width: float) -> tuple[Figure, Any, _Layout]:
    """The map, the legend and the markers: what every frame shares."""
    g = trace.grid
    dpi = 100.0
    fig = Figure(figsize=(width, width), dpi=dpi)
    fs = font_pt(fig)
    lay = _Layout(fontsize=fs, informed=trace.algorithm not in ("bfs", "dfs"))
    line = 1.3 * fs / 72.0  # a line of text, inches
    handles: list[Artist] = [
        Patch(color=_CURRENT, label="taken from OPEN"),
        Patch(color=_OPEN, label="OPEN (dashed: next)"),
        Patch(color=_CLOSED, label="CLOSED"),
        Line2D([], [], color=_ARROW, lw=1.1, marker=">", markevery=[1], ms=4,
               label="to its parent (new)"),
        Line2D([], [], color=_UPDATED, lw=1.3, marker=">", markevery=[1], ms=4,
               label="to its parent (updated)"),
        Line2D([], [], color=_PATH, lw=2.0, alpha=0.8, label="path (last step)"),
        Line2D([], [], ls="none", marker="o", color="#1a9e3a", label="start"),
        Line2D([], [], ls="none", marker="*", ms=10, color="#e41a1c", label="goal"),
    ]
    left, right, top = 3.4 * line, 0.25, 2.6 * line
    aw = width - left - right
    ah = min(aw * g.height / g.width, 1.4 * aw)  # a tall map: narrower than the axes
    _measure_labels(fig, trace, lay, min(aw / g.width, ah / g.height) * dpi)
    labels = lay.tx is not None and lay.ty is not None
    leg = fig.legend(handles=handles, loc="lower center", ncols=3, fontsize=fs,
                     frameon=False, bbox_to_anchor=(0.5, 0.0), borderaxespad=0.3,
                     columnspacing=1.2, handlelength=1.8)
    if labels:
        leg.set_title("in a cell: g, h, f (top to bottom)" if lay.informed
                      else "in a cell: g", prop=FontProperties(size=fs))
    leg_h = leg.get_window_extent(fig._get_renderer()).height / dpi  # type: ignore[attr-defined]
    bottom = leg_h + 2.8 * line  # the legend, x tick labels and x label
    height = ah + top + bottom
    fig.set_size_inches(width, height)
    ax = fig.add_axes((left / width, bottom / height, aw / width, ah / height))
    pts = [np.array([trace.start]), np.array([trace.goal])]
    draw_map(ax, g, view="full", points=pts)
    if labels:
        assert lay.tx is not None and lay.ty is not None
        # the markers move into the cells' left margins, clear of labels and arrows
        ox, oy = -(0.5 + lay.tx) / 2, -0.6 * lay.ty
        ms_start, ms_goal = 5.0, 8.0
    else:
        ox = oy = 0.0
        ms_start, ms_goal = 7.0, 11.0
    ax.plot(trace.start[0] + ox, trace.start[1] + oy, "o", color="#1a9e3a", ms=ms_start,
            zorder=6)
    ax.plot(trace.goal[0] + ox, trace.goal[1] + oy, "*", color="#e41a1c", ms=ms_goal,
            zorder=6)
    return fig, ax, lay


def _arrow(ax: Any, cell: tuple[int, int], parent: tuple[int, int], lay: _Layout,
           color: str, lw: float) -> Any:
    a, b = _arrow_ends(cell, parent, lay)
    return ax.add_patch(FancyArrowPatch(a, b, arrowstyle="->", mutation_scale=10, lw=lw,
                                        color=color, shrinkA=0, shrinkB=0, zorder=5))


def _draw_step(ax: Any, trace: Trace, step: int, lay: _Layout) -> list[Any]:
    """Add one step's artists to ``ax``; returns them (to remove for the next frame)."""
    added: list[Any] = []
    if step == 0:
        open_ = trace.initial_open
        closed: list[tuple[int, int]] = []
        st = None
    else:
        st = trace.steps[step - 1]
        open_, closed = st.open, st.closed
    shown: dict[tuple[int, int], Entry] = {}
    cells = [(c, _CLOSED) for c in closed] + [(e.cell, _OPEN) for e in open_]
    if st is not None:
        cells.append((st.node.cell, _CURRENT))
    if cells:
        xy = np.array([c for c, _ in cells], dtype=float)
        coll = PatchCollection(
            [Rectangle((x - 0.5, y - 0.5), 1, 1) for x, y in xy],
            facecolors=[col for _, col in cells], linewidths=0, zorder=2)
        added.append(ax.add_collection(coll))
    for e in open_:
        shown[e.cell] = e
    if open_:
        h = open_[0].cell
        added.append(ax.add_patch(Rectangle((h[0] - 0.45, h[1] - 0.45), 0.9, 0.9,
                                            fill=False, ec="black", lw=1.2, ls="--",
                                            zorder=3)))
    if st is not None:
        for s in trace.steps[:step]:
            shown.setdefault(s.node.cell, s.node)
        for e in st.generated:
            if e.parent is not None:
                added.append(_arrow(ax, e.cell, e.parent, lay, _ARROW, 1.1))
        for u in st.updated:
            if u.parent is not None:
                added.append(_arrow(ax, u.cell, u.parent, lay, _UPDATED, 1.3))
    if lay.tx is not None:
        for e in shown.values():
            added.append(_label(ax, e, lay))
    if step == len(trace.steps) and trace.complete and trace.path is not None:
        p = np.array(trace.path)
        added.extend(ax.plot(p[:, 0], p[:, 1], color=_PATH, lw=2.0, alpha=0.8, zorder=3.5))
    if st is None:
        title = f"{trace.algorithm}: start, OPEN = [{trace.start[0]},{trace.start[1]}]"
    else:
        n = st.node
        title = (f"{trace.algorithm} step {st.index}: take {n.cell[0]},{n.cell[1]} "
                 f"(g {_fmt(n.g)}, h {_fmt(n.h)}, f {_fmt(n.f)})")
        if st.goal_reached:
            title += ": the goal"
    ax.set_title(title, fontsize=lay.fontsize * 1.1)
    return added


def step_figure(trace: Trace, step: int, *, width: float = 8.0) -> Figure:
    """The figure of ``trace`` after ``step`` expansions (0: the start alone on OPEN).

    Parameters
    ----------
    trace : Trace
        From :func:`navlab.explain.explain`.
    step : int
        0 .. ``len(trace.steps)``.
    width : float
        Figure width in inches (at 100 dpi: 800 pixels, the docs' width, by default).

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not 0 <= step <= len(trace.steps):
        raise InvalidOption(f"step must be in 0..{len(trace.steps)}, got {step}")
    fig, ax, lay = _base_figure(trace, width)
    _draw_step(ax, trace, step, lay)
    return fig


def _frames(trace: Trace, width: float = 8.0) -> Iterator[bytes]:
    """Every step's picture as PNG bytes, drawn on one figure (the map drawn once)."""
    fig, ax, lay = _base_figure(trace, width)
    for k in range(len(trace.steps) + 1):
        added = _draw_step(ax, trace, k, lay)
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        yield buf.getvalue()
        for a in added:
            a.remove()


def write_pictures(trace: Trace, *, out: str | os.PathLike[str] | None = None,
                   gif: str | os.PathLike[str] | None = None,
                   ms_per_frame: int = 600) -> list[Path]:
    """One PNG per step in folder ``out`` (``step-000.png`` is the start) and/or a GIF.

    Each frame is drawn once for both. Returns the files written.
    """
    from PIL import Image

    g = Path(gif) if gif is not None else None
    if g is not None and g.suffix.lower() != ".gif":
        raise InvalidOption(f"--gif {g}: use a .gif file name")
    d = Path(out) if out is not None else None
    if d is not None:
        d.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    images = []
    for k, png in enumerate(_frames(trace)):
        if d is not None:
            f = d / f"step-{k:03d}.png"
            tmp = f.with_name(f.name + ".tmp.png")
            tmp.write_bytes(png)
            os.replace(tmp, f)
            files.append(f)
        if g is not None:
            images.append(Image.open(io.BytesIO(png)).convert("RGB"))
    if g is not None:
        g.parent.mkdir(parents=True, exist_ok=True)
        tmp = g.with_name(g.name + ".tmp.gif")
        durations = [ms_per_frame] * (len(images) - 1) + [3 * ms_per_frame]
        images[0].save(tmp, save_all=True, append_images=images[1:], duration=durations,
                       loop=0)
        os.replace(tmp, g)
        files.append(g)
    return files


