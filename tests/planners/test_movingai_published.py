"""A* (and the other optimal planners) against MovingAI's published optimal lengths."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from navlab import GridMap, MoveModel, Problem, load_map, plan, read_scenarios, registry
from navlab.io import scenario_map_path
from navlab.io.builtin import data_path

SCEN_FILES = [
    "arena.map.scen", "brc000d.map.scen", "den312d.map.scen", "den312d-random-1.scen",
    "orz900d.map.scen", "maze512-1-9.map.scen", "random512-40-5.map.scen",
    "64room_005.map.scen", "Berlin_0_256.map.scen", "random-32-32-20-random-1.scen",
    "room-32-32-4-random-1.scen", "maze-32-32-2-even-1.scen",
]


def _close(cost: float, optimal: float) -> bool:
    return abs(cost - optimal) <= 1e-4 * max(1.0, optimal)


def _mismatches(scen_path: Path, algorithm: str, lines=None, **options):
    scen = read_scenarios(scen_path)
    grid = load_map(scenario_map_path(scen_path, scen[0]))
    rows = scen if lines is None else [scen[i] for i in lines]
    bad = []
    for s in rows:
        r = plan(grid, s.start, s.goal, algorithm=algorithm, **options)
        if not (r.found and _close(r.cost, s.optimal)):
            bad.append((s.line, s.optimal, r.cost))
    return len(rows), bad


#: The three files of more than 5,000 lines (maze512-1-9: 17,820) are checked on every
#: third line: their lines come sorted by bucket (path length), so a stride keeps every
#: bucket, long paths included, at a third of the time (every line of all three took
#: 4.5 of the suite's 17 CPU minutes). ``navlab bench FILE`` checks every line.
STRIDE = {"maze512-1-9.map.scen": 3, "orz900d.map.scen": 3, "random512-40-5.map.scen": 3}


def _lines(path: Path) -> list[int] | None:
    stride = STRIDE.get(path.name)
    return None if stride is None else list(range(0, len(read_scenarios(path)), stride))


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ["astar", "jps"])
@pytest.mark.parametrize("name", SCEN_FILES)
def test_reproduces_every_published_optimum(movingai_dir, name, algorithm):
    path = movingai_dir / name
    n, bad = _mismatches(path, algorithm, _lines(path))
    assert n > 0 and not bad, f"{len(bad)} of {n} lines differ, first: {bad[:5]}"


@pytest.mark.slow
@pytest.mark.parametrize("name", SCEN_FILES)
def test_classic_jps_reproduces_every_published_optimum(movingai_dir, name):
    """JPS without jump-point pruning (the default prunes), on every line too."""
    path = movingai_dir / name
    n, bad = _mismatches(path, "jps", _lines(path), pruning=False)
    assert n > 0 and not bad, f"{len(bad)} of {n} lines differ, first: {bad[:5]}"


def test_the_strided_files_keep_their_longest_bucket(movingai_dir):
    """A stride of 3 still reaches the last bucket (the longest paths) of each file."""
    for name in STRIDE:
        scen = read_scenarios(movingai_dir / name)
        lines = _lines(movingai_dir / name)
        assert {scen[i].bucket for i in lines} == {s.bucket for s in scen}


@pytest.mark.parametrize("name", ["den312d.map.scen", "Berlin_0_256.map.scen",
                                  "random512-40-5.map.scen", "maze512-1-9.map.scen",
                                  "orz900d.map.scen"])
def test_both_jps_rules_on_a_sample(movingai_dir, name):
    """Pruned and classic JPS on 40 seeded lines; pruning expands fewer jump points."""
    scen = read_scenarios(movingai_dir / name)
    lines = sorted(np.random.default_rng(7).choice(len(scen), size=40, replace=False).tolist())
    expanded = {}
    for pruning in (True, False):
        n, bad = _mismatches(movingai_dir / name, "jps", lines, pruning=pruning)
        assert not bad, f"pruning={pruning}: {len(bad)} of {n} lines differ, first: {bad[:5]}"
        grid = load_map(scenario_map_path(movingai_dir / name, scen[0]))
        expanded[pruning] = sum(
            plan(grid, scen[i].start, scen[i].goal, algorithm="jps", pruning=pruning).expanded
            for i in lines)
    # maze512-1-9's corridors are one cell wide: no diagonal move is legal there
    # (no corner cutting), so there is nothing to prune and the counts are equal
    if name.startswith("maze512"):
        assert expanded[True] == expanded[False], expanded
    else:
        assert expanded[True] < expanded[False], expanded


def _optimal_under_movingai() -> list[str]:
    """The planners that claim optimality under MovingAI's model (8-connected, sqrt 2)."""
    probe = Problem(GridMap.from_occupancy(np.zeros((2, 2), bool)), (0, 0), (1, 1), MoveModel())
    return [s.name for s in registry.specs() if s.is_optimal(probe, s.options)]


def test_the_optimal_planners_are_the_expected_ones():
    """The parametrization below is not empty, and holds the searches that promise optima."""
    assert {"dijkstra", "astar", "jps", "bidirectional"} <= set(_optimal_under_movingai())
    assert not {"bfs", "dfs", "greedy", "rrt"} & set(_optimal_under_movingai())


@pytest.mark.parametrize("algorithm", _optimal_under_movingai())
@pytest.mark.parametrize("name", ["den312d.map.scen", "Berlin_0_256.map.scen",
                                  "random512-40-5.map.scen", "maze512-1-9.map.scen"])
def test_every_optimal_planner_on_a_sample(movingai_dir, name, algorithm):
    """Each planner that claims optimality under MovingAI's model, on 40 seeded lines."""
    scen = read_scenarios(movingai_dir / name)
    grid = load_map(scenario_map_path(movingai_dir / name, scen[0]))
    probe = Problem(grid, scen[0].start, scen[0].goal, MoveModel())
    assert registry.get(algorithm).is_optimal(probe, registry.get(algorithm).options)
    lines = np.random.default_rng(2026).choice(len(scen), size=min(40, len(scen)), replace=False)
    n, bad = _mismatches(movingai_dir / name, algorithm, sorted(lines.tolist()))
    assert not bad, f"{len(bad)} of {n} lines differ, first: {bad[:5]}"


def test_packaged_arena_matches_published_optima_without_shared():
    """The copy inside the package (used by the demo) is checked on its own."""
    n, bad = _mismatches(data_path("arena.map.scen"), "astar")
    assert n == 130 and not bad


def test_pinned_expansion_counts_on_arena():
    """Regression pins: a change to the search order shows up here first.

    Counts from this implementation (ties broken by 4-ary heap order, neighbours in
    E, W, S, N, SE, SW, NE, NW order); change them only with a reason in the commit.
    """
    grid = load_map(data_path("arena.map"))
    scen = read_scenarios(data_path("arena.map.scen"))
    s = scen[121]
    got = {name: plan(grid, s.start, s.goal, algorithm=name).expanded
           for name in ("bfs", "dijkstra", "astar", "greedy", "bidirectional")}
    assert got == PINNED, got


PINNED = {"bfs": 1387, "dijkstra": 1779, "astar": 75, "greedy": 36, "bidirectional": 69}
