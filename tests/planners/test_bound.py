"""Planner and plan_many give navlab.plan's answers (tests the compiled batch drivers).

The reference is the planners' own functions query by query (``plan_unbound``, what
``navlab.plan`` runs without a bound planner; tested against scipy's Dijkstra and
MovingAI's published optima), and the optima of MovingAI's scenario files.
``navlab.plan`` itself now answers through a planner bound to the map: it is checked
against ``plan_unbound`` here too.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import (
    GoalInvalid,
    GridMap,
    InvalidOption,
    Planner,
    StartInvalid,
    UnknownAlgorithm,
    plan_many,
    registry,
)
from navlab import plan as plan_bound
from navlab.planners.api import plan_unbound as plan  # the reference: no bound planner
from navlab.planners.bound import PLANNERS_PER_MAP, _bound
from navlab.planners.graph import _batch
from navlab.planners.graph.space import Workspace
from tests.planners.test_graph_search import MODELS
from tests.reference import assert_valid_path, free_cells

#: Every planner that the compiled drivers run (the rest go query by query).
COMPILED = ("astar", "dijkstra", "greedy", "jps")


def _same(r, b, i, *, check_path=True):
    """Query i of BatchResult b equals the PlanResult r."""
    assert bool(b.found[i]) == r.found
    assert b.expanded[i] == r.expanded
    assert b.generated[i] == r.generated
    assert b.max_frontier[i] == r.max_frontier
    if r.found:
        assert b.cost[i] == r.cost  # the same sum in the same order: bit for bit
        assert b.length[i] == r.length
        assert b.path_cells[i] == len(r.path)
        if check_path and b.paths is not None:
            np.testing.assert_array_equal(b.paths[i], r.path)
    else:
        assert math.isnan(b.cost[i]) and b.path_cells[i] == 0


@st.composite
def batches(draw):
    h = draw(st.integers(1, 16))
    w = draw(st.integers(1, 16))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.45))
    cells = free_cells(occ)
    if not cells:
        occ[0, 0] = False
        cells = [(0, 0)]
    k = draw(st.integers(1, 12))
    idx = rng.integers(0, len(cells), (k, 2))
    starts = [cells[i] for i in idx[:, 0]]
    goals = [cells[i] for i in idx[:, 1]]
    return GridMap.from_occupancy(occ), starts, goals, draw(st.sampled_from(MODELS))


@settings(max_examples=40, deadline=None)
@given(case=batches(), algorithm=st.sampled_from((*COMPILED, "bfs", "bidirectional")),
       options=st.sampled_from([{}, {"heuristic": "manhattan"}, {"weight": 2.0},
                                {"tie_break": "depth"}, {"tie_break": "none"}]))
def test_plan_many_equals_plan_query_by_query(case, algorithm, options):
    grid, starts, goals, model = case
    spec = registry.get(algorithm)
    opts = {**model, **{k: v for k, v in options.items() if k in spec.options}}
    if algorithm == "jps":
        opts = dict(model)
        if model["connectivity"] != 8 or model["corner_cutting"] or not \
                1 < model["diagonal_cost"] < 2:
            with pytest.raises(InvalidOption, match="jps"):
                plan_many(grid, starts, goals, "jps", **opts)
            return
    b = plan_many(grid, starts, goals, algorithm, paths=True, **opts)
    assert b.compiled == (algorithm in COMPILED)
    assert len(b) == len(starts)
    # without the paths (JPS then sums its links without writing cells): the same numbers
    nb = plan_many(grid, starts, goals, algorithm, **opts)
    assert nb.paths is None
    for f in ("found", "expanded", "generated", "max_frontier", "path_cells"):
        np.testing.assert_array_equal(getattr(nb, f), getattr(b, f))
    np.testing.assert_array_equal(nb.cost, b.cost)  # nan where not found: equal too
    np.testing.assert_array_equal(nb.length, b.length)
    p = Planner(grid, algorithm, **opts)
    for i, (s, g) in enumerate(zip(starts, goals, strict=True)):
        r = plan(grid, s, g, algorithm, **opts)
        _same(r, b, i)
        one = p.plan(s, g)  # the bound planner's single query: the same result object
        assert (one.found, one.cost, one.expanded, one.generated, one.max_frontier) == \
            (r.found, r.cost, r.expanded, r.generated, r.max_frontier)
        assert one.path.tolist() == r.path.tolist()
        assert (one.options, one.notes, one.optimal, one.heuristic_admissible) == \
            (r.options, r.notes, r.optimal, r.heuristic_admissible)
        assert (one.start, one.goal, one.algorithm, one.status) == \
            (r.start, r.goal, r.algorithm, r.status)
        if r.found:
            assert_valid_path(grid, one, **model)


def test_workers_and_chunks_give_the_same_arrays():
    rng = np.random.default_rng(7)
    occ = rng.random((60, 80)) < 0.3
    grid = GridMap.from_occupancy(occ)
    cells = free_cells(occ)
    idx = rng.integers(0, len(cells), (300, 2))
    S = np.array([cells[i] for i in idx[:, 0]])
    G = np.array([cells[i] for i in idx[:, 1]])
    for alg in COMPILED:
        one = plan_many(grid, S, G, alg, paths=True)
        two = Planner(grid, alg).plan_many(S, G, paths=True, workers=2, chunk=17)
        for f in ("found", "expanded", "generated", "max_frontier", "path_cells"):
            np.testing.assert_array_equal(getattr(one, f), getattr(two, f))
        np.testing.assert_array_equal(one.cost, two.cost)
        assert all(np.array_equal(a, b) for a, b in zip(one.paths, two.paths, strict=True))
        assert one.found.any() and not one.found.all()  # both kinds of answer exercised
        assert (one.time_ms >= 0).all() and one.wall_ms > 0


def test_heaps_and_buckets_grow_inside_a_batch():
    # an open map: Dijkstra's frontier outgrows the first heap and bucket buffers
    grid = GridMap.from_occupancy(np.zeros((120, 150), bool))
    S = [(0, 0), (149, 119), (75, 60)]
    G = [(149, 119), (0, 0), (0, 119)]
    for alg, opts in (("dijkstra", {}), ("astar", {"heuristic": "zero"}),
                      ("astar", {"connectivity": 4, "heuristic": "manhattan"})):
        b = plan_many(grid, S, G, alg, **opts)
        for i, (s, g) in enumerate(zip(S, G, strict=True)):
            _same(plan(grid, s, g, alg, **opts), b, i)


def test_movingai_costs_equal_the_published_optima(movingai_dir):
    from navlab import load_map, read_scenarios

    for name in ("den312d", "brc000d"):
        grid = load_map(movingai_dir / f"{name}.map")
        scen = read_scenarios(movingai_dir / f"{name}.map.scen")[:300]
        S = [s.start for s in scen]
        G = [s.goal for s in scen]
        opt = np.array([s.optimal for s in scen])
        for alg in ("astar", "jps", "dijkstra"):
            b = plan_many(grid, S, G, alg, workers=2)
            assert b.found.all()
            np.testing.assert_allclose(b.cost, opt, rtol=0, atol=1e-6)


def test_bad_queries_name_the_query():
    occ = np.zeros((4, 5), bool)
    occ[2, 3] = True
    grid = GridMap.from_occupancy(occ)
    with pytest.raises(GoalInvalid, match=r"goal 3,2 is on an obstacle \(query 1\)"):
        plan_many(grid, [(0, 0), (0, 1)], [(4, 3), (3, 2)])
    with pytest.raises(StartInvalid, match=r"start 9,0 is outside the 5x4 map.*\(query 0\)"):
        plan_many(grid, [(9, 0)], [(1, 1)])
    with pytest.raises(InvalidOption, match="shape"):
        plan_many(grid, [0, 1, 2], [(1, 1)])
    with pytest.raises(InvalidOption, match="differ in length"):
        plan_many(grid, [(0, 0)], [(1, 1), (2, 2)])
    with pytest.raises(InvalidOption, match="integer"):
        plan_many(grid, [(0.5, 0)], [(1, 1)])
    with pytest.raises(InvalidOption, match="workers"):
        plan_many(grid, [(0, 0)], [(1, 1)], workers=-1)
    with pytest.raises(InvalidOption, match="unknown option"):
        Planner(grid, "astar", hueristic="octile")
    with pytest.raises(UnknownAlgorithm):
        Planner(grid, "a-star")
    p = Planner(grid, "astar")
    with pytest.raises(GoalInvalid, match="goal 3,2 is on an obstacle"):
        p.plan((0, 0), (3, 2))
    with pytest.raises(InvalidOption, match="two integers"):
        p.plan((0, 0), (1.5, 2))
    assert len(plan_many(grid, np.zeros((0, 2), int), np.zeros((0, 2), int))) == 0


def test_planner_with_a_budget_or_record_uses_the_chunked_driver():
    grid = GridMap.from_occupancy(np.zeros((30, 30), bool))
    p = Planner(grid, "astar")
    p.plan((0, 0), (29, 29))  # the compiled path is set up
    r = p.plan((0, 0), (29, 29), max_expansions=5)
    assert r.status.budget_reached and r.expanded == 5
    rec = p.plan((0, 0), (29, 29), record=True)
    assert rec.expansion_order is not None and len(rec.expansion_order) == rec.expanded


def test_planner_plan_grows_resumes_and_shares_the_workspace_stamp(monkeypatch):
    # An open 700x400 map: Dijkstra's and 4-connected A*'s frontiers outgrow the first
    # bucket buffers, and A* without tie-breaking its first heap, inside one Planner.plan
    # call (the compiled entry returns,
    # the buffer grows, the query resumes: counted below), after a short query has set
    # up the compiled entry point. The queries alternate with navlab.plan and plan_many
    # on the same map, which borrow the same workspaces: a generation stamp out of step
    # between them would let one query see another's cells as already seen (wrong costs
    # or no path).
    occ = np.zeros((400, 700), bool)
    occ[10:390, 350] = True  # a wall, so that the paths are not straight lines
    S = [(0, 0), (699, 399), (175, 200), (3, 350)]
    G = [(699, 399), (0, 0), (0, 399), (690, 5)]
    configs = (("dijkstra", {}), ("astar", {"heuristic": "zero"}),
               ("astar", {"connectivity": 4, "heuristic": "manhattan"}), ("jps", {}),
               ("astar", {"tie_break": "none"}))
    grown = []
    def counting(name):
        method = getattr(Workspace, name)

        def counted(self, *args):
            grown.append(name)
            return method(self, *args)
        return counted

    for name in ("grow_heap", "grow_buckets"):
        monkeypatch.setattr(Workspace, name, counting(name))
    for alg, opts in configs:
        grid = GridMap.from_occupancy(occ)  # a map of its own: fresh workspaces
        p = Planner(grid, alg, **opts)
        p.plan((0, 0), (1, 1))  # a short query first: the compiled entry set up
        p.plan((0, 0), (1, 0))
        if hasattr(_batch.jps_one, "overloads"):  # numba exposes its overloads: the
            assert p._engine._one is not p._engine._dispatcher  # entry point is in use
        del grown[:]
        p.plan(S[0], G[0])  # the first long query: on this map's fresh workspace
        planner_grew = set(grown)
        for rnd in range(2):
            longest = 0
            for s, g in zip(S, G, strict=True):
                one = p.plan(s, g) if rnd == 0 else p.plan(np.array(s), (float(g[0]), g[1]))
                ref = plan(grid, s, g, alg, **opts)
                assert (one.found, one.cost, one.length, one.expanded, one.generated,
                        one.max_frontier) == (ref.found, ref.cost, ref.length, ref.expanded,
                                              ref.generated, ref.max_frontier)
                assert one.path.tolist() == ref.path.tolist()
                longest = max(longest, len(one.path))
                assert one.start == s and one.goal == g and type(one.start[0]) is int
                assert not one.path.flags.writeable
                b = plan_many(grid, [s], [g], alg, **opts)
                _same(ref, b, 0)
            assert longest > 256  # long paths (the entry sizes each path's array)
        if alg == "dijkstra" or opts.get("connectivity") == 4:
            assert "grow_buckets" in planner_grew  # inside Planner.plan
        if opts.get("tie_break") == "none":
            assert "grow_heap" in planner_grew


def test_planner_plan_refuses_bad_endpoints_like_plan():
    occ = np.zeros((4, 5), bool)
    occ[2, 3] = True
    grid = GridMap.from_occupancy(occ)
    for alg in COMPILED:
        p = Planner(grid, alg)
        p.plan((0, 0), (1, 1))  # the compiled entry is set up
        for s, g, err, msg in (((3, 2), (0, 0), StartInvalid, "start 3,2 is on an obstacle"),
                               ((0, 0), (5, 0), GoalInvalid, "goal 5,0 is outside"),
                               ((-1, 0), (0, 0), StartInvalid, "start -1,0 is outside"),
                               ((0, 0), (0, 4), GoalInvalid, "goal 0,4 is outside"),
                               ((0, 0), (0.5, 1), InvalidOption, "two integers"),
                               ((0, 0), 7, InvalidOption, "two integers")):
            with pytest.raises(err, match=msg):
                plan(grid, s, g, alg)
            with pytest.raises(err, match=msg):
                p.plan(s, g)
        r = p.plan((np.int32(0), np.int64(1)), (True, 3))  # as Problem takes them
        ref = plan(grid, (0, 1), (1, 3), alg)
        assert (r.start, r.goal, r.cost) == ((0, 1), (1, 3), ref.cost)


def _equal_results(a, b):
    """Every field of two PlanResults equal (the path cell by cell, the times apart)."""
    da, db = dict(a.__dict__), dict(b.__dict__)
    pa, pb = da.pop("path"), db.pop("path")
    for key in ("time_ms", "setup_ms", "compiled"):  # (the first call pays one-time work)
        da.pop(key)
        db.pop(key)
    assert da == db
    assert pa.tolist() == pb.tolist() and pa.dtype == pb.dtype
    assert not pa.flags.writeable and not pb.flags.writeable


@settings(max_examples=40, deadline=None)
@given(case=batches(), algorithm=st.sampled_from((*COMPILED, "bfs", "bidirectional")),
       options=st.sampled_from([{}, {"heuristic": "manhattan"}, {"weight": 2.0},
                                {"tie_break": "depth"}, {"foo_not_taken": 1}]))
def test_plan_through_the_bound_planner_equals_the_planners_own_function(
        case, algorithm, options):
    grid, starts, goals, model = case
    opts = {**model, **options}
    if algorithm == "jps" and (model["connectivity"] != 8 or model["corner_cutting"]
                               or not 1 < model["diagonal_cost"] < 2):
        return
    try:
        plan(grid, starts[0], goals[0], algorithm, **opts)
    except InvalidOption as exc:  # an option no planner takes: the same error
        with pytest.raises(InvalidOption, match=re.escape(str(exc))):
            plan_bound(grid, starts[0], goals[0], algorithm, **opts)
        return
    for _ in range(2):  # the first call sets the bound planner up, the next use it
        for s, g in zip(starts, goals, strict=True):
            _equal_results(plan_bound(grid, s, g, algorithm, **opts),
                           plan(grid, s, g, algorithm, **opts))
    bound = _bound(grid, algorithm, opts, cached_only=True)
    # navlab.plan answers through it where it has a compiled engine, directly otherwise
    assert bound._checked and (bound._engine is not None) == (algorithm in COMPILED)


def test_plan_with_a_budget_record_or_odd_options_runs_directly():
    occ = np.zeros((30, 30), bool)
    occ[5:25, 15] = True
    grid = GridMap.from_occupancy(occ)
    plan_bound(grid, (0, 0), (29, 29))  # the bound planner is set up
    assert _bound(grid, "astar", {})._engine is not None
    r = plan_bound(grid, (0, 0), (29, 29), max_expansions=5)
    assert r.status.name == "EXPANSION_LIMIT" and r.expanded == 5
    rec = plan_bound(grid, (0, 0), (29, 29), record=True)
    assert rec.found and len(rec.expansion_order) == rec.expanded
    with pytest.raises(InvalidOption, match="heuristic"):  # not hashable: no key, same error
        plan_bound(grid, (0, 0), (29, 29), heuristic=["octile"])
    with pytest.raises(StartInvalid):
        plan_bound(grid, (15, 10), (29, 29))  # on the wall: refused through the bound one
    # at most PLANNERS_PER_MAP bound planners per map; beyond, plan runs directly
    for k in range(PLANNERS_PER_MAP + 3):
        w = 1.0 + k / 10
        _equal_results(plan_bound(grid, (0, 0), (29, 29), weight=w),
                       plan(grid, (0, 0), (29, 29), weight=w))
    assert sum(1 for k in grid._cache if k[0] == "planner") == PLANNERS_PER_MAP
    assert _bound(grid, "astar", {"weight": 99.0}, cached_only=True) is None
    b = plan_many(grid, [(0, 0)], [(29, 29)], weight=99.0)  # a planner of its own
    assert b.found[0] and sum(1 for k in grid._cache if k[0] == "planner") == PLANNERS_PER_MAP
    # 1 and 1.0 are different keys (the results' options keep the type given)
    g2 = GridMap.from_occupancy(occ)
    assert plan_bound(g2, (0, 0), (29, 29), weight=1).options["weight"] == 1
    r = plan_bound(g2, (0, 0), (29, 29), weight=1.0)
    assert type(r.options["weight"]) is float
    with pytest.raises(UnknownAlgorithm):
        plan_bound(grid, (0, 0), (1, 1), "no-such-planner")
