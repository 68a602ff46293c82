"""Pictures of (x, y, theta) paths: footprints, headings, reverse parts and cusps.

The results are hybrid-astar's on the built-in arena (a car with one short reverse at
the goal; a forward-only car; a point robot) and on a parking map (forward out of the
start, a long reverse into the gap between two parked cars, forward to the goal), plus
hand-made results whose outlines the spacing rule fixes exactly.
"""

from __future__ import annotations

import math
from itertools import pairwise
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Polygon

from navlab.core.grid import GridMap
from navlab.core.result import PlanResult, PlanStatus
from navlab.geometry.footprint import Footprint
from navlab.io.builtin import builtin_map
from navlab.planners.api import plan
from navlab.viz import draw_result, plot_comparison, plot_result, save_figure
from navlab.viz.plot import (
    CUSP_LABEL,
    FORWARD_LABEL,
    REVERSE_LABEL,
    outline_indices,
    outline_spacing,
)
from tests.viz.fit import assert_fits, small_texts

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


# ----------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def arena() -> GridMap:
    return builtin_map("arena")


def _arena_plan(grid: GridMap, **kw: object) -> PlanResult:
    kw = {"min_turn_radius": 3.0, "footprint": "rect:3,1.5,1", **kw}
    return plan(grid, (2, 6), (36, 40), "hybrid-astar", start_pose=(2, 6, 0.0),
                goal_pose=(36, 40, math.pi / 2), **kw)


@pytest.fixture(scope="module")
def car(arena: GridMap) -> PlanResult:
    return _arena_plan(arena)


@pytest.fixture(scope="module")
def forward_only(arena: GridMap) -> PlanResult:
    r = _arena_plan(arena, kinematics="car-forward")
    assert r.found and r.directions is not None and (r.directions == 1).all()
    return r


@pytest.fixture(scope="module")
def point(arena: GridMap) -> PlanResult:
    r = _arena_plan(arena, footprint="disc:0")
    assert r.found and r.poses is not None
    return r


@pytest.fixture(scope="module")
def parking_map() -> GridMap:
    occ = np.zeros((30, 60), bool)
    occ[20:, :] = True
    occ[16:20, 10:20] = True
    occ[16:20, 31:45] = True
    return GridMap.from_occupancy(occ, name="parking")


@pytest.fixture(scope="module")
def parking(parking_map: GridMap) -> PlanResult:
    r = plan(parking_map, (25, 10), (22, 17), "hybrid-astar", start_heading=0.0,
             goal_heading=0.0, min_turn_radius=6.0, footprint="rect:8,3.4,2.5")
    assert r.found and r.directions is not None
    assert (r.directions == -1).any() and (r.directions == 1).any() and r.cusps
    return r


def _line_there_and_back(footprint: str = "rect:3,1.5") -> PlanResult:
    """12 cells forward along y = 5 (poses 0.5 apart), then 6 back in reverse."""
    fwd = np.arange(0.0, 12.01, 0.5)  # 25 poses, indices 0..24
    back = np.arange(11.5, 5.99, -0.5)  # 12 poses, indices 25..36
    xs = np.concatenate([fwd, back])
    poses = np.stack([xs + 2.0, np.full(len(xs), 5.0), np.zeros(len(xs))], axis=1)
    directions = np.array([1] * len(fwd) + [-1] * len(back), dtype=np.int8)
    return PlanResult("hybrid-astar", PlanStatus.FOUND, (2, 5), (8, 5), path=poses[:, :2],
                      cost=18.0, length=18.0, expanded=7, poses=poses, directions=directions,
                      options={"footprint": footprint, "start_pose": [2.0, 5.0, 0.0],
                               "goal_pose": [8.0, 5.0, 0.0]})


def _open_map() -> GridMap:
    return GridMap.from_occupancy(np.zeros((12, 20), dtype=bool), name="open")


# ----------------------------------------------------------------- helpers
def _labels(fig: Figure) -> list[str]:
    (leg,) = fig.legends
    return [t.get_text().replace("\n", " ") for t in leg.get_texts()]


def _footprints(ax) -> list[Polygon]:
    return [p for p in ax.patches if isinstance(p, Polygon)
            and str(p.get_gid() or "").startswith("footprint")]


def _headings(ax) -> list[FancyArrowPatch]:
    return [p for p in ax.patches if isinstance(p, FancyArrowPatch)
            and str(p.get_gid() or "").startswith("heading")]


def _arc(poses: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poses[:, :2], axis=0).T))])


def _fits_as_saved(fig: Figure) -> None:
    """After one save (one layout pass, as a PNG gets): the legend clear of every axis."""
    renderer = fig._get_renderer()  # type: ignore[attr-defined]
    (leg,) = fig.legends
    lb = leg.get_window_extent(renderer)
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            bb = axis.get_tightbbox(renderer)
            assert bb is None or not lb.overlaps(bb), f"the legend covers {ax.get_title()!r}"
        tb = ax.title.get_window_extent(renderer)
        sup = getattr(fig, "_suptitle", None)
        if sup is not None and sup.get_text() and ax.title.get_text():
            assert not sup.get_window_extent(renderer).overlaps(tb), "suptitle on a title"


# ----------------------------------------------------------------- pictures
@pytest.mark.parametrize("which", ["car", "parking", "forward_only", "point"])
def test_pose_picture_saved_and_fits(which: str, request, tmp_path: Path) -> None:
    result: PlanResult = request.getfixturevalue(which)
    grid = request.getfixturevalue("parking_map" if which == "parking" else "arena")
    out = tmp_path / f"{which}.png"
    fig = plot_result(grid, result, out)
    assert out.read_bytes()[:8] == PNG_MAGIC
    w, h = fig.get_size_inches() * fig.dpi
    assert mpimg.imread(out).shape[:2] == (round(h), round(w))
    _fits_as_saved(fig)
    assert_fits(fig)
    assert not small_texts(fig)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x (cells)" and ax.get_ylabel() == "y (cells)"
    assert "cusp" in ax.get_title() and "cost" in ax.get_title()


def test_legend_parking_names_everything_drawn(parking_map: GridMap, parking: PlanResult) -> None:
    labels = " | ".join(_labels(plot_result(parking_map, parking)))
    for word in ("footprint", "forward", "reverse", "cusp", "heading", "start", "goal",
                 "obstacle"):
        assert word in labels, (word, labels)
    assert "path |" not in labels + " |"  # the pose parts replace the plain "path"


def test_legend_forward_only_has_no_reverse_or_cusp(arena: GridMap,
                                                    forward_only: PlanResult) -> None:
    fig = plot_result(arena, forward_only)
    labels = " | ".join(_labels(fig))
    assert "footprint" in labels and "forward" in labels
    assert "reverse" not in labels and "cusp" not in labels
    ax = fig.axes[0]
    assert all(line.get_linestyle() == "-" for line in ax.lines
               if line.get_label() == FORWARD_LABEL)
    assert not [line for line in ax.lines if line.get_label() in (REVERSE_LABEL, CUSP_LABEL)]


# ------------------------------------------------------------- footprints
def test_outlines_of_a_hand_made_path_are_where_the_rule_says() -> None:
    r = _line_there_and_back()
    assert r.cusps == [24]
    fp = Footprint.parse("rect:3,1.5")
    assert outline_spacing(fp, 18.0) == 3.0
    # 12 cells forward: 4 parts of 3 (every 6 poses); 6 back: 2 parts of 3
    assert outline_indices(r.poses, r.cusps, fp) == [0, 6, 12, 18, 24, 30, 36]
    ax = Figure().add_subplot()
    draw_result(ax, _open_map(), r)
    drawn = _footprints(ax)
    assert len(drawn) == 7
    assert r.poses is not None
    for patch, i in zip(drawn, [0, 6, 12, 18, 24, 30, 36], strict=True):
        np.testing.assert_allclose(patch.get_xy()[:4], fp.outline(r.poses[i]))
    gids = [p.get_gid() for p in drawn]
    assert gids[0] == "footprint start" and gids[-1] == "footprint goal"
    assert set(gids[1:-1]) == {"footprint"}
    # the start and goal stand out: more opaque, thicker
    assert drawn[0].get_edgecolor()[3] > drawn[1].get_edgecolor()[3]
    assert drawn[0].get_linewidth() > drawn[1].get_linewidth()
    assert drawn[1].get_facecolor()[3] < 0.2  # semi-transparent along the path


def test_short_footprints_are_drawn_two_cells_apart() -> None:
    fp = Footprint.parse("rect:0.8,0.5")
    r = _line_there_and_back("rect:0.8,0.5")
    assert outline_spacing(fp, 18.0) == 2.0
    # 12 cells: 6 parts of 2 (every 4 poses); 6 back: 3 parts of 2
    assert outline_indices(r.poses, r.cusps, fp) == [0, 4, 8, 12, 16, 20, 24, 28, 32, 36]
    # a very long path keeps about 50 outlines
    assert outline_spacing(fp, 1000.0) == 20.0


def test_parking_outlines_follow_the_spacing_rule(parking_map: GridMap,
                                                  parking: PlanResult) -> None:
    assert parking.poses is not None
    poses, n = parking.poses, len(parking.poses)
    fp = Footprint.parse(parking.options["footprint"])
    idx = outline_indices(poses, parking.cusps, fp)
    assert {0, n - 1, *parking.cusps} <= set(idx)
    # between the first pose, the cusps and the last, about one footprint length apart
    spacing = outline_spacing(fp, float(_arc(poses)[-1]))
    assert spacing == pytest.approx(8.0)
    ends = [0, *parking.cusps, n - 1]
    promised = 1 + sum(max(1, round(float(_arc(poses[a:b + 1])[-1]) / spacing))
                       for a, b in pairwise(ends))
    # (the rule measures a turn by the footprint's swing: never fewer outlines)
    assert len(idx) >= promised
    fig = plot_result(parking_map, parking)
    drawn = _footprints(fig.axes[0])
    assert len(drawn) == len(idx)
    for patch, i in zip(drawn, idx, strict=True):
        np.testing.assert_allclose(patch.get_xy()[:4], fp.outline(poses[i]))


def test_point_footprint_draws_headings_only(arena: GridMap, point: PlanResult) -> None:
    fig = plot_result(arena, point)
    ax = fig.axes[0]
    assert not _footprints(ax)
    assert not [p for p in ax.patches if isinstance(p, Polygon)]
    assert [p.get_gid() for p in _headings(ax)] == ["heading start", "heading goal"]
    labels = " | ".join(_labels(fig))
    assert "footprint" not in labels and "heading" in labels


def test_heading_arrows_point_along_the_poses(parking_map: GridMap,
                                              parking: PlanResult) -> None:
    ax = Figure().add_subplot()
    draw_result(ax, parking_map, parking)
    start, goal = _headings(ax)
    assert parking.poses is not None
    for arrow, pose in ((start, parking.poses[0]), (goal, parking.poses[-1])):
        (x0, y0), (x1, y1) = arrow._posA_posB  # type: ignore[attr-defined]
        assert (x0, y0) == pytest.approx(tuple(pose[:2]))
        # counter-clockwise as drawn, y down the rows
        d = np.array([x1 - x0, y1 - y0]) / math.hypot(x1 - x0, y1 - y0)
        np.testing.assert_allclose(d, [math.cos(pose[2]), -math.sin(pose[2])], atol=1e-9)
        # past the car's nose (6.5 cells ahead of its rear axle)
        assert math.hypot(x1 - x0, y1 - y0) > 6.5


# ---------------------------------------------------------- reverse, cusps
def test_reverse_parts_dashed_forward_solid(parking_map: GridMap, parking: PlanResult) -> None:
    fig = plot_result(parking_map, parking)
    ax = fig.axes[0]
    assert parking.poses is not None and parking.directions is not None
    xy, d = parking.poses[:, :2], parking.directions
    reverse = [line for line in ax.lines if line.get_label() == REVERSE_LABEL]
    forward = [line for line in ax.lines if line.get_label() == FORWARD_LABEL]
    assert reverse and forward
    assert all(line.get_linestyle() == "--" for line in reverse)
    assert all(line.get_linestyle() == "-" for line in forward)
    assert not [c for c in ax.collections if c.get_label() in (REVERSE_LABEL, FORWARD_LABEL)]
    # every motion in reverse (pose i-1 to i with d[i] = -1) is on a dashed line
    dashed = {tuple(np.round(p, 9)) for line in reverse for p in np.asarray(line.get_xydata())}
    solid = {tuple(np.round(p, 9)) for line in forward for p in np.asarray(line.get_xydata())}
    for i in range(1, len(xy)):
        a, b = tuple(np.round(xy[i - 1], 9)), tuple(np.round(xy[i], 9))
        assert {a, b} <= (dashed if d[i] < 0 else solid)
    # the cusps: one marker each, where the direction flips
    (cusps,) = [line for line in ax.lines if line.get_label() == CUSP_LABEL]
    np.testing.assert_allclose(np.asarray(cusps.get_xydata()), xy[parking.cusps])
    assert cusps.get_linestyle() in ("None", "none", "")
    # the reverse parts have their own colour too
    assert reverse[0].get_color() != forward[0].get_color()


def test_hand_made_reverse_part_is_one_dashed_line() -> None:
    r = _line_there_and_back()
    ax = Figure().add_subplot()
    draw_result(ax, _open_map(), r)
    (rev,) = [line for line in ax.lines if line.get_label() == REVERSE_LABEL]
    (fwd,) = [line for line in ax.lines if line.get_label() == FORWARD_LABEL]
    assert r.poses is not None
    np.testing.assert_allclose(np.asarray(rev.get_xydata()), r.poses[24:, :2])
    np.testing.assert_allclose(np.asarray(fwd.get_xydata()), r.poses[:25, :2])
    assert rev.get_linestyle() == "--"


# ------------------------------------------------------------- comparisons
def test_comparison_draws_poses_per_panel(arena: GridMap, car: PlanResult,
                                          forward_only: PlanResult, point: PlanResult,
                                          tmp_path: Path) -> None:
    grid_result = plan(arena, (2, 6), (36, 40), "astar")
    out = tmp_path / "cmp.png"
    fig = plot_comparison(arena, [car, forward_only, point, grid_result], out, ncols=2)
    assert out.read_bytes()[:8] == PNG_MAGIC
    panels = fig.axes[:4]
    assert car.poses is not None and forward_only.poses is not None
    fp = Footprint.parse(car.options["footprint"])
    assert len(_footprints(panels[0])) == len(outline_indices(car.poses, car.cusps, fp))
    assert len(_footprints(panels[1])) == len(
        outline_indices(forward_only.poses, forward_only.cusps, fp))
    assert not _footprints(panels[2]) and len(_headings(panels[2])) == 2
    assert not panels[3].patches  # a grid planner's panel as before
    assert "path" in [line.get_label() for line in panels[3].lines]
    labels = _labels(fig)
    assert "path" in labels and FORWARD_LABEL in labels
    assert any("footprint" in t for t in labels) and any("heading" in t for t in labels)
    _fits_as_saved(fig)
    assert_fits(fig)
    assert not small_texts(fig)


def test_comparison_with_reverse(parking_map: GridMap, parking: PlanResult,
                                 tmp_path: Path) -> None:
    forward = plan(parking_map, (25, 10), (22, 17), "hybrid-astar", start_heading=0.0,
                   goal_heading=0.0, min_turn_radius=6.0, footprint="disc:0")
    fig = plot_comparison(parking_map, [parking, forward])
    save_figure(fig, tmp_path / "p.png")
    labels = " | ".join(_labels(fig))
    assert "reverse" in labels and "cusp" in labels
    _fits_as_saved(fig)
    assert_fits(fig)
    assert not small_texts(fig)


# ------------------------------------------------------------- the others
def test_no_path_shows_start_and_goal_footprints(parking_map: GridMap) -> None:
    occ = parking_map.occupancy.copy()
    occ[:, 30] = True
    walled = GridMap.from_occupancy(occ)
    r = plan(walled, (10, 10), (40, 10), "hybrid-astar", start_heading=0.0, goal_heading=0.0,
             min_turn_radius=6.0, footprint="rect:8,3.4,2.5")
    assert not r.found and r.poses is None
    fig = plot_result(walled, r)
    ax = fig.axes[0]
    assert [p.get_gid() for p in _footprints(ax)] == ["footprint start", "footprint goal"]
    assert len(_headings(ax)) == 2
    labels = " | ".join(_labels(fig))
    assert "footprint" in labels and "forward" not in labels and "path" not in labels
    assert_fits(fig)


def test_show_footprints_false(parking_map: GridMap, parking: PlanResult) -> None:
    fig = plot_result(parking_map, parking, show_footprints=False)
    ax = fig.axes[0]
    assert not _footprints(ax) and len(_headings(ax)) == 2
    labels = " | ".join(_labels(fig))
    assert "footprint" not in labels and "reverse" in labels


def test_results_without_poses_draw_as_before(arena: GridMap) -> None:
    r = plan(arena, (2, 6), (36, 40), "astar")
    assert r.poses is None
    fig = plot_result(arena, r)
    ax = fig.axes[0]
    assert not ax.patches
    assert [line.get_label() for line in ax.lines] == ["path", "start", "goal"]
    labels = _labels(fig)
    assert "path" in labels
    assert not [t for t in labels if any(w in t for w in ("footprint", "forward", "reverse",
                                                          "cusp", "heading"))]
    assert ax.get_title().startswith("astar: cost ")


def test_path_colour_applies_to_the_forward_parts(parking_map: GridMap,
                                                  parking: PlanResult) -> None:
    fig = plot_result(parking_map, parking, path_color="#00aa00")
    ax = fig.axes[0]
    (leg,) = fig.legends
    fwd = [h for h in leg.legend_handles if isinstance(h, Line2D)
           and h.get_label() == FORWARD_LABEL]
    assert fwd and all(h.get_color() == "#00aa00" for h in fwd)
    assert all(line.get_color() == "#00aa00" for line in ax.lines
               if line.get_label() == FORWARD_LABEL)
