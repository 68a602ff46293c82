r"""Moving obstacles from the range scan: the returns the map does not explain, tracked.

Each :meth:`Tracker.update` takes one :class:`~navlab.robot.scan.Scan` and

1. keeps the returns that the **given** (static) map does not explain. A return is
   explained when a blocked cell of the map (or the outside of the map, with
   ``edge_is_wall``) lies within ``static_tolerance`` cells of it, measured from the
   point to the cell's square. A table over the cells answers almost every point in one
   look-up (a cell whose centre is within the tolerance of a blocked cell's centre is
   explained wherever in it the point lies; one farther than the tolerance plus
   √2 is not); the few points in between are checked exactly;
2. groups them by Euclidean clustering (returns within ``cluster_radius`` of each other
   are joined: :meth:`scipy.spatial.cKDTree.query_pairs` and
   :func:`scipy.sparse.csgraph.connected_components`), drops clusters of fewer than
   ``min_points`` returns, and makes each cluster a measurement of a disc, its centre
   and radius. A disc is seen from one side. When the visible arc has
   ``fit_min_points`` returns and bows towards the sensor by at least
   ``fit_min_bulge`` on average, an algebraic least-squares circle (Kåsa's fit, solved
   in closed form on the centred points) gives the centre and radius, if the radius is
   within ``[min_radius, max_radius]`` and the centre lies beyond the points from the
   sensor. Otherwise the centre is the cluster's centroid moved away from the sensor by
   the track's radius (by half the cluster's extent for a new track). A cluster is
   *cut* when the beam beside one of its outermost returns returned nearer (something
   stands in front), gave no reading or lies outside the field of view: the obstacle
   may go on behind, so a centre that was not fitted on a cut arc is taken as known
   only to within the radius, and the cut extent does not shrink the radius;
3. runs one constant-velocity Kalman filter per track (state ``x, y, vx, vy``; the
   process noise of a white acceleration of standard deviation ``accel_std``, constant
   over each step; measurement noise ``meas_std`` on each axis), gates each pair of
   measurement and track by the squared Mahalanobis distance of the innovation
   (``gate``: 9.21, the 99 % point of chi-square with 2 degrees of freedom), and assigns
   measurements to tracks by :func:`scipy.optimize.linear_sum_assignment` on the gated
   distances. A measurement left over and outside every track's gate starts a
   *tentative* track, confirmed after ``confirm_hits`` hits. The radius is the mean of
   the measured radii over the last ten or so hits.

A scan without a measurement for a track is a **miss** when the scan could have seen
it: at least half the beams towards its predicted disc reached to within
``cluster_radius`` of its near side (nothing stood in front). Otherwise the track was
**hidden** (behind another obstacle, outside the field of view or beyond the range)
and coasts on its prediction. A confirmed track is deleted after ``max_misses`` misses
or ``max_hidden`` scans (hidden or missed) since its last hit, whichever comes first; a
tentative one after ``tentative_misses`` scans without a hit, for any reason.

Everything is deterministic: the same scans give the same tracks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.ndimage import distance_transform_edt
from scipy.optimize import linear_sum_assignment
from scipy.sparse import csr_array
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.frame import Frame
from navlab.robot.scan import Scan

__all__ = ["DEFAULTS", "Track", "Tracker", "check_options"]

#: The tracker's options and their defaults (see :class:`Tracker`).
DEFAULTS: dict[str, Any] = {
    "static_tolerance": 1.5,
    "edge_is_wall": True,
    "cluster_radius": 0.2,
    "min_points": 3,
    "fit_min_points": 5,
    "fit_min_bulge": 0.02,
    "min_radius": 0.05,
    "max_radius": 1.0,
    "accel_std": 0.5,
    "meas_std": 0.05,
    "init_speed_std": 1.0,
    "gate": 9.21,
    "confirm_hits": 3,
    "max_misses": 5,
    "max_hidden": 15,
    "tentative_misses": 2,
}

# the numbers: (lower bound, strict); the integers: lower bound
_FLOATS: dict[str, tuple[float, bool]] = {
    "static_tolerance": (0.0, False),
    "cluster_radius": (0.0, True),
    "fit_min_bulge": (0.0, False),
    "min_radius": (0.0, True),
    "max_radius": (0.0, True),
    "accel_std": (0.0, False),
    "meas_std": (0.0, True),
    "init_speed_std": (0.0, True),
    "gate": (0.0, True),
}
_INTS: dict[str, int] = {
    "min_points": 1,
    "fit_min_points": 3,
    "confirm_hits": 1,
    "max_misses": 1,
    "max_hidden": 1,
    "tentative_misses": 1,
}

_WINDOW = 10  # the radius is averaged over about this many hits


def check_options(params: dict[str, Any]) -> dict[str, Any]:
    """The defaults updated by ``params``, each checked (``InvalidOption`` names the key).

    Examples
    --------
    >>> check_options({"min_points": 4})["min_points"]
    4
    """
    out = dict(DEFAULTS)
    for key, value in params.items():
        if key not in DEFAULTS:
            raise InvalidOption(f"unknown tracker option {key!r}; the options are "
                                f"{', '.join(sorted(DEFAULTS))}")
        out[key] = value
    if not isinstance(out["edge_is_wall"], (bool, np.bool_)):
        raise InvalidOption(f"tracker option 'edge_is_wall' must be true or false, "
                            f"got {out['edge_is_wall']!r}")
    out["edge_is_wall"] = bool(out["edge_is_wall"])
    for key, (lo, strict) in _FLOATS.items():
        v = out[key]
        ok = (isinstance(v, (int, float, np.integer, np.floating))
              and not isinstance(v, (bool, np.bool_)) and math.isfinite(v)
              and (v > lo if strict else v >= lo))
        if not ok:
            raise InvalidOption(f"tracker option {key!r} must be a finite number "
                                f"{'>' if strict else '>='} {lo:g}, got {v!r}")
        out[key] = float(v)
    for key, least in _INTS.items():
        v = out[key]
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or v < least:
            raise InvalidOption(f"tracker option {key!r} must be an integer >= {least}, "
                                f"got {v!r}")
        out[key] = int(v)
    if not out["min_radius"] < out["max_radius"]:
        raise InvalidOption(f"tracker option 'min_radius' must be below 'max_radius' "
                            f"({out['max_radius']:g}), got {out['min_radius']!r}")
    return out


def _transition(dt: float, accel_std: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``F`` and ``Q`` of the constant-velocity model over ``dt``.

    The acceleration is white, constant over the step, of standard deviation
    ``accel_std`` on each axis (Bar-Shalom's discrete white noise acceleration).
    """
    f = np.eye(4)
    f[0, 2] = f[1, 3] = dt
    q2 = accel_std * accel_std
    a, b, c = 0.25 * dt ** 4 * q2, 0.5 * dt ** 3 * q2, dt * dt * q2
    q = np.array([[a, 0.0, b, 0.0], [0.0, a, 0.0, b], [b, 0.0, c, 0.0], [0.0, b, 0.0, c]])
    return f, q


def _sigma_max(p: NDArray[np.float64]) -> float:
    """Square root of the larger eigenvalue of the 2x2 block ``p[:2, :2]``."""
    a, b, c = float(p[0, 0]), float(p[0, 1]), float(p[1, 1])
    lam = 0.5 * (a + c) + math.sqrt(0.25 * (a - c) ** 2 + b * b)
    return math.sqrt(max(lam, 0.0))


class _Beams(NamedTuple):
    """What depends only on a scan's beam angles (kept while they do not change)."""

    key: bytes
    unit: NDArray[np.float64]   # (n, 2) directions relative to the heading
    cw: NDArray[np.int64]       # each beam's clockwise neighbour, -1 at the field's edge
    ccw: NDArray[np.int64]      # and counter-clockwise


def _beams(angles: NDArray[np.float64]) -> _Beams:
    a = np.ascontiguousarray(angles, dtype=np.float64)
    n = a.size
    order = np.arange(n) if n < 2 or bool(np.all(np.diff(a) > 0)) else np.argsort(a, kind="stable")
    cw = np.full(n, -1, dtype=np.int64)
    ccw = np.full(n, -1, dtype=np.int64)
    if n > 1:
        cw[order[1:]], ccw[order[:-1]] = order[:-1], order[1:]
        span = float(a[order[-1]] - a[order[0]]) * n / (n - 1)   # one spacing more
        if span >= 2.0 * math.pi - 1e-6:                          # all round: it wraps
            cw[order[0]], ccw[order[-1]] = order[-1], order[0]
    return _Beams(a.tobytes(), np.column_stack([np.cos(a), np.sin(a)]), cw, ccw)


class _Meas(NamedTuple):
    """The clusters as measurements, one row per cluster."""

    centroid: NDArray[np.float64]   # (n, 2)
    direction: NDArray[np.float64]  # (n, 2) unit, sensor to centroid
    fitted: NDArray[np.bool_]
    centre: NDArray[np.float64]     # (n, 2) the fit's, or the centroid moved by half the extent
    radius: NDArray[np.float64]     # the fit's, or half the extent
    extent: NDArray[np.float64]     # chord between the outermost returns
    cut: NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class Track:
    """One tracked obstacle, as estimated at the tracker's last update.

    Attributes
    ----------
    id : int
        Its identity, from 1, never reused by one tracker.
    x, y : float
        Centre, metres.
    vx, vy : float
        Velocity, m/s.
    radius : float
        Metres: the mean of the measured radii over the last ten or so hits.
    cov : ndarray, shape (4, 4)
        Covariance of ``(x, y, vx, vy)``.
    hits : int
        Scans that updated it.
    misses : int
        Misses since the last hit: scans that could have seen it and did not.
    age_s : float
        Seconds since it was born.
    confirmed : bool
        Whether it had ``confirm_hits`` hits.
    unseen : int
        Scans since the last hit (misses and scans in which it was hidden).
    t : float
        The time of the estimate, seconds (the last update's).
    origin : (float, float)
        Where it was born (the first measured centre), metres.

    Examples
    --------
    >>> tr = Track(1, 0.0, 0.0, 0.3, 0.4, 0.2, np.eye(4), 3, 0, 0.2, True, 0, 0.2)
    >>> tr.speed
    0.5
    """

    id: int
    x: float
    y: float
    vx: float
    vy: float
    radius: float
    cov: NDArray[np.float64]
    hits: int
    misses: int
    age_s: float
    confirmed: bool
    unseen: int
    t: float
    origin: tuple[float, float] = (math.nan, math.nan)

    @property
    def speed(self) -> float:
        """``hypot(vx, vy)``, m/s."""
        return math.hypot(self.vx, self.vy)


class Tracker:
    """Tracks moving obstacles in range scans against a given static map.

    Parameters
    ----------
    static_occupancy : array_like of bool, shape (H, W)
        The map given to the robot, ``[row, col]``, ``True`` = blocked.
    frame : Frame
        Its metres-to-cells frame (:class:`~navlab.geometry.frame.Frame`).
    **params
        Options (defaults in :data:`DEFAULTS`), each checked; a bad or unknown one
        raises :class:`~navlab.core.errors.InvalidOption` naming it:

        ``static_tolerance`` (1.5 cells)
            A return within this distance of a blocked cell's square is explained.
        ``edge_is_wall`` (True)
            The outside of the map counts as blocked (the simulator's map edge is a
            wall).
        ``cluster_radius`` (0.2 m)
            Returns nearer than this to each other are one cluster.
        ``min_points`` (3)
            Smaller clusters are dropped.
        ``fit_min_points`` (5), ``fit_min_bulge`` (0.02 m)
            A circle is fitted only to a cluster with this many returns whose mean
            distance from the chord between its outermost returns, towards the
            sensor, is at least this: an arc whose curvature the noise does not hide.
        ``min_radius``, ``max_radius`` (0.05, 1.0 m)
            A fitted radius outside these is not believed; ``min_radius`` is also the
            least radius of a measurement.
        ``accel_std`` (0.5 m/s²)
            Standard deviation of the white acceleration of the motion model.
        ``meas_std`` (0.05 m)
            Standard deviation of a measured centre, on each axis.
        ``init_speed_std`` (1.0 m/s)
            Standard deviation of a new track's velocity (which starts at 0).
        ``gate`` (9.21)
            Largest squared Mahalanobis distance of an innovation that may be
            associated.
        ``confirm_hits`` (3)
            Hits that confirm a track.
        ``max_misses`` (5), ``max_hidden`` (15)
            Consecutive misses, and scans since the last hit, that delete a confirmed
            track (see the module notes).
        ``tentative_misses`` (2)
            Scans without a hit that delete a tentative track.

    Examples
    --------
    A disc of radius 0.3 m moving at 0.5 m/s past a sensor at ``(2, 1)``, in an empty
    4 x 4 m map (the beams that miss it return nothing):

    >>> from navlab.geometry.sweep import ray_disc_distance
    >>> grid = GridMap.from_occupancy(np.zeros((40, 40), bool), resolution=0.1)
    >>> tracker = Tracker.from_grid(grid)
    >>> angles = np.linspace(-np.pi, np.pi, 360, endpoint=False)
    >>> for k in range(10):
    ...     t = 0.1 * k
    ...     centre = (1.5 + 0.5 * t, 2.5)
    ...     r = ray_disc_distance((2.0, 1.0), angles, [centre], [0.3])
    ...     tracks = tracker.update(Scan((2.0, 1.0), 0.0, angles, r, 3.0), t)
    >>> [(tr.id, round(tr.x, 2), round(tr.y, 2), round(tr.vx, 1), tr.hits) for tr in tracks]
    [(1, 1.95, 2.5, 0.5, 10)]
    >>> round(tracks[0].radius, 2)
    0.3
    >>> x, y, r = tracker.predict(tracks[0], 1.0)     # a second on
    >>> round(x, 1), round(y, 1), bool(r > tracks[0].radius)
    (2.4, 2.5, True)
    >>> tracker.stats["births"], tracker.stats["tracks_confirmed"]
    (1, 1)
    """

    def __init__(self, static_occupancy: ArrayLike, frame: Frame, **params: Any) -> None:
        self.params = check_options(params)
        occ = np.asarray(static_occupancy)
        if occ.ndim != 2 or occ.shape != (frame.height, frame.width):
            raise InvalidOption(f"static occupancy of shape {occ.shape} does not match the "
                                f"frame's {frame.height}x{frame.width} cells")
        self.frame = frame
        self.static = np.array(occ, dtype=bool, copy=True)
        tol = self.params["static_tolerance"]
        # padded wider than tol + sqrt 2, so that a clipped index answers for any point
        # off the map: explained with edge_is_wall, far from every obstacle without
        self._pad = math.ceil(tol + math.sqrt(2.0)) + 2
        padded = np.pad(self.static, self._pad, constant_values=self.params["edge_is_wall"])
        self._padded = padded
        dist = (np.asarray(distance_transform_edt(~padded)) if padded.any()
                else np.full(padded.shape, np.inf))
        # 0: explained wherever in the cell; 2: nowhere in it; 1: check the point
        lut = np.ones(padded.shape, dtype=np.int8)
        lut[dist <= tol] = 0
        lut[dist - math.sqrt(2.0) > tol] = 2
        self._lut = lut
        self._hi = np.array([padded.shape[1] - 1, padded.shape[0] - 1])
        w = math.ceil(tol + 0.5) + 1
        oi, oj = np.meshgrid(np.arange(-w, w + 1), np.arange(-w, w + 1))
        self._win = np.column_stack([oi.ravel(), oj.ravel()])
        self._beam_cache: _Beams | None = None
        self._fq = (-1.0, np.eye(4), np.zeros((4, 4)))    # F and Q for the last dt
        self._next_id = 1
        self._stats = {"updates": 0, "births": 0, "deaths": 0, "tracks_confirmed": 0}
        self.reset()

    @classmethod
    def from_grid(cls, grid: GridMap, **params: Any) -> Tracker:
        """A tracker for a :class:`~navlab.core.grid.GridMap` (with a resolution).

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.1)
        >>> Tracker.from_grid(g, min_points=4).params["min_points"]
        4
        """
        return cls(grid.occupancy, Frame(grid), **params)

    def reset(self) -> None:
        """Forget every track and the last update's time (ids and counts go on)."""
        self._x = np.zeros((0, 4))
        self._p = np.zeros((0, 4, 4))
        self._id = np.zeros(0, dtype=np.int64)
        self._hits = np.zeros(0, dtype=np.int64)
        self._miss = np.zeros(0, dtype=np.int64)
        self._unseen = np.zeros(0, dtype=np.int64)
        self._born = np.zeros(0)
        self._rad = np.zeros(0)
        self._nrad = np.zeros(0, dtype=np.int64)
        self._conf = np.zeros(0, dtype=bool)
        self._origin = np.zeros((0, 2))
        self._t: float | None = None
        self._beam_track = np.zeros(0, dtype=np.int64)

    # ------------------------------------------------------------------ steps
    def _beam_data(self, scan: Scan) -> _Beams:
        a = np.asarray(scan.angles, dtype=np.float64)
        b = self._beam_cache
        if b is None or b.key != a.tobytes():
            b = self._beam_cache = _beams(a)
        return b

    def unexplained(self, scan: Scan) -> NDArray[np.float64]:
        """The returns ``(k, 2)`` (m) that no blocked cell of the given map explains.

        Beams that returned nothing (``inf``) or gave no reading (``nan``) have none.

        Examples
        --------
        >>> occ = np.zeros((20, 20), bool)
        >>> occ[:, 15] = True                   # a wall: column 15 spans x in [1.5, 1.6)
        >>> tr = Tracker(occ, Frame(GridMap.from_occupancy(occ, resolution=0.1)))
        >>> scan = Scan((0.5, 1.0), 0.0, np.zeros(4), np.array([1.0, 0.8, np.nan, np.inf]), 3.0)
        >>> tr.unexplained(scan).round(9).tolist()      # x = 1.5 is on the wall's face
        [[1.3, 1.0]]
        """
        return self._unexplained(scan)[0]

    def _unexplained(self, scan: Scan) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """The unexplained returns and the indices of their beams."""
        ranges = np.asarray(scan.ranges, dtype=np.float64)
        beam = np.flatnonzero(np.isfinite(ranges))
        if len(beam) == 0:
            return np.zeros((0, 2)), beam
        b = self._beam_data(scan)
        c, s = math.cos(scan.heading), math.sin(scan.heading)
        ox, oy = scan.origin
        f = self.frame
        m = self._pad
        # the returns in continuous cell coordinates of the padded map (cell (i, j)
        # centred on (i, j)): one affine map of the beams' directions
        rot = np.array([[c, s], [-s, c]])
        aff = rot * np.array([1.0, -1.0]) / f.res
        off = np.array([(ox - f.ox) / f.res - 0.5 + m,
                        f.height - (oy - f.oy) / f.res - 0.5 + m])
        r = ranges[beam, None]
        unit = b.unit[beam]
        g = (unit @ aff) * r
        g += off
        cell = np.floor(g + 0.5).astype(np.int64)
        np.minimum(np.maximum(cell, 0, out=cell), self._hi, out=cell)
        state = self._lut[cell[:, 1], cell[:, 0]]
        keep = state == 2
        amb = np.flatnonzero(state == 1)
        if len(amb):
            q = cell[amb, None, :] + self._win[None, :, :]      # (k, w, 2) cells around
            d = np.maximum(np.abs(q - g[amb, None, :]) - 0.5, 0.0)
            near = (d * d).sum(axis=2) <= self.params["static_tolerance"] ** 2
            np.minimum(np.maximum(q, 0, out=q), self._hi, out=q)
            keep[amb] = ~(near & self._padded[q[..., 1], q[..., 0]]).any(axis=1)
        k = np.flatnonzero(keep)
        pts = (unit[k] @ rot) * r[k]
        pts += (ox, oy)
        return pts, beam[k]

    def clusters(self, points: ArrayLike) -> tuple[NDArray[np.int64], int]:
        """Cluster labels of ``points`` (``-1``: in a cluster of fewer than ``min_points``).

        Returns the labels and the number of clusters kept (labelled ``0 .. n-1``).

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.1)
        >>> tr = Tracker.from_grid(g, min_points=2)
        >>> labels, n = tr.clusters([[0, 0], [0.1, 0], [5, 5], [0.25, 0], [3, 3], [3, 3.1]])
        >>> labels.tolist(), n
        ([0, 0, -1, 0, 1, 1], 2)
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        labels, n, _ = self._clusters(pts)
        return labels, n

    def _clusters(self, pts: NDArray[np.float64]) -> tuple[NDArray[np.int64], int,
                                                           NDArray[np.int64]]:
        """Labels, the number of clusters and the kept points' indices by label."""
        n = len(pts)
        if n == 0:
            return np.zeros(0, dtype=np.int64), 0, np.zeros(0, dtype=np.int64)
        pairs = cKDTree(pts).query_pairs(self.params["cluster_radius"], output_type="ndarray")
        if len(pairs) == 0:
            labels = np.arange(n, dtype=np.int64)
        else:
            # the graph both ways: its strong components are its connected components,
            # found without the transpose that an undirected search builds
            rows = pairs.T.ravel()
            cols = pairs[:, ::-1].T.ravel()
            order = np.argsort(rows, kind="stable")
            indptr = np.zeros(n + 1, dtype=np.int32)
            np.cumsum(np.bincount(rows, minlength=n), out=indptr[1:])
            graph = csr_array((np.ones(len(cols)), cols[order].astype(np.int32), indptr),
                              shape=(n, n))
            labels = connected_components(graph, directed=True, connection="strong")[1]
        kept = np.bincount(labels) >= self.params["min_points"]
        new = np.cumsum(kept) - 1
        new[~kept] = -1
        lab = new[labels]
        order = np.argsort(lab, kind="stable")
        return lab, int(kept.sum()), order[len(lab) - int(np.count_nonzero(lab >= 0)):]

    def measure(self, scan: Scan, points: ArrayLike, labels: ArrayLike, n: int,
                beams: ArrayLike | None = None) -> dict[str, NDArray[Any]]:
        """Each cluster as a disc measurement (the arrays have one row per cluster).

        Parameters
        ----------
        scan : Scan
            The scan the points came from.
        points : array_like, shape (k, 2)
        labels : array_like of int, shape (k,)
            As :meth:`clusters` gives them (``-1`` ignored), ``n`` clusters.
        n : int
        beams : array_like of int, shape (k,), optional
            The index in the scan of each point's beam: without it, no cluster is cut.

        Returns
        -------
        dict
            ``centroid (n, 2)``; ``direction (n, 2)`` (unit, sensor to centroid);
            ``fitted (n,)`` (the circle fit was accepted); ``centre (n, 2)`` and
            ``radius (n,)``: the fit's, or the centroid moved away from the sensor by
            half the extent, and that half extent; ``extent (n,)``, the chord between
            the outermost returns as seen from the sensor; ``cut (n,)`` (see the
            module notes).

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.1)
        >>> tr = Tracker.from_grid(g)
        >>> a = np.linspace(-2.5, -0.6, 12)     # an arc of the circle (3, 2), radius 0.5
        >>> arc = np.column_stack([3 + 0.5 * np.cos(a), 2 + 0.5 * np.sin(a)])
        >>> scan = Scan((3.0, 0.0), 0.0, np.zeros(0), np.zeros(0), 5.0)
        >>> m = tr.measure(scan, arc, np.zeros(12, np.int64), 1)
        >>> bool(m["fitted"][0]), m["centre"].round(6).tolist(), m["radius"].round(6).tolist()
        (True, [[3.0, 2.0]], [0.5])
        >>> flat = np.column_stack([np.linspace(2.5, 3.5, 11), np.full(11, 2.0)])
        >>> m = tr.measure(scan, flat, np.zeros(11, np.int64), 1)  # a wall: no circle
        >>> bool(m["fitted"][0]), m["centre"].round(6).tolist(), m["radius"].round(6).tolist()
        (False, [[3.0, 2.5]], [0.5])
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        lab = np.asarray(labels, dtype=np.int64).reshape(-1)
        order = np.argsort(lab, kind="stable")
        order = order[lab[order] >= 0]
        bm = None if beams is None else np.asarray(beams, dtype=np.int64).reshape(-1)
        return self._measure(scan, pts, lab, n, order, bm)._asdict()

    def _measure(self, scan: Scan, pts: NDArray[np.float64], labels: NDArray[np.int64], n: int,
                 order: NDArray[np.int64], beams: NDArray[np.int64] | None) -> _Meas:
        """:meth:`measure`, given the kept points' indices sorted by label (``order``)."""
        p = self.params
        if n == 0:
            z = np.zeros((0, 2))
            e = np.zeros(0)
            f = np.zeros(0, dtype=bool)
            return _Meas(z, z, f, z, e, e, f)
        lab = labels[order]
        q = pts[order]                                   # sorted by cluster
        cnt = np.bincount(lab, minlength=n)
        start = np.zeros(n, dtype=np.int64)
        np.cumsum(cnt[:-1], out=start[1:])
        ox, oy = scan.origin
        cen = np.add.reduceat(q, start, axis=0) / cnt[:, None]
        d = q - cen[lab]
        # Kåsa's fit on the centred points (u, v): M c = b / 2 with M the second moments
        # and b = (sum u w, sum v w), w = u^2 + v^2; then r^2 = |c|^2 + trace(M) / n
        w = (d * d).sum(axis=1)
        mom = np.add.reduceat(np.concatenate([d[:, :, None] * d[:, None, :],
                                              (w[:, None] * d)[:, :, None]], axis=2)
                              .reshape(-1, 6), start, axis=0)
        # the outermost returns by bearing from the sensor, relative to the centroid's
        rp = q - (ox, oy)
        ul = rp - d                                      # sensor to each point's centroid
        rel = np.arctan2(ul[:, 0] * rp[:, 1] - ul[:, 1] * rp[:, 0], (ul * rp).sum(axis=1))
        ends = np.lexsort((rel, lab))[np.concatenate([start, start + cnt - 1])]
        e = q[ends].tolist()
        if beams is None:
            cut = [False] * n
        else:
            b = self._beam_data(scan)
            r = np.asarray(scan.ranges, dtype=np.float64)
            eb = beams[order][ends]                      # the outermost returns' beams
            nb = np.concatenate([b.cw[eb[:n]], b.ccw[eb[n:]]])
            rn = r[np.maximum(nb, 0)]
            hidden = (nb < 0) | np.isnan(rn) | (rn < r[eb])     # nan: no reading
            cut = (hidden[:n] | hidden[n:]).tolist()
        # per cluster, in plain floats (a handful of clusters: cheaper than arrays)
        fit_pts, bulge_min = p["fit_min_points"], p["fit_min_bulge"]
        rmin, rmax = p["min_radius"], p["max_radius"]
        out = []
        for k, (cx, cy, (suu, suv, swu, _, svv, swv), c) in enumerate(
                zip(cen[:, 0].tolist(), cen[:, 1].tolist(), mom.tolist(), cnt.tolist(),
                    strict=True)):
            dx, dy = cx - ox, cy - oy
            dn = math.hypot(dx, dy) or 1e-12
            ux, uy = dx / dn, dy / dn
            (x1, y1), (x2, y2) = e[k], e[n + k]
            chx, chy = x2 - x1, y2 - y1
            extent = math.hypot(chx, chy)
            half = max(0.5 * extent, rmin)
            # the chord's normal towards the sensor; the mean distance of the points
            # from the chord along it is that of their centroid
            nx, ny = -chy / (extent or 1e-12), chx / (extent or 1e-12)
            if nx * (ox - x1) + ny * (oy - y1) < 0:
                nx, ny = -nx, -ny
            bulge = (cx - x1) * nx + (cy - y1) * ny
            det = suu * svv - suv * suv
            fitted = False
            if c >= fit_pts and bulge >= bulge_min and det > 1e-18 * (suu + svv) ** 2:
                uc = 0.5 * (swu * svv - swv * suv) / det
                vc = 0.5 * (swv * suu - swu * suv) / det
                rfit = math.sqrt(uc * uc + vc * vc + (suu + svv) / c)
                # a believable radius, and the centre beyond the points
                fitted = rmin <= rfit <= rmax and uc * ux + vc * uy > 0
            if fitted:
                out.append((cx, cy, ux, uy, True, cx + uc, cy + vc, rfit, extent, cut[k]))
            else:
                out.append((cx, cy, ux, uy, False, cx + ux * half, cy + uy * half, half, extent,
                            cut[k]))
        a = np.array(out, dtype=np.float64)
        return _Meas(a[:, 0:2], a[:, 2:4], a[:, 4] > 0, a[:, 5:7], a[:, 7], a[:, 8], a[:, 9] > 0)

    # ---------------------------------------------------------------- update
    def update(self, scan: Scan, t: float) -> list[Track]:
        """Take one scan at time ``t`` (s, not before the last); returns the confirmed tracks.

        The tracks not seen in this scan are predicted to ``t``.
        """
        t = float(t)
        if not math.isfinite(t):
            raise InvalidOption(f"scan time t must be a finite number of seconds, got {t!r}")
        if self._t is not None and t < self._t:
            raise InvalidOption(f"scan time t={t!r} is before the last update's ({self._t})")
        dt = 0.0 if self._t is None else t - self._t
        self._t = t
        self._stats["updates"] += 1
        p = self.params
        nt = len(self._id)
        if nt and dt > 0:
            if self._fq[0] != dt:
                self._fq = (dt, *_transition(dt, p["accel_std"]))
            _, f, q = self._fq
            self._x = self._x @ f.T
            self._p = f @ self._p @ f.T + q
        pts, beams = self._unexplained(scan)
        labels, nm, order = self._clusters(pts)
        seen = np.zeros(nt, dtype=bool)
        meas = self._measure(scan, pts, labels, nm, order, beams)
        # a cluster wider than the largest disc is no disc (an unmapped wall, a row of
        # boxes): it is left to the known map, never tracked
        wide = meas.extent > 2.0 * p["max_radius"]
        label_of = np.arange(nm)                # measurement -> its cluster's label
        if wide.any():
            meas = _Meas(*(a[~wide] for a in meas))
            label_of = np.flatnonzero(~wide)
            nm = int(meas.extent.shape[0])
        meas_track = np.zeros(nm, dtype=np.int64)          # measurement -> track id
        born_from = np.arange(nm)
        if nm and nt:
            rad = self._rad
            # z[i, j]: measurement i as track j sees it (a centre not fitted: the centroid
            # moved by j's radius), of variance rv[i, j]
            fit = meas.fitted[:, None, None]
            moved = meas.centroid[:, None, :] + meas.direction[:, None, :] * rad[None, :, None]
            z = np.where(fit, meas.centre[:, None, :], moved)
            rv = p["meas_std"] ** 2 + np.where((meas.cut & ~meas.fitted)[:, None],
                                               rad[None, :] ** 2, 0.0)
            e = z - self._x[None, :, :2]
            s00 = self._p[:, 0, 0] + rv
            s11 = self._p[:, 1, 1] + rv
            s01 = self._p[:, 0, 1]
            sdet = s00 * s11 - s01 * s01
            ex, ey = e[:, :, 0], e[:, :, 1]
            d2 = (s11 * ex * ex - 2.0 * s01 * ex * ey + s00 * ey * ey) / sdet
            gated = d2 <= p["gate"]
            rows, cols = linear_sum_assignment(np.where(gated, d2, 1e12))
            ok = gated[rows, cols]
            mi, tj = rows[ok], cols[ok]
            if len(tj):
                self._correct(tj, z[mi, tj], rv[mi, tj], meas, mi)
                seen[tj] = True
                meas_track[mi] = self._id[tj]
            free = ~gated.any(axis=1)
            free[mi] = False
            born_from = np.flatnonzero(free)
        if nt:
            missed = ~seen
            if missed.any():
                missed[missed] = self._visible(scan, np.flatnonzero(missed))
            self._miss = np.where(seen, 0, self._miss + missed)
            self._unseen = np.where(seen, 0, self._unseen + 1)
            dead = np.where(self._conf,
                            (self._miss >= p["max_misses"]) | (self._unseen >= p["max_hidden"]),
                            self._unseen >= p["tentative_misses"])
            if dead.any():
                self._stats["deaths"] += int(dead.sum())
                self._keep(~dead)
        if len(born_from):
            meas_track[born_from] = self._next_id + np.arange(len(born_from))
            self._birth(meas, born_from, t)
        # which track each beam's return went to
        cluster_track = np.zeros(max(int(labels.max(initial=-1)) + 1, 0), dtype=np.int64)
        cluster_track[label_of] = meas_track
        bt = np.zeros(len(scan.ranges), dtype=np.int64)
        on = labels >= 0
        bt[beams[on]] = cluster_track[labels[on]]
        self._beam_track = bt
        return self._snapshot(confirmed_only=True)

    @property
    def beam_track(self) -> NDArray[np.int64]:
        """Per beam of the last scan, the id of the track its return went to (0: none).

        A return goes to a track when its cluster was associated with the track or
        started it; returns the map explains, small clusters and clusters too wide for
        a disc go to none.
        """
        return self._beam_track

    def _visible(self, scan: Scan, j: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Whether the scan could have seen tracks ``j`` (see the module notes)."""
        ox, oy = scan.origin
        dx, dy = self._x[j, 0] - ox, self._x[j, 1] - oy
        d = np.hypot(dx, dy)
        r = self._rad[j]
        near = d - r
        half = np.arcsin(np.clip(r / np.maximum(d, 1e-12), 0.0, 1.0))
        diff = (scan.heading + np.asarray(scan.angles))[None, :] - np.arctan2(dy, dx)[:, None]
        towards = np.abs((diff + math.pi) % (2.0 * math.pi) - math.pi) <= half[:, None]
        # (nan: no reading, reaches nowhere)
        reach = np.asarray(scan.ranges)[None, :] >= (near - self.params["cluster_radius"])[:, None]
        n_towards = towards.sum(axis=1)
        n_reach = (towards & reach).sum(axis=1)
        inside = near <= 0.0                                  # the sensor in the disc
        return inside | ((n_towards > 0) & (2 * n_reach >= n_towards) & (near <= scan.max_range))

    def _correct(self, j: NDArray[np.int64], z: NDArray[np.float64], rv: NDArray[np.float64],
                 meas: _Meas, i: NDArray[np.int64]) -> None:
        """Kalman update of tracks ``j`` by clusters ``i``: measurements ``z``, variances ``rv``."""
        pm = self._p[j]
        s00 = pm[:, 0, 0] + rv
        s11 = pm[:, 1, 1] + rv
        s01 = pm[:, 0, 1]
        sinv = np.empty((len(j), 2, 2))
        det = s00 * s11 - s01 * s01
        sinv[:, 0, 0] = s11 / det
        sinv[:, 1, 1] = s00 / det
        sinv[:, 0, 1] = sinv[:, 1, 0] = -s01 / det
        k = pm[:, :, :2] @ sinv                                       # (k, 4, 2)
        self._x[j] += (k @ (z - self._x[j, :2])[:, :, None])[:, :, 0]
        pn = pm - k @ pm[:, :2, :]
        self._p[j] = 0.5 * (pn + pn.transpose(0, 2, 1))
        hits = self._hits[j] + 1
        self._hits[j] = hits
        newly = (hits >= self.params["confirm_hits"]) & ~self._conf[j]
        if newly.any():
            self._stats["tracks_confirmed"] += int(newly.sum())
            self._conf[j] |= newly
        # the radius: a fitted one, or half the extent of an arc that was not cut
        use = meas.fitted[i] | ~meas.cut[i]
        nr = self._nrad[j] + use
        self._nrad[j] = nr
        gain = np.where(use, 1.0 / np.minimum(np.maximum(nr, 1), _WINDOW), 0.0)
        self._rad[j] += gain * (meas.radius[i] - self._rad[j])

    def _keep(self, mask: NDArray[np.bool_]) -> None:
        for name in ("_x", "_p", "_id", "_hits", "_miss", "_unseen", "_born", "_rad", "_nrad",
                     "_conf", "_origin"):
            setattr(self, name, getattr(self, name)[mask])

    def _birth(self, meas: _Meas, i: NDArray[np.int64], t: float) -> None:
        k = len(i)
        p = self.params
        x = np.zeros((k, 4))
        x[:, :2] = meas.centre[i]
        loose = meas.cut[i] & ~meas.fitted[i]
        cov = np.zeros((k, 4, 4))
        cov[:, 0, 0] = cov[:, 1, 1] = p["meas_std"] ** 2 + np.where(loose, meas.radius[i] ** 2,
                                                                    0.0)
        cov[:, 2, 2] = cov[:, 3, 3] = p["init_speed_std"] ** 2
        conf = np.full(k, p["confirm_hits"] <= 1)
        self._stats["births"] += k
        self._stats["tracks_confirmed"] += int(conf.sum())
        self._x = np.concatenate([self._x, x])
        self._p = np.concatenate([self._p, cov])
        self._id = np.concatenate([self._id, np.arange(self._next_id, self._next_id + k)])
        self._next_id += k
        self._hits = np.concatenate([self._hits, np.ones(k, dtype=np.int64)])
        self._miss = np.concatenate([self._miss, np.zeros(k, dtype=np.int64)])
        self._unseen = np.concatenate([self._unseen, np.zeros(k, dtype=np.int64)])
        self._born = np.concatenate([self._born, np.full(k, t)])
        self._rad = np.concatenate([self._rad, meas.radius[i]])
        self._nrad = np.concatenate([self._nrad, np.ones(k, dtype=np.int64)])
        self._conf = np.concatenate([self._conf, conf])
        self._origin = np.concatenate([self._origin, meas.centre[i]])

    # --------------------------------------------------------------- reading
    def _snapshot(self, confirmed_only: bool) -> list[Track]:
        t = 0.0 if self._t is None else self._t
        ks = np.flatnonzero(self._conf) if confirmed_only else range(len(self._id))
        x = self._x.tolist()
        return [Track(int(self._id[k]), x[k][0], x[k][1], x[k][2], x[k][3],
                      float(self._rad[k]), self._p[k].copy(), int(self._hits[k]),
                      int(self._miss[k]), t - float(self._born[k]), bool(self._conf[k]),
                      int(self._unseen[k]), t,
                      (float(self._origin[k, 0]), float(self._origin[k, 1])))
                for k in ks]

    def restart_origin(self, ids: Any) -> None:
        """Make the present centre of each track in ``ids`` its :attr:`Track.origin`."""
        want = np.isin(self._id, np.asarray(list(ids), dtype=np.int64))
        self._origin[want] = self._x[want, :2]

    @property
    def tracks(self) -> list[Track]:
        """Every live track, tentative ones too, in the order of birth."""
        return self._snapshot(confirmed_only=False)

    @property
    def stats(self) -> dict[str, int]:
        """Counts since the tracker was made.

        ``updates``; ``births`` (tracks started), ``deaths`` (tracks deleted),
        ``tracks_confirmed`` (tracks ever confirmed); ``active`` (live tracks) and
        ``confirmed`` (live confirmed tracks).
        """
        return {**self._stats, "active": len(self._id), "confirmed": int(self._conf.sum())}

    def predict(self, track: Track, dt: float) -> tuple[float, float, float]:
        """Where ``track`` is ``dt`` seconds after its estimate, at constant velocity.

        Returns ``(x, y, radius_grown)``: the radius grown by two standard deviations
        of the predicted position (along its worst direction), under this tracker's
        motion model.

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.1)
        >>> tr = Track(1, 1.0, 2.0, 0.5, 0.0, 0.3, np.diag([1e-4, 1e-4, 0.0, 0.0]),
        ...            5, 0, 0.5, True, 0, 0.5)
        >>> x, y, r = Tracker.from_grid(g, accel_std=0.0).predict(tr, 2.0)
        >>> round(x, 6), round(y, 6), round(r, 6)
        (2.0, 2.0, 0.32)
        """
        dt = float(dt)
        if not (math.isfinite(dt) and dt >= 0):
            raise InvalidOption(f"predict dt must be a finite number >= 0, got {dt!r}")
        f, q = _transition(dt, self.params["accel_std"])
        pm = f @ np.asarray(track.cov, dtype=np.float64) @ f.T + q
        return (track.x + dt * track.vx, track.y + dt * track.vy,
                track.radius + 2.0 * _sigma_max(pm))

    def __repr__(self) -> str:
        s = self.stats
        return f"Tracker({s['active']} tracks, {s['confirmed']} confirmed)"
