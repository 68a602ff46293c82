"""The guard that makes the controllers that do not plan in time yield to what moves.

Checked against hand-solved meetings on a line, against a brute-force check of the
braking motion integrated by the robot model, and in closed loop (tests/sim).
"""

from __future__ import annotations

import math

import numpy as np

from navlab.local.yielding import first_meeting, yield_command
from navlab.perception.prediction import Moving
from navlab.robot.model import Command, RobotSpec, State, apply_limits, integrate

ROBOT = RobotSpec(radius=0.2, max_speed=0.5, max_accel=1.0)


def _one(x, y, vx, vy, r=0.3, growth=0.0):
    return Moving(0.0, np.array([1]), np.array([[x, y]]), np.array([[vx, vy]]),
                  np.array([r]), np.array([growth]))


def test_a_standing_robot_meets_a_disc_coming_at_it_when_the_rims_touch():
    # 2.0 m between centres, rims 0.3 + 0.2 + margin 0.05 -> 1.45 m at 0.5 m/s: 2.9 s,
    # less the half-step slack of the sampling (0.05 s at most)
    t = first_meeting(ROBOT, State(0.0, 0.0, 0.0), Command(), _one(2.0, 0.0, -0.5, 0.0), 0.1,
                      buffer=5.0)
    assert 2.8 <= t <= 2.9 + 1e-9


def test_growth_brings_the_meeting_forward_and_a_receding_disc_is_never_met():
    st = State(0.0, 0.0, 0.0)
    t0 = first_meeting(ROBOT, st, Command(), _one(2.0, 0.0, -0.5, 0.0), 0.1, buffer=5.0)
    t1 = first_meeting(ROBOT, st, Command(), _one(2.0, 0.0, -0.5, 0.0, growth=0.2), 0.1,
                       buffer=5.0)
    assert t1 < t0
    # closing at 0.5 + 0.2 m/s: 1.45 / 0.7 s
    assert abs(t1 - 1.45 / 0.7) <= 0.06
    assert math.isinf(first_meeting(ROBOT, st, Command(), _one(2.0, 0.0, 0.5, 0.0), 0.1,
                                    buffer=5.0))


def _brute_meets(robot, state, cmd, moving, dt, horizon, margin=0.05):
    """Integrate the robot model period by period: the command, then stopping."""
    st = state
    t = 0.0
    while t < horizon:
        c = cmd if t < 1.0 - 1e-9 else Command(omega=cmd.omega)
        applied = apply_limits(robot, st, c, dt)
        for k in range(10):               # ten samples per period
            s = integrate(robot, st, applied, dt * k / 10)
            xy, r = moving.at(t + dt * k / 10)
            if np.any(np.hypot(xy[:, 0] - s.x, xy[:, 1] - s.y) <= r + robot.radius + margin):
                return True
        st = integrate(robot, st, applied, dt)
        t += dt
    return False


def test_a_yield_answers_a_real_meeting_and_the_brake_is_safe():
    yielded = 0
    for seed in range(40):
        rng = np.random.default_rng(seed)
        st = State(0.0, 0.0, float(rng.uniform(-0.3, 0.3)), 0.4)
        # a disc that crosses the robot's way about a metre ahead
        ahead = rng.uniform(0.8, 1.4)
        side = rng.choice([-1.0, 1.0])
        disc = _one(ahead, side * rng.uniform(0.8, 1.5), 0.0, -side * rng.uniform(0.3, 0.5))
        cmd = Command(v=0.5, omega=float(rng.uniform(-0.2, 0.2)))
        out = yield_command(ROBOT, st, cmd, disc, 0.1)
        if out.yielded:
            yielded += 1
            assert out.command.v == 0.0 and out.command.omega == cmd.omega
            # the command would have met the disc (within the guard's sampling slack and
            # the curve it keeps while braking: 6 cm), and braking now meets it later
            assert _brute_meets(ROBOT, st, cmd, disc, 0.1, 3.5, margin=0.05 + 0.06), seed
            assert out.meet_s > first_meeting(ROBOT, st, cmd, disc, 0.1)
        elif _brute_meets(ROBOT, st, cmd, disc, 0.1, 3.5, margin=0.0):
            # not yielded although the command meets the disc: braking would not help
            brake = first_meeting(ROBOT, st, Command(omega=cmd.omega), disc, 0.1)
            assert brake <= first_meeting(ROBOT, st, cmd, disc, 0.1) + 1e-9, seed
    assert 5 <= yielded <= 35       # the cases are mixed


def test_no_moving_obstacle_no_change():
    cmd = Command(v=0.5, omega=0.3)
    out = yield_command(ROBOT, State(0.0, 0.0, 0.0, 0.5), cmd, Moving.empty(), 0.1)
    assert out.command == cmd and not out.yielded


def test_a_holonomic_robot_yields_by_stopping():
    robot = RobotSpec(kind="holonomic", radius=0.2, max_speed=0.5, max_accel=1.0)
    st = State(0.0, 0.0, 0.0, 0.5, 0.0, 0.5, 0.0)
    out = yield_command(robot, st, Command(vx=0.5), _one(1.0, 1.0, 0.0, -0.5), 0.1)
    assert out.yielded and (out.command.vx, out.command.vy) == (0.0, 0.0)
