"""Collision checks for points, segments and polylines, over the one traversal.

Everything here is a thin layer over :func:`navlab.geometry.raycast.first_blocked`, in
continuous cell coordinates (cell ``(i, j)`` centred at ``(i, j)``). The map is whatever
you pass: the map itself for a point robot, an inflated map
(:func:`navlab.cspace.inflate`) for a round robot. Cells off the map are blocked.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.raycast import first_blocked

__all__ = [
    "as_points",
    "first_collision",
    "path_free",
    "points_free",
    "polyline_box_distance",
    "sample_polyline",
    "segment_free",
    "segments_free",
]


def as_points(points: ArrayLike, what: str = "path") -> NDArray[np.float64]:
    """A polyline as a float ``(n, 2)`` array of finite ``(x, y)`` points (a new array).

    Examples
    --------
    >>> as_points([(0, 0), (2, 1)]).tolist()
    [[0.0, 0.0], [2.0, 1.0]]
    """
    a = np.array(points, dtype=np.float64)
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidOption(
            f"{what} must be an array of (x, y) points, shape (n, 2); got {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise InvalidOption(f"{what} has a point that is not a finite number")
    return a


def segment_free(
    grid: GridMap | ArrayLike, p0: ArrayLike, p1: ArrayLike, *, corners: bool = True
) -> bool:
    """Whether the segment ``p0 -> p1`` touches no blocked cell (line of sight).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.array([[0, 1], [0, 0]], bool)
    >>> segment_free(occ, (0, 1), (1, 1)), segment_free(occ, (0, 0), (1, 1))
    (True, False)
    >>> segment_free(occ, (0, 0), (1, 1), corners=False)   # corner cutting allowed
    True
    """
    return bool(first_blocked(grid, p0, p1, corners=corners)[0] < 0)


def segments_free(
    grid: GridMap | ArrayLike, p0s: ArrayLike, p1s: ArrayLike, *, corners: bool = True
) -> NDArray[np.bool_]:
    """Line of sight for many segments at once (one compiled loop).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((3, 3), bool); occ[1, 1] = True
    >>> segments_free(occ, [(0, 0), (0, 0)], [(2, 0), (2, 2)]).tolist()
    [True, False]
    """
    return first_blocked(grid, p0s, p1s, corners=corners) < 0


def points_free(grid: GridMap | ArrayLike, points: ArrayLike) -> NDArray[np.bool_]:
    """Whether each point lies in free cells only (a point on a boundary touches both).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.array([[0, 1]], bool)
    >>> points_free(occ, [(0, 0), (0.5, 0), (0.2, 0), (-3, 0)]).tolist()
    [True, False, True, False]
    """
    p = as_points(points, "points")
    return first_blocked(grid, p, p) < 0


def first_collision(
    grid: GridMap | ArrayLike, points: ArrayLike, *, corners: bool = True
) -> int:
    """Index of the first segment of a polyline that touches a blocked cell, or -1.

    Segment ``k`` joins ``points[k]`` and ``points[k + 1]``; a single point is checked
    as a zero-length segment (index 0).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((3, 3), bool); occ[1, 1] = True
    >>> first_collision(occ, [(0, 0), (2, 0), (2, 2), (0, 0)])
    2
    """
    p = as_points(points)
    if len(p) == 0:
        return -1
    if len(p) == 1:
        return 0 if first_blocked(grid, p, p)[0] >= 0 else -1
    hits = first_blocked(grid, p[:-1], p[1:], corners=corners)
    bad = np.flatnonzero(hits >= 0)
    return int(bad[0]) if bad.size else -1


def path_free(grid: GridMap | ArrayLike, points: ArrayLike, *, corners: bool = True) -> bool:
    """Whether every segment of a polyline is collision-free.

    Examples
    --------
    >>> import numpy as np
    >>> path_free(np.zeros((2, 2), bool), [(0, 0), (1, 1), (0, 1)])
    True
    """
    return first_collision(grid, points, corners=corners) < 0


def sample_polyline(points: ArrayLike, step: float) -> NDArray[np.float64]:
    """Points along a polyline no more than ``step`` apart, the vertices included.

    Examples
    --------
    >>> sample_polyline([(0, 0), (1, 0)], 0.4).tolist()
    [[0.0, 0.0], [0.3333333333333333, 0.0], [0.6666666666666666, 0.0], [1.0, 0.0]]
    """
    if not (np.isfinite(step) and step > 0):
        raise InvalidOption(f"step must be a positive number, got {step!r}")
    p = as_points(points)
    if len(p) < 2:
        return p
    out = [p[:1]]
    for a, b in itertools.pairwise(p):
        k = max(int(np.ceil(np.hypot(*(b - a)) / step)), 1)
        t = np.arange(1, k + 1, dtype=np.float64)[:, None] / k
        out.append(a + t * (b - a))
    return np.concatenate(out)


def _point_box(p: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64]
               ) -> NDArray[np.float64]:
    d = np.maximum(np.maximum(lo - p, 0.0), p - hi)
    return np.hypot(d[..., 0], d[..., 1])


def _point_segment(q: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
                   ) -> NDArray[np.float64]:
    d = b - a
    dd = np.einsum("...i,...i->...", d, d)
    t = np.where(dd > 0, np.einsum("...i,...i->...", q - a, d) / np.where(dd > 0, dd, 1), 0)
    t = np.clip(t, 0.0, 1.0)
    e = q - (a + t[..., None] * d)
    return np.hypot(e[..., 0], e[..., 1])


def polyline_box_distance(points: ArrayLike, box: ArrayLike) -> float:
    """Exact distance between a polyline and an axis-aligned rectangle (0 if they meet).

    Any units, as long as both agree (e.g. world metres and an obstacle's extent).

    Parameters
    ----------
    points : array_like, shape (n, 2)
    box : (x0, y0, x1, y1)
        Opposite corners.

    Examples
    --------
    >>> polyline_box_distance([(0, 0), (4, 0)], (1, 1, 2, 3))
    1.0
    >>> polyline_box_distance([(0, 0), (3, 3)], (0, 2, 1, 3))      # passes a corner
    0.7071067811865476
    >>> polyline_box_distance([(0, 2), (3, 2)], (1, 1, 2, 3))
    0.0
    """
    p = as_points(points)
    x0, y0, x1, y1 = (float(v) for v in np.asarray(box, dtype=np.float64).ravel())
    lo = np.array([min(x0, x1), min(y0, y1)])
    hi = np.array([max(x0, x1), max(y0, y1)])
    if len(p) == 0:
        return math.inf
    best = float(_point_box(p, lo, hi).min())
    if len(p) == 1 or best == 0.0:
        return best
    a, b = p[:-1], p[1:]
    # A segment meets the box iff its clipped parameter interval is not empty.
    d = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo - a) / d
        t2 = (hi - a) / d
    inside = (a >= lo) & (a <= hi)
    tmin = np.where(d != 0, np.minimum(t1, t2), np.where(inside, -np.inf, np.inf))
    tmax = np.where(d != 0, np.maximum(t1, t2), np.where(inside, np.inf, -np.inf))
    enter = np.maximum(tmin.max(axis=1), 0.0)
    leave = np.minimum(tmax.min(axis=1), 1.0)
    if np.any(enter <= leave):
        return 0.0
    corners = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
    dist = _point_segment(corners[:, None, :], a[None], b[None])
    return float(min(best, dist.min()))
