"""The state-lattice planner: its primitives, and its paths against a car's properties.

The paths are checked from the poses alone by Hybrid A*'s ``check_car_path`` (shapely:
collision-free, a car's motion, no turn tighter than the radius, no shorter than the
Reeds-Shepp or Dubins distance, the goal pose reached); the primitives from their
motions (each ends exactly on a lattice state, never tighter than the radius, its cost
the sum of its motions', the set computed once and symmetric under the lattice's
rotations and mirrors).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab import GridMap, PlanStatus, Problem, plan, registry
from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.curves import dubins_length, reeds_shepp, reeds_shepp_length
from navlab.geometry.footprint import Footprint, poses_collide
from navlab.planners.pose import lattice as mod
from navlab.planners.pose._common import PoseQuery, motion_poses
from navlab.planners.pose.hybrid_astar import _cost
from navlab.planners.pose.lattice import HEADINGS, control_set, lattice
from tests.planners.pose.test_hybrid_astar import car_problems, check_car_path

D = 2 * math.pi / HEADINGS
W = {"reverse_penalty": 2.0, "steering_penalty": 1.05, "direction_change_penalty": 2.0,
     "rotation_penalty": 1.0}


def _query(kinematics="car", radius=3.0):
    grid = GridMap.from_occupancy(np.zeros((5, 5), bool))
    return PoseQuery.build(Problem(grid, (1, 1), (3, 3)), kinematics=kinematics,
                           min_turn_radius=radius, footprint=None, headings=HEADINGS,
                           start_heading=0.0, goal_heading=None, start_pose=None,
                           goal_pose=None, check_step=0.5)


@pytest.mark.parametrize("kinematics", ["car", "car-forward", "diff"])
@pytest.mark.parametrize("radius", [2.0, 3.7, 8.0])
def test_every_primitive_ends_on_a_lattice_state_within_the_kinematics(kinematics, radius):
    cs = control_set(kinematics, radius)
    assert len(cs.by_bin) == HEADINGS and all(len(b) >= 4 for b in cs.by_bin)
    q = _query(kinematics, radius if kinematics != "diff" else 0.0)
    costs = cs.costs(q, W)
    samples, reach = cs.samples(0.5, 1.3)
    for i, p in enumerate(cs.primitives):
        x, y, th = p.end_pose()
        assert (x, y) == pytest.approx(p.offset, abs=1e-9)
        assert p.offset == tuple(int(v) for v in p.offset)
        assert abs(math.remainder(th - p.end_bin * D, 2 * math.pi)) < 1e-9
        assert i in cs.by_bin[p.start_bin]
        assert p.offset != (0, 0) or kinematics == "diff"
        driven = [(k, s) for k, s in p.motions if not math.isnan(k)]
        if kinematics == "diff":
            assert all(k == 0.0 for k, _s in driven)          # lines and turns on the spot
        else:
            assert all(abs(k) <= 1.0 / radius * (1 + 1e-12) for k, _s in driven)
            assert not any(math.isnan(k) for k, _s in p.motions)
        # one direction per primitive: cusps only between primitives
        assert all(np.sign(s) == p.direction for _k, s in driven)
        if kinematics == "car-forward":
            assert p.direction == 1
        # the cost: the sum of its motions' costs
        assert costs[i] == pytest.approx(sum(_cost(q, [m], 0.0, W)[0] for m in p.motions))
        # the samples: from the start, a check step apart, ending at the end pose
        s = samples[i]
        assert np.allclose(s, motion_poses((0.0, 0.0, p.start_bin * D), list(p.motions),
                                           0.5, 1.3))
        assert np.allclose(s[-1], (x, y, th), atol=1e-9)
        assert reach[i] == pytest.approx(np.hypot(s[:, 0], s[:, 1]).max())
        if kinematics != "diff":                  # the shortest curve between its ends
            a, b = (0.0, 0.0, p.start_bin * D), (*map(float, p.offset), p.end_bin * D)
            if p.direction > 0:       # (dubins_length misses a word that just exists)
                shortest = mod._dubins_length(a, b, radius)
                assert p.length == pytest.approx(shortest, abs=1e-9)
                assert p.length <= dubins_length(a, b, radius) + 1e-9
            if kinematics == "car":
                assert p.length == pytest.approx(reeds_shepp_length(a, b, radius), abs=1e-9)
            assert p.length <= 1.5 * math.hypot(*p.offset) + 1e-9


def _canon(p):
    return (p.start_bin, p.end_bin, p.offset, p.direction,
            tuple((round(k, 9) if not math.isnan(k) else "t", round(s, 9))
                  for k, s in p.motions))


@pytest.mark.parametrize("kinematics", ["car", "car-forward", "diff"])
def test_the_control_set_is_computed_once_and_has_the_lattice_symmetries(kinematics):
    cs = control_set(kinematics, 3.0)
    assert control_set(kinematics, 3.0) is cs
    grid = GridMap.from_occupancy(np.zeros((12, 12), bool))
    r = lattice(Problem(grid, (2, 2), (9, 8)), kinematics=kinematics, min_turn_radius=3.0)
    again = lattice(Problem(grid, (9, 3), (2, 8)), kinematics=kinematics, min_turn_radius=3.0)
    assert control_set(kinematics, 3.0) is cs and r.stats["primitives"] == len(cs)
    assert again.setup_ms < 50 or again.compiled
    every = {_canon(p) for p in cs.primitives}
    assert len(every) == len(cs)
    for p in cs.primitives:
        assert _canon(p.rotated()) in every
        if kinematics != "diff":
            assert _canon(p.mirrored_axis()) in every
            assert _canon(p.mirrored_diagonal()) in every
            if kinematics == "car":
                assert _canon(p.reversed()) in every
    if kinematics != "diff":
        # straight on the axes and diagonals; turns of one, two and four bins each way
        assert {p.end_bin for p in cs.primitives if p.start_bin == 0} == {0, 1, 2, 4, 12, 14, 15}
        assert any(p.word == "S" and p.offset == (1, 1) for p in cs.primitives)


def test_the_control_set_sizes():
    assert [len(control_set("car-forward", r)) for r in (2.0, 4.0, 8.0)] == [168] * 3
    assert [len(control_set("car", r)) for r in (2.0, 4.0, 8.0)] == [336] * 3
    assert len(control_set("diff", 0.0)) == 64 and control_set("diff", 5.0) is \
        control_set("diff", 0.0)


def test_the_dubins_heuristic_is_dubins():
    rng = np.random.default_rng(3)
    a = np.column_stack([rng.uniform(-6, 6, (200, 2)), rng.uniform(-4, 4, 200)])
    b = np.column_stack([rng.uniform(-6, 6, (200, 2)), rng.uniform(-4, 4, 200)])
    b[0] = a[0]                                      # a pose to itself: length 0
    got = [mod._dubins_length(p, g, 1.7) for p, g in zip(a, b, strict=True)]
    want = [dubins_length(p, g, 1.7) for p, g in zip(a, b, strict=True)]
    np.testing.assert_allclose(got, want, atol=1e-9)
    # a quarter circle on the lattice: LSL's square root of a rounding error below 0
    # (which dubins_length misses, taking a loop)
    quarter = mod._dubins_length((0.0, 0.0, 0.0), (4.0, 4.0, 4 * D), 4.0)
    assert quarter == pytest.approx(2 * math.pi, abs=1e-9)


@st.composite
def lattice_problems(draw):
    occ, fp, kin, radius, s, g, goal_free = draw(car_problems())
    fpp = Footprint.parse(fp)
    # off the lattice now and then: a fractional position (the headings are random)
    for name in ("s", "g"):
        if draw(st.booleans()):
            p = locals()[name]
            moved = (p[0] + draw(st.floats(-0.45, 0.45)), p[1] + draw(st.floats(-0.45, 0.45)),
                     p[2])
            if not poses_collide(occ, np.zeros(occ.shape), fpp, [moved])[0]:
                if name == "s":
                    s = moved
                else:
                    g = moved
    if draw(st.booleans()):                          # a goal heading on a bin
        g = (g[0], g[1], round(g[2] / D) * D)
        if poses_collide(occ, np.zeros(occ.shape), fpp, [g])[0]:
            goal_free = True
    return occ, fp, kin, radius, s, g, goal_free


@settings(max_examples=30, deadline=None)
@given(lattice_problems())
def test_every_path_is_a_collision_free_car_path_to_the_goal_pose(case):
    occ, fp, kin, radius, s, g, goal_free = case
    grid = GridMap.from_occupancy(occ)
    r = lattice(Problem(grid, (round(s[0]), round(s[1])), (round(g[0]), round(g[1]))),
                kinematics=kin, min_turn_radius=radius, footprint=fp, start_pose=s,
                goal_pose=(g[0], g[1], None if goal_free else g[2]), max_expansions=1500)
    if not r.found:
        assert r.status in (PlanStatus.NO_PATH, PlanStatus.EXPANSION_LIMIT)
        assert r.poses is None and len(r.path) == 0
        return
    check_car_path(occ, r, Footprint.parse(fp), radius, s,
                   (g[0], g[1], None if goal_free else g[2]), kin)
    assert r.stats["primitives"] == len(control_set(kin, radius))


def test_off_lattice_ends_are_reached_exactly():
    occ = np.zeros((30, 40), bool)
    occ[10:20, 15:18] = True
    grid = GridMap.from_occupancy(occ)
    s, g = (3.3, 4.6, 0.3), (33.7, 24.2, -2.0)
    for kin in ("car", "car-forward", "diff"):
        r = lattice(Problem(grid, (3, 5), (34, 24)), kinematics=kin, min_turn_radius=3.0,
                    footprint="rect:2.5,1.2", start_pose=s, goal_pose=g)
        assert r.found, kin
        check_car_path(occ, r, Footprint.parse("rect:2.5,1.2"), 3.0, s, g, kin)
        np.testing.assert_allclose(r.poses[-1], g, atol=1e-9)


def _no_analytic(monkeypatch):
    monkeypatch.setattr(mod, "_curve_motions", lambda *args: None)


@pytest.mark.parametrize("s, g", [
    ((8, 20, 0.0), (30, 22, 0.0)),
    ((10, 10, math.pi / 4), (30, 30, -math.pi / 2)),
    ((30, 10, -math.pi), (8, 28, math.pi / 2)),
    ((20, 20, 0.0), (32, 24, 0.0)),
])
def test_without_obstacles_the_lattice_is_near_the_reeds_shepp_curve(monkeypatch, s, g):
    grid = GridMap.from_occupancy(np.zeros((40, 40), bool))
    curve = reeds_shepp((s[0], -s[1], s[2]), (g[0], -g[1], g[2]), 4.0)
    want = curve.length
    r = lattice(Problem(grid, s[:2], g[:2]), min_turn_radius=4.0, start_heading=s[2],
                goal_heading=g[2])
    assert r.found and r.stats["arc_length"] >= want - 1e-9
    if all(v >= 0 for _k, v in curve.segments):
        assert r.expanded == 1                             # the first analytic try
        assert r.stats["arc_length"] == pytest.approx(want, rel=1e-9)
    else:       # the curve reverses: dearer than its length, perhaps searched on
        assert r.cost <= 1.3 * want
    _no_analytic(monkeypatch)                              # the lattice alone
    r = lattice(Problem(grid, s[:2], g[:2]), min_turn_radius=4.0, start_heading=s[2],
                goal_heading=g[2])
    assert r.found and r.stats["analytic_expansions"] > 0
    check_car_path(np.zeros((40, 40), bool), r, Footprint.parse("disc:0"), 4.0, s, g)
    assert want - 1e-9 <= r.stats["arc_length"] <= 1.3 * want


def test_parallel_parking_reverses_into_the_slot():
    occ = np.zeros((30, 60), bool)
    occ[20:, :] = True                  # the kerb
    occ[16:20, 10:20] = True            # the car behind
    occ[16:20, 31:45] = True            # the car in front: a slot of 11 cells
    fp = Footprint.parse("rect:8,3.4,2.5")
    r = lattice(Problem(GridMap.from_occupancy(occ), (25, 10), (22, 17)),
                min_turn_radius=6.0, footprint=fp, start_heading=0.0, goal_heading=0.0)
    assert r.found
    check_car_path(occ, r, fp, 6.0, (25, 10, 0.0), (22, 17, 0.0))
    assert (r.directions == -1).any() and len(r.cusps) >= 1       # it had to back in


def test_a_long_robot_turns_round_in_a_corridor_only_by_reversing():
    occ = np.ones((14, 40), bool)
    occ[3:11, 1:39] = False             # a corridor 8 cells wide
    fp = Footprint.parse("rect:5,2")
    grid = GridMap.from_occupancy(occ)
    r = lattice(Problem(grid, (20, 7), (20, 7)), min_turn_radius=3.0, footprint=fp,
                start_heading=0.0, goal_heading=math.pi)
    assert r.found and len(r.cusps) >= 1
    check_car_path(occ, r, fp, 3.0, (20, 7, 0.0), (20, 7, math.pi))
    fwd = lattice(Problem(grid, (20, 7), (20, 7)), kinematics="car-forward",
                  min_turn_radius=3.0, footprint=fp, start_heading=0.0, goal_heading=math.pi)
    assert fwd.status is PlanStatus.NO_PATH          # forward only: no room to turn
    diff = lattice(Problem(grid, (20, 7), (20, 7)), kinematics="diff", footprint="rect:3,2",
                   start_heading=0.0, goal_heading=math.pi)
    assert diff.found and diff.stats["min_turn_radius"] == 0.0    # turned on the spot
    check_car_path(occ, diff, Footprint.parse("rect:3,2"), math.inf, (20, 7, 0.0),
                   (20, 7, math.pi), "diff")


def test_registered_with_bad_options_refused_in_one_line():
    spec = registry.get("lattice")
    assert spec.family == "pose" and spec.continuous and not spec.complete
    assert spec.optimality == "never" and spec.options["headings"] == 16
    assert set(spec.options) == {
        "kinematics", "min_turn_radius", "footprint", "headings", "start_heading",
        "goal_heading", "start_pose", "goal_pose", "reverse_penalty",
        "direction_change_penalty", "steering_penalty", "rotation_penalty", "check_step",
        "max_expansions"}
    free = GridMap.from_occupancy(np.zeros((9, 15), bool))
    for opts, words in [({"headings": 72}, "headings must be 16 for lattice"),
                        ({"headings": 3}, "headings must be an integer >= 4"),
                        ({"kinematics": "bike"}, "unknown kinematics 'bike'"),
                        ({"min_turn_radius": 0}, "min_turn_radius must be a number > 0"),
                        ({"reverse_penalty": 0.5}, "reverse_penalty must be a number >= 1")]:
        with pytest.raises(InvalidOption, match=words) as e:
            plan(free, (1, 4), (13, 4), algorithm="lattice", **opts)
        assert "\n" not in str(e.value)
    occ = np.zeros((9, 15), bool)
    occ[:, 7] = True
    r = plan(GridMap.from_occupancy(occ), (1, 4), (13, 4), algorithm="lattice")
    assert r.status is PlanStatus.NO_PATH and all("\n" not in n for n in r.notes)


def test_budget_statuses():
    rng = np.random.default_rng(4)
    occ = rng.random((40, 40)) < 0.15
    occ[2:5, 2:5] = occ[35:38, 35:38] = False
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, (3, 3), (36, 36), algorithm="lattice", max_expansions=3)
    assert r.status is PlanStatus.EXPANSION_LIMIT and not r.found and r.expanded == 3
    r = plan(grid, (3, 3), (36, 36), algorithm="lattice", budget=Budget(max_expansions=2))
    assert r.status is PlanStatus.EXPANSION_LIMIT and r.expanded == 2
    r = plan(grid, (3, 3), (36, 36), algorithm="lattice", budget=Budget(cancel=lambda: True))
    assert r.status is PlanStatus.CANCELLED
    r = plan(grid, (3, 3), (36, 36), algorithm="lattice", budget=Budget(time_limit=1e-9))
    assert r.status is PlanStatus.TIME_LIMIT
