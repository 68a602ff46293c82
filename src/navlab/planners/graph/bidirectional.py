"""Bidirectional A*: one search from the start, one from the goal, meeting in between.

Both directions run Dijkstra on reduced costs with the *average potential*
``p_f(v) = (h_goal(v) - h_start(v)) / 2`` and ``p_r = -p_f`` (Ikeda et al. 1994;
Goldberg & Harrelson 2005). With a consistent heuristic both reduced costs are
non-negative, a closed node is final, and the search stops as soon as the two
frontier minima add up to at least the best meeting cost found so far. With the zero
heuristic it is bidirectional Dijkstra. The move costs of the grid are symmetric
(a move and its reverse cost the same), so the backward search runs on the same graph.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trace,
    trivial_result,
)
from navlab.planners.graph.best_first import admissibility_note
from navlab.planners.graph.heuristics import (
    diag_coefficient,
    heuristic_code,
    is_admissible,
    resolve_heuristic,
)
from navlab.planners.graph.space import grid_graph
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["bidirectional_astar"]


def bidirectional_astar(
    problem: Problem,
    *,
    heuristic: str = "auto",
    budget: Budget | None = None,
    record: bool = False,
) -> PlanResult:
    """Bidirectional A* with the average potential; optimal for admissible heuristics.

    ``expanded`` and ``generated`` count both directions; ``max_frontier`` is the
    peak of the two frontiers together.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((5, 7), bool); occ[0:4, 3] = True
    >>> r = bidirectional_astar(Problem(GridMap.from_occupancy(occ), (0, 0), (6, 0)))
    >>> round(r.cost, 4), r.path[0].tolist(), r.path[-1].tolist()
    (11.6569, [0, 0], [6, 0])
    """
    watch = Stopwatch()
    heuristic = resolve_heuristic(heuristic, problem.moves)
    hkind = heuristic_code(heuristic)
    ensure_compiled("bidirectional", bidirectional_astar)
    admissible, notes = admissibility_note(heuristic, problem)
    graph = grid_graph(problem.grid, problem.moves)
    meta: dict[str, Any] = {
        "options": {"heuristic": heuristic},
        "heuristic_admissible": admissible,
        "optimal": admissible,
        "notes": notes,
    }
    if problem.start == problem.goal:
        return trivial_result("bidirectional", problem, graph, record=record, watch=watch,
                              **meta)
    s, t = graph.index(problem.start), graph.index(problem.goal)
    diag_k = diag_coefficient(problem.moves)
    run = SearchRun("bidirectional", problem, graph, budget, record, 2 * graph.n, watch)
    with graph.workspaces(2) as (fw, rv):
        gen_f, ctr_f = fw.begin(s)
        gen_r, ctr_r = rv.begin(t)
        best = np.array([np.inf])
        sr, sc = divmod(s, graph.wp)
        tr, tc = divmod(t, graph.wp)
        # both endpoints start with the same key: p_f(s) = h(s, t) / 2 = p_r(t)
        p_s = 0.5 * float(_core.heuristic(hkind, abs(sr - tr), abs(sc - tc), diag_k))
        for ws, node, ctr in ((fw, s, ctr_f), (rv, t, ctr_r)):
            ws.keys[0], ws.vals[0] = p_s, node
            ctr[0] = 1  # heap size
        ctr_f[9] = 2

        def step(stop_at: int) -> int:
            return int(_core.bidirectional(
                graph.mask, graph.cost, graph.has_cost, graph.wp, problem.moves.diagonal_cost,
                s, t,
                fw.g, fw.parent, fw.seen, fw.keys, fw.vals, gen_f,
                rv.g, rv.parent, rv.seen, rv.keys, rv.vals, gen_r,
                ctr_f, ctr_r, best, hkind, diag_k, stop_at, run.order, record,
            ))

        def grow() -> None:
            for ws, ctr in ((fw, ctr_f), (rv, ctr_r)):
                if ctr[0] + 8 > ws.keys.shape[0]:
                    ws.grow_heap()

        status = drive(run.clock, lambda: int(ctr_f[1] + ctr_r[1]), step, grow)
        path = None
        if status is PlanStatus.FOUND:
            u, v = int(ctr_f[7]), int(ctr_f[8])
            head = trace(fw.parent, u, fw.g[u], int(ctr_f[1]))
            tail = trace(rv.parent, v, rv.g[v], int(ctr_r[1]))[::-1]
            path = np.concatenate([head, tail])
        return run.result(
            status, path,
            expanded=int(ctr_f[1] + ctr_r[1]), generated=int(ctr_f[2] + ctr_r[2]),
            max_frontier=int(ctr_f[9]),
            order_len=int(ctr_f[5]), **meta,
        )


def _optimal(problem: Problem, options: Mapping[str, Any]) -> bool:
    return is_admissible(options.get("heuristic", "auto"), problem.moves)


register(PlannerSpec(
    name="bidirectional", func=bidirectional_astar, family="graph", complete=True,
    summary="bidirectional A*: searches from both ends (average potential)",
    optimality="with an admissible heuristic", is_optimal=_optimal,
    options={"heuristic": "auto"},
))
