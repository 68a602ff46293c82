r"""The dynamic window: the velocities reachable in one control period, sampled.

Fox, Burgard and Thrun (1997) search the space of velocities ``(v, omega)``:

* ``V_s``: every velocity the robot can have (its limits);
* ``V_d``: the *dynamic window*, the velocities reachable from the current one within
  one period ``dt`` at the acceleration limits;
* ``V_a``: the *admissible* velocities, those after which the robot can still stop
  before the nearest obstacle on its curve (:func:`admissible`).

The search space is ``V_r = V_s ∩ V_a ∩ V_d``. This module samples ``V_s ∩ V_d`` on a
grid (the window's corners included) and adds the braking command, so that a robot
that could stop at the last step can always stop at this one.

For a holonomic robot the window is the disc of velocity vectors within
``max_accel * dt`` of the current one, inside the speed limit; it is sampled on a
polar grid.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navlab.local.dwa._kernels import window_grid
from navlab.robot.model import RobotSpec, State

__all__ = ["Window", "admissible", "brake", "candidates", "dynamic_window", "stopping_distances"]


class Window(NamedTuple):
    """``V_s ∩ V_d`` of a differential drive: ``v_lo <= v <= v_hi``, ``w_lo <= omega <= w_hi``."""

    v_lo: float
    v_hi: float
    w_lo: float
    w_hi: float


def dynamic_window(robot: RobotSpec, state: State, dt: float) -> Window:
    """The velocities reachable within ``dt`` and within the limits.

    Examples
    --------
    >>> from navlab.robot.model import RobotSpec, State
    >>> dynamic_window(RobotSpec(max_accel=1.0, max_alpha=2.0), State(0, 0, 0, v=0.3), 0.1)
    Window(v_lo=0.2, v_hi=0.4, w_lo=-0.2, w_hi=0.2)
    """
    v_lo = max(robot.min_speed, state.v - robot.max_accel * dt)
    v_hi = min(robot.max_speed, state.v + robot.max_accel * dt)
    w_lo = max(-robot.max_omega, state.omega - robot.max_alpha * dt)
    w_hi = min(robot.max_omega, state.omega + robot.max_alpha * dt)
    return Window(round(v_lo, 12), round(max(v_hi, v_lo), 12), round(w_lo, 12),
                  round(max(w_hi, w_lo), 12))


def brake(robot: RobotSpec, state: State, dt: float) -> tuple[float, float]:
    """The braking command: speed and turn rate cut in proportion (the curve is kept).

    Both fall at their limits' pace as far as the slower of the two allows, so the
    robot stays on its current circle and stops after
    :meth:`RobotSpec.stopping_distance`.
    """
    ts = max(abs(state.v) / robot.max_accel, abs(state.omega) / robot.max_alpha)
    if ts <= dt:
        return 0.0, 0.0
    k = 1.0 - dt / ts
    return state.v * k, state.omega * k


def candidates(robot: RobotSpec, state: State, dt: float, v_samples: int,
               w_samples: int) -> NDArray[np.float64]:
    """Sample the window: rows ``(v, omega, 0)`` (diff-drive) or ``(vx, vy, 0)`` (holonomic).

    The last row is the braking command. A differential drive's grid is
    ``v_samples x w_samples`` over the window with its corners, plus ``omega = 0``
    when the window contains it (driving straight is always a candidate).
    """
    if robot.holonomic:
        cap = robot.max_accel * dt
        rad = np.linspace(0.0, cap, v_samples)
        ang = 2.0 * math.pi * np.arange(w_samples) / w_samples
        vx = (state.vx + rad[:, None] * np.cos(ang)[None, :]).ravel()
        vy = (state.vy + rad[:, None] * np.sin(ang)[None, :]).ravel()
        sp = np.hypot(vx, vy)
        over = sp > robot.max_speed
        vx[over] *= robot.max_speed / sp[over]
        vy[over] *= robot.max_speed / sp[over]
        s = math.hypot(state.vx, state.vy)
        k = max(0.0, 1.0 - cap / s) if s > 0 else 0.0
        rows = np.column_stack([np.append(vx, state.vx * k), np.append(vy, state.vy * k),
                                np.zeros(vx.size + 1)])
        return rows
    win = dynamic_window(robot, state, dt)
    b = brake(robot, state, dt)
    return window_grid(win.v_lo, win.v_hi, win.w_lo, win.w_hi, int(v_samples), int(w_samples),
                       b[0], b[1])


def stopping_distances(robot: RobotSpec, speed: NDArray[np.float64],
                       omega: NDArray[np.float64]) -> NDArray[np.float64]:
    """:meth:`RobotSpec.stopping_distance` for arrays of speeds and turn rates."""
    ts = np.maximum(np.abs(speed) / robot.max_accel, np.abs(omega) / robot.max_alpha)
    return 0.5 * np.abs(speed) * ts


def admissible(robot: RobotSpec, dist: NDArray[np.float64], speed: NDArray[np.float64],
               omega: NDArray[np.float64], dt: float) -> NDArray[np.bool_]:
    """``V_a``: the robot can hold the velocity for ``dt`` and then stop before ``dist``.

    A velocity is admissible when ``|v| dt + stopping_distance(v, omega) <= dist``, the
    distance along its curve to the first obstacle (Fox et al. ask
    ``v <= sqrt(2 dist a)``; this adds the period during which the command is held
    before the next one can brake, and the turn-rate limit, which can make braking
    along the same curve slower). Turning on the spot is always admissible.
    """
    need = np.abs(speed) * dt + stopping_distances(robot, speed, omega)
    return (np.abs(speed) == 0.0) | (need <= dist)
