"""Robot kinematics: the exact arc against a numerical ODE solution, and the limits."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from navlab.robot.model import Command, RobotSpec, State, apply_limits, integrate, wrap_angle

finite = st.floats(-3, 3, allow_nan=False)


@given(x=finite, y=finite, th=st.floats(-math.pi, math.pi), v=st.floats(-1, 1),
       w=st.floats(-3, 3), t=st.floats(0.0, 2.0))
def test_unicycle_matches_the_ode(x, y, th, v, w, t):
    spec = RobotSpec(max_speed=2, min_speed=-2, max_omega=4)
    got = integrate(spec, State(x, y, th), Command(v=v, omega=w), t)

    def f(_, s):
        return [v * math.cos(s[2]), v * math.sin(s[2]), w]

    ref = solve_ivp(f, (0, t), [x, y, th], rtol=1e-11, atol=1e-12).y[:, -1] if t > 0 else [x, y, th]
    assert abs(got.x - ref[0]) < 1e-8 and abs(got.y - ref[1]) < 1e-8
    assert abs(wrap_angle(got.theta - ref[2])) < 1e-8


@given(v=st.floats(0.05, 1), w=st.floats(0.1, 3), t=st.floats(0.01, 5))
def test_unicycle_stays_on_its_circle_and_covers_v_t(v, w, t):
    spec = RobotSpec(max_speed=2, max_omega=4)
    s0 = State(0.3, -0.2, 0.7)
    r = v / w
    cx, cy = s0.x - r * math.sin(s0.theta), s0.y + r * math.cos(s0.theta)
    s1 = integrate(spec, s0, Command(v=v, omega=w), t)
    assert abs(math.hypot(s1.x - cx, s1.y - cy) - r) < 1e-9
    # the angle swept around the centre is w t, so the arc is v t long
    a0 = math.atan2(s0.y - cy, s0.x - cx)
    a1 = math.atan2(s1.y - cy, s1.x - cx)
    assert abs(wrap_angle(a1 - a0 - w * t)) < 1e-9


@given(v=st.floats(-1, 1), w=st.floats(-3, 3), v0=st.floats(0, 0.5), w0=st.floats(-1, 1),
       cv=st.floats(-5, 5), cw=st.floats(-9, 9))
def test_limits_keep_the_dynamic_window(v, w, v0, w0, cv, cw):
    spec = RobotSpec(max_speed=0.5, min_speed=0.0, max_omega=1.0, max_accel=0.8, max_alpha=2.0)
    dt = 0.1
    cmd = apply_limits(spec, State(0, 0, 0, v=v0, omega=w0), Command(v=cv, omega=cw), dt)
    assert spec.min_speed - 1e-12 <= cmd.v <= spec.max_speed + 1e-12
    assert abs(cmd.omega) <= spec.max_omega + 1e-12
    assert abs(cmd.v - v0) <= spec.max_accel * dt + 1e-12
    assert abs(cmd.omega - w0) <= spec.max_alpha * dt + 1e-12


@given(vx=st.floats(-2, 2), vy=st.floats(-2, 2), cx=st.floats(-3, 3), cy=st.floats(-3, 3))
def test_holonomic_limits(vx, vy, cx, cy):
    spec = RobotSpec(kind="holonomic", max_speed=1.0, max_accel=0.5)
    s = math.hypot(vx, vy)
    if s > 1.0:
        vx, vy = vx / s, vy / s
    cmd = apply_limits(spec, State(0, 0, 0, vx=vx, vy=vy), Command(vx=cx, vy=cy), 0.2)
    assert math.hypot(cmd.vx, cmd.vy) <= 1.0 + 1e-12
    assert math.hypot(cmd.vx - vx, cmd.vy - vy) <= 0.5 * 0.2 + 1e-12
    s1 = integrate(spec, State(1, 2, 0.3), cmd, 0.5)
    np.testing.assert_allclose([s1.x, s1.y], [1 + 0.5 * cmd.vx, 2 + 0.5 * cmd.vy])


def test_stopping_distance_against_a_braking_simulation():
    spec = RobotSpec(max_speed=1.0, max_omega=2.0, max_accel=0.5, max_alpha=1.0)
    for v, w in [(0.8, 0.0), (0.8, 1.5), (0.2, 1.8), (0.5, -0.4)]:
        # brake both at rates that end together, in tiny steps
        ts = max(v / spec.max_accel, abs(w) / spec.max_alpha)
        h = 1e-4
        n = round(ts / h)
        dist = sum((v * (1 - (k + 0.5) / n)) * h for k in range(n))
        assert abs(dist - spec.stopping_distance(v, w)) < 1e-6
