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
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.problem import SQRT2, MoveModel, Problem
from navlab.core.result import PlanResult
from navlab.planners.graph import _core
from navlab.planners.graph._common import (
    SearchRun,
    drive,
    ensure_compiled,
    trivial_result,
)
from navlab.planners.graph.heuristics import (
    diag_coefficient,
    heuristic_code,
    is_admissible,
    resolve_heuristic,
)
from navlab.planners.graph.space import GridGraph, grid_graph
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["astar", "best_first_search", "dijkstra", "distance_field", "greedy", "search_params"]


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


@dataclass(frozen=True)
class _Settings:
    """How one best-first configuration runs on one map (kept with the map's graph)."""

    hkind: int
    diag_k: float
    admissible: bool | None
    buckets: bool
    margin: int
    lex: bool
    tie_eps: float

    @staticmethod
    def resolve(problem: Problem, graph: GridGraph, heuristic: str, wg: float, wh: float,
                tie_break: str) -> _Settings:
        lex, tie_eps = False, 0.0
        buckets = tie_break == "lifo" and _buckets_exact(problem, graph, heuristic, wg, wh)
        if tie_break == "lifo":
            tie_eps = -1.0  # the kernel's flag for LIFO pushes
        elif tie_break == "depth":
            if _integer_keys(problem, heuristic, wg, wh):
                # every f is an integer and g < n * max step: keys f - eps g keep the
                # order of distinct f and break ties toward larger g, on a one-key heap
                tie_eps = 0.25 / (graph.n * max(1.0, problem.moves.diagonal_cost) + 1.0)
            else:
                lex = True
        return _Settings(
            hkind=heuristic_code(heuristic), diag_k=diag_coefficient(problem.moves),
            admissible=is_admissible(heuristic, problem.moves) if wh != 0 else None,
            buckets=buckets, margin=_bucket_margin(graph, wg, wh), lex=lex, tie_eps=tie_eps,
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
    tie_break: str = "none",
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
    tie_break : {"none", "lifo", "depth"}
        Order among equal ``f`` (see :func:`resolve_tie_break`).

    Returns
    -------
    PlanResult
    """
    watch = Stopwatch()
    heuristic = resolve_heuristic(heuristic, problem.moves)
    ensure_compiled("best_first", lambda p: best_first_search(p, wg=1.0, wh=1.0))
    graph = grid_graph(problem.grid, problem.moves)
    # what depends on the map and the options only is resolved once per map
    st = graph.derived(("best_first", heuristic, float(wg), float(wh), tie_break),
                       lambda gr: _Settings.resolve(problem, gr, heuristic, wg, wh, tie_break))
    meta: dict[str, Any] = {
        "options": dict(options or {}),
        "heuristic_admissible": st.admissible,
        "optimal": optimal,
        "notes": notes,
    }
    if problem.start == problem.goal:
        return trivial_result(algorithm, problem, graph, record=record, watch=watch, **meta)
    s, t = graph.index(problem.start), graph.index(problem.goal)
    hkind, diag_k, lex, tie_eps = st.hkind, st.diag_k, st.lex, st.tie_eps
    run = SearchRun(algorithm, problem, graph, budget, record, graph.n, watch)
    if st.buckets:
        return _bucket_search(problem, graph, run, st, s, t, wg, wh, record, meta)
    with graph.workspaces(1) as (ws,):
        gen, ctr = ws.begin(s)
        wr, wc = divmod(t, graph.wp)
        sr, sc = divmod(s, graph.wp)
        h0 = float(_core.heuristic(hkind, abs(sr - wr), abs(sc - wc), diag_k))
        ws.keys[0], ws.vals[0], ws.sec[0], ws.pos[s] = wh * h0, s, 0.0, 0
        ctr[0] = 1  # heap size

        def step(stop_at: int) -> int:
            return int(
                _core.best_first(
                    graph.mask, graph.cost, graph.has_cost, graph.wp,
                    problem.moves.diagonal_cost, t,
                    ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ws.sec, ws.pos, ctr,
                    float(wg), float(wh), hkind, diag_k, lex, tie_eps, stop_at,
                    run.order, record,
                )
            )

        status = drive(run.clock, lambda: int(ctr[1]), step, ws.grow_heap)
        return run.result(
            status, parent=ws.parent, goal=t, expanded=int(ctr[1]), generated=int(ctr[2]),
            max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


def _bucket_search(
    problem: Problem, graph: Any, run: SearchRun, st: _Settings, s: int, t: int,
    wg: float, wh: float, record: bool, meta: dict[str, Any],
) -> PlanResult:
    """The same search on a bucket queue (integer keys; LIFO among equal ``f``)."""
    ensure_compiled("bucket_first", lambda p: best_first_search(
        Problem(p.grid, p.start, p.goal, MoveModel(connectivity=4)), wg=1.0, wh=1.0,
        heuristic="manhattan", tie_break="lifo"))
    hkind, diag_k = st.hkind, st.diag_k
    with graph.workspaces(1) as (ws,):
        gen, ctr = ws.begin(s)
        sr, sc = divmod(s, graph.wp)
        tr, tc = divmod(t, graph.wp)
        key0 = round(wh * float(_core.heuristic(hkind, abs(sr - tr), abs(sc - tc), diag_k)))
        heads, pool_node, pool_next = ws.buckets(key0 + 64)
        heads[key0] = 0
        pool_node[0], pool_next[0] = s, -1
        ctr[10], ctr[11], ctr[12], ctr[13], ctr[14], ctr[15] = -1, key0, 1, key0, 1, 0
        state = {"heads": heads, "node": pool_node, "next": pool_next}

        margin = st.margin

        def step(stop_at: int) -> int:
            return int(_core.bucket_first(
                graph.mask, graph.has_cost, graph.cost, graph.wp, problem.moves.diagonal_cost,
                t, ws.g, ws.parent, ws.seen, gen, state["heads"], state["node"],
                state["next"], ctr, float(wg), float(wh), hkind, diag_k, margin, stop_at,
                run.order, record,
            ))

        def grow() -> None:
            ws.grow_buckets(int(ctr[13]) + 2 * margin + 64)
            state["heads"], state["node"], state["next"] = ws.buckets(0)

        try:
            status = drive(run.clock, lambda: int(ctr[1]), step, grow)
        finally:
            state["heads"][: int(ctr[13]) + 1] = -1  # leave the buckets empty for reuse
        return run.result(
            status, parent=ws.parent, goal=t, expanded=int(ctr[1]), generated=int(ctr[2]),
            max_frontier=int(ctr[4]), order_len=int(ctr[5]), **meta,
        )


#: Above this largest cell cost, Dijkstra's unit-width buckets would be too many and
#: too sparse; the heap serves.
BUCKET_MAX_CELL_COST = 64.0


def _buckets_exact(problem: Problem, graph: Any, heuristic: str, wg: float, wh: float) -> bool:
    """Whether the unit-width bucket queue gives this search its exact answer.

    Integer keys (unit steps, integer heuristic and weights) always; Dijkstra too on
    any graph whose moves all cost at least 1 (all of navlab's), as long as cell
    costs stay moderate (:data:`BUCKET_MAX_CELL_COST`).
    """
    if not problem.grid.has_cost and _integer_keys(problem, heuristic, wg, wh):
        return True
    return wg == 1.0 and wh == 0.0 and graph.max_cost <= BUCKET_MAX_CELL_COST


def _bucket_margin(graph: Any, wg: float, wh: float) -> int:
    """An upper bound on how much one move can raise a key (for the bucket array)."""
    step = max(1.0, graph.moves.diagonal_cost)
    return math.ceil((wg * graph.max_cost + wh) * step) + 2


def _integer_keys(problem: Problem, heuristic: str, wg: float, wh: float) -> bool:
    """Whether every ``f = wg g + wh h`` of this search is an integer."""
    m = problem.moves
    steps_int = not problem.grid.has_cost and (m.connectivity == 4 or m.diagonal_cost == 1.0)
    h_int = heuristic in ("zero", "manhattan", "chebyshev") or (
        heuristic == "octile" and (m.connectivity == 4 or m.diagonal_cost in (1.0, 2.0))
    )
    return steps_int and h_int and float(wg).is_integer() and float(wh).is_integer()


def dijkstra(
    problem: Problem, *, budget: Budget | None = None, record: bool = False
) -> PlanResult:
    """Dijkstra's algorithm: best-first on ``g`` alone; always optimal.

    It runs on a bucket queue of unit-width buckets (Dial's algorithm): every move
    costs at least 1, so that is exact on every navlab graph (see
    :func:`navlab.planners.graph._core.bucket_first`), up to cell costs of
    :data:`BUCKET_MAX_CELL_COST`, past which the heap serves.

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
        budget=budget, record=record, optimal=True, tie_break="lifo",
    )


TIE_BREAKS = ("auto", "lifo", "depth", "none")


def resolve_tie_break(tie_break: str, problem: Problem | None = None) -> str:
    """The tie-breaking rule to use among nodes of equal ``f``.

    ``"none"`` leaves them in heap order; ``"lifo"`` takes the newest first (a push
    climbs above equal keys: free, and since newer nodes are mostly deeper, most of
    the benefit of ``"depth"``); ``"depth"`` takes the largest ``g`` first exactly
    (a key offset where every ``f`` is an integer, otherwise a two-key heap, which
    costs time per expansion). ``"auto"`` is ``"lifo"``. Measured with
    ``benchmarks/bench_speed.py``: on open uniform-cost grids LIFO halves the
    expansions; on octile and room maps it changes little either way.
    """
    if tie_break not in TIE_BREAKS:
        raise InvalidOption(
            f"unknown tie_break {tie_break!r}; choose one of {', '.join(TIE_BREAKS)}"
        )
    return "lifo" if tie_break == "auto" else tie_break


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

    ``tie_break`` orders nodes of equal ``f``: ``"lifo"`` (newest first), ``"depth"``
    (larger ``g`` first), ``"none"`` (heap order), or ``"auto"`` (lifo; see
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
    params = search_params(astar, problem.moves, {"heuristic": heuristic, "weight": weight,
                                                   "tie_break": tie_break})
    assert params is not None
    heuristic, _, w, tie = params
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
    params = search_params(greedy, problem.moves, {"heuristic": heuristic})
    assert params is not None
    heuristic = params[0]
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
    counts: dict[str, int] | None = None,
) -> NDArray[np.float64]:
    """Cost of the cheapest path from ``source`` to every cell (Dijkstra to exhaustion).

    Parameters
    ----------
    grid : GridMap
    source : (int, int)
        Cell ``(x, y)``.
    connectivity, diagonal_cost, corner_cutting
        The move model, as for :func:`navlab.plan`.
    counts : dict, optional
        Filled with the search's ``expanded``, ``generated`` and ``max_frontier``.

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
    graph = grid_graph(grid, moves)
    s = graph.index(problem.start)
    buckets = _buckets_exact(problem, graph, "zero", 1.0, 0.0)
    ensure_compiled("bucket_first" if buckets else "best_first", lambda p: best_first_search(
        p, wg=1.0, wh=0.0, heuristic="zero", tie_break="lifo" if buckets else "none"))
    with graph.workspaces(1) as (ws,):
        gen, ctr = ws.begin(s)
        order = np.empty(1, dtype=np.int32)
        if buckets:
            margin = _bucket_margin(graph, 1.0, 0.0)
            heads, pool_node, pool_next = ws.buckets(64)
            heads[0], pool_node[0], pool_next[0] = 0, s, -1
            ctr[10], ctr[11], ctr[12], ctr[13], ctr[14], ctr[15] = -1, 0, 1, 0, 1, 0
            try:
                while _core.bucket_first(
                    graph.mask, graph.has_cost, graph.cost, graph.wp, moves.diagonal_cost, -1,
                    ws.g, ws.parent, ws.seen, gen, heads, pool_node, pool_next, ctr,
                    1.0, 0.0, 0, 0.0, margin, 1 << 62, order, False,
                ) == _core.GROW:
                    ws.grow_buckets(int(ctr[13]) + 2 * margin + 64)
                    heads, pool_node, pool_next = ws.buckets(0)
            finally:
                heads[: int(ctr[13]) + 1] = -1
        else:
            ws.keys[0], ws.vals[0], ws.sec[0], ws.pos[s] = 0.0, s, 0.0, 0
            ctr[0] = 1  # heap size
            while _core.best_first(
                graph.mask, graph.cost, graph.has_cost, graph.wp, moves.diagonal_cost, -1,
                ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ws.sec, ws.pos, ctr,
                1.0, 0.0, 0, 0.0, False, -1.0, 1 << 62, order, False,
            ) == _core.GROW:
                ws.grow_heap()
        if counts is not None:
            counts.update(expanded=int(ctr[1]), generated=int(ctr[2]),
                          max_frontier=int(ctr[4]))
        reached = (ws.seen == gen + 1).reshape(graph.hp, graph.wp)[1:-1, 1:-1]
        g = ws.g.reshape(graph.hp, graph.wp)[1:-1, 1:-1]
        return np.where(reached, g, np.inf)


def search_params(func: Any, moves: MoveModel, options: Mapping[str, Any]
                  ) -> tuple[str, float, float, str] | None:
    """How a planner of this module runs :func:`best_first_search`, or None for others.

    ``(heuristic, wg, wh, tie_break)`` for :func:`astar`, :func:`greedy` and
    :func:`dijkstra` with these options (the resolved ones: ``"auto"`` made concrete).
    The planners themselves call it, so the batch driver (:mod:`navlab.planners.bound`)
    and the single query cannot disagree.
    """
    if func is astar:
        return (resolve_heuristic(options.get("heuristic", "auto"), moves), 1.0,
                check_weight(options.get("weight", 1.0)),
                resolve_tie_break(options.get("tie_break", "auto")))
    if func is greedy:
        return resolve_heuristic(options.get("heuristic", "auto"), moves), 0.0, 1.0, "none"
    if func is dijkstra:
        return "zero", 1.0, 0.0, "lifo"
    return None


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
