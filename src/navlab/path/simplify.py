"""Fewer waypoints: line-of-sight shortcutting, Ramer-Douglas-Peucker, minimum spacing.

Paths are polylines in continuous cell coordinates (a path of cells works as it is).
Given a map (for a round robot: the inflated map, :attr:`navlab.cspace.CSpace.inflated`,
or the map the planner searched, :attr:`navlab.cspace.RobotPlan.planning_grid`),
every function keeps the path collision-free: a waypoint is only dropped when the
segment that replaces it touches no blocked cell (the closed traversal of
:mod:`navlab.geometry.raycast`; ``corners=False`` for corner-cutting paths). When the
map has a cost layer (the safety costs of the ``balanced`` and ``safest`` objectives),
a segment must also cost no more than the part of the path it replaces (the line
integral of the cost layer, :func:`~navlab.geometry.raycast.segment_integrals`), so
simplifying never undoes what the objective bought (on a map without costs that holds
for every shortcut anyway); :func:`thin` only checks line of sight. The first and last
points are always kept, and every kept waypoint is one of the input's.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.collision import as_points, first_collision, segments_free
from navlab.geometry.raycast import segment_integrals

__all__ = ["collapse_collinear", "rdp", "require_free", "shortcut", "thin"]

Blocked = GridMap | NDArray[np.bool_]


def require_free(grid: Blocked, p: NDArray[np.float64], corners: bool, what: str) -> None:
    """Raise :class:`InvalidOption` naming the first segment of ``p`` that collides."""
    k = first_collision(grid, p, corners=corners) if len(p) else -1
    if k >= 0:
        a = p[k]
        b = p[min(k + 1, len(p) - 1)]
        raise InvalidOption(
            f"{what} needs a collision-free path; segment {k} "
            f"({a[0]:g},{a[1]:g})->({b[0]:g},{b[1]:g}) touches a blocked cell"
        )


class _Acceptor:
    """Decides whether a segment ``p[i] -> p[j]`` may replace the path between them."""

    def __init__(self, grid: Blocked | None, p: NDArray[np.float64], corners: bool):
        self.grid = grid
        self.p = p
        self.corners = corners
        cost = grid.cost if isinstance(grid, GridMap) else None
        self.cost = cost
        if cost is not None and len(p) > 1:
            seg = segment_integrals(cost, p[:-1], p[1:])
            self.cum = np.concatenate([[0.0], np.cumsum(seg)])

    def __call__(self, i: NDArray[np.int64], j: NDArray[np.int64]) -> NDArray[np.bool_]:
        i = np.atleast_1d(i)
        j = np.atleast_1d(j)
        ok = np.ones(len(i), dtype=bool)
        if self.grid is None:
            return ok
        near = j == i + 1
        far = ~near
        if far.any():
            ok[far] = segments_free(self.grid, self.p[i[far]], self.p[j[far]],
                                    corners=self.corners)
        if self.cost is not None:
            test = far & ok
            if test.any():
                new = segment_integrals(self.cost, self.p[i[test]], self.p[j[test]])
                old = self.cum[j[test]] - self.cum[i[test]]
                ok[test] = new <= old * (1 + 1e-9) + 1e-12
        return ok

    def one(self, i: int, j: int) -> bool:
        return bool(self(np.array([i]), np.array([j]))[0])


def collapse_collinear(points: ArrayLike) -> NDArray[np.float64]:
    """Drop repeated points and the interior points of straight runs (same direction).

    The polyline is the same set of points, so it touches the same cells.

    Examples
    --------
    >>> collapse_collinear([(0, 0), (1, 0), (2, 0), (2, 0), (3, 1), (4, 2)]).tolist()
    [[0.0, 0.0], [2.0, 0.0], [4.0, 2.0]]
    """
    p = as_points(points)
    if len(p) < 2:
        return p
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(np.diff(p, axis=0) != 0, axis=1)
    p = p[keep]
    if len(p) < 3:
        return p
    d1 = p[1:-1] - p[:-2]
    d2 = p[2:] - p[1:-1]
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    dot = np.einsum("ij,ij->i", d1, d2)
    interior = (cross == 0) & (dot > 0)
    return p[np.concatenate([[True], ~interior, [True]])]


def shortcut(points: ArrayLike, grid: Blocked, *, corners: bool = True) -> NDArray[np.float64]:
    """The fewest waypoints of the path that keep it collision-free (line of sight).

    Among the input's points, choose the smallest subsequence from the first to the
    last point in which every segment has line of sight on ``grid`` (and, on a map
    with a cost layer, costs no more than the part it replaces); among those with the
    fewest points, the shortest. Exact: a shortest path in the visibility graph of the
    path's points (after :func:`collapse_collinear`), not a greedy pass.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        A collision-free polyline, continuous cell coordinates.
    grid : GridMap or ndarray of bool
        Blocked cells (the inflated map for a round robot), and the cost layer if any.
    corners : bool, default True
        Traversal rule of the line-of-sight test.

    Raises
    ------
    InvalidOption
        If the input itself collides (naming the segment).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((5, 5), bool); occ[1:4, 2] = True
    >>> path = [(0, 2), (1, 1), (1, 0), (2, 0), (3, 0), (3, 1), (4, 2)]
    >>> shortcut(path, occ).tolist()
    [[0.0, 2.0], [1.0, 0.0], [3.0, 0.0], [4.0, 2.0]]
    """
    p = collapse_collinear(points)
    require_free(grid, p, corners, "shortcut")
    if len(p) < 3:
        return p
    n = len(p)
    i_idx, j_idx = np.triu_indices(n, k=2)
    vis = np.zeros((n, n), dtype=bool)
    vis[np.arange(n - 1), np.arange(1, n)] = True
    vis[i_idx, j_idx] = _Acceptor(grid, p, corners)(i_idx, j_idx)
    dist = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1])
    count = np.full(n, np.iinfo(np.int64).max // 2, dtype=np.int64)
    length = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    count[0], length[0] = 0, 0.0
    for j in range(1, n):
        cand = np.flatnonzero(vis[:j, j])
        c = count[cand] + 1
        ln = length[cand] + dist[cand, j]
        best = np.lexsort((ln, c))[0]
        count[j], length[j], parent[j] = c[best], ln[best], cand[best]
    order = [n - 1]
    while order[-1] != 0:
        order.append(int(parent[order[-1]]))
    return p[order[::-1]]


def _point_segment_distance(
    pts: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    d = b - a
    dd = float(np.dot(d, d))
    if dd == 0:
        return np.hypot(*(pts - a).T)
    t = np.clip((pts - a) @ d / dd, 0.0, 1.0)
    return np.hypot(*(pts - (a + t[:, None] * d)).T)


def rdp(
    points: ArrayLike,
    tolerance: float,
    grid: Blocked | None = None,
    *,
    corners: bool = True,
) -> NDArray[np.float64]:
    """Ramer-Douglas-Peucker simplification, kept collision-free when given a map.

    A run of points is replaced by one segment when every point of the run is within
    ``tolerance`` of it and, with ``grid``, the segment has line of sight (and costs no
    more than the run, on a map with a cost layer); otherwise it is split at its
    farthest point and both halves are tried.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The polyline.
    tolerance : float
        Largest distance of a dropped point from the simplified path, in the points'
        units (cells), ``>= 0``.
    grid : GridMap or ndarray of bool, optional
        Blocked cells; without it, plain RDP.
    corners : bool, default True
        Traversal rule of the line-of-sight test.

    Examples
    --------
    >>> rdp([(0, 0), (1, 0.1), (2, -0.1), (3, 5), (4, 6), (5, 7)], 0.5).tolist()
    [[0.0, 0.0], [2.0, -0.1], [3.0, 5.0], [5.0, 7.0]]
    """
    tol = float(tolerance)
    if not (math.isfinite(tol) and tol >= 0):
        raise InvalidOption(f"RDP tolerance must be a number >= 0, got {tolerance!r}")
    p = as_points(points)
    if grid is not None:
        require_free(grid, p, corners, "rdp")
    if len(p) < 3:
        return p
    accept = _Acceptor(grid, p, corners)
    keep = np.zeros(len(p), dtype=bool)
    keep[0] = keep[-1] = True
    stack = [(0, len(p) - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        d = _point_segment_distance(p[i + 1:j], p[i], p[j])
        k = int(np.argmax(d))
        ok = d[k] <= tol
        if ok:
            ok = accept.one(i, j)
        if not ok:
            m = i + 1 + k
            keep[m] = True
            stack.extend([(i, m), (m, j)])
    return p[keep]


def thin(
    points: ArrayLike,
    min_spacing: float,
    grid: Blocked | None = None,
    *,
    corners: bool = True,
) -> NDArray[np.float64]:
    """Drop waypoints closer than ``min_spacing`` to the previous kept one.

    Walks the path keeping each point at least ``min_spacing`` (points' units) from
    the last kept one. With ``grid``, a point is only skipped when the segment from
    the last kept point past it has line of sight (the cost layer is not consulted:
    the detours thinning cuts are shorter than the spacing); where it has not, the
    farthest
    point that still has is kept, so in tight places the spacing can fall below
    ``min_spacing`` (the metrics report the smallest, ``min_segment_m``). The last
    point is kept; if it lands too close to the one before, that one is dropped when
    line of sight allows.

    Examples
    --------
    >>> pts = [(0, 0), (0.4, 0), (0.8, 0), (1.2, 0), (1.6, 0), (2.0, 0), (2.4, 0), (2.6, 0)]
    >>> thin(pts, 1.0).tolist()         # 2.4 is kept, then dropped: too close to the goal
    [[0.0, 0.0], [1.2, 0.0], [2.6, 0.0]]
    """
    s = float(min_spacing)
    if not (math.isfinite(s) and s >= 0):
        raise InvalidOption(f"minimum spacing must be a number >= 0, got {min_spacing!r}")
    p = as_points(points)
    n = len(p)
    if grid is not None:
        require_free(grid, p, corners, "thin")
    if n < 3 or s == 0:
        return p

    accept = _Acceptor(grid.occupancy if isinstance(grid, GridMap) else grid, p, corners)

    def sight(a: int, b: int) -> bool:
        return accept.one(a, b)

    kept = [0]
    a = 0
    last_ok = 0            # farthest index after a with line of sight from a
    k = 1
    while k < n - 1:
        if sight(a, k):
            last_ok = k
            if np.hypot(*(p[k] - p[a])) >= s:
                kept.append(k)
                a = last_ok = k
        else:
            kept.append(last_ok)   # cannot skip past k: keep the last visible point
            a = last_ok
            continue               # re-examine k from the new anchor
        k += 1
    if not sight(a, n - 1):
        kept.append(last_ok)
        a = last_ok
    kept.append(n - 1)
    # The goal may land too close to the last kept points: drop them while possible.
    while (len(kept) > 2 and np.hypot(*(p[kept[-1]] - p[kept[-2]])) < s
           and sight(kept[-3], n - 1)):
        kept.pop(-2)
    out = p[sorted(set(kept))]
    return out
