"""VFH+: the primary histogram against a direct evaluation of the paper's formulas, the
hysteresis, the turning-circle mask, and the chosen direction inside a valley of the
masked histogram on random scans."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.local.vfh import VFHPlus, angular_distance, valleys
from navlab.robot.model import RobotSpec, State

from ._scans import arc, observation, segment

ROBOT = RobotSpec(radius=0.2, max_speed=0.6, max_omega=1.5)


def make(state: State, **params) -> VFHPlus:
    c = VFHPlus(ROBOT, params or None)
    c.reset((9.0, 5.0), state)
    return c


def reference_primary(points, state: State, p: dict, res: float = 0.1) -> np.ndarray:
    """The primary polar histogram, cell by cell and sector by sector."""
    n = round(360 / p["alpha"])
    d_max = (p["w_s"] - 1) / 2 * res
    gd = math.hypot(9.0 - state.x, 5.0 - state.y)
    nearest: dict[tuple[int, int], tuple[float, float, float]] = {}
    for x, y in points:
        d = math.hypot(x - state.x, y - state.y)
        if d > d_max:
            continue
        key = (math.floor(x / res), math.floor(y / res))
        if key not in nearest or d < nearest[key][0]:
            nearest[key] = (d, x, y)
    r_rs = ROBOT.radius + p["d_s"]
    a = p["a"]
    b = (a - 1) / d_max**2
    h = np.zeros(n)
    for d, x, y in nearest.values():
        if gd + r_rs < d_max and d > gd + r_rs:
            continue
        beta = math.atan2(y - state.y, x - state.x)
        gamma = math.asin(min(1.0, r_rs / d))
        m = a - b * d * d
        for k in range(n):
            diff = abs((k * 2 * math.pi / n - beta + math.pi) % (2 * math.pi) - math.pi)
            if diff <= gamma:
                h[k] += m
    return h


points_strategy = st.lists(st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
                           min_size=0, max_size=60)


@settings(max_examples=40, deadline=None)
@given(points_strategy, st.floats(-math.pi, math.pi))
def test_primary_histogram_is_the_papers_sum(points, heading):
    state = State(5.0, 5.0, heading)
    pts = [p for p in points if math.hypot(p[0] - 5, p[1] - 5) > 0.3]
    c = make(state)
    ev = c.evaluate(observation(pts, state))
    np.testing.assert_allclose(ev["primary"], reference_primary(pts, state, c.params),
                               atol=1e-9)


def test_binary_histogram_hysteresis():
    state = State(5.0, 5.0, 0.0)
    c = make(state)
    # one cell at 1.3 m (m = a - b d^2 between the thresholds), one at 0.5 m (above)
    obs = observation([(6.3, 5.0), (5.0, 5.5)], state)
    prim = c.evaluate(obs, update=False)["primary"]
    lo, hi = c.params["tau_low"], c.params["tau_high"]
    between = (prim >= lo) & (prim <= hi)
    assert between.any() and (prim > hi).any() and (prim < lo).any()
    for before in (False, True):
        c.binary = np.full(c.n, before)
        b = c.evaluate(obs, update=False)["binary"]
        assert b[prim > hi].all() and not b[prim < lo].any()
        assert (b[between] == before).all()    # in between: as it was


def test_the_turning_circles_mask_what_lies_beyond_a_blocking_cell():
    # moving at 0.5 m/s heading east: the right turning circle (radius v / max_omega)
    # is centred 1/3 m to the right; a cell close to it blocks every direction beyond
    state = State(5.0, 5.0, 0.0, v=0.5)
    r = 0.5 / ROBOT.max_omega
    cell = (5.0 + 0.3, 5.0 - r - 0.25)       # within r + r_rs of the right centre
    c = make(state)
    ev = c.evaluate(observation([cell], state))
    beta = math.atan2(cell[1] - 5.0, cell[0] - 5.0)
    assert abs(((ev["phi_r"] - beta + math.pi) % (2 * math.pi)) - math.pi) < 1e-9
    assert ev["phi_l"] == math.pi               # nothing blocks the left turn
    sec = np.arange(c.n) * 2 * math.pi / c.n
    rel = (sec + math.pi) % (2 * math.pi) - math.pi
    beyond = (rel < beta - 1e-9) | (rel > math.pi - 1e-9)
    assert ev["masked"][beyond].all()
    assert not ev["binary"][beyond & (rel < beta - 0.6)].any()   # masked, not dense
    # standing still nothing is masked by turning
    ev0 = make(State(5.0, 5.0, 0.0)).evaluate(observation([cell], State(5.0, 5.0, 0.0)))
    assert (ev0["masked"] == ev0["binary"]).all()


def test_valleys_are_the_runs_of_free_sectors():
    m = np.ones(12, bool)
    m[[2, 3, 4, 8, 11, 0]] = False
    assert valleys(m) == [(2, 4), (8, 8), (11, 0)]
    assert angular_distance(np.array([0, 6, 11]), 11, 12).tolist() == [1, 5, 0]


@settings(max_examples=60, deadline=None)
@given(points_strategy, st.floats(-math.pi, math.pi), st.floats(0.0, 0.6),
       st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)))
def test_the_chosen_direction_lies_in_a_valley_of_the_masked_histogram(points, heading, v,
                                                                      goal):
    state = State(5.0, 5.0, heading, v=v)
    c = VFHPlus(ROBOT)
    c.reset(goal, state)
    obs = observation(points, state, goal=goal)
    ev = c.evaluate(obs)
    if ev["chosen"] is None:
        assert ev["valleys"] == [] and ev["masked"].all()
        return
    k = ev["chosen"]
    n = c.n
    # the sector(s) it points into are free in the masked histogram, in one valley
    for s in {math.floor(k) % n, math.ceil(k) % n}:
        assert not ev["masked"][s]
        assert any((s - kr) % n <= (kl - kr) % n for kr, kl in ev["valleys"])
    # and it is the candidate of least cost
    assert ev["costs"][ev["candidates"].index(k)] == min(ev["costs"])


def test_it_steers_into_the_opening_of_a_wall():
    # a wall across the way to the goal (all of it inside the active window), with a
    # 0.8 m opening up to the left: the chosen direction's ray goes through it
    state = State(2.0, 5.0, 0.0)
    wall = np.vstack([segment(2.9, 3.5, 2.9, 5.3), segment(2.9, 6.1, 2.9, 6.3)])
    c = make(state)
    ev = c.evaluate(observation(wall, state, goal=(9.0, 5.0)))
    head = c.angle_of(ev["chosen"])
    y_at_wall = 5.0 + 0.9 * math.tan(head)
    assert 5.3 + 0.2 < y_at_wall < 6.1 - 0.2, (math.degrees(head), y_at_wall, ev["valleys"])


def test_a_robot_boxed_in_by_a_ring_has_no_valley_and_flags_blocked():
    state = State(5.0, 5.0, 0.0)
    ring = arc(5.0, 5.0, 0.45, 0.0, 2 * math.pi, 0.01)
    c = make(state)
    obs = observation(ring, state)
    ev = c.evaluate(obs, update=False)
    assert ev["chosen"] is None
    cmd = c.step(obs)
    assert cmd.flag == "blocked" and cmd.v == 0.0
