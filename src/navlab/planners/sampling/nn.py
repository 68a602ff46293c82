"""Nearest neighbours of a growing point set, on scipy's k-d tree.

:class:`scipy.spatial.cKDTree` is built once over a fixed set of points; a tree of a
sampling planner grows by one point per iteration. :class:`GrowingNeighbors` keeps a
k-d tree over the first points and a list of the points added since, scanned
exhaustively in one compiled loop, and rebuilds the tree when the list grows past
``max(8192, size of the tree)`` (so the rebuilds cost ``O(n log n)`` in all, as the
tree's own construction does). Every answer is exact: the union of the tree's and the
list's.

Why so long a list: from Python one ``cKDTree.query`` of a single point costs about
65 us of call overhead (scipy 1.17, measured on this project's machine) and
``query_ball_point`` about 22 us, while the compiled scan of 8192 points takes a few
microseconds; so the tree only pays for itself on large sets.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.jit import njit

__all__ = ["GrowingNeighbors"]

_MIN_BUFFER = 8192
_C: dict[str, Any] = {"cache": True, "nogil": True}


@njit(**_C)
def _scan_nearest(pts: Any, lo: int, hi: int, x: float, y: float
                  ) -> tuple[int, float]:  # pragma: no cover - compiled
    best = np.inf
    bi = -1
    for i in range(lo, hi):
        d = (pts[i, 0] - x) ** 2 + (pts[i, 1] - y) ** 2
        if d < best:
            best = d
            bi = i
    return bi, best


@njit(**_C)
def _scan_within(pts: Any, lo: int, hi: int, x: float, y: float, r2: float
                 ) -> Any:  # pragma: no cover - compiled
    out = np.empty(hi - lo, dtype=np.int64)
    n = 0
    for i in range(lo, hi):
        if (pts[i, 0] - x) ** 2 + (pts[i, 1] - y) ** 2 <= r2:
            out[n] = i
            n += 1
    return out[:n]


class GrowingNeighbors:
    """Exact nearest, k-nearest and radius queries over points added one at a time.

    Examples
    --------
    >>> nn = GrowingNeighbors()
    >>> for p in [(0, 0), (3, 0), (0, 4), (5, 5)]:
    ...     _ = nn.add(p)
    >>> nn.nearest((2.9, 0.2)), sorted(nn.within((0, 0), 4.0).tolist())
    (1, [0, 1, 2])
    >>> nn.knearest((0, 0), 2).tolist()
    [0, 1]
    """

    def __init__(self, capacity: int = 1024):
        self.points = np.empty((max(int(capacity), 16), 2), dtype=np.float64)
        self.n = 0
        self._tree = None
        self._tree_n = 0

    def __len__(self) -> int:
        return self.n

    def add(self, p: ArrayLike) -> int:
        """Add a point; returns its index."""
        if self.n == len(self.points):
            self.points = np.resize(self.points, (2 * len(self.points), 2))
        i = self.n
        if isinstance(p, tuple):
            self.points[i, 0], self.points[i, 1] = p
        else:
            q = np.asarray(p, dtype=np.float64).reshape(2)
            self.points[i, 0] = q[0]
            self.points[i, 1] = q[1]
        self.n += 1
        if self.n - self._tree_n > max(_MIN_BUFFER, self._tree_n):
            self._rebuild()
        return i

    def _rebuild(self) -> None:
        from scipy.spatial import cKDTree

        self._tree = cKDTree(self.points[: self.n].copy())
        self._tree_n = self.n

    def _buffer(self) -> NDArray[np.float64]:
        return self.points[self._tree_n: self.n]

    def nearest(self, p: ArrayLike) -> int:
        """Index of the nearest point (ties: the lower index)."""
        x, y = (float(p[0]), float(p[1])) if isinstance(p, tuple) else \
            (float(v) for v in np.asarray(p, dtype=np.float64).reshape(2))
        best, bi = np.inf, -1
        if self._tree is not None:
            d, i = self._tree.query((x, y))
            best, bi = float(d), int(i)
        if self.n > self._tree_n:
            j, dd = _scan_nearest(self.points, self._tree_n, self.n, x, y)
            if dd < best * best:
                bi = int(j)
        return bi

    def within(self, p: ArrayLike, r: float) -> NDArray[np.int64]:
        """Indices of the points within distance ``r`` (inclusive), unordered."""
        x, y = (float(p[0]), float(p[1])) if isinstance(p, tuple) else \
            (float(v) for v in np.asarray(p, dtype=np.float64).reshape(2))
        buf = _scan_within(self.points, self._tree_n, self.n, x, y, float(r) * float(r)) \
            if self.n > self._tree_n else None
        if self._tree is None:
            return buf if buf is not None else np.zeros(0, dtype=np.int64)
        hits = np.array(self._tree.query_ball_point((x, y), r), dtype=np.int64)
        return hits if buf is None or not len(buf) else np.concatenate([hits, buf])

    def knearest(self, p: ArrayLike, k: int) -> NDArray[np.int64]:
        """Indices of the ``k`` nearest points, nearest first (fewer if there are fewer)."""
        q = np.asarray(p, dtype=np.float64).reshape(2)
        k = min(int(k), self.n)
        if k <= 0:
            return np.zeros(0, dtype=np.int64)
        idx_l, d_l = [], []
        if self._tree is not None:
            kk = min(k, self._tree_n)
            d, i = self._tree.query(q, k=kk)
            idx_l.append(np.atleast_1d(i).astype(np.int64))
            d_l.append(np.atleast_1d(d))
        buf = self._buffer()
        if len(buf):
            idx_l.append(np.arange(self._tree_n, self.n, dtype=np.int64))
            d_l.append(np.hypot(buf[:, 0] - q[0], buf[:, 1] - q[1]))
        idx = np.concatenate(idx_l)
        d = np.concatenate(d_l)
        order = np.lexsort((idx, d))[:k]
        return idx[order]
