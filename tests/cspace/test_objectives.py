"""Planning for a round robot: objectives against independent references, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.csgraph
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid, UnknownAlgorithm
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.core.result import PlanStatus
from navlab.cspace import CSpace
from navlab.geometry import polyline_box_distance
from navlab.io.builtin import arena_room
from navlab.path import postprocess
from navlab.planners.objectives import bottleneck_clearance, plan_in_space, plan_robot
from tests.reference import (
    csgraph,
    disc_inflate,
    distance,
    free_cells,
    legal_moves,
    point_clearance,
    sample,
    sampled_collision,
    square_clearance,
)

RES = 0.1


@st.composite
def robot_problems(draw, max_side=14):
    h = draw(st.integers(2, max_side))
    w = draw(st.integers(2, max_side))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((h, w)) < draw(st.floats(0.0, 0.35))
    r_q = draw(st.integers(0, 6))                  # radius in quarter cells
    edge = draw(st.booleans())
    cfree = ~disc_inflate(occ, r_q / 4, edge)
    cells = free_cells(~cfree)
    assume(len(cells) >= 2)
    s = cells[draw(st.integers(0, len(cells) - 1))]
    g = cells[draw(st.integers(0, len(cells) - 1))]
    grid = GridMap.from_occupancy(occ, resolution=RES)
    return grid, r_q / 4 * RES, edge, s, g


def reference_cost_layer(occ, radius_m, edge, weight, inflation_m, k=10.0):
    d = square_clearance(occ, edge) * RES
    s = np.where(d <= inflation_m + 1e-12, np.exp(-k * (d - radius_m)), 0.0)
    return 1.0 + weight * s


@given(robot_problems(), st.sampled_from(["shortest", "balanced", "safest"]))
@settings(max_examples=120)
def test_paths_stay_in_free_cspace_and_keep_the_disc_off_every_obstacle(prob, objective):
    grid, radius, edge, s, g = prob
    plan = plan_robot(grid, s, g, radius=radius, edge_is_wall=edge, objective=objective)
    occ = grid.occupancy
    blocked = disc_inflate(occ, radius / RES, edge)
    if not plan.found:
        assert plan.result.status is PlanStatus.NO_PATH and plan.reason
        assert distance(blocked, s, g) == math.inf
        return
    path = plan.result.path
    assert sampled_collision(path, blocked) is None
    # The reported minimum clearance is a lower bound on the true distance between the
    # robot's centre and the obstacles, between the cells too (sampled every 0.005 cells).
    true = point_clearance(sample(path, 0.005), occ, edge)
    assert true.min() >= plan.metrics.min_clearance_m / RES - 0.003
    assert plan.metrics.min_clearance_m > radius


@given(robot_problems())
@settings(max_examples=120)
def test_shortest_is_the_optimum_on_the_disc_inflated_map(prob):
    grid, radius, edge, s, g = prob
    plan = plan_robot(grid, s, g, radius=radius, edge_is_wall=edge)
    ref = distance(disc_inflate(grid.occupancy, radius / RES, edge), s, g)
    if math.isinf(ref):
        assert not plan.found
    else:
        assert plan.found and math.isclose(plan.result.cost, ref, rel_tol=1e-9, abs_tol=1e-9)


@given(robot_problems(), st.sampled_from([0.5, 2.0, 20.0]))
@settings(max_examples=100)
def test_balanced_minimises_length_plus_weighted_safety_cost(prob, weight):
    grid, radius, edge, s, g = prob
    plan = plan_robot(grid, s, g, radius=radius, edge_is_wall=edge, objective="balanced",
                      safety_weight=weight, inflation_radius=radius + 0.3)
    blocked = disc_inflate(grid.occupancy, radius / RES, edge)
    cost = reference_cost_layer(grid.occupancy, radius, edge, weight, radius + 0.3)
    ref = distance(blocked, s, g, cost=np.where(blocked, np.inf, cost))
    if math.isinf(ref):
        assert not plan.found
    else:
        assert math.isclose(plan.result.cost, ref, rel_tol=1e-9, abs_tol=1e-9)


def reference_bottleneck(occ, clear, cfree, s, g, corner_cutting=False):
    """Largest T such that a legal path touches only cells of clearance >= T (brute force)."""
    w = occ.shape[1]
    for t in sorted(set(clear[cfree].tolist()), reverse=True):
        ok = cfree & (clear >= t)
        if not (ok[s[1], s[0]] and ok[g[1], g[0]]):
            continue
        # legal moves in the thresholded map: every touched cell must be >= t
        graph = csgraph(~ok, corner_cutting=corner_cutting, unit=True)
        d = scipy.sparse.csgraph.shortest_path(graph, indices=s[1] * w + s[0], unweighted=True)
        if np.isfinite(d[g[1] * w + g[0]]):
            return t
    return -math.inf


@given(robot_problems(), st.booleans())
@settings(max_examples=100)
def test_bottleneck_is_the_widest_clearance_a_path_can_keep(prob, corner_cutting):
    grid, radius, edge, s, g = prob
    space = CSpace(grid, radius, edge_is_wall=edge)
    got = bottleneck_clearance(space, s, g, MoveModel(corner_cutting=corner_cutting))
    occ = grid.occupancy
    clear = square_clearance(occ, edge)
    cfree = ~disc_inflate(occ, radius / RES, edge)
    ref = reference_bottleneck(occ, clear, cfree, s, g, corner_cutting)
    assert got == pytest.approx(ref, abs=1e-9) or got == ref


@given(robot_problems(), st.booleans())
@settings(max_examples=150)
def test_safest_min_clearance_is_never_below_shortest_or_balanced(prob, corner_cutting):
    grid, radius, edge, s, g = prob
    space = CSpace(grid, radius, edge_is_wall=edge)
    plans = {o: plan_in_space(space, s, g, objective=o, corner_cutting=corner_cutting)
             for o in ("shortest", "balanced", "safest")}
    if not plans["shortest"].found:
        assert not any(p.found for p in plans.values())
        return
    safest = plans["safest"].metrics.min_clearance_m
    assert safest >= plans["shortest"].metrics.min_clearance_m - 1e-12
    assert safest >= plans["balanced"].metrics.min_clearance_m - 1e-12
    assert safest == pytest.approx(plans["safest"].bottleneck_m)


def test_arena_safest_keeps_its_distance_from_the_block():
    sc = arena_room()
    space = CSpace(sc.grid, sc.radius)
    block = sc.obstacles_xy[0]

    def block_distance(xy):
        # independent of navlab's geometry: dense samples, point-to-rectangle distance
        pts = sample(xy, 0.001)
        dx = np.maximum(np.maximum(block[0] - pts[:, 0], 0), pts[:, 0] - block[2])
        dy = np.maximum(np.maximum(block[1] - pts[:, 1], 0), pts[:, 1] - block[3])
        return float(np.hypot(dx, dy).min())

    shortest = plan_in_space(space, sc.start_xy, sc.goal_xy, world=True)
    safest = plan_in_space(space, sc.start_xy, sc.goal_xy, world=True, objective="safest")
    assert shortest.found and safest.found
    assert block_distance(safest.path_xy) >= 0.3
    assert block_distance(safest.path_xy) > block_distance(shortest.path_xy)
    assert block_distance(shortest.path_xy) > sc.radius          # the disc never touches it
    assert polyline_box_distance(safest.path_xy, block) == pytest.approx(
        block_distance(safest.path_xy), abs=1e-3)
    processed = postprocess(safest.result.path, space, shortcut_path=True, smooth=True,
                            min_spacing_m=0.25, grid=safest.planning_grid)
    assert block_distance(processed.points_xy) >= 0.3
    assert safest.metrics.length_m > shortest.metrics.length_m
    # the room's walls are obstacles too: the whole disc stays inside the room
    for p in (shortest, safest):
        xy = sample(p.path_xy, 0.001)
        assert xy.min() >= sc.radius and xy.max() <= 3.0 - sc.radius


def test_world_coordinates_snap_to_the_containing_cell_and_report_metres():
    sc = arena_room()
    p = plan_robot(sc.grid, (0.26, 0.26), (2.74, 2.74), radius=sc.radius, world=True)
    assert tuple(p.result.start) == tuple(sc.grid.world_to_cell((0.26, 0.26)).tolist())
    d = p.to_dict()
    assert d["start_xy"] == [0.26, 0.26] and d["path_xy"][0] == pytest.approx([0.275, 0.275])
    assert d["length_m"] == pytest.approx(p.result.length * 0.05)
    for key in ("path", "cost", "expanded", "min_clearance_m", "mean_clearance_m", "radius_m"):
        assert key in d


def walled_corridor():
    occ = np.ones((7, 12), bool)
    occ[3, :] = False                 # a corridor one cell (0.1 m) wide
    occ[1:6, :3] = False              # rooms at both ends
    occ[1:6, 9:] = False
    return GridMap.from_occupancy(occ, resolution=0.1, name="corridor")


def test_a_radius_that_closes_the_corridor_is_no_path_with_the_reason():
    grid = walled_corridor()
    assert plan_robot(grid, (1, 3), (10, 3), radius=0.0).found
    p = plan_robot(grid, (1, 3), (10, 3), radius=0.06)
    assert p.result.status is PlanStatus.NO_PATH and not p.found
    assert p.reason.startswith("no path: every way from start to goal is too narrow")
    assert "0.05 m" in p.reason and "0.06 m" in p.reason
    assert p.reason in p.result.notes


def test_start_or_goal_inside_the_inflation_is_no_path_naming_the_cell():
    sc = arena_room()
    p = plan_robot(sc.grid, (0.07, 1.5), (2.75, 2.75), radius=0.15, world=True)
    assert p.result.status is PlanStatus.NO_PATH
    assert p.reason.startswith("no path: the start 2,30 (world 0.07, 1.5 m) is inside an "
                               "inflated obstacle: it is 0.075 m from the nearest obstacle")
    q = plan_robot(sc.grid, (5, 5), (60, 30), radius=0.15)
    assert q.reason.startswith("no path: the goal 60,30 is inside an inflated obstacle")


def test_not_connected_even_for_a_point_robot():
    occ = np.zeros((3, 5), bool)
    occ[:, 2] = True
    p = plan_robot(GridMap.from_occupancy(occ, resolution=1.0), (0, 0), (4, 0), radius=0.0)
    assert p.reason == "no path: start and goal are not connected even for a point robot"


@pytest.mark.parametrize("kwargs, error, fragment", [
    ({"radius": -0.1}, InvalidOption, "radius must be a number >= 0 (metres), got -0.1"),
    ({"radius": math.inf}, InvalidOption, "radius must be a finite number, got inf"),
    ({"objective": "fastest"}, InvalidOption, "unknown objective 'fastest'; choose one of"),
    ({"safety_weight": 3.0}, InvalidOption, "safety_weight 3.0 applies to the balanced and"),
    ({"objective": "safest", "safety_weight": -2}, InvalidOption, "safety_weight must be a "
     "number >= 0, got -2"),
    ({"objective": "balanced", "radius": 0.3, "inflation_radius": 0.1}, InvalidOption,
     "inflation_radius 0.1 m is less than the inscribed radius 0.3 m"),
    ({"algorithm": "astra", "radius": 5.0}, UnknownAlgorithm, "unknown algorithm 'astra'"),
])
def test_bad_options_are_errors(kwargs, error, fragment):
    sc = arena_room()
    with pytest.raises(error) as e:
        plan_robot(sc.grid, (5, 5), (50, 50), **kwargs)
    assert fragment in str(e.value)


def test_bad_endpoints_are_errors_naming_them():
    sc = arena_room()
    with pytest.raises(StartInvalid, match=r"start 181,1 \(world 9, 3 m\) is outside the 62x62"):
        plan_robot(sc.grid, (9.0, 3.0), (1.0, 1.0), world=True)
    with pytest.raises(GoalInvalid, match=r"goal 31,30 \(world 1.5, 1.5 m\) is on an obstacle"):
        plan_robot(sc.grid, (1.0, 1.0), (1.5, 1.5), world=True)
    with pytest.raises(InvalidOption, match="start must be a cell"):
        plan_robot(sc.grid, (0.5, 1.0), (1, 1))
    movingai = GridMap.from_occupancy(np.zeros((4, 4), bool), name="tiny")
    with pytest.raises(InvalidOption, match=r"map 'tiny' has no resolution .* a start in metres"):
        plan_robot(movingai, (0.5, 0.5), (1.0, 1.0), world=True)
    with pytest.raises(InvalidOption, match=r"a robot radius of 0\.2 m is undefined"):
        plan_robot(movingai, (0, 0), (3, 3), radius=0.2)
    with pytest.raises(InvalidOption, match="the safest objective"):
        plan_robot(movingai, (0, 0), (3, 3), objective="safest")
    # without a resolution, a point robot still plans in cells
    assert plan_robot(movingai, (0, 0), (3, 3)).found


def test_legal_moves_reference_is_the_one_used():
    # guard: the reference graph of the bottleneck test uses the planners' corner rule
    occ = np.array([[0, 1], [0, 0]], bool)
    assert (1, 1) not in legal_moves(occ, 0, 0, 8, False)
