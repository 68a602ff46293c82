"""Hybrid A* against the properties a car's path must have, checked from the poses alone.

Every check here recomputes from the returned poses with shapely or plain numpy: the
footprint is clear of every obstacle square, the poses are a car's (each step's
motion along the heading, forward or in reverse as ``directions`` says), no turn is
tighter than the radius except at cusps or, for a differential drive, on the spot,
the path is no shorter than the Reeds-Shepp (or Dubins) distance between its ends, and
it ends at the goal pose.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

from navlab import GridMap, PlanStatus, Problem, plan
from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid
from navlab.curves import dubins_length, reeds_shepp_length
from navlab.geometry.footprint import Footprint
from navlab.planners.pose.hybrid_astar import hybrid_astar


def wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def footprint_polygon(fp: Footprint, pose):
    x, y, th = pose
    if fp.is_disc:
        from shapely.geometry import Point

        return Point(x, y).buffer(max(fp.radius, 1e-9), quad_segs=64)
    c, s = math.cos(th), math.sin(th)
    return Polygon([(x + c * vx - s * vy, y - (s * vx + c * vy)) for vx, vy in fp.vertices])


def check_car_path(occ, r, fp, radius, start, goal, kinematics="car"):
    """Every property of the issue, from the poses."""
    poses, dirs = r.poses, r.directions
    assert poses.shape == (len(r.path), 3) and dirs.shape == (len(poses),)
    np.testing.assert_array_equal(poses[:, :2], r.path)
    assert set(np.unique(dirs)) <= {-1, 1}
    # ends: exactly the start, the goal within 0.05 cells and 1 degree
    np.testing.assert_allclose(poses[0], start, atol=1e-9)
    assert math.hypot(*(poses[-1, :2] - goal[:2])) <= 0.05
    if goal[2] is not None:
        assert abs(wrap(poses[-1, 2] - goal[2])) <= math.radians(1)
    # consecutive poses at most a cell apart
    step = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert step.max() <= 1.0 + 1e-9
    # collision-free: the footprint clear of every blocked square and inside the map
    h, w = occ.shape
    walls = unary_union([box(x - .5, y - .5, x + .5, y + .5) for y, x in zip(*np.nonzero(occ),
                                                                             strict=True)])
    inside = box(-0.5, -0.5, w - 0.5, h - 0.5)
    for p in poses:
        shape = footprint_polygon(fp, p)
        assert inside.contains(shape), p
        assert walls.is_empty or not shape.intersects(walls), p
    # a car's motion: each step along the heading (Y up: dy_up = -dy), signed as directions
    dx, dy_up = np.diff(poses[:, 0]), -np.diff(poses[:, 1])
    moving = step > 1e-9
    mid = poses[:-1, 2] + wrap(np.diff(poses[:, 2])) / 2
    along = dx * np.cos(mid) + dy_up * np.sin(mid)
    across = -dx * np.sin(mid) + dy_up * np.cos(mid)
    assert np.all(np.abs(across[moving]) <= 1e-6 + 0.01 * step[moving])   # no sideways slip
    assert np.all(np.sign(along[moving]) == dirs[1:][moving])
    if kinematics == "car-forward":
        assert (dirs == 1).all()
    # the turning radius: never tighter than the minimum, except on the spot for diff
    turn = np.abs(wrap(np.diff(poses[:, 2])))
    # an arc turning phi has the chord 2 R sin(phi / 2): the radius each step implies
    bent = moving & (turn > 1e-9)
    implied = step[bent] / (2 * np.sin(turn[bent] / 2))
    assert np.all(implied >= radius * (1 - 1e-6)), implied.min()
    if kinematics != "diff":
        assert not np.any((turn > 1e-9) & ~moving)            # no turn on the spot
    else:
        assert r.stats["min_turn_radius"] is None or r.stats["min_turn_radius"] >= 0
    if r.stats["min_turn_radius"] is not None and kinematics != "diff":
        assert r.stats["min_turn_radius"] >= radius - 1e-9
    # no shorter than the curve without obstacles
    a = (start[0], -start[1], start[2])
    b = (poses[-1, 0], -poses[-1, 1], poses[-1, 2])
    bound = {"car": reeds_shepp_length, "car-forward": dubins_length}.get(kinematics)
    if bound is not None:
        assert r.stats["arc_length"] >= bound(a, b, radius) - 1e-6
    assert r.length <= r.stats["arc_length"] + 1e-9       # chords of the arcs
    # cusps are where the direction flips
    assert r.cusps == np.flatnonzero(np.diff(dirs) != 0).tolist()


@st.composite
def car_problems(draw):
    h, w = draw(st.integers(14, 26)), draw(st.integers(14, 30))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = np.zeros((h, w), bool)
    for _ in range(draw(st.integers(0, 5))):       # a few boxes
        x, y = rng.integers(0, w), rng.integers(0, h)
        occ[y:y + rng.integers(1, 5), x:x + rng.integers(1, 5)] = True
    fp = draw(st.sampled_from(["disc:0", "disc:0.8", "rect:3,1.5,0.7", "rect:2.5,1.2",
                               "polygon:-0.5,-0.6;2,-0.6;2.4,0;2,0.6;-0.5,0.6"]))
    kin = draw(st.sampled_from(["car", "car", "car-forward", "diff"]))
    radius = draw(st.sampled_from([2.0, 3.0, 4.5]))
    fpp = Footprint.parse(fp)
    free = np.argwhere(~occ)
    rng.shuffle(free)
    pick = []
    for y, x in free:
        th = float(rng.uniform(-math.pi, math.pi))
        from navlab.geometry.footprint import poses_collide

        if not poses_collide(occ, np.zeros(occ.shape), fpp, [(x, y, th)])[0]:
            pick.append((int(x), int(y), th))
        if len(pick) == 2:
            break
    if len(pick) < 2:
        occ[:] = False
        pick = [(3, 3, 0.0), (w - 4, h - 4, 1.0)]
    goal_free = draw(st.booleans())
    return occ, fp, kin, radius, pick[0], pick[1], goal_free


@settings(max_examples=40, deadline=None)
@given(car_problems())
def test_every_path_is_a_collision_free_car_path_to_the_goal_pose(case):
    occ, fp, kin, radius, s, g, goal_free = case
    grid = GridMap.from_occupancy(occ)
    r = hybrid_astar(Problem(grid, s[:2], g[:2]), kinematics=kin, min_turn_radius=radius,
                     footprint=fp, start_heading=s[2],
                     goal_heading=None if goal_free else g[2], max_expansions=4000,
                     headings=36)
    if not r.found:
        assert r.status in (PlanStatus.NO_PATH, PlanStatus.EXPANSION_LIMIT)
        assert r.poses is None and len(r.path) == 0
        return
    check_car_path(occ, r, Footprint.parse(fp), radius, s,
                   (g[0], g[1], None if goal_free else g[2]), kin)


def test_parallel_parking_reverses_into_the_slot():
    occ = np.zeros((30, 60), bool)
    occ[20:, :] = True                  # the kerb
    occ[16:20, 10:20] = True            # the car behind
    occ[16:20, 31:45] = True            # the car in front: a slot of 11 cells
    fp = Footprint.parse("rect:8,3.4,2.5")
    r = hybrid_astar(Problem(GridMap.from_occupancy(occ), (25, 10), (22, 17)),
                     min_turn_radius=6.0, footprint=fp, start_heading=0.0, goal_heading=0.0)
    assert r.found
    check_car_path(occ, r, fp, 6.0, (25, 10, 0.0), (22, 17, 0.0))
    assert (r.directions == -1).any() and len(r.cusps) >= 1       # it had to back in


def test_a_long_robot_turns_round_in_a_corridor_only_by_reversing():
    occ = np.ones((14, 40), bool)
    occ[3:11, 1:39] = False             # a corridor 8 cells wide
    fp = Footprint.parse("rect:5,2")    # a U-turn at radius 3 sweeps 9.4 cells
    grid = GridMap.from_occupancy(occ)
    r = hybrid_astar(Problem(grid, (20, 7), (20, 7)), min_turn_radius=3.0, footprint=fp,
                     start_heading=0.0, goal_heading=math.pi)
    assert r.found and len(r.cusps) >= 1
    check_car_path(occ, r, fp, 3.0, (20, 7, 0.0), (20, 7, math.pi))
    fwd = hybrid_astar(Problem(grid, (20, 7), (20, 7)), kinematics="car-forward",
                       min_turn_radius=3.0, footprint=fp, start_heading=0.0,
                       goal_heading=math.pi, max_expansions=20000)
    assert not fwd.found                # forward only: no room to turn
    diff = hybrid_astar(Problem(grid, (20, 7), (20, 7)), kinematics="diff", min_turn_radius=0,
                        footprint="rect:3,2", start_heading=0.0, goal_heading=math.pi)
    assert diff.found and diff.stats["min_turn_radius"] == 0.0    # turned on the spot
    check_car_path(occ, diff, Footprint.parse("rect:3,2"), math.inf, (20, 7, 0.0),
                   (20, 7, math.pi), "diff")


def test_without_obstacles_the_path_is_the_reeds_shepp_curve():
    grid = GridMap.from_occupancy(np.zeros((40, 40), bool))
    for s, g in [((8, 20, 0.0), (30, 22, 0.0)), ((20, 20, 0.0), (16, 20, math.pi / 2)),
                 ((10, 10, 1.0), (30, 30, -2.0))]:
        r = hybrid_astar(Problem(grid, s[:2], g[:2]), min_turn_radius=4.0,
                         start_heading=s[2], goal_heading=g[2])
        want = reeds_shepp_length((s[0], -s[1], s[2]), (g[0], -g[1], g[2]), 4.0)
        assert r.found and r.stats["arc_length"] == pytest.approx(want, rel=1e-9)
        assert r.expanded == 1                                 # the first analytic try


def test_no_path_is_a_status_and_bad_input_one_line():
    occ = np.zeros((9, 15), bool)
    occ[:, 7] = True
    grid = GridMap.from_occupancy(occ)
    r = plan(grid, (1, 4), (13, 4), algorithm="hybrid-astar")
    assert r.status is PlanStatus.NO_PATH and "\n" not in r.notes[-1] if r.notes else True
    free = GridMap.from_occupancy(np.zeros((9, 15), bool))
    with pytest.raises(InvalidOption, match="unknown kinematics 'bike'"):
        plan(free, (1, 4), (13, 4), algorithm="hybrid-astar", kinematics="bike")
    with pytest.raises(InvalidOption, match="min_turn_radius must be a number > 0"):
        plan(free, (1, 4), (13, 4), algorithm="hybrid-astar", min_turn_radius=0)
    with pytest.raises(InvalidOption, match="footprint 'rect:1': rect takes"):
        plan(free, (1, 4), (13, 4), algorithm="hybrid-astar", footprint="rect:1")
    with pytest.raises(StartInvalid, match=r"^start 1,4 facing 0 deg: the footprint "
                                           r"rect:4,2 touches an obstacle or leaves the map$"):
        plan(free, (1, 4), (13, 4), algorithm="hybrid-astar", footprint="rect:4,2",
             start_heading=0.0)
    with pytest.raises(GoalInvalid, match=r"^goal 14,4 facing 0 deg"):
        plan(free, (1, 4), (13, 4), algorithm="hybrid-astar", footprint="rect:2,1",
             start_heading=0.0, goal_pose=(14.0, 4.0, 0.0))


def test_budget_statuses():
    rng = np.random.default_rng(4)
    occ = rng.random((40, 40)) < 0.15
    occ[2:5, 2:5] = occ[35:38, 35:38] = False
    r = plan(GridMap.from_occupancy(occ), (3, 3), (36, 36), algorithm="hybrid-astar",
             max_expansions=3)
    assert r.status is PlanStatus.EXPANSION_LIMIT and not r.found
