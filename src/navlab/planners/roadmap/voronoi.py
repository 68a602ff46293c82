"""The Voronoi roadmap: the generalised Voronoi diagram of free space (maximum clearance).

The generalised Voronoi diagram (GVD) of a set of obstacles is the set of points
equidistant from two or more of them: the medial axis of free space, the curves that
keep as far from the obstacles as possible. It is computed here as the Voronoi diagram
(:class:`scipy.spatial.Voronoi`, Qhull) of points sampled every half cell along the
boundary between free and blocked cells (the edges of the C-space obstacles; cells off
the map are blocked). Its ridges between sites on *different* stretches of boundary
(sites more than 0.9 cells apart: neighbouring sites on one edge are 0.5 apart, around
a corner at most 0.71, and across the narrowest passage, one free cell, 1.0) whose
segment is free form the roadmap; the ridges between neighbouring sites of one edge
only run from the wall to the medial axis and are dropped.

A query is answered as Choset's retraction does it (and where the sampled roadmap
happens not to join the two climbs although free space does, A* on the grid bridges
them, with a note, so the planner is complete and "no path" is a proof): from the start, climb the
clearance field (:mod:`navlab.cspace.clearance`) cell by cell to a local maximum, join
the nearest roadmap vertices in sight, and likewise from the goal; then A* on the
roadmap (:mod:`navlab.planners.roadmap.graph`) finds the shortest way along it. The
climb never lowers the clearance, so the path keeps about the largest clearance any
path can keep between start and goal (tested: at least the ``safest`` objective's
grid path's minimum clearance less one cell). The roadmap is built once per map.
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

__all__ = ["boundary_sites", "voronoi", "voronoi_roadmap"]

#: Sites closer than this (cells) lie on one stretch of boundary: their ridge is dropped.
MIN_SITE_GAP = 0.9
_LINKS = 8

_DX = (1, -1, 0, 0, 1, -1, 1, -1)
_DY = (0, 0, 1, -1, 1, 1, -1, -1)


def boundary_sites(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Points every half cell along the edges between free and blocked cells.

    Examples
    --------
    >>> len(boundary_sites(np.zeros((1, 1), bool)))     # one free cell: its 4 edges
    8
    """
    h, w = blocked.shape
    pad = np.ones((h + 2, w + 2), dtype=bool)
    pad[1:-1, 1:-1] = blocked
    free = ~pad
    pts = []
    # vertical edges between padded columns c and c + 1 (map x = c - 0.5)
    r, c = np.nonzero(free[:, :-1] != free[:, 1:])
    x = c - 0.5
    y = r - 1.0
    pts += [np.stack([x, y - 0.5], 1), np.stack([x, y], 1), np.stack([x, y + 0.5], 1)]
    r, c = np.nonzero(free[:-1, :] != free[1:, :])
    x = c - 1.0
    y = r - 0.5
    pts += [np.stack([x - 0.5, y], 1), np.stack([x, y], 1), np.stack([x + 0.5, y], 1)]
    p = np.concatenate(pts).astype(np.float64)
    return np.unique(p, axis=0) if len(p) else p.reshape(0, 2)


class VoronoiRoadmap:
    """The GVD roadmap of one map and a k-d tree of its vertices."""

    def __init__(self, grid: Any):
        from scipy.spatial import QhullError, Voronoi, cKDTree

        from navlab.cspace.validity import ValidityChecker
        from navlab.planners.roadmap.graph import RoadmapGraph

        t0 = work_clock()  # (a kernel's first load is one-time work, left out)
        checker = ValidityChecker(grid)
        sites = boundary_sites(checker.blocked)
        nodes = np.zeros((0, 2))
        edges = np.zeros((0, 2), np.int64)
        clear = np.zeros(0)
        if len(sites) >= 4:
            try:
                vor = Voronoi(sites)
            except QhullError:  # pragma: no cover - degenerate input (all collinear)
                vor = None
            if vor is not None:
                rv = np.asarray(vor.ridge_vertices, dtype=np.int64)
                rp = np.asarray(vor.ridge_points, dtype=np.int64)
                keep = (rv >= 0).all(axis=1)
                rv, rp = rv[keep], rp[keep]
                gap = np.hypot(*(sites[rp[:, 0]] - sites[rp[:, 1]]).T)
                rv, rp = rv[gap > MIN_SITE_GAP], rp[gap > MIN_SITE_GAP]
                vv = vor.vertices
                used = np.unique(rv)
                ok = np.zeros(len(vv), dtype=bool)
                if len(used):
                    ok[used] = checker.points_valid(vv[used])
                keep = ok[rv].all(axis=1)
                rv, rp = rv[keep], rp[keep]
                if len(rv):
                    keep = checker.segments_valid(vv[rv[:, 0]], vv[rv[:, 1]])
                    rv, rp = rv[keep], rp[keep]
                keep = rv[:, 0] != rv[:, 1]
                rv, rp = rv[keep], rp[keep]
                used, inv = np.unique(rv, return_inverse=True)
                nodes = vv[used]
                edges = inv.reshape(-1, 2)
                # every point of a ridge is nearest to its two sites: its clearance is
                # its distance from them, smallest at the point nearest a site
                clear = _point_segment(sites[rp[:, 0]], nodes[edges[:, 0]], nodes[edges[:, 1]])
        weights = np.hypot(*(nodes[edges[:, 1]] - nodes[edges[:, 0]]).T) if len(edges) \
            else np.zeros(0)
        self.graph = RoadmapGraph(nodes, edges, weights)
        #: clearance (cells) of each edge: the least distance of its points from the
        #: obstacle boundary
        self.edge_clearance = clear
        self.tree = cKDTree(nodes) if len(nodes) else None
        self.sites = len(sites)
        self.build_ms = (work_clock() - t0) * 1e3

    def links(self, checker: Any, p: NDArray[np.float64]) -> tuple[NDArray[np.int64],
                                                                   NDArray[np.float64]]:
        """The nearest roadmap vertices that ``p`` sees (up to 8 of the 32 nearest)."""
        if self.tree is None:
            return np.zeros(0, np.int64), np.zeros(0)
        for k in (_LINKS, 4 * _LINKS):
            k = min(k, self.graph.n)
            _, idx = self.tree.query(p, k=k)
            idx = np.atleast_1d(idx)
            free = checker.segments_valid(np.broadcast_to(p, (len(idx), 2)),
                                          self.graph.nodes[idx])
            if free.any():
                idx = idx[free][:_LINKS]
                return idx, np.hypot(*(self.graph.nodes[idx] - p).T)
        return np.zeros(0, np.int64), np.zeros(0)


def _point_segment(q: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
                   ) -> NDArray[np.float64]:
    """Distance from each point ``q`` to the segment ``a -> b`` (row by row)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.where(dd > 0, np.einsum("ij,ij->i", q - a, d) / np.where(dd > 0, dd, 1.0), 0.0)
    e = q - (a + np.clip(t, 0.0, 1.0)[:, None] * d)
    return np.hypot(e[:, 0], e[:, 1])


def widest_subgraph(n: int, edges: NDArray[np.int64], clearance: NDArray[np.float64],
                    s: int, t: int) -> float:
    """The largest ``B`` such that ``s`` and ``t`` are joined by edges of clearance ``>= B``.

    Bisection over the distinct clearances, one
    :func:`scipy.sparse.csgraph.connected_components` per step; ``-inf`` when they are
    not joined at all.

    Examples
    --------
    >>> widest_subgraph(3, np.array([[0, 1], [1, 2], [0, 2]]), np.array([5.0, 4.0, 1.0]), 0, 2)
    4.0
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    values = np.unique(clearance)

    def joined(b: float) -> bool:
        e = edges[clearance >= b]
        m = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
        _, lab = connected_components(m, directed=False)
        return bool(lab[s] == lab[t])

    if len(values) == 0 or not joined(float(values[0])):
        return -np.inf
    lo, hi = 0, len(values) - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if joined(float(values[mid])):
            lo = mid
        else:
            hi = mid - 1
    return float(values[lo])


def voronoi_roadmap(grid: Any) -> VoronoiRoadmap:
    """The map's Voronoi roadmap, built on first use and kept with the map."""
    rm = grid._cache.get("voronoi_roadmap")
    if rm is None:
        rm = grid._cache["voronoi_roadmap"] = VoronoiRoadmap(grid)
    return rm


def retract(clearance: NDArray[np.float64], blocked: NDArray[np.bool_],
            cell: tuple[int, int]) -> list[tuple[int, int]]:
    """Cells climbing the clearance field from ``cell`` to a local maximum (grid moves).

    Each step goes to the free neighbour (no corner touched) of largest clearance, as
    long as that is larger.

    Examples
    --------
    >>> occ = np.zeros((7, 7), bool); occ[0, 0] = True
    >>> from navlab.cspace.clearance import clearance_cells
    >>> from navlab.core.grid import GridMap
    >>> retract(clearance_cells(GridMap.from_occupancy(occ), edge_is_wall=True), occ, (1, 1))
    [(1, 1), (2, 2), (3, 3)]
    """
    h, w = blocked.shape
    x, y = cell
    out = [(x, y)]
    while True:
        best, bx, by = clearance[y, x], -1, -1
        for k in range(8):
            nx, ny = x + _DX[k], y + _DY[k]
            if not (0 <= nx < w and 0 <= ny < h) or blocked[ny, nx]:
                continue
            if k >= 4 and (blocked[y, nx] or blocked[ny, x]):
                continue
            if clearance[ny, nx] > best:
                best, bx, by = clearance[ny, nx], nx, ny
        if bx < 0:
            return out
        x, y = bx, by
        out.append((x, y))


def voronoi(problem: Problem, *, budget: Budget | None = None,
            record: bool = False) -> PlanResult:
    """A maximum-clearance path along the generalised Voronoi diagram of free space.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((9, 15), bool); occ[4, 3:12] = True     # a bar across the middle
    >>> r = voronoi(Problem(GridMap.from_occupancy(occ), (0, 0), (14, 8)))
    >>> r.found, r.path[0].tolist(), r.path[-1].tolist()
    (True, [0.0, 0.0], [14.0, 8.0])
    """
    from navlab.cspace.clearance import clearance_cells

    t0 = Stopwatch()
    algorithm = "voronoi"
    warm_on_tiny("voronoi", voronoi)  # once per process: one-time work
    checker = checker_for(problem)
    notes = moves_note(problem, algorithm)
    if checker.cost is not None:
        notes += ("the route follows the Voronoi roadmap by length (cell costs are not "
                  "weighed); cost is the line integral of the cell costs along it",)
    same = trivial(algorithm, problem, t0, {}, notes)
    if same is not None:
        return same
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options={}, notes=notes)
    cached = "voronoi_roadmap" in problem.grid._cache
    rm = voronoi_roadmap(problem.grid)
    if not cached:
        notes += (f"roadmap built: {rm.sites} boundary sites, {rm.graph.n} vertices, "
                  f"{len(rm.graph.edges)} edges, {rm.build_ms:.0f} ms (kept with the map)",)
    clear = problem.grid._cache.get("clearance_edge")
    if clear is None:
        clear = problem.grid._cache["clearance_edge"] = clearance_cells(
            problem.grid, edge_is_wall=True)
    up = retract(clear, checker.blocked, problem.start)
    down = retract(clear, checker.blocked, problem.goal)
    head = np.array(up, dtype=np.float64)
    tail = np.array(down[::-1], dtype=np.float64)
    found: Any = None
    bottleneck = None
    if np.array_equal(head[-1], tail[0]):  # both climb to the same cell
        found = (head[-1:], 0.0, 0)
    else:
        found, bottleneck = _widest_search(rm, checker, clear, head[-1], tail[0])
    if found is None:
        # free space joins them (checked above) but the sampled roadmap does not: bridge
        # the two climbs with A* on the grid, so that "no path" stays a proof
        from navlab.planners.api import plan

        a = (int(head[-1][0]), int(head[-1][1]))
        b = (int(tail[0][0]), int(tail[0][1]))
        bridge = plan(problem.grid, a, b, "astar")
        found = (bridge.path.astype(np.float64), bridge.cost, bridge.expanded)
        notes += ("the sampled Voronoi roadmap does not join start and goal here: the "
                  "climbs from them are joined by A* on the grid",)
    points = np.concatenate([head[:-1], found[0], tail[1:]])
    status = PlanStatus.FOUND
    return waypoint_result(
        algorithm, problem, checker, status, points, t0=t0, options={}, notes=notes,
        expanded=0 if found is None else found[2], generated=rm.graph.n,
        stats={"collision_checks": checker.checks, "roadmap_nodes": rm.graph.n,
               "roadmap_edges": len(rm.graph.edges), "roadmap_bottleneck": bottleneck},
        roadmap=rm.graph.picture() if record else None,
    )


def _widest_search(rm: VoronoiRoadmap, checker: Any, clear: NDArray[np.float64],
                   a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[Any, float | None]:
    """Along the roadmap from ``a`` to ``b``: first the widest bottleneck, then the shortest.

    As the ``safest`` objective does on the grid: the largest clearance ``B`` that some
    way along the roadmap keeps, then A* on the edges of clearance at least ``B``.
    """
    from navlab.planners.roadmap.graph import RoadmapGraph

    n = rm.graph.n
    s_idx, s_w = rm.links(checker, a)
    g_idx, g_w = rm.links(checker, b)
    if len(s_idx) == 0 or len(g_idx) == 0:
        return None, None
    h, w = clear.shape

    def at(p: NDArray[np.float64]) -> NDArray[np.float64]:
        c = np.clip(np.rint(p).astype(np.int64), 0, [w - 1, h - 1])
        return clear[c[..., 1], c[..., 0]]

    nodes = rm.graph.nodes
    # the links are short and end where the clearance peaks: their clearance is that
    # of their ends, read off the field
    s_c = np.minimum(at(nodes[s_idx]), at(a))
    g_c = np.minimum(at(nodes[g_idx]), at(b))
    edges = np.concatenate([rm.graph.edges, np.stack([np.full(len(s_idx), n), s_idx], 1),
                            np.stack([g_idx, np.full(len(g_idx), n + 1)], 1)])
    cl = np.concatenate([rm.edge_clearance, s_c, g_c])
    bottleneck = widest_subgraph(n + 2, edges, cl, n, n + 1)
    if bottleneck == -np.inf:
        return None, None
    keep = rm.edge_clearance >= bottleneck
    sub = RoadmapGraph(nodes, rm.graph.edges[keep], rm.graph.weights[keep])
    found = sub.search(a, b, (s_idx[s_c >= bottleneck], s_w[s_c >= bottleneck]),
                       (g_idx[g_c >= bottleneck], g_w[g_c >= bottleneck]))
    return found, float(bottleneck)


register(PlannerSpec(
    name="voronoi", func=voronoi, family="roadmap", complete=True, continuous=True,
    summary="Voronoi roadmap: along the generalised Voronoi diagram (maximum clearance)",
    optimality="never (maximum clearance, not length)", is_optimal=lambda p, o: False,
))
