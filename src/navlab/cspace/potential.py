"""Artificial potential fields (Khatib 1986): the mathematics, once, for planners and controllers.

A robot at ``x`` feels an attractive potential toward the goal and a repulsive one
from the obstacles near it, and descends their sum. This module is that mathematics as
functions over a *clearance source*, so that the same code serves the potential-field
planner (:mod:`navlab.planners.fields.potential`, on a grid map's clearance field) and a
potential-field controller (driving on a range scan, where the obstacles are points in
metres). Units are whatever the positions and the source share: cells for a grid,
metres for a scan.

The API
-------
Clearance sources (anything with ``distance(points) -> (rho, away)``: the distance to
the nearest obstacle and the unit vector pointing from it to each point, which is the
gradient of ``rho``):

``GridClearance(blocked, edge_is_wall=True)``
    The blocked cells of a map (``[row, col]``, continuous cell coordinates, cell
    ``(i, j)`` centred at ``(i, j)``): the exact distance from a point to the nearest
    blocked *square* (the candidates are the nearest squares of the point's cell and
    its eight neighbours, from one Euclidean distance transform).
``PointObstacles(points)``
    Obstacle points (e.g. a scan's end points in the world frame, metres), on scipy's
    k-d tree; ``within(points, rho0)`` lists every obstacle in range, for Khatib's sum
    over obstacles.

Potentials and their gradients (vectorised over points, shape ``(n, 2)``):

``attractive(x, goal, zeta, d_star)`` / ``attractive_gradient(...)``
    Quadratic within ``d_star`` of the goal, conic beyond (Choset et al., *Principles of
    Robot Motion*, 4.1): ``0.5 zeta d^2`` or ``d_star zeta d - 0.5 zeta d_star^2``.
``repulsive(rho, eta, rho0)`` / ``repulsive_gradient(rho, away, eta, rho0)``
    Khatib's FIRAS function: ``0.5 eta (1/rho - 1/rho0)^2`` within the influence
    distance ``rho0``, 0 beyond; gradient ``-eta (1/rho - 1/rho0) / rho^2 * away``.
``PotentialField(goal, source, zeta=1, d_star=10, eta=100, rho0=5, combine, goal_power)``
    The sum: ``value(x)``, ``gradient(x)``, ``force(x)`` (= ``-gradient``). With
    ``combine="sum"`` (point sources) every obstacle within ``rho0`` repels, as in
    Khatib's paper; with ``"nearest"`` (the default) only the nearest one does.
    ``goal_power > 0`` (default 0):
    Ge and Cui's repulsion that fades at the goal (a goal beside an obstacle stays
    the minimum).

Descent and local minima:

``descend(field, start, step=0.5, ...) -> Descent``
    (also ``goal_tolerance=None, max_steps=10000, window=20, valid=None``.) Steps of at
    most ``step`` along the force (normalised gradient descent; the step
    halves when the force turns back on itself, and halves up to 6 more times when
    ``valid(p, q)`` rejects a move). It stops at the goal (``status="goal"``), at a
    local minimum (``"local_minimum"``: the force vanishes, no step is valid, or the
    potential has not fallen below its earlier least value for ``window`` steps), or
    after ``max_steps`` (``"max_steps"``). ``Descent.stall_at`` is where it stalled
    (the point of least potential among the last ``window``), ``Descent.points`` the
    visited points.
``stalled(points, step, window)``
    The local-minimum test on a trajectory, for a controller that takes one step per
    control cycle: whether the last ``window`` points stay within ``step`` of their
    centroid.

A controller uses ``PotentialField(goal_xy, PointObstacles(scan_xy), combine="sum",
...)``, calls ``force(pose_xy)`` each cycle for a heading and speed, and
``stalled(history, ...)`` to report a local minimum.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption

__all__ = [
    "ClearanceSource",
    "Descent",
    "GridClearance",
    "PointObstacles",
    "PotentialField",
    "attractive",
    "attractive_gradient",
    "descend",
    "repulsive",
    "repulsive_gradient",
    "stalled",
]

_TINY = 1e-12


def _pts(x: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64)
    return a.reshape(-1, 2)


# ------------------------------------------------------------------ sources
class ClearanceSource(Protocol):
    """Anything that tells the distance to the nearest obstacle and its gradient."""

    def distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(rho, away)``: distances, shape (n,), and unit vectors away, shape (n, 2)."""
        ...  # pragma: no cover


class GridClearance:
    """The blocked squares of a grid as a clearance source (cell units).

    Parameters
    ----------
    blocked : array_like of bool, shape (H, W), or GridMap
        Blocked cells ``[row, col]``.
    edge_is_wall : bool, default True
        Everything off the map is an obstacle too.

    Examples
    --------
    >>> src = GridClearance(np.array([[0, 0, 0, 1]], bool), edge_is_wall=False)
    >>> rho, away = src.distance([(0.0, 0.0), (2.25, 0.0)])
    >>> rho.tolist(), away.tolist()
    ([2.5, 0.25], [[-1.0, 0.0], [-1.0, 0.0]])
    """

    def __init__(self, blocked: Any, *, edge_is_wall: bool = True):
        from scipy import ndimage

        from navlab.core.grid import GridMap

        occ = blocked.occupancy if isinstance(blocked, GridMap) else np.asarray(blocked, bool)
        if occ.ndim != 2:
            raise InvalidOption(f"blocked cells must be a 2D array, got shape {occ.shape}")
        h, w = occ.shape
        pad = np.ones((h + 2, w + 2), dtype=bool) if edge_is_wall \
            else np.zeros((h + 2, w + 2), dtype=bool)
        pad[1:-1, 1:-1] = occ
        self.shape = (h, w)
        self.empty = not pad.any()
        if self.empty:
            self.feature = np.zeros((2, h + 2, w + 2), dtype=np.int64)
        else:
            _, idx = ndimage.distance_transform_edt(~pad, return_indices=True)
            self.feature = np.asarray(idx, dtype=np.int64)  # nearest blocked (row, col), padded

    def distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Distance to the nearest blocked square (0 inside one) and the unit vector away."""
        p = _pts(points)
        n = len(p)
        if self.empty:
            return np.full(n, np.inf), np.zeros((n, 2))
        h, w = self.shape
        cx = np.clip(np.rint(p[:, 0]).astype(np.int64) + 1, 0, w + 1)
        cy = np.clip(np.rint(p[:, 1]).astype(np.int64) + 1, 0, h + 1)
        best = np.full(n, np.inf)
        vec = np.zeros((n, 2))
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                yy = np.clip(cy + dy, 0, h + 1)
                xx = np.clip(cx + dx, 0, w + 1)
                oy = self.feature[0, yy, xx] - 1.0  # obstacle cell centre, map coordinates
                ox = self.feature[1, yy, xx] - 1.0
                qx = np.clip(p[:, 0], ox - 0.5, ox + 0.5)  # nearest point of its square
                qy = np.clip(p[:, 1], oy - 0.5, oy + 0.5)
                vx, vy = p[:, 0] - qx, p[:, 1] - qy
                d = np.hypot(vx, vy)
                better = d < best
                best = np.where(better, d, best)
                vec[better, 0] = vx[better]
                vec[better, 1] = vy[better]
        norm = np.where(best > _TINY, best, 1.0)
        return best, vec / norm[:, None]


class PointObstacles:
    """Obstacle points (e.g. a range scan's end points, metres) as a clearance source.

    Examples
    --------
    >>> src = PointObstacles([(1.0, 0.0), (0.0, 3.0)])
    >>> rho, away = src.distance([(0.0, 0.0)])
    >>> rho.tolist(), away.tolist()
    ([1.0], [[-1.0, 0.0]])
    >>> [r.tolist() for r, _ in src.within([(0.0, 0.0)], 5.0)]
    [[1.0, 3.0]]
    """

    def __init__(self, points: ArrayLike):
        from scipy.spatial import cKDTree

        self.points = _pts(points).copy()
        self._tree = cKDTree(self.points) if len(self.points) else None

    def distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Distance to the nearest obstacle point and the unit vector away from it."""
        p = _pts(points)
        if self._tree is None:
            return np.full(len(p), np.inf), np.zeros((len(p), 2))
        d, i = self._tree.query(p)
        v = p - self.points[i]
        norm = np.where(d > _TINY, d, 1.0)
        return np.asarray(d, dtype=np.float64), v / norm[:, None]

    def within(self, points: ArrayLike, rho0: float
               ) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """For each point, the distances to and unit vectors from every obstacle within ``rho0``."""
        p = _pts(points)
        out = []
        for q in p:
            if self._tree is None:
                out.append((np.zeros(0), np.zeros((0, 2))))
                continue
            idx = np.asarray(sorted(self._tree.query_ball_point(q, rho0)), dtype=np.int64)
            v = q - self.points[idx]
            d = np.hypot(v[:, 0], v[:, 1]) if len(idx) else np.zeros(0)
            norm = np.where(d > _TINY, d, 1.0)
            out.append((d, v / norm[:, None] if len(idx) else np.zeros((0, 2))))
        return out


# ------------------------------------------------------------------ potentials
def attractive(x: ArrayLike, goal: ArrayLike, zeta: float = 1.0, d_star: float = 10.0
               ) -> NDArray[np.float64]:
    """Attractive potential: quadratic within ``d_star`` of the goal, conic beyond.

    Examples
    --------
    >>> attractive([(3.0, 4.0), (30.0, 40.0)], (0.0, 0.0), zeta=2.0, d_star=10.0).tolist()
    [25.0, 900.0]
    """
    p = _pts(x)
    d = np.hypot(*(p - np.asarray(goal, dtype=np.float64)).T)
    return np.where(d <= d_star, 0.5 * zeta * d * d, d_star * zeta * d - 0.5 * zeta * d_star**2)


def attractive_gradient(x: ArrayLike, goal: ArrayLike, zeta: float = 1.0,
                        d_star: float = 10.0) -> NDArray[np.float64]:
    """Gradient of :func:`attractive`: ``zeta (x - goal)``, capped at ``zeta d_star`` in norm.

    Examples
    --------
    >>> attractive_gradient([(3.0, 4.0), (30.0, 40.0)], (0.0, 0.0), 2.0, 10.0).tolist()
    [[6.0, 8.0], [12.0, 16.0]]
    """
    p = _pts(x)
    v = p - np.asarray(goal, dtype=np.float64)
    d = np.hypot(v[:, 0], v[:, 1])
    scale = np.where(d <= d_star, zeta, d_star * zeta / np.where(d > 0, d, 1.0))
    return v * scale[:, None]


def repulsive(rho: ArrayLike, eta: float = 100.0, rho0: float = 5.0) -> NDArray[np.float64]:
    """Khatib's repulsive potential ``0.5 eta (1/rho - 1/rho0)^2`` within ``rho0``, else 0.

    ``inf`` at ``rho = 0`` (on an obstacle).

    Examples
    --------
    >>> repulsive([1.0, 2.5, 6.0], eta=2.0, rho0=5.0).round(4).tolist()
    [0.64, 0.04, 0.0]
    """
    r = np.asarray(rho, dtype=np.float64)
    with np.errstate(divide="ignore"):
        inv = 1.0 / r
    return np.where(r <= rho0, 0.5 * eta * (inv - 1.0 / rho0) ** 2, 0.0)


def repulsive_gradient(rho: ArrayLike, away: ArrayLike, eta: float = 100.0,
                       rho0: float = 5.0) -> NDArray[np.float64]:
    """Gradient of :func:`repulsive`: ``-eta (1/rho - 1/rho0) / rho^2 * away`` within ``rho0``.

    ``away`` is the gradient of ``rho`` (the unit vector from the obstacle). At
    ``rho = 0`` the gradient is taken at a tiny distance, so it stays finite.

    Examples
    --------
    >>> repulsive_gradient([2.0], [(1.0, 0.0)], eta=4.0, rho0=4.0).tolist()
    [[-0.25, -0.0]]
    """
    r = np.maximum(np.asarray(rho, dtype=np.float64).reshape(-1), 1e-6)
    a = _pts(away)
    mag = np.where(r <= rho0, -eta * (1.0 / r - 1.0 / rho0) / (r * r), 0.0)
    return a * mag[:, None]


@dataclass(frozen=True)
class PotentialField:
    """Attraction to ``goal`` plus repulsion from a clearance source.

    Parameters
    ----------
    goal : (float, float)
    source : ClearanceSource
        :class:`GridClearance`, :class:`PointObstacles`, or anything with ``distance``.
    zeta, d_star : float
        Attractive gain and the distance where the quadratic turns conic.
    eta, rho0 : float
        Repulsive gain and influence distance.
    combine : {"nearest", "sum"}
        Repulsion from the nearest obstacle only, or from every obstacle within ``rho0``
        (needs a source with ``within``, as :class:`PointObstacles` has).
    goal_power : float, default 0
        ``n`` of Ge and Cui's goal-non-reachable-with-obstacles-nearby fix (Ge and Cui,
        "New potential functions for mobile robot path planning", IEEE Trans. Robotics
        and Automation 16(5), 2000): the repulsion is multiplied by ``s^n``, with
        ``s = min(d_goal / rho0, 1)``, so that it vanishes at the goal and the goal is
        the potential's minimum even beside an obstacle (with Khatib's field, ``n = 0``,
        a goal within ``rho0`` of an obstacle is pushed off the minimum). Beyond
        ``rho0`` from the goal the field is Khatib's. The gradient gains
        ``0.5 eta (1/rho - 1/rho0)^2 n s^(n-1) grad s``.

    Examples
    --------
    >>> f = PotentialField((10.0, 0.0), PointObstacles([(5.0, 3.0)]), rho0=2.0)
    >>> (f.force([(0.0, 0.0)]) + 0.0).round(3).tolist()   # obstacle out of range: straight on
    [[10.0, 0.0]]
    """

    goal: tuple[float, float]
    source: Any
    zeta: float = 1.0
    d_star: float = 10.0
    eta: float = 100.0
    rho0: float = 5.0
    combine: str = "nearest"
    goal_power: float = 0.0
    _goal: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("zeta", "d_star", "eta", "rho0"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (
                    math.isfinite(v) and v > 0):
                raise InvalidOption(f"{name} must be a positive number, got {v!r}")
        gp = self.goal_power
        if isinstance(gp, bool) or not isinstance(gp, int | float) or not (
                math.isfinite(gp) and gp >= 0):
            raise InvalidOption(f"goal_power must be a number >= 0, got {gp!r}")
        if self.combine not in ("nearest", "sum"):
            raise InvalidOption(f"unknown combine {self.combine!r}; choose one of nearest, sum")
        if self.combine == "sum" and not hasattr(self.source, "within"):
            raise InvalidOption("combine='sum' needs a source with within() (PointObstacles)")
        object.__setattr__(self, "_goal", np.asarray(self.goal, dtype=np.float64).reshape(2))

    def _goal_factor(self, p: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                             NDArray[np.float64]]:
        """``s^n`` and its gradient ``n s^(n-1) grad s`` at each point (see goal_power)."""
        n = float(self.goal_power)
        d = p - self._goal
        dist = np.hypot(d[:, 0], d[:, 1])
        s = np.minimum(dist / self.rho0, 1.0)
        fac = s ** n if n > 0 else np.ones(len(p))
        grad = np.zeros_like(p)
        inside = (dist < self.rho0) & (dist > 0) & (n > 0)
        if inside.any():
            # grad s = (x - goal) / (d rho0)
            grad[inside] = ((n * s[inside] ** (n - 1.0) / (dist[inside] * self.rho0))[:, None]
                            * d[inside])
        return fac, grad

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        """Total potential at each point."""
        p = _pts(x)
        u = attractive(p, self._goal, self.zeta, self.d_star)
        if self.combine == "sum":
            terms = self.source.within(p, self.rho0)
            rep = np.array([repulsive(r, self.eta, self.rho0).sum() for r, _ in terms])
        else:
            rho, _ = self.source.distance(p)
            rep = repulsive(rho, self.eta, self.rho0)
        if self.goal_power > 0:
            rep = rep * self._goal_factor(p)[0]
        return u + rep

    def gradient(self, x: ArrayLike) -> NDArray[np.float64]:
        """Gradient of the total potential at each point."""
        p = _pts(x)
        g = attractive_gradient(p, self._goal, self.zeta, self.d_star)
        rep_g = np.zeros_like(p)
        rep_u = np.zeros(len(p))
        if self.combine == "sum":
            for i, (r, a) in enumerate(self.source.within(p, self.rho0)):
                if len(r):
                    rep_g[i] = repulsive_gradient(r, a, self.eta, self.rho0).sum(axis=0)
                    rep_u[i] = repulsive(r, self.eta, self.rho0).sum()
        else:
            rho, away = self.source.distance(p)
            rep_g = repulsive_gradient(rho, away, self.eta, self.rho0)
            rep_u = repulsive(rho, self.eta, self.rho0)
        if self.goal_power > 0:
            fac, dfac = self._goal_factor(p)
            return g + fac[:, None] * rep_g + rep_u[:, None] * dfac
        return g + rep_g

    def force(self, x: ArrayLike) -> NDArray[np.float64]:
        """The force on the robot: minus the gradient."""
        return -self.gradient(x)


# ------------------------------------------------------------------ descent
@dataclass(frozen=True)
class Descent:
    """The outcome of :func:`descend`.

    Attributes
    ----------
    points : ndarray, shape (k, 2)
        Visited points, from the start.
    status : str
        ``"goal"``, ``"local_minimum"`` or ``"max_steps"``.
    stall_at : (float, float) or None
        Where a local minimum held the robot (least potential among the last steps).
    reason : str
        One line: why it stopped.
    """

    points: NDArray[np.float64]
    status: str
    stall_at: tuple[float, float] | None
    reason: str

    @property
    def steps(self) -> int:
        """Steps taken."""
        return max(len(self.points) - 1, 0)


def stalled(points: ArrayLike, step: float, window: int = 20) -> bool:
    """Whether the last ``window`` points stay within ``step`` of their centroid.

    The local-minimum test of :func:`descend`, for controllers that move one step per
    cycle: a robot that circles or trembles in place has stalled.

    Examples
    --------
    >>> stalled([(0, 0), (0.1, 0), (0, 0.1), (0.1, 0.1)], step=0.5, window=4)
    True
    >>> stalled([(0, 0), (1, 0), (2, 0), (3, 0)], step=0.5, window=4)
    False
    """
    p = _pts(points)
    if len(p) < window:
        return False
    last = p[-window:]
    c = last.mean(axis=0)
    return bool(np.hypot(*(last - c).T).max() < step)


def descend(
    field: PotentialField,
    start: ArrayLike,
    *,
    step: float = 0.5,
    goal_tolerance: float | None = None,
    max_steps: int = 10000,
    window: int = 20,
    valid: Callable[[NDArray[np.float64], NDArray[np.float64]], bool] | None = None,
    grad_tol: float = 1e-9,
) -> Descent:
    """Normalised gradient descent on ``field`` from ``start`` (see the module notes).

    Each step moves ``h <= step`` along the force; ``h`` halves when the force turns
    back on itself (chattering along a repulsive wall) and grows back by half while it
    keeps its direction, so the robot slides along walls instead of bouncing. A local
    minimum is declared when the force vanishes, when no step downhill is valid, or
    when the potential has not gone below its earlier least value for ``window``
    steps (the robot circles the minimum).

    Examples
    --------
    >>> f = PotentialField((6.0, 0.0), PointObstacles([(3.0, 0.0)]), rho0=2.0)
    >>> d = descend(f, (0.0, 0.0), step=0.25)      # the obstacle sits on the straight line
    >>> d.status, [round(v, 1) for v in d.stall_at]
    ('local_minimum', [1.4, 0.0])
    >>> descend(PotentialField((6.0, 0.0), PointObstacles([(3.0, 5.0)])), (0, 0)).status
    'goal'
    """
    if not (math.isfinite(step) and step > 0):
        raise InvalidOption(f"step must be a positive number, got {step!r}")
    tol = step if goal_tolerance is None else float(goal_tolerance)
    goal = np.asarray(field.goal, dtype=np.float64)
    x = np.asarray(start, dtype=np.float64).reshape(2).copy()
    pts = [x.copy()]
    values = [float(field.value(x)[0])]
    best_before = math.inf  # least potential before the current window

    def stall(reason: str) -> Descent:
        last = np.array(pts[-window:])
        u = np.array(values[-window:])
        i = int(np.argmin(u))
        at = (float(last[i, 0]), float(last[i, 1]))
        return Descent(np.array(pts), "local_minimum", at, reason)

    h = step
    prev: NDArray[np.float64] | None = None
    for _ in range(int(max_steps)):
        if np.hypot(*(goal - x)) <= tol and (valid is None or valid(x, goal)):
            pts.append(goal.copy())
            return Descent(np.array(pts), "goal", None, "reached the goal")
        g = field.gradient(x)[0]
        norm = float(np.hypot(g[0], g[1]))
        if not math.isfinite(norm) or norm < grad_tol:
            return stall("the forces balance (zero gradient)")
        d = -g / norm
        if prev is not None:
            h = max(h * 0.5, step / 64) if float(d @ prev) < 0 else min(step, h * 1.5)
        prev = d
        hh = h
        moved = False
        for _try in range(7):
            y = x + hh * d
            if valid is None or valid(x, y):
                moved = True
                break
            hh *= 0.5
        if not moved:
            return stall("every step downhill is blocked")
        x = y
        pts.append(x.copy())
        values.append(float(field.value(x)[0]))
        if len(values) > window:
            best_before = min(best_before, values[-window - 1])
            if min(values[-window:]) >= best_before - 1e-12 * max(1.0, abs(best_before)):
                return stall(f"the potential stopped falling for {window} steps")
    return Descent(np.array(pts), "max_steps", None, f"stopped after {max_steps} steps")
