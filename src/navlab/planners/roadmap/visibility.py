"""The visibility graph: shortest Euclidean paths around the C-space obstacles.

The obstacles of the C-space are the blocked cells of the (inflated) map: a union of
unit squares. A shortest path around them is a polyline that bends only at convex
obstacle corners, wrapping around them. So the roadmap's vertices are the convex
corners (grid points where exactly one of the four cells is blocked; cells off the
map count as blocked) and its edges join two corners where the straight segment
between them is free and *tangent* to the obstacle at both ends (a line through a
corner that does not enter the blocked square there: the reduced visibility graph,
which keeps every edge a shortest path can use). Start and goal join every corner
they see at a tangent, and each other when they see each other.

Free space is open here (a segment may not touch a blocked cell, not even at a corner,
:mod:`navlab.geometry.raycast`), so the shortest path is an infimum that touches the
corners; each vertex sits ``1e-6`` cells off its corner, diagonally into the free cell,
and the path found is within a few millionths of a cell per corner of that infimum.
The search is A* on the roadmap (:mod:`navlab.planners.roadmap.graph`).

The roadmap is built once per map (and kept with it): about ``V^2 / 4`` segment checks
for ``V`` corners after the tangency filter, in one compiled loop.

On a map with cell costs the route is still the shortest by length (the visibility
argument is about length); ``cost`` is then the line integral of the cell costs along
it, and a note says so.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners._continuous import (
    checker_for,
    moves_note,
    trivial,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch, work_clock

__all__ = ["OFFSET", "convex_corners", "visibility_graph", "visibility_roadmap"]

#: How far (cells) each vertex sits off its obstacle corner, into free space.
OFFSET = 1e-6
_CHUNK = 1 << 18


def convex_corners(blocked: NDArray[np.bool_]) -> tuple[NDArray[np.float64],
                                                         NDArray[np.int64]]:
    """Convex corners of the blocked region: positions and the blocked quadrant.

    Returns
    -------
    corners : ndarray of float64, shape (k, 2)
        Grid points ``(x, y)`` (half-integers) where exactly one of the four cells
        around is blocked (off the map counts as blocked).
    quadrant : ndarray of int64, shape (k, 2)
        Direction ``(+-1, +-1)`` from each corner to its blocked cell's centre.

    Examples
    --------
    >>> c, q = convex_corners(np.array([[0, 0, 0], [0, 1, 0], [0, 0, 0]], bool))
    >>> sorted(map(tuple, c.tolist()))
    [(0.5, 0.5), (0.5, 1.5), (1.5, 0.5), (1.5, 1.5)]
    """
    h, w = blocked.shape
    pad = np.ones((h + 2, w + 2), dtype=bool)
    pad[1:-1, 1:-1] = blocked
    # lattice point (i, j) of the padded grid: the corner between padded cells
    # [j..j+1] x [i..i+1], at map coordinates (i - 0.5, j - 0.5)
    nw = pad[:-1, :-1]
    ne = pad[:-1, 1:]
    sw = pad[1:, :-1]
    se = pad[1:, 1:]
    count = nw.astype(np.int8) + ne + sw + se
    jj, ii = np.nonzero(count == 1)
    qx = np.where(ne[jj, ii] | se[jj, ii], 1, -1)
    qy = np.where(sw[jj, ii] | se[jj, ii], 1, -1)
    corners = np.stack([ii - 0.5, jj - 0.5], axis=1).astype(np.float64)
    return corners, np.stack([qx, qy], axis=1).astype(np.int64)


def _tangent(d: NDArray[np.float64], q: NDArray[np.int64]) -> NDArray[np.bool_]:
    """Whether the line along ``d`` through a corner with blocked quadrant ``q`` stays out."""
    return (d[..., 0] * q[..., 0]) * (d[..., 1] * q[..., 1]) <= 0


class VisibilityRoadmap:
    """The reduced visibility graph of one map (vertices, edges, A* on them)."""

    def __init__(self, grid: Any):
        from navlab.cspace.validity import ValidityChecker
        from navlab.planners.roadmap.graph import RoadmapGraph

        t0 = work_clock()  # (a kernel's first load is one-time work, left out)
        checker = ValidityChecker(grid)
        corners, quad = convex_corners(checker.blocked)
        verts = corners - OFFSET * quad
        ok = checker.points_valid(verts) if len(verts) else np.zeros(0, bool)
        verts, corners, quad = verts[ok], corners[ok], quad[ok]
        n = len(verts)
        edges_l: list[NDArray[np.int64]] = []
        ii, jj = np.triu_indices(n, k=1)
        for lo in range(0, len(ii), _CHUNK):
            a = ii[lo:lo + _CHUNK]
            b = jj[lo:lo + _CHUNK]
            d = corners[b] - corners[a]
            keep = _tangent(d, quad[a]) & _tangent(d, quad[b])
            a, b = a[keep], b[keep]
            if len(a):
                free = checker.segments_valid(verts[a], verts[b])
                edges_l.append(np.stack([a[free], b[free]], axis=1))
        edges = np.concatenate(edges_l) if edges_l else np.zeros((0, 2), np.int64)
        weights = np.hypot(*(verts[edges[:, 1]] - verts[edges[:, 0]]).T)
        self.graph = RoadmapGraph(verts, edges, weights)
        self.corners = corners
        self.quadrant = quad
        self.build_checks = checker.checks
        self.build_ms = (work_clock() - t0) * 1e3

    def links(self, checker: Any, p: NDArray[np.float64]) -> tuple[NDArray[np.int64],
                                                                   NDArray[np.float64]]:
        """Vertices that ``p`` sees at a tangent, and the lengths of those edges."""
        verts = self.graph.nodes
        if len(verts) == 0:
            return np.zeros(0, np.int64), np.zeros(0)
        d = self.corners - p
        cand = np.flatnonzero(_tangent(d, self.quadrant))
        free = checker.segments_valid(np.broadcast_to(p, (len(cand), 2)), verts[cand])
        idx = cand[free]
        return idx, np.hypot(*(verts[idx] - p).T)


def visibility_roadmap(grid: Any) -> VisibilityRoadmap:
    """The map's visibility roadmap, built on first use and kept with the map."""
    rm = grid._cache.get("visibility_roadmap")
    if rm is None:
        rm = grid._cache["visibility_roadmap"] = VisibilityRoadmap(grid)
    return rm


def visibility_graph(problem: Problem, *, budget: Budget | None = None,
                     record: bool = False) -> PlanResult:
    """Shortest Euclidean path in the C-space through the reduced visibility graph.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((7, 9), bool); occ[1:6, 4] = True
    >>> r = visibility_graph(Problem(GridMap.from_occupancy(occ), (0, 3), (8, 3)))
    >>> r.path.round(4).tolist(), round(r.cost, 4)
    ([[0.0, 3.0], [3.5, 0.5], [4.5, 0.5], [8.0, 3.0]], 9.6023)
    """
    t0 = Stopwatch()
    algorithm = "visibility-graph"
    warm_on_tiny("visibility-graph", visibility_graph)  # once per process: one-time work
    checker = checker_for(problem)
    notes = moves_note(problem, algorithm)
    if checker.cost is not None:
        notes += ("the route is the shortest by length (the visibility graph ignores cell "
                  "costs); cost is the line integral of the cell costs along it",)
    s = np.array(problem.start, dtype=np.float64)
    t = np.array(problem.goal, dtype=np.float64)
    same = trivial(algorithm, problem, t0, {}, notes)
    if same is not None:
        return same
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options={}, notes=notes)
    cached = "visibility_roadmap" in problem.grid._cache
    rm = visibility_roadmap(problem.grid)
    if not cached:
        notes += (f"roadmap built: {rm.graph.n} corners, {len(rm.graph.edges)} edges, "
                  f"{rm.build_ms:.0f} ms (kept with the map)",)
    direct = checker.segment_valid(s, t)
    if direct:
        found: Any = (np.stack([s, t]), float(np.hypot(*(t - s))), 0)
    else:
        s_links = rm.links(checker, s)
        g_links = rm.links(checker, t)
        found = rm.graph.search(s, t, s_links, g_links)
    status = PlanStatus.FOUND if found is not None else PlanStatus.NO_PATH
    return waypoint_result(
        algorithm, problem, checker, status, None if found is None else found[0], t0=t0,
        options={}, notes=notes, expanded=0 if found is None else found[2],
        generated=rm.graph.n, stats={"collision_checks": checker.checks,
                                     "roadmap_nodes": rm.graph.n,
                                     "roadmap_edges": len(rm.graph.edges)},
        roadmap=rm.graph.picture() if record else None,
    )


register(PlannerSpec(
    name="visibility-graph", func=visibility_graph, family="roadmap", complete=True,
    continuous=True,
    summary="visibility graph: shortest Euclidean path around the C-space corners",
    optimality="never on the grid's cost model; the Euclidean shortest path in free "
    "C-space (within 1e-6 cells per corner) on maps without cell costs",
    is_optimal=lambda p, o: False,
))
