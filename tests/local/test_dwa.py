"""The Dynamic Window Approach: admissible velocities checked independently, the curves
against dense sampling, the window's limits, and each critic alone."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.core.grid import GridMap
from navlab.local import make
from navlab.local.base import Observation, PathCursor, check_params
from navlab.local.dwa import critics
from navlab.local.dwa._kernels import evaluate
from navlab.local.dwa.window import candidates, dynamic_window
from navlab.perception.known_map import KnownMap
from navlab.robot.model import RobotSpec, State
from navlab.sim.sensor import RangeScanner
from navlab.sim.world import Shape, World


def braking_path(robot: RobotSpec, state: State, v: float, w: float, dt: float,
                 h: float = 1e-3) -> np.ndarray:
    """Hold (v, w) for dt, then brake at the limits, both falling to 0 together: Euler steps."""
    x, y, th = state.x, state.y, state.theta
    pts = [(x, y)]
    for _ in range(round(dt / h)):
        x += v * math.cos(th) * h
        y += v * math.sin(th) * h
        th += w * h
        pts.append((x, y))
    # proportional braking, at the slower of the two limits' paces
    ts = max(abs(v) / robot.max_accel, abs(w) / robot.max_alpha)
    n = math.ceil(ts / h)
    for k in range(n):
        f = 1.0 - (k + 0.5) / n
        x += v * f * math.cos(th) * h
        y += v * f * math.sin(th) * h
        th += w * f * h
        pts.append((x, y))
    return np.array(pts)


def random_world(rng, n_boxes=6):
    occ = np.zeros((40, 40), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    g = GridMap.from_occupancy(occ, resolution=0.1)
    boxes = []
    for _ in range(n_boxes):
        x, y = rng.uniform(0.3, 3.4, 2)
        boxes.append(Shape("box", (x, y, x + rng.uniform(0.1, 0.6), y + rng.uniform(0.1, 0.6))))
    return World(g, add=boxes)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31), use_map=st.booleans())
def test_dwa_never_commands_an_inadmissible_velocity(seed, use_map):
    rng = np.random.default_rng(seed)
    world = random_world(rng)
    robot = RobotSpec(radius=0.15, max_speed=0.6, max_accel=0.7, max_alpha=2.5, max_omega=1.5)
    dwa = make("dwa", robot, {"use_map": use_map, "v_samples": 8, "w_samples": 11})
    for _ in range(50):
        x, y = rng.uniform(0.3, 3.7, 2)
        if world.clearance(x, y, 0.0, 2.0) > robot.radius + 0.05:
            break
    else:
        return
    state = State(x, y, rng.uniform(-math.pi, math.pi), v=rng.uniform(0, 0.6),
                  omega=rng.uniform(-1.5, 1.5))
    goal = tuple(rng.uniform(0.3, 3.7, 2))
    dwa.reset(goal, state)
    known = KnownMap(world.true)   # the robot knows the truth here
    scan = RangeScanner(beams=360, max_range=4.0).scan(world, x, y, state.theta, 0.0, rng)
    obs = Observation(0.0, state, scan, False, known, goal, None, 0, 0.1)
    ev = dwa.evaluate(obs)
    cmd = dwa.step(obs)
    chosen = np.flatnonzero((ev["candidates"][:, 0] == cmd.v) & (ev["candidates"][:, 1] == cmd.omega))
    assert len(chosen)
    if not ev["admissible"].any():
        return  # nothing admissible: it brakes (the last candidate), checked elsewhere
    # independently: hold the command for one period and brake; the clearance disc
    # stays off every obstacle point the DWA was given
    pts_x, pts_y = dwa.obstacles(obs)
    path = braking_path(robot, state, cmd.v, cmd.omega, 0.1)
    d = np.min(np.hypot(path[:, None, 0] - pts_x[None, :], path[:, None, 1] - pts_y[None, :]),
               axis=1) if len(pts_x) else np.array([np.inf])
    start = float(d[0])
    assert np.all(d >= min(dwa.clearance_radius, start) - 2e-3), (cmd, d.min())


def brute_dist(x, y, th, v, w, px, py, re, cap):
    if v == 0:
        return math.inf
    t = np.linspace(0, cap / abs(v), 40001)
    if abs(w) < 1e-9:
        P = np.stack([x + v * t * math.cos(th), y + v * t * math.sin(th)], 1)
    else:
        r = v / w
        a = th + w * t
        P = np.stack([x + r * (np.sin(a) - math.sin(th)), y - r * (np.cos(a) - math.cos(th))], 1)
    d = np.min(np.hypot(P[:, None, 0] - px[None], P[:, None, 1] - py[None]), axis=1)
    k = np.flatnonzero(d < re)
    return abs(v) * t[k[0]] if len(k) else math.inf


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_curve_distances_against_dense_sampling(seed):
    rng = np.random.default_rng(seed)
    px, py = rng.uniform(-2, 2, (2, 40))
    keep = np.hypot(px, py) > 0.35
    px, py = np.ascontiguousarray(px[keep]), np.ascontiguousarray(py[keep])
    th = float(rng.uniform(-3, 3))
    cands = np.column_stack([rng.uniform(-0.6, 0.6, 25), rng.uniform(-2, 2, 25), np.zeros(25)])
    cands[:3, 1] = 0.0
    ev = evaluate(cands, False, 0.0, 0.0, th, 3.0, px, py, 0.25, 1.0, 5.0, 5.0)
    for i, (v, w, _) in enumerate(cands):
        cap = max(1.0, abs(v) * 3.0)
        want = brute_dist(0.0, 0.0, th, v, w, px, py, 0.25, cap)
        got = ev[i, 0]
        if math.isinf(want):
            assert math.isinf(got) or got > cap - 1e-3
        else:
            assert abs(got - want) < 1e-3 * max(1.0, cap), (v, w, got, want)


def mp_contact(v, w, th, px, py, re, cap):
    """The first contact along the curve, in 40-digit arithmetic (mpmath), or None
    when a point is inside the clearance disc at the start.

    The disc centre on the circle of radius rho about C is within re of P where
    cos(a - phi) >= (rho^2 + d^2 - re^2) / (2 rho d): entered at a = phi - acos(...).
    """
    import mpmath as mp

    with mp.workdps(40):
        v, w, re, th = mp.mpf(v), mp.mpf(w), mp.mpf(re), mp.mpf(th)
        c, s = mp.cos(th), mp.sin(th)
        best = mp.inf
        for x_, y_ in zip(px, py, strict=True):
            qx = c * mp.mpf(x_) + s * mp.mpf(y_)
            qy = -s * mp.mpf(x_) + c * mp.mpf(y_)
            if qx * qx + qy * qy < re * re:
                return None
            rho = abs(v / w)
            px_ = qx if v > 0 else -qx            # mirrored into a forward left turn
            py_ = qy if v * w > 0 else -qy
            vx, vy = px_, py_ - rho
            d = mp.sqrt(vx * vx + vy * vy)
            cg = (rho * rho + d * d - re * re) / (2 * rho * d)
            if cg >= 1:
                continue
            a = (mp.atan2(vx, -vy) - mp.acos(max(cg, -1))) % (2 * mp.pi)
            if rho * a <= cap:
                best = min(best, rho * a)
        return float(best) if best <= cap else math.inf


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_curve_contacts_to_the_last_digits_for_any_radius(seed):
    # radii from centimetres to 1e9 m (a turn rate of 1e-9 rad/s is still a curve):
    # nearly straight curves are where 1 - cos(gamma) cancels if taken naively
    rng = np.random.default_rng(seed)
    re = float(rng.uniform(0.05, 0.5))
    px, py = rng.uniform(-2, 2, (2, 30))
    keep = np.hypot(px, py) > 1.01 * re
    px, py = np.ascontiguousarray(px[keep]), np.ascontiguousarray(py[keep])
    th = float(rng.uniform(-3, 3))
    v = rng.uniform(0.05, 1.0, 12) * rng.choice([-1.0, 1.0], 12)
    w = rng.choice([-1.0, 1.0], 12) * 10.0 ** rng.uniform(-9, 0.5, 12)
    cands = np.column_stack([v, w, np.zeros(12)])
    cap = 1.5
    ev = evaluate(cands, False, 0.0, 0.0, th, 1.0, px, py, re, cap, 5.0, 5.0)
    for i in range(12):
        want = mp_contact(v[i], w[i], th, px, py, re, max(cap, abs(v[i])))
        got = ev[i, 0]
        if math.isinf(want):
            assert math.isinf(got), (v[i], w[i], got)
        else:
            assert abs(got - want) <= 1e-12 * max(1.0, want), (v[i], w[i], got, want)


def test_window_is_within_limits_and_reachable():
    robot = RobotSpec(max_speed=0.5, min_speed=-0.1, max_omega=1.0, max_accel=0.8, max_alpha=2.0)
    st_ = State(0, 0, 0, v=0.45, omega=-0.95)
    win = dynamic_window(robot, st_, 0.1)
    assert win == (0.37, 0.5, -1.0, -0.75)
    c = candidates(robot, st_, 0.1, 20, 40)
    assert c.shape == (20 * 40 + 1, 3)
    assert np.all((c[:, 0] >= win.v_lo - 1e-12) & (c[:, 0] <= win.v_hi + 1e-12))
    # the braking command keeps the curvature
    bv, bw = c[-1, :2]
    assert bw / bv == pytest.approx(st_.omega / st_.v)


def test_critics_alone():
    assert critics.heading(0.0, 0.0, 0.0, 0.0, 1.0) == pytest.approx(0.5)
    assert critics.heading(0.0, 0.0, 0.5 * math.pi, 0.0, 1.0) == pytest.approx(1.0)
    # near the goal the preferred speed is the one that can still stop there
    want = critics.preferred_speed(0.5, 0.01, 1.0)
    assert want == pytest.approx(math.sqrt(0.02))
    assert critics.velocity(want, 0.5, want) == 1.0 > critics.velocity(0.5, 0.5, want)
    assert [critics.clearance(d, 1.0) for d in (0.0, 0.5, 9.0)] == [0.0, 0.5, 1.0]
    assert critics.nf_progress(3.0, 2.5, 1.0) == 0.75


def test_score_window_matches_the_critics_one_by_one():
    robot = RobotSpec(radius=0.2, max_speed=0.6, max_accel=0.8, max_alpha=3.0)
    rng = np.random.default_rng(1)
    st_ = State(1.0, 1.0, 0.4, v=0.3, omega=0.2)
    cands = candidates(robot, st_, 0.1, 5, 7)
    px, py = np.ascontiguousarray(rng.uniform(0, 3, (2, 30)))
    ev = evaluate(cands, False, st_.x, st_.y, st_.theta, 3.0, px, py, 0.23, 1.5, 2.5, 2.0)
    from navlab.local.dwa._kernels import score_window

    w = np.array([1.0, 0.5, 0.3, 1.0])
    sc = score_window(cands, ev, False, st_.x, st_.y, st_.theta, 0.1, 0.6, 0.8, 3.0, 0,
                      2.5, 2.0, 0.6, 1.5, 0.1, w, np.zeros(0), np.zeros(0), 0.0, 1.8,
                      np.zeros(0), 0.0)
    for i, (v, om, _) in enumerate(cands):
        dist = ev[i, 0]
        stop = robot.stopping_distance(v, om)
        assert bool(sc[i, 0]) == (v == 0 or abs(v) * 0.1 + stop <= dist)
        # the heading is judged at the stopping point on the curve
        s = min(abs(v) * 0.1 + stop, dist)
        tau = s / abs(v) if v else 0.1
        from navlab.robot.model import Command, integrate

        end = integrate(robot, st_, Command(v=v, omega=om), tau)
        assert sc[i, 1] == pytest.approx(critics.heading(end.x, end.y, end.theta, 2.5, 2.0),
                                         abs=1e-9)
        half = math.pi * abs(v) / abs(om) if om and v else math.inf
        assert sc[i, 2] == pytest.approx(critics.clearance(min(dist, half), 1.5))
        total = w @ sc[i, 1:5]
        assert sc[i, 5] == (pytest.approx(total) if sc[i, 0] else -math.inf)


def test_params_are_checked_by_name():
    with pytest.raises(Exception, match=r"controller\.params\.v_samples must be an integer"):
        check_params("dwa", {"v_samples": 2.5}, {"v_samples": 20})
    with pytest.raises(Exception, match="objective must be one of classic, global"):
        make("dwa", RobotSpec(), {"objective": "fancy"})


def test_path_cursor_follows_in_order_and_targets_what_it_can_reach():
    path = np.array([[0.5, 0.5], [3.5, 0.5], [3.5, 3.5]])
    c = PathCursor(path)
    assert c.update((2.0, 0.7)) == pytest.approx(0.2)
    assert c.s == pytest.approx(1.5)
    c.update((0.5, 0.5))            # never goes back
    assert c.s == pytest.approx(1.5)
    occ = np.zeros((40, 40), bool)
    occ[10:40, 30] = True             # a wall at x = 3.0..3.1 from y = 0 up to y = 3.0
    known = KnownMap(GridMap.from_occupancy(occ, resolution=0.1))
    c2 = PathCursor(np.array([[0.5, 3.5], [3.5, 3.5], [3.5, 0.5]]))
    t = c2.visible_target((0.5, 3.5), 10.0, known, radius=0.2)
    # past the corner at (3.5, 3.5) the path runs behind the wall: not in view
    assert t[1] > 3.0 - 1e-9 or t[0] >= 3.5 - 1e-9
    assert np.hypot(*(t - [0.5, 3.5])) > 2.0


@pytest.mark.parametrize("use_map", [True, False])
def test_an_obstacle_seen_only_by_the_scan_is_never_hit(use_map):
    """A disc that no map shows, straight ahead: DWA alone goes round it, never into it."""
    from navlab.sim import parse_scenario, simulate

    scen = parse_scenario(f"""
map: {{room: [6.0, 3.0], resolution: 0.1}}
world:
  moving:
    - {{radius: 0.3, start: [3.0, 1.45], velocity: [0.0, 0.0]}}
robot: {{radius: 0.2, max_speed: 0.6, max_accel: 0.8}}
start: [1.0, 1.5]
goal: [5.0, 1.5]
planner: {{name: none}}
controller: {{name: dwa, params: {{use_map: {str(use_map).lower()}}}}}
sim: {{time_limit: 30}}
""")
    run = simulate(scen, seed=0)
    assert run.collisions == 0 and run.success, run.reason
    assert run.min_clearance_m >= 0.2


def _faces_brute(blocked: np.ndarray, ci: int, cj: int, half: int) -> set[tuple[float, float]]:
    """The corners of every face between a blocked cell (or a cell beyond the map edge)
    in the window and a free cell of the map."""
    h, w = blocked.shape

    def is_blocked(i: int, j: int) -> bool:
        return not (0 <= i < w and 0 <= j < h) or bool(blocked[j, i])

    pts = set()
    for j in range(cj - half, cj + half + 1):
        for i in range(ci - half, ci + half + 1):
            if not (-1 <= i <= w and -1 <= j <= h) or not is_blocked(i, j):
                continue
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                if is_blocked(i + di, j + dj):
                    continue
                fx, fy = i + 0.5 * di, j + 0.5 * dj
                tx, ty = 0.5 * abs(dj), 0.5 * abs(di)
                pts |= {(fx - tx, fy - ty), (fx + tx, fy + ty)}
    return pts


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_a_centre_kept_the_corner_radius_from_the_corners_keeps_the_radius_from_the_faces(seed):
    # independently: the exact distance from random centres to every blocked square
    from navlab.local.dwa._kernels import boundary_points, corner_radius

    rng = np.random.default_rng(seed)
    blocked = rng.random((10, 10)) < 0.15
    blocked[3:8, 3:8] = False   # open space round the centre, so some centres are kept
    res = float(rng.choice([0.05, 0.1, 0.25]))
    r = float(rng.uniform(0.2, 1.2)) * res
    corners = boundary_points(blocked, 5, 5, 20) * res      # cell units -> metres
    rows, cols = np.nonzero(blocked)
    centres = rng.uniform(-0.5 * res, 10.5 * res, (4000, 2))
    cx, cy = centres[:, 0:1], centres[:, 1:2]
    # square of cell (col, row) spans [col - 1/2, col + 1/2] x [row - 1/2, row + 1/2]
    dx = np.maximum(np.abs(cx - cols[None] * res) - 0.5 * res, 0.0)
    dy = np.maximum(np.abs(cy - rows[None] * res) - 0.5 * res, 0.0)
    to_squares = np.hypot(dx, dy).min(axis=1) if len(rows) else np.full(len(centres), np.inf)
    inside_map = ((centres >= -0.5 * res) & (centres <= 9.5 * res)).all(axis=1)
    to_corners = np.hypot(cx - corners[None, :, 0], cy - corners[None, :, 1]).min(axis=1)
    # a centre in free space (off every square and inside the map) that keeps the
    # corner radius from the corners keeps r from every square
    free = inside_map & (to_squares > 0)
    kept = free & (to_corners >= corner_radius(r, res))
    assert kept.any()
    assert np.all(to_squares[kept] >= r - 1e-12), (r, res, to_squares[kept].min())


@pytest.mark.parametrize("seed", range(6))
def test_boundary_points_are_every_open_face_including_the_map_edge(seed):
    from navlab.local.dwa._kernels import boundary_points

    rng = np.random.default_rng(seed)
    blocked = rng.random((9, 12)) < 0.3
    ci, cj = int(rng.integers(0, 12)), int(rng.integers(0, 9))
    half = int(rng.integers(1, 8))
    got = boundary_points(blocked, ci, cj, half)
    assert {(float(x), float(y)) for x, y in got} == _faces_brute(blocked, ci, cj, half)
    # an empty map: only its edge, as far as the window reaches
    edge = boundary_points(np.zeros((5, 5), bool), 0, 0, 10)
    assert {(float(x), float(y)) for x, y in edge} == _faces_brute(np.zeros((5, 5), bool),
                                                                    0, 0, 10)
    assert len(edge) > 0
