r"""Theta* and Lazy Theta*: A* on the grid whose parents need only line of sight.

Nash, Daniel, Koenig and Felner, *Theta\*: Any-Angle Path Planning on Grids* (JAIR
2010), and Nash, Koenig and Tovey, *Lazy Theta\*: Any-Angle Path Planning and Path
Length Analysis in 3D* (AAAI 2010). The vertices are the free cells' centres and the
search expands the 8 grid neighbours as A* does, but a cell may take its parent's
parent as its own parent when the segment between them is free, so paths run at any
angle and turn only at obstacle corners.

* ``theta-star`` (Basic Theta*) checks line of sight when a neighbour is generated,
  and only when the segment from the parent's parent would lower the neighbour's cost
  (otherwise the check could not change anything). It always weighs the grid edge too
  (path 2 of the paper), which with Euclidean costs changes nothing (the triangle
  inequality) and keeps the bound below on maps with cell costs, where a straight
  segment can cost more than two grid moves.
* ``lazy-theta-star`` assumes line of sight when it generates a neighbour and checks
  it only when the cell is expanded (``SetVertex``), falling back to the best expanded
  grid neighbour: far fewer segment checks, usually the same paths.

Line of sight is the one mechanism of :mod:`navlab.geometry.raycast` (closed
supercover: a segment may not even touch a blocked cell's corner), called from the
compiled kernel. Edge costs are the Euclidean length, or the line integral of the cell
costs (:func:`navlab.geometry.raycast.segment_integrals`), which equals the grid's own
cost for a grid move. The heuristic is the straight-line distance (admissible and
consistent: every cell costs at least 1).

Bounds (checked by the tests): the cost is never below the straight line from start
to goal and, for Basic Theta*, never above A*'s 8-connected cost (the A* argument
goes through because every grid edge is still weighed); Lazy Theta* is checked
against the same bounds on random maps. Neither is guaranteed to find the shortest
any-angle path.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from navlab.core.budget import Budget
from navlab.core.jit import njit
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.geometry.raycast import segment_cost_nb, segment_hit_nb
from navlab.planners._continuous import moves_note, waypoint_result
from navlab.planners.graph._core import EXHAUSTED, FOUND, GROW, PAUSED, heap_pop, heap_push
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["lazy_theta_star", "theta_star"]

_C: dict[str, Any] = {"cache": True, "nogil": True}

_DX = np.array([1, -1, 0, 0, 1, -1, 1, -1], dtype=np.int64)
_DY = np.array([0, 0, 1, -1, 1, 1, -1, -1], dtype=np.int64)
_SQRT2 = float(np.sqrt(2.0))


@njit(**_C)
def _edge(cost: Any, has_cost: bool, ax: int, ay: int, bx: int, by: int
          ) -> float:  # pragma: no cover - compiled
    if has_cost:
        return segment_cost_nb(cost, float(ax), float(ay), float(bx), float(by))
    return np.sqrt(float((ax - bx) ** 2 + (ay - by) ** 2))


@njit(**_C)
def _legal(blocked: Any, x: int, y: int, k: int) -> bool:  # pragma: no cover - compiled
    """Whether grid move ``k`` from free cell (x, y) is free (no corner touched)."""
    h, w = blocked.shape
    nx = x + _DX[k]
    ny = y + _DY[k]
    if nx < 0 or ny < 0 or nx >= w or ny >= h or blocked[ny, nx]:
        return False
    return not (k >= 4 and (blocked[y, nx] or blocked[ny, x]))


@njit(**_C)
def _theta(blocked: Any, cost: Any, has_cost: bool, goal: int, lazy: bool,
           g: Any, parent: Any, closed: Any, keys: Any, vals: Any, ctr: Any,
           stop_at: int, order: Any, record: bool) -> int:  # pragma: no cover - compiled
    """Resumable (Lazy) Theta* on a lazy-deletion heap.

    ``ctr``: heap size, expanded, generated, peak frontier, order length, line-of-sight
    checks. Returns FOUND, EXHAUSTED, PAUSED (at ``stop_at`` expansions) or GROW (the
    heap needs room for one more expansion).
    """
    w = blocked.shape[1]
    gx = goal % w
    gy = goal // w
    cap = keys.shape[0]
    while ctr[0] > 0:
        if ctr[1] >= stop_at:
            return PAUSED
        if ctr[0] + 8 > cap:
            return GROW
        u = vals[0]
        ku = keys[0]
        ctr[0] = heap_pop(keys, vals, ctr[0])
        if closed[u]:
            continue
        ux = u % w
        uy = u // w
        if ku > g[u] + np.sqrt(float((ux - gx) ** 2 + (uy - gy) ** 2)) + 1e-9:
            continue  # stale entry
        if lazy:
            p = parent[u]
            if p != u:
                ctr[5] += 1
                px = p % w
                py = p // w
                if segment_hit_nb(blocked, float(px), float(py), float(ux), float(uy)) >= 0:
                    # SetVertex: no line of sight, take the best expanded grid neighbour
                    best = np.inf
                    arg = -1
                    for k in range(8):
                        if not _legal(blocked, ux, uy, k):
                            continue
                        n = (uy + _DY[k]) * w + ux + _DX[k]
                        if closed[n]:
                            c = g[n] + _edge(cost, has_cost, ux, uy, ux + _DX[k], uy + _DY[k])
                            if c < best:
                                best = c
                                arg = n
                    g[u] = best
                    parent[u] = arg
        closed[u] = 1
        ctr[1] += 1
        if record:
            order[ctr[4]] = u
            ctr[4] += 1
        if u == goal:
            return FOUND
        pu = parent[u]
        pux = pu % w
        puy = pu // w
        for k in range(8):
            if not _legal(blocked, ux, uy, k):
                continue
            vx = ux + _DX[k]
            vy = uy + _DY[k]
            v = vy * w + vx
            if closed[v]:
                continue
            if lazy:
                cand = g[pu] + _edge(cost, has_cost, pux, puy, vx, vy)
                par = pu
                if pu != u and has_cost:
                    c2 = g[u] + _edge(cost, has_cost, ux, uy, vx, vy)
                    if c2 < cand:
                        cand = c2
                        par = u
            else:
                cand = g[u] + _edge(cost, has_cost, ux, uy, vx, vy)
                par = u
                if pu != u:
                    # the line of sight matters only if path 1 would improve on both
                    # path 2 and the neighbour's cost so far: check it only then
                    c1 = g[pu] + _edge(cost, has_cost, pux, puy, vx, vy)
                    if c1 <= cand and c1 < g[v]:
                        ctr[5] += 1
                        if segment_hit_nb(blocked, float(pux), float(puy), float(vx),
                                          float(vy)) < 0:
                            cand = c1
                            par = pu
            if cand < g[v]:
                g[v] = cand
                parent[v] = par
                f = cand + np.sqrt(float((vx - gx) ** 2 + (vy - gy) ** 2))
                ctr[0] = heap_push(keys, vals, ctr[0], f, v)
                ctr[2] += 1
                if ctr[0] > ctr[3]:
                    ctr[3] = ctr[0]
    return EXHAUSTED


def _search(problem: Problem, *, lazy: bool, algorithm: str, budget: Budget | None,
            record: bool) -> PlanResult:
    from navlab.planners.graph._common import ensure_compiled

    t0 = Stopwatch()
    # load (or compile) the kernels and the validity checker (scipy) once per process,
    # as one-time work (setup_ms), as the graph planners do
    ensure_compiled(algorithm, lambda p: _search(p, lazy=lazy, algorithm=algorithm,
                                                 budget=None, record=False))
    from navlab.cspace.validity import ValidityChecker

    checker = ValidityChecker(problem.grid)
    blocked = checker.blocked
    cost = checker.cost
    has_cost = cost is not None
    cost_arr = cost if cost is not None else np.ones((1, 1))
    h, w = blocked.shape
    n = h * w
    sx, sy = problem.start
    tx, ty = problem.goal
    s, t = sy * w + sx, ty * w + tx
    notes = moves_note(problem, algorithm)
    if not has_cost:
        opts: dict[str, Any] = {}
    else:
        opts = {}
        notes += ("cost is the line integral of the cell costs along the segments",)
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    closed = np.zeros(n, dtype=np.uint8)
    cap = 1024
    keys = np.empty(cap, dtype=np.float64)
    vals = np.empty(cap, dtype=np.int64)
    ctr = np.zeros(6, dtype=np.int64)
    order = np.empty(n if record else 1, dtype=np.int64)
    g[s] = 0.0
    parent[s] = s
    keys[0] = float(np.hypot(sx - tx, sy - ty))
    vals[0] = s
    ctr[0] = ctr[2] = ctr[3] = 1
    clock = (budget or Budget()).start()
    status = PlanStatus.NO_PATH
    while True:
        limit, why = clock.next_chunk(int(ctr[1]))
        if why is not None:
            status = why
            break
        code = _theta(blocked, cost_arr, has_cost, t, lazy, g, parent, closed, keys, vals,
                      ctr, int(ctr[1]) + limit, order, record)
        if code == GROW:
            cap *= 2
            keys = np.resize(keys, cap)
            vals = np.resize(vals, cap)
        elif code == FOUND:
            status = PlanStatus.FOUND
            break
        elif code == EXHAUSTED:
            break
    points = None
    if status is PlanStatus.FOUND:
        chain = [t]
        while chain[-1] != s:
            chain.append(int(parent[chain[-1]]))
        idx = np.array(chain[::-1], dtype=np.int64)
        points = np.stack([idx % w, idx // w], axis=1).astype(np.float64)
    exp_order = None
    if record:
        o = order[: int(ctr[4])]
        exp_order = np.stack([o % w, o // w], axis=1)
        exp_order.setflags(write=False)
    return waypoint_result(
        algorithm, problem, checker, status, points, t0=t0, options=opts, notes=notes,
        expanded=int(ctr[1]), generated=int(ctr[2]), max_frontier=int(ctr[3]),
        stats={"collision_checks": int(ctr[5])}, expansion_order=exp_order,
        cost=float(g[t]) if status is PlanStatus.FOUND else None,
    )


def theta_star(problem: Problem, *, budget: Budget | None = None,
               record: bool = False) -> PlanResult:
    """Basic Theta*: line of sight to the parent's parent, checked on generation.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> r = theta_star(Problem(GridMap.from_occupancy(np.zeros((5, 9), bool)), (0, 0), (8, 3)))
    >>> r.path.tolist(), round(r.cost, 4)           # one straight segment
    ([[0.0, 0.0], [8.0, 3.0]], 8.544)
    """
    return _search(problem, lazy=False, algorithm="theta-star", budget=budget, record=record)


def lazy_theta_star(problem: Problem, *, budget: Budget | None = None,
                    record: bool = False) -> PlanResult:
    """Lazy Theta*: line of sight assumed on generation, checked on expansion.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((7, 9), bool); occ[1:6, 4] = True
    >>> r = lazy_theta_star(Problem(GridMap.from_occupancy(occ), (0, 3), (8, 3)))
    >>> r.path.tolist()
    [[0.0, 3.0], [4.0, 6.0], [8.0, 3.0]]
    """
    return _search(problem, lazy=True, algorithm="lazy-theta-star", budget=budget,
                   record=record)


_ANYANGLE: dict[str, Any] = dict(family="any-angle", complete=True, continuous=True,
                 optimality="never (any-angle paths; cost between the straight line and "
                 "A*'s grid cost)", is_optimal=lambda p, o: False)

register(PlannerSpec(
    name="theta-star", func=theta_star,
    summary="Theta*: A* with line-of-sight parents (any-angle paths)", **_ANYANGLE,
))
register(PlannerSpec(
    name="lazy-theta-star", func=lazy_theta_star,
    summary="Lazy Theta*: Theta* checking line of sight on expansion", **_ANYANGLE,
))
