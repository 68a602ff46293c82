"""Jump Point Search: A* that expands only jump points (uniform-cost grids).

Optimal, the same cost as A*, on 8-connected grids with uniform cell costs and no
corner cutting (MovingAI's setting). The kernel is
:func:`navlab.planners.graph._jps.jps_search`; its rules are in that module's
docstring. Jumps are looked up in a table of jump distances built once per map (8
bytes per cell, int8 with an escape code for jumps longer than 127 cells;
:func:`build_compact_table`), so a query costs O(1) per successor. By default
diagonal jumps use *jump-point pruning* (Harabor & Grastien, ICAPS 2014): they do
not stop at intermediate jump points but generate those points' straight
successors directly, which roughly halves the expansions; ``pruning=False`` gives
the classic rule. ``expanded`` counts jump points, so it is far smaller than A*'s
count on open maps; ``path`` lists every cell, the segments between jump points
filled in.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core, _jps
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trivial_result,
)
from navlab.planners.graph.heuristics import diag_coefficient
from navlab.planners.graph.space import GridGraph, grid_graph
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = [
    "JpsMap", "build_compact_table", "build_jump_table", "jps", "jps_map",
    "jps_requirement", "jump_table",
]

#: escape codes of the compact table, by dtype: (lim, esc)
_ESCAPE = {np.dtype(np.int8): (127, -128), np.dtype(np.int16): (32767, -32768)}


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


class JpsMap:
    """Everything a JPS query needs of one map and move model, resolved once.

    Attributes
    ----------
    table : ndarray, shape (N, 8)
        The compact jump table (:func:`build_compact_table`).
    lim, esc : int
        Its escape rule: entries of magnitude above ``lim`` read ``esc``.
    wp : int
        Padded width.
    diag, diag_k : float
        Diagonal step cost and the octile heuristic's coefficient.
    margin : int
        The most heap entries one expansion may push (``8 * min(rows, cols) + 16``).
    """

    __slots__ = ("diag", "diag_k", "esc", "lim", "margin", "table", "wp")

    def __init__(self, graph: GridGraph, dtype: Any = np.int8):
        self.table = build_compact_table(graph, dtype)
        self.lim, self.esc = _ESCAPE[self.table.dtype]
        self.wp = graph.wp
        self.diag = float(graph.moves.diagonal_cost)
        self.diag_k = diag_coefficient(graph.moves)
        self.margin = 8 * min(graph.hp, graph.wp) + 16


def jps_map(graph: GridGraph) -> JpsMap:
    """The map's :class:`JpsMap`, built on first use and kept with its search graph."""
    return graph.derived("jps_map", JpsMap)


def jps(
    problem: Problem, *, budget: Budget | None = None, record: bool = False,
    pruning: bool = True,
) -> PlanResult:
    """Jump Point Search with the octile heuristic; optimal on uniform-cost grids.

    Parameters
    ----------
    pruning : bool
        Jump-point pruning (default); ``False`` puts every intermediate jump point
        of a diagonal jump on the open list (the classic rule). Same cost either way.

    Raises
    ------
    InvalidOption
        When the problem is not one JPS can solve (see :func:`jps_requirement`), or
        ``pruning`` is not a bool.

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
    watch = Stopwatch()
    if pruning is not True and pruning is not False:
        raise InvalidOption(f"jps option pruning must be true or false, not {pruning!r}")
    why = jps_requirement(problem)
    if why is not None:
        raise InvalidOption(f"jps {why}")
    ensure_compiled("jps", jps)
    graph = grid_graph(problem.grid, problem.moves)
    meta: dict[str, Any] = {
        "options": {"pruning": pruning}, "heuristic_admissible": True, "optimal": True,
        "notes": (),
    }
    if problem.start == problem.goal:
        return trivial_result("jps", problem, graph, record=record, watch=watch, **meta)
    jm = graph.derived("jps_map", JpsMap)  # one-time work, the first query on a map
    wp = jm.wp
    s = (problem.start[1] + 1) * wp + problem.start[0] + 1
    t = (problem.goal[1] + 1) * wp + problem.goal[0] + 1
    if record or (budget is not None and (
            budget.max_expansions is not None or budget.time_limit is not None
            or budget.cancel is not None)):
        return _jps_driven(problem, graph, jm, s, t, budget, record, pruning, meta, watch)
    with graph.workspaces(1) as (ws,):
        (status, gen, keys, vals, path, cost, length, expanded, generated,
         peak) = _jps.jps_plan(
            jm.table, wp, jm.diag, jm.diag_k, jm.esc, jm.lim, jm.margin, pruning, s, t,
            ws.g, ws.parent, ws.seen, ws.gen, ws.keys, ws.vals,
        )
        ws.gen = np.uint32(gen)  # one type for the kernels' stamp (one compiled version)
        if keys is not ws.keys:  # the heap grew: keep it, and the tie keys in step
            ws.keys, ws.vals = keys, vals
            if ws.sec.shape[0] < keys.shape[0]:
                ws.sec = np.resize(ws.sec, keys.shape[0])
    times = watch.fields()
    found = status == _core.FOUND
    kwargs: dict[str, Any] = {}
    if found:
        path.setflags(write=False)
        kwargs = {"path": path, "cost": cost, "length": length}
    return PlanResult._build(
        algorithm="jps", status=PlanStatus.FOUND if found else PlanStatus.NO_PATH,
        start=problem.start, goal=problem.goal, expanded=expanded,
        generated=generated, max_frontier=peak, expansion_order=None, **times, **meta,
        **kwargs,
    )


def _jps_driven(
    problem: Problem, graph: GridGraph, jm: JpsMap, s: int, t: int,
    budget: Budget | None, record: bool, pruning: bool, meta: dict[str, Any],
    watch: Stopwatch | None = None,
) -> PlanResult:
    """The query in budgeted chunks (or recording the expansion order)."""
    run = SearchRun("jps", problem, graph, budget, record, graph.n, watch)
    with graph.workspaces(1) as (ws,):
        while ws.keys.shape[0] < jm.margin + 64:
            ws.grow_heap()
        gen, ctr = ws.begin(s)
        ws.keys[0], ws.vals[0] = 0.0, s
        ctr[0] = 1  # heap size

        def step(stop_at: int) -> int:
            return int(_jps.jps_search(
                jm.table, jm.wp, jm.diag, jm.diag_k, jm.esc, jm.lim, s, t,
                ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ctr, jm.margin, pruning,
                stop_at, run.order, record,
            ))

        status = drive(run.clock, lambda: int(ctr[1]), step, ws.grow_heap)
        path_idx = None
        if status is PlanStatus.FOUND:
            path_idx = np.empty(_jps.jps_path_length(ws.parent, t, jm.wp), dtype=np.int64)
            _jps.jps_fill(ws.parent, t, jm.wp, path_idx)
        return run.result(
            status, path_idx, expanded=int(ctr[1]), generated=int(ctr[2]),
            max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


def build_compact_table(graph: GridGraph, dtype: Any = np.int8) -> NDArray[np.integer]:
    """The jump distances as an ``(N, 8)`` table of ``dtype`` (int8: 8 bytes per cell).

    Entry ``[x, k]`` is :func:`build_jump_table`'s ``[k, x]`` where it fits in
    ``+-127`` (int8) or ``+-32767`` (int16) and the escape code (the dtype's minimum)
    beyond; the kernels resolve an escape by reading the entry ``lim`` cells on (see
    :mod:`._jps`).
    """
    dt = np.dtype(dtype)
    if dt not in _ESCAPE:
        raise InvalidOption(f"jump table dtype must be int8 or int16, not {dt}")
    lim, esc = _ESCAPE[dt]
    table = np.empty((graph.n, 8), dtype=dt)
    # free cells computed here, not through graph.derived: this runs inside a
    # derived() build (JpsMap), whose lock is not re-entrant
    free = np.zeros((graph.hp, graph.wp), dtype=np.uint8)
    free[1:-1, 1:-1] = ~graph.grid.occupancy
    _jps.jump_table_compact(graph.mask, free.ravel(), graph.wp, table, lim, esc)
    return table


def build_jump_table(graph: GridGraph) -> NDArray[np.integer]:
    """The exact jump distances, ``[direction, cell]`` (the classic kernel's layout).

    int16 (16 bytes per cell) while every distance fits, int32 beyond. The planner
    uses :func:`build_compact_table`; this one is the reference it is tested against
    and the table of :func:`navlab.planners.graph._jps.jps` (benchmarks).
    """
    dtype = np.int16 if max(graph.hp, graph.wp) < 32000 else np.int32
    table = np.empty((8, graph.n), dtype=dtype)
    _jps.jump_table(graph.mask, graph.free_padded(), graph.wp, table)
    return table


def jump_table(graph: GridGraph) -> NDArray[np.integer]:
    """The jump table the planner uses (int8, ``(N, 8)``), built on first use and kept."""
    return jps_map(graph).table


def _optimal(problem: Problem, options: Mapping[str, Any]) -> bool:
    return jps_requirement(problem) is None


register(PlannerSpec(
    name="jps", func=jps, family="graph", complete=True,
    summary="Jump Point Search: A* over jump points (uniform-cost grids)",
    optimality="on the grids it supports (8-connected, uniform costs, no corner cutting)",
    is_optimal=_optimal, requires=jps_requirement, options={"pruning": True},
))
