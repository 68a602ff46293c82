r"""What the robot knows of the world: its map, learned from its scans.

Two layers, as in a ROS costmap: the **static** layer is the map it was given; the
**observed** layer holds what its range scans saw, as a log-odds occupancy grid
(Moravec and Elfes 1985; Thrun, Burgard and Fox, *Probabilistic Robotics*, ch. 9).
A return raises the log-odds of the cell just beyond the beam's end (inside the
obstacle surface it hit) by ``hit``; each cell a beam crosses before that, up to a
margin short of the return (or to the full range when nothing returned), is seen free
and lowered by ``miss`` (once per scan, however many beams cross it; a cell both hit
and crossed in one scan counts as hit). Log-odds stay within ``clamp``, so that a
wall seen for a minute goes again within a few scans once it is gone, and one noisy
return or a person passing leaves no permanent wall: a cell is an obstacle of the
observed layer while its log-odds are above 0 (probability one half). The binary
:attr:`KnownMap.observed` is that view of it, for the planners.

The static layer is never cleared unless asked (``clear_static``): a scan may lie
(noise), a map is the robot's prior. The known map is ``static | observed``.

Every change of the binary view bumps :attr:`KnownMap.version`, so planners and
controllers rebuild their derived layers (C-space, navigation function) only when the
map changed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.jit import njit
from navlab.geometry.frame import Frame
from navlab.geometry.raycast import EPS, _walk
from navlab.robot.scan import Scan

__all__ = ["KnownMap"]


@njit(cache=True, nogil=True)
def _append(rows: Any, n: int, i: int, j: int) -> Any:  # pragma: no cover
    """``rows`` with ``(i, j)`` written at row ``n`` (a copy twice as long when full)."""
    if n == rows.shape[0]:
        grown = np.empty((2 * n + 256, 2), dtype=np.int64)
        grown[:n] = rows[:n]
        rows = grown
    rows[n, 0] = i
    rows[n, 1] = j
    return rows


@njit(cache=True, nogil=True)
def _update(static: Any, observed: Any, logodds: Any, stamp: Any, missed_at: Any,
            scan_no: int, clear_static: bool, seg: Any, hit: Any, clear_to: Any,
            explain_from: Any, known: Any, cells: Any, tin: Any, tout: Any, l_hit: float,
            l_miss: float, lo: float, hi: float) -> None:  # pragma: no cover
    """Lower the log-odds along each beam up to the fraction ``clear_to``, raise the hits'.

    A beam with a hit (``hit[k, 0] >= 0``) runs to ``2 depth`` beyond its return. Its
    return is *explained* when a cell it crosses beyond the fraction ``explain_from``
    (``2 depth`` short of the return) is an obstacle of ``known`` (the given map's,
    before this scan) or lies off the map: then it marks nothing. Each cell is updated
    once: ``stamp`` (zeros on entry, left zero on exit) holds 1 for seen free, 2 for hit.
    A cell seen free gets ``scan_no`` in ``missed_at``.
    """
    h, w = static.shape
    mark = np.zeros(seg.shape[0], dtype=np.bool_)
    touched = np.empty((256, 2), dtype=np.int64)
    nt = 0
    for k in range(seg.shape[0]):
        n, _ = _walk(seg[k, 0], seg[k, 1], seg[k, 2], seg[k, 3], False, EPS, static, False,
                     False, cells, tin, tout)
        explained = False
        for m in range(n):
            i, j = cells[m, 0], cells[m, 1]
            inside = 0 <= i < w and 0 <= j < h
            if tout[m] <= clear_to[k] and inside and stamp[j, i] == 0:
                stamp[j, i] = 1
                touched = _append(touched, nt, i, j)
                nt += 1
                if clear_static:
                    static[j, i] = False
            if hit[k, 0] >= 0 and tout[m] > explain_from[k] and (not inside or known[j, i]):
                explained = True
        mark[k] = hit[k, 0] >= 0 and not explained
    for k in range(seg.shape[0]):
        if mark[k]:
            i, j = hit[k, 0], hit[k, 1]
            if 0 <= i < w and 0 <= j < h:
                if stamp[j, i] == 0:
                    touched = _append(touched, nt, i, j)
                    nt += 1
                stamp[j, i] = 2
    for q in range(nt):
        i, j = touched[q, 0], touched[q, 1]
        if stamp[j, i] == 2:
            logodds[j, i] = min(logodds[j, i] + l_hit, hi)
        else:
            logodds[j, i] = max(logodds[j, i] + l_miss, lo)
            missed_at[j, i] = scan_no
        observed[j, i] = logodds[j, i] > 0.0
        stamp[j, i] = 0


class KnownMap:
    """The robot's map: the given map plus what its scans marked and cleared.

    Parameters
    ----------
    grid : GridMap
        The map given to the robot (resolution required).
    clear_static : bool, default False
        Let scans clear obstacles of the given map too.
    depth : float, default 1e-6
        Metres. A return marks the cell ``depth`` beyond it along the beam, and
        clearing stops ``depth`` short of it. Without noise a return lies on the face
        of the square it entered, so a tiny depth marks exactly that square. With
        range noise of standard deviation ``s`` the navigator uses ``3 s + 1e-6``: a
        return that is short by less than that still marks the obstacle's cell, not the
        free cell in front of it (which a noisy scan would otherwise fill, narrowing
        every corridor), and a long one does not clear it. A return *explained* by
        the given map (an obstacle of the static layer, or the map edge, within
        ``2 depth`` of it along the beam) marks nothing: the rare return short by more
        than ``3 s`` in front of a mapped wall does not put a phantom cell before it.
        (Observed obstacles explain nothing: a beam grazing a new obstacle's curve
        crosses the cells already marked on it, and must still mark its own.) (A return on
        a new obstacle near a corner can still mark the neighbouring cell: the price
        of noise.)
    hit, miss : float, default 0.85, -0.4
        The log-odds a return adds to its cell, and a beam crossing a cell (these are
        an inverse sensor model's ``log(p / (1 - p))`` for ``p`` = 0.7 and 0.4). One
        return makes an unknown cell an obstacle; after it, three scans that see it free
        clear it.
    clamp : (float, float), default (-2.0, 3.5)
        The log-odds stay in this range (probabilities 0.12 to 0.97): however long a
        wall was seen, nine free scans clear it; however long a cell was seen free, three
        returns mark it.

    Examples
    --------
    >>> from navlab.robot.scan import Scan
    >>> g = GridMap.from_occupancy(np.zeros((5, 10), bool), resolution=0.1)
    >>> km = KnownMap(g)
    >>> scan = Scan((0.05, 0.25), 0.0, np.array([0.0]), np.array([0.5]), 1.0)
    >>> km.integrate(scan).tolist()      # the cell beyond 0.55 m is marked
    [[5, 2, 1]]
    >>> km.version, bool(km.occupancy[2, 5])
    (1, True)
    >>> float(km.logodds[2, 5]), float(km.logodds[2, 3])      # hit once, seen free once
    (0.85, -0.4)
    """

    def __init__(self, grid: GridMap, *, clear_static: bool = False,
                 depth: float = 1e-6, hit: float = 0.85, miss: float = -0.4,
                 clamp: tuple[float, float] = (-2.0, 3.5)) -> None:
        lo, hi = (float(c) for c in clamp)
        if not (hit > 0 and miss < 0 and lo < 0 < hi):
            raise InvalidOption(f"log-odds need hit > 0 > miss and clamp low < 0 < high, got "
                                f"hit={hit}, miss={miss}, clamp={clamp}")
        self.frame = Frame(grid)
        self.base = grid
        self.static = np.array(grid.occupancy, dtype=bool, copy=True)
        self.observed = np.zeros(grid.shape, dtype=bool)
        self.logodds = np.zeros(grid.shape, dtype=np.float64)
        self.hit, self.miss, self.clamp = float(hit), float(miss), (lo, hi)
        self._stamp = np.zeros(grid.shape, dtype=np.int8)
        #: scans integrated so far; :attr:`missed_at` holds, per cell, the number of the
        #: last scan (1, 2, ...) that saw it free (-1: none)
        self.scans = 0
        self.missed_at = np.full(grid.shape, -1, dtype=np.int32)
        self.clear_static = bool(clear_static)
        self.depth = float(depth)
        self.version = 0
        self._grid: GridMap | None = grid
        self._buf = np.empty((0, 2), dtype=np.int64)

    @property
    def occupancy(self) -> NDArray[np.bool_]:
        """``static | observed`` (a new array)."""
        return self.static | self.observed

    @property
    def probability(self) -> NDArray[np.float64]:
        """The observed layer's occupancy probability per cell (0.5: never seen)."""
        return 1.0 / (1.0 + np.exp(-self.logodds))

    def _in_map(self, cells: Any) -> tuple[NDArray[np.int64], NDArray[np.bool_]]:
        """Cells ``(x, y)`` as rows, and which of them are on the map."""
        c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        h, w = self.logodds.shape
        return c, (c[:, 0] >= 0) & (c[:, 1] >= 0) & (c[:, 0] < w) & (c[:, 1] < h)

    def seen_free(self, cells: Any, below: float | None = None) -> NDArray[np.bool_]:
        """Whether each cell ``(x, y)`` (rows; ``-1``: none) has log-odds at most ``below``.

        Default ``2 miss``: seen free in at least two scans, and not hit since. Cells off
        the map (or ``-1``) are not.
        """
        c, ok = self._in_map(cells)
        out = np.zeros(len(c), dtype=bool)
        lim = 2.0 * self.miss if below is None else float(below)
        out[ok] = self.logodds[c[ok, 1], c[ok, 0]] <= lim + 1e-9
        return out

    def seen_free_since(self, cells: Any, scan_no: Any) -> NDArray[np.bool_]:
        """Whether each cell ``(x, y)`` was seen free by a scan numbered above ``scan_no``.

        ``scan_no`` is one number or one per cell (a value of :attr:`scans`: the scans
        integrated after it count). Cells off the map (or ``-1``) are not.

        Examples
        --------
        >>> from navlab.robot.scan import Scan
        >>> km = KnownMap(GridMap.from_occupancy(np.zeros((5, 10), bool), resolution=0.1))
        >>> before = km.scans
        >>> _ = km.integrate(Scan((0.05, 0.25), 0.0, np.array([0.0]), np.array([0.5]), 1.0))
        >>> km.seen_free_since([(3, 2), (5, 2)], before).tolist()     # crossed; hit
        [True, False]
        >>> km.seen_free_since([(3, 2)], km.scans).tolist()           # not since the last
        [False]
        """
        c, ok = self._in_map(cells)
        since = np.broadcast_to(np.asarray(scan_no, dtype=np.int64), (len(c),))
        out = np.zeros(len(c), dtype=bool)
        out[ok] = self.missed_at[c[ok, 1], c[ok, 0]] > since[ok]
        return out

    def hit_cells(self, scan: Scan) -> NDArray[np.int64]:
        """The cell ``(x, y)`` each beam's return would mark (``-1, -1``: no return)."""
        f = self.frame
        a = scan.heading + scan.angles
        hit = np.isfinite(scan.ranges) & scan.valid
        at = np.where(hit, scan.ranges + self.depth, 0.0)
        ox, oy = scan.origin
        hx = ox + at * np.cos(a)
        hy = oy + at * np.sin(a)
        cells = np.stack([np.floor((hx - f.ox) / f.res),
                          f.height - 1 - np.floor((hy - f.oy) / f.res)], axis=1)
        return np.where(hit[:, None], cells, -1).astype(np.int64)

    @property
    def grid(self) -> GridMap:
        """The known map as a :class:`GridMap` (one object per version)."""
        if self._grid is None:
            self._grid = self.base.replace(occupancy=self.occupancy,
                                           name=f"{self.base.name} (known)".strip())
        return self._grid

    def integrate(self, scan: Scan, skip: NDArray[np.bool_] | None = None) -> NDArray[np.int64]:
        """Mark and clear from one scan; returns the changed cells ``(x, y, blocked)``.

        ``skip`` (one flag per beam): beams whose return marks nothing (it hit something
        that moves, which the known map must not keep); they still clear the cells
        before their return.
        """
        f = self.frame
        valid = scan.valid
        noskip = np.zeros(scan.angles.size, dtype=bool) if skip is None else np.asarray(
            skip, dtype=bool)
        if not valid.all():  # beams with no reading (nearer than min_range) say nothing
            scan = scan._replace(angles=scan.angles[valid], ranges=scan.ranges[valid])
            noskip = noskip[valid]
        n = scan.angles.size
        if n == 0:
            return np.zeros((0, 3), dtype=np.int64)
        a = scan.heading + scan.angles
        hit = np.isfinite(scan.ranges)
        d = self.depth
        # a beam with a return runs to 2 depth beyond it; the cell depth beyond it is the
        # one marked; clearing stops depth short of it; the return is explained by a known
        # obstacle of the given map within [r - 2 depth, r + 2 depth]
        end = np.where(hit, scan.ranges + 2.0 * d, scan.max_range)
        reach = np.where(hit, np.maximum(scan.ranges - d, 0.0), scan.max_range)
        ox, oy = scan.origin
        c = f.to_cell((ox, oy))
        seg = np.empty((n, 4))
        seg[:, 0], seg[:, 1] = c[0], c[1]
        length = end / f.res
        seg[:, 2] = c[0] + length * np.cos(-a)
        seg[:, 3] = c[1] + length * np.sin(-a)
        safe = np.maximum(end, 1e-300)
        frac = np.where(end > 0, reach / safe, 0.0)
        explain = np.where(hit, np.maximum(np.where(hit, scan.ranges, 0.0) - 2.0 * d, 0.0) / safe,
                           2.0)
        # the marked cell: just beyond the return, inside the surface it hit
        cells_hit = self.hit_cells(scan)
        cells_hit[noskip] = -1
        cap = 8 * (int(np.max(length)) + 4)
        if self._buf.shape[0] < cap:
            self._buf = np.empty((cap, 2), dtype=np.int64)
        tin = np.empty(self._buf.shape[0])
        tout = np.empty(self._buf.shape[0])
        before = self.static | self.observed
        self.scans += 1
        _update(self.static, self.observed, self.logodds, self._stamp, self.missed_at,
                self.scans, self.clear_static,
                np.ascontiguousarray(seg),
                np.ascontiguousarray(cells_hit), np.ascontiguousarray(frac),
                np.ascontiguousarray(explain),
                self.static.copy() if self.clear_static else self.static,  # as it was
                self._buf, tin, tout, self.hit, self.miss, self.clamp[0], self.clamp[1])
        after = self.static | self.observed
        rows_c, cols_c = np.nonzero(before != after)
        if len(rows_c):
            self.version += 1
            self._grid = None
        return np.stack([cols_c, rows_c, after[rows_c, cols_c].astype(np.int64)], axis=1)

    def clear_discs(self, xy: Any, radius: Any) -> NDArray[np.int64]:
        """Clear the observed cells that discs overlap (where something that moves is now).

        The given map is never cleared. Returns the changed cells ``(x, y, blocked)``.

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((5, 10), bool), resolution=0.1)
        >>> km = KnownMap(g)
        >>> km.mark_cells([(5, 2), (9, 0)])
        2
        >>> km.clear_discs([[0.55, 0.25]], [0.1]).tolist()
        [[5, 2, 0]]
        """
        pts = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        rad = np.asarray(radius, dtype=np.float64).reshape(-1)
        f = self.frame
        out = []
        h, w = self.observed.shape
        for (cx, cy), r in zip(pts.tolist(), rad.tolist(), strict=True):
            i0 = max(math.floor((cx - r - f.ox) / f.res), 0)
            i1 = min(math.floor((cx + r - f.ox) / f.res), w - 1)
            b0 = max(math.floor((cy - r - f.oy) / f.res), 0)   # rows from the bottom
            b1 = min(math.floor((cy + r - f.oy) / f.res), h - 1)
            if i0 > i1 or b0 > b1:
                continue
            ii = np.arange(i0, i1 + 1)
            bb = np.arange(b0, b1 + 1)
            # the nearest point of each cell's square to the centre
            dx = np.maximum(np.maximum(f.ox + ii * f.res - cx, cx - f.ox - (ii + 1) * f.res), 0)
            dy = np.maximum(np.maximum(f.oy + bb * f.res - cy, cy - f.oy - (bb + 1) * f.res), 0)
            inside = dy[:, None] ** 2 + dx[None, :] ** 2 < r * r
            jj = h - 1 - bb
            sub = self.observed[jj[:, None], ii[None, :]] & inside
            if sub.any():
                rj, ci = np.nonzero(sub)
                cols, rows = ii[ci], jj[rj]
                self.observed[rows, cols] = False
                self.logodds[rows, cols] = np.minimum(self.logodds[rows, cols], 0.0)
                still = self.static[rows, cols]
                gone = ~still
                out.append(np.stack([cols[gone], rows[gone], np.zeros(int(gone.sum()),
                                                                      np.int64)], axis=1))
        if not out:
            return np.zeros((0, 3), dtype=np.int64)
        changed = np.concatenate(out).astype(np.int64)
        if len(changed):
            self.version += 1
            self._grid = None
        return changed

    def mark_cells(self, cells: Any) -> int:
        """Mark cells ``(x, y)`` as obstacles (a bumper contact, say); returns how many changed."""
        c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
        h, w = self.observed.shape
        ok = (c[:, 0] >= 0) & (c[:, 1] >= 0) & (c[:, 0] < w) & (c[:, 1] < h)
        c = c[ok]
        occ = self.static | self.observed
        new = ~occ[c[:, 1], c[:, 0]]
        self.observed[c[:, 1], c[:, 0]] = True
        self.logodds[c[:, 1], c[:, 0]] = self.clamp[1]     # a touch is certain
        if new.any():
            self.version += 1
            self._grid = None
        return int(new.sum())

    def differs_from_truth(self, true: NDArray[np.bool_]) -> int:
        """How many cells the robot has wrong (for reports)."""
        return int(((self.static | self.observed) ^ true).sum())

    def __repr__(self) -> str:
        return (f"KnownMap({self.base.width}x{self.base.height}, version {self.version}, "
                f"{int(self.observed.sum())} observed)")
