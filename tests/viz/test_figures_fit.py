"""Every figure kind navlab draws, on a small and a large map: nothing leaves the figure.

The kinds: plan pictures (grid, any-angle, sampling, roadmap, field planners; found, no
path, stopped at the budget), comparisons of every family, robot plans (one panel and
two, with post-processing), simulator runs (one run with its speed colour bar, several
runs) and GIF frames, value-iteration pictures (policy, executions), re-planning GIF
frames, the benchmark report's plot, and the demo's robot and uncertainty pictures. The
small map is a 12x10 grid with an unknown border, the large one the synthetic SLAM map
(384x384 cells, a 4 m room in a 19.2 m unknown image).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.legend import Legend

from navlab.core.grid import GridMap
from navlab.planners.api import plan
from navlab.viz import plot_comparison, plot_result, plot_robot_plans
from tests.viz.fit import assert_fits, outside, overlapping_titles
from tests.viz.slam_map import GOAL_XY, RADIUS, START_XY, slam_room, write_slam_room


def small_map() -> GridMap:
    occ = np.zeros((10, 12), dtype=bool)
    occ[2:8, 5] = True
    unknown = np.zeros_like(occ)
    unknown[:, 10:] = True
    unknown[9, :] = True
    return GridMap.from_occupancy(occ | unknown, unknown=unknown, resolution=0.1,
                                  name="small")


MAPS = {
    "small": (small_map, (1, 4), (8, 4)),
    "large": (slam_room, (170, 210), (251, 172)),
}


@pytest.fixture(scope="module", params=sorted(MAPS))
def case(request: Any) -> tuple[str, GridMap, tuple[int, int], tuple[int, int]]:
    make, s, g = MAPS[request.param]
    return request.param, make(), s, g


# ------------------------------------------------------------------ self-test
def test_checker_catches_a_legend_off_the_edges() -> None:
    from matplotlib.patches import Patch

    fig = Figure(figsize=(3.0, 2.0), dpi=100, layout="constrained")
    fig.add_subplot().plot([0, 1], [0, 1])
    fig.legend(handles=[Patch(label=f"a long legend entry number {i}") for i in range(4)],
               loc="outside lower center", ncols=4)
    assert any("Legend" in b for b in outside(fig))
    fig = Figure(figsize=(3.0, 2.0), dpi=100, layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.set_title("a title much wider than its panel is")
    ax2.set_title("and its neighbour's title")
    assert overlapping_titles(fig)


# ------------------------------------------------------------------ plan pictures
@pytest.mark.parametrize("algorithm, opts", [
    ("astar", {}), ("theta-star", {}), ("prm", {"seed": 1}), ("rrt-connect", {"seed": 1}),
    ("potential-field", {}),
])
def test_plan_picture_fits(case, algorithm: str, opts: dict) -> None:
    _name, grid, s, g = case
    r = plan(grid, s, g, algorithm, record=True, **opts)
    assert_fits(plot_result(grid, r))


def test_no_path_and_budget_pictures_fit(case) -> None:
    _name, grid, s, g = case
    walled = grid.occupancy.copy()
    gx, gy = g
    walled[gy - 1:gy + 2, gx - 1:gx + 2] = True
    walled[gy, gx] = False
    boxed = grid.replace(occupancy=walled)
    r = plan(boxed, s, g, "bfs", record=True)
    assert r.status.value == "no_path"
    assert_fits(plot_result(boxed, r))
    r = plan(grid, s, g, "astar", record=True, max_expansions=0)
    assert r.status.budget_reached
    assert_fits(plot_result(grid, r))


def test_comparison_fits(case) -> None:
    _name, grid, s, g = case
    names = ["bfs", "dijkstra", "astar", "jps", "theta-star", "rrt-star", "prm",
             "visibility-graph", "voronoi", "potential-field"]
    from navlab.planners.api import compare

    results = compare(grid, s, g, names, record=True, seed=1, iterations=300)
    assert_fits(plot_comparison(grid, results))
    assert_fits(plot_comparison(grid, results[:2], suptitle="a suptitle long enough to need "
                                "wrapping on a two-panel figure of a map, with more words"))


# ------------------------------------------------------------------ robot pictures
def test_robot_pictures_fit(case) -> None:
    from navlab.cspace import CSpace
    from navlab.path import postprocess
    from navlab.planners.objectives import plan_in_space

    _name, grid, s, g = case
    space = CSpace(grid, 0.11 if grid.width > 100 else 0.04)
    plans = [plan_in_space(space, s, g, objective=o) for o in ("shortest", "safest")]
    assert all(p.found for p in plans)
    procs = [postprocess(p.result.path, space, shortcut_path=True, grid=p.planning_grid)
             for p in plans]
    assert_fits(plot_robot_plans(plans[:1]))
    assert_fits(plot_robot_plans(plans[1:], processed=procs[1:]))
    assert_fits(plot_robot_plans(plans, processed=procs, suptitle="Robot scenario: "
                                 "a long suptitle, as the demo writes, with its notes "
                                 "(dashed: planned cells; dots: post-processed waypoints)"))


def test_demo_robot_and_uncertainty_pictures_fit(tmp_path: Path, monkeypatch) -> None:
    import navlab.viz.mdp as vmdp
    import navlab.viz.robot as vrobot
    from navlab.bench.demo import DemoReport, robot_arena_section, uncertainty_section

    figs: list[Figure] = []

    def keep(fig: Figure, path: Any, **kw: Any) -> Path:
        figs.append(fig)
        return Path(path)

    monkeypatch.setattr(vrobot, "save_figure", keep)
    monkeypatch.setattr(vmdp, "save_figure", keep)
    report = DemoReport()
    robot_arena_section(tmp_path, lambda text="": None, report)
    uncertainty_section(tmp_path, lambda text="": None, report, episodes=30)
    assert len(figs) == 2
    for fig in figs:
        assert_fits(fig)


# ------------------------------------------------------------------ simulator
@pytest.fixture(scope="module")
def sim_runs(tmp_path_factory) -> dict[str, list[Any]]:
    from navlab.sim.navigator import simulate
    from navlab.sim.scenario import load_scenario

    folder = tmp_path_factory.mktemp("slam")
    write_slam_room(folder)
    (folder / "scenario.yaml").write_text(
        "name: slam-room\nmap: {file: slam-room.yaml}\n"
        "world: {add: [{box: [0.6, -1.2, 0.9, -0.5]}]}\n"
        f"robot: {{kind: diff-drive, radius: {RADIUS}, max_speed: 0.5}}\n"
        f"start: [{START_XY[0]}, {START_XY[1]}]\ngoal: [{GOAL_XY[0]}, {GOAL_XY[1]}]\n"
        "sim: {time_limit: 3}\n")
    out = {}
    for key, name in (("small", "corridor-box"), ("large", str(folder / "scenario.yaml"))):
        scen = load_scenario(name).with_overrides(time_limit=3.0)
        out[key] = [simulate(scen, seed=0, record=True, scan_every=scen.sim.dt),
                    simulate(scen, seed=1)]
    return out


@pytest.mark.parametrize("key", ["small", "large"])
def test_simulator_pictures_fit(sim_runs, key: str) -> None:
    from navlab.viz.sim import _Animation, plot_run

    runs = sim_runs[key]
    assert_fits(plot_run(runs[0]))
    assert_fits(plot_run(runs))
    anim = _Animation(runs[0], max_frames=5, width=7.0, dpi=80, view="known")
    for k in (anim.frames[0], anim.frames[-1]):
        anim.draw(k)
        assert_fits(anim.fig)


# ------------------------------------------------------------------ value iteration
def test_policy_pictures_fit(case) -> None:
    from navlab.mdp import GridMDP, compare_execution, most_likely_path, value_iteration
    from navlab.viz.mdp import _execution_figure, _policy_figure

    _name, grid, s, g = case
    vi = value_iteration(GridMDP(grid, g, slip=0.2, collision_cost=5.0))
    likely = most_likely_path(vi.mdp, vi.policy, s)
    assert_fits(_policy_figure(vi))
    assert_fits(_policy_figure(vi, start=s, likely=likely))
    cmp = compare_execution(grid, s, g, slip=0.2, collision_cost=5.0, episodes=20,
                            optimal=vi)
    assert_fits(_execution_figure(cmp))


# ------------------------------------------------------------------ re-planning GIF
def test_replan_frames_fit_their_captions(case) -> None:
    from navlab.io.changes import ChangeStep
    from navlab.planners.incremental.replay import replay
    from navlab.viz.replan import _ReplayFigure, replay_frames

    _name, grid, s, g = case
    mid = ((s[0] + g[0]) // 2, s[1])
    steps = [ChangeStep(s, blocked=(mid,)), ChangeStep(s, freed=(mid,))]
    out = replay(grid, s, g, steps, "dstar-lite", record=True)
    frames = replay_frames(out, grid=grid)
    assert len({f.shape for f in frames}) == 1 and len(frames) == len(out)
    fig = _ReplayFigure(out, grid=grid, view="known")
    for i, st in enumerate(out):
        fig.draw(i)
        # the step counter, what changed and the cost, inside the frame, on every frame
        title = fig.ax.title.get_text()
        assert f"step {st.step} of {out[-1].step}" in title
        assert not outside(fig.fig), outside(fig.fig)
    labels = [t.get_text() for leg in fig.fig.legends for t in leg.get_texts()]
    assert {"robot", "goal", "path", "blocked in this step"} <= set(labels)
    assert fig.ax.get_xlabel() in ("x (cells)", "x (m)")


# ------------------------------------------------------------------ benchmark report
@pytest.mark.parametrize("n", [5, 3000])
def test_bench_report_plot_fits(n: int) -> None:
    from navlab.bench.report import plot_against_length

    rng = np.random.default_rng(0)
    rows = [dict(algorithm=a, optimal=float(x), bucket=int(x) // 4, time_ms=float(t),
                 expanded=int(e))
            for a in ("astar", "dijkstra", "jps", "bidirectional")
            for x, t, e in zip(rng.uniform(1, 500, n), rng.uniform(0.01, 50, n),
                               rng.integers(1, 10**6, n), strict=True)]
    for metric in ("time_ms", "expanded"):
        assert_fits(plot_against_length(rows, metric))


# ------------------------------------------------------------------ legends
def _legend_labels(fig: Figure) -> list[str]:
    legs: list[Legend] = list(fig.legends)
    return [t.get_text().replace("\n", " ") for leg in legs for t in leg.get_texts()]


def test_unknown_cells_have_a_legend_entry(case) -> None:
    _name, grid, s, g = case
    r = plan(grid, s, g, "astar")
    assert "unknown, planned as blocked" in _legend_labels(plot_result(grid, r))
    free = grid.replace(occupancy=grid.occupancy & ~grid.unknown)
    r = plan(free, s, g, "astar")
    labels = _legend_labels(plot_result(free, r))
    assert "unknown, planned as free" in labels
    assert "unknown, planned as blocked" not in labels
