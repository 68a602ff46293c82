"""A roadmap (vertices at points, straight edges) and A* on it.

The search of PRM, the visibility graph and the Voronoi roadmap.

The search is A* with the straight-line distance as heuristic (admissible: an edge
costs at least its length) on the same 4-ary heap as the grid planners
(:func:`navlab.planners.graph._core.heap_push` / ``heap_pop``), over the roadmap in
compressed sparse rows. A query adds its start and goal as two temporary vertices,
joined to the roadmap vertices the planner chose, without copying the roadmap, so one
roadmap answers many queries (PRM's multi-query use).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.jit import njit
from navlab.core.result import Roadmap
from navlab.planners.graph._core import heap_pop, heap_push

__all__ = ["RoadmapGraph"]

_C: dict[str, Any] = {"cache": True, "nogil": True}


@njit(**_C)
def _astar(indptr: Any, indices: Any, weights: Any, xy: Any, s_nb: Any, s_w: Any,
           goal_w: Any, gx: float, gy: float, g: Any, parent: Any, closed: Any,
           keys: Any, vals: Any, ctr: Any) -> bool:  # pragma: no cover - compiled
    """A* from the virtual start ``n`` to the virtual goal ``n + 1``; whether it was reached.

    ``s_nb``/``s_w``: the start's neighbours (``n + 1`` = the goal) and edge costs;
    ``goal_w[v]``: cost of the edge from roadmap vertex ``v`` to the goal (``inf``: none).
    ``ctr``: expanded, generated, peak heap size.
    """
    n = xy.shape[0]
    start = n
    goal = n + 1
    g[start] = 0.0
    size = heap_push(keys, vals, 0, 0.0, start)
    while size > 0:
        u = vals[0]
        size = heap_pop(keys, vals, size)
        if closed[u]:
            continue
        closed[u] = 1
        ctr[0] += 1
        if u == goal:
            return True
        if u == start:
            lo = 0
            hi = s_nb.shape[0]
        else:
            lo = indptr[u]
            hi = indptr[u + 1]
            w = goal_w[u]
            if w < np.inf and g[u] + w < g[goal]:
                g[goal] = g[u] + w
                parent[goal] = u
                size = heap_push(keys, vals, size, g[goal], goal)
                ctr[1] += 1
        for j in range(lo, hi):
            if u == start:
                v = s_nb[j]
                c = g[u] + s_w[j]
            else:
                v = indices[j]
                c = g[u] + weights[j]
            if closed[v] or c >= g[v]:
                continue
            g[v] = c
            parent[v] = u
            f = c if v == goal else c + np.sqrt((xy[v, 0] - gx) ** 2 + (xy[v, 1] - gy) ** 2)
            size = heap_push(keys, vals, size, f, v)
            ctr[1] += 1
            if size > ctr[2]:
                ctr[2] = size
    return False


class RoadmapGraph:
    """An undirected roadmap: vertices at points and weighted straight edges.

    Parameters
    ----------
    nodes : array_like, shape (n, 2)
        Vertices, continuous cell coordinates.
    edges : array_like of int, shape (m, 2)
        Vertex pairs (each edge once; it is used both ways).
    weights : array_like of float, shape (m,)
        Edge costs (``>=`` the edge's length for A* to stay exact).

    Examples
    --------
    >>> rg = RoadmapGraph([(0, 0), (4, 0), (4, 3)], [(0, 1), (1, 2)], [4.0, 3.0])
    >>> path, cost, expanded = rg.search((0, -1), (4, 4), ([0], [1.0]), ([2], [1.0]))
    >>> path.tolist(), cost
    ([[0.0, -1.0], [0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [4.0, 4.0]], 9.0)
    """

    def __init__(self, nodes: ArrayLike, edges: ArrayLike, weights: ArrayLike):
        self.nodes = np.ascontiguousarray(np.asarray(nodes, dtype=np.float64).reshape(-1, 2))
        self.edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        self.weights = np.asarray(weights, dtype=np.float64).reshape(-1)
        n = len(self.nodes)
        a = np.concatenate([self.edges[:, 0], self.edges[:, 1]])
        b = np.concatenate([self.edges[:, 1], self.edges[:, 0]])
        w = np.concatenate([self.weights, self.weights])
        order = np.argsort(a, kind="stable")
        self.indices = np.ascontiguousarray(b[order])
        self.csr_weights = np.ascontiguousarray(w[order])
        self.indptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(a, minlength=n), out=self.indptr[1:])

    @property
    def n(self) -> int:
        """Number of vertices."""
        return len(self.nodes)

    def degree(self) -> NDArray[np.int64]:
        """Edges at each vertex."""
        return np.diff(self.indptr)

    def search(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        start_links: tuple[ArrayLike, ArrayLike],
        goal_links: tuple[ArrayLike, ArrayLike],
        direct: float | None = None,
    ) -> tuple[NDArray[np.float64], float, int] | None:
        """The cheapest path from ``start`` to ``goal`` through the roadmap.

        Parameters
        ----------
        start, goal : (float, float)
            The query's points (temporary vertices).
        start_links, goal_links : (indices, costs)
            Roadmap vertices joined to the start / goal and the costs of those edges.
        direct : float, optional
            Cost of a direct start-goal edge, when there is one.

        Returns
        -------
        (points, cost, expanded) or None
            The waypoints from start to goal inclusive, the path's cost and the number
            of vertices expanded; ``None`` when the goal is not reachable.
        """
        n = self.n
        s_nb = np.asarray(start_links[0], dtype=np.int64).reshape(-1)
        s_w = np.asarray(start_links[1], dtype=np.float64).reshape(-1)
        if direct is not None and math.isfinite(direct):
            s_nb = np.append(s_nb, n + 1)
            s_w = np.append(s_w, float(direct))
        goal_w = np.full(n, np.inf)
        gi = np.asarray(goal_links[0], dtype=np.int64).reshape(-1)
        gw = np.asarray(goal_links[1], dtype=np.float64).reshape(-1)
        if len(gi):
            np.minimum.at(goal_w, gi, gw)
        g = np.full(n + 2, np.inf)
        parent = np.full(n + 2, -1, dtype=np.int64)
        closed = np.zeros(n + 2, dtype=np.uint8)
        cap = len(self.indices) + len(s_nb) + n + 4
        keys = np.empty(cap, dtype=np.float64)
        vals = np.empty(cap, dtype=np.int64)
        ctr = np.zeros(3, dtype=np.int64)
        s = np.asarray(start, dtype=np.float64).reshape(2)
        t = np.asarray(goal, dtype=np.float64).reshape(2)
        xy = self.nodes if n else np.zeros((0, 2))
        ok = _astar(self.indptr, self.indices, self.csr_weights, xy, s_nb, s_w, goal_w,
                    float(t[0]), float(t[1]), g, parent, closed, keys, vals, ctr)
        if not ok:
            return None
        chain = [n + 1]
        while chain[-1] != n:
            chain.append(int(parent[chain[-1]]))
        idx = chain[::-1]
        pts = np.empty((len(idx), 2))
        for i, v in enumerate(idx):
            pts[i] = s if v == n else t if v == n + 1 else self.nodes[v]
        return pts, float(g[n + 1]), int(ctr[0])

    def picture(self, kind: str = "roadmap") -> Roadmap:
        """The roadmap for pictures (:class:`navlab.core.result.Roadmap`)."""
        nodes = self.nodes.copy()
        edges = self.edges.copy()
        nodes.setflags(write=False)
        edges.setflags(write=False)
        return Roadmap(kind, nodes, edges)
