"""SIPP (navlab.planners.temporal) against a space-time A* written here, and by hand.

The reference is a plain search on the time grid ``t_k = k dt``: a state is (cell, k);
a wait goes to (cell, k + 1), a move of ``m`` samples (its duration ``m dt``) to
(cell', k + m). A cell is unsafe at sample k when an obstacle's centre is nearer to the
cell's centre than its radius + the robot's + half a cell diagonal (computed here in
metres, from the map's resolution and origin, without navlab's frames). A move from
(c, k) needs c safe at the samples k .. k + floor(m/2) and c' at k + ceil(m/2) .. k + m
(each sample charged to the cell the robot's straight-line position is nearer to); a
wait needs the cell safe at k + 1. Every move lasts a whole number of dt (4-connected,
``speed = resolution / (m dt)``), so SIPP's sampled safe intervals describe exactly
this model and the optimal arrivals must agree to float rounding (1e-6 s: sums of
at most a few hundred durations, each exact to 1e-15 relative).

Safety in continuous time is checked on SIPP's exact intervals (obstacles with
piecewise-linear motion, navlab's MovingDisc): the robot's straight-line motion and
its waits sampled every millisecond against the true discs.
"""

from __future__ import annotations

import heapq
import json
import math
import time

import numpy as np
import pytest

from navlab.core.errors import InvalidOption, StartInvalid
from navlab.core.grid import GridMap
from navlab.planners.api import plan as plan_path
from navlab.planners.temporal.sipp import safe_intervals, sipp
from navlab.sim.world import MovingDisc

HALF_DIAG = math.sqrt(2.0) / 2.0


class Bouncer:
    """A disc going to and fro between two points at a constant speed (position only)."""

    def __init__(self, radius: float, a, b, speed: float, phase: float = 0.0):
        self.radius = radius
        self.a, self.b = np.asarray(a, float), np.asarray(b, float)
        self.speed, self.phase = speed, phase
        self.length = float(np.hypot(*(self.b - self.a)))

    def position(self, t: float):
        if self.length == 0:
            return tuple(self.a)
        s = (self.phase + self.speed * t) % (2 * self.length)
        u = s / self.length if s <= self.length else 2 - s / self.length
        return tuple(self.a + u * (self.b - self.a))


# ------------------------------------------------------------------ the reference
def centre_m(grid: GridMap, x: int, y: int) -> tuple[float, float]:
    res = grid.resolution
    ox, oy, _ = grid.origin
    return ox + (x + 0.5) * res, oy + (grid.height - y - 0.5) * res


def unsafe_table(grid: GridMap, obstacles, robot_radius: float, dt: float, kmax: int):
    """unsafe[k, y, x] at t_k = k dt, from the occupancy definition (metres)."""
    h, w = grid.shape
    res = grid.resolution
    xs = np.array([[centre_m(grid, x, y)[0] for x in range(w)] for y in range(h)])
    ys = np.array([[centre_m(grid, x, y)[1] for x in range(w)] for y in range(h)])
    un = np.zeros((kmax + 1, h, w), dtype=bool)
    for k in range(kmax + 1):
        for ob in obstacles:
            px, py = ob.position(k * dt)
            reach = ob.radius + robot_radius + HALF_DIAG * res
            un[k] |= (xs - px) ** 2 + (ys - py) ** 2 < reach ** 2
    return un


def spacetime_astar(grid: GridMap, start, goal, unsafe, m: int, *, wait: bool = True):
    """The earliest arrival sample k at goal (None if none by the last sample)."""
    kmax = unsafe.shape[0] - 1
    occ = grid.occupancy
    h, w = occ.shape
    sx, sy = start
    if unsafe[0, sy, sx]:
        return None

    def hcost(x, y):
        return (abs(x - goal[0]) + abs(y - goal[1])) * m

    lo_half, hi_half = m // 2, (m + 1) // 2
    heap = [(hcost(sx, sy), 0, sx, sy)]
    seen = set()
    while heap:
        _, k, x, y = heapq.heappop(heap)
        if (x, y, k) in seen:
            continue
        seen.add((x, y, k))
        if (x, y) == tuple(goal):
            return k
        if wait and k + 1 <= kmax and not unsafe[k + 1, y, x]:
            heapq.heappush(heap, (k + 1 + hcost(x, y), k + 1, x, y))
        if k + m > kmax:
            continue
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h) or occ[ny, nx]:
                continue
            if unsafe[k:k + lo_half + 1, y, x].any():
                continue
            if unsafe[k + hi_half:k + m + 1, ny, nx].any():
                continue
            heapq.heappush(heap, (k + m + hcost(nx, ny), k + m, nx, ny))
    return None


def random_case(rng, *, size=(8, 12), density=0.2, n_obs=(1, 4), res=1.0):
    w, h = (int(v) for v in rng.integers(size[0], size[1] + 1, 2))
    occ = rng.random((h, w)) < density
    free = np.argwhere(~occ)
    if len(free) < 2:
        occ[:] = False
        free = np.argwhere(~occ)
    i, j = rng.choice(len(free), 2, replace=False)
    start = (int(free[i][1]), int(free[i][0]))
    goal = (int(free[j][1]), int(free[j][0]))
    grid = GridMap(occ, resolution=res, origin=(float(rng.uniform(-2, 2)), 1.0, 0.0))
    ox, oy, _ = grid.origin
    obs = []
    for _ in range(int(rng.integers(n_obs[0], n_obs[1] + 1))):
        a = (ox + rng.uniform(0, w * res), oy + rng.uniform(0, h * res))
        b = (ox + rng.uniform(0, w * res), oy + rng.uniform(0, h * res))
        obs.append(Bouncer(float(rng.uniform(0.1, 0.6)) * res, a, b,
                           float(rng.uniform(0.2, 1.5)) * res, float(rng.uniform(0, 5))))
    return grid, start, goal, obs


# ------------------------------------------------------------------ against the reference
@pytest.mark.parametrize("m", [1, 2, 3])
def test_arrival_equals_spacetime_astar_on_random_maps(m):
    rng = np.random.default_rng(100 + m)
    dt, kmax = 0.25, 120
    agree = found = waited = 0
    t_sipp = t_ref = 0.0
    for _ in range(40):
        grid, start, goal, obs = random_case(rng)
        rr = float(rng.choice([0.0, 0.1]))
        speed = grid.resolution / (m * dt)
        un = unsafe_table(grid, obs, rr, dt, kmax)
        if un[0, start[1], start[0]]:
            with pytest.raises(StartInvalid, match="unsafe"):
                sipp(grid, start, goal, obs, robot_radius=rr, speed=speed, connectivity=4,
                     dt=dt, horizon=kmax * dt)
            continue
        t0 = time.perf_counter()
        k = spacetime_astar(grid, start, goal, un, m)
        t_ref += time.perf_counter() - t0
        r = sipp(grid, start, goal, obs, robot_radius=rr, speed=speed, connectivity=4,
                 dt=dt, horizon=kmax * dt)
        t_sipp += r.time_ms / 1000
        assert r.method == "sampled"
        if k is None:
            assert not r.found, (start, goal, r.arrival_time_s)
        else:
            assert r.found, (start, goal, k * dt, r.notes)
            assert r.arrival_time_s == pytest.approx(k * dt, abs=1e-6)
            check_sampled_plan(r, un, dt, m)
            found += 1
            waited += r.waits > 0
        agree += 1
    assert agree >= 30 and found >= 20 and waited >= 5, (agree, found, waited)
    print(f"m={m}: {found} found, {waited} with waits; SIPP {t_sipp * 1e3:.1f} ms, "
          f"space-time A* {t_ref * 1e3:.1f} ms")


def check_sampled_plan(r, un, dt, m):
    """The plan's own times replayed on the reference's table."""
    assert r.times[0] == 0.0 and r.path[0] == r.start and r.path[-1] == r.goal
    for i in range(len(r.path) - 1):
        (x, y), (nx, ny) = r.path[i], r.path[i + 1]
        assert abs(x - nx) + abs(y - ny) == 1
        ka, kd, kb = (round(t / dt) for t in (r.times[i], r.departures[i], r.times[i + 1]))
        assert kb - kd == m
        assert not un[ka:kd + 1, y, x].any()  # the wait
        assert not un[kd:kd + m // 2 + 1, y, x].any()
        assert not un[kd + (m + 1) // 2:kb + 1, ny, nx].any()
    waits = sum(d > a + 1e-9 for a, d in zip(r.times, r.departures, strict=True))
    assert r.waits == waits


class Parked:
    """A disc that stands at (x, y) until t_leave, then walks up at 0.5 m/s."""

    radius = 0.2

    def __init__(self, x, y, t_leave):
        self.x, self.y, self.t_leave = x, y, t_leave

    def position(self, t):
        return (self.x, self.y + max(0.0, t - self.t_leave) * 0.5)


def test_a_doorway_held_shut_forces_the_same_wait_as_spacetime_astar():
    # a wall with one door, a disc standing in it until 8 s: the robot must wait; the
    # space-time A* expands every (cell, sample) on its side until then, SIPP one state
    # per cell
    occ = np.zeros((20, 30), bool)
    occ[:, 15] = True
    occ[10, 15] = False
    grid = GridMap(occ, resolution=0.1)
    door = grid.cell_to_world((15, 10))
    obs = [Parked(float(door[0]), float(door[1]), 8.0)]
    dt, m, kmax = 0.1, 2, 300
    un = unsafe_table(grid, obs, 0.0, dt, kmax)
    t0 = time.perf_counter()
    k = spacetime_astar(grid, (2, 10), (27, 10), un, m)
    t_ref = time.perf_counter() - t0
    r = sipp(grid, (2, 10), (27, 10), obs, speed=0.1 / (m * dt), connectivity=4, dt=dt,
             horizon=kmax * dt)
    assert r.found and r.arrival_time_s == pytest.approx(k * dt, abs=1e-6)
    assert r.waits == 1 and r.wait_time_s > 5.0 and r.arrival_time_s > 8.0
    print(f"doorway: SIPP {r.time_ms:.1f} ms ({r.expansions} expansions), "
          f"space-time A* {t_ref * 1e3:.1f} ms")


def test_without_waiting_equals_spacetime_astar_without_waits():
    rng = np.random.default_rng(7)
    dt, kmax, m = 0.25, 100, 2
    n = 0
    for _ in range(30):
        grid, start, goal, obs = random_case(rng, size=(6, 9))
        speed = grid.resolution / (m * dt)
        un = unsafe_table(grid, obs, 0.0, dt, kmax)
        if un[0, start[1], start[0]]:
            continue
        k = spacetime_astar(grid, start, goal, un, m, wait=False)
        r = sipp(grid, start, goal, obs, speed=speed, connectivity=4, dt=dt,
                 horizon=kmax * dt, wait=False)
        assert r.found == (k is not None)
        if k is not None:
            assert r.arrival_time_s == pytest.approx(k * dt, abs=1e-6)
            assert r.waits == 0
            n += 1
    assert n >= 15


def test_both_heuristics_give_the_same_arrival_and_static_expands_fewer():
    rng = np.random.default_rng(3)
    fewer = 0
    for _ in range(15):
        grid, start, goal, obs = random_case(rng, size=(12, 16), density=0.3)
        try:
            a = sipp(grid, start, goal, obs, speed=1.0, dt=0.1, horizon=40.0)
        except StartInvalid:
            continue
        b = sipp(grid, start, goal, obs, speed=1.0, dt=0.1, horizon=40.0,
                 heuristic="euclidean")
        assert a.found == b.found
        if a.found:
            assert a.arrival_time_s == pytest.approx(b.arrival_time_s, abs=1e-9)
            fewer += a.expansions <= b.expansions
    assert fewer >= 5


# ------------------------------------------------------------------ continuous safety
def moving_discs(rng, grid, n):
    ox, oy, _ = grid.origin
    w, h = grid.width * grid.resolution, grid.height * grid.resolution
    out = []
    for i in range(n):
        r = float(rng.uniform(0.1, 0.5))
        if i % 2:
            out.append(MovingDisc(r, ((ox + rng.uniform(0, w), oy + rng.uniform(0, h)),),
                                  velocity=(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))),
                                  start_time=float(rng.uniform(0, 2))))
        else:
            pts = tuple((ox + rng.uniform(0, w), oy + rng.uniform(0, h)) for _ in range(3))
            out.append(MovingDisc(r, pts, speed=float(rng.uniform(0.3, 1.2)),
                                  mode=str(rng.choice(["loop", "bounce", "stop"]))))
    return out


def min_gap(r, obstacles, robot_radius, step=1e-3):
    """The least distance between the robot's disc and any obstacle's, over the plan."""
    xy = np.asarray(r.path_xy)
    gap = math.inf
    for i in range(len(xy)):
        spans = [(r.times[i], r.departures[i], xy[i], xy[i])]
        if i + 1 < len(xy):
            spans.append((r.departures[i], r.times[i + 1], xy[i], xy[i + 1]))
        for ta, tb, pa, pb in spans:
            ts = np.append(np.arange(ta, tb, step), tb)
            u = ((ts - ta) / (tb - ta))[:, None] if tb > ta else np.zeros((len(ts), 1))
            rob = pa + u * (pb - pa)
            for ob in obstacles:
                p = np.array([ob.position(t) for t in ts])
                gap = min(gap, float(np.min(np.hypot(*(rob - p).T))) - ob.radius - robot_radius)
    return gap


@pytest.mark.parametrize("connectivity", [4, 8])
def test_exact_plans_are_safe_under_dense_sampling(connectivity):
    rng = np.random.default_rng(11 + connectivity)
    checked = waited = 0
    for _ in range(12):
        grid, start, goal, _ = random_case(rng, size=(10, 14), res=0.5)
        obs = moving_discs(rng, grid, 3)
        rr = float(rng.uniform(0, 0.2))
        try:
            r = sipp(grid, start, goal, obs, robot_radius=rr, speed=0.7,
                     connectivity=connectivity, horizon=60.0)
        except StartInvalid:
            continue
        assert r.method == "exact"
        if not r.found:
            continue
        assert min_gap(r, obs, rr) >= -1e-9
        checked += 1
        waited += r.waits > 0
    assert checked >= 6 and waited >= 1, (checked, waited)


def test_eight_connected_never_arrives_later_than_four_connected():
    rng = np.random.default_rng(5)
    n = 0
    for _ in range(15):
        grid, start, goal, obs = random_case(rng)
        try:
            r4 = sipp(grid, start, goal, obs, speed=1.0, connectivity=4, horizon=60.0)
        except StartInvalid:
            continue
        r8 = sipp(grid, start, goal, obs, speed=1.0, connectivity=8, horizon=60.0)
        if r4.found:
            assert r8.found and r8.arrival_time_s <= r4.arrival_time_s + 1e-9
            static = plan_path(grid, start, goal, "astar")
            assert r8.arrival_time_s >= static.length * grid.resolution - 1e-9
            n += 1
    assert n >= 8


def test_exact_intervals_agree_with_dense_sampling():
    rng = np.random.default_rng(2)
    grid = GridMap(np.zeros((8, 10), bool), resolution=0.5, origin=(1.0, -1.0, 0.0))
    obs = moving_discs(rng, grid, 4)
    si = safe_intervals(grid, obs, robot_radius=0.1, horizon=20.0)
    assert si.method == "exact" and si.count > 0
    ts = np.linspace(0, 20, 4001)
    tracks = [(np.array([ob.position(t) for t in ts]), ob.radius) for ob in obs]
    for y in range(grid.height):
        for x in range(grid.width):
            cx, cy = centre_m(grid, x, y)
            near = np.zeros(len(ts), bool)
            for p, rad in tracks:
                near |= np.hypot(p[:, 0] - cx, p[:, 1] - cy) < rad + 0.1 + HALF_DIAG * 0.5
            safe = np.zeros(len(ts), bool)
            for lo, hi in si.of((x, y)):
                safe |= (ts >= lo - 1e-9) & (ts <= hi + 1e-9)
            assert not (near & safe).any(), (x, y)
            # what is not safe is unsafe, but for the sample nearest an interval's end
            gaps = ~safe & ~near
            for i in np.flatnonzero(gaps):
                assert any(abs(ts[i] - e) < 0.01 for iv in si.of((x, y)) for e in iv), (x, y, ts[i])


# ------------------------------------------------------------------ by hand
def corridor(n=7, res=1.0):
    return GridMap(np.zeros((1, n), bool), resolution=res)


def crossing(t_cross=3.0, vy=2.0, radius=0.2, x=3.5):
    """A disc crossing the corridor's cell (3, 0) (centre 3.5, 0.5) upwards at t_cross."""
    return MovingDisc(radius, ((x, 0.5 - vy * t_cross),), velocity=(0.0, vy))


def test_a_crossing_forces_a_wait_of_known_length():
    # unsafe for cell 3 while |2 (t - 3)| < R = 0.2 + sqrt(2)/2: t in 3 -+ R/2. The robot
    # (1 m/s) would be in cell 3 at t = 3; it must enter it once the disc is gone, its
    # move's second half starting at 3 + R/2: it leaves cell 2 at 2.5 + R/2, having come
    # at 2: a wait of 0.5 + R/2, and arrives at 6 + 0.5 + R/2.
    big_r = 0.2 + HALF_DIAG
    r = sipp(corridor(), (0, 0), (6, 0), [crossing()], speed=1.0, horizon=30.0)
    assert r.found and r.method == "exact" and r.waits == 1
    assert r.wait_time_s == pytest.approx(0.5 + big_r / 2, abs=1e-9)
    assert r.arrival_time_s == pytest.approx(6.5 + big_r / 2, abs=1e-9)
    assert r.path == tuple((x, 0) for x in range(7))
    assert r.departures[2] == pytest.approx(2.5 + big_r / 2) and r.times[2] == pytest.approx(2)
    assert min_gap(r, [crossing()], 0.0) >= 0
    # sampled at 0.01 s: the same to within a sample
    rs = sipp(corridor(), (0, 0), (6, 0), [Bouncer(0.2, (3.5, -5.5), (3.5, 100.5), 2.0)],
              speed=1.0, horizon=30.0, dt=0.01)
    assert rs.method == "sampled" and abs(rs.arrival_time_s - r.arrival_time_s) <= 0.01
    # without waiting: the robot kills time going back and forth (2 s: to cell 1 and back)
    nw = sipp(corridor(), (0, 0), (6, 0), [crossing()], speed=1.0, horizon=30.0, wait=False)
    assert nw.found and nw.waits == 0 and nw.arrival_time_s == pytest.approx(8.0)
    assert [x for x, _ in nw.path] == [0, 1, 2, 1, 2, 3, 4, 5, 6]
    # a robot radius of 0.05 m makes the wait longer by 0.05 / vy
    r2 = sipp(corridor(), (0, 0), (6, 0), [crossing()], robot_radius=0.05, speed=1.0)
    assert r2.wait_time_s == pytest.approx(0.5 + (big_r + 0.05) / 2, abs=1e-9)
    # with 0.3 m, R = 1.207 > 1 reaches cells 2 and 4 too, while |t - 3| < sqrt(R^2 - 1) / 2:
    # the robot waits in cell 1 until it can enter cell 2 just as that clears
    big_r = 0.5 + HALF_DIAG
    side = math.sqrt(big_r ** 2 - 1) / 2
    r3 = sipp(corridor(), (0, 0), (6, 0), [crossing()], robot_radius=0.3, speed=1.0)
    assert r3.waits == 1 and r3.departures[1] == pytest.approx(2.5 + side, abs=1e-9)
    assert r3.arrival_time_s == pytest.approx(7.5 + side, abs=1e-9)
    assert r3.departures[2] == r3.times[2] >= 3.0 + big_r / 2 - 0.5


def test_no_obstacles_is_the_shortest_path_over_the_speed():
    rng = np.random.default_rng(9)
    for conn in (4, 8):
        for _ in range(8):
            grid, start, goal, _ = random_case(rng, size=(15, 25), density=0.25, res=0.2)
            r = sipp(grid, start, goal, [], speed=0.4, connectivity=conn)
            a = plan_path(grid, start, goal, "astar", connectivity=conn)
            assert r.found == a.found
            if a.found:
                assert r.arrival_time_s == pytest.approx(a.length * 0.2 / 0.4, abs=1e-9)
                assert r.waits == 0 and r.length_m == pytest.approx(a.length * 0.2)
                assert r.times[-1] == r.arrival_time_s


def test_unreachable_goals():
    occ = np.zeros((5, 9), bool)
    occ[:, 4] = True  # a wall
    g = GridMap(occ, resolution=1.0)
    r = sipp(g, (0, 0), (8, 4), [])
    assert not r.found and r.status == "no_path" and "static map" in r.notes[0]
    assert r.expansions == 0
    # a disc parked on the only way
    park = MovingDisc(0.3, ((3.5, 0.5),), speed=0.0)
    r = sipp(corridor(), (0, 0), (6, 0), [park], speed=1.0, horizon=20.0)
    assert not r.found and "closed" in r.notes[0]
    # a horizon too near
    r = sipp(corridor(), (0, 0), (6, 0), [], speed=1.0, horizon=5.0)
    assert not r.found and "horizon" in r.notes[0]
    assert sipp(corridor(), (0, 0), (6, 0), [], speed=1.0, horizon=6.0).found
    r = sipp(corridor(), (0, 0), (6, 0), [], speed=1.0, horizon=0.0)
    assert not r.found and "horizon" in r.notes[0]
    r = sipp(corridor(), (2, 0), (2, 0), [], horizon=0.0)
    assert r.found and r.path == ((2, 0),) and r.arrival_time_s == 0.0 and r.length_m == 0.0
    with pytest.raises(InvalidOption, match="before start_time"):
        sipp(corridor(), (0, 0), (6, 0), [], start_time=1.0, horizon=0.5)
    # the budget
    r = sipp(corridor(), (0, 0), (6, 0), [], speed=1.0, max_expansions=3)
    assert r.status == "expansion_limit" and r.expansions == 3


def test_an_unsafe_start_is_a_clear_error():
    with pytest.raises(StartInvalid, match=r"start 3,0 is unsafe at t = 3 s: moving obstacle 1"):
        sipp(corridor(), (3, 0), (6, 0), [crossing(x=0.5), crossing()], start_time=3.0)
    with pytest.raises(StartInvalid, match="on an obstacle"):
        sipp(GridMap(np.eye(3, dtype=bool), resolution=1.0), (0, 0), (2, 1), [])
    with pytest.raises(InvalidOption, match="speed"):
        sipp(corridor(), (0, 0), (6, 0), [], speed=0)
    with pytest.raises(InvalidOption, match="exact"):
        sipp(corridor(), (0, 0), (6, 0), [Bouncer(0.1, (0, 0), (1, 1), 1.0)], intervals="exact")


def test_start_time_shifts_everything():
    a = sipp(corridor(), (0, 0), (6, 0), [crossing(t_cross=13.0)], speed=1.0, start_time=10.0)
    b = sipp(corridor(), (0, 0), (6, 0), [crossing()], speed=1.0)
    assert a.arrival_time_s == pytest.approx(b.arrival_time_s + 10.0)
    assert a.times[0] == 10.0


def test_result_converts_to_a_plan_result():
    r = sipp(corridor(), (0, 0), (6, 0), [crossing()], speed=1.0)
    pr = r.to_plan_result()
    assert pr.found and pr.algorithm == "sipp" and pr.cost == 6.0 and pr.steps == 6
    d = pr.to_dict()
    assert d["arrival_time_s"] == pytest.approx(r.arrival_time_s) and len(d["times"]) == 7


# ------------------------------------------------------------------ the command line
ROOM = "builtin:arena"  # 3.1 m x 3.1 m at 0.05 m


def run(capsys, *args):
    from navlab.cli.app import main

    code = main(["plan", ROOM, *args])
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def plan_schema_check(doc):
    from jsonschema import Draft202012Validator
    from referencing import Registry, Resource

    from navlab import schemas

    reg = Registry().with_resources(
        (schemas.file_name(n), Resource.from_contents(schemas.schema(n))) for n in schemas.names())
    errors = list(Draft202012Validator(schemas.schema("plan"), registry=reg).iter_errors(doc))
    assert not errors, [e.message[:200] for e in errors]


def test_cli_plans_among_moving_discs_text_and_json(tmp_path, capsys):
    f = write(tmp_path, "people.yaml",
              "- {radius: 0.2, start: [1.25, -3.0], velocity: [0.0, 1.0]}\n"
              "- radius: 0.25\n  waypoints: [[0.5, 2.0], [2.5, 2.0]]\n  speed: 0.4\n"
              "  mode: bounce\n")
    code, out, _ = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--moving", f,
                       "--speed", "0.5")
    assert code == 0 and out.startswith("sipp: found")
    assert "2 moving discs, exact safe intervals" in out and "arrival" in out
    code, out, _ = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--moving", f,
                       "--speed", "0.5", "--json")
    d = json.loads(out)
    plan_schema_check(d)
    assert d["algorithm"] == "sipp" and d["moving_obstacles"] == 2
    assert len(d["times"]) == len(d["path"]) and d["times"][-1] == d["arrival_time_s"]
    # a scenario file works too (its world.moving); without --moving: nothing moves
    code, out, _ = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--json")
    d = json.loads(out)
    plan_schema_check(d)
    assert d["moving_obstacles"] == 0 and any("as if nothing moved" in n for n in d["notes"])


def test_cli_no_path_budget_and_unsafe_start_exit_codes(tmp_path, capsys):
    code, out, _ = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--horizon", "3",
                       "--json")
    assert code == 1 and "horizon" in " ".join(json.loads(out)["notes"])
    plan_schema_check(json.loads(out))
    code, _, _ = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--max-expansions", "5")
    assert code == 3
    f = write(tmp_path, "m.yaml", "moving:\n  - {radius: 0.3, start: [0.125, 2.9], velocity: [0, 0]}\n")
    code, _, err = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--moving", f)
    assert code == 2 and "start 2,2 is unsafe at t = 0 s" in err


@pytest.mark.parametrize(("text", "where"), [
    ("moving:\n  - radius: 0.2\n    waypoints: [[0.5, 2.0], [2.5, 2.0]]\n    speed: fast\n",
     ":4: moving[0].speed: must be a number > 0, got 'fast'"),
    ("- {radius: 0.2, start: [1, 1], velocity: [1, 0]}\n- {radius: -1, start: [1, 1], velocity: [1, 0]}\n",
     ":2: moving[1].radius: must be a number > 0"),
    ("world:\n  moving:\n    - {radius: 0.2, waypoints: [[1, 1]], speed: 1}\n",
     ":3: world.moving[0]: needs waypoints"),
    ("- {radius: 0.2, start: [1, 1], velocity: [1, 0], colour: red}\n",
     ":1: moving[0].colour: unknown key"),
    ("just text\n", ":1: expected a list of moving discs"),
    ("- radius: 0.2\n  waypoints: [[0.5, 2.0], [2.5, 2.0]]\n  speed: 0.4\n  behaviour: orca\n",
     ":4: moving[0].behaviour: a disc that reacts has no trajectory known in advance"),
])
def test_cli_bad_moving_files_name_file_line_and_field(tmp_path, capsys, text, where):
    f = write(tmp_path, "bad.yaml", text)
    code, out, err = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--moving", f)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and f"bad.yaml{where}" in err, err


def test_cli_options_that_do_not_apply(capsys):
    code, _, err = run(capsys, "-s", "2,2", "-g", "50,50", "--speed", "1")
    assert code == 2 and "--speed plans in time: it goes with -a sipp" in err
    code, _, err = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--weight", "2")
    assert code == 2 and "--weight does not apply to -a sipp" in err
    code, _, err = run(capsys, "-s", "2,2", "-g", "50,50", "-a", "sipp", "--smooth")
    assert code == 2 and "--smooth does not apply to -a sipp" in err


# ------------------------------------------------------------------ the navigator
def sipp_scenario(extra=""):
    from navlab.sim.scenario import builtin_path, parse_scenario

    p = builtin_path("crossing-timed")
    text = p.read_text().replace("planner: {name: astar, margin: 0.1}",
                                 "planner: {name: sipp, margin: 0.1" + extra + "}")
    assert "name: sipp" in text
    return parse_scenario(text, "crossing-sipp.yaml", base=p.parent)


def test_the_navigator_plans_with_sipp_among_the_known_discs():
    from navlab.sim.navigator import simulate

    scen = sipp_scenario()
    assert scen.planner.name == "sipp"
    run_ = simulate(scen.with_overrides(controller="pure-pursuit"), seed=0)
    assert run_.reason == "goal reached" and run_.collisions == 0
    assert run_.plans[0].found and run_.plans[0].reason == "initial"
    # the first plan is SIPP's among the scenario's disc: the same as planning it here
    from navlab.cspace import CSpace

    space = CSpace(scen.known, scen.robot.radius + scen.planner.margin, edge_is_wall=True)
    f = scen.known
    s = tuple(int(v) for v in f.world_to_cell(scen.start))
    g = tuple(int(v) for v in f.world_to_cell(scen.goal))
    r = sipp(space.inflated, s, g, scen.moving, robot_radius=scen.robot.radius + 0.1,
             speed=scen.robot.max_speed)
    assert np.allclose(run_.plans[0].path_xy, r.path_xy)


def test_the_navigator_leaves_discs_that_react_to_the_controller():
    from navlab.sim.navigator import Navigation
    from navlab.sim.scenario import builtin_path, parse_scenario

    p = builtin_path("crossing-timed")
    text = p.read_text().replace("planner: {name: astar, margin: 0.1}",
                                 "planner: {name: sipp, margin: 0.1}")
    text = text.replace("mode: stop,", "mode: stop, behaviour: social-force,")
    scen = parse_scenario(text, "crossing-reacting.yaml", base=p.parent)
    nav = Navigation(scen)
    assert nav.world.moving and nav.gp.moving == ()


def test_scenarios_check_sipp_options():
    from navlab.core.errors import MapFormatError

    with pytest.raises(MapFormatError, match=r"planner.replanner: sipp plans the earliest"):
        sipp_scenario(", replanner: dstar-lite")
    with pytest.raises(MapFormatError, match=r"planner.objective: sipp plans"):
        sipp_scenario(", objective: safest")
