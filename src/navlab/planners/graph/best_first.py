"""Dijkstra, greedy best-first, A* and weighted A*: one best-first search.

All four expand the frontier node of least ``f = wg * g + wh * h``, where ``g`` is the
cost from the start and ``h`` the heuristic estimate to the goal:

==================  ======  ======  =====================================
planner             ``wg``  ``wh``  guarantee
==================  ======  ======  =====================================
Dijkstra            1       0       optimal
A*                  1       1       optimal when ``h`` is admissible
weighted A*         1       w       cost within ``w`` times the optimum
greedy best-first   0       1       none (usually few expansions)
==================  ======  ======  =====================================

That is how the lecture notes present them (Dijkstra is A* with ``h = 0``; greedy is A*
without ``g``), and it is literally how they run here: one compiled kernel,
:func:`navlab.planners.graph._core.best_first`, with different weights.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.problem import SQRT2, MoveModel, Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trace,
    trivial_result,
)
from navlab.planners.graph.heuristics import (
    diag_coefficient,
    heuristic_code,
    is_admissible,
    resolve_heuristic,
)
from navlab.planners.graph.space import grid_graph
from navlab.planners.registry import PlannerSpec, register

__all__ = ["astar", "best_first_search", "dijkstra", "distance_field", "greedy"]


def check_weight(weight: Any) -> float:
    """Validate an A* weight (a finite number >= 1)."""
    try:
        w = float(weight)
    except (TypeError, ValueError):
        raise InvalidOption(f"weight must be a number >= 1, got {weight!r}") from None
    if isinstance(weight, bool) or not math.isfinite(w) or w < 1:
        raise InvalidOption(f"weight must be a number >= 1, got {weight!r}")
    return w


def admissibility_note(heuristic: str, problem: Problem) -> tuple[bool, tuple[str, ...]]:
    """Whether ``heuristic`` is admissible here, and the warning to attach if not."""
    ok = is_admissible(heuristic, problem.moves)
    if ok:
        return True, ()
    return False, (
        f"heuristic {heuristic!r} is not admissible with {problem.moves.describe()}: "
        "it can overestimate, so the path may not be optimal",
    )


def best_first_search(
    problem: Problem,
    *,
    wg: float,
    wh: float,
    heuristic: str = "auto",
    algorithm: str = "best_first",
    budget: Budget | None = None,
    record: bool = False,
    options: Mapping[str, Any] | None = None,
    optimal: bool = False,
    notes: tuple[str, ...] = (),
    tie_break: bool = False,
) -> PlanResult:
    """Best-first search on ``f = wg * g + wh * h``; the engine of the four planners.

    Parameters
    ----------
    problem : Problem
        Map, endpoints and move model.
    wg, wh : float
        Weights on the cost so far and on the heuristic.
    heuristic : str
        One of :data:`navlab.planners.graph.heuristics.HEURISTICS`.
    algorithm : str
        Name reported in the result.
    budget : Budget, optional
        Expansion / time / cancel limits.
    record : bool
        Keep the expansion order in the result.
    options, optimal, notes
        Passed through to the result.
    tie_break : bool
        Order equal ``f`` by larger ``g`` first.

    Returns
    -------
    PlanResult
    """
    heuristic = resolve_heuristic(heuristic, problem.moves)
    hkind = heuristic_code(heuristic)
    ensure_compiled("best_first", lambda p: best_first_search(p, wg=1.0, wh=1.0))
    graph = grid_graph(problem.grid, problem.moves)
    admissible = is_admissible(heuristic, problem.moves) if wh != 0 else None
    meta: dict[str, Any] = {
        "options": dict(options or {}),
        "heuristic_admissible": admissible,
        "optimal": optimal,
        "notes": notes,
    }
    if problem.start == problem.goal:
        return trivial_result(algorithm, problem, graph, record=record, **meta)
    s, t = graph.index(problem.start), graph.index(problem.goal)
    diag_k = diag_coefficient(problem.moves)
    run = SearchRun(algorithm, problem, graph, budget, record, graph.n)
    with graph.workspaces(1) as (ws,):
        gen = ws.next_generation()
        ctr = np.zeros(16, dtype=np.int64)
        ws.g[s] = 0.0
        ws.parent[s] = -1
        ws.seen[s] = gen
        wr, wc = divmod(t, graph.wp)
        sr, sc = divmod(s, graph.wp)
        h0 = float(_core.heuristic(hkind, abs(sr - wr), abs(sc - wc), diag_k))
        ws.keys[0], ws.vals[0], ws.sec[0] = wh * h0, s, 0.0
        ctr[0], ctr[2], ctr[3], ctr[4] = 1, 1, 1, 1

        def step(stop_at: int) -> int:
            return int(
                _core.best_first(
                    graph.mask, graph.cost, graph.has_cost, graph.wp,
                    problem.moves.diagonal_cost, t,
                    ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ws.sec, ctr,
                    float(wg), float(wh), hkind, diag_k, bool(tie_break), stop_at,
                    run.order, record,
                )
            )

        status = drive(run.clock, lambda: int(ctr[1]), step, ws.grow_heap)
        path = None
        if status is PlanStatus.FOUND:
            path = trace(ws.parent, t, np.empty(int(ctr[1]) + 2, dtype=np.int32))
        return run.result(
            status, path, expanded=int(ctr[1]), generated=int(ctr[2]),
            max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


def dijkstra(
    problem: Problem, *, budget: Budget | None = None, record: bool = False
) -> PlanResult:
    """Dijkstra's algorithm: best-first on ``g`` alone; always optimal.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> grid = GridMap.from_occupancy(np.zeros((3, 3), bool))
    >>> r = dijkstra(Problem(grid, (0, 0), (2, 2)))
    >>> r.found, round(r.cost, 4), r.path.tolist()
    (True, 2.8284, [[0, 0], [1, 1], [2, 2]])
    """
    return best_first_search(
        problem, wg=1.0, wh=0.0, heuristic="zero", algorithm="dijkstra",
        budget=budget, record=record, optimal=True,
    )


TIE_BREAKS = ("auto", "depth", "none")


def resolve_tie_break(tie_break: str, problem: Problem) -> bool:
    """Whether to order equal ``f`` by larger ``g``.

    ``"auto"`` does so when every move costs the same (4-connected, or diagonal cost
    1, and no cell costs): there ties are everywhere and breaking them toward the goal
    saves most expansions. On octile grids it saves almost none and costs time per
    expansion, so ``"auto"`` leaves them to the heap.
    """
    if tie_break not in TIE_BREAKS:
        raise InvalidOption(
            f"unknown tie_break {tie_break!r}; choose one of {', '.join(TIE_BREAKS)}"
        )
    if tie_break == "auto":
        return problem.moves.uniform_steps and not problem.grid.has_cost
    return tie_break == "depth"


def astar(
    problem: Problem,
    *,
    heuristic: str = "auto",
    weight: float = 1.0,
    tie_break: str = "auto",
    budget: Budget | None = None,
    record: bool = False,
) -> PlanResult:
    """A* (``weight = 1``) or weighted A* (``weight = w > 1``: cost at most ``w`` x optimal).

    ``tie_break`` orders nodes of equal ``f``: ``"depth"`` (larger ``g`` first),
    ``"none"`` (heap order), or ``"auto"`` (depth when every move costs the same; see
    :func:`resolve_tie_break`). It changes which optimal path is found and how many
    nodes are expanded, never the cost.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((5, 5), bool); occ[1:4, 2] = True
    >>> r = astar(Problem(GridMap.from_occupancy(occ), (0, 2), (4, 2)))
    >>> round(r.cost, 4), r.steps
    (6.8284, 6)
    >>> astar(Problem(GridMap.from_occupancy(occ), (0, 2), (4, 2)), weight=0.5)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: weight must be a number >= 1, got 0.5
    """
    heuristic = resolve_heuristic(heuristic, problem.moves)
    w = check_weight(weight)
    tie = resolve_tie_break(tie_break, problem)
    admissible, notes = admissibility_note(heuristic, problem)
    if w > 1:
        notes += (f"weighted A* (w={w:g}): cost within {w:g} x optimal"
                  + ("" if admissible else " only for an admissible heuristic"),)
    return best_first_search(
        problem, wg=1.0, wh=w, heuristic=heuristic, algorithm="astar", budget=budget,
        record=record, options={"heuristic": heuristic, "weight": w, "tie_break": tie_break},
        optimal=admissible and w == 1.0, notes=notes, tie_break=tie,
    )


def greedy(
    problem: Problem,
    *,
    heuristic: str = "auto",
    budget: Budget | None = None,
    record: bool = False,
) -> PlanResult:
    """Greedy best-first search: best-first on ``h`` alone; fast, not optimal.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> grid = GridMap.from_occupancy(np.zeros((1, 6), bool))
    >>> greedy(Problem(grid, (0, 0), (5, 0))).expanded    # straight at the goal
    6
    """
    heuristic = resolve_heuristic(heuristic, problem.moves)
    return best_first_search(
        problem, wg=0.0, wh=1.0, heuristic=heuristic, algorithm="greedy", budget=budget,
        record=record, options={"heuristic": heuristic}, optimal=False,
    )


def distance_field(
    grid: GridMap,
    source: Sequence[int],
    *,
    connectivity: int = 8,
    diagonal_cost: float = SQRT2,
    corner_cutting: bool = False,
) -> NDArray[np.float64]:
    """Cost of the cheapest path from ``source`` to every cell (Dijkstra to exhaustion).

    Parameters
    ----------
    grid : GridMap
    source : (int, int)
        Cell ``(x, y)``.
    connectivity, diagonal_cost, corner_cutting
        The move model, as for :func:`navlab.plan`.

    Returns
    -------
    ndarray of float64, shape (H, W)
        Indexed ``[row, col]``; ``inf`` where unreachable (and on obstacles).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> d = distance_field(GridMap.from_occupancy(np.zeros((2, 3), bool)), (0, 0))
    >>> np.round(d, 3).tolist()
    [[0.0, 1.0, 2.0], [1.0, 1.414, 2.414]]
    """
    moves = MoveModel(connectivity, diagonal_cost, corner_cutting)
    problem = Problem(grid, tuple(source), tuple(source), moves)  # type: ignore[arg-type]
    ensure_compiled("best_first", lambda p: best_first_search(p, wg=1.0, wh=1.0))
    graph = grid_graph(grid, moves)
    s = graph.index(problem.start)
    with graph.workspaces(1) as (ws,):
        gen = ws.next_generation()
        ctr = np.zeros(16, dtype=np.int64)
        ws.g[s] = 0.0
        ws.parent[s] = -1
        ws.seen[s] = gen
        ws.keys[0], ws.vals[0], ws.sec[0] = 0.0, s, 0.0
        ctr[0], ctr[2], ctr[3], ctr[4] = 1, 1, 1, 1
        order = np.empty(1, dtype=np.int32)
        while True:
            code = _core.best_first(
                graph.mask, graph.cost, graph.has_cost, graph.wp, moves.diagonal_cost, -1,
                ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ws.sec, ctr,
                1.0, 0.0, 0, 0.0, False, 1 << 62, order, False,
            )
            if code != _core.GROW:
                break
            ws.grow_heap()
        reached = (ws.seen == gen + 1).reshape(graph.hp, graph.wp)[1:-1, 1:-1]
        g = ws.g.reshape(graph.hp, graph.wp)[1:-1, 1:-1]
        return np.where(reached, g, np.inf)


def _astar_optimal(problem: Problem, options: Mapping[str, Any]) -> bool:
    return bool(
        is_admissible(options.get("heuristic", "auto"), problem.moves)
        and float(options.get("weight", 1.0)) == 1.0
    )


register(PlannerSpec(
    name="dijkstra", func=dijkstra, family="graph", complete=True,
    summary="Dijkstra: uniform-cost search, best-first on g",
    optimality="always", is_optimal=lambda p, o: True,
))
register(PlannerSpec(
    name="greedy", func=greedy, family="graph", complete=True,
    summary="greedy best-first: best-first on h",
    optimality="never", is_optimal=lambda p, o: False,
    options={"heuristic": "auto"},
))
register(PlannerSpec(
    name="astar", func=astar, family="graph", complete=True,
    summary="A*: best-first on g + w*h (weighted A* for w > 1)",
    optimality="with an admissible heuristic and weight 1",
    is_optimal=_astar_optimal,
    options={"heuristic": "auto", "weight": 1.0, "tie_break": "auto"},
))
