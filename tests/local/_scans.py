"""Observations built from chosen obstacle points, for the controllers' unit tests."""

from __future__ import annotations

import math

import numpy as np

from navlab.core.grid import GridMap
from navlab.local.base import Observation
from navlab.perception.known_map import KnownMap
from navlab.robot.model import State
from navlab.robot.scan import Scan


def observation(points, state: State, goal=(9.0, 5.0), max_range: float = 4.0,
                size=(10.0, 10.0), res: float = 0.1) -> Observation:
    """An observation whose scan returns exactly ``points`` (world, metres)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    dx, dy = pts[:, 0] - state.x, pts[:, 1] - state.y
    ang = np.arctan2(dy, dx) - state.theta
    ang = (ang + math.pi) % (2 * math.pi) - math.pi
    scan = Scan((state.x, state.y), state.theta, ang, np.hypot(dx, dy), max_range)
    grid = GridMap.from_occupancy(np.zeros((round(size[1] / res), round(size[0] / res)), bool),
                                  resolution=res)
    return Observation(0.0, state, scan, False, KnownMap(grid), goal, None, 0, 0.1)


def arc(cx: float, cy: float, r: float, a0: float, a1: float, step: float = 0.02):
    """Points every ``step`` metres on a circle's arc from angle a0 to a1 (rad)."""
    n = max(int(abs(a1 - a0) * r / step), 2)
    a = np.linspace(a0, a1, n)
    return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])


def segment(x0: float, y0: float, x1: float, y1: float, step: float = 0.02):
    """Points every ``step`` metres along a segment."""
    n = max(int(math.hypot(x1 - x0, y1 - y0) / step), 2)
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack([x0 + t * (x1 - x0), y0 + t * (y1 - y0)])
