r"""Yield to what moves: a guard for the controllers that do not plan in time.

VFH+, ND, the potential field, pure pursuit and the Bugs choose a velocity from the
present scan and map. :func:`yield_command` checks the command they chose against the
predicted moving obstacles (:class:`~navlab.perception.prediction.Moving`): the robot
holds the command for one control period, then brakes at its largest deceleration
along the same curve and stays where it stopped; if its disc (radius + ``margin``)
would meet a predicted disc (radius growing with the time ahead) within that stopping
time plus ``buffer`` seconds, the command is **unsafe**. The robot then brakes now
(keeping its turn rate, so a differential drive may still turn in place), unless
braking now meets a disc sooner than the command would: a disc that comes straight at
the robot is not escaped by standing still, and the later meeting is kept.

The check samples the motion every ``step`` seconds and adds the distance both may
travel in half a step to the radii, so a meeting between samples is never missed.
It is a guard, not a planner: it slows and stops the robot, it does not find a way
round (the controllers that plan in time, DWA, VO and ORCA, do).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navlab.perception.prediction import Moving
from navlab.robot.model import Command, RobotSpec, State

__all__ = ["YieldCheck", "first_meeting", "yield_command"]


class YieldCheck(NamedTuple):
    """What :func:`yield_command` decided: the command, and whether it yielded."""

    command: Command
    yielded: bool
    meet_s: float        # seconds to the first meeting of the chosen command (inf: none)


def _motion(robot: RobotSpec, state: State, cmd: Command, dt: float, hold: float,
            times: NDArray[np.float64]) -> NDArray[np.float64]:
    """Positions ``(n, 2)`` at ``times``: ``cmd`` for ``hold``, then braking, then still.

    The speed is the command's as far as the acceleration lets it move from the
    present speed in one period ``dt`` (held at that for ``hold`` seconds); a command
    to stop brakes at once;
    the direction is the command's (holonomic), or the present heading turning at the
    command's rate (differential drive; the braking keeps the curve).
    """
    a = max(robot.max_accel, 1e-9)
    if robot.holonomic:
        want = math.hypot(cmd.vx, cmd.vy)
        now = math.hypot(state.vx, state.vy)
        if want > 1e-12:
            ux, uy = cmd.vx / want, cmd.vy / want
        elif now > 1e-12:
            ux, uy = state.vx / now, state.vy / now
        else:
            ux, uy = 0.0, 0.0
        sgn = 1.0
    else:
        want = abs(cmd.v)
        now = abs(state.v)
        sgn = 1.0 if (cmd.v if want > 1e-12 else state.v) >= 0 else -1.0
    if want <= 1e-12:
        speed, hold = now, 0.0
    else:
        speed = min(max(want, now - a * dt), now + a * dt)
    t_brake = speed / a
    tb = np.clip(times - hold, 0.0, t_brake)
    s = speed * np.minimum(times, hold) + speed * tb - 0.5 * a * tb * tb
    if robot.holonomic:
        return np.stack([state.x + ux * s, state.y + uy * s], axis=1)
    heading, omega = state.theta, cmd.omega
    ds = sgn * s
    if abs(omega) < 1e-9 or speed <= 1e-12:
        return np.stack([state.x + ds * math.cos(heading), state.y + ds * math.sin(heading)],
                        axis=1)
    th = heading + (omega / speed) * s         # the curvature omega / speed is kept
    rad = sgn * speed / omega
    return np.stack([state.x + rad * (np.sin(th) - math.sin(heading)),
                     state.y - rad * (np.cos(th) - math.cos(heading))], axis=1)


def first_meeting(robot: RobotSpec, state: State, cmd: Command, moving: Moving, dt: float,
                  *, hold: float = 1.0, margin: float = 0.05, buffer: float = 1.0,
                  step: float = 0.05) -> float:
    """Seconds until the robot under ``cmd`` (then braking) meets a predicted disc.

    ``inf`` when it meets none (see the module notes).

    Examples
    --------
    >>> robot = RobotSpec(radius=0.2, max_speed=0.5, max_accel=1.0)
    >>> ahead = Moving(0.0, np.array([1]), np.array([[2.0, 0.0]]), np.array([[-0.5, 0.0]]),
    ...                np.array([0.3]), np.array([0.0]))
    >>> t = first_meeting(robot, State(0.0, 0.0, 0.0, 0.5), Command(v=0.5), ahead, 0.1)
    >>> 1.5 < t < 1.7          # 1.45 m between the rims: 1 s closing at 1 m/s, then braking
    True
    >>> first_meeting(robot, State(0.0, 0.0, 0.0, 0.5), Command(v=0.5),
    ...               ahead.replace(v=np.array([[0.5, 0.0]])), 0.1)
    inf
    """
    if not len(moving):
        return math.inf
    speed = max(math.hypot(cmd.vx, cmd.vy) if robot.holonomic else abs(cmd.v),
                math.hypot(state.vx, state.vy) if robot.holonomic else abs(state.v))
    horizon = hold + speed / max(robot.max_accel, 1e-9) + buffer
    n = max(math.ceil(horizon / step), 1)
    times = np.linspace(0.0, horizon, n + 1)
    p = _motion(robot, state, cmd, dt, hold, times)                        # (n, 2)
    centres = moving.xy[None, :, :] + times[:, None, None] * moving.v[None, :, :]
    radii = moving.radius[None, :] + times[:, None] * moving.growth[None, :]
    # between two samples both may move half a step's travel
    slack = 0.5 * step * (max(speed, robot.max_speed)
                          + np.hypot(moving.v[:, 0], moving.v[:, 1]) + moving.growth)
    d = np.hypot(p[:, None, 0] - centres[..., 0], p[:, None, 1] - centres[..., 1])
    meet = (d <= radii + robot.radius + margin + slack[None, :]).any(axis=1)
    k = np.flatnonzero(meet)
    return float(times[k[0]]) if len(k) else math.inf


def yield_command(robot: RobotSpec, state: State, cmd: Command, moving: Moving, dt: float,
                  *, hold: float = 1.0, margin: float = 0.05,
                  buffer: float = 1.0) -> YieldCheck:
    """``cmd`` if it is safe against ``moving`` (see the module notes), else the brake.

    Examples
    --------
    A disc coming from the left to cross 1 m ahead, just when the robot gets there:

    >>> robot = RobotSpec(radius=0.2, max_speed=0.5, max_accel=1.0)
    >>> st = State(0.0, 0.0, 0.0, 0.5)
    >>> crossing = Moving(0.0, np.array([1]), np.array([[1.0, 1.0]]),
    ...                   np.array([[0.0, -0.5]]), np.array([0.3]), np.array([0.0]))
    >>> out = yield_command(robot, st, Command(v=0.5), crossing, 0.1)
    >>> out.yielded, out.command.v
    (True, 0.0)
    >>> yield_command(robot, st, Command(v=0.5), Moving.empty(), 0.1).yielded
    False
    """
    t_cmd = first_meeting(robot, state, cmd, moving, dt, hold=hold, margin=margin,
                          buffer=buffer)
    if math.isinf(t_cmd):
        return YieldCheck(cmd, False, t_cmd)
    brake = (Command(vx=0.0, vy=0.0, flag=cmd.flag, note=cmd.note) if robot.holonomic
             else Command(v=0.0, omega=cmd.omega, flag=cmd.flag, note=cmd.note))
    t_brake = first_meeting(robot, state, brake, moving, dt, hold=hold, margin=margin,
                            buffer=buffer)
    if t_brake > t_cmd:
        return YieldCheck(brake, True, t_brake)
    return YieldCheck(cmd, False, t_cmd)
