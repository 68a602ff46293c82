"""Does every artist of a figure lie inside it? (Shared by the picture tests.)

Renders the figure with Agg at its own size and dpi (what navlab writes), then walks
the artist tree. Each artist's drawn extent is its window extent, cut to its clip box
when it is clipped (an image or a line clipped by its axes shows only the part inside
them). An axis (ticks, tick labels, axis label) is measured as a whole with its tight
bounding box, since matplotlib keeps unused tick objects off the drawing; a legend as a
whole with its frame's extent.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axis import Axis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text
from matplotlib.transforms import Bbox

TOLERANCE_PX = 1.0


def render(fig: Figure) -> Any:
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _extent(artist: Any, renderer: Any) -> Bbox | None:
    if isinstance(artist, Axis):
        bb = artist.get_tightbbox(renderer)
    else:
        try:
            bb = artist.get_window_extent(renderer)
        except (TypeError, AttributeError, RuntimeError, ValueError):
            return None
    if bb is None:
        return None
    b = np.asarray(bb.get_points(), dtype=float)
    if not np.all(np.isfinite(b)) or (bb.width <= 0 and bb.height <= 0):
        return None
    if not isinstance(artist, (Axis, Legend)) and artist.get_clip_on():
        clip = artist.get_clip_box()
        if clip is not None:
            cut = Bbox.intersection(bb, clip)
            if cut is None:
                return None
            bb = cut
    return bb


def _walk(artist: Any, renderer: Any, out: list[tuple[Any, Bbox]]) -> None:
    for child in artist.get_children():
        if not child.get_visible():
            continue
        if isinstance(child, Text) and not child.get_text().strip():
            continue
        if child is getattr(artist, "patch", None) and isinstance(artist, Figure):
            continue
        bb = _extent(child, renderer)
        if bb is not None:
            out.append((child, bb))
        if not isinstance(child, (Axis, Legend)):
            _walk(child, renderer, out)


def drawn_extents(fig: Figure) -> list[tuple[Any, Bbox]]:
    """Every visible artist of ``fig`` and its drawn extent, display pixels."""
    renderer = render(fig)
    out: list[tuple[Any, Bbox]] = []
    _walk(fig, renderer, out)
    return out


def outside(fig: Figure) -> list[str]:
    """Descriptions of the artists whose drawn extent leaves the figure (empty: none)."""
    w, h = fig.bbox.width, fig.bbox.height
    bad = []
    for a, bb in drawn_extents(fig):
        if (bb.x0 < -TOLERANCE_PX or bb.y0 < -TOLERANCE_PX or bb.x1 > w + TOLERANCE_PX
                or bb.y1 > h + TOLERANCE_PX):
            what = a.get_text()[:40] if isinstance(a, Text) else ""
            bad.append(f"{type(a).__name__} {what!r} at x {bb.x0:.0f}..{bb.x1:.0f}, "
                       f"y {bb.y0:.0f}..{bb.y1:.0f} (figure {w:.0f} x {h:.0f})")
    return bad


def overlapping_titles(fig: Figure) -> list[str]:
    """Pairs of panel titles that overlap each other (after rendering)."""
    renderer = render(fig)
    titles = [(ax, ax.title.get_window_extent(renderer)) for ax in fig.axes
              if ax.title.get_text()]
    bad = []
    for i, (a, ba) in enumerate(titles):
        for b, bb in titles[i + 1:]:
            if ba.overlaps(bb):
                bad.append(f"{a.get_title()!r} overlaps {b.get_title()!r}")
    return bad


def assert_fits(fig: Figure) -> None:
    bad = outside(fig)
    assert not bad, "artists leave the figure:\n" + "\n".join(bad)
    bad = overlapping_titles(fig)
    assert not bad, "\n".join(bad)
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    renderer = render(fig)
    for leg in legends:
        lb = leg.get_window_extent(renderer)
        for ax in fig.axes:
            # a figure legend never covers a panel (the layout keeps room for it)
            if leg in fig.legends and ax.get_navigate():
                assert not lb.overlaps(ax.get_window_extent(renderer)), (
                    f"the legend covers the panel {ax.get_title()!r}")


DOCS_WIDTH_PX = 800.0
MIN_DISPLAYED_PT = 10.0


def displayed_texts(fig: Figure) -> list[tuple[float, str]]:
    """Each visible text's size in points as the docs show the figure, smallest first.

    The docs show a figure at most 800 px wide: a wider one is shrunk, and its text
    with it, by ``800 / width``. Tick labels count only where their axis draws them.
    """
    render(fig)
    scale = min(1.0, DOCS_WIDTH_PX / fig.bbox.width)
    out: list[tuple[float, str]] = []
    seen: set[int] = set()

    def add(t: Text) -> None:
        if id(t) in seen or not t.get_visible() or not t.get_text().strip():
            return
        seen.add(id(t))
        out.append((float(t.get_fontsize()) * scale, t.get_text()[:40]))

    def walk(artist: Any) -> None:
        for child in artist.get_children():
            if not child.get_visible():
                continue
            if isinstance(child, Axis):
                # the ticks drawn (matplotlib keeps spare tick objects off the drawing)
                if not child.axes.axison:  # set_axis_off(): nothing of it is drawn
                    continue
                for t in child.get_ticklabels(minor=False) + child.get_ticklabels(minor=True):
                    add(t)
                add(child.label)
                add(child.get_offset_text())
                continue
            if isinstance(child, Text):
                add(child)
            walk(child)

    walk(fig)
    return sorted(out)


def small_texts(fig: Figure, limit: float = MIN_DISPLAYED_PT) -> list[str]:
    """Descriptions of the texts smaller than ``limit`` points as the docs show ``fig``."""
    px = fig.bbox.width
    return [f"{text!r}: {pt:.1f} pt displayed (figure {px:.0f} px wide)"
            for pt, text in displayed_texts(fig) if pt < limit - 1e-6]
