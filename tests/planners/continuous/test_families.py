"""Each family against its own independent answer or bound."""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import GridMap, PlanStatus, plan
from navlab.cspace import CSpace
from navlab.path.metrics import path_metrics
from navlab.planners.objectives import plan_in_space
from navlab.planners.sampling.prm import PRMRoadmap
from tests.planners.continuous.reference import first_collision
from tests.reference import distance, free_cells


@st.composite
def grid_problems(draw, with_cost=False):
    h = draw(st.integers(2, 24))
    w = draw(st.integers(2, 24))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.45))
    cells = free_cells(occ)
    if len(cells) < 2:
        occ[:] = False
        cells = free_cells(occ)
    s = cells[draw(st.integers(0, len(cells) - 1))]
    g = cells[draw(st.integers(0, len(cells) - 1))]
    with_cost = draw(st.booleans()) if with_cost == "maybe" else with_cost
    cost = 1.0 + rng.random((h, w)) * draw(st.sampled_from([0.5, 4.0])) if with_cost else None
    return GridMap.from_occupancy(occ, cost=cost), s, g


# ------------------------------------------------------------------ Theta*
@given(grid_problems(with_cost="maybe"), st.sampled_from(["theta-star", "lazy-theta-star"]))
def test_theta_cost_between_the_straight_line_and_the_octile_optimum(case, name):
    grid, s, g = case
    octile = distance(grid.occupancy, s, g, cost=grid.cost)   # scipy Dijkstra, 8-connected
    r = plan(grid, s, g, algorithm=name)
    if math.isinf(octile):
        assert r.status is PlanStatus.NO_PATH
        return
    assert r.found
    assert math.hypot(g[0] - s[0], g[1] - s[1]) - 1e-9 <= r.length <= r.cost + 1e-9
    if name == "theta-star" or grid.cost is None:
        # Basic Theta* keeps the grid move whenever the line of sight does not beat it.
        # Lazy Theta* on a cost layer has no such bound: it closes a vertex on the
        # cost its assumed line of sight promised, and when the check fails the best
        # closed neighbour can be dearer than the grid optimum through an open one
        # (seen: 19.505 against 19.368 on a 9x2 map, 3 of 1,500 random cost maps).
        assert r.cost <= octile + 1e-9, (r.cost, octile)
    assert first_collision(grid.occupancy, r.path) == -1


def test_theta_turns_only_at_corners_on_an_open_map():
    grid = GridMap.from_occupancy(np.zeros((30, 50), bool))
    for name in ("theta-star", "lazy-theta-star"):
        r = plan(grid, (0, 0), (49, 17), algorithm=name)
        assert r.path.tolist() == [[0.0, 0.0], [49.0, 17.0]]
        assert math.isclose(r.cost, math.hypot(49, 17))


# ------------------------------------------------------------------ RRT*
@pytest.mark.parametrize("name", ["rrt-star", "informed-rrt-star"])
def test_rrt_star_cost_never_increases_with_iterations(name):
    rng = np.random.default_rng(21)
    occ = rng.random((40, 60)) < 0.15
    occ[2, 2] = occ[37, 57] = False
    grid = GridMap.from_occupancy(occ)
    costs = []
    for iterations in (300, 600, 1200, 2400):
        r = plan(grid, (2, 2), (57, 37), algorithm=name, seed=3, iterations=iterations)
        costs.append(r.cost if r.found else math.inf)
        hist = [c for _, _, c in r.stats["cost_history"]]
        assert all(b <= a for a, b in itertools.pairwise(hist)), hist
        if r.found:
            assert math.isclose(hist[-1], r.length)     # no cell costs: cost = length
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(costs)), costs
    assert math.isfinite(costs[-1])


def test_informed_rrt_star_samples_only_the_ellipse_after_a_solution():
    grid = GridMap.from_occupancy(np.zeros((40, 40), bool))
    r = plan(grid, (2, 20), (37, 20), algorithm="informed-rrt-star", seed=1, iterations=800,
             record=True)
    c = r.cost
    nodes = r.roadmap.nodes
    first_it = r.stats["cost_history"][0][1]
    late = nodes[first_it + 50:]     # vertices added well after the first solution
    focal = np.hypot(*(late - [2, 20]).T) + np.hypot(*(late - [37, 20]).T)
    assert len(late) and (focal <= r.stats["cost_history"][0][2] + 1e-9).all()
    assert c <= r.stats["cost_history"][0][2]


# ------------------------------------------------------------------ PRM
@pytest.mark.parametrize("connection", ["knn", "radius", "star"])
def test_prm_answers_many_queries_on_one_roadmap(connection):
    rng = np.random.default_rng(4)
    occ = rng.random((40, 50)) < 0.2
    grid = GridMap.from_occupancy(occ)
    rm = PRMRoadmap(grid, seed=9, connection=connection).grow(1500)
    n, edges = rm.n, len(rm._edges)
    cells = free_cells(occ)
    answered = 0
    for i, j in rng.integers(len(cells), size=(40, 2)):
        s, g = cells[i], cells[j]
        ref = distance(occ, s, g)
        out = rm.query(s, g)
        if out is None:
            continue
        answered += 1
        pts, cost, _ = out
        assert math.isfinite(ref)
        assert first_collision(occ, pts) == -1
        assert cost >= math.hypot(g[0] - s[0], g[1] - s[1]) - 1e-9
    assert rm.n == n and len(rm._edges) == edges      # queries never change the roadmap
    assert answered >= 30


def test_plan_keeps_the_prm_roadmap_with_the_map():
    grid = GridMap.from_occupancy(np.zeros((30, 30), bool))
    a = plan(grid, (1, 1), (28, 28), algorithm="prm", seed=2)
    b = plan(grid, (1, 28), (28, 1), algorithm="prm", seed=2)
    c = plan(grid, (1, 1), (28, 28), algorithm="prm", seed=2)
    assert "built" in a.notes[-1] and "reused" in b.notes[-1] and "reused" in c.notes[-1]
    assert b.stats["samples"] == 0 and c.path.tolist() == a.path.tolist()
    d = plan(grid, (1, 1), (28, 28), algorithm="prm", seed=3)   # other settings: own roadmap
    assert "built" in d.notes[-1]


# ------------------------------------------------------------------ visibility graph
def _shapely_shortest(boxes, s, g):
    """Euclidean shortest path around closed boxes, independently: shapely + networkx."""
    from shapely.geometry import LineString, box

    inner = [box(x0, y0, x1, y1).buffer(-1e-7) for x0, y0, x1, y1 in boxes]
    pts = [tuple(map(float, s)), tuple(map(float, g))]
    pts += [c for b in boxes for c in ((b[0], b[1]), (b[0], b[3]), (b[2], b[1]), (b[2], b[3]))]
    graph = nx.Graph()
    for i, p in enumerate(pts):
        for j in range(i + 1, len(pts)):
            q = pts[j]
            seg = LineString([p, q])
            # touching a box's boundary is allowed in the limit; entering it is not
            if any(seg.intersects(poly) for poly in inner):
                continue
            graph.add_edge(i, j, weight=math.dist(p, q))
    return nx.dijkstra_path_length(graph, 0, 1)


@pytest.mark.parametrize("seed", range(8))
def test_visibility_graph_is_the_euclidean_shortest_path_around_boxes(seed):
    rng = np.random.default_rng(seed)
    h, w = 40, 50
    occ = np.zeros((h, w), bool)
    boxes = []
    while len(boxes) < 4:
        bw, bh = rng.integers(3, 12, size=2)
        x, y = rng.integers(2, w - bw - 2), rng.integers(2, h - bh - 2)
        grown = occ[y - 1:y + bh + 1, x - 1:x + bw + 1]
        if grown.any():
            continue  # keep boxes apart: no two touch
        occ[y:y + bh, x:x + bw] = True
        boxes.append((x - 0.5, y - 0.5, x + bw - 0.5, y + bh - 0.5))
    cells = free_cells(occ)
    grid = GridMap.from_occupancy(occ)
    for i, j in rng.integers(len(cells), size=(6, 2)):
        s, g = cells[i], cells[j]
        r = plan(grid, s, g, algorithm="visibility-graph")
        assert r.found and first_collision(occ, r.path) == -1
        ref = _shapely_shortest(boxes, s, g)
        assert r.length == pytest.approx(ref, abs=1e-4), (s, g)


# ------------------------------------------------------------------ Voronoi
@settings(max_examples=40)
@given(st.integers(0, 2**32 - 1))
def test_voronoi_clearance_is_at_least_the_safest_path_s_less_one_cell(seed):
    rng = np.random.default_rng(seed)
    h, w = rng.integers(12, 36, size=2)
    occ = np.zeros((h, w), bool)
    for _ in range(rng.integers(1, 6)):
        bw, bh = rng.integers(1, 8, size=2)
        x, y = rng.integers(0, w - 1), rng.integers(0, h - 1)
        occ[y:y + bh, x:x + bw] = True
    cells = free_cells(occ)
    if len(cells) < 2:
        return
    s, g = (cells[i] for i in rng.integers(len(cells), size=2))
    grid = GridMap.from_occupancy(occ, resolution=1.0)
    space = CSpace(grid, edge_is_wall=True)  # the planners' rule: off the map is blocked
    safest = plan_in_space(space, s, g, objective="safest")
    r = plan(grid, s, g, algorithm="voronoi")
    if not safest.found:
        assert not r.found
        return
    assert r.found and first_collision(occ, r.path) == -1
    mine = path_metrics(r.path, space).min_clearance_m
    assert mine >= safest.metrics.min_clearance_m - 1.0, (mine, safest.metrics.min_clearance_m)


# ------------------------------------------------------------------ potential fields
def _u_map():
    occ = np.zeros((31, 41), bool)
    occ[8:23, 26] = True          # the bottom of the U, facing the start
    occ[8, 16:27] = True          # its arms
    occ[22, 16:27] = True
    return GridMap.from_occupancy(occ, resolution=0.1)


def test_potential_field_reports_the_local_minimum_of_a_u_shaped_obstacle():
    grid = _u_map()
    r = plan(grid, (4, 15), (36, 15), algorithm="potential-field", record=True)
    assert r.status is PlanStatus.LOCAL_MINIMUM and not r.found and r.path.shape == (0, 2)
    x, y = r.stats["stall_at"]
    assert 16 <= x < 26 and 8 < y < 22           # inside the U, before its bottom
    assert r.notes[0].startswith(f"local minimum at {x:.1f},{y:.1f} cells (world ")
    assert r.roadmap is not None and r.roadmap.kind == "trail"
    nav = plan(grid, (4, 15), (36, 15), algorithm="navigation-function")
    assert nav.found and math.isclose(nav.cost, plan(grid, (4, 15), (36, 15), "dijkstra").cost)


def test_potential_field_slides_past_an_obstacle_beside_its_line():
    occ = np.zeros((31, 41), bool)
    occ[13:16, 19:22] = True       # 1.5 cells from the straight line, inside rho0 = 5
    r = plan(GridMap.from_occupancy(occ), (4, 17), (36, 17), algorithm="potential-field")
    assert r.found and first_collision(occ, r.path) == -1
    assert r.path[:, 1].max() > 17.5    # pushed away from the box on its way


def test_the_potential_gradient_is_the_derivative_of_the_potential():
    from navlab.cspace.potential import GridClearance, PointObstacles, PotentialField

    rng = np.random.default_rng(0)
    occ = rng.random((20, 20)) < 0.1
    sources = [GridClearance(occ), PointObstacles(rng.random((30, 2)) * 20)]
    for src, combine in ((sources[0], "nearest"), (sources[1], "nearest"),
                         (sources[1], "sum")):
        f = PotentialField((15.0, 15.0), src, rho0=4.0, combine=combine)
        for p in rng.random((40, 2)) * 18 + 1:
            if src.distance([p])[0][0] < 0.2:
                continue
            e = 1e-6
            num = [(f.value([p + d]) - f.value([p - d]))[0] / (2 * e)
                   for d in (np.array([e, 0]), np.array([0, e]))]
            assert np.allclose(f.gradient([p])[0], num, rtol=1e-4, atol=1e-4), (p, combine)


def test_point_obstacles_see_the_same_distance_as_the_grid():
    from navlab.cspace.potential import GridClearance, PointObstacles

    occ = np.zeros((15, 15), bool)
    occ[7, 7] = True
    grid_src = GridClearance(occ, edge_is_wall=False)
    # the square of cell (7, 7), densely sampled, as a "scan"
    t = np.linspace(-0.5, 0.5, 2001)
    edge = np.concatenate([np.stack([7 + t, np.full_like(t, 6.5)], 1),
                           np.stack([7 + t, np.full_like(t, 7.5)], 1),
                           np.stack([np.full_like(t, 6.5), 7 + t], 1),
                           np.stack([np.full_like(t, 7.5), 7 + t], 1)])
    pts = np.random.default_rng(1).random((50, 2)) * 14
    a, _ = grid_src.distance(pts)
    b, _ = PointObstacles(edge).distance(pts)
    inside = (np.abs(pts - 7) <= 0.5).all(axis=1)
    assert np.allclose(a[~inside], b[~inside], atol=1e-3)
