"""The built-in scenarios with people (issue 26) and the benchmark's scenario families.

Each is checked for fairness, independently of the generator's own check: no moving
obstacle faster than 0.8 of the robot's top speed; none whose disc comes within 2 m
of the robot's centre at t = 0; none on the goal at t = 0, none coming to rest there;
every route inside the free space; start and goal free, and joined by a path on the
static map (A* through ``navlab.plan`` on the map grown by the robot's radius). The
families are also checked for what they promise (the crossing is timed, the head-on
corridor is about 2 m wide, the overtaken person is slower and ahead, the door is on
the way, the crowds have their size) and for being a pure function of their seed.

Whether a controller keeps these promises is not asserted here: the controllers are
being changed for issue 26 (the promise tests come with them).
"""

from __future__ import annotations

import importlib.util
import itertools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import navlab
from navlab.cspace import CSpace
from navlab.geometry.frame import Frame
from navlab.sim import builtin_names, load_scenario
from navlab.sim.world import World

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_moving.py"

#: the built-in scenarios with people, and what each promises
NEW = ["crossing-timed", "head-on", "overtake", "doorway", "crowd", "small-robot"]


def load_bench():
    name = "navlab_bench_moving"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def static_world(scen):
    return World(scen.known, add=scen.add, remove=scen.remove)


def route_points(m, step=0.05):
    """Points along a waypoint route (closed for a loop of three or more)."""
    pts = np.asarray(m.waypoints, dtype=float)
    if m.mode == "loop" and len(pts) > 2:
        pts = np.vstack([pts, pts[:1]])
    out = [pts[0]]
    for a, b in itertools.pairwise(pts):
        n = max(math.ceil(np.linalg.norm(b - a) / step), 1)
        out += [a + (b - a) * k / n for k in range(1, n + 1)]
    return np.array(out)


def assert_fair(scen):
    robot = scen.robot
    sx, sy = scen.start
    gx, gy = scen.goal
    static = static_world(scen)
    assert scen.moving, scen.name
    for k, m in enumerate(scen.moving):
        # the fastest it ever goes, from its schedule, not from its field
        ts = np.arange(0.0, 40.0, 0.05)
        xy = np.array([m.position(t) for t in ts])
        fastest = float(np.max(np.hypot(*np.diff(xy, axis=0).T)) / 0.05)
        assert fastest <= 0.8 * robot.max_speed + 1e-6, (scen.name, k, fastest)
        assert m.max_speed <= 0.8 * robot.max_speed + 1e-9, (scen.name, k)
        c = m.position(0.0)
        assert math.hypot(c[0] - sx, c[1] - sy) - m.radius >= 2.0 - 1e-9, (scen.name, k)
        assert math.hypot(c[0] - gx, c[1] - gy) >= m.radius + robot.radius, (scen.name, k)
        if m.velocity is None:
            if m.mode == "stop":
                e = m.waypoints[-1]
                assert math.hypot(e[0] - gx, e[1] - gy) >= m.radius + robot.radius, (
                    scen.name, k, "comes to rest on the goal")
            for x, y in route_points(m):
                assert static.clearance(x, y, 0.0, 2.0) >= m.radius - 1e-9, (
                    scen.name, k, "walks into a wall", x, y)
    # start and goal free, a path between them on the static map grown by the radius
    true = static.true
    assert static.clearance(sx, sy, 0.0, 2.0) >= robot.radius
    assert static.clearance(gx, gy, 0.0, 2.0) >= robot.radius
    assert scen.world().clearance(sx, sy, 0.0, 3.0) >= robot.radius
    space = CSpace(true, robot.radius, edge_is_wall=True)
    f = Frame(true)
    s, g = f.cell_of(sx, sy), f.cell_of(gx, gy)
    assert not space.inflated.occupancy[s[1], s[0]]
    assert not space.inflated.occupancy[g[1], g[0]]
    result = navlab.plan(space.inflated, s, g, "astar")
    assert result.found, scen.name


# ------------------------------------------------------------------ the built-ins
def test_the_new_scenarios_are_built_in_and_listed(capsys):
    assert set(NEW) <= set(builtin_names())
    from navlab.cli.app import main

    assert main(["simulate", "--list"]) == 0
    listed = {ln.split()[0] for ln in capsys.readouterr().out.splitlines()}
    assert set(NEW) <= listed


@pytest.mark.parametrize("name", NEW)
def test_a_built_in_scenario_with_people_is_fair_and_states_its_promise(name):
    scen = load_scenario(name)
    assert scen.name == name
    assert "a good controller" in scen.description.lower(), scen.description
    assert_fair(scen)
    # the start heading looks at the goal's side (the robot need not turn round first)
    to_goal = math.atan2(scen.goal[1] - scen.start[1], scen.goal[0] - scen.start[0])
    assert abs(math.remainder(to_goal - scen.heading, math.tau)) < math.radians(45)


def test_crossing_timed_meets_the_robot_at_the_crossing_point():
    scen = load_scenario("crossing-timed")
    bench = load_bench()
    r = scen.robot
    (m,) = scen.moving
    sx, sy = scen.start
    # the straight line is y = sy; the person crosses it at x = 6
    d = 6.0 - sx
    t_meet = bench.time_at_full_speed(d, r.max_speed, r.max_accel)
    c = m.position(t_meet)
    assert abs(c[0] - 6.0) < 1e-9 and abs(c[1] - sy) < 0.02, (t_meet, c)


def test_head_on_corridor_is_two_metres_and_the_person_walks_at_the_robot():
    scen = load_scenario("head-on")
    occ = scen.known.occupancy
    col = occ[:, occ.shape[1] // 2]
    assert abs((~col).sum() * scen.known.resolution - 2.0) < 1e-9
    (m,) = scen.moving
    a, b = np.asarray(m.waypoints)
    assert b[0] < a[0] and abs(a[1] - scen.start[1]) < 0.3    # toward the robot, mid-way


def test_overtake_person_is_slower_ahead_and_going_the_same_way():
    scen = load_scenario("overtake")
    (m,) = scen.moving
    a, b = np.asarray(m.waypoints)
    assert a[0] > scen.start[0] and b[0] > a[0] and b[0] > scen.goal[0]
    assert m.speed < 0.5 * scen.robot.max_speed


def test_small_robot_has_a_small_real_robots_figures():
    scen = load_scenario("small-robot")
    r, s = scen.robot, scen.sensor
    assert 0.09 <= r.radius <= 0.12 and r.max_speed == pytest.approx(0.22)
    assert s.beams == 360 and s.fov == pytest.approx(2 * math.pi)
    assert s.min_range == pytest.approx(0.12) and s.max_range == pytest.approx(3.5)
    # a map of navlab's own: a walled room with furniture on it
    assert scen.known.name == "room" and scen.known.occupancy.sum() > 0
    assert len(scen.moving) >= 3


# ------------------------------------------------------------------ the families
FAMILY_SEEDS = [(fam, i) for fam in ("crossing", "head-on", "overtake", "doorway", "crowd-5",
                                     "crowd-10", "crowd-20") for i in range(3)]


@pytest.mark.parametrize("family,index", FAMILY_SEEDS)
def test_a_family_variant_is_fair(family, index):
    bench = load_bench()
    spec = bench.generate(family, index)
    scen = bench.to_scenario(spec)
    assert_fair(scen)
    assert bench.fairness(scen) == []
    # the straight line from start to goal is free of static obstacles (for IR-SIM)
    static = static_world(scen)
    for u in np.linspace(0.0, 1.0, 200):
        x = scen.start[0] + u * (scen.goal[0] - scen.start[0])
        y = scen.start[1] + u * (scen.goal[1] - scen.start[1])
        assert static.clearance(x, y, 0.0, 1.0) >= scen.robot.radius


def test_families_are_a_pure_function_of_their_seed():
    bench = load_bench()
    for fam in bench.FAMILIES:
        assert bench.generate(fam, 4) == bench.generate(fam, 4)
        assert bench.generate(fam, 4) != bench.generate(fam, 5)
        assert bench.generate(fam, 4, seed=1) != bench.generate(fam, 4)


def test_what_each_family_promises():
    bench = load_bench()
    r = bench.ROBOT
    for i in range(4):
        # crossing: at 30-150 degrees, on the robot's line at the time it would be there
        scen = bench.to_scenario(bench.generate("crossing", i))
        (m,) = scen.moving
        s, g = np.asarray(scen.start), np.asarray(scen.goal)
        e = (g - s) / np.linalg.norm(g - s)
        wps = np.asarray(m.waypoints)
        assert len(wps) == 3        # (where it starts), the crossing point, where it stops
        p = wps[1]
        u = (wps[2] - p) / np.linalg.norm(wps[2] - p)
        angle = math.degrees(math.acos(float(np.clip(e @ u, -1, 1))))
        assert 30 - 1e-6 <= angle <= 150 + 1e-6
        d = float((p - s) @ e)
        assert abs(float((p - s) @ np.array([-e[1], e[0]]))) < 0.01       # on the line
        t = bench.time_at_full_speed(d, r["max_speed"], r["max_accel"])
        assert np.linalg.norm(m.position(t) - p) < 0.01
        # head-on: a corridor about 2 m wide, the person walking toward the robot
        scen = bench.to_scenario(bench.generate("head-on", i))
        width = (~scen.known.occupancy[:, 5]).sum() * scen.known.resolution
        assert 1.8 - 1e-9 <= width <= 2.4 + 1e-9
        (m,) = scen.moving
        a, b = np.asarray(m.waypoints)
        assert b[0] < a[0]
        # overtake: slower, ahead, the same way
        scen = bench.to_scenario(bench.generate("overtake", i))
        (m,) = scen.moving
        a, b = np.asarray(m.waypoints)
        assert a[0] > scen.start[0] and b[0] > a[0] and m.speed < 0.6 * r["max_speed"]
        # doorway: a wall across the room with one gap, which the person walks through
        scen = bench.to_scenario(bench.generate("doorway", i))
        occ = scen.known.occupancy
        cols = [c for c in range(1, occ.shape[1] - 1) if occ[1:-1, c].sum() > occ.shape[0] / 2]
        assert cols, "no wall across the room"
        xw = Frame(scen.known).to_world(np.array([cols[0], 0.0]))[0]
        path = np.array([m.position(t) for t in np.arange(0.0, 60.0, 0.1)
                         for m in scen.moving])
        assert (path[:, 0] > xw + 0.5).any() and (path[:, 0] < xw - 0.5).any()
    for n in (5, 10, 20):
        scen = bench.to_scenario(bench.generate(f"crowd-{n}", 0))
        assert len(scen.moving) == n
        assert all(m.mode in ("bounce", "loop") for m in scen.moving)


def test_irsim_world_of_a_variant_without_irsim():
    """The IR-SIM world is plain data: the walls' inner faces, the people, the robot."""
    bench = load_bench()
    occ = np.zeros((5, 7), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    segs = bench.wall_segments(occ, 0.5)
    # a room's wall: the four inner faces, as one segment each
    assert sorted(tuple(map(tuple, s)) for s in segs) == sorted([
        ((0.5, 2.0), (3.0, 2.0)), ((0.5, 0.5), (3.0, 0.5)),
        ((0.5, 0.5), (0.5, 2.0)), ((3.0, 0.5), (3.0, 2.0))])
    spec = bench.generate("doorway", 0)
    scen = bench.to_scenario(spec)
    w = bench.irsim_world(scen)
    assert w["world"]["step_time"] == scen.sim.dt
    (robot,) = w["robot"]
    assert robot["behavior"]["name"] == "rvo" and robot["shape"]["radius"] == scen.robot.radius
    people = [o for o in w["obstacle"] if o["name"].startswith("person")]
    walls = [o for o in w["obstacle"] if o["name"].startswith("wall")]
    assert len(people) == len(scen.moving)
    assert all(o["shape"]["name"] == "linestring" for o in walls)
    assert max(math.dist(*o["shape"]["vertices"]) for o in walls) <= bench.WALL_PIECE + 1e-9
    # every wall piece lies on the boundary of a blocked cell of the true map
    f = Frame(scen.known)
    true = static_world(scen)
    for o in walls:
        (x0, y0), (x1, y1) = o["shape"]["vertices"]
        mx, my = (x0 + x1) / 2, (y0 + y1) / 2
        assert true.clearance(mx, my, 0.0, 1.0) < f.res / 2 + 1e-6


def test_a_variant_in_irsim_when_it_is_installed():
    pytest.importorskip("irsim")
    bench = load_bench()
    out = bench.run_irsim(bench.generate("crossing", 0))
    assert out["reason"] in ("goal reached", "collision", "time limit")
    assert out["success"] == (out["reason"] == "goal reached")
    assert math.isfinite(out["min_gap_m"]) and out["step_ms"] > 0
