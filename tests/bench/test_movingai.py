"""The bench on the real MovingAI pairs: every optimal planner matches every published optimum.

Full files for the small maps, a seeded sample of the large ones (A* on every line of
every file is the slow test in tests/planners/test_movingai_published.py).
"""

from __future__ import annotations

import pytest

from navlab import MoveModel, Problem, registry
from navlab.bench import ResultStore, load_suite, run_bench

FULL = ["arena.map.scen", "den312d.map.scen", "den312d-random-1.scen",
        "random-32-32-20-random-1.scen", "room-32-32-4-random-1.scen",
        "maze-32-32-2-even-1.scen"]
SAMPLED = {"brc000d.map.scen": 120, "Berlin_0_256.map.scen": 120, "orz900d.map.scen": 30,
           "maze512-1-9.map.scen": 30, "random512-40-5.map.scen": 30,
           "64room_005.map.scen": 30}


def optimal_planners(suite):
    line = suite.lines[0]
    probe = Problem(suite.maps[line.map_key].grid, line.scenario.start, line.scenario.goal,
                    MoveModel())
    names = [s.name for s in registry.specs() if s.is_optimal(probe, s.options)]
    assert {"dijkstra", "astar"} <= set(names)
    return names


def check(suite):
    names = optimal_planners(suite)
    with ResultStore(":memory:") as store:
        out = run_bench(suite, names, store)
        rows = list(store.iter_rows())
    assert out.computed == len(rows) == len(suite) * len(names)
    assert all(r["claims_optimal"] == 1 for r in rows)
    bad = [(r["line"], r["algorithm"], r["cost"], r["optimal"]) for r in rows
           if r["matches_optimal"] != 1]
    assert not bad and not out.mismatches, f"{len(bad)} missed, first: {bad[:5]}"


@pytest.mark.parametrize("name", FULL)
def test_every_line_of_the_small_files(movingai_dir, name):
    suite = load_suite([movingai_dir / name])
    assert len(suite) == {"arena.map.scen": 130, "den312d.map.scen": 290}.get(name, len(suite))
    check(suite)


@pytest.mark.parametrize("name", sorted(SAMPLED))
def test_a_seeded_sample_of_the_large_files(movingai_dir, name):
    suite = load_suite([movingai_dir / name], sample=SAMPLED[name], seed=2026)
    assert len(suite) == SAMPLED[name]
    check(suite)
