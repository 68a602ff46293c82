r"""The world the robot drives in: the true map, what the known map lacks, what moves.

A :class:`World` holds

* the **known map**: the :class:`~navlab.core.grid.GridMap` given to the robot and its
  planners (a map file), in metres (it needs a resolution; origin yaw 0);
* the **true map**: the known map with the scenario's *additions* (obstacles the map
  does not show: a box, a disc, a closed door, cells) and *removals* (obstacles the
  map shows that are not there) rasterised onto its cells. A shape blocks (or frees)
  every cell whose square it overlaps with positive area;
* **moving obstacles**: discs that move at constant velocity, or along waypoints
  (looping, bouncing back and forth, or stopping at the end). Their positions are
  closed-form functions of time, so a run is a pure function of its scenario and seed.

Collisions are exact: :meth:`World.first_contact` finds when the robot's disc, driving
its arc or line over a control period, first overlaps a true obstacle square
(closed-form, :func:`navlab.geometry.sweep.first_contact`) or a moving disc
(conservative advancement to 1e-9 m, :func:`navlab.geometry.sweep.first_contact_discs`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.frame import Frame
from navlab.geometry.sweep import TOL as _SWEEP_TOL
from navlab.geometry.sweep import (
    _first_contact,
    _first_contact_discs,
    _obstacle_distance,
)
from navlab.sim.agents import MODES as _MODES
from navlab.sim.agents import ReactiveDisc, TracedDisc

__all__ = ["MODES", "Contact", "MovingDisc", "Shape", "World", "rasterize"]

#: How a waypoint-following obstacle continues at its last waypoint.
MODES = _MODES   # at the last waypoint: round again, back the way it came, or stay


# --------------------------------------------------------------------- shapes
@dataclass(frozen=True)
class Shape:
    """A static obstacle (or clearing) in metres, or a list of cells.

    ``kind`` is ``"box"`` (``data = (x0, y0, x1, y1)``, two opposite corners),
    ``"disc"`` (``data = (cx, cy, radius)``) or ``"cells"`` (``data`` = flat
    ``(x, y, x, y, ...)`` cells).
    """

    kind: str
    data: tuple[float, ...]

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` in metres (boxes and discs)."""
        if self.kind == "box":
            x0, y0, x1, y1 = self.data
            return min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)
        cx, cy, r = self.data
        return cx - r, cy - r, cx + r, cy + r


def rasterize(shape: Shape, grid: GridMap) -> NDArray[np.bool_]:
    """The cells ``[row, col]`` whose square the shape overlaps with positive area.

    Examples
    --------
    >>> g = GridMap.from_occupancy(np.zeros((4, 4), bool), resolution=1.0)
    >>> rasterize(Shape("box", (1.0, 1.0, 2.5, 2.0)), g).astype(int).tolist()
    [[0, 0, 0, 0], [0, 0, 0, 0], [0, 1, 1, 0], [0, 0, 0, 0]]
    >>> rasterize(Shape("disc", (2.0, 2.0, 0.5)), g).astype(int).tolist()
    [[0, 0, 0, 0], [0, 1, 1, 0], [0, 1, 1, 0], [0, 0, 0, 0]]
    """
    f = Frame(grid)
    out = np.zeros(grid.shape, dtype=bool)
    if shape.kind == "cells":
        d = shape.data
        for k in range(0, len(d), 2):
            x, y = int(d[k]), int(d[k + 1])
            if not grid.in_bounds((x, y)):
                raise InvalidOption(f"cell {x},{y} is outside the {grid.width}x{grid.height} map")
            out[y, x] = True
        return out
    cols = f.ox + np.arange(grid.width) * f.res              # left edges
    rows_bottom = f.oy + (grid.height - 1 - np.arange(grid.height)) * f.res
    x_lo, x_hi = cols[None, :], cols[None, :] + f.res
    y_lo, y_hi = rows_bottom[:, None], rows_bottom[:, None] + f.res
    if shape.kind == "box":
        bx0, by0, bx1, by1 = shape.bounds()
        return ((np.minimum(x_hi, bx1) - np.maximum(x_lo, bx0) > 1e-12)
                & (np.minimum(y_hi, by1) - np.maximum(y_lo, by0) > 1e-12))
    cx, cy, r = shape.data
    dx = np.maximum(np.maximum(x_lo - cx, cx - x_hi), 0.0)
    dy = np.maximum(np.maximum(y_lo - cy, cy - y_hi), 0.0)
    return dx * dx + dy * dy < r * r - 1e-12


# ----------------------------------------------------------- moving obstacles
@dataclass(frozen=True)
class MovingDisc:
    """A disc that moves on a closed-form schedule.

    Parameters
    ----------
    radius : float
        Metres.
    waypoints : sequence of (x, y)
        Metres. One point with ``velocity``: constant velocity from there. Two or more
        with ``speed``: along them, then ``mode``.
    speed : float
        m/s along the waypoints.
    velocity : (vx, vy), optional
        m/s, constant (then ``waypoints`` is the start alone).
    mode : {"loop", "bounce", "stop"}
        At the last waypoint: back to the first and round again, back the way it
        came, or stay.
    start_time : float
        Seconds spent waiting at the first waypoint before moving.

    Examples
    --------
    >>> d = MovingDisc(0.2, ((0, 0), (2, 0)), speed=1.0, mode="bounce")
    >>> [d.position(t).tolist() for t in (0.5, 2.5, 4.0)]
    [[0.5, 0.0], [1.5, 0.0], [0.0, 0.0]]
    """

    radius: float
    waypoints: tuple[tuple[float, float], ...]
    speed: float = 0.0
    velocity: tuple[float, float] | None = None
    mode: str = "loop"
    start_time: float = 0.0
    _route: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _cum: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pts = np.asarray(self.waypoints, dtype=np.float64).reshape(-1, 2)
        if self.mode not in MODES:
            raise InvalidOption(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if self.velocity is None and len(pts) < 2 and self.speed != 0:
            raise InvalidOption("a moving disc needs a velocity, or two waypoints and a speed")
        route = np.vstack([pts, pts[:1]]) if (self.mode == "loop" and len(pts) > 2) else pts
        seg = np.hypot(*np.diff(route, axis=0).T) if len(route) > 1 else np.zeros(0)
        object.__setattr__(self, "_route", route)
        object.__setattr__(self, "_cum", np.concatenate([[0.0], np.cumsum(seg)]))

    @property
    def max_speed(self) -> float:
        """The largest speed it ever has, m/s."""
        if self.velocity is not None:
            return math.hypot(*self.velocity)
        return abs(self.speed)

    def _arc(self, t: float) -> tuple[float, int]:
        """Distance travelled along the route at ``t`` and the direction (+1, -1, 0)."""
        total = float(self._cum[-1])
        s = max(0.0, t - self.start_time) * self.speed
        if total <= 0.0 or self.speed == 0.0:
            return 0.0, 0
        if self.mode == "loop":
            return s % total, 1
        if self.mode == "stop":
            return (s, 1) if s < total else (total, 0)
        s = s % (2.0 * total)
        return (s, 1) if s < total else (2.0 * total - s, -1)

    def _at(self, s: float) -> NDArray[np.float64]:
        k = int(np.searchsorted(self._cum, s, side="right")) - 1
        k = min(max(k, 0), len(self._route) - 2)
        seg = self._cum[k + 1] - self._cum[k]
        u = 0.0 if seg <= 0 else (s - self._cum[k]) / seg
        return self._route[k] + u * (self._route[k + 1] - self._route[k])

    def position(self, t: float) -> NDArray[np.float64]:
        """Centre at time ``t`` (s), metres."""
        if self.velocity is not None:
            dt = max(0.0, t - self.start_time)
            return np.asarray(self.waypoints[0], dtype=np.float64) + dt * np.asarray(
                self.velocity, dtype=np.float64)
        if len(self._route) < 2:
            return self._route[0].copy()
        return self._at(self._arc(t)[0])

    def pieces(self, t0: float, t1: float) -> list[tuple[float, float, float, float, float, float]]:
        """The motion over ``[t0, t1]`` as linear pieces ``(ta, tb, qx, qy, ux, uy)``."""
        out: list[tuple[float, float, float, float, float, float]] = []
        t = t0
        while t < t1 - 1e-12 and len(out) < 10000:
            q = self.position(t)
            if self.velocity is not None:
                if t < self.start_time:
                    tb = min(t1, self.start_time)
                    out.append((t, tb, q[0], q[1], 0.0, 0.0))
                    t = tb
                    continue
                out.append((t, t1, q[0], q[1], self.velocity[0], self.velocity[1]))
                break
            if t < self.start_time or len(self._route) < 2 or self.speed == 0:
                tb = min(t1, self.start_time) if t < self.start_time else t1
                out.append((t, tb, q[0], q[1], 0.0, 0.0))
                t = tb
                continue
            s, direction = self._arc(t)
            if direction == 0:
                out.append((t, t1, q[0], q[1], 0.0, 0.0))
                break
            k = int(np.searchsorted(self._cum, s, side="right")) - 1
            k = min(max(k, 0), len(self._route) - 2)
            if direction < 0 and s - self._cum[k] <= 1e-12 and k > 0:
                k -= 1
            a, b = self._route[k], self._route[k + 1]
            seg = float(self._cum[k + 1] - self._cum[k])
            unit = (b - a) / seg if seg > 0 else np.zeros(2)
            left = (self._cum[k + 1] - s) if direction > 0 else (s - self._cum[k])
            tb = min(t1, t + max(float(left), 0.0) / self.speed)
            if tb <= t:  # exactly at a vertex: step past it
                tb = min(t1, t + 1e-9)
            u = direction * self.speed * unit
            out.append((t, tb, q[0], q[1], float(u[0]), float(u[1])))
            t = tb
        return out


class Contact(NamedTuple):
    """The first overlap along a motion.

    Attributes
    ----------
    t : float
        Seconds after the start of the motion.
    kind : str
        ``"static"`` (an obstacle square, or the map edge) or ``"moving"``.
    where : tuple
        The cell ``(x, y)`` for a static contact, ``(index,)`` of the moving obstacle.
    """

    t: float
    kind: str
    where: tuple[int, ...]


class World:
    """The truth the robot drives in (see the module notes).

    Parameters
    ----------
    known : GridMap
        The map given to the robot (with a resolution, origin yaw 0).
    add, remove : sequence of Shape
        Obstacles the known map lacks, and obstacles it shows that are not there.
    moving : sequence of MovingDisc
    edge_is_wall : bool, default True
        Whether the robot may leave the map (it may not by default).

    Examples
    --------
    >>> known = GridMap.from_occupancy(np.zeros((20, 40), bool), resolution=0.1)
    >>> w = World(known, add=[Shape("box", (2.0, 0.0, 2.2, 2.0))])
    >>> int(w.true.occupancy.sum()), int(known.occupancy.sum())
    (40, 0)
    """

    def __init__(self, known: GridMap, *, add: Sequence[Shape] = (),
                 remove: Sequence[Shape] = (), moving: Sequence[MovingDisc | TracedDisc] = (),
                 edge_is_wall: bool = True) -> None:
        self.frame = Frame(known)
        self.known = known
        occ = known.occupancy.copy()
        for s in remove:
            occ &= ~rasterize(s, known)
        for s in add:
            occ |= rasterize(s, known)
        self.true = known.replace(occupancy=occ, name=f"{known.name} (true)".strip())
        self.add = tuple(add)
        self.remove = tuple(remove)
        # people who react walk their own copy in each world (a run starts them afresh)
        self.moving = tuple(m.fresh() if isinstance(m, ReactiveDisc) else m for m in moving)
        self.edge_is_wall = bool(edge_is_wall)
        self._blocked = np.ascontiguousarray(self.true.occupancy)
        self._nearest: tuple[Any, NDArray[np.int64]] | None = None

    @property
    def resolution(self) -> float:
        """Metres per cell."""
        return self.frame.res

    def set_cells(self, cells: ArrayLike, blocked: bool | ArrayLike) -> int:
        """Change the truth while the robot drives (an obstacle put down, a door opened).

        ``cells`` are ``(x, y)``; the known map is not told (the robot must sense it).
        Returns how many cells changed. Cells off the map raise ``InvalidOption``.
        """
        c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        b = np.broadcast_to(np.asarray(blocked, dtype=bool), (len(c),))
        h, w = self._blocked.shape
        off = (c[:, 0] < 0) | (c[:, 1] < 0) | (c[:, 0] >= w) | (c[:, 1] >= h)
        if off.any():
            x, y = c[np.flatnonzero(off)[0]]
            raise InvalidOption(f"cell {x},{y} is outside the {w}x{h} map")
        occ = self._blocked.copy()
        occ[c[:, 1], c[:, 0]] = b  # a cell listed twice takes its last value
        changed = int((occ != self._blocked).sum())
        if changed:
            self.true = self.true.replace(occupancy=occ)
            self._blocked = np.ascontiguousarray(self.true.occupancy)
        return changed

    def moving_state(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Centres ``(k, 2)`` (m) and radii ``(k,)`` of the moving obstacles at ``t``."""
        if not self.moving:
            return np.zeros((0, 2)), np.zeros(0)
        return (np.array([m.position(t) for m in self.moving]),
                np.array([m.radius for m in self.moving]))

    def moving_truth(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                              NDArray[np.float64]]:
        """Centres ``(k, 2)`` (m), velocities ``(k, 2)`` (m/s) and radii ``(k,)`` at ``t``.

        The velocity is the one the obstacle has just after ``t`` (a waypoint route's
        current piece), for the oracle predictor.
        """
        if not self.moving:
            return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
        xy = np.array([m.position(t) for m in self.moving])
        v = np.zeros((len(self.moving), 2))
        for k, m in enumerate(self.moving):
            if isinstance(m, TracedDisc):        # people who react, other robots
                v[k] = m.velocity_at(t)
                continue
            p = m.pieces(t, t + 1e-3)
            if p:
                v[k] = p[0][4], p[0][5]
        return xy, v, np.array([m.radius for m in self.moving])

    @property
    def reactive(self) -> bool:
        """Whether any moving obstacle reacts (:mod:`navlab.sim.agents`)."""
        return any(isinstance(m, ReactiveDisc) for m in self.moving)

    def nearest_wall(self, x: float, y: float, reach: float) -> tuple[float, float, float] | None:
        """The nearest point of a true obstacle to ``(x, y)``: ``(wx, wy, d)``, metres.

        An obstacle square, or the map's edge when it is a wall; ``None`` beyond ``reach``.
        From the Euclidean distance transform of the true map (the nearest obstacle cells
        of the cell of ``(x, y)`` and of its eight neighbours), then the nearest point of
        those cells' squares.
        """
        from scipy import ndimage

        if self._nearest is None or self._nearest[0] is not self._blocked:
            occ = self._blocked
            if self.edge_is_wall:
                occ = np.pad(occ, 1, constant_values=True)
            if not occ.any():
                self._nearest = (self._blocked, np.zeros((0,), np.int64))
            else:
                _d, idx = ndimage.distance_transform_edt(~occ, return_indices=True)
                self._nearest = (self._blocked, idx)
        idx = self._nearest[1]
        if idx.size == 0:
            return None
        f = self.frame
        ci, cj = f.cell_of(x, y)
        h, w = self._blocked.shape
        pad = 1 if self.edge_is_wall else 0
        ci = min(max(ci, -pad), w - 1 + pad)
        cj = min(max(cj, -pad), h - 1 + pad)
        hp, wp = idx.shape[1:]
        best = (math.inf, 0.0, 0.0)
        # the nearest obstacle cells of this cell and its neighbours: the point's nearest
        # square is among them; the nearest point of each square, exactly
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                a, b = cj + pad + dj, ci + pad + di
                if not (0 <= a < hp and 0 <= b < wp):
                    continue
                j, i = int(idx[0, a, b]) - pad, int(idx[1, a, b]) - pad
                x0 = f.ox + i * f.res                 # the square of cell (i, j), metres
                y0 = f.oy + (h - 1 - j) * f.res
                wx = min(max(x, x0), x0 + f.res)
                wy = min(max(y, y0), y0 + f.res)
                d = math.hypot(x - wx, y - wy)
                if d < best[0]:
                    best = (d, wx, wy)
        d, wx, wy = best
        return (wx, wy, d) if d <= reach else None

    def step_reactive(self, t: float, dt: float,
                      robots: Sequence[tuple[float, float, float, float, float]]) -> None:
        """Let every reacting moving obstacle decide its velocity for ``[t, t + dt]``.

        ``robots``: ``(x, y, vx, vy, radius)`` of each robot at ``t``. Each reactive disc
        sees the robots (not as reciprocal: an ``orca`` person takes all the avoidance
        of a robot on itself), the other moving discs (the reactive ones as reciprocal)
        and its nearest wall, all as they are at ``t`` (they decide together).
        """
        if not self.reactive:
            return
        state = []
        for m in self.moving:
            q = m.position(t)
            if isinstance(m, TracedDisc):
                vx, vy = m.velocity_at(t)
            else:
                p = m.pieces(t, t + 1e-3)
                vx, vy = (p[0][4], p[0][5]) if p else (0.0, 0.0)
            state.append((float(q[0]), float(q[1]), vx, vy, m.radius,
                          isinstance(m, ReactiveDisc)))
        # a person does not count on a robot to take its half (ORCA's share: all of it)
        others = [(float(x), float(y), float(vx), float(vy), float(r), False)
                  for x, y, vx, vy, r in robots]
        for k, m in enumerate(self.moving):
            if not isinstance(m, ReactiveDisc):
                continue
            x, y = state[k][0], state[k][1]
            m.step(t, dt, others + state[:k] + state[k + 1:],
                   self.nearest_wall(x, y, float(m.params["reach"])))

    def first_contact(self, x: float, y: float, heading: float, speed: float, turn: float,
                      duration: float, radius: float, t0: float) -> Contact | None:
        """The robot's first overlap with anything true, moving from time ``t0``.

        The centre starts at ``(x, y)`` (m) and moves with ``speed`` (m/s) and ``turn``
        (rad/s) from ``heading`` for ``duration`` seconds (see
        :mod:`navlab.geometry.sweep`); ``None`` when the motion is free.
        """
        f = self.frame
        cx, cy = f.to_cell((x, y)).tolist()
        ts, i, j = _first_contact(self._blocked, cx, cy, -heading, speed / f.res, -turn,
                                  duration, radius / f.res, self.edge_is_wall, _SWEEP_TOL)
        best: Contact | None = Contact(float(ts), "static", (int(i), int(j))) if ts >= 0 else None
        if self.moving:
            rows = [(k, ta - t0, tb - t0, qx, qy, ux, uy, m.radius)
                    for k, m in enumerate(self.moving)
                    for ta, tb, qx, qy, ux, uy in m.pieces(t0, t0 + duration)]
            if rows:
                tm, k = _first_contact_discs(x, y, heading, speed, turn, duration, radius,
                                             np.asarray(rows, dtype=np.float64), _SWEEP_TOL)
                if tm >= 0 and (best is None or tm < best.t):
                    best = Contact(float(tm), "moving", (int(k),))
        return best

    def clearance(self, x: float, y: float, t: float, reach: float) -> float:
        """Distance (m) from a point to the nearest true obstacle (``inf`` beyond ``reach``).

        The nearest obstacle square (or the map edge, when it is a wall) or moving
        disc's edge, at time ``t``.
        """
        f = self.frame
        cx, cy = f.to_cell((x, y)).tolist()
        d = _obstacle_distance(self._blocked, cx, cy, reach / f.res, self.edge_is_wall) * f.res
        if self.moving:
            c, r = self.moving_state(t)
            d = min(d, float(np.min(np.hypot(c[:, 0] - x, c[:, 1] - y) - r)))
        return float(d) if d <= reach else math.inf

    def describe(self) -> dict[str, Any]:
        """Counts for reports: added/removed cells and moving obstacles."""
        diff = self.true.occupancy ^ self.known.occupancy
        return {
            "added_cells": int((diff & self.true.occupancy).sum()),
            "removed_cells": int((diff & self.known.occupancy).sum()),
            "moving_obstacles": len(self.moving),
        }
