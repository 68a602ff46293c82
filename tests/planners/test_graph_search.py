"""The graph-search planners against an independent reference (scipy's Dijkstra)."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import Budget, GridMap, InvalidOption, MoveModel, PlanStatus, Problem, plan, registry
from navlab.planners.graph.heuristics import HEURISTICS, heuristic_distance, is_admissible
from navlab.planners.graph.space import grid_graph
from tests.reference import assert_valid_path, distance, free_cells

MODELS = [
    dict(connectivity=8, diagonal_cost=math.sqrt(2), corner_cutting=False),
    dict(connectivity=8, diagonal_cost=math.sqrt(2), corner_cutting=True),
    dict(connectivity=8, diagonal_cost=1.0, corner_cutting=False),
    dict(connectivity=4, diagonal_cost=math.sqrt(2), corner_cutting=False),
    dict(connectivity=8, diagonal_cost=1.7, corner_cutting=False),
]


@st.composite
def problems(draw, with_cost=False, min_density=0.0):
    h = draw(st.integers(1, 18))
    w = draw(st.integers(1, 18))
    seed = draw(st.integers(0, 2**32 - 1))
    density = draw(st.floats(min_density, 0.5))
    rng = np.random.default_rng(seed)
    occ = rng.random((h, w)) < density
    cells = free_cells(occ)
    if not cells:
        occ[0, 0] = False
        cells = [(0, 0)]
    start = cells[draw(st.integers(0, len(cells) - 1))]
    goal = cells[draw(st.integers(0, len(cells) - 1))]
    cost = None
    if with_cost is True or (with_cost == "maybe" and draw(st.booleans())):
        cost = 1.0 + rng.random((h, w)) * draw(st.sampled_from([0.5, 3.0, 20.0]))
    model = draw(st.sampled_from(MODELS))
    return GridMap.from_occupancy(occ, cost=cost), start, goal, model


def _specs():
    return [s.name for s in registry.specs()]


def _grid_path_specs():
    """Planners whose path is a sequence of grid moves (not waypoints)."""
    return [s.name for s in registry.specs() if not s.continuous]


def _cell_search_specs():
    """Planners that expand cells one by one (expansion order, expansion budgets)."""
    return [s.name for s in registry.specs() if s.family in ("graph", "any-angle")]


@given(problems())
def test_optimal_planners_equal_reference_optimum(case):
    grid, start, goal, model = case
    ref = distance(grid.occupancy, start, goal, **model)
    problem = Problem(grid, start, goal, MoveModel(**model))
    for spec in registry.specs():
        if not (spec.supports(problem) and spec.is_optimal(problem, spec.options)):
            continue
        r = plan(grid, start, goal, algorithm=spec.name, **model)
        assert r.optimal, spec.name
        if math.isinf(ref):
            assert r.status is PlanStatus.NO_PATH, spec.name
            assert not r.found and len(r.path) == 0 and math.isinf(r.cost)
        else:
            assert r.found, spec.name
            assert math.isclose(r.cost, ref, rel_tol=1e-9, abs_tol=1e-9), (spec.name, r.cost, ref)
            assert_valid_path(grid, r, **model)


@given(problems(with_cost=True))
def test_cost_layer_optimum_equals_reference(case):
    grid, start, goal, model = case
    ref = distance(grid.occupancy, start, goal, cost=grid.cost, **model)
    for name in ("dijkstra", "astar", "bidirectional"):
        r = plan(grid, start, goal, algorithm=name, **model)
        if math.isinf(ref):
            assert not r.found
            continue
        assert math.isclose(r.cost, ref, rel_tol=1e-9, abs_tol=1e-9), (name, r.cost, ref)
        assert_valid_path(grid, r, **model)


@given(problems(with_cost="maybe"), st.sampled_from(_grid_path_specs()))
def test_every_planner_is_valid_and_complete(case, name):
    grid, start, goal, model = case
    ref = distance(grid.occupancy, start, goal, cost=grid.cost, **model)
    spec = registry.get(name)
    why = spec.requires(Problem(grid, start, goal, MoveModel(**model)))
    if why is not None:
        with pytest.raises(InvalidOption, match=re.escape(why)):
            plan(grid, start, goal, algorithm=name, **model)
        return
    r = plan(grid, start, goal, algorithm=name, **model)
    if math.isinf(ref):
        assert r.status is PlanStatus.NO_PATH
        return
    assert r.found, name
    assert_valid_path(grid, r, **model)
    assert r.cost >= ref - 1e-9 * max(1.0, ref)
    assert r.expanded >= 1 or start == goal
    assert r.generated >= r.expanded - 1
    assert r.max_frontier >= 1 or start == goal


@given(problems(), st.sampled_from([1.5, 2.0, 5.0]))
def test_weighted_astar_within_weight_of_optimum(case, w):
    grid, start, goal, model = case
    ref = distance(grid.occupancy, start, goal, **model)
    r = plan(grid, start, goal, algorithm="astar", weight=w, **model)
    if math.isinf(ref):
        assert not r.found
        return
    assert_valid_path(grid, r, **model)
    assert ref - 1e-9 <= r.cost <= w * ref + 1e-9
    assert not r.optimal


@given(problems())
def test_bfs_finds_fewest_moves(case):
    grid, start, goal, model = case
    hops = distance(grid.occupancy, start, goal, unit=True,
                    connectivity=model["connectivity"], corner_cutting=model["corner_cutting"])
    r = plan(grid, start, goal, algorithm="bfs", **model)
    if math.isinf(hops):
        assert not r.found
    else:
        assert r.steps == hops


@given(problems(), st.sampled_from(sorted(HEURISTICS)), st.sampled_from(["auto", "lifo", "depth", "none"]))
def test_astar_with_any_admissible_heuristic_is_optimal(case, heuristic, tie_break):
    grid, start, goal, model = case
    moves = MoveModel(**model)
    r = plan(grid, start, goal, algorithm="astar", heuristic=heuristic, tie_break=tie_break,
             **model)
    assert r.heuristic_admissible is is_admissible(heuristic, moves)
    ref = distance(grid.occupancy, start, goal, **model)
    if math.isinf(ref):
        assert not r.found
        return
    assert_valid_path(grid, r, **model)
    if r.heuristic_admissible:
        assert math.isclose(r.cost, ref, rel_tol=1e-9, abs_tol=1e-9)
        assert r.optimal
    else:
        assert not r.optimal
        assert any("not admissible" in n for n in r.notes)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("name", sorted(HEURISTICS))
def test_heuristic_admissibility_claims_match_free_space_distance(name, model):
    """A heuristic is admissible iff it never exceeds the true distance on an empty grid."""
    moves = MoveModel(**model)
    occ = np.zeros((7, 7), bool)
    over = False
    for gx in range(7):
        for gy in range(7):
            true = distance(occ, (0, 0), (gx, gy), **model)
            over |= heuristic_distance(name, gx, gy, moves) > true + 1e-12
    assert is_admissible(name, moves) is (not over)


def test_octile_is_exact_on_an_empty_grid():
    occ = np.zeros((9, 9), bool)
    for dc in (1.0, math.sqrt(2), 1.7, 2.0, 3.0):
        moves = MoveModel(diagonal_cost=dc)
        for gx, gy in [(8, 3), (2, 7), (5, 5), (0, 6)]:
            ref = distance(occ, (0, 0), (gx, gy), diagonal_cost=dc)
            assert math.isclose(heuristic_distance("octile", gx, gy, moves), ref)


def test_no_path_is_a_status_not_an_exception():
    occ = np.zeros((3, 5), bool)
    occ[:, 2] = True
    grid = GridMap.from_occupancy(occ)
    for name in [s.name for s in registry.specs() if s.family == "graph"]:
        r = plan(grid, (0, 0), (4, 2), algorithm=name)
        assert r.status is PlanStatus.NO_PATH and not r.found
        assert r.path.shape == (0, 2) and math.isinf(r.cost)
        # the whole left region (6 cells); bidirectional search stops when either side
        # runs dry, having expanded at most the smaller region plus its other side's share;
        # JPS expands only the jump points of that region
        if name == "bidirectional":
            assert 6 <= r.expanded <= 12
        elif name == "jps":
            assert 1 <= r.expanded <= 6
        else:
            assert r.expanded == 6


def test_corner_cutting_rule():
    # Two diagonal obstacles: the only way from (0, 0) to (1, 1) squeezes between them.
    occ = np.array([[0, 1], [1, 0]], bool)
    grid = GridMap.from_occupancy(occ)
    assert not plan(grid, (0, 0), (1, 1)).found
    r = plan(grid, (0, 0), (1, 1), corner_cutting=True)
    assert r.found and r.path.tolist() == [[0, 0], [1, 1]]
    # One obstacle beside the diagonal also forbids it without corner cutting.
    occ = np.array([[0, 1], [0, 0]], bool)
    r = plan(GridMap.from_occupancy(occ), (0, 0), (1, 1))
    assert r.path.tolist() == [[0, 0], [0, 1], [1, 1]] and r.cost == 2.0


def test_start_equals_goal():
    grid = GridMap.from_occupancy(np.zeros((3, 3), bool))
    for name in registry.names():
        r = plan(grid, (1, 1), (1, 1), algorithm=name, record=True)
        assert r.found and r.cost == 0.0 and r.path.tolist() == [[1, 1]] and r.steps == 0


@pytest.mark.parametrize("name", _cell_search_specs())
def test_expansion_order_is_recorded(name):
    rng = np.random.default_rng(7)
    occ = rng.random((30, 40)) < 0.2
    occ[0, 0] = occ[29, 39] = False
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, (0, 0), (39, 29), algorithm=name, record=True)
    order = r.expansion_order
    assert order is not None and order.shape == (r.expanded, 2)
    assert not grid.occupancy[order[:, 1], order[:, 0]].any()
    assert tuple(order[0]) in {(0, 0), (39, 29)}
    if name == "dstar-lite":  # searches from the goal
        assert tuple(order[0]) == (39, 29)
    if name not in ("bidirectional", "dstar-lite"):
        assert tuple(order[0]) == (0, 0)
        assert len({tuple(c) for c in order.tolist()}) == len(order)  # each cell once
    assert plan(grid, (0, 0), (39, 29), algorithm=name).expansion_order is None


def test_budget_expansion_limit():
    grid = GridMap.from_occupancy(np.zeros((50, 50), bool))
    for name in _cell_search_specs():
        limit = 1 if name == "jps" else 10  # JPS reaches this goal in 2 expansions
        r = plan(grid, (0, 0), (49, 49), algorithm=name, max_expansions=limit)
        if r.found:
            pytest.fail(f"{name} found a 49-step path in {limit} expansions")
        assert r.status is PlanStatus.EXPANSION_LIMIT and r.status.budget_reached
        assert r.expanded == limit
        assert r.path.shape == (0, 2)


def test_budget_resumes_across_chunks_without_changing_the_answer(monkeypatch):
    from navlab.core import budget as budget_mod

    rng = np.random.default_rng(3)
    occ = rng.random((60, 60)) < 0.3
    occ[0, 0] = occ[59, 59] = False
    grid = GridMap.from_occupancy(occ)
    whole = {n: plan(grid, (0, 0), (59, 59), algorithm=n) for n in registry.names()}
    monkeypatch.setattr(budget_mod._BudgetClock, "CHUNK", 7)  # pause every 7 expansions
    for name, ref in whole.items():
        r = plan(grid, (0, 0), (59, 59), algorithm=name, budget=Budget(cancel=lambda: False))
        assert r.status is ref.status
        assert r.expanded == ref.expanded and r.path.tolist() == ref.path.tolist(), name


def test_budget_time_limit_and_cancel():
    rng = np.random.default_rng(0)
    occ = rng.random((1500, 1500)) < 0.2
    occ[0, 0] = occ[-1, -1] = False
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, (0, 0), (1499, 1499), algorithm="dijkstra", time_limit=1e-4)
    assert r.status is PlanStatus.TIME_LIMIT
    r = plan(grid, (0, 0), (1499, 1499), algorithm="astar", budget=Budget(cancel=lambda: True))
    assert r.status is PlanStatus.CANCELLED and r.expanded == 0


def test_repeated_queries_reuse_buffers_and_stay_correct():
    rng = np.random.default_rng(11)
    occ = rng.random((25, 25)) < 0.3
    grid = GridMap.from_occupancy(occ)
    cells = free_cells(occ)
    graph = grid_graph(grid, MoveModel())
    for i in range(40):
        s = cells[rng.integers(len(cells))]
        g = cells[rng.integers(len(cells))]
        if i == 20:  # force the generation stamp to wrap around
            with graph.workspaces(2) as wss:
                for ws in wss:
                    ws.gen = np.uint32(0xFFFFFFF0)
        ref = distance(occ, s, g)
        for name in ("astar", "dijkstra", "bidirectional", "bfs"):
            r = plan(grid, s, g, algorithm=name)
            if math.isinf(ref):
                assert not r.found
            elif name != "bfs":
                assert math.isclose(r.cost, ref, rel_tol=1e-9), (i, name)
    assert grid_graph(grid, MoveModel()) is graph  # one graph per map and move model


def test_greedy_and_dfs_are_not_optimal_somewhere():
    """They must be allowed to return longer paths; check that the claim is honest."""
    occ = np.zeros((12, 12), bool)
    occ[2:10, 6] = True
    grid = GridMap.from_occupancy(occ)
    ref = distance(occ, (1, 6), (11, 6))
    dfs = plan(grid, (1, 6), (11, 6), algorithm="dfs")
    assert dfs.found and dfs.cost > ref and not dfs.optimal
    assert not registry.get("greedy").claims_optimal and not registry.get("dfs").claims_optimal


def test_depth_tie_break_saves_expansions_where_ties_abound():
    """On an open uniform-cost grid every cell inside the start-goal box ties on f."""
    grid = GridMap.from_occupancy(np.zeros((60, 60), bool))
    kw = dict(connectivity=4)
    depth = plan(grid, (0, 0), (59, 59), tie_break="depth", **kw)
    heap = plan(grid, (0, 0), (59, 59), tie_break="none", **kw)
    lifo = plan(grid, (0, 0), (59, 59), tie_break="lifo", **kw)
    auto = plan(grid, (0, 0), (59, 59), **kw)
    assert depth.cost == heap.cost == lifo.cost == auto.cost == 118
    assert depth.expanded == 119  # straight down the tie plateau, one cell per step
    assert heap.expanded > 3 * depth.expanded  # heap order wanders the plateau (580 today)
    assert lifo.expanded < heap.expanded / 2
    assert auto.expanded == lifo.expanded
    with pytest.raises(InvalidOption, match="tie_break"):
        plan(grid, (0, 0), (1, 1), tie_break="random")


@given(problems(with_cost="maybe"))
def test_distance_field_equals_reference(case):
    import scipy.sparse.csgraph

    from navlab import distance_field
    from tests.reference import csgraph

    grid, start, _, model = case
    d = distance_field(grid, start, **model)
    ref = scipy.sparse.csgraph.dijkstra(
        csgraph(grid.occupancy, cost=grid.cost, **model), indices=start[1] * grid.width + start[0]
    ).reshape(grid.shape)
    assert np.array_equal(np.isinf(d), np.isinf(ref))
    np.testing.assert_allclose(d[np.isfinite(d)], ref[np.isfinite(ref)], rtol=1e-9, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), w=st.integers(1, 40), n=st.integers(0, 60),
       has_cost=st.booleans())
def test_path_summary_follows_the_moves_like_a_division_per_cell(seed, w, n, has_cost):
    # path_summary walks the cells move by move (one division for the first cell);
    # the reference divides every index, and sums the costs in the same order
    from navlab.planners.graph import _core

    rng = np.random.default_rng(seed)
    wp, hp = w + 2, 50
    moves = [1, -1, wp, -wp, wp + 1, wp - 1, 1 - wp, -wp - 1]
    x = int(rng.integers(0, wp * hp))
    path = [x]
    for _ in range(n):  # mostly single moves, now and then a jump of any size
        x += moves[rng.integers(8)] if rng.random() < 0.9 else int(rng.integers(-3 * wp, 3 * wp))
        x = abs(x)  # indices stay on the padded grid's side of zero
        path.append(x)
    path = np.array(path, dtype=np.int64)
    cost = rng.uniform(1, 3, int(path.max(initial=0)) + 1)
    cells, total, length = _core.path_summary(path, wp, 1.5, cost, has_cost)
    r, c = np.divmod(path, wp)
    np.testing.assert_array_equal(cells, np.stack([c - 1, r - 1], axis=1))
    ref, straight, diagonal = 0.0, 0, 0
    for a, b in itertools.pairwise(path.tolist()):
        d = 1.0 if abs(b - a) in (1, wp) else 1.5
        straight += d == 1.0
        diagonal += d != 1.0
        ref += d * (0.5 * (cost[a] + cost[b]) if has_cost else 1.0)
    assert total == ref and length == straight + np.sqrt(2.0) * diagonal
