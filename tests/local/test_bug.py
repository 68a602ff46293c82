"""Bug1 and Bug2: the papers' path-length bounds on random polygonal worlds, unreachable
goals reported (never looped on), hit and leave points, and the two built-in
comparisons.

The bounds (Lumelsky and Stepanov 1987) are for a point that moves on the boundaries
of the obstacles: Bug1 travels at most ``D + 1.5 sum p_i`` and Bug2 at most
``D + sum n_i p_i / 2`` (``D`` the start-goal distance, ``p_i`` the perimeter of
obstacle ``i``, ``n_i`` the number of times the start-goal segment crosses it; the
sums over the obstacles met). Our robot is a disc, and its centre follows each
obstacle at ``d_f = radius + follow_distance``: it is a point moving on the boundary
of the obstacle grown by ``d_f`` (the C-space obstacle of a disc of that radius).
So ``p_i`` is the perimeter of that grown obstacle, and ``n_i`` counts the
segment's crossings of its boundary. The obstacles are what the world really holds:
the random polygons rasterised onto the grid (every cell a polygon overlaps), not the
polygons themselves; both are grown and measured with shapely, independently of the
controller. The robot only approximates that boundary (it tracks the distance with
a feedback law), so the test also checks that while it follows a boundary it stays
off the obstacle and near it, and that each loop Bug1 reports is at least the
perimeter grown by ``d_f - 0.05`` m and short of two rounds. On
these worlds the paths come to 0.81-0.88 of Bug1's bound and 0.37-0.68 of Bug2's.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import unary_union

from navlab.local.bug import Bug1, Bug2
from navlab.sim import load_scenario, parse_scenario, simulate
from navlab.sim.world import Shape

BAND = 0.05
ROOM = (12.0, 8.0)
RES = 0.1

BASE = """
map: {room: [12.0, 8.0], resolution: 0.1}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.6, max_omega: 1.5, max_accel: 0.8, max_alpha: 3.0}
start: [1.0, 4.0]
goal: [11.0, 4.0]
sensor: {beams: 360, fov_deg: 360, max_range: 4.0, noise_std: 0.01}
planner: {name: none}
controller: {name: bug1}
sim: {dt: 0.1, time_limit: 400}
"""


def random_world(seed: int) -> tuple[list[Polygon], tuple[float, float], tuple[float, float]]:
    """One to three random convex polygons between start and goal, kept apart.

    Apart from each other, from the room's walls and from start and goal by more than
    twice the follow distance, so that each grown obstacle is one obstacle of its own;
    at least one of them across the straight line from start to goal.
    """
    rng = np.random.default_rng(seed)
    while True:   # until the start-goal segment meets an obstacle
        polys, start, goal = _draw(rng)
        m_line = LineString([start, goal])
        if any(p.intersects(m_line) for p in polys):
            return polys, start, goal


def _draw(rng: np.random.Generator) -> tuple[list[Polygon], tuple[float, float],
                                             tuple[float, float]]:
    d_f = 0.35
    start = (1.0, float(rng.uniform(2.0, 6.0)))
    goal = (11.0, float(rng.uniform(2.0, 6.0)))
    polys: list[Polygon] = []
    tries = 0
    want = int(rng.integers(1, 4))
    while len(polys) < want and tries < 500:
        tries += 1
        cx, cy = rng.uniform(3.0, 9.0), rng.uniform(1.8, 6.2)
        k = int(rng.integers(3, 8))
        ang = np.sort(rng.uniform(0, 2 * math.pi, k))
        rad = rng.uniform(0.4, 1.6, k)
        p = Polygon(np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])).convex_hull
        if p.area < 0.3:
            continue
        grown = p.buffer(2 * d_f + 0.3)
        inside = box(0.1 + 2 * d_f + 0.3, 0.1 + 2 * d_f + 0.3,
                     ROOM[0] - 0.1 - 2 * d_f - 0.3, ROOM[1] - 0.1 - 2 * d_f - 0.3)
        if not inside.contains(p) or any(grown.intersects(q) for q in polys):
            continue
        if grown.contains(Point(start)) or grown.contains(Point(goal)):
            continue
        polys.append(p)
    return polys, start, goal


def cells_of(poly: Polygon) -> tuple[list[tuple[int, int]], Polygon]:
    """The grid cells a polygon overlaps with positive area, and their union (metres)."""
    h = round(ROOM[1] / RES)
    x0, y0, x1, y1 = poly.bounds
    cells, squares = [], []
    for i in range(int(x0 / RES) - 1, int(x1 / RES) + 2):
        for j in range(int(y0 / RES) - 1, int(y1 / RES) + 2):
            sq = box(i * RES, j * RES, (i + 1) * RES, (j + 1) * RES)
            if poly.intersection(sq).area > 1e-9:
                cells.append((i, h - 1 - j))
                squares.append(sq)
    return cells, unary_union(squares)


def run_world(seed: int, controller: str):
    polys, start, goal = random_world(seed)
    scen = parse_scenario(BASE)
    shapes, blocks = [], []
    for p in polys:
        cells, union = cells_of(p)
        shapes.append(Shape("cells", tuple(float(v) for c in cells for v in c)))
        blocks.append(union)
    scen = replace(scen, add=tuple(shapes), start=start, goal=goal,
                   heading=math.atan2(goal[1] - start[1], goal[0] - start[0]))
    # the Bugs' bounds are about a static world: no tracking (the tracker takes the part
    # of an unmapped polygon that a robot following its boundary sees for a disc that
    # slides with it, now and then, and the yield guard then brakes for it)
    scen = scen.with_overrides(controller=controller, prediction="none")
    return simulate(scen, seed=seed), blocks, start, goal


def met(blocks: list[Polygon], run, d_f: float) -> list[int]:
    """The obstacles whose grown outline a hit point lies on."""
    out = []
    for e in run.controller_report["hits"]:
        p = Point(e["where"])
        i = int(np.argmin([b.distance(p) for b in blocks]))
        assert blocks[i].distance(p) <= d_f + BAND, (e, blocks[i].distance(p))
        out.append(i)
    return sorted(set(out))


def check_following_band(run, blocks: list[Polygon], d_f: float) -> None:
    """While it follows a boundary, the centre stays between the rim and the band."""
    tr = run.trajectory
    hits = [e["t"] for e in run.events if e["kind"] == "hit"]
    leaves = [e["t"] for e in run.events if e["kind"] in ("leave", "unreachable")] + [math.inf]
    union = unary_union(blocks)
    for t0 in hits:
        t1 = min(t for t in leaves if t > t0)
        seg = tr[(tr[:, 0] > t0 + 3.0) & (tr[:, 0] < t1 - 1.0)]
        if len(seg) == 0:
            continue
        d = np.array([union.distance(Point(x, y)) for x, y in seg[:, 1:3]])
        assert d.min() >= 0.2, d.min()                # never closer than its radius
        assert d.max() <= d_f + 0.35, d.max()         # it keeps to the obstacle


@pytest.mark.parametrize("seed", range(6))
def test_bug1_path_length_bound_on_random_polygons(seed):
    run, blocks, start, goal = run_world(seed, "bug1")
    assert run.success and run.collisions == 0, (run.reason, run.events[-3:])
    d_f = 0.2 + Bug1.defaults["follow_distance"]
    D = math.dist(start, goal)
    idx = met(blocks, run, d_f)
    assert idx, "the world puts an obstacle on the way"
    perim = [shapely.length(blocks[i].buffer(d_f).exterior) for i in idx]
    bound = D + 1.5 * sum(perim)
    assert run.path_length_m <= bound, (run.path_length_m, bound, perim)
    # it went round each obstacle it hit once: each loop (in the order of the hits) is
    # at least the perimeter just inside the band, and well short of two rounds
    rep = run.controller_report
    assert len(rep["loops"]) == len(rep["hits"])
    for loop, hit in zip(rep["loops"], rep["hits"], strict=True):
        i = int(np.argmin([b.distance(Point(hit["where"])) for b in blocks]))
        p_in = shapely.length(blocks[i].buffer(d_f - BAND).exterior)
        p_out = shapely.length(blocks[i].buffer(d_f + BAND).exterior)
        assert p_in <= loop["perimeter_m"] <= 1.5 * p_out, (loop, p_in, p_out)
    check_following_band(run, blocks, d_f)


@pytest.mark.parametrize("seed", range(6))
def test_bug2_path_length_bound_on_random_polygons(seed):
    run, blocks, start, goal = run_world(seed, "bug2")
    assert run.success and run.collisions == 0, (run.reason, run.events[-3:])
    d_f = 0.2 + Bug2.defaults["follow_distance"]
    D = math.dist(start, goal)
    m_line = LineString([start, goal])
    total = 0.0
    for i in met(blocks, run, d_f):
        grown = blocks[i].buffer(d_f)
        crossing = m_line.intersection(grown.exterior)
        n_i = len(getattr(crossing, "geoms", [crossing])) if not crossing.is_empty else 0
        total += n_i * shapely.length(grown.exterior) / 2
    assert run.path_length_m <= D + total, (run.path_length_m, D + total)
    # it left every obstacle it hit, on the m-line, closer to the goal than it hit it
    rep = run.controller_report
    assert len(rep["leaves"]) == len(rep["hits"])
    for h, lv in zip(rep["hits"], rep["leaves"], strict=True):
        assert m_line.distance(Point(lv["where"])) <= 0.1
        assert math.dist(lv["where"], goal) < math.dist(h["where"], goal)
    check_following_band(run, blocks, d_f)


@pytest.mark.parametrize("controller", ["bug1", "bug2"])
@pytest.mark.parametrize("follow", ["left", "right"])
def test_an_enclosed_goal_is_reported_unreachable_in_a_bounded_run(controller, follow):
    scen = load_scenario("enclosed-goal").with_overrides(
        controller=controller, controller_params={"follow": follow})
    run = simulate(scen, seed=0)
    assert run.reason == "goal unreachable" and not run.success and run.collisions == 0
    assert run.time_s < scen.sim.time_limit / 2
    kinds = [e["kind"] for e in run.events]
    assert kinds[0] == "hit" and kinds[-1] == "unreachable"
    # one circuit of the box (grown by the follow distance), and for Bug1 the way back
    # to its closest point: never a second circuit
    box_outline = box(6.5, 2.5, 9.5, 5.5).buffer(0.35).exterior.length
    limit = (2.0 if controller == "bug1" else 1.2) * box_outline + math.dist(scen.start,
                                                                               scen.goal)
    assert run.path_length_m <= limit
    rep = run.controller_report
    assert rep["outcome"].startswith("goal unreachable") and len(rep["hits"]) == 1


def test_an_unreachable_goal_inside_a_room_the_robot_is_in():
    # the robot is boxed in with the goal outside: the same verdict from the inside
    scen = parse_scenario(BASE.replace("start: [1.0, 4.0]", "start: [3.0, 4.0]") + """
world:
  add:
    - box: [1.5, 2.5, 4.5, 2.7]
    - box: [1.5, 5.3, 4.5, 5.5]
    - box: [1.5, 2.5, 1.7, 5.5]
    - box: [4.3, 2.5, 4.5, 5.5]
""")
    for name in ("bug1", "bug2"):
        run = simulate(scen.with_overrides(controller=name), seed=1)
        assert run.reason == "goal unreachable" and run.collisions == 0, (name, run.events)


def test_hits_and_leaves_are_events_and_in_the_report():
    run = simulate(load_scenario("u-trap").with_overrides(controller="bug2", planner="none"),
                   seed=0)
    assert run.success
    rep = run.controller_report
    ev = [e for e in run.events if e["kind"] in ("hit", "leave")]
    assert [e["kind"] for e in ev] == ["hit", "leave"]
    assert [e["where"] for e in ev] == [rep["hits"][0]["where"], rep["leaves"][0]["where"]]
    # the hit is in front of the U's back, on the line y = 4; the leave behind it
    hx, hy = rep["hits"][0]["where"]
    lx, ly = rep["leaves"][0]["where"]
    assert 5.5 < hx < 6.0 and abs(hy - 4.0) < 0.05
    assert 6.2 < lx < 6.8 and abs(ly - 4.0) < 0.1


def test_bug2_beats_bug1_on_the_wall_and_bug1_beats_bug2_on_the_spiral():
    wall = {c: simulate(load_scenario("bug-wall").with_overrides(controller=c), seed=0)
            for c in ("bug1", "bug2")}
    spiral = {c: simulate(load_scenario("bug-spiral").with_overrides(controller=c), seed=0)
              for c in ("bug1", "bug2")}
    for runs in (wall, spiral):
        assert all(r.success and r.collisions == 0 for r in runs.values())
    assert wall["bug2"].path_length_m < 0.7 * wall["bug1"].path_length_m
    assert spiral["bug1"].path_length_m < 0.7 * spiral["bug2"].path_length_m
    # on the spiral Bug2 strikes the rings more than once, Bug1 never leaves
    assert len(spiral["bug2"].controller_report["hits"]) >= 2
    assert spiral["bug1"].controller_report["leaves"] == []


def test_with_a_global_path_bug1_and_bug2_are_both_run_and_agree_until_a_hit():
    # Issue 26 saw bug1 and bug2 give the same figures to the last digit with a global
    # planner. Both run: the two differ only in how they follow a boundary and where
    # they leave it, and a robot on a planned path that never strikes an obstacle
    # never follows one. So with no hit the runs are equal; alone, on the same wall,
    # where both strike it, they are not.
    planned = {c: simulate(load_scenario("corridor-box").with_overrides(controller=c), seed=0)
               for c in ("bug1", "bug2")}
    assert [r.controller for r in planned.values()] == ["bug1", "bug2"]
    assert all(r.controller_report["hits"] == [] for r in planned.values())
    np.testing.assert_array_equal(planned["bug1"].trajectory, planned["bug2"].trajectory)
    alone = {c: simulate(load_scenario("bug-wall").with_overrides(controller=c), seed=0)
             for c in ("bug1", "bug2")}
    assert all(r.controller_report["hits"] for r in alone.values())
    assert alone["bug1"].trajectory.shape != alone["bug2"].trajectory.shape or not np.array_equal(
        alone["bug1"].trajectory, alone["bug2"].trajectory)
