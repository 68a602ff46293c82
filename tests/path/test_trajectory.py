"""Time parameterisation: closed-form trapezoids, the limits at every sample, cusps,
arcs, interpolation, CSV export and bad input."""

from __future__ import annotations

import math
import os
import time

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption
from navlab.path import Limits, Trajectory, time_parameterize

EPS = 1e-9


# ----------------------------------------------------------------- closed forms
def trapezoid_time(L, v, a, v0=0.0, v1=0.0):
    """Rest-to-rest (or v0 -> v1) fastest time along a straight line of length L."""
    d_up, d_down = (v * v - v0 * v0) / (2 * a), (v * v - v1 * v1) / (2 * a)
    if d_up + d_down <= L:
        return (v - v0) / a + (v - v1) / a + (L - d_up - d_down) / v
    peak = math.sqrt(a * L + (v0 * v0 + v1 * v1) / 2)
    return (peak - v0) / a + (peak - v1) / a


def trapezoid_speed(t, L, v, a):
    """Speed at time t of the rest-to-rest trapezoid (or triangle)."""
    T = trapezoid_time(L, v, a)
    peak = min(v, math.sqrt(a * L))
    return np.minimum(np.minimum(a * t, peak), a * (T - t))


def trapezoid_position(t, L, v, a):
    """Arc length at time t of the rest-to-rest trapezoid."""
    T = trapezoid_time(L, v, a)
    peak = min(v, math.sqrt(a * L))
    t_up = peak / a
    if t <= t_up:
        return 0.5 * a * t * t
    if t >= T - t_up:
        return L - 0.5 * a * (T - t) ** 2
    return 0.5 * a * t_up * t_up + peak * (t - t_up)


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


# ----------------------------------------------------------- 1. straight lines
LINES = [  # (L, v_max, a_max): trapezoid, triangle, the boundary between them
    (10.0, 1.0, 0.5),
    (3.0, 2.0, 1.5),
    (0.8, 2.0, 1.0),
    (4.0, 2.0, 1.0),
    (123.0, 3.0, 0.2),
]


@pytest.mark.parametrize(("L", "v", "a"), LINES)
@pytest.mark.parametrize("form", ["two points", "many points", "poses"])
def test_straight_line_is_the_closed_form_trapezoid(L, v, a, form):
    if form == "two points":
        pts = [(1.0, -2.0), (1.0 + L * 0.6, -2.0 + L * 0.8)]
    elif form == "many points":
        u = np.sort(np.concatenate([[0, 1], np.random.default_rng(1).random(7)]))
        pts = np.c_[1.0 + L * 0.6 * u, -2.0 + L * 0.8 * u]
    else:
        u = np.linspace(0, 1, 5)
        pts = np.c_[1.0 + L * 0.6 * u, -2.0 + L * 0.8 * u, np.full(5, math.atan2(0.8, 0.6))]
    tr = time_parameterize(pts, Limits(v_max=v, a_max=a))
    T = trapezoid_time(L, v, a)
    assert tr.duration_s == pytest.approx(T, rel=1e-4)
    assert tr.s[-1] == pytest.approx(L, rel=1e-12)
    # speed as a function of arc length is exact at the samples: v^2 = min(2as, v^2, 2a(L-s))
    expect = np.minimum(np.minimum(2 * a * tr.s, v * v), 2 * a * (L - tr.s)).clip(0)
    np.testing.assert_allclose(tr.v ** 2, expect, atol=1e-9 * v * v)
    # and as a function of time it is the trapezoid
    np.testing.assert_allclose(tr.v, trapezoid_speed(tr.t, L, v, a), atol=2e-3 * v)
    np.testing.assert_allclose(tr.theta, math.atan2(0.8, 0.6), atol=1e-12)
    np.testing.assert_allclose(tr.omega, 0.0, atol=1e-9)     # atan2 of collinear steps


@pytest.mark.parametrize(("L", "v0", "v1"), [(10.0, 1.0, 0.0), (10.0, 0.5, 2.0),
                                             (1.0, 1.5, 1.0), (2.0, 2.0, 2.0)])
def test_straight_line_with_end_speeds(L, v0, v1):
    lim = Limits(v_max=2.0, a_max=1.5, v_start=v0, v_end=v1)
    tr = time_parameterize([(0, 0), (L, 0)], lim)
    assert tr.duration_s == pytest.approx(trapezoid_time(L, 2.0, 1.5, v0, v1), rel=1e-4)
    assert tr.v[0] == pytest.approx(v0, abs=1e-12) and tr.v[-1] == pytest.approx(v1, abs=1e-12)


def test_end_speeds_the_path_cannot_keep_are_errors():
    # braking from 2 at a = 1 needs 2; speeding up to 2 likewise
    with pytest.raises(InvalidOption, match=r"limits\.v_start"):
        time_parameterize([(0, 0), (1, 0)], Limits(v_max=2.0, a_max=1.0, v_start=2.0))
    with pytest.raises(InvalidOption, match=r"limits\.v_end"):
        time_parameterize([(0, 0), (1, 0)], Limits(v_max=2.0, a_max=1.0, v_end=2.0))
    # just long enough: fine
    tr = time_parameterize([(0, 0), (2, 0)], Limits(v_max=2.0, a_max=1.0, v_start=2.0))
    assert tr.duration_s == pytest.approx(2.0, rel=1e-6)
    # a curvature cap below v_start at the first pose
    arc = circle_poses(1.0, 1.0)
    with pytest.raises(InvalidOption, match=r"limits\.v_start must be at most 0\.49999"):
        time_parameterize(arc, Limits(v_max=1.0, a_max=1.0, omega_max=0.5, v_start=0.9))
    # a cusp at the first pose: the robot is standing
    with pytest.raises(InvalidOption, match=r"limits\.v_start must be 0"):
        time_parameterize([(0, 0), (1, 0), (2, 0)], Limits(1.0, 1.0, v_start=0.5),
                          directions=[-1, 1, 1])


def test_a_single_pose_and_a_path_that_never_moves():
    tr = time_parameterize([(3.0, 4.0, 1.0)], Limits(v_max=1.0, a_max=1.0))
    assert len(tr) == 1 and tr.duration_s == 0.0
    assert tr.rows().tolist() == [[0.0, 3.0, 4.0, 1.0, 0.0, 0.0]]
    assert tr.at(5.0) == (3.0, 4.0, 1.0, 0.0, 0.0)
    still = time_parameterize([(1, 1), (1, 1), (1, 1)], Limits(1.0, 1.0, v_start=0.5, v_end=0.5))
    assert still.duration_s == 0.0 and np.all(still.v == 0.5)


def test_repeated_points_take_no_time():
    lim = Limits(v_max=1.0, a_max=0.7, omega_max=1.2, a_lat_max=0.8)
    base = [(0, 0), (3, 0), (3, 2), (5, 4)]
    dup = [(0, 0), (0, 0), (3, 0), (3, 0), (3, 0), (3, 2), (5, 4), (5, 4)]
    a, b = time_parameterize(base, lim), time_parameterize(dup, lim)
    assert b.duration_s == pytest.approx(a.duration_s, rel=1e-12)
    assert np.all(np.diff(b.t) >= 0) and np.all(np.isfinite(b.t))
    poses = [(0, 0, 0), (3, 0, 0), (3, 0, 0), (3, 0, 1.0), (3, 0, 1.0), (5, 2, 1.0)]
    c = time_parameterize(poses, lim)
    assert np.all(np.isfinite(c.t)) and c.duration_s > 1.0 / 1.2


def test_slow_at_a_grid_corner():
    lim = Limits(v_max=1.0, a_max=1.0, omega_max=1.0)
    tr = time_parameterize([(0, 0), (5, 0), (5, 5)], lim)
    corner = int(np.flatnonzero((tr.x == 5) & (tr.y == 0))[0])
    assert abs(tr.v[corner]) < 0.1 and tr.v.max() == pytest.approx(1.0)
    # no bound on turning: the corner does not slow the robot
    free = time_parameterize([(0, 0), (5, 0), (5, 5)], Limits(v_max=1.0, a_max=1.0))
    assert free.duration_s == pytest.approx(trapezoid_time(10.0, 1.0, 1.0), rel=1e-6)


def test_a_finely_sampled_corner_tends_to_stop_and_turn_on_the_spot():
    # the exact polyline: two rest-to-rest trapezoids and a quarter turn at omega_max
    lim = Limits(v_max=1.0, a_max=1.0, omega_max=0.5)
    exact = 2 * trapezoid_time(3.0, 1.0, 1.0) + (np.pi / 2) / 0.5
    took = [time_parameterize([(0, 0), (3, 0), (3, 3)], lim, max_step=h).duration_s
            for h in (0.3, 0.03, 0.003)]
    assert took[0] < took[1] < took[2] < exact
    assert took[2] == pytest.approx(exact, rel=2e-3)


# ----------------------------------------------------- 2. limits at every sample
def check_limits(tr: Trajectory, lim: Limits, *, polyline: bool):
    t, x, y, th, v, om = tr.rows().T
    assert t[0] == 0 and np.all(np.diff(t) >= 0) and np.all(np.isfinite(tr.rows()))
    assert np.all(np.abs(v) <= lim.v_max * (1 + EPS))
    ds = np.hypot(np.diff(x), np.diff(y))
    np.testing.assert_allclose(np.diff(tr.s), ds, rtol=1e-12, atol=1e-12)
    dt, dv = np.diff(t), np.diff(v)
    timed = dt > 0
    assert np.all(np.abs(dv[timed]) <= lim.a_max * dt[timed] * (1 + EPS) + 1e-12)
    assert np.all(dv[~timed] == 0)
    # a change of direction passes through a stop
    assert not np.any(v[:-1] * v[1:] < 0)
    # curvature recomputed here: per step, the central difference, and (points) the
    # turning angle over the mean neighbouring step
    dth = wrap(np.diff(th))
    moving = ds > 0
    k_step = np.where(moving, np.abs(dth) / np.where(moving, ds, 1), 0)
    kappas = [np.r_[k_step, 0], np.r_[0, k_step]]
    den = ds[:-1] + ds[1:]
    kappas.append(np.r_[0, np.where(den > 0, np.abs(dth[:-1] + dth[1:]) / np.where(den > 0, den, 1), 0), 0])
    if polyline:
        head = np.arctan2(np.diff(y), np.diff(x))
        both = moving[:-1] & moving[1:]
        turn = np.abs(wrap(head[1:] - head[:-1]))
        kappas.append(np.r_[0, np.where(both, turn / np.where(both, den / 2, 1), 0), 0])
    for kappa in kappas:
        assert np.all(np.abs(v) * kappa <= lim.omega_max * (1 + EPS) + 1e-12)
        assert np.all(v * v * kappa <= lim.a_lat_max * (1 + EPS) + 1e-12)
    if math.isfinite(lim.omega_max):
        assert np.all(np.abs(om) <= lim.omega_max * (1 + EPS))
    # omega is dtheta / dt per step (a half turn may go either way round)
    np.testing.assert_allclose(wrap(om[:-1][timed] * dt[timed] - dth[timed]), 0, atol=1e-9)
    # a turn on the spot: at rest at both ends, taking |dtheta| / omega_max
    spot = ~moving & (dth != 0)
    assert np.all(v[:-1][spot] == 0) and np.all(v[1:][spot] == 0)
    np.testing.assert_allclose(dt[spot], np.abs(dth[spot]) / lim.omega_max, rtol=1e-9,
                               atol=1e-12 * t[-1])
    # a moving step always takes a finite, positive time
    assert np.all(dt[moving] > 0)
    # nothing is faster than the straight line at v_max
    assert tr.duration_s >= tr.s[-1] / lim.v_max * (1 - EPS)


def passes_through(tr: Trajectory, q: np.ndarray) -> list[int]:
    """Index of each input pose in the trajectory, in order (exact positions)."""
    out, j = [], 0
    for p in q:
        while not (tr.x[j] == p[0] and tr.y[j] == p[1]
                   and (len(p) == 2 or abs(wrap(tr.theta[j] - p[2])) < 1e-12)):
            j += 1
        out.append(j)
    return out


bound = st.floats(0.2, 3.0)
limits_st = st.builds(
    Limits, v_max=bound, a_max=bound,
    omega_max=st.one_of(st.just(math.inf), bound),
    a_lat_max=st.one_of(st.just(math.inf), bound),
)
coord = st.integers(-8, 8).map(lambda k: k * 0.75) | st.floats(-5, 5)


@given(pts=st.lists(st.tuples(coord, coord), min_size=2, max_size=10), lim=limits_st,
       reverse=st.one_of(st.none(), st.lists(st.booleans(), min_size=10, max_size=10)))
def test_polylines_respect_every_limit(pts, lim, reverse):
    q = np.array(pts)
    assume(np.all(np.hypot(*np.diff(q, axis=0).T) > 1e-2))
    d = None if reverse is None else np.where(reverse[: len(q)], -1, 1)
    tr = time_parameterize(q, lim, directions=d)
    check_limits(tr, lim, polyline=True)
    idx = passes_through(tr, q)
    assert tr.s[-1] == pytest.approx(np.hypot(*np.diff(q, axis=0).T).sum(), rel=1e-12)
    if d is not None:
        assert np.all(tr.v[idx] * d >= 0)
        cusps = np.flatnonzero(d[:-1] != d[1:])
        assert np.all(tr.v[np.asarray(idx)[cusps]] == 0)


@given(data=st.data(), lim=limits_st, omega=bound)
def test_poses_respect_every_limit(data, lim, omega):
    n = data.draw(st.integers(1, 10))
    pts = data.draw(st.lists(st.tuples(coord, coord), min_size=n, max_size=n))
    same = data.draw(st.lists(st.booleans(), min_size=n, max_size=n))
    for i in range(1, n):       # repeat a position now and then: a turn on the spot
        if same[i]:
            pts[i] = pts[i - 1]
    th = data.draw(st.lists(st.floats(-4, 4), min_size=n, max_size=n))
    q = np.c_[np.array(pts, dtype=float).reshape(n, 2), th]
    step = np.hypot(*np.diff(q[:, :2], axis=0).T)
    assume(np.all((step == 0) | (step > 1e-2)))
    lim = Limits(lim.v_max, lim.a_max, omega, lim.a_lat_max)   # turns on the spot need it
    given_dirs = data.draw(st.booleans())
    d = np.array(data.draw(st.lists(st.sampled_from([-1, 1]), min_size=n, max_size=n))) \
        if given_dirs else None
    tr = time_parameterize(q, lim, directions=d)
    check_limits(tr, lim, polyline=False)
    idx = np.asarray(passes_through(tr, q))
    if d is None and n > 1:     # inferred: reverse where the motion is against the heading
        mid = q[:-1, 2] + wrap(np.diff(q[:, 2])) / 2
        along = np.cos(mid) * np.diff(q[:, 0]) + np.sin(mid) * np.diff(q[:, 1])
        for i in np.flatnonzero((step > 0) & (np.abs(along) > 1e-9 * step)):
            inner = tr.v[idx[i]: idx[i + 1] + 1]
            assert np.all(inner * np.sign(along[i]) >= 0) and np.any(inner != 0)


def test_hundred_thousand_points_are_fast():
    th = np.linspace(0, 40 * np.pi, 100_000)
    r = 5 + th
    pts = np.c_[r * np.cos(th), r * np.sin(th)]
    lim = Limits(v_max=2.0, a_max=1.0, omega_max=0.3, a_lat_max=0.5)
    start = time.perf_counter()
    tr = time_parameterize(pts, lim)
    took = time.perf_counter() - start
    assert len(tr) >= 100_000
    assert took < 3.0          # about 0.1 s here; a quadratic pass would take minutes


# ------------------------------------------------------------------- 3. cusps
def test_forward_then_reverse_stops_at_the_cusp():
    lim = Limits(v_max=1.0, a_max=0.8)
    xs = np.r_[np.linspace(0, 2, 5), np.linspace(2, 1, 4)[1:]]
    poses = np.c_[xs, np.zeros_like(xs), np.zeros_like(xs)]
    dirs = np.r_[np.ones(5), -np.ones(3)]
    expect = trapezoid_time(2.0, 1.0, 0.8) + trapezoid_time(1.0, 1.0, 0.8)
    runs = [time_parameterize(poses, lim, directions=dirs),
            time_parameterize(poses, lim),                        # inferred from theta
            time_parameterize(poses[:, :2], lim, directions=dirs)]  # points, reversing
    for tr in runs:
        cusp = int(np.flatnonzero(tr.x == 2.0)[0])
        assert tr.v[cusp] == 0
        assert np.all(tr.v[1:cusp] > 0) and np.all(tr.v[cusp + 1:-1] < 0)
        assert tr.duration_s == pytest.approx(expect, rel=1e-4)
        np.testing.assert_allclose(tr.theta, 0.0, atol=1e-12)      # facing +x throughout
        assert tr.x.max() == 2.0 and tr.x[-1] == 1.0


def test_two_cusps_close_together_and_one_short_segment():
    lim = Limits(v_max=1.0, a_max=1.0)
    poses = [(0, 0, 0), (1, 0, 0), (0.99, 0, 0), (2, 0, 0)]
    tr = time_parameterize(poses, lim, directions=[1, 1, -1, 1])
    expect = (trapezoid_time(1.0, 1.0, 1.0) + trapezoid_time(0.01, 1.0, 1.0)
              + trapezoid_time(1.01, 1.0, 1.0))
    assert tr.duration_s == pytest.approx(expect, rel=1e-4)
    between = (tr.x < 1.0) & (tr.x > 0.99)
    assert between.any() and np.all(tr.v[between] < 0)
    # one segment, stops at both ends, no resampling: still the bang-bang triangle
    one = time_parameterize([(0, 0), (0.5, 0)], Limits(v_max=2.0, a_max=1.0), max_step=10.0)
    assert one.duration_s == pytest.approx(2 * math.sqrt(0.5), rel=1e-12)


def test_turn_on_the_spot():
    lim = Limits(v_max=1.0, a_max=1.0, omega_max=0.5)
    tr = time_parameterize([(0, 0, 0), (2, 0, 0), (2, 0, np.pi / 2), (2, 2, np.pi / 2)], lim)
    expect = 2 * trapezoid_time(2.0, 1.0, 1.0) + (np.pi / 2) / 0.5
    assert tr.duration_s == pytest.approx(expect, rel=1e-4)
    i = int(np.flatnonzero((tr.x == 2) & (tr.y == 0))[0])
    assert tr.v[i] == 0 and tr.v[i + 1] == 0 and tr.omega[i] == pytest.approx(0.5)
    x, y, th, v, om = tr.at((tr.t[i] + tr.t[i + 1]) / 2)
    assert (x, y, v, om) == (2.0, 0.0, 0.0, pytest.approx(0.5))
    assert th == pytest.approx(np.pi / 4)


# -------------------------------------------------------------- 4. circle arcs
def circle_poses(radius, span, *, step=0.01, clockwise=False):
    phi = np.linspace(0, span, round(span / step) + 1)
    side = -1.0 if clockwise else 1.0
    return np.c_[radius * np.sin(phi), side * radius * (1 - np.cos(phi)), side * phi]


@pytest.mark.parametrize(("R", "lim"), [
    (1.0, Limits(v_max=1.0, a_max=1.0, omega_max=10.0, a_lat_max=10.0)),  # v_max binds
    (2.0, Limits(v_max=5.0, a_max=1.0, omega_max=0.5)),                   # omega_max binds
    (2.0, Limits(v_max=5.0, a_max=1.0, a_lat_max=0.5)),                   # a_lat_max binds
    (3.0, Limits(v_max=5.0, a_max=2.0, omega_max=0.4, a_lat_max=0.3)),    # a_lat again
])
@pytest.mark.parametrize("form", ["poses", "points"])
def test_circle_arc_cruises_at_the_bound(R, lim, form):
    q = circle_poses(R, 3.0, clockwise=form == "points")
    tr = time_parameterize(q if form == "poses" else q[:, :2], lim)
    cruise = min(lim.v_max, lim.omega_max * R, math.sqrt(lim.a_lat_max * R))
    middle = (tr.s > 0.3 * tr.s[-1]) & (tr.s < 0.7 * tr.s[-1])
    np.testing.assert_allclose(tr.v[middle], cruise, rtol=1e-4)
    assert tr.v.max() <= cruise * (1 + 1e-9)
    check_limits(tr, lim, polyline=form == "points")


# --------------------------------------------------------- 5. at() and to_csv
def test_at_interpolates_the_trapezoid():
    L, v, a = 6.0, 1.5, 0.9
    tr = time_parameterize([(0, 1), (L, 1)], Limits(v_max=v, a_max=a))
    assert tr.at(0.0) == (0.0, 1.0, 0.0, 0.0, 0.0)
    assert tr.at(tr.duration_s) == (L, 1.0, 0.0, 0.0, 0.0)
    assert tr.at(-3.0) == tr.at(0.0) and tr.at(tr.duration_s + 3.0) == tr.at(tr.duration_s)
    for q in np.linspace(0, tr.duration_s, 37):
        x, y, th, speed, om = tr.at(q)
        assert x == pytest.approx(trapezoid_position(q, L, v, a), abs=2e-3)
        assert speed == pytest.approx(float(trapezoid_speed(q, L, v, a)), abs=3e-3)
        assert (y, th, om) == (1.0, 0.0, 0.0)
    x, *_ = tr.at(tr.duration_s / 2)
    assert x == pytest.approx(L / 2, abs=1e-9)          # the trapezoid is symmetric
    for i in range(0, len(tr), 17):                      # at a sample: the sample
        assert tr.at(float(tr.t[i])) == pytest.approx(tuple(tr.rows()[i, 1:]), abs=1e-12)


def test_at_follows_a_reversing_path():
    tr = time_parameterize([(0, 0, 0), (2, 0, 0), (1, 0, 0)], Limits(v_max=1.0, a_max=1.0))
    cusp = float(tr.t[np.argmax(tr.x)])
    assert tr.at(cusp / 2)[3] > 0 and tr.at((cusp + tr.duration_s) / 2)[3] < 0
    assert tr.at(cusp)[0] == pytest.approx(2.0)
    assert tr.at(tr.duration_s)[:3] == (1.0, 0.0, 0.0)
    with pytest.raises(InvalidOption, match="time"):
        tr.at(float("nan"))


def test_to_csv_round_trips(tmp_path):
    lim = Limits(v_max=1.0, a_max=1.0, omega_max=0.8)
    tr = time_parameterize([(0, 0), (3, 0), (3, 2)], lim)
    f = tmp_path / "traj.csv"
    tr.to_csv(f)
    lines = f.read_text().splitlines()
    assert lines[0] == "t,x,y,theta,v,omega" and len(lines) == len(tr) + 1
    back = np.loadtxt(f, delimiter=",", skiprows=1)
    assert back.shape == (len(tr), 6)
    np.testing.assert_array_equal(back, tr.rows())
    assert sorted(os.listdir(tmp_path)) == ["traj.csv"]


def test_to_csv_never_leaves_a_half_file(tmp_path, monkeypatch):
    tr = time_parameterize([(0, 0), (1, 0)], Limits(v_max=1.0, a_max=1.0))
    missing = tmp_path / "no" / "such" / "traj.csv"
    with pytest.raises((InvalidOption, OSError), match=r"traj\.csv"):
        tr.to_csv(missing)
    assert not (tmp_path / "no").exists()
    # a failure at the rename leaves the old file as it was, and no temporary file
    f = tmp_path / "traj.csv"
    f.write_text("old\n")

    def fail(*_a, **_k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises((InvalidOption, OSError)):
        tr.to_csv(f)
    assert f.read_text() == "old\n" and sorted(os.listdir(tmp_path)) == ["traj.csv"]


def test_trajectory_arrays_are_read_only():
    tr = time_parameterize([(0, 0), (1, 0)], Limits(v_max=1.0, a_max=1.0))
    with pytest.raises(ValueError, match="read-only"):
        tr.v[0] = 5.0


# ------------------------------------------------------------------ 6. bad input
LIM = Limits(v_max=1.0, a_max=1.0)
LINE = [(0, 0), (1, 0)]

BAD = [
    (lambda: Limits(v_max=0.0, a_max=1.0), r"limits\.v_max.*0\.0"),
    (lambda: Limits(v_max=-2.0, a_max=1.0), r"limits\.v_max.*-2\.0"),
    (lambda: Limits(v_max=math.inf, a_max=1.0), r"limits\.v_max.*inf"),
    (lambda: Limits(v_max=1.0, a_max=-1.0), r"limits\.a_max must be .*> 0; got -1\.0"),
    (lambda: Limits(v_max=1.0, a_max=math.nan), r"limits\.a_max.*nan"),
    (lambda: Limits(v_max=1.0, a_max=1.0, omega_max=0.0), r"limits\.omega_max.*0\.0"),
    (lambda: Limits(v_max=1.0, a_max=1.0, a_lat_max=-3.0), r"limits\.a_lat_max.*-3\.0"),
    (lambda: Limits(v_max=1.0, a_max=1.0, v_start=1.5), r"limits\.v_start.*1\.5"),
    (lambda: Limits(v_max=1.0, a_max=1.0, v_end=-0.1), r"limits\.v_end.*-0\.1"),
    (lambda: Limits(v_max="fast", a_max=1.0), r"limits\.v_max.*'fast'"),
    (lambda: Limits(v_max=True, a_max=1.0), r"limits\.v_max.*True"),
    (lambda: time_parameterize(LINE, {"v_max": 1}), r"limits must be .*v_max"),
    (lambda: time_parameterize([(0, 0), (1, math.nan)], LIM), r"points\[1\].*nan"),
    (lambda: time_parameterize([(0, 0), (math.inf, 0)], LIM), r"points\[1\].*inf"),
    (lambda: time_parameterize([(0, 0, 0, 0)], LIM), r"points.*\(1, 4\)"),
    (lambda: time_parameterize([1.0, 2.0], LIM), r"points.*\(2,\)"),
    (lambda: time_parameterize(np.zeros((0, 2)), LIM), r"points.*got 0"),
    (lambda: time_parameterize([], LIM), r"points"),
    (lambda: time_parameterize([("a", "b")], LIM), r"points.*'a'"),
    (lambda: time_parameterize(LINE, LIM, directions=[1]), r"directions.*\(2\).*\(1,\)"),
    (lambda: time_parameterize(LINE, LIM, directions=[1, 0]), r"directions\[1\].*0\.0"),
    (lambda: time_parameterize(LINE, LIM, directions=[1, 0.5]), r"directions\[1\].*0\.5"),
    (lambda: time_parameterize(LINE, LIM, directions=[[1, 1]]), r"directions.*\(1, 2\)"),
    (lambda: time_parameterize(LINE, LIM, directions=["x", 1]), r"directions.*'x'"),
    (lambda: time_parameterize(LINE, LIM, max_step=0.0), r"max_step.*0\.0"),
    (lambda: time_parameterize(LINE, LIM, max_step=-1), r"max_step.*-1"),
    (lambda: time_parameterize(LINE, LIM, max_step=math.nan), r"max_step.*nan"),
    (lambda: time_parameterize(LINE, LIM, max_step=math.inf), r"max_step.*inf"),
    (lambda: time_parameterize([(0, 0, 0), (0, 0, 1)], LIM), r"limits\.omega_max.*pose 0"),
]


@pytest.mark.parametrize(("call", "message"), BAD)
def test_bad_input_names_the_field(call, message):
    with pytest.raises(InvalidOption, match=message) as err:
        call()
    assert "\n" not in str(err.value)
