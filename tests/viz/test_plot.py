from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.result import PlanResult, PlanStatus
from navlab.viz import (
    draw_map,
    draw_result,
    expansion_image,
    plot_comparison,
    plot_result,
    save_figure,
)
from navlab.viz.plot import PATH_COLOR

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


# ----------------------------------------------------------------- fixtures
@pytest.fixture
def grid() -> GridMap:
    occ = np.zeros((8, 10), dtype=bool)
    occ[1:7, 4] = True  # a wall in column 4, open at rows 0 and 7
    return GridMap.from_occupancy(occ, name="wall")


def _found(algorithm: str = "astar", order: bool = True) -> PlanResult:
    # start (1, 3) -> up to row 0, across the gap, down to (7, 3)
    path = [(1, 3), (1, 2), (1, 1), (1, 0), (2, 0), (3, 0), (4, 0), (5, 0), (6, 0)]
    path += [(7, 0), (7, 1), (7, 2), (7, 3)]
    exp = np.array([*path[:-1], (0, 3), (2, 3), (0, 2)], dtype=np.int64) if order else None
    return PlanResult(
        algorithm,
        PlanStatus.FOUND,
        (1, 3),
        (7, 3),
        path=np.array(path, dtype=np.int64),
        cost=12.0,
        length=12.0,
        expanded=0 if exp is None else len(exp),
        expansion_order=exp,
    )


def _no_path(order: bool = True) -> PlanResult:
    exp = np.array([(1, 3), (0, 3), (2, 3), (1, 2)], dtype=np.int64) if order else None
    return PlanResult("bfs", PlanStatus.NO_PATH, (1, 3), (7, 3), expansion_order=exp, expanded=96)


def _render(fig: Figure) -> np.ndarray:
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].astype(float) / 255.0


def _pixel(fig: Figure, img: np.ndarray, ax, cell: tuple[float, float]) -> np.ndarray:
    px, py = ax.transData.transform(cell)
    row = round(img.shape[0] - py)
    col = round(px)
    return img[row, col]


# ----------------------------------------------------------- expansion_image
def test_expansion_image_ranks(grid: GridMap) -> None:
    order = np.array([(0, 0), (1, 0), (2, 0), (3, 0), (0, 1)])
    img = expansion_image(grid, order)
    assert img.shape == (grid.height, grid.width)
    assert img.dtype == np.float64
    assert img[0, 0] == 0.0  # first expanded
    assert img[1, 0] == 1.0  # last expanded: cell (0, 1) is row 1, col 0
    np.testing.assert_allclose([img[0, 1], img[0, 2], img[0, 3]], [0.25, 0.5, 0.75])
    assert np.isnan(img).sum() == grid.width * grid.height - 5


def test_expansion_image_duplicates_keep_first(grid: GridMap) -> None:
    order = np.array([(0, 0), (5, 5), (1, 0), (0, 0), (5, 5), (2, 0)])
    img = expansion_image(grid, order)
    # distinct in first-seen order: (0,0), (5,5), (1,0), (2,0)
    assert img[0, 0] == 0.0
    assert img[5, 5] == pytest.approx(1 / 3)
    assert img[0, 1] == pytest.approx(2 / 3)
    assert img[0, 2] == 1.0
    assert (~np.isnan(img)).sum() == 4


def test_expansion_image_last_entry_duplicate(grid: GridMap) -> None:
    img = expansion_image(grid, [(0, 0), (1, 0), (0, 0)])
    assert img[0, 0] == 0.0
    assert img[0, 1] == 1.0


@pytest.mark.parametrize("order", [None, np.zeros((0, 2), dtype=np.int64), []])
def test_expansion_image_empty(grid: GridMap, order) -> None:
    assert np.isnan(expansion_image(grid, order)).all()


def test_expansion_image_single_cell(grid: GridMap) -> None:
    img = expansion_image(grid, [(3, 2)])
    assert img[2, 3] == 0.0
    assert (~np.isnan(img)).sum() == 1


@pytest.mark.parametrize("cell", [(10, 0), (0, 8), (-1, 0)])
def test_expansion_image_off_map(grid: GridMap, cell) -> None:
    with pytest.raises(InvalidOption, match=f"{cell[0]},{cell[1]}"):
        expansion_image(grid, [(0, 0), cell])


def test_expansion_image_bad_shape(grid: GridMap) -> None:
    with pytest.raises(InvalidOption, match="shape"):
        expansion_image(grid, np.zeros((4, 3), dtype=int))


def test_expansion_image_large_is_fast() -> None:
    g = GridMap.from_occupancy(np.zeros((1024, 1024), dtype=bool))
    rng = np.random.default_rng(1)
    order = rng.integers(0, 1024, size=(200_000, 2))
    t0 = time.perf_counter()
    img = expansion_image(g, order)
    assert time.perf_counter() - t0 < 2.0
    vals = img[~np.isnan(img)]
    assert vals.min() == 0.0
    assert vals.max() == 1.0
    assert len(vals) == len(np.unique(order, axis=0))


# ------------------------------------------------------------------ draw_map
def test_draw_map_axes_and_layers() -> None:
    occ = np.zeros((5, 6), dtype=bool)
    occ[0, 0] = True
    unknown = np.zeros_like(occ)
    unknown[4, 5] = True
    cost = np.ones(occ.shape)
    cost[2, 3] = 5.0
    g = GridMap.from_occupancy(occ, cost=cost, unknown=unknown)
    fig = Figure()
    ax = fig.add_subplot()
    assert draw_map(ax, g) is ax
    assert ax.get_xlim() == (-0.5, 5.5)
    assert ax.get_ylim() == (4.5, -0.5)  # row 0 at the top
    assert ax.get_aspect() == 1.0
    (im,) = ax.images
    assert im.get_extent() == [-0.5, 5.5, 4.5, -0.5]
    rgba = np.asarray(im.get_array())
    obstacle, free, tinted, unk = rgba[0, 0], rgba[1, 1], rgba[2, 3], rgba[4, 5]
    assert obstacle[:3].sum() < 0.6  # dark
    assert free[:3].min() > 0.85  # light
    assert not np.allclose(tinted, free)  # the cost layer shows
    assert tinted[:3].min() > 0.5  # ... as a light tint
    assert not np.allclose(unk, free)
    assert not np.allclose(unk, obstacle)
    # small map: faint cell grid on the cell borders
    np.testing.assert_array_equal(ax.get_xticks(minor=True), np.arange(-0.5, 6, 1.0))
    np.testing.assert_array_equal(ax.get_yticks(minor=True), np.arange(-0.5, 5, 1.0))


def test_draw_map_show_cost_false() -> None:
    cost = np.ones((3, 3))
    cost[1, 1] = 4.0
    g = GridMap.from_occupancy(np.zeros((3, 3), dtype=bool), cost=cost)
    ax = Figure().add_subplot()
    draw_map(ax, g, show_cost=False)
    rgba = np.asarray(ax.images[0].get_array())
    np.testing.assert_allclose(rgba[1, 1], rgba[0, 0])


def test_draw_map_no_cell_grid_on_large_maps() -> None:
    g = GridMap.from_occupancy(np.zeros((50, 60), dtype=bool))
    ax = Figure().add_subplot()
    draw_map(ax, g)
    assert len(ax.get_xticks(minor=True)) == 0


# --------------------------------------------------------------- draw_result
def test_draw_result_titles(grid: GridMap) -> None:
    ax = Figure().add_subplot()
    draw_result(ax, grid, _found())
    assert ax.get_title() == "astar: cost 12.00, 12 steps, 15 expanded"
    ax = Figure().add_subplot()
    draw_result(ax, grid, _no_path())
    assert ax.get_title() == "bfs: no path, 96 expanded"
    ax = Figure().add_subplot()
    limited = PlanResult("wastar", PlanStatus.EXPANSION_LIMIT, (0, 0), (9, 7), expanded=50)
    draw_result(ax, grid, limited, title="custom")
    assert ax.get_title() == "custom"
    ax = Figure().add_subplot()
    draw_result(ax, grid, limited)
    assert ax.get_title() == "wastar: expansion limit, 50 expanded"


def test_draw_result_no_path_draws_no_path_line(grid: GridMap) -> None:
    ax = Figure().add_subplot()
    draw_result(ax, grid, _no_path())
    labels = [line.get_label() for line in ax.lines]
    assert "path" not in labels
    assert "start" in labels and "goal" in labels
    assert len(ax.images) == 2  # map + expansion overlay


def test_draw_result_show_expanded_false(grid: GridMap) -> None:
    ax = Figure().add_subplot()
    draw_result(ax, grid, _found(), show_expanded=False)
    assert len(ax.images) == 1


def test_draw_result_overlay_shading_order(grid: GridMap) -> None:
    ax = Figure().add_subplot()
    draw_result(ax, grid, _found())
    overlay = np.asarray(ax.images[1].get_array())
    first, last = overlay[3, 1], overlay[2, 0]  # cells (1, 3) first, (0, 2) last
    assert first[3] > 0 and last[3] > 0
    assert first[:3].sum() > last[:3].sum()  # early light, late dark
    assert overlay[5, 9, 3] == 0  # unexpanded: transparent


# --------------------------------------------------------------- plot_result
def test_plot_result_writes_png(grid: GridMap, tmp_path: Path) -> None:
    out = tmp_path / "sub" / "dir" / "astar.png"
    fig = plot_result(grid, _found(), out)
    assert isinstance(fig, Figure)
    data = out.read_bytes()
    assert data[:8] == PNG_MAGIC
    img = mpimg.imread(out)
    w, h = fig.get_size_inches() * fig.dpi
    assert img.shape[:2] == (round(h), round(w))
    assert len(fig.axes) == 2  # panel + expansion colorbar


def test_plot_result_options(grid: GridMap, tmp_path: Path) -> None:
    fig = plot_result(grid, _found(order=False))
    assert len(fig.axes) == 1  # nothing shaded: no colorbar
    fig = plot_result(grid, _found(), colorbar=False)
    assert len(fig.axes) == 1
    fig = plot_result(grid, _found(), show_expanded=False)
    assert len(fig.axes) == 1
    out = tmp_path / "x.png"
    fig = plot_result(grid, _found(), out, figsize=(4.0, 3.0), dpi=50, title="t")
    assert mpimg.imread(out).shape[:2] == (150, 200)
    assert fig.axes[0].get_title() == "t"


def test_path_pixels_drawn_in_path_colour(grid: GridMap) -> None:
    fig = plot_result(grid, _found(order=False), dpi=100)
    ax = fig.axes[0]
    img = _render(fig)
    on_path = _pixel(fig, img, ax, (4, 0))  # the gap cell, mid-path
    free = _pixel(fig, img, ax, (9, 6))  # unexpanded free cell
    np.testing.assert_allclose(on_path, to_rgb(PATH_COLOR), atol=0.03)
    assert np.abs(on_path - free).max() > 0.3


def test_path_colour_option(grid: GridMap) -> None:
    fig = plot_result(grid, _found(), path_color="#00ff00")
    ax = fig.axes[0]
    img = _render(fig)
    np.testing.assert_allclose(_pixel(fig, img, ax, (4, 0)), (0, 1, 0), atol=0.03)


def test_no_path_result_pixels(grid: GridMap) -> None:
    fig = plot_result(grid, _no_path(order=False))
    ax = fig.axes[0]
    img = _render(fig)
    # where the found path would go, the map is plain free
    np.testing.assert_allclose(_pixel(fig, img, ax, (5, 0)), _pixel(fig, img, ax, (9, 6)))


def test_large_map_draws_fast_without_patches(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    occ = rng.random((1024, 1024)) < 0.2
    occ[0, 0] = occ[1000, 1000] = False
    g = GridMap.from_occupancy(occ, name="big")
    free = np.argwhere(~occ)[:100_000]  # (row, col)
    order = free[:, ::-1].astype(np.int64)
    path = np.array([(i, i) for i in range(0, 1001)], dtype=np.int64)
    r = PlanResult(
        "astar",
        PlanStatus.FOUND,
        (0, 0),
        (1000, 1000),
        path=path,
        cost=1.0e3,
        expansion_order=order,
    )
    t0 = time.perf_counter()
    fig = plot_comparison(g, [r, r], tmp_path / "big.png")
    elapsed = time.perf_counter() - t0
    assert elapsed < 20.0
    for ax in fig.axes[:2]:
        assert len(ax.patches) == 0
        assert len(ax.collections) == 0
        assert len(ax.images) == 2
    assert mpimg.imread(tmp_path / "big.png").shape[0] > 300


# ----------------------------------------------------------- plot_comparison
def test_plot_comparison_panels_and_colorbar(grid: GridMap, tmp_path: Path) -> None:
    results = [_found("astar"), _no_path(), _found("dijkstra"), _found("bfs")]
    out = tmp_path / "cmp.png"
    fig = plot_comparison(grid, results, out)
    assert out.read_bytes()[:8] == PNG_MAGIC
    w, h = fig.get_size_inches() * fig.dpi
    assert mpimg.imread(out).shape[:2] == (round(h), round(w))
    # 4 panels + 1 colorbar; the 2 unused slots of the 2x3 layout are removed
    assert len(fig.axes) == 5
    titles = [ax.get_title() for ax in fig.axes[:4]]
    assert titles[0].startswith("astar:")
    assert titles[1] == "bfs: no path, 96 expanded"
    assert fig.axes[4].get_ylabel() == "expansion order"
    sup = fig.get_suptitle()
    assert "wall" in sup and "(1, 3)" in sup and "(7, 3)" in sup


def test_plot_comparison_without_orders_has_no_colorbar(grid: GridMap) -> None:
    fig = plot_comparison(grid, [_found(order=False), _no_path(order=False)])
    assert len(fig.axes) == 2
    fig = plot_comparison(grid, [_found(), _no_path()], show_expanded=False)
    assert len(fig.axes) == 2


def test_plot_comparison_layout(grid: GridMap) -> None:
    results = [_found() for _ in range(4)]
    fig = plot_comparison(grid, results, ncols=2, suptitle="my title")
    panels = fig.axes[:4]
    gs = [ax.get_subplotspec() for ax in panels]
    assert [(s.rowspan.start, s.colspan.start) for s in gs] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert fig.get_suptitle() == "my title"
    fig = plot_comparison(grid, [_found()])
    assert len(fig.axes) == 2


def test_plot_comparison_mixed_queries_suptitle(grid: GridMap) -> None:
    other = PlanResult("bfs", PlanStatus.NO_PATH, (0, 0), (9, 7))
    fig = plot_comparison(grid, [_found(), other])
    assert fig.get_suptitle() == "wall (10x8)"


def test_plot_comparison_figure_size_sensible(grid: GridMap) -> None:
    big = GridMap.from_occupancy(np.zeros((1024, 1024), dtype=bool))
    for g in (grid, big):
        for n in (1, 3, 5):
            fig = plot_comparison(g, [_no_path(order=False)] * n)
            w, h = fig.get_size_inches()
            assert 3 <= w <= 16
            assert 2 <= h <= 14


@pytest.mark.parametrize("ncols", [0, -1, 1.5])
def test_plot_comparison_bad_ncols(grid: GridMap, ncols) -> None:
    with pytest.raises(InvalidOption, match="ncols"):
        plot_comparison(grid, [_found()], ncols=ncols)


def test_plot_comparison_empty(grid: GridMap) -> None:
    with pytest.raises(InvalidOption):
        plot_comparison(grid, [])


# --------------------------------------------------------------- save_figure
@pytest.mark.parametrize("name", ["fig.xyz", "fig", "fig.png.bak"])
def test_save_figure_bad_suffix(tmp_path: Path, name: str) -> None:
    fig = Figure()
    target = tmp_path / "new" / name
    with pytest.raises(InvalidOption, match=name.replace(".", r"\.")):
        save_figure(fig, target)
    assert not (tmp_path / "new").exists()


def test_save_figure_atomic_leaves_no_temp_files(grid: GridMap, tmp_path: Path) -> None:
    fig = plot_result(grid, _found())
    out = tmp_path / "a" / "b.png"
    assert save_figure(fig, out) == out
    assert save_figure(fig, str(out)) == out  # overwrite
    assert [p.name for p in out.parent.iterdir()] == ["b.png"]
    assert out.read_bytes()[:8] == PNG_MAGIC
    svg = save_figure(fig, tmp_path / "a" / "b.SVG")
    assert b"<svg" in svg.read_bytes()[:500]
    assert sorted(p.name for p in out.parent.iterdir()) == ["b.SVG", "b.png"]


def test_save_figure_interrupted_keeps_old_file(grid: GridMap, tmp_path: Path, monkeypatch) -> None:
    fig = plot_result(grid, _found())
    out = tmp_path / "keep.png"
    save_figure(fig, out)
    before = out.read_bytes()

    def boom(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(fig, "savefig", boom)
    with pytest.raises(KeyboardInterrupt):
        save_figure(fig, out)
    assert out.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.png"]


def test_save_figure_dpi(tmp_path: Path) -> None:
    fig = Figure(figsize=(2, 1), dpi=100)
    fig.add_subplot()
    save_figure(fig, tmp_path / "d.png", dpi=60)
    assert mpimg.imread(tmp_path / "d.png").shape[:2] == (60, 120)


# ----------------------------------------------------------------- hygiene
def test_viz_does_not_import_pyplot() -> None:
    code = (
        "import sys, numpy as np\n"
        "import navlab.viz as v\n"
        "from navlab.core.grid import GridMap\n"
        "from navlab.core.result import PlanResult, PlanStatus\n"
        "g = GridMap.from_occupancy(np.zeros((3, 3), bool))\n"
        "r = PlanResult('bfs', PlanStatus.NO_PATH, (0, 0), (2, 2),\n"
        "               expansion_order=np.array([(0, 0)]))\n"
        "v.plot_comparison(g, [r, r]); v.plot_result(g, r)\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
    )
    subprocess.run([sys.executable, "-W", "error", "-c", code], check=True, timeout=120)
