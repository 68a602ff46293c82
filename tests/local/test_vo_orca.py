"""Velocity obstacles and ORCA: the geometry against sampled references, ORCA's
half-plane against hand-computed ones, the linear program against brute force, the
controllers' choices against an independent collision test, and closed loops (the
navigator on `crossing` and `corridor-box`; two reciprocal robots in a loop of our own).

Every reference here is computed from the definitions (sampled times, sampled discs,
dense grids of velocities), never from the code under test."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption
from navlab.local import registry
from navlab.local.velocity.common import map_points
from navlab.local.velocity.geometry import orca_line, time_to_collision
from navlab.local.velocity.lp import solve
from navlab.local.velocity.orca import ORCA
from navlab.local.velocity.vo import VelocityObstacles
from navlab.perception.known_map import KnownMap
from navlab.perception.prediction import Moving, OraclePredictor
from navlab.robot.model import Command, RobotSpec, State, apply_limits, integrate

from ._scans import observation

#: a robot that can reach any velocity within one period (so that a choice is free)
AGILE = RobotSpec(kind="holonomic", radius=0.2, max_speed=0.6, max_accel=20.0,
                  max_omega=3.0, max_alpha=50.0)
DD = RobotSpec(radius=0.2, max_speed=0.6, max_omega=1.5, max_accel=0.8, max_alpha=3.0)
CONTROLLERS = [VelocityObstacles, ORCA]


def moving(xy, v, radius, growth=0.0, t=0.0) -> Moving:
    xy = np.asarray(xy, float).reshape(-1, 2)
    k = len(xy)
    return Moving(t, np.arange(1, k + 1), xy, np.asarray(v, float).reshape(k, 2),
                  np.full(k, float(radius)), np.full(k, float(growth)))


# ------------------------------------------------------------ independent references
def sampled_first_contact(p, u, R, g, T, n=20001):
    """The first sampled time in [0, T] at which |p - u t| <= R + g t, or inf."""
    t = np.linspace(0.0, T, n)
    gap = np.hypot(p[0] - u[0] * t, p[1] - u[1] * t) - (R + g * t)
    hit = np.flatnonzero(gap <= 0.0)
    return t[hit[0]] if len(hit) else math.inf


def ray_hits_minkowski_disc(p, u, R, tau) -> bool:
    """Does the relative motion u t, t in [0, tau], come within R of p? (segment-point)"""
    p, u = np.asarray(p, float), np.asarray(u, float)
    seg = u * tau
    L2 = float(seg @ seg)
    s = 0.0 if L2 == 0 else min(max(float(p @ seg) / L2, 0.0), 1.0)
    return float(np.hypot(*(p - s * seg))) < R


def meets_growing_disc(p, u, R, g, tau, n=4001) -> bool:
    """Sampled: |p - u t| < R + g t for some t in [0, tau]."""
    t = np.linspace(0.0, tau, n)
    return bool(np.any(np.hypot(p[0] - u[0] * t, p[1] - u[1] * t) < R + g * t - 1e-9))


def vo_samples(p, R, g, tau, n=20000, seed=0):
    """Points of the truncated velocity obstacle (relative velocities), by construction."""
    rng = np.random.default_rng(seed)
    t = tau * rng.uniform(1e-3, 1.0, n) ** 0.5
    ang = rng.uniform(0, 2 * np.pi, n)
    rad = (R / t + g) * np.sqrt(rng.uniform(0, 1, n))
    return np.column_stack([p[0] / t + rad * np.cos(ang), p[1] / t + rad * np.sin(ang)])


_TS = np.linspace(1e-4, 1.0, 4000)


def in_vo(x, p, R, g, tau, ts=_TS):
    """Membership of relative velocities x (k, 2) by sampled times (t = tau * ts)."""
    t = tau * ts
    x = np.atleast_2d(x)
    gap = np.hypot(p[0] - x[:, None, 0] * t, p[1] - x[:, None, 1] * t) - (R + g * t)
    return np.any(gap <= 0.0, axis=1)


def distance_to_vo_edge(v, p, R, g, tau):
    """From a relative velocity to the edge of the VO: by sampling the discs (outside)
    or by bisection along 360 directions at once (inside)."""
    ts = np.linspace(1e-4, 1.0, 20000) * tau
    gap = np.hypot(v[0] - p[0] / ts, v[1] - p[1] / ts) - (R / ts + g)
    if gap.min() > 0:
        return float(gap.min())
    a = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    e = np.column_stack([np.cos(a), np.sin(a)])
    lo, hi = np.zeros(len(a)), np.full(len(a), 20.0)
    ts = np.linspace(1e-4, 1.0, 2000)
    for _ in range(32):
        mid = 0.5 * (lo + hi)
        inside = in_vo(v + mid[:, None] * e, p, R, g, tau, ts)
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    return float(hi.min())


# ------------------------------------------------------------------- the geometry
@settings(max_examples=200, deadline=None)
@given(st.floats(-4, 4), st.floats(-4, 4), st.floats(-2, 2), st.floats(-2, 2),
       st.floats(0.1, 1.0), st.floats(0.0, 0.5))
def test_time_to_collision_is_the_first_sampled_contact(px, py, ux, uy, R, g):
    T = 8.0
    t = time_to_collision(px, py, ux, uy, R, g)
    if px * px + py * py <= R * R:
        return            # overlapping now: the rule for that is checked below
    ref = sampled_first_contact((px, py), (ux, uy), R, g, T)
    if math.isfinite(ref):
        # the sampled contact is at most one sample late (a graze may be missed)
        assert t <= ref + 1e-9
        assert abs(math.hypot(px - ux * t, py - uy * t) - (R + g * t)) < 1e-6
    if t < T:
        # and no earlier sample is in contact
        ts = np.linspace(0.0, t, 200)[:-1]
        assert np.all(np.hypot(px - ux * ts, py - uy * ts) > R + g * ts - 1e-9)


def test_time_to_collision_when_overlapping_already():
    # closing in (or a growing disc standing still): 0; moving away faster than it grows: inf
    assert time_to_collision(0.5, 0.0, 1.0, 0.0, 1.0, 0.0) == 0.0
    assert time_to_collision(0.5, 0.0, 0.0, 0.0, 1.0, 0.1) == 0.0
    assert time_to_collision(0.5, 0.0, -1.0, 0.0, 1.0, 0.0) == math.inf
    # leaving at 0.5 m/s a disc that grows at 1 m/s: caught again where
    # 0.5 + 0.5 t = 1 + t ... never (it is never let go): 0
    assert time_to_collision(0.5, 0.0, -0.5, 0.0, 1.0, 1.0) == 0.0


def test_orca_half_plane_hand_computed_on_the_cut_off_circle():
    # robot at the origin (radius 0.5), a disc at (2, 0) (radius 0.5): R = 1, tau = 2.
    # The cut-off circle: centre p / tau = (1, 0), radius R / tau = 0.5. A relative
    # velocity (0.8, 0) is inside it, 0.3 from its front point (0.5, 0): u = (-0.3, 0);
    # the half-plane x <= v_x - 0.3 (boundary direction +y, the allowed side -x).
    ux, uy, dx, dy = orca_line(2.0, 0.0, 0.8, 0.0, 1.0, 0.0, 2.0, 0.1)
    assert (ux, uy) == pytest.approx((-0.3, 0.0), abs=1e-12)
    assert (dx, dy) == pytest.approx((0.0, 1.0), abs=1e-12)


def test_orca_half_plane_hand_computed_on_a_leg():
    # the same disc; the legs are the lines through 0 at +-30 degrees (sin a = R/|p| = 1/2).
    # (1.5, 0.6) is in the cone, past the cut-off, nearest the left leg: its foot on the
    # line y = x tan 30 is ((1.5 cos30 + 0.6 sin30) (cos30, sin30)).
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    v = np.array([1.5, 0.6])
    foot = (v[0] * c + v[1] * s) * np.array([c, s])
    ux, uy, dx, dy = orca_line(2.0, 0.0, v[0], v[1], 1.0, 0.0, 2.0, 0.1)
    assert (ux, uy) == pytest.approx(tuple(foot - v), abs=1e-12)
    assert (dx, dy) == pytest.approx((c, s), abs=1e-12)
    assert math.hypot(ux, uy) == pytest.approx(abs(c * 0.6 - s * 1.5), abs=1e-12)


def test_orca_half_plane_the_issues_configuration():
    # robot at the origin, disc at (2, 0), relative velocity (1, 0), tau = 2, R = 1:
    # (1, 0) is the cut-off circle's centre, 0.5 from the circle and from both legs
    # (every point of the circle's front arc is nearest): |u| = 0.5 and v + u lies on
    # that arc (|v + u - (1, 0)| = 0.5, x <= 1) with u pointing out of the VO.
    ux, uy, dx, dy = orca_line(2.0, 0.0, 1.0, 0.0, 1.0, 0.0, 2.0, 0.1)
    q = np.array([1.0 + ux, uy])
    assert math.hypot(ux, uy) == pytest.approx(0.5, abs=1e-12)
    assert math.hypot(q[0] - 1.0, q[1]) == pytest.approx(0.5, abs=1e-12)
    assert q[0] <= 1.0 - 0.25 + 1e-12           # within the front arc (tangent points x = 0.75)
    # the boundary is at right angles to u, the allowed side the one u points to
    assert ux * dx + uy * dy == pytest.approx(0.0, abs=1e-12)
    assert dx * uy - dy * ux > 0
    # and supports the VO: no point of it is strictly allowed
    pts = vo_samples((2.0, 0.0), 1.0, 0.0, 2.0)
    assert np.all(dx * (pts[:, 1] - q[1]) - dy * (pts[:, 0] - q[0]) <= 1e-9)


@settings(max_examples=30, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5),
       st.floats(0.3, 0.8), st.floats(0.0, 0.3), st.floats(0.5, 4.0))
def test_orca_half_plane_is_the_nearest_supporting_line(px, py, wx, wy, R, g, tau):
    if math.hypot(px, py) <= R + 0.05:
        return
    p = np.array([px, py])
    ux, uy, dx, dy = orca_line(px, py, wx, wy, R, g, tau, 0.1)
    q = np.array([wx + ux, wy + uy])
    # |u| is the distance from the relative velocity to the VO's edge (sampled)
    assert math.hypot(ux, uy) == pytest.approx(distance_to_vo_edge(np.array([wx, wy]), p, R, g,
                                                                   tau), abs=3e-3)
    # the line through v + u supports the VO (every VO point on the forbidden side)
    pts = vo_samples(p, R, g, tau, n=5000)
    assert np.all(dx * (pts[:, 1] - q[1]) - dy * (pts[:, 0] - q[0]) <= 1e-7)
    assert math.hypot(dx, dy) == pytest.approx(1.0)


# --------------------------------------------------------------- the linear program
def _violations(lines, pts):
    q, d = lines[:, :2], lines[:, 2:]
    return (d[None, :, 0] * (q[None, :, 1] - pts[:, None, 1])
            - d[None, :, 1] * (q[None, :, 0] - pts[:, None, 0]))


def _disc_grid(radius, nr=500, na=1440):
    r = radius * np.sqrt((np.arange(nr) + 0.5) / nr)
    r = np.concatenate([[0.0], r, [radius]])
    a = np.linspace(0, 2 * np.pi, na, endpoint=False)
    return np.column_stack([np.outer(r, np.cos(a)).ravel(), np.outer(r, np.sin(a)).ravel()])


GRID = _disc_grid(1.0)


@pytest.mark.parametrize("seed", range(40))
def test_the_lp_against_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 9))
    ang = rng.uniform(0, 2 * np.pi, n)
    lines = np.column_stack([rng.uniform(-0.9, 0.9, (n, 2)), np.cos(ang), np.sin(ang)])
    pref = tuple(rng.uniform(-1.5, 1.5, 2))
    n_hard = int(rng.integers(0, min(n, 3) + 1)) if seed % 2 else 0
    res = solve(lines, 1.0, pref, n_hard)
    v = np.array(res.v)
    assert math.hypot(*v) <= 1.0 + 1e-9
    viol = _violations(lines, GRID)              # (grid, n): > 0 is a violation
    feasible = np.all(viol <= 0.0, axis=1)
    mine = _violations(lines, v[None])[0]
    if feasible.any():
        assert res.feasible
        assert np.all(mine <= 1e-9)
        best = np.hypot(*(GRID[feasible] - pref).T).min()
        got = math.hypot(v[0] - pref[0], v[1] - pref[1])
        assert got <= best + 1e-9                 # the exact optimum beats every sample
        assert got >= best - 0.01                 # ... by at most the grid's spacing
    else:
        assert not res.feasible
        hard_ok = np.all(viol[:, :n_hard] <= 0.0, axis=1)
        if n_hard and hard_ok.any():
            # hard lines kept, the largest violation of the others least
            assert res.hard_feasible and np.all(mine[:n_hard] <= 1e-9)
            worst = viol[hard_ok][:, n_hard:].max(axis=1).min()
            assert mine[n_hard:].max() <= worst + 1e-9
            assert mine[n_hard:].max() >= worst - 0.01
            assert res.violation == pytest.approx(mine[n_hard:].max(), abs=1e-9)
        elif not n_hard or not hard_ok.any():
            worst = viol.max(axis=1).min()
            assert mine.max() <= worst + 1e-9
            assert mine.max() >= worst - 0.01


def test_the_lp_with_nothing_in_the_way_is_the_preferred_velocity_or_its_cap():
    assert solve(np.zeros((0, 4)), 1.0, (0.3, 0.4)).v == (0.3, 0.4)
    v = solve(np.zeros((0, 4)), 1.0, (3.0, 4.0)).v
    assert v == pytest.approx((0.6, 0.8))


# -------------------------------------------------------------- the controllers' choices
def _choice(cls, robot, state, mv, goal=(9.0, 5.0), **params):
    c = cls(robot, params or None)
    c.reset(goal, state)
    obs = observation([], state, goal=goal)._replace(moving=mv)
    from navlab.local.velocity.common import neighbours, preferred_velocity

    target = goal
    pref = preferred_velocity(state, target, goal, c.cruise, robot.max_accel)
    nb = neighbours(obs, robot, c.params)
    v, info = c.choose(obs, pref, nb)
    return c, obs, np.array(v), pref, info


@pytest.mark.parametrize("cls", CONTROLLERS)
def test_a_head_on_disc_the_chosen_velocity_is_outside_its_velocity_obstacle(cls):
    state = State(5.0, 5.0, 0.0, v=0.5, vx=0.5, vy=0.0)
    mv = moving([(7.0, 5.0)], [(-0.5, 0.0)], 0.3)
    c, _obs, v, pref, info = _choice(cls, AGILE, state, mv)
    R = 0.3 + AGILE.radius + c.params["safety_margin"]
    tau = c.params["time_horizon"]
    p = mv.xy[0] - (state.x, state.y)
    # going straight on would hit it (the reference's own sanity)
    assert ray_hits_minkowski_disc(p, np.array(pref) - mv.v[0], R, tau)
    assert info["avoiding"]
    # the chosen one misses the Minkowski disc within the horizon
    assert not ray_hits_minkowski_disc(p, v - mv.v[0], R, tau)
    # and keeps going the goal's way
    assert v[0] > 0 and math.hypot(*v) <= AGILE.max_speed + 1e-9


@pytest.mark.parametrize("cls", CONTROLLERS)
@pytest.mark.parametrize("growth", [0.0, 0.1])
def test_a_crossing_disc_the_chosen_velocity_is_outside_its_velocity_obstacle(cls, growth):
    # the robot at 0.5 m/s towards +x and a disc at 0.5 m/s towards +y meet at (6, 5) in 2 s
    state = State(5.0, 5.0, 0.0, v=0.5, vx=0.5, vy=0.0)
    mv = moving([(6.0, 4.0)], [(0.0, 0.5)], 0.3, growth)
    for growth_time, g in ((3.0, growth), (1.0, growth / 3.0)):
        # growth_time = the horizon: the prediction's growth as it is; the default 1 s:
        # a third of it, spread over the 3 s horizon
        c, _obs, v, pref, _info = _choice(cls, AGILE, state, mv, growth_time=growth_time)
        R = 0.3 + AGILE.radius + c.params["safety_margin"]
        tau = c.params["time_horizon"]
        assert tau == 3.0
        p = mv.xy[0] - (state.x, state.y)
        assert meets_growing_disc(p, np.array(pref) - mv.v[0], R, g, tau)
        assert not meets_growing_disc(p, v - mv.v[0], R, g, tau)


def test_vo_picks_the_free_reachable_velocity_nearest_the_preferred_one():
    # against a dense grid of the reachable velocities (|v - v_now| <= a dt, |v| <= vmax)
    robot = replace(AGILE, max_accel=3.0)
    state = State(5.0, 5.0, 0.0, v=0.4, vx=0.4, vy=0.0)
    mv = moving([(6.5, 5.2)], [(-0.3, 0.0)], 0.3)
    c, obs, v, pref, _ = _choice(VelocityObstacles, robot, state, mv)
    R = 0.3 + robot.radius + c.params["safety_margin"]
    tau = c.params["time_horizon"]
    p = mv.xy[0] - (state.x, state.y)
    a_dt = robot.max_accel * obs.dt
    g = np.linspace(-a_dt, a_dt, 81)
    cand = np.array([(state.vx + x, state.vy + y) for x in g for y in g
                     if x * x + y * y <= a_dt ** 2 and (state.vx + x) ** 2 + (state.vy + y) ** 2
                     <= robot.max_speed ** 2])
    free = np.array([not ray_hits_minkowski_disc(p, u - mv.v[0], R, tau) for u in cand])
    assert free.any() and not ray_hits_minkowski_disc(p, v - mv.v[0], R, tau)
    best = np.hypot(*(cand[free] - pref).T).min()
    # the controller samples 5 rings of 32 directions: within a spacing of the best
    assert math.hypot(*(v - pref)) <= best + 0.25 * a_dt


def test_vo_without_a_free_velocity_takes_the_latest_collision():
    # a slow robot (no escape within one period) and a disc coming straight at it:
    # every reachable velocity collides, and the one chosen collides no sooner than
    # going on (the preferred velocity within reach)
    robot = replace(AGILE, max_accel=0.5)
    state = State(5.0, 5.0, 0.0, v=0.5, vx=0.5, vy=0.0)
    mv = moving([(6.5, 5.0)], [(-0.5, 0.0)], 0.3)
    c, _obs, v, _pref, info = _choice(VelocityObstacles, robot, state, mv)
    assert not info["free"] and c.steps_all_blocked == 1
    R = 0.3 + robot.radius + c.params["safety_margin"]
    p = mv.xy[0] - (state.x, state.y)
    go_on = sampled_first_contact(p, np.array([0.55, 0.0]) - mv.v[0], R, 0.0, 10.0)
    chosen = sampled_first_contact(p, v - mv.v[0], R, 0.0, 10.0)
    assert chosen >= go_on


@pytest.mark.parametrize("name", ["vo", "orca"])
def test_a_differential_drive_slows_until_its_own_motion_is_free(name):
    # heading straight at a disc 1 m ahead; it turns away, but until it has turned it
    # drives along its heading: that motion must miss the disc within the horizon
    robot = replace(DD, max_accel=5.0)
    state = State(5.0, 5.0, 0.0, v=0.5, vx=0.5)
    mv = moving([(6.0, 5.0)], [(0.0, 0.0)], 0.3)
    c = registry.make(name, robot)
    c.reset((9.0, 5.0), state)
    cmd = c.step(observation([], state)._replace(moving=mv))
    R = 0.3 + robot.radius + c.params["safety_margin"]
    ang = state.theta + 0.5 * cmd.omega * 0.1
    u = cmd.v * np.array([math.cos(ang), math.sin(ang)])
    assert ray_hits_minkowski_disc((1.0, 0.0), (0.5, 0.0), R, c.params["time_horizon"])
    assert not ray_hits_minkowski_disc((1.0, 0.0), u, R, c.params["time_horizon"])
    assert cmd.omega != 0.0


def test_orca_reciprocal_takes_half_the_change():
    state = State(5.0, 5.0, 0.0, v=0.5, vx=0.5, vy=0.0)
    mv = moving([(7.0, 5.1)], [(-0.5, 0.0)], 0.2)
    obs = observation([], state)._replace(moving=mv)
    from navlab.local.velocity.common import neighbours

    full, half = ORCA(AGILE), ORCA(AGILE, {"reciprocal": True})
    for c in (full, half):
        c.reset((9.0, 5.0), state)
    L1 = full.lines(obs, neighbours(obs, AGILE, full.params))
    L2 = half.lines(obs, neighbours(obs, AGILE, half.params))
    v = np.array([state.vx, state.vy])
    np.testing.assert_allclose(L2[-1, :2] - v, 0.5 * (L1[-1, :2] - v), atol=1e-12)
    np.testing.assert_allclose(L2[-1, 2:], L1[-1, 2:], atol=1e-12)


@pytest.mark.parametrize("name", ["vo", "orca"])
def test_with_nothing_in_the_way_it_drives_at_the_goal_at_full_speed(name):
    goal = (9.0, 5.0)
    # a differential drive already at full speed towards the goal keeps it
    st = State(2.0, 5.0, 0.0, v=DD.max_speed, vx=DD.max_speed)
    c = registry.make(name, DD)
    c.reset(goal, st)
    cmd = c.step(observation([], st, goal=goal))
    assert cmd.v == pytest.approx(DD.max_speed) and cmd.omega == pytest.approx(0.0, abs=1e-9)
    # a holonomic robot at rest, facing away: straight at the goal, as fast as one
    # period's acceleration allows
    hol = replace(DD, kind="holonomic")
    st = State(2.0, 3.0, 2.0)
    c = registry.make(name, hol)
    c.reset(goal, st)
    cmd = c.step(observation([], st, goal=goal))
    d = np.array(goal) - (st.x, st.y)
    assert math.hypot(cmd.vx, cmd.vy) == pytest.approx(hol.max_accel * 0.1)
    assert d[0] * cmd.vy - d[1] * cmd.vx == pytest.approx(0.0, abs=1e-9)
    assert np.dot(d, (cmd.vx, cmd.vy)) > 0
    # and at full speed it stays at full speed
    u = d / np.hypot(*d) * hol.max_speed
    st = State(2.0, 3.0, 0.0, v=hol.max_speed, vx=u[0], vy=u[1])
    c.reset(goal, st)
    cmd = c.step(observation([], st, goal=goal))
    assert (cmd.vx, cmd.vy) == pytest.approx(tuple(u))
    # a differential drive at rest facing away turns towards the goal on the spot
    st = State(2.0, 5.0, math.pi / 2)
    c = registry.make(name, DD)
    c.reset(goal, st)
    cmd = c.step(observation([], st, goal=goal))
    assert cmd.v == 0.0 and cmd.omega < 0


def test_map_points_are_the_nearest_points_of_the_boundary_cells():
    from navlab.core.grid import GridMap

    occ = np.zeros((20, 20), bool)
    occ[5:9, 10:14] = True           # a 4 x 4 block: rows 5-8 (y 1.1-1.5), columns 10-13
    km = KnownMap(GridMap.from_occupancy(occ, resolution=0.1))
    x, y = 0.8, 1.3
    pts = map_points(km, x, y, 0.6)     # the map's edges are farther than that
    # brute force: every blocked cell with a free 4-neighbour, its nearest point
    want = []
    for j in range(20):
        for i in range(20):
            if not occ[j, i]:
                continue
            nb = [occ[jj, ii] if 0 <= jj < 20 and 0 <= ii < 20 else True
                  for jj, ii in ((j - 1, i), (j + 1, i), (j, i - 1), (j, i + 1))]
            if all(nb):
                continue
            x0, y0 = i * 0.1, (19 - j) * 0.1
            q = (min(max(x, x0), x0 + 0.1), min(max(y, y0), y0 + 0.1))
            if math.hypot(q[0] - x, q[1] - y) <= 0.6:
                want.append(q)
    assert len(want) > 5
    assert sorted(map(tuple, pts.round(9).tolist())) == sorted(
        (round(a, 9), round(b, 9)) for a, b in want)
    # the map's edge is a wall: off-map cells near it are points too
    edge = map_points(km, 0.15, 1.0, 0.3)
    assert len(edge) and np.all(edge[:, 0] <= 0.0 + 1e-12)


# --------------------------------------------------------------------- registration
def test_registered_after_the_others_with_reports():
    names = registry.names()
    assert names[-2:] == ["vo", "orca"]
    for name in ("vo", "orca"):
        c = registry.make(name, DD)
        c.reset((1.0, 1.0), State(0, 0, 0))
        rep = c.report()
        assert {"steps_near_moving", "steps_avoiding", "steps_guarded"} <= set(rep)
    assert "steps_all_blocked" in registry.make("vo", DD).report()
    assert "infeasible_lps" in registry.make("orca", DD).report()


def test_parameters_are_checked():
    with pytest.raises(InvalidOption, match="time_horizon"):
        registry.make("orca", DD, {"time_horizon": 0})
    with pytest.raises(InvalidOption, match="did you mean"):
        registry.make("vo", DD, {"time_horizn": 2.0})
    with pytest.raises(InvalidOption, match="static"):
        registry.make("vo", DD, {"static": "lidar"})


# --------------------------------------------------------------------- closed loops
def _navigate(scenario, controller, oracle, kind=None, seed=0):
    from navlab.sim import load_scenario
    from navlab.sim.navigator import Navigation

    scen = load_scenario(scenario).with_overrides(controller=controller)
    if kind is not None:
        scen = replace(scen, robot=replace(scen.robot, kind=kind))
    nav = Navigation(scen, seed=seed)
    if oracle:    # the truth as the prediction, whatever the navigator predicts
        pred = OraclePredictor(nav.world)
        step = nav.ctrl.step
        nav.ctrl.step = lambda obs: step(obs._replace(moving=pred.predict(obs.t)))
    while not nav.step():
        pass
    return nav.result()


@pytest.mark.parametrize("controller", ["vo", "orca"])
@pytest.mark.parametrize("scenario", ["crossing", "corridor-box"])
@pytest.mark.parametrize("kind", [None, "holonomic"])
def test_the_navigator_arrives_without_a_collision(scenario, controller, kind):
    run = _navigate(scenario, controller, oracle=True, kind=kind)
    assert run.collisions == 0 and run.success, (run.reason, run.events[-3:])
    assert run.min_clearance_m >= run.radius
    if scenario == "crossing":
        assert run.controller_report["steps_near_moving"] > 0


def test_two_reciprocal_orca_robots_swap_places_head_on():
    """Our own loop: two holonomic robots, each the other's moving obstacle, swap ends."""
    robot = replace(DD, kind="holonomic", max_accel=2.0)
    goals = [(8.0, 5.0), (2.0, 5.0)]
    states = [State(2.0, 5.0, 0.0), State(8.0, 5.02, math.pi)]
    ctrls = [ORCA(robot, {"reciprocal": True}) for _ in range(2)]
    for c, g, s in zip(ctrls, goals, states, strict=True):
        c.reset(g, s)
    dt, gap = 0.1, math.inf
    for _ in range(250):
        cmds = []
        for k in range(2):
            o = states[1 - k]
            mv = moving([(o.x, o.y)], [(o.vx, o.vy)], robot.radius)
            obs = observation([], states[k], goal=goals[k])._replace(moving=mv)
            cmds.append(apply_limits(robot, states[k], ctrls[k].step(obs), dt))
        # the least distance between the centres over the period (both move straight)
        p = np.array([states[1].x - states[0].x, states[1].y - states[0].y])
        w = np.array([cmds[1].vx - cmds[0].vx, cmds[1].vy - cmds[0].vy])
        s = 0.0 if not w @ w else min(max(-(p @ w) / (w @ w), 0.0), dt)
        gap = min(gap, float(np.hypot(*(p + s * w))))
        states = [integrate(robot, states[k], cmds[k], dt) for k in range(2)]
    assert gap >= 2 * robot.radius
    for s, g in zip(states, goals, strict=True):
        assert math.hypot(s.x - g[0], s.y - g[1]) < 0.2


def test_a_person_walking_head_on_is_avoided_in_our_own_loop():
    """A disc walks straight at a differential drive in an open room; the robot gets by."""
    from navlab.core.grid import GridMap

    grid = GridMap.from_occupancy(np.zeros((100, 100), bool), resolution=0.1)
    for name in ("vo", "orca"):
        c = registry.make(name, DD)
        s = State(2.0, 5.0, 0.0)
        goal = (8.0, 5.0)
        c.reset(goal, s)
        known = KnownMap(grid)
        gap = math.inf
        for k in range(300):
            t = 0.1 * k
            pxy = np.array([9.5 - 0.4 * t, 5.0])           # the person, radius 0.3
            mv = moving([pxy], [(-0.4, 0.0)], 0.3, t=t)
            obs = observation([], s, goal=goal)._replace(moving=mv, known=known, t=t)
            cmd = apply_limits(DD, s, c.step(obs), 0.1)
            # the least distance over the period, sampled finely (an arc against a line)
            for f in np.linspace(0.01, 1.0, 10):
                q = integrate(DD, s, cmd, 0.1 * f)
                gap = min(gap, math.hypot(q.x - (pxy[0] - 0.04 * f), q.y - pxy[1]) - 0.3)
            s = integrate(DD, s, cmd, 0.1)
            if math.hypot(s.x - goal[0], s.y - goal[1]) < 0.15:
                break
        assert gap > DD.radius, name
        assert math.hypot(s.x - goal[0], s.y - goal[1]) < 0.15, name


def test_commands_respect_the_acceleration_limits():
    # whatever it chooses, the command is within one period's reach of the present velocity
    rng = np.random.default_rng(3)
    for name in ("vo", "orca"):
        for robot in (DD, replace(DD, kind="holonomic")):
            c = registry.make(name, robot)
            for _ in range(30):
                th = rng.uniform(-math.pi, math.pi)
                v = rng.uniform(0, robot.max_speed)
                s = State(5.0, 5.0, th, v=v, omega=rng.uniform(-1, 1), vx=v * math.cos(th),
                          vy=v * math.sin(th))
                c.reset((9.0, 5.0), s)
                mv = moving(rng.uniform(3, 7, (3, 2)), rng.uniform(-0.5, 0.5, (3, 2)), 0.3)
                cmd = c.step(observation([], s)._replace(moving=mv))
                assert cmd == apply_limits(robot, s, cmd, 0.1) or _close(
                    cmd, apply_limits(robot, s, cmd, 0.1))


def _close(a: Command, b: Command) -> bool:
    return all(abs(x - y) < 1e-9 for x, y in zip(a[:4], b[:4], strict=True))
