r"""The navigation function: the cost-to-go from the goal over the robot's known map.

NF1 of Barraquand and Latombe, as the global dynamic window approach uses it (Brock
and Khatib 1999): a wavefront (here Dijkstra with octile moves,
:func:`navlab.distance_field`) from the goal over the known map with its obstacles
grown by the robot's radius, in metres. It has no local minima: from every cell that
can reach the goal, some neighbour is lower. It is brought up to date only when the
known map changes (its :attr:`~navlab.perception.known_map.KnownMap.version`), and then
incrementally: growing the obstacles (a Euclidean distance transform of the whole map,
most of a rebuild's time) is redone only in a window round the changed cells, the
radius plus a cell beyond them, from the obstacles within a radius and a cell more (no
other can reach the window); the same cells as growing the whole map
(:class:`~navlab.cspace.CSpace`), to the last one. The wavefront is repaired too, as a
dynamic shortest-path tree is (Ramalingam and Reps 1996; the "raise" and "lower" waves
of D* and of Kalra, Ferguson and Stentz's dynamic brushfire, 2006): the cells whose
cost-to-go went through a cell now blocked, found in order of their old cost, are
raised to infinity; then a Dijkstra from the cells round them and round the cells now
free lowers every cost that can go down. The result is the wavefront run afresh, to
rounding (1e-9 m).

Values between cell centres are bilinear over the finite corners; the descent
direction is minus the gradient of that interpolant.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.grid import GridMap
from navlab.core.jit import njit
from navlab.perception.known_map import KnownMap
from navlab.planners.graph._core import heap_pop, heap_push

__all__ = ["NavigationFunction"]

_DI = np.array([1, -1, 0, 0, 1, 1, -1, -1], dtype=np.int64)
_DJ = np.array([0, 0, 1, -1, 1, -1, 1, -1], dtype=np.int64)
_COST = np.array([1.0, 1.0, 1.0, 1.0] + [math.sqrt(2.0)] * 4)


@njit(cache=True, nogil=True)
def _edge(blk: Any, j: int, i: int, d: int, h: int, w: int) -> int:  # pragma: no cover
    """The neighbour of cell ``(j, i)`` in direction ``d`` if the move is allowed, else -1.

    Octile moves between free cells; a diagonal needs both orthogonal cells free (no
    corner cutting, :class:`~navlab.core.problem.MoveModel`'s default).
    """
    jj, ii = j + _DJ[d], i + _DI[d]
    if jj < 0 or ii < 0 or jj >= h or ii >= w or blk[jj, ii]:
        return -1
    if d >= 4 and (blk[j, ii] or blk[jj, i]):
        return -1
    return jj * w + ii


@njit(cache=True, nogil=True)
def _interpolate(field: Any, cx: Any, cy: Any, res: float, out_v: Any,
                 out_a: Any) -> None:  # pragma: no cover
    """Bilinear values and descent directions at continuous cell coordinates."""
    h, w = field.shape
    vals = np.empty(4)
    wts = np.empty(4)
    for n in range(len(cx)):
        i0 = int(np.floor(cx[n]))
        j0 = int(np.floor(cy[n]))
        fx = cx[n] - i0
        fy = cy[n] - j0
        wts[0] = (1 - fx) * (1 - fy)
        wts[1] = fx * (1 - fy)
        wts[2] = (1 - fx) * fy
        wts[3] = fx * fy
        any_fin = False
        top = -np.inf
        least = np.inf
        wsum = 0.0
        acc = 0.0
        for k in range(4):
            ii = i0 + (k & 1)
            jj = j0 + (k >> 1)
            v = np.inf
            if 0 <= ii < w and 0 <= jj < h:
                v = field[jj, ii]
            vals[k] = v
            if np.isfinite(v):
                any_fin = True
                wsum += wts[k]
                acc += v * wts[k]
                top = max(top, v)
                least = min(least, v)
        if not any_fin:
            out_v[n] = np.inf
            out_a[n] = np.nan
            continue
        out_v[n] = acc / wsum if wsum > 0 else least
        for k in range(4):
            if not np.isfinite(vals[k]):
                vals[k] = top + 2.0 * res
        gx = (1 - fy) * (vals[1] - vals[0]) + fy * (vals[3] - vals[2])
        gy = (1 - fx) * (vals[2] - vals[0]) + fx * (vals[3] - vals[1])
        out_a[n] = np.nan if math.hypot(gx, gy) < 1e-12 else math.atan2(gy, -gx)


@njit(cache=True, nogil=True)
def _repair_wavefront(g: Any, old: Any, new: Any, rows: Any, cols: Any,
                      tol: float) -> int:  # pragma: no cover
    """Bring ``g`` (cells, the wavefront on ``old``) to the wavefront on ``new``, in place.

    ``rows, cols``: the cells whose blocked state differs. Returns the cells raised.
    """
    h, w = g.shape
    n_cells = h * w
    g0 = g.copy()                           # the old costs: the raise wave's order
    raised = np.zeros(n_cells, dtype=np.bool_)
    done = np.zeros(n_cells, dtype=np.bool_)
    cap = 8 * n_cells + 64
    keys = np.empty(cap)
    vals = np.empty(cap, dtype=np.int64)
    n = 0
    n_raised = 0
    # the raise wave, from the cells now blocked
    for k in range(len(rows)):
        j, i = rows[k], cols[k]
        if new[j, i] and not old[j, i]:
            u = j * w + i
            g[j, i] = np.inf
            if np.isfinite(g0[j, i]):
                raised[u] = True
                n_raised += 1
            done[u] = True
            for d in range(8):
                jj, ii = j + _DJ[d], i + _DI[d]
                if 0 <= jj < h and 0 <= ii < w and not new[jj, ii] and np.isfinite(g0[jj, ii]):
                    n = heap_push(keys, vals, n, g0[jj, ii], jj * w + ii)
    while n > 0:
        u = vals[0]
        n = heap_pop(keys, vals, n)
        if done[u]:
            continue
        done[u] = True
        j, i = u // w, u % w
        gu = g0[j, i]
        if gu == 0.0:                       # the goal
            continue
        ok = False
        for d in range(8):
            v = _edge(new, j, i, d, h, w)
            if v >= 0 and not raised[v]:
                gv = g0[v // w, v % w]
                if gv < gu and abs(gv + _COST[d] - gu) <= tol:
                    ok = True
                    break
        if ok:
            continue
        raised[u] = True
        n_raised += 1
        g[j, i] = np.inf
        for d in range(8):
            jj, ii = j + _DJ[d], i + _DI[d]
            if 0 <= jj < h and 0 <= ii < w and not new[jj, ii]:
                v = jj * w + ii
                if not done[v] and g0[jj, ii] > gu and np.isfinite(g0[jj, ii]):
                    n = heap_push(keys, vals, n, g0[jj, ii], v)
    # the lower wave: seeded round the raised cells and the cells now free
    n = 0
    seeds = np.zeros(n_cells, dtype=np.bool_)
    for u in range(n_cells):
        if raised[u]:
            seeds[u] = True
    for k in range(len(rows)):
        j, i = rows[k], cols[k]
        if old[j, i] and not new[j, i]:
            seeds[j * w + i] = True
            for d in range(8):
                jj, ii = j + _DJ[d], i + _DI[d]
                if 0 <= jj < h and 0 <= ii < w and not new[jj, ii]:
                    seeds[jj * w + ii] = True
    for u in range(n_cells):
        if not seeds[u]:
            continue
        j, i = u // w, u % w
        if new[j, i]:
            continue
        best = g[j, i]
        for d in range(8):
            v = _edge(new, j, i, d, h, w)
            if v >= 0:
                c = g[v // w, v % w] + _COST[d]
                if c < best:
                    best = c
        if best < np.inf:
            g[j, i] = best
            n = heap_push(keys, vals, n, best, u)
    while n > 0:
        gu = keys[0]
        u = vals[0]
        n = heap_pop(keys, vals, n)
        j, i = u // w, u % w
        if gu > g[j, i]:
            continue                        # a stale entry
        for d in range(8):
            v = _edge(new, j, i, d, h, w)
            if v >= 0:
                c = gu + _COST[d]
                jv, iv = v // w, v % w
                if c < g[jv, iv]:
                    g[jv, iv] = c
                    n = heap_push(keys, vals, n, c, v)
    return n_raised


class NavigationFunction:
    """Cost-to-go (metres) to a goal on a known map, kept up to date with it.

    Parameters
    ----------
    goal : (float, float)
        Metres.
    radius : float
        Obstacles are grown by this (metres).

    Examples
    --------
    >>> from navlab.perception.known_map import KnownMap
    >>> g = GridMap.from_occupancy(np.zeros((5, 10), bool), resolution=0.1)
    >>> nf = NavigationFunction((0.95, 0.25), radius=0.0)
    >>> nf.values(KnownMap(g), [(0.05, 0.25), (0.95, 0.25)]).round(6).tolist()
    [0.9, 0.0]
    """

    def __init__(self, goal: tuple[float, float], radius: float) -> None:
        self.goal = (float(goal[0]), float(goal[1]))
        self.radius = float(radius)
        self._version = -1
        self._known_id = -1
        self.field: NDArray[np.float64] | None = None
        self.rebuilds = 0           # the obstacles grown over the whole map
        self.repairs = 0            # ... in a window round the changed cells
        self.wave_repairs = 0       # the wavefront repaired (not run afresh)
        self._occ: NDArray[np.bool_] | None = None       # the known map's, last update
        self._inflated: NDArray[np.bool_] | None = None  # ... grown by the radius
        self._g: NDArray[np.float64] | None = None       # the wavefront on it, cells

    def update(self, known: KnownMap) -> NDArray[np.float64]:
        """The field ``[row, col]`` in metres for the known map as it is now."""
        same = known.version == self._version and id(known) == self._known_id
        if self.field is not None and same:
            return self.field
        from navlab.planners.graph.best_first import distance_field

        grid = known.grid
        f = known.frame
        occ = np.asarray(grid.occupancy, dtype=bool)
        before = None if self._inflated is None else self._inflated.copy()
        if (self._occ is None or id(known) != self._known_id
                or self._occ.shape != occ.shape or not self._repair(occ, f.res)):
            self._inflated = self._grow(occ, f.res)
            self.rebuilds += 1
            before = None
        self._occ = occ.copy()
        goal = f.cell_of(*self.goal)
        assert self._inflated is not None
        grown = self._inflated
        if not grid.in_bounds(goal):
            g = np.full(grid.shape, np.inf)
        elif not grown[goal[1], goal[0]]:
            if before is not None and self._g is not None and not before[goal[1], goal[0]]:
                rows, cols = np.nonzero(before != grown)
                g = self._g
                if len(rows):
                    _repair_wavefront(g, before, grown, rows.astype(np.int64),
                                      cols.astype(np.int64), 1e-9)
                    self.wave_repairs += 1
            else:
                g = distance_field(grid.replace(occupancy=grown), goal)
            self._g = g
        else:  # the goal in the grown obstacles: the map as it is (and nothing kept)
            self._g = None
            g = (distance_field(grid, goal) if grid.is_free(goal)
                 else np.full(grid.shape, np.inf))
        field = g * f.res
        self.field = field
        self._version = known.version
        self._known_id = id(known)
        return field

    def _grow(self, occ: NDArray[np.bool_], res: float) -> NDArray[np.bool_]:
        """The whole map's obstacles grown by the radius (:class:`CSpace`, edge a wall)."""
        from navlab.cspace import CSpace

        if self.radius <= 0:
            return occ.copy()
        g = GridMap.from_occupancy(occ, resolution=res)
        return np.array(CSpace(g, self.radius, edge_is_wall=True).inflated.occupancy,
                        dtype=bool)

    def _repair(self, occ: NDArray[np.bool_], res: float) -> bool:
        """Grow the obstacles again round the cells that changed since the last update.

        ``False`` when the changes span most of the map (the caller grows it all).
        """
        from navlab.cspace.clearance import clearance_cells
        from navlab.cspace.space import _TOL

        assert self._occ is not None and self._inflated is not None
        rows, cols = np.nonzero(occ != self._occ)
        if not len(rows):
            return True
        if self.radius <= 0:
            self._inflated = occ.copy()
            self.repairs += 1
            return True
        h, w = occ.shape
        r_cells = self.radius / res
        reach = int(np.ceil(r_cells)) + 1
        # the window whose cells can change, and the obstacles that can reach it
        a0, a1 = max(rows.min() - reach, 0), min(rows.max() + reach, h - 1)
        b0, b1 = max(cols.min() - reach, 0), min(cols.max() + reach, w - 1)
        if (a1 - a0 + 1) * (b1 - b0 + 1) > 0.5 * h * w:
            return False
        p0, p1 = max(a0 - reach, 0), min(a1 + reach, h - 1)
        q0, q1 = max(b0 - reach, 0), min(b1 + reach, w - 1)
        sub = occ[p0:p1 + 1, q0:q1 + 1]
        clr = clearance_cells(GridMap.from_occupancy(sub), edge_is_wall=False)
        # the map's edge is a wall: a cell centre is i + 1/2 cells from the left edge
        jj = np.arange(p0, p1 + 1)[:, None]
        ii = np.arange(q0, q1 + 1)[None, :]
        edge = np.minimum(np.minimum(ii + 0.5, w - ii - 0.5), np.minimum(jj + 0.5, h - jj - 0.5))
        blocked = sub | (np.minimum(clr, edge) <= r_cells + _TOL)
        self._inflated[a0:a1 + 1, b0:b1 + 1] = blocked[a0 - p0:a1 - p0 + 1, b0 - q0:b1 - q0 + 1]
        self.repairs += 1
        return True

    def at(self, known: KnownMap, pts: ArrayLike) -> tuple[NDArray[np.float64],
                                                             NDArray[np.float64]]:
        """:meth:`values` and :meth:`descent` at world points, in one pass."""
        field = self.update(known)
        c = known.frame.to_cell(np.asarray(pts, dtype=np.float64).reshape(-1, 2))
        v = np.empty(len(c))
        a = np.empty(len(c))
        _interpolate(field, np.ascontiguousarray(c[:, 0]), np.ascontiguousarray(c[:, 1]),
                     float(known.frame.res), v, a)
        return v, a

    def values(self, known: KnownMap, pts: ArrayLike) -> NDArray[np.float64]:
        """Bilinear value at world points over the finite corners (``inf`` if none).

        The weights of infinite corners (obstacles, unreachable cells) are left out
        and the rest renormalised; a point whose weights all fall on infinite corners
        (on a boundary between cells) takes its least finite corner.
        """
        return self.at(known, pts)[0]

    def descent(self, known: KnownMap, pts: ArrayLike) -> NDArray[np.float64]:
        """World-frame direction (radians) of steepest descent at each point (``nan`` if flat).

        Minus the gradient of the bilinear interpolant, infinite corners counted as two
        cells' cost above the highest finite one.
        """
        return self.at(known, pts)[1]
