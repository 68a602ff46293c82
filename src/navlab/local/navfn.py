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
(:class:`~navlab.cspace.CSpace`), to the last one. The wavefront over the grown map is
run again in full (a fraction of a millisecond on a 100 x 100 map).

Values between cell centres are bilinear over the finite corners; the descent
direction is minus the gradient of that interpolant.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.grid import GridMap
from navlab.perception.known_map import KnownMap

__all__ = ["NavigationFunction"]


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
        self._occ: NDArray[np.bool_] | None = None       # the known map's, last update
        self._inflated: NDArray[np.bool_] | None = None  # ... grown by the radius

    def update(self, known: KnownMap) -> NDArray[np.float64]:
        """The field ``[row, col]`` in metres for the known map as it is now."""
        same = known.version == self._version and id(known) == self._known_id
        if self.field is not None and same:
            return self.field
        from navlab.planners.graph.best_first import distance_field

        grid = known.grid
        f = known.frame
        occ = np.asarray(grid.occupancy, dtype=bool)
        if (self._occ is None or id(known) != self._known_id
                or self._occ.shape != occ.shape or not self._repair(occ, f.res)):
            self._inflated = self._grow(occ, f.res)
            self.rebuilds += 1
        self._occ = occ.copy()
        goal = f.cell_of(*self.goal)
        field = np.full(grid.shape, np.inf)
        if grid.in_bounds(goal):
            assert self._inflated is not None
            for space in (grid.replace(occupancy=self._inflated), grid):
                if space.is_free(goal):
                    field = distance_field(space, goal) * f.res
                    break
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

    def _corners(self, known: KnownMap, pts: ArrayLike) -> tuple[NDArray[np.float64], ...]:
        field = self.update(known)
        f = known.frame
        c = f.to_cell(np.asarray(pts, dtype=np.float64).reshape(-1, 2))
        h, w = field.shape
        i0 = np.floor(c[:, 0]).astype(np.int64)
        j0 = np.floor(c[:, 1]).astype(np.int64)
        fx = c[:, 0] - i0
        fy = c[:, 1] - j0
        vals = np.empty((len(c), 4))
        for k, (di, dj) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
            ii, jj = i0 + di, j0 + dj
            ok = (ii >= 0) & (jj >= 0) & (ii < w) & (jj < h)
            v = np.full(len(c), np.inf)
            v[ok] = field[jj[ok], ii[ok]]
            vals[:, k] = v
        return vals, fx, fy

    def values(self, known: KnownMap, pts: ArrayLike) -> NDArray[np.float64]:
        """Bilinear value at world points over the finite corners (``inf`` if none)."""
        vals, fx, fy = self._corners(known, pts)
        wts = np.stack([(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy], axis=1)
        fin = np.isfinite(vals)
        wsum = np.where(fin, wts, 0.0).sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = np.where(fin, vals * wts, 0.0).sum(axis=1) / wsum
        v[~fin.any(axis=1)] = np.inf
        # a point on a corner-free cell boundary (weights all on infinite corners)
        v[(wsum <= 0) & fin.any(axis=1)] = np.where(fin, vals, np.inf).min(axis=1)[
            (wsum <= 0) & fin.any(axis=1)]
        return v

    def descent(self, known: KnownMap, pts: ArrayLike) -> NDArray[np.float64]:
        """World-frame direction (radians) of steepest descent at each point (``nan`` if flat)."""
        vals, fx, fy = self._corners(known, pts)
        fin = np.isfinite(vals)
        any_fin = fin.any(axis=1, keepdims=True)
        top = np.where(any_fin, np.where(fin, vals, -np.inf).max(axis=1, keepdims=True), 0.0)
        # infinite corners (obstacles) count as a little above the highest finite one
        filled = np.where(fin, vals, top + known.frame.res * 2.0)
        v00, v10, v01, v11 = filled.T
        gx = (1 - fy) * (v10 - v00) + fy * (v11 - v01)      # along +cell x
        gy = (1 - fx) * (v01 - v00) + fx * (v11 - v10)      # along +cell y (rows, down)
        # world frame: x the same, y flipped; descent is minus the gradient
        ang = np.arctan2(gy, -gx)
        flat = (np.hypot(gx, gy) < 1e-12) | ~fin.any(axis=1)
        ang[flat] = np.nan
        return ang
