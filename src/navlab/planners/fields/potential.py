"""Field planners: potential-field descent and the navigation function.

* ``potential-field``: normalised gradient descent on Khatib's attractive plus
  repulsive potential (:mod:`navlab.cspace.potential`, the one implementation that the
  potential-field controller shares), the repulsion from the C-space obstacles of the
  map (:class:`navlab.cspace.potential.GridClearance`, the map edge a wall). Every step
  is a free segment (the validity checker halves a step that would touch a blocked
  cell). It is not complete: where attraction and repulsion balance (in front of a
  U-shaped obstacle, say) it stalls. That is reported as a result, not an exception:
  status ``local_minimum``, a note naming the place, and ``stats["stall_at"]``
  (continuous cell coordinates); with ``record=True`` the trail it drove is kept in
  ``result.roadmap`` (kind ``"trail"``) for pictures.
* ``navigation-function``: descent on the cost-to-go from the goal
  (:func:`navlab.distance_field`, Dijkstra to exhaustion), a potential whose only
  minimum is the goal: from every cell some neighbour is cheaper by exactly the move
  between them, so the descent never stalls and its path of cells is optimal under the
  move model (the same cost as Dijkstra's).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.planners._continuous import (
    check_int,
    check_number,
    checker_for,
    moves_note,
    trivial,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["navigation_function", "potential_field"]


def potential_field(problem: Problem, *, budget: Budget | None = None, record: bool = False,
                    zeta: float = 1.0, d_star: float = 10.0, eta: float = 100.0,
                    rho0: float = 5.0, step: float = 0.5, max_steps: int | None = None,
                    window: int = 20) -> PlanResult:
    """Gradient descent on attractive plus repulsive potentials (cells as units).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((21, 21), bool); occ[5:16, 14] = occ[5, 9:15] = occ[15, 9:15] = True
    >>> r = potential_field(Problem(GridMap.from_occupancy(occ), (2, 10), (19, 10)))
    >>> r.status.value, r.notes[0].split(":")[0]             # stuck inside the U
    ('local_minimum', 'local minimum at 11.5,10.0 cells')
    """
    from navlab.cspace.potential import GridClearance, PotentialField, descend

    algorithm = "potential-field"
    t0 = Stopwatch()
    warm_on_tiny("potential-field", potential_field)  # once per process: one-time work
    checker = checker_for(problem)
    gains = {k: check_number(k, v) for k, v in
             (("zeta", zeta), ("d_star", d_star), ("eta", eta), ("rho0", rho0),
              ("step", step))}
    w = check_int("window", window, low=2)
    default_steps = 20 * (problem.grid.width + problem.grid.height)
    steps = default_steps if max_steps is None else check_int("max_steps", max_steps)
    if budget is not None and budget.max_expansions is not None:
        steps = min(steps, int(budget.max_expansions))
    options: dict[str, Any] = {**gains, "max_steps": max_steps, "window": w}
    notes = moves_note(problem, algorithm)
    same = trivial(algorithm, problem, t0, options, notes)
    if same is not None:
        return same
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options=options, notes=notes)
    src = problem.grid._cache.get("grid_clearance")
    if src is None:
        src = problem.grid._cache["grid_clearance"] = GridClearance(checker.blocked)
    field = PotentialField(tuple(float(v) for v in problem.goal), src,  # type: ignore[arg-type]
                           zeta=gains["zeta"], d_star=gains["d_star"], eta=gains["eta"],
                           rho0=gains["rho0"])
    d = descend(field, problem.start, step=gains["step"], goal_tolerance=gains["step"],
                max_steps=steps, window=w,
                valid=lambda a, b: checker.segment_valid_xy(float(a[0]), float(a[1]),
                                                            float(b[0]), float(b[1])))
    stats: dict[str, Any] = {"collision_checks": checker.checks, "descent_steps": d.steps,
                             "stall_at": None if d.stall_at is None else
                             [round(d.stall_at[0], 6), round(d.stall_at[1], 6)]}
    if d.status == "goal":
        status = PlanStatus.FOUND
    elif d.status == "local_minimum":
        status = PlanStatus.LOCAL_MINIMUM
        assert d.stall_at is not None
        sx, sy = d.stall_at
        where = f"{sx:.1f},{sy:.1f} cells"
        if problem.grid.resolution is not None:
            wx, wy = problem.grid.cell_to_world((sx, sy)).tolist()
            where += f" (world {wx:.3f}, {wy:.3f} m)"
        notes = (f"local minimum at {where}: {d.reason}", *notes)
    else:
        status = PlanStatus.ITERATION_LIMIT
        notes = (d.reason, *notes)
    trail = None
    if record:
        n = len(d.points)
        trail = Roadmap("trail", d.points.copy(),
                        np.stack([np.arange(n - 1), np.arange(1, n)], axis=1))
    return waypoint_result(algorithm, problem, checker, status, d.points, t0=t0,
                           options=options, notes=notes, expanded=d.steps,
                           stats=stats, roadmap=trail)


def navigation_function(problem: Problem, *, budget: Budget | None = None,
                        record: bool = False) -> PlanResult:
    """Steepest descent on the Dijkstra cost-to-go from the goal: no local minima.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((21, 21), bool); occ[5:16, 14] = occ[5, 9:15] = occ[15, 9:15] = True
    >>> r = navigation_function(Problem(GridMap.from_occupancy(occ), (2, 10), (19, 10)))
    >>> r.found, round(r.cost, 4), r.path[0].tolist(), r.path[-1].tolist()
    (True, 23.1421, [2, 10], [19, 10])
    """
    from navlab.planners.graph.best_first import distance_field

    t0 = Stopwatch()
    warm_on_tiny("navigation-function", navigation_function)  # one-time work, once
    m = problem.moves
    counts: dict[str, int] = {}
    field = distance_field(problem.grid, problem.goal, connectivity=m.connectivity,
                           diagonal_cost=m.diagonal_cost, corner_cutting=m.corner_cutting,
                           counts=counts)
    reached = np.isfinite(field)
    expanded = int(np.count_nonzero(reached))
    order = None
    if record:
        r, c = np.nonzero(reached)
        k = np.argsort(field[r, c], kind="stable")
        order = np.stack([c[k], r[k]], axis=1).astype(np.int64)
        order.setflags(write=False)
    sx, sy = problem.start
    common: dict[str, Any] = dict(algorithm="navigation-function", start=problem.start,
                                  goal=problem.goal, expanded=expanded,
                                  generated=counts.get("generated", expanded),
                                  max_frontier=counts.get("max_frontier", 0),
                                  options={}, optimal=True,
                                  expansion_order=order)
    if not math.isfinite(field[sy, sx]):
        return PlanResult._build(status=PlanStatus.NO_PATH, **t0.fields(), **common)
    occ = problem.grid.occupancy
    cost = problem.grid.cost
    h, w = occ.shape
    dirs = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    if m.connectivity == 8:
        dirs += [(1, 1), (-1, 1), (1, -1), (-1, -1)]
    x, y = sx, sy
    path = [(x, y)]
    length = 0.0
    while (x, y) != problem.goal:
        best, bx, by, bstep = math.inf, -1, -1, 0.0
        for dx, dy in dirs:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h) or occ[ny, nx]:
                continue
            diag = dx != 0 and dy != 0
            if diag and not m.corner_cutting and (occ[y, nx] or occ[ny, x]):
                continue
            step = m.diagonal_cost if diag else 1.0
            mc = step if cost is None else step * 0.5 * (cost[y, x] + cost[ny, nx])
            v = field[ny, nx] + mc
            if v < best - 1e-12:
                best, bx, by, bstep = v, nx, ny, (math.sqrt(2.0) if diag else 1.0)
        x, y = bx, by
        path.append((x, y))
        length += bstep
    p = np.array(path, dtype=np.int64)
    p.setflags(write=False)
    return PlanResult._build(status=PlanStatus.FOUND, path=p, cost=float(field[sy, sx]),
                             length=length, **t0.fields(), **common)


register(PlannerSpec(
    name="potential-field", func=potential_field, family="field", complete=False,
    continuous=True,
    summary="potential field: descent on attractive + repulsive potentials (Khatib)",
    optimality="never", is_optimal=lambda p, o: False,
    options={"zeta": 1.0, "d_star": 10.0, "eta": 100.0, "rho0": 5.0, "step": 0.5,
             "max_steps": None, "window": 20},
))
register(PlannerSpec(
    name="navigation-function", func=navigation_function, family="field", complete=True,
    summary="navigation function: descent on the Dijkstra cost-to-go (no local minima)",
    optimality="always", is_optimal=lambda p, o: True,
))
