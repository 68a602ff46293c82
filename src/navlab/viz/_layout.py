"""Shared layout helpers: legends and titles that fit their figure, unknown-cell colours.

Font sizes: every text of a navlab figure is at least :data:`MIN_TEXT_PT` points when
the figure is shown :data:`DOCS_WIDTH_PX` pixels wide or narrower (the docs' content
column), so :func:`font_pt` scales a size by ``max(1, figure width / 800 px)``: a figure
wider than that is shown shrunk, and its text is that much larger to stay readable.

Text is measured with the figure's own renderer (matplotlib's Agg, no GUI), so the
fitting does not depend on a backend. A legend or title is measured alone, before the
constrained layout runs: its size depends only on its text and font.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.patches import Patch
from matplotlib.text import Text
from numpy.typing import NDArray

from navlab.core.grid import GridMap

#: Unknown cells (grey in a ROS PGM): planned as blocked, and planned as free.
UNKNOWN_BLOCKED_COLOR = "#a3a3a3"
UNKNOWN_FREE_COLOR = "#d6d6d6"

#: Room kept free at each side of the figure, in points (constrained layout's pad is 3).
_SIDE_PAD_PT = 6.0

#: Width (pixels) at which the docs show a figure at most: their content column.
DOCS_WIDTH_PX = 800.0
#: Smallest font size (points) of any text, at the size the docs show the figure.
MIN_TEXT_PT = 10.0


def root_figure(obj: Any) -> Figure:
    """The top-level figure of a figure, subfigure or axes."""
    fig = obj if isinstance(obj, Figure) else obj.figure
    while not isinstance(fig, Figure):  # a SubFigure's .figure is its parent
        fig = fig.figure
    return fig


def font_scale(obj: Any) -> float:
    """``max(1, width / DOCS_WIDTH_PX)`` for the figure of ``obj`` (figure, axes)."""
    return max(1.0, float(root_figure(obj).bbox.width) / DOCS_WIDTH_PX)


def font_pt(obj: Any, size: float = MIN_TEXT_PT) -> float:
    """A font size for the figure of ``obj``: ``size`` (points) times :func:`font_scale`.

    With ``size`` at least :data:`MIN_TEXT_PT`, the text is at least that size when the
    figure is shown at most :data:`DOCS_WIDTH_PX` pixels wide.
    """
    return size * font_scale(obj)


def unknown_colors(grid: GridMap) -> NDArray[np.float64]:
    """RGBA per cell of ``grid``'s unknown cells: their shade by what they were planned as.

    Cells that are not unknown get alpha 0, so the array is an overlay.
    """
    from matplotlib.colors import to_rgba

    out = np.zeros((*grid.shape, 4))
    if grid.unknown is None:
        return out
    out[grid.unknown & grid.occupancy] = to_rgba(UNKNOWN_BLOCKED_COLOR)
    out[grid.unknown & ~grid.occupancy] = to_rgba(UNKNOWN_FREE_COLOR)
    return out


def unknown_handles(grid: GridMap, mask: NDArray[np.bool_] | None = None) -> list[Artist]:
    """Legend entries for the unknown cells in view (none when there are none)."""
    if grid.unknown is None:
        return []
    unk = grid.unknown if mask is None else grid.unknown & mask
    out: list[Artist] = []
    if (unk & grid.occupancy).any():
        out.append(Patch(color=UNKNOWN_BLOCKED_COLOR, label="unknown, planned as blocked"))
    if (unk & ~grid.occupancy).any():
        out.append(Patch(color=UNKNOWN_FREE_COLOR, label="unknown, planned as free"))
    return out


def _renderer(fig: Figure) -> Any:
    return fig._get_renderer()  # type: ignore[attr-defined]


def text_width_px(fig: Figure, text: Text) -> float:
    """Width of a text artist, in display pixels."""
    return float(text.get_window_extent(_renderer(fig)).width)


def wrap_text(fig: Figure, text: Text, width_px: float) -> None:
    """Re-wrap ``text`` at spaces so that it is at most ``width_px`` wide (if it can be)."""
    original = text.get_text()
    if not original:
        return
    chars: int | None = None
    for _ in range(10):
        w = text_width_px(fig, text)
        if w <= width_px:
            return
        longest = max(len(line) for line in text.get_text().splitlines())
        new = int(longest * width_px / w * 0.97)
        if chars is not None:
            new = min(new, chars - 1)
        if new < 8:
            return
        chars = new
        text.set_text("\n".join(textwrap.fill(line, chars, break_on_hyphens=False)
                                for line in original.splitlines()))


def fit_titles(fig: Figure, ncols: int = 1) -> None:
    """Wrap the axes titles to their panel's share of the width, the suptitle to the figure."""
    side = 2 * _SIDE_PAD_PT * fig.dpi / 72.0
    panel = (fig.bbox.width - side) / max(ncols, 1)
    engine = fig.get_layout_engine()
    if engine is not None and any(ax.title.get_text() for ax in fig.axes):
        engine.execute(fig)  # the panels' slots (colour bars and labels take their share)
    for ax in fig.axes:
        title = ax.title
        if title.get_text():
            # the slot the layout gave the panel (a panel of equal aspect is centred in
            # it, and so is its title)
            slot = ax.get_position(original=True).width * fig.bbox.width
            width = min(panel, slot) if engine is not None else panel
            wrap_text(fig, title, width * 0.96)
    sup = getattr(fig, "_suptitle", None)
    if sup is not None and sup.get_text():
        wrap_text(fig, sup, fig.bbox.width - side)


def fit_legend(fig: Figure, handles: Sequence[Artist], *, fontsize: float = 7.5,
               max_ncols: int = 4, grow: bool = True, min_chars: int = 22,
               **kw: Any) -> Legend | None:
    """A figure legend below the panels that fits the figure's width.

    The most columns (up to ``max_ncols``, at least two) whose legend fits, labels
    whole; else the most columns whose labels, wrapped at spaces to no fewer than
    ``min_chars`` characters a line, fit; else one column wrapped to fit. With
    ``grow`` the figure gets taller by the legend's height, so the panels keep their
    size.
    """
    if not handles:
        return None
    handles = list(handles)
    labels = [str(h.get_label()) for h in handles]
    avail = fig.bbox.width - 2 * _SIDE_PAD_PT * fig.dpi / 72.0

    def make(ncols: int, chars: int | None) -> tuple[Legend, float]:
        text = labels if chars is None else [
            textwrap.fill(lab, chars, break_on_hyphens=False) for lab in labels]
        leg = fig.legend(handles=handles, labels=text, loc="outside lower center",
                         ncols=ncols, fontsize=fontsize, frameon=False, **kw)
        return leg, float(leg.get_window_extent(_renderer(fig)).width)

    top = min(max_ncols, len(handles))
    chosen: Legend | None = None
    for ncols in range(top, 1, -1):
        leg, width = make(ncols, None)
        if width <= avail:
            chosen = leg
            break
        leg.remove()
    if chosen is None:
        longest = max(len(lab) for lab in labels)
        for ncols in range(top, 0, -1):
            leg, width = make(ncols, None)
            leg.remove()
            chars = int(longest * avail / width * 0.95)
            for _ in range(6):
                if chars < (min_chars if ncols > 1 else 8):
                    break
                leg, width = make(ncols, chars)
                if width <= avail:
                    chosen = leg
                    break
                leg.remove()
                chars -= max(1, chars // 10)
            if chosen is not None:
                break
    if chosen is None:  # nothing fits: one column, whole labels (a caller's tiny figure)
        chosen, _ = make(1, None)
    if grow:
        h = chosen.get_window_extent(_renderer(fig)).height / fig.dpi
        w_in, h_in = fig.get_size_inches()
        # a whole number of pixels, so a saved PNG is exactly size x dpi
        fig.set_size_inches(w_in, math.ceil((h_in + h + 0.05) * fig.dpi) / fig.dpi)
    return chosen
