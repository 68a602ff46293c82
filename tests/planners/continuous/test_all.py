"""Every waypoint planner (any-angle, sampling, roadmap, field) against independent checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import GridMap, PlanStatus, plan, registry
from tests.planners.continuous.reference import (
    first_collision,
    polyline_length,
    sampled_integral,
)
from tests.reference import distance, free_cells

CONTINUOUS = [s.name for s in registry.specs() if s.continuous]


def test_the_issue_planners_are_registered_with_their_capabilities():
    names = set(registry.names())
    assert {"theta-star", "lazy-theta-star", "prm", "rrt", "rrt-connect", "rrt-star",
            "informed-rrt-star", "visibility-graph", "voronoi", "potential-field",
            "navigation-function"} <= names
    for n in ("prm", "rrt", "rrt-connect", "rrt-star", "informed-rrt-star"):
        spec = registry.get(n)
        assert spec.seeded and spec.continuous and "seed" in spec.options
        assert not spec.is_optimal(None, spec.options)  # never claims the grid optimum
    assert registry.get("rrt-star").anytime and registry.get("informed-rrt-star").anytime
    assert not registry.get("rrt").anytime
    for spec in registry.specs():
        if spec.family != "graph" and spec.continuous:
            assert not spec.is_optimal(None, spec.options), spec.name


@st.composite
def maps(draw, max_side=14, with_cost=False):
    h = draw(st.integers(2, max_side))
    w = draw(st.integers(2, max_side))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.4))
    cells = free_cells(occ)
    if len(cells) < 2:
        occ[:] = False
        cells = free_cells(occ)
    s = cells[draw(st.integers(0, len(cells) - 1))]
    g = cells[draw(st.integers(0, len(cells) - 1))]
    cost = 1.0 + rng.random((h, w)) * 3.0 if with_cost else None
    return GridMap.from_occupancy(occ, cost=cost), s, g


def _budget(name):
    # small maps: enough iterations for the anytime planners, a cap for the rest
    return {"iterations": 400} if registry.get(name).seeded else {}


@settings(max_examples=60)
@given(maps(), st.sampled_from(CONTINUOUS))
def test_paths_are_collision_free_and_costs_honest(case, name):
    grid, s, g = case
    reach = math.isfinite(distance(grid.occupancy, s, g))
    r = plan(grid, s, g, algorithm=name, **_budget(name))
    assert r.path.dtype == np.float64 and not r.path_is_cells
    if not reach:
        assert r.status is PlanStatus.NO_PATH and not r.found  # a proof: components differ
        return
    if not r.found:
        # only the incomplete ones may fail where a path exists, and never silently
        assert r.status in (PlanStatus.ITERATION_LIMIT, PlanStatus.LOCAL_MINIMUM,
                            PlanStatus.NO_PATH), (name, r.status)
        assert not registry.get(name).complete, name
        return
    assert r.path[0].tolist() == list(map(float, s)) and r.path[-1].tolist() == list(map(float, g))
    assert first_collision(grid.occupancy, r.path) == -1, (name, r.path.tolist())
    straight = math.hypot(g[0] - s[0], g[1] - s[1])
    assert r.length >= straight - 1e-9
    assert math.isclose(r.length, polyline_length(r.path), rel_tol=1e-12, abs_tol=1e-12)
    assert math.isclose(r.cost, r.length, rel_tol=1e-9, abs_tol=1e-9)  # no cell costs
    assert r.steps == len(r.path) - 1


@settings(max_examples=30)
@given(maps(with_cost=True), st.sampled_from(CONTINUOUS))
def test_cost_is_the_line_integral_of_the_cell_costs(case, name):
    grid, s, g = case
    r = plan(grid, s, g, algorithm=name, **_budget(name))
    if not r.found:
        return
    ref = sampled_integral(grid.cost, r.path)
    assert math.isclose(r.cost, ref, rel_tol=2e-3, abs_tol=2e-3), (name, r.cost, ref)
    assert r.cost >= r.length - 1e-9  # every cell costs at least 1


@pytest.mark.parametrize("name", [s.name for s in registry.specs() if s.seeded])
def test_seeded_runs_repeat(name):
    rng = np.random.default_rng(5)
    occ = rng.random((30, 40)) < 0.25
    occ[2, 2] = occ[27, 37] = False
    runs = []
    for seed in (11, 11, 12):
        grid = GridMap.from_occupancy(occ)  # a fresh map: nothing kept from a former run
        r = plan(grid, (2, 2), (37, 27), algorithm=name, seed=seed, iterations=600)
        runs.append((r.status, r.path.tolist(), r.cost, r.stats["samples"], r.generated,
                     r.stats["collision_checks"]))
    assert runs[0] == runs[1]
    assert runs[0][1:] != runs[2][1:]  # another seed, another run


def test_no_path_is_proved_by_every_waypoint_planner():
    occ = np.zeros((5, 9), bool)
    occ[:, 4] = True                # a wall from edge to edge
    grid = GridMap.from_occupancy(occ)
    for name in CONTINUOUS:
        r = plan(grid, (0, 0), (8, 4), algorithm=name)
        assert r.status is PlanStatus.NO_PATH and r.path.shape == (0, 2), name


def test_a_diagonal_squeeze_between_two_corners_is_not_free():
    # two obstacles touch at a corner: no planner may slip between them
    occ = np.zeros((6, 6), bool)
    occ[:3, 3] = True
    occ[3:, 2] = True   # (2, 3) and (3, 2) share only the corner (2.5, 2.5)
    grid = GridMap.from_occupancy(occ)
    for name in CONTINUOUS:
        r = plan(grid, (0, 0), (5, 5), algorithm=name)
        assert r.status is PlanStatus.NO_PATH, (name, r.path.tolist())


def test_every_planner_is_no_shorter_than_the_visibility_graph():
    rng = np.random.default_rng(9)
    occ = rng.random((25, 35)) < 0.2
    occ[1, 1] = occ[23, 33] = False
    grid = GridMap.from_occupancy(occ)
    best = plan(grid, (1, 1), (33, 23), algorithm="visibility-graph")
    assert best.found
    for name in CONTINUOUS:
        r = plan(grid, (1, 1), (33, 23), algorithm=name, **_budget(name))
        if r.found:
            assert r.length >= best.length - 1e-4, (name, r.length, best.length)
    for name in ("astar", "navigation-function"):
        assert plan(grid, (1, 1), (33, 23), algorithm=name).length >= best.length


def test_trees_and_roadmaps_travel_in_the_result():
    grid = GridMap.from_occupancy(np.zeros((20, 20), bool))
    for name in ("rrt", "rrt-connect", "rrt-star", "prm", "visibility-graph", "voronoi"):
        r = plan(grid, (1, 1), (18, 17), algorithm=name, record=True, iterations=300) \
            if registry.get(name).seeded else plan(grid, (1, 1), (18, 17), algorithm=name,
                                                   record=True)
        rm = r.roadmap
        assert rm is not None and rm.nodes.shape[1] == 2 and rm.edges.shape[1] == 2, name
        assert len(rm.edges) == 0 or rm.edges.max() < len(rm.nodes)
        assert plan(grid, (1, 1), (18, 17), algorithm=name).roadmap is None


def test_world_and_radius_take_them_like_any_other():
    from navlab.cspace import CSpace
    from navlab.planners.objectives import plan_in_space

    occ = np.zeros((40, 40), bool)
    occ[10:30, 18:22] = True
    grid = GridMap.from_occupancy(occ, resolution=0.05)
    space = CSpace(grid, radius=0.15)
    for name in CONTINUOUS:
        p = plan_in_space(space, (0.2, 1.0), (1.8, 1.0), world=True, algorithm=name,
                          objective="shortest")
        if not p.found:
            assert name == "potential-field", name
            continue
        assert p.path_xy.shape == p.result.path.shape
        assert first_collision(space.inflated.occupancy, p.result.path) == -1, name
        assert p.metrics.collision_free and p.metrics.min_clearance_m > 0.15, name


def test_waypoint_planners_never_claim_the_grid_optimum():
    for spec in registry.specs():
        if spec.continuous:
            assert not spec.claims_optimal, spec.name
    assert registry.get("navigation-function").claims_optimal
    assert registry.get("astar").claims_optimal
