"""Breadth-first and depth-first search: the uninformed graph searches.

Neither looks at move costs while searching: BFS finds a path with the fewest moves
(optimal when every move costs the same: 4-connected, or 8-connected with diagonal
cost 1, and no cell costs), DFS finds some path. Both report the path's true cost
under the query's cost model.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult
from navlab.planners.graph import _core
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trivial_result,
)
from navlab.planners.graph.space import grid_graph
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["bfs", "dfs"]


def _bfs_optimal(problem: Problem, options: Mapping[str, Any] = {}) -> bool:
    return problem.moves.uniform_steps and not problem.grid.has_cost


def _uninformed(
    problem: Problem, algorithm: str, budget: Budget | None, record: bool
) -> PlanResult:
    watch = Stopwatch()
    ensure_compiled(algorithm, lambda p: _uninformed(p, algorithm, None, False))
    graph = grid_graph(problem.grid, problem.moves)
    optimal = algorithm == "bfs" and _bfs_optimal(problem)
    notes: tuple[str, ...] = ()
    if algorithm == "bfs" and not optimal:
        notes = ("BFS minimises the number of moves, not their cost, under this move model",)
    meta: dict[str, Any] = {
        "options": {}, "heuristic_admissible": None, "optimal": optimal, "notes": notes,
    }
    if problem.start == problem.goal:
        return trivial_result(algorithm, problem, graph, record=record, watch=watch, **meta)
    s, t = graph.index(problem.start), graph.index(problem.goal)
    run = SearchRun(algorithm, problem, graph, budget, record, graph.n, watch)
    with graph.workspaces(1) as (ws,):
        gen, ctr = ws.begin(s)
        if algorithm == "bfs":
            queue = ws.queue()
            queue[0] = s
            ctr[0], ctr[6] = 0, 1

            def step(stop_at: int) -> int:
                return int(_core.breadth_first(
                    graph.mask, graph.cost, graph.has_cost, graph.wp,
                    problem.moves.diagonal_cost, t,
                    ws.g, ws.parent, ws.seen, gen, queue, ctr, stop_at, run.order, record,
                ))

            def grow() -> None:  # pragma: no cover - a BFS queue never overflows
                raise AssertionError("BFS queue overflow")
        else:
            ws.vals[0] = s
            ctr[0] = 1

            def step(stop_at: int) -> int:
                return int(_core.depth_first(
                    graph.mask, graph.cost, graph.has_cost, graph.wp,
                    problem.moves.diagonal_cost, t,
                    ws.g, ws.parent, ws.seen, gen, ws.vals, ctr, stop_at, run.order, record,
                ))

            def grow() -> None:
                ws.grow_heap()

        status = drive(run.clock, lambda: int(ctr[1]), step, grow)
        return run.result(
            status, parent=ws.parent, goal=t, expanded=int(ctr[1]), generated=int(ctr[2]),
            max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


def bfs(problem: Problem, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
    """Breadth-first search: the path with the fewest moves.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, MoveModel, Problem
    >>> grid = GridMap.from_occupancy(np.zeros((3, 4), bool))
    >>> r = bfs(Problem(grid, (0, 0), (3, 2), MoveModel(connectivity=4)))
    >>> r.steps, r.cost, r.optimal
    (5, 5.0, True)
    """
    return _uninformed(problem, "bfs", budget, record)


def dfs(problem: Problem, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
    """Depth-first search: some path, often a long one; complete on finite grids.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> grid = GridMap.from_occupancy(np.zeros((3, 4), bool))
    >>> r = dfs(Problem(grid, (0, 0), (3, 2)))
    >>> r.found, r.path[0].tolist(), r.path[-1].tolist()
    (True, [0, 0], [3, 2])
    """
    return _uninformed(problem, "dfs", budget, record)


register(PlannerSpec(
    name="bfs", func=bfs, family="graph", complete=True,
    summary="breadth-first search: fewest moves",
    optimality="when every move costs the same (4-connected, or diagonal cost 1) "
    "and the map has no cell costs",
    is_optimal=_bfs_optimal,
))
register(PlannerSpec(
    name="dfs", func=dfs, family="graph", complete=True,
    summary="depth-first search: some path",
    optimality="never", is_optimal=lambda p, o: False,
))
