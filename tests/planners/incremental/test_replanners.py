"""LPA* and D* Lite against A* from scratch (and scipy's Dijkstra) on maps that change."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from navlab import Budget, GridMap, InvalidOption, MoveModel, PlanStatus, plan
from navlab.path.validate import check_path
from navlab.planners.incremental import REPLANNERS, DStarLite, LPAStar, make_replanner
from tests.planners.test_graph_search import MODELS
from tests.reference import distance, free_cells

NAMES = list(REPLANNERS)  # dstar-lite, lpastar, astar (from scratch)


@st.composite
def worlds(draw):
    h = draw(st.integers(2, 16))
    w = draw(st.integers(2, 16))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.4))
    cells = free_cells(occ)
    if len(cells) < 2:
        occ[0, 0] = occ[-1, -1] = False
        cells = free_cells(occ)
    start = cells[draw(st.integers(0, len(cells) - 1))]
    goal = cells[draw(st.integers(0, len(cells) - 1))]
    cost = None
    if draw(st.booleans()):
        cost = 1.0 + rng.random((h, w)) * draw(st.sampled_from([0.5, 4.0]))
    return GridMap.from_occupancy(occ, cost=cost), start, goal, draw(st.sampled_from(MODELS))


def reference(rp, model):
    """Optimal cost on the re-planner's current map, from its robot cell (scipy)."""
    occ = rp.occupancy
    (sx, sy), (gx, gy) = rp.start, rp.goal
    if occ[sy, sx] or occ[gy, gx]:
        return math.inf
    grid = rp.grid()
    return distance(occ, rp.start, rp.goal, cost=grid.cost, **model)


def check(rp, r, model, ref):
    moves = MoveModel(**model)
    if math.isinf(ref):
        assert r.status is PlanStatus.NO_PATH and not r.found, (rp.algorithm, r)
        return
    assert r.found, (rp.algorithm, r, ref)
    assert math.isclose(r.cost, ref, rel_tol=1e-9, abs_tol=1e-9), (rp.algorithm, r.cost, ref)
    assert tuple(r.path[0]) == rp.start and tuple(r.path[-1]) == rp.goal
    c = check_path(rp.grid(), r.path, moves)
    assert c.valid, c.problems
    assert math.isclose(c.cost, r.cost, rel_tol=1e-12, abs_tol=1e-12)


@given(worlds(), st.data())
def test_costs_equal_astar_from_scratch_after_any_changes(world, data):
    """Blocking, freeing and re-costing cells near the robot and far, the robot moving."""
    grid, start, goal, model = world
    rps = [make_replanner(n, grid, start, goal, **model) for n in NAMES]
    for rp in rps:
        check(rp, rp.replan(), model, reference(rp, model))
    h, w = grid.shape
    for _ in range(data.draw(st.integers(1, 8), label="steps")):
        lead = rps[0]  # the robot follows D* Lite's path
        if lead.found and len(lead.path) > 1:
            k = data.draw(st.integers(0, min(3, len(lead.path) - 1)), label="advance")
            pos = tuple(int(v) for v in lead.path[k])
        else:
            free = free_cells(lead.occupancy) or [lead.start]
            pos = free[data.draw(st.integers(0, len(free) - 1), label="jump")]
        near = data.draw(st.booleans(), label="near")
        n = data.draw(st.integers(1, 6), label="count")
        cells = []
        for _ in range(n):
            if near:
                x = min(max(pos[0] + data.draw(st.integers(-2, 2)), 0), w - 1)
                y = min(max(pos[1] + data.draw(st.integers(-2, 2)), 0), h - 1)
            else:
                x, y = data.draw(st.integers(0, w - 1)), data.draw(st.integers(0, h - 1))
            cells.append((x, y))
        kind = data.draw(st.sampled_from(["block", "free", "mixed", "cost"]), label="kind")
        if kind == "mixed":
            flags = data.draw(st.lists(st.booleans(), min_size=n, max_size=n))
            kwargs = {"blocked": np.array(flags)}
        elif kind == "cost":
            kwargs = {"cost": data.draw(st.floats(1.0, 6.0))}
        else:
            kwargs = {"blocked": kind == "block"}
        moved_first = data.draw(st.booleans(), label="move before change")
        for rp in rps:
            if moved_first:
                rp.move_to(pos)
                rp.update(cells, **kwargs)
            else:
                rp.update(cells, **kwargs)
                rp.move_to(pos)
        assert all(np.array_equal(rp.occupancy, lead.occupancy) for rp in rps)
        ref = reference(lead, model)
        for rp in rps:
            check(rp, rp.replan(), model, ref)


@given(worlds())
def test_first_search_is_astar(world):
    """From scratch, D* Lite and LPA* find A*'s cost and expand each cell at most once.

    At most once in exact arithmetic. With steps of sqrt(2), two sums that are equal in
    exact arithmetic can differ in their last bit, and an expanded cell whose rhs then
    drops by that bit is expanded again (seen on an open 8-connected map). Ignoring
    such drops would break the paper's exact bookkeeping (rhs(s) == c + g_old), so the
    algorithm keeps them: where every step cost is exact (integers, diagonal cost 1),
    once exactly; otherwise a rare repeat.
    """
    grid, start, goal, model = world
    a = plan(grid, start, goal, "astar", **model)
    exact = (model["connectivity"] == 4 or float(model["diagonal_cost"]).is_integer()) and (
        grid.cost is None or np.all(np.mod(grid.cost[np.isfinite(grid.cost)], 1) == 0))
    for name in ("dstar-lite", "lpastar"):
        r = plan(grid, start, goal, name, record=True, **model)
        assert r.status is a.status
        if a.found:
            assert math.isclose(r.cost, a.cost, rel_tol=1e-9, abs_tol=1e-9)
        order = [tuple(c) for c in r.expansion_order.tolist()]
        assert len(order) == r.expanded
        repeats = len(order) - len(set(order))
        if exact:
            assert repeats == 0
        else:
            assert repeats <= max(2, len(order) // 50), (repeats, len(order))


def test_lpastar_first_search_expands_like_astar_on_an_open_grid():
    grid = GridMap.from_occupancy(np.zeros((20, 30), bool))
    r = plan(grid, (0, 10), (29, 10), "lpastar", record=True)
    assert r.expanded == 30 and r.cost == 29.0  # straight along the row: nothing else ties
    assert r.expansion_order.tolist() == [[x, 10] for x in range(30)]


def test_a_change_no_search_reached_costs_nothing():
    occ = np.zeros((60, 200), bool)
    grid = GridMap.from_occupancy(occ)
    for cls in (DStarLite, LPAStar):
        rp = cls(grid, (0, 30), (20, 30))
        first = rp.replan()
        assert first.found and first.expanded < 200
        assert rp.update([(190, 5), (150, 50)], blocked=True) == 2
        again = rp.replan()
        assert again.expanded == 0 and again.cost == first.cost


def test_replan_without_changes_expands_nothing_and_keeps_the_answer():
    rng = np.random.default_rng(5)
    occ = rng.random((40, 40)) < 0.25
    occ[0, 0] = occ[39, 39] = False
    grid = GridMap.from_occupancy(occ)
    for name in ("dstar-lite", "lpastar"):
        rp = make_replanner(name, grid, (0, 0), (39, 39))
        r1 = rp.replan()
        r2 = rp.replan()
        assert r2.expanded == 0 and r2.cost == r1.cost and r2.path.tolist() == r1.path.tolist()


def test_dstar_lite_moving_along_its_path_needs_no_search():
    rng = np.random.default_rng(8)
    occ = rng.random((50, 50)) < 0.2
    occ[0, 0] = occ[49, 49] = False
    rp = DStarLite(GridMap.from_occupancy(occ), (0, 0), (49, 49))
    r = rp.replan()
    total = r.cost
    for cell in r.path[1:6].tolist():
        rp.move_to(cell)
        r2 = rp.replan()
        assert r2.expanded <= 2  # at most the lazily re-keyed top of U is touched
        assert math.isclose(r2.cost + (total - r2.cost), total)
    assert math.isclose(r2.cost, distance(occ, tuple(r2.path[0]), (49, 49)), rel_tol=1e-9)


def test_local_change_near_the_robot_expands_far_fewer_than_astar():
    rng = np.random.default_rng(1)
    occ = rng.random((200, 200)) < 0.2
    occ[0, 0] = occ[199, 199] = False
    grid = GridMap.from_occupancy(occ)
    d = DStarLite(grid, (0, 0), (199, 199))
    a = make_replanner("astar", grid, (0, 0), (199, 199))
    path = d.replan().path
    robot = tuple(path[10])
    ahead = [tuple(c) for c in path[13:15].tolist()]
    for rp in (d, a):
        rp.move_to(robot)
        rp.update(ahead, blocked=True)
    rd, ra = d.replan(), a.replan()
    assert math.isclose(rd.cost, ra.cost, rel_tol=1e-9)
    assert rd.expanded * 10 < ra.expanded


def test_budget_pauses_and_the_next_replan_continues():
    rng = np.random.default_rng(2)
    occ = rng.random((60, 60)) < 0.25
    occ[0, 0] = occ[59, 59] = False
    grid = GridMap.from_occupancy(occ)
    for cls in (DStarLite, LPAStar):
        whole = cls(grid, (0, 0), (59, 59)).replan()
        rp = cls(grid, (0, 0), (59, 59))
        r = rp.replan(budget=Budget(max_expansions=25))
        assert r.status is PlanStatus.EXPANSION_LIMIT and r.expanded == 25 and not r.found
        rest = rp.replan()
        assert rest.status is whole.status and rest.cost == whole.cost
        assert r.expanded + rest.expanded == whole.expanded


def test_blocked_robot_or_goal_is_no_path_with_a_note():
    grid = GridMap.from_occupancy(np.zeros((5, 5), bool))
    for name in NAMES:
        rp = make_replanner(name, grid, (0, 0), (4, 4))
        rp.update([(4, 4)], blocked=True)
        r = rp.replan()
        assert r.status is PlanStatus.NO_PATH and "the goal 4,4 is blocked" in r.notes
        rp.update([(4, 4)], blocked=False)
        rp.update([(1, 1)], blocked=True)
        rp.move_to((1, 1))
        r = rp.replan()
        assert r.status is PlanStatus.NO_PATH and "the robot's cell 1,1 is blocked" in r.notes
        rp.move_to((2, 2))
        assert rp.replan().found
        rp.move_to((4, 4))
        r = rp.replan()
        assert r.found and r.cost == 0 and r.path.tolist() == [[4, 4]]


def test_set_occupancy_passes_the_difference():
    grid = GridMap.from_occupancy(np.zeros((6, 6), bool))
    rp = make_replanner("dstar-lite", grid, (0, 0), (5, 5))
    rp.replan()
    occ = np.zeros((6, 6), bool)
    occ[1:5, 3] = True
    assert rp.set_occupancy(occ) == 4
    assert rp.set_occupancy(GridMap.from_occupancy(occ)) == 0
    r = rp.replan()
    assert math.isclose(r.cost, distance(occ, (0, 0), (5, 5)), rel_tol=1e-12)


@pytest.mark.parametrize("call, fragment", [
    (lambda rp: rp.update([(9, 0)], blocked=True), "cell 9,0 is outside the 5x3 map"),
    (lambda rp: rp.update([(1, 1)]), "update needs blocked=True/False or cost="),
    (lambda rp: rp.update([(1, 1)], cost=0.5), "cost must be finite and >= 1"),
    (lambda rp: rp.update([(1, 1)], blocked="yes"), "blocked must be True/False"),
    (lambda rp: rp.update([(1.5, 1)], blocked=True), "pairs of integers"),
    (lambda rp: rp.move_to((2, 7)), "position 2,7 is outside the 5x3 map"),
])
def test_bad_changes_raise_naming_the_value(call, fragment):
    grid = GridMap.from_occupancy(np.zeros((3, 5), bool))
    for name in NAMES:
        with pytest.raises(InvalidOption, match=fragment):
            call(make_replanner(name, grid, (0, 0), (4, 2)))


def test_make_replanner_rejects_unknown_names_and_options():
    grid = GridMap.from_occupancy(np.zeros((3, 5), bool))
    with pytest.raises(InvalidOption, match="unknown re-planner 'dstar'"):
        make_replanner("dstar", grid, (0, 0), (4, 2))
    with pytest.raises(InvalidOption, match="unknown option"):
        make_replanner("dstar-lite", grid, (0, 0), (4, 2), heuristic="octile")
    with pytest.raises(InvalidOption, match="connectivity must be 4 or 8"):
        make_replanner("lpastar", grid, (0, 0), (4, 2), connectivity=6)


def test_set_map_takes_obstacles_and_costs():
    rng = np.random.default_rng(9)
    occ0 = rng.random((30, 30)) < 0.2
    occ0[0, 0] = occ0[29, 29] = False
    grid0 = GridMap.from_occupancy(occ0)
    rps = [make_replanner(n, grid0, (0, 0), (29, 29)) for n in NAMES]
    for rp in rps:
        rp.replan()
    occ1 = occ0.copy()
    occ1[10:20, 5:25] = rng.random((10, 20)) < 0.5
    occ1[0, 0] = occ1[29, 29] = False
    grid1 = GridMap.from_occupancy(occ1, cost=1.0 + 3.0 * rng.random((30, 30)))
    ref = plan(grid1, (0, 0), (29, 29), "dijkstra")
    for rp in rps:
        assert rp.set_map(grid1) > 0
        assert rp.set_map(grid1) == 0
        r = rp.replan()
        assert r.found is ref.found and math.isclose(r.cost, ref.cost, rel_tol=1e-9)
        back = rp.set_map(grid0)  # and back: no cost layer, the old obstacles
        assert back > 0
        assert math.isclose(rp.replan().cost, plan(grid0, (0, 0), (29, 29)).cost, rel_tol=1e-9)


def test_a_cost_change_at_the_root_keeps_every_rhs_exact():
    """Regression: raising the cost of LPA*'s root cell on an open map. (An attempt to
    ignore last-bit improvements of rhs left stale rhs values here: the paper's
    bookkeeping compares rhs with c + g exactly.)"""
    grid = GridMap.from_occupancy(np.zeros((11, 6), bool))
    want = GridMap(np.zeros((11, 6), bool), cost=np.where(np.arange(66).reshape(11, 6) == 0,
                                                           3.0, 1.0))
    ref = plan(want, (0, 0), (2, 10)).cost
    for name in NAMES:
        rp = make_replanner(name, grid, (0, 0), (2, 10), connectivity=8)
        rp.replan()
        rp.update([(0, 0)], cost=3.0)
        rp.move_to((0, 0))
        assert math.isclose(rp.replan().cost, ref, rel_tol=1e-12)
