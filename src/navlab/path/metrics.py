"""What a robot cares about in a path: length, clearance, turning and curvature.

Paths are polylines in continuous cell coordinates (cell ``(i, j)`` centred at
``(i, j)``; a path of cells is the polyline through their centres). Lengths and
curvatures are geometric; metres come from the map's resolution.

Clearance of a path
    The robot's centre drives along the polyline. The path's clearance is read from
    the clearance field (:mod:`navlab.cspace.clearance`: distance from a cell's centre
    to the nearest obstacle's edge) of every cell the polyline *touches* (the closed
    traversal of :mod:`navlab.geometry.raycast`, so a diagonal step between two cell
    centres also touches the two side cells at the shared corner, as the
    no-corner-cutting rule does; ``corners=False`` for corner-cutting paths).
    ``min_clearance_m`` is the smallest such value, ``mean_clearance_m`` the mean
    weighted by the length of path inside each cell. For a path of cells without
    corner cutting, the minimum is a lower bound on the true distance from every point
    of the polyline to the obstacles.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.geometry.collision import as_points, first_collision
from navlab.geometry.raycast import traverse

if TYPE_CHECKING:  # pragma: no cover
    from navlab.cspace.space import CSpace

__all__ = [
    "PathMetrics",
    "clearance_profile",
    "curvature",
    "path_length",
    "path_metrics",
    "segment_lengths",
    "turning_angles",
]


def _dedup(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop consecutive repeated points."""
    if len(p) < 2:
        return p
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(np.diff(p, axis=0) != 0, axis=1)
    return p[keep]


def segment_lengths(points: ArrayLike) -> NDArray[np.float64]:
    """Length of each segment of a polyline (in the points' units).

    Examples
    --------
    >>> segment_lengths([(0, 0), (3, 4), (3, 5)]).tolist()
    [5.0, 1.0]
    """
    p = as_points(points)
    return np.hypot(*np.diff(p, axis=0).T) if len(p) > 1 else np.zeros(0)


def path_length(points: ArrayLike) -> float:
    """Total length of a polyline (in the points' units).

    Examples
    --------
    >>> round(path_length([(0, 0), (1, 1), (1, 2)]), 4)
    2.4142
    """
    return float(math.fsum(segment_lengths(points).tolist()))


def turning_angles(points: ArrayLike) -> NDArray[np.float64]:
    """Absolute heading change (radians, in ``[0, pi]``) at each interior vertex.

    Repeated points are skipped, so the angles belong to the distinct vertices.

    Examples
    --------
    >>> np.degrees(turning_angles([(0, 0), (1, 0), (2, 1), (2, 1), (2, 3)])).round(1).tolist()
    [45.0, 45.0]
    """
    p = _dedup(as_points(points))
    if len(p) < 3:
        return np.zeros(0)
    d = np.diff(p, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.diff(h)
    return np.abs((turn + np.pi) % (2 * np.pi) - np.pi)


def curvature(points: ArrayLike) -> NDArray[np.float64]:
    """Menger curvature (1 / the points' unit) at each interior vertex.

    The curvature of the circle through each vertex and its two neighbours:
    ``4 * area / (a * b * c)`` of their triangle (0 on a straight run).

    Examples
    --------
    >>> curvature([(1, 0), (0, 1), (-1, 0)]).round(12).tolist()     # on the unit circle
    [1.0]
    """
    p = _dedup(as_points(points))
    if len(p) < 3:
        return np.zeros(0)
    a, b, c = p[:-2], p[1:-1], p[2:]
    ab, bc, ca = b - a, c - b, a - c
    cross = np.abs(ab[:, 0] * bc[:, 1] - ab[:, 1] * bc[:, 0])
    den = np.hypot(*ab.T) * np.hypot(*bc.T) * np.hypot(*ca.T)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(den > 0, 2.0 * cross / den, 0.0)
    # A reversal (c == a) has an undefined circle: call it infinitely sharp.
    return np.where((den == 0) & (cross == 0) & np.all(ca == 0, axis=1), np.inf, k)


def clearance_profile(
    points: ArrayLike, clearance_cells: NDArray[np.float64], *, corners: bool = True
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """The cells a polyline touches, the length inside each, and their clearance.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Continuous cell coordinates.
    clearance_cells : ndarray, shape (H, W)
        A clearance field (any unit); cells off the map count as clearance 0.
    corners : bool, default True
        Include the cells touched only at a corner (with length 0).

    Returns
    -------
    cells : ndarray of int64, shape (k, 2)
    lengths : ndarray of float64, shape (k,)
        Length of path inside each (points' units); a cell met by two segments appears
        twice.
    values : ndarray of float64, shape (k,)

    Examples
    --------
    >>> field = np.array([[1.0, 2.0, 3.0]])
    >>> cells, lengths, values = clearance_profile([(0, 0), (2, 0)], field)
    >>> cells.tolist(), lengths.tolist(), values.tolist()
    ([[0, 0], [1, 0], [2, 0]], [0.5, 1.0, 0.5], [1.0, 2.0, 3.0])
    >>> clearance_profile([(0, 0), (1, 1)], np.ones((2, 2)))[1].round(4).tolist()  # side cells
    [0.7071, 0.0, 0.0, 0.7071]
    """
    p = _dedup(as_points(points))
    h, w = clearance_cells.shape
    cells_l, len_l = [], []
    if len(p) == 1:
        t = traverse(p[0], p[0], corners=corners)
        cells_l.append(t.cells)
        len_l.append(np.zeros(len(t.cells)))
    for a, b in itertools.pairwise(p):
        t = traverse(a, b, corners=corners)
        cells_l.append(t.cells)
        len_l.append((t.t_out - t.t_in) * float(np.hypot(*(b - a))))
    if not cells_l:
        return np.zeros((0, 2), np.int64), np.zeros(0), np.zeros(0)
    cells = np.concatenate(cells_l)
    lengths = np.concatenate(len_l)
    inside = (cells[:, 0] >= 0) & (cells[:, 0] < w) & (cells[:, 1] >= 0) & (cells[:, 1] < h)
    values = np.zeros(len(cells))
    values[inside] = clearance_cells[cells[inside, 1], cells[inside, 0]]
    return cells, lengths, values


@dataclass(frozen=True)
class PathMetrics:
    """Length, clearance, turning and curvature of one path.

    Attributes
    ----------
    waypoints : int
        Number of points.
    length_cells, length_m : float
        Total length in cells and metres (``None`` without a resolution).
    min_segment_m : float or None
        Shortest distance between consecutive waypoints (metres).
    min_clearance_m, mean_clearance_m : float or None
        Clearance of the cells the path touches: smallest, and mean by length
        (metres; ``None`` without a resolution; ``inf`` on a map with no obstacle).
    max_turn_deg, total_turn_deg : float
        Largest and summed heading change at the waypoints, degrees.
    max_curvature_per_m, mean_curvature_per_m : float or None
        Menger curvature at the interior waypoints (1/m), largest and mean.
    collision_free : bool
        Whether the polyline stays in free C-space (closed-supercover check against
        the inflated map).
    """

    waypoints: int
    length_cells: float
    length_m: float | None
    min_segment_m: float | None
    min_clearance_m: float | None
    mean_clearance_m: float | None
    max_turn_deg: float
    total_turn_deg: float
    max_curvature_per_m: float | None
    mean_curvature_per_m: float | None
    collision_free: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: infinities become ``None``.

        Examples
        --------
        >>> import numpy as np
        >>> from navlab.core.grid import GridMap
        >>> from navlab.cspace import CSpace
        >>> space = CSpace(GridMap.from_occupancy(np.zeros((2, 3), bool), resolution=0.5))
        >>> path_metrics([(0, 0), (2, 0)], space).to_dict()["min_clearance_m"] is None
        True
        """
        out: dict[str, Any] = {}
        for k, v in asdict(self).items():
            if isinstance(v, float) and not math.isfinite(v):
                v = None
            out[k] = v
        return out


def path_metrics(points: ArrayLike, space: CSpace, *, corners: bool = True) -> PathMetrics:
    """Measure a path against a configuration space.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The path, continuous cell coordinates (a path of cells works as it is).
    space : CSpace
        The map, robot radius and clearance field (:class:`navlab.cspace.CSpace`).
    corners : bool, default True
        Traversal rule for clearance and collisions: ``False`` for a path planned with
        corner cutting.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab.core.grid import GridMap
    >>> from navlab.cspace import CSpace
    >>> occ = np.zeros((5, 9), bool); occ[0, :] = True
    >>> space = CSpace(GridMap.from_occupancy(occ, resolution=0.1), radius=0.1)
    >>> m = path_metrics([(0, 4), (4, 2), (8, 4)], space)
    >>> round(m.length_m, 4), round(m.min_clearance_m, 4), m.collision_free
    (0.8944, 0.15, True)
    >>> round(m.max_turn_deg, 2)
    53.13
    """
    p = as_points(points)
    res = space.grid.resolution
    seg = segment_lengths(p)
    length = float(math.fsum(seg.tolist()))
    turns = np.degrees(turning_angles(p))
    kappa = curvature(p)
    min_clear = mean_clear = None
    if res is not None and len(p):
        _, lengths, values = clearance_profile(p, space.clearance_cells, corners=corners)
        min_clear = float(values.min()) * res
        total = float(lengths.sum())
        if np.isinf(values).any():
            mean_clear = math.inf
        elif total > 0:
            mean_clear = float(np.dot(lengths, values) / total) * res
        else:
            mean_clear = float(values.mean()) * res
    return PathMetrics(
        waypoints=len(p),
        length_cells=length,
        length_m=None if res is None else length * res,
        min_segment_m=None if res is None or not len(seg) else float(seg.min()) * res,
        min_clearance_m=min_clear,
        mean_clearance_m=mean_clear,
        max_turn_deg=float(turns.max()) if len(turns) else 0.0,
        total_turn_deg=float(turns.sum()),
        max_curvature_per_m=(None if res is None else
                             (float(kappa.max()) / res if len(kappa) else 0.0)),
        mean_curvature_per_m=(None if res is None else
                              (float(kappa.mean()) / res if len(kappa) else 0.0)),
        collision_free=bool(len(p)) and first_collision(space.inflated, p, corners=corners) < 0,
    )
