"""Views: what a picture frames, from the library and from every command with --view.

The known region is checked against the PGM file read back (every pixel that is not
205, unknown, in map_server's convention), not against the mask the code used.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from PIL import Image

from navlab.cli.app import main
from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.viz._layout import UNKNOWN_BLOCKED_COLOR, UNKNOWN_FREE_COLOR
from navlab.viz.plot import OBSTACLE_COLOR
from navlab.viz.view import VIEWS, View, view_box
from tests.viz.fit import render
from tests.viz.slam_map import GOAL_XY, RADIUS, START_XY, plan_args, write_slam_room


@pytest.fixture(scope="module")
def slam(tmp_path_factory) -> Path:
    return write_slam_room(tmp_path_factory.mktemp("slam"))


def known_box(yaml_path: Path) -> tuple[int, int, int, int]:
    """(col0, col1, row0, row1) of the cells map_saver did not write as unknown."""
    with Image.open(yaml_path.with_suffix(".pgm")) as im:
        px = np.asarray(im)
    rows, cols = np.nonzero(px != 205)
    return int(cols.min()), int(cols.max()) + 1, int(rows.min()), int(rows.max()) + 1


# ----------------------------------------------------------------- view_box
def test_view_names_agree_with_the_command_line() -> None:
    from navlab.cli._options import VIEW_NAMES

    assert VIEW_NAMES == VIEWS


def test_known_view_is_the_known_box_plus_a_margin(slam: Path) -> None:
    from navlab.io import load_map

    grid = load_map(slam)
    c0, c1, r0, r1 = known_box(slam)
    v = view_box(grid)
    m = max(3, int(np.ceil(0.06 * max(c1 - c0, r1 - r0))))
    assert (v.col0, v.col1) == (c0 - m, c1 + m)
    # rows: the margin, and widened to 40% of the width if the box is flatter than that
    assert v.row0 <= r0 - m and v.row1 >= r1 + m
    assert v.height >= 0.4 * v.width - 1
    assert v.row1 - v.row0 <= max(r1 - r0 + 2 * m, int(np.ceil(0.4 * v.width)) + 1)
    # the view is a small part of the 384x384 image
    assert v.width * v.height < 0.15 * grid.width * grid.height
    assert view_box(grid, "full").is_full


def test_points_are_always_in_view() -> None:
    unknown = np.ones((60, 80), dtype=bool)
    unknown[20:30, 20:30] = False
    grid = GridMap.from_occupancy(unknown, unknown=unknown)
    far = [(70.4, 55.2), (2.0, 1.0)]
    for name in ("known", "path"):
        v = view_box(grid, name, points=[np.array(far)])
        for x, y in far:
            assert v.col0 <= round(x) < v.col1 and v.row0 <= round(y) < v.row1


def test_path_view_frames_the_path_alone() -> None:
    grid = GridMap.from_occupancy(np.zeros((200, 300), dtype=bool))
    path = np.array([(100, 50), (140, 50)])
    v = view_box(grid, "path", points=[path])
    assert v.col0 < 100 and v.col1 > 140 and v.width <= 40 + 2 * 3 + 1
    assert v.height >= 0.4 * v.width - 1  # a straight path is not a sliver
    assert view_box(grid, "known", points=[path]).is_full  # no unknown cells: all of it
    assert view_box(grid, "path").is_full  # no points: as known


def test_view_stays_on_the_map() -> None:
    unknown = np.ones((50, 50), dtype=bool)
    unknown[:5, :5] = False
    grid = GridMap.from_occupancy(unknown, unknown=unknown)
    v = view_box(grid)
    assert v.col0 == 0 and v.row0 == 0 and v.col1 <= 50 and v.row1 <= 50


def test_bad_view_name() -> None:
    grid = GridMap.from_occupancy(np.zeros((3, 3), dtype=bool))
    with pytest.raises(InvalidOption, match="'all'"):
        view_box(grid, "all")


# ----------------------------------------------------------------- pictures
def _capture(monkeypatch, module: Any) -> list[Figure]:
    figs: list[Figure] = []

    def keep(fig: Figure, path: Any, **kw: Any) -> Path:
        figs.append(fig)
        return Path(path)

    monkeypatch.setattr(module, "save_figure", keep)
    return figs


def _pixel(fig: Figure, ax: Any, xy: tuple[float, float]) -> np.ndarray:
    render(fig)
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float) / 255.0
    px, py = ax.transData.transform(xy)
    return img[round(img.shape[0] - py), round(px)]


def _run(capsys, *args: Any) -> int:
    code = main([str(a) for a in args])
    capsys.readouterr()
    return code


def test_plan_picture_frames_the_known_region(slam: Path, capsys, monkeypatch,
                                              tmp_path: Path) -> None:
    import navlab.viz.plot as vplot

    figs = _capture(monkeypatch, vplot)
    c0, c1, r0, r1 = known_box(slam)
    for view in ("known", "full", "path"):
        assert _run(capsys, "plan", slam, "-s", "170,210", "-g", "251,172", "--plot",
                    tmp_path / "p.png", "--view", view) == 0
    known, full, path = (f.axes[0] for f in figs)
    (kx0, kx1), (fx0, fx1), (px0, px1) = known.get_xlim(), full.get_xlim(), path.get_xlim()
    assert (fx0, fx1) == (-0.5, 383.5)
    assert kx0 < c0 and kx1 > c1 - 1 and (kx1 - kx0) <= 1.2 * (c1 - c0)
    assert px0 >= kx0 and px1 <= kx1 and (px1 - px0) < (kx1 - kx0)
    # unknown cells in their own shade, obstacles dark
    fig = figs[0]
    np.testing.assert_allclose(_pixel(fig, known, (c0 - 2, (r0 + r1) / 2)),
                               to_rgb(UNKNOWN_BLOCKED_COLOR), atol=0.03)
    np.testing.assert_allclose(_pixel(fig, known, (c0 + 1, (r0 + r1) / 2)),
                               to_rgb(OBSTACLE_COLOR), atol=0.03)
    figs.clear()
    assert _run(capsys, "plan", slam, "-s", "170,210", "-g", "251,172", "--unknown", "free",
                "--plot", tmp_path / "p.png") == 0
    np.testing.assert_allclose(_pixel(figs[0], figs[0].axes[0], (c0 - 2, (r0 + r1) / 2)),
                               to_rgb(UNKNOWN_FREE_COLOR), atol=0.03)


def test_compare_picture_view(slam: Path, capsys, monkeypatch, tmp_path: Path) -> None:
    import navlab.viz.plot as vplot

    figs = _capture(monkeypatch, vplot)
    for view in ("known", "full"):
        assert _run(capsys, "compare", slam, "-s", "170,210", "-g", "251,172",
                    "--algorithms", "astar,theta-star", "--plot", tmp_path / "c.png",
                    "--view", view) == 0
    known, full = figs
    assert known.axes[0].get_xlim() == known.axes[1].get_xlim()
    w_known = np.diff(known.axes[0].get_xlim())[0]
    assert w_known < 0.6 * np.diff(full.axes[0].get_xlim())[0]


def test_robot_picture_of_the_issue(slam: Path, capsys, monkeypatch, tmp_path: Path) -> None:
    """The issue's command: the arena fills the frame, the legend is whole, unknown grey."""
    import navlab.viz.robot as vrobot
    from tests.viz.fit import assert_fits

    figs = _capture(monkeypatch, vrobot)
    assert _run(capsys, "plan", *plan_args(slam, tmp_path / "r.png")) == 0
    (fig,) = figs
    assert_fits(fig)
    ax = fig.axes[0]
    c0, c1, _, _ = known_box(slam)
    res = 0.05
    known_w = (c1 - c0) * res
    x0, x1 = ax.get_xlim()
    assert x0 <= -10 + c0 * res and x1 >= -10 + c1 * res
    assert x1 - x0 <= 1.2 * known_w  # the arena fills the frame
    labels = [t.get_text().replace("\n", " ") for t in fig.legends[0].get_texts()]
    assert "unknown, planned as blocked" in labels
    np.testing.assert_allclose(_pixel(fig, ax, (-10 + (c0 - 2) * res, 0.0)),
                               to_rgb(UNKNOWN_BLOCKED_COLOR), atol=0.03)
    for xy in (START_XY, GOAL_XY):
        assert x0 < xy[0] < x1


def test_simulate_view(slam: Path, capsys, monkeypatch, tmp_path: Path) -> None:
    import navlab.viz.sim as vsim

    figs = _capture(monkeypatch, vsim)
    scen = tmp_path / "s.yaml"
    scen.write_text(f"name: s\nmap: {{file: {slam}}}\nrobot: {{radius: {RADIUS}}}\n"
                    f"start: [{START_XY[0]}, {START_XY[1]}]\ngoal: [{GOAL_XY[0]}, "
                    f"{GOAL_XY[1]}]\nsim: {{time_limit: 2}}\n")
    for view in ("known", "full"):
        _run(capsys, "simulate", scen, "--plot", tmp_path / "s.png", "--view", view)
    known, full = (f.axes[0] for f in figs)
    assert full.get_xlim() == (-10.0, -10.0 + 384 * 0.05)
    assert np.diff(known.get_xlim())[0] < 0.6 * np.diff(full.get_xlim())[0]


def test_policy_view(slam: Path, capsys, monkeypatch, tmp_path: Path) -> None:
    import navlab.viz.mdp as vmdp

    figs = _capture(monkeypatch, vmdp)
    for view in ("known", "full"):
        _run(capsys, "policy", slam, "-g", "251,172", "-s", "170,210", "--plot",
             tmp_path / "m.png", "--view", view)
    known, full = (f.axes[0] for f in figs)
    assert full.get_xlim() == (-0.5, 383.5)
    assert np.diff(known.get_xlim())[0] < 0.6 * 384


def test_replan_view(slam: Path, capsys, tmp_path: Path) -> None:
    changes = tmp_path / "c.json"
    changes.write_text(json.dumps([{"blocked": [[210, 190]]}]))
    grey = {}
    for view in ("known", "full"):
        gif = tmp_path / f"{view}.gif"
        assert _run(capsys, "replan", slam, "-s", "170,210", "-g", "251,172", "-c", changes,
                    "--gif", gif, "--view", view) == 0
        with Image.open(gif) as im:
            px = np.asarray(im.convert("RGB"))
        # of the map's pixels (the figure's white margin, title and legend apart)
        drawn = ~np.all(px == 255, axis=-1)
        grey[view] = np.all(px == (163, 163, 163), axis=-1).sum() / drawn.sum()
    assert grey["full"] > 0.8  # the whole map is mostly unknown
    assert grey["known"] < 0.5


def test_view_object_passes_through() -> None:
    from navlab.core.result import PlanResult, PlanStatus
    from navlab.viz import plot_result

    grid = GridMap.from_occupancy(np.zeros((20, 30), dtype=bool))
    r = PlanResult("bfs", PlanStatus.NO_PATH, (2, 2), (5, 5))
    fig = plot_result(grid, r, view=View(1, 11, 2, 9, 30, 20))
    assert fig.axes[0].get_xlim() == (0.5, 10.5)
    assert fig.axes[0].get_ylim() == (8.5, 1.5)
