r"""The terms of the DWA objectives, one function each (DWB's habit: each testable alone).

Every critic maps the evaluated candidates to a score in ``[0, 1]`` (higher is
better); an objective is a weighted sum of critics over the admissible candidates.

Classic objective (Fox, Burgard and Thrun 1997)::

    G(v, omega) = alpha * heading + beta * clearance + gamma * velocity

Global objective (Brock and Khatib 1999, "High-speed navigation using the global
dynamic window approach")::

    NF(v, omega) = alpha * vel + beta * nf + gamma * delta_nf + delta * goal

with ``nf`` the navigation function: the cost-to-go (metres) from the goal over the
robot's known map, its obstacles grown by the robot's radius (Dijkstra on the grid,
free of local minima). Here ``nf`` scores how well the trajectory's final heading
follows the navigation function's descent direction, ``delta_nf`` how far the
trajectory descends it (its progress), and ``goal`` whether it passes through the goal.

Each critic is a small compiled function of one candidate's numbers (callable from
Python too); :func:`navlab.local.dwa._kernels.score_window` applies them to the whole
window in one compiled loop.
"""

from __future__ import annotations

import math
from typing import Any

from navlab.core.jit import njit
from navlab.robot.model import wrap_angle

__all__ = [
    "clearance",
    "goal_reached",
    "heading",
    "heading_along",
    "moving_clearance",
    "nf_alignment",
    "nf_progress",
    "preferred_speed",
    "velocity",
]

_C: dict[str, Any] = {"cache": True, "nogil": True}


@njit(**_C)
def _wrap(a: float) -> float:  # pragma: no cover - compiled
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(**_C)
def heading(px: float, py: float, direction: float, tx: float,
            ty: float) -> float:  # pragma: no cover - compiled
    """``1 - |angle between the direction of motion at (px, py) and the target| / pi``.

    Examples
    --------
    >>> heading(0.0, 0.0, 0.0, 1.0, 0.0), heading(0.0, 0.0, math.pi, 1.0, 0.0)
    (1.0, 0.0)
    """
    return 1.0 - abs(_wrap(math.atan2(ty - py, tx - px) - direction)) / math.pi


@njit(**_C)
def heading_along(px: float, py: float, ux: float, uy: float, tx: float,
                  ty: float) -> float:  # pragma: no cover - compiled
    """:func:`heading` with the direction of motion given as a unit vector ``(ux, uy)``.

    The angle to the target is ``atan2(u x t, u . t)``, already in ``[-pi, pi]``: one
    arctangent, no wrapping (the window scores hundreds of candidates a step).

    Examples
    --------
    >>> heading_along(0.0, 0.0, 1.0, 0.0, 0.0, 1.0), heading_along(0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
    (0.5, 0.0)
    """
    dx = tx - px
    dy = ty - py
    return 1.0 - abs(math.atan2(ux * dy - uy * dx, ux * dx + uy * dy)) / math.pi


@njit(**_C)
def clearance(dist: float, cap: float) -> float:  # pragma: no cover - compiled
    """``min(dist, cap) / cap``: the distance to the first obstacle on the curve, scaled.

    Examples
    --------
    >>> clearance(0.5, 1.0), clearance(math.inf, 1.0)
    (0.5, 1.0)
    """
    return min(dist, cap) / cap


@njit(**_C)
def moving_clearance(gap: float, cap: float) -> float:  # pragma: no cover - compiled
    """``gap / cap`` clipped to ``[-1, 1]``: the space-time margin to the moving obstacles.

    ``gap`` is the least, over the held curve, of the distance between the robot's disc
    and each moving obstacle's predicted disc at the same instant (0 if they touch); a
    curve that touches one at ``t`` within the horizon ``T`` has the negative margin
    ``-cap (1 - t / T)`` instead (:func:`~navlab.local.dwa._kernels.moving_margins`):
    the sooner the contact, the worse, so that among curves that all meet a person the
    later meeting (slower, or turned away) ranks higher. The objectives count its
    shortfall, ``weight * (moving_clearance - 1)``: nothing when no mover comes within
    ``cap``, and a gap that every candidate has alike changes no ranking.

    Examples
    --------
    >>> moving_clearance(0.75, 1.5), moving_clearance(0.0, 1.5), moving_clearance(2.0, 1.5)
    (0.5, 0.0, 1.0)
    >>> moving_clearance(-0.75, 1.5), moving_clearance(-2.0, 1.5)
    (-0.5, -1.0)
    """
    return min(max(gap, -cap), cap) / cap


def preferred_speed(max_speed: float, goal_distance: float, max_accel: float) -> float:
    """The fastest speed from which the robot can still stop at the goal (capped).

    Examples
    --------
    >>> preferred_speed(0.5, 10.0, 1.0), round(preferred_speed(0.5, 0.02, 1.0), 3)
    (0.5, 0.2)
    """
    return min(max_speed, math.sqrt(2.0 * max_accel * max(goal_distance, 0.0)))


def turning_speed(x: float, y: float, theta: float, tx: float, ty: float,
                  max_omega: float) -> float:
    """The fastest speed at which a unicycle can still turn onto an arc through the target.

    The arc from the pose through ``(tx, ty)`` has radius ``d / (2 sin|e|)`` (``d`` the
    distance, ``e`` the bearing error); at most ``max_omega`` of turn, the speed is at
    most ``max_omega`` times that radius. A target abeam or behind (``|e| >= pi/2``)
    asks for a stop and a turn first. The DWA applies it to the carrot of a global
    path: without it a robot that overshoots a corner can circle the carrot for ever
    (at full speed the window's heading critic barely changes between the turns it
    allows, and the velocity critic then picks the fastest, which keeps the circle).

    Examples
    --------
    >>> turning_speed(0, 0, 0, 1, 0, 1.0) == math.inf, turning_speed(0, 0, 0, -1, 0, 1.0)
    (True, 0.0)
    >>> round(turning_speed(0, 0, 0, 1, 1, 1.0), 3)   # 45 degrees off, 1.41 m: r = 1 m
    1.0
    """
    d = math.hypot(tx - x, ty - y)
    e = abs(wrap_angle(math.atan2(ty - y, tx - x) - theta))
    if e >= 0.5 * math.pi:
        return 0.0
    s = math.sin(e)
    return math.inf if s < 1e-12 else max_omega * d / (2.0 * s)


@njit(**_C)
def velocity(speed: float, max_speed: float, want: float) -> float:  # pragma: no cover
    """Speed as a share of ``max_speed``; near the goal, closeness to the speed that stops there.

    Far from the goal (``want == max_speed``) this is ``|speed| / max_speed``, Fox et
    al.'s term. Within braking distance of the goal the preferred speed ``want`` is
    :func:`preferred_speed`, and the score falls with the difference (so the robot
    arrives instead of circling the goal).

    Examples
    --------
    >>> velocity(0.25, 0.5, 0.5), velocity(0.5, 0.5, 0.1)
    (0.5, 0.19999999999999996)
    """
    if want >= max_speed:
        return abs(speed) / max_speed
    return 1.0 - min(abs(abs(speed) - want) / max_speed, 1.0)


@njit(**_C)
def nf_progress(nf_start: float, nf_end: float, scale: float) -> float:  # pragma: no cover
    """How far the trajectory descends the navigation function, ``(drop / scale + 1) / 2``.

    ``scale`` is the largest possible drop (``max_speed * horizon``); an end point where
    the function is infinite (inside an obstacle, or cut off from the goal) scores 0.

    Examples
    --------
    >>> [nf_progress(5.0, e, 1.0) for e in (4.0, 5.0, 6.0, math.inf)]
    [1.0, 0.5, 0.0, 0.0]
    """
    if not math.isfinite(nf_end):
        return 0.0
    drop = (nf_start - nf_end) / scale if math.isfinite(nf_start) else 0.0
    return (min(max(drop, -1.0), 1.0) + 1.0) / 2.0


@njit(**_C)
def nf_alignment(direction: float, descent: float) -> float:  # pragma: no cover - compiled
    """``(1 + cos(angle between the direction of motion and the descent direction)) / 2``.

    ``descent`` is the navigation function's direction of steepest descent at the
    trajectory's end (``nan`` where it is flat or undefined: the score is then 0.5).

    Examples
    --------
    >>> nf_alignment(0.0, 0.0), round(nf_alignment(0.0, math.pi), 12), nf_alignment(0.0, math.nan)
    (1.0, 0.0, 0.5)
    """
    if not math.isfinite(descent):
        return 0.5
    return (1.0 + math.cos(direction - descent)) / 2.0


@njit(**_C)
def goal_reached(goal_min: float, tolerance: float) -> float:  # pragma: no cover - compiled
    """1 where the trajectory passes within ``tolerance`` of the goal, else 0.

    Examples
    --------
    >>> goal_reached(0.05, 0.1), goal_reached(0.3, 0.1)
    (1.0, 0.0)
    """
    return 1.0 if goal_min <= tolerance else 0.0
