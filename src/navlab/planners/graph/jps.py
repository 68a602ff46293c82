"""Jump Point Search: A* that expands only jump points (uniform-cost grids).

Optimal, the same cost as A*, on 8-connected grids with uniform cell costs and no
corner cutting (MovingAI's setting). The kernel is :func:`navlab.planners.graph._jps.jps`;
its rules are in that module's docstring. Jumps are looked up in a table of jump
distances built once per map (16 bytes per cell; :func:`build_jump_table`), so a
query costs O(1) per successor. ``expanded`` counts jump points, so it is
far smaller than A*'s count on open maps; ``path`` lists every cell, the segments
between jump points filled in.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.problem import Problem
from navlab.core.result import PlanResult
from navlab.planners.graph import _jps
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trivial_result,
)
from navlab.planners.graph.heuristics import diag_coefficient
from navlab.planners.graph.space import GridGraph, grid_graph
from navlab.planners.registry import PlannerSpec, register

__all__ = ["build_jump_table", "jps", "jps_requirement", "jump_table"]


def jps_requirement(problem: Problem) -> str | None:
    """Why JPS cannot solve ``problem`` (``None`` when it can).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, MoveModel, Problem
    >>> grid = GridMap.from_occupancy(np.zeros((2, 2), bool))
    >>> jps_requirement(Problem(grid, (0, 0), (1, 1), MoveModel(connectivity=4)))
    'needs an 8-connected grid'
    """
    m = problem.moves
    if m.connectivity != 8:
        return "needs an 8-connected grid"
    if m.corner_cutting:
        return "needs diagonal moves without corner cutting"
    if not 1.0 < m.diagonal_cost < 2.0:
        return "needs a diagonal cost strictly between 1 and 2"
    if problem.grid.has_cost:
        return "needs uniform cell costs (the map has a cost layer)"
    return None


def jps(problem: Problem, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
    """Jump Point Search with the octile heuristic; optimal on uniform-cost grids.

    Raises
    ------
    InvalidOption
        When the problem is not one JPS can solve (see :func:`jps_requirement`).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> from navlab.planners.graph.best_first import astar
    >>> occ = np.zeros((20, 30), bool); occ[3:17, 15] = True
    >>> p = Problem(GridMap.from_occupancy(occ), (2, 10), (28, 10))
    >>> r, a = jps(p), astar(p)
    >>> round(r.cost, 6) == round(a.cost, 6), r.expanded < a.expanded
    (True, True)
    """
    why = jps_requirement(problem)
    if why is not None:
        raise InvalidOption(f"jps {why}")
    ensure_compiled("jps", jps)
    graph = grid_graph(problem.grid, problem.moves)
    meta: dict[str, Any] = {
        "options": {}, "heuristic_admissible": True, "optimal": True, "notes": (),
    }
    if problem.start == problem.goal:
        return trivial_result("jps", problem, graph, record=record, **meta)
    s, t = graph.index(problem.start), graph.index(problem.goal)
    free = graph.free_padded()
    table = jump_table(graph)
    diag_k = diag_coefficient(problem.moves)
    run = SearchRun("jps", problem, graph, budget, record, graph.n)
    with graph.workspaces(1) as (ws,):
        gen, ctr = ws.begin(s)
        ws.keys[0], ws.vals[0] = 0.0, s
        ctr[0] = 1  # heap size

        def step(stop_at: int) -> int:
            return int(_jps.jps(
                graph.mask, free, table, graph.wp, problem.moves.diagonal_cost, s, t,
                ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ctr,
                diag_k, stop_at, run.order, record,
            ))

        status = drive(run.clock, lambda: int(ctr[1]), step, ws.grow_heap)
        # the parent links join jump points; the result fills in the cells between
        return run.result(
            status, parent=ws.parent, goal=t, segments=True, expanded=int(ctr[1]),
            generated=int(ctr[2]), max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


def build_jump_table(graph: GridGraph) -> NDArray[np.integer]:
    """The jump distances of every cell in each of the 8 directions (see :mod:`._jps`).

    int16 (16 bytes per cell) while every distance fits, int32 beyond; built in one
    compiled pass per direction, once per map.
    """
    dtype = np.int16 if max(graph.hp, graph.wp) < 32000 else np.int32
    table = np.empty((8, graph.n), dtype=dtype)
    _jps.jump_table(graph.mask, graph.free_padded(), graph.wp, table)
    return table


def jump_table(graph: GridGraph) -> NDArray[np.integer]:
    """The map's jump table, built on first use and kept with its search graph."""
    return graph.derived("jps_jump_table", build_jump_table)


def _optimal(problem: Problem, options: Mapping[str, Any]) -> bool:
    return jps_requirement(problem) is None


register(PlannerSpec(
    name="jps", func=jps, family="graph", complete=True,
    summary="Jump Point Search: A* over jump points (uniform-cost grids)",
    optimality="on the grids it supports (8-connected, uniform costs, no corner cutting)",
    is_optimal=_optimal, requires=jps_requirement,
))
