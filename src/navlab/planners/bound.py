"""A planner bound to one map and its options, and many queries in one call.

:func:`navlab.plan` resolves everything on every call: the algorithm's name, the
options, the move model, the map's search graph, the endpoints. For many queries on
one map that is wasted work, and on small maps it costs more than the search:

* :class:`Planner` resolves the algorithm, options and search graph once;
  :meth:`Planner.plan` then answers a query with one compiled call (endpoint checks,
  search, path trace) and builds the same :class:`~navlab.core.result.PlanResult` as
  :func:`navlab.plan`;
* :meth:`Planner.plan_many` (and :func:`plan_many`) answers arrays of queries in one
  compiled call per batch and returns arrays (:class:`BatchResult`), optionally
  spread over threads: the compiled drivers release the GIL.

The compiled path covers the best-first family (A*, weighted A*, greedy, Dijkstra)
and JPS, the planners whose kernels :mod:`navlab.planners.graph._batch` drives.
Every other planner, and any query with a budget or a recorded expansion order, runs
through the planner's own function, query by query: the answers are the same either
way (tested), only the speed differs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.budget import Budget
from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid
from navlab.core.grid import GridMap
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners import registry
from navlab.planners.graph import _batch
from navlab.planners.graph.space import Workspace
from navlab.planners.options import split_options
from navlab.planners.timing import Stopwatch, ensure

_new = object.__new__
_setattr = object.__setattr__
_FOUND = PlanStatus.FOUND
_NO_PATH = PlanStatus.NO_PATH

__all__ = ["BatchResult", "Planner", "plan_many"]

_STATUS = {0: PlanStatus.FOUND, 1: PlanStatus.NO_PATH}


@dataclass(frozen=True, eq=False)
class BatchResult:
    """The answers to many queries, as arrays (row ``i`` is query ``i``).

    Attributes
    ----------
    algorithm : str
    starts, goals : ndarray of int64, shape (n, 2)
        The queries' cells ``(x, y)``.
    found : ndarray of bool
    cost, length : ndarray of float64
        ``nan`` where no path was found.
    expanded, generated, max_frontier, path_cells : ndarray of int64
        The counters of :class:`~navlab.core.result.PlanResult`; ``path_cells`` is the
        number of cells on the path (0 without one).
    time_ms : ndarray of float64
        Each query's search time (its trace included), milliseconds.
    paths : list of ndarray, or None
        Each query's path, cells ``(x, y)`` of shape (k, 2), when asked for.
    wall_ms : float
        The whole call's wall time.
    compiled : bool
        Whether the queries ran in the compiled batch driver (else one by one).
    """

    algorithm: str
    starts: NDArray[np.int64]
    goals: NDArray[np.int64]
    found: NDArray[np.bool_]
    cost: NDArray[np.float64]
    length: NDArray[np.float64]
    expanded: NDArray[np.int64]
    generated: NDArray[np.int64]
    max_frontier: NDArray[np.int64]
    path_cells: NDArray[np.int64]
    time_ms: NDArray[np.float64]
    paths: list[NDArray[np.int64]] | None = None
    wall_ms: float = 0.0
    compiled: bool = False
    notes: tuple[str, ...] = field(default=())

    def __len__(self) -> int:
        return int(self.found.shape[0])

    @classmethod
    def _build(cls, **fields: Any) -> BatchResult:
        """The constructor's result without the frozen dataclass's per-field setattr.

        Every field but ``notes``, ``paths`` and ``compiled`` must be given.
        """
        obj = object.__new__(cls)
        d = obj.__dict__
        d["paths"] = None
        d["compiled"] = False
        d["notes"] = ()
        d.update(fields)
        return obj

    @property
    def queries_per_second(self) -> float:
        """Queries answered per second of wall time."""
        return len(self) / (self.wall_ms / 1e3) if self.wall_ms > 0 else math.inf


class _Engine:
    """The compiled driver of one planner configuration on one map's search graph."""

    def __init__(self, kind: str, graph: Any, fpar: list[float], ipar: list[int],
                 meta: dict[str, Any], table: Any = None):
        self.kind = kind  # "heap", "bucket" or "jps"
        self.graph = graph
        # the driver's parameters; want_paths is the last integer
        self.fpar = np.array(fpar, dtype=np.float64)
        self.ipar = np.array([*ipar, 0], dtype=np.int64)
        self.ipar_paths = np.array([*ipar, 1], dtype=np.int64)
        self.meta = meta
        self.table = table
        self._template: dict[str, Any] | None = None
        self.occ = graph.grid.occupancy
        # the one-query entries' parameters (see _batch.jps_one and kin)
        diag = float(graph.moves.diagonal_cost)
        lead = [diag, *fpar] if kind == "jps" else [diag, *fpar, int(graph.has_cost)]
        self.par = np.array([*lead, *ipar], dtype=np.float64)
        self._dispatcher = {"jps": _batch.jps_one, "heap": _batch.best_first_one,
                            "bucket": _batch.bucket_first_one}[kind]
        self._one: Any = self._dispatcher

    def template(self, algorithm: str) -> dict[str, Any]:
        """The fields of this engine's :class:`PlanResult` that are the same every query."""
        t = self._template
        if t is None:
            m = self.meta
            t = self._template = PlanResult._build(
                algorithm=algorithm, status=PlanStatus.NO_PATH, start=(0, 0), goal=(0, 0),
                options=dict(m["options"]), heuristic_admissible=m["heuristic_admissible"],
                optimal=m["optimal"], notes=m["notes"]).__dict__
        return t

    def run(self, s: NDArray[np.int64], t: NDArray[np.int64], want_paths: bool) -> Any:
        """Run the padded-index queries ``s -> t`` in one compiled call (one workspace).

        Returns ``(out_i, out_f, cells, offsets)`` (see :mod:`navlab.planners.graph._batch`).
        """
        n = s.shape[0]
        out_i = np.empty((n, 5), dtype=np.int64)
        out_f = np.empty((n, 3), dtype=np.float64)
        offsets = np.zeros(n + 1, dtype=np.int64)
        cells = np.empty((256 if want_paths else 0, 2), dtype=np.int64)
        ctr = np.zeros(16, dtype=np.int64)
        qs = np.zeros(_batch.QS_SIZE, dtype=np.int64)
        with self.graph.workspaces(1) as (ws,):
            cells = self._drive(ws, s, t, self.ipar_paths if want_paths else self.ipar, ctr,
                                qs, out_i, out_f, cells, offsets)
        return out_i, out_f, cells[: int(qs[_batch.QS_CELLS])], offsets

    def plan_one(self, sx: int, sy: int, gx: int, gy: int) -> Any:
        """One query from cell ``(sx, sy)`` to ``(gx, gy)``: the one-query entry's answer.

        ``(code, expanded, generated, max_frontier, cost, length, time_ms, cells)``,
        ``code`` one of ``_batch.ONE_FOUND``, ``ONE_NO_PATH``, ``ONE_BAD_START``,
        ``ONE_BAD_GOAL`` (the endpoints are checked in the compiled call). The entries
        (``_batch.jps_one`` and kin) take the endpoints as scalars, the workspace's
        arrays and its state block, and the engine's parameters, so that a call passes
        few arguments and nothing is written into arrays from here. After the first
        call the engine calls the compiled overload's entry point directly (see
        :func:`_entry_point`).
        """
        gr = self.graph
        # the borrow of graph.workspaces(1), inlined (list.pop/append are atomic)
        spare = gr._spare
        try:
            ws = spare.pop()
        except IndexError:
            ws = Workspace(gr.n)
        fn = self._one
        try:
            kind = self.kind
            resume = False
            while True:
                if kind == "jps":
                    ans = fn(self.table, self.occ, ws.g, ws.parent, ws.seen, ws.keys, ws.vals,
                             ws.state, self.par, sx, sy, gx, gy, resume)
                elif kind == "heap":
                    ans = fn(gr.mask, gr.cost, self.occ, ws.g, ws.parent, ws.seen, ws.keys,
                             ws.vals, ws.sec, ws.pos, ws.state, self.par, sx, sy, gx, gy,
                             resume)
                else:
                    heads, node, nxt = ws.buckets(64)
                    ans = fn(gr.mask, gr.cost, self.occ, ws.g, ws.parent, ws.seen, heads, node,
                             nxt, ws.state, self.par, sx, sy, gx, gy, resume)
                if ans[0] != _batch.ONE_GROW:
                    break
                if kind == "bucket":
                    ws.grow_buckets(int(ws.state[_batch.IO_NEED]))
                else:
                    ws.grow_heap()
                resume = True
            if fn is self._dispatcher:  # compiled for these types now: its entry point
                self._one = _entry_point(fn, self._one_args(ws))
        finally:
            spare.append(ws)
        return ans

    def _one_args(self, ws: Workspace) -> tuple[Any, ...]:
        """A one-query entry's arguments (endpoints and ``resume`` as placeholders)."""
        gr = self.graph
        ends = (0, 0, 0, 0, False)
        if self.kind == "jps":
            return (self.table, self.occ, ws.g, ws.parent, ws.seen, ws.keys, ws.vals,
                    ws.state, self.par, *ends)
        if self.kind == "heap":
            return (gr.mask, gr.cost, self.occ, ws.g, ws.parent, ws.seen, ws.keys, ws.vals,
                    ws.sec, ws.pos, ws.state, self.par, *ends)
        return (gr.mask, gr.cost, self.occ, ws.g, ws.parent, ws.seen, *ws.buckets(64),
                ws.state, self.par, *ends)

    def _drive(self, ws: Any, s: Any, t: Any, ipar: Any, ctr: Any, qs: Any, out_i: Any,
               out_f: Any, cells: Any, offsets: Any) -> Any:
        """Call the driver until it is done, growing what it asks for; the cell buffer."""
        gr = self.graph
        diag = gr.moves.diagonal_cost
        fpar = self.fpar
        qs[_batch.QS_GEN] = int(ws.gen)
        while True:
            if self.kind == "heap":
                code = _batch.best_first_batch(
                    gr.mask, gr.cost, gr.has_cost, gr.wp, diag, s, t, ws.g, ws.parent,
                    ws.seen, ws.keys, ws.vals, ws.sec, ws.pos, fpar, ipar, ctr, qs, out_i,
                    out_f, cells, offsets)
            elif self.kind == "bucket":
                heads, node, nxt = ws.buckets(64)
                code = _batch.bucket_first_batch(
                    gr.mask, gr.cost, gr.has_cost, gr.wp, diag, s, t, ws.g, ws.parent,
                    ws.seen, heads, node, nxt, fpar, ipar, ctr, qs, out_i, out_f, cells,
                    offsets)
            else:
                code = _batch.jps_batch(
                    self.table, gr.wp, diag, s, t, ws.g, ws.parent, ws.seen, ws.keys,
                    ws.vals, fpar, ipar, ctr, qs, out_i, out_f, cells, offsets)
            ws.gen = np.uint32(qs[_batch.QS_GEN])
            if code == _batch.DONE:
                return cells
            if code == _batch.GROW_CELLS:
                bigger = np.empty((max(2 * len(cells), int(qs[_batch.QS_NEED])), 2),
                                  dtype=np.int64)
                bigger[: len(cells)] = cells
                cells = bigger
            elif self.kind == "bucket":
                ws.grow_buckets(int(qs[_batch.QS_NEED]))
            else:
                ws.grow_heap()


def _entry_point(dispatcher: Any, args: tuple[Any, ...]) -> Any:
    """The compiled entry point of ``dispatcher``'s overload for ``args``' types.

    numba's dispatcher works out the types of every argument on every call (about
    0.1 us per array) to choose an overload; an engine's arguments always have the
    same types (its own arrays, and a workspace's, whose dtypes and shapes never
    change; Python ints and a bool), so after the first call the engine calls that
    overload's entry point, which unboxes the same arguments without the lookup.
    Where numba does not expose it (``Dispatcher.overloads``, ``entry_point``), or
    the types are not those of exactly one overload, the dispatcher itself.
    """
    try:
        import numba

        sig = tuple(numba.typeof(a) for a in args)
        return dispatcher.overloads[sig].entry_point
    except Exception:
        return dispatcher


#: A planner of each engine kind (see :func:`_engine_for`), for the warm-ups.
_KIND_PLANNER = {"heap": "astar", "bucket": "dijkstra", "jps": "jps"}


def _warm_engine(kind: str, batch: bool = False) -> None:
    """Run an engine of ``kind`` on a tiny map: its one-query entry (and batch driver).

    A :class:`Planner`'s first query sets the engine up; the second is the engine's
    first, which loads (or compiles) the entry.
    """
    tiny = GridMap.from_occupancy(np.zeros((2, 3), dtype=bool))
    p = Planner(tiny, _KIND_PLANNER[kind])
    p.plan((0, 0), (2, 1))
    p.plan((0, 0), (2, 1))
    if batch:
        p.plan_many([(0, 0)], [(2, 1)], paths=True)
        p.plan_many([(0, 0)], [(2, 1)])


def warm_up(batch: bool = True) -> float:
    """Load (or compile) every compiled driver of :class:`Planner`, as one-time work.

    The one-query entries of the best-first family (heap and bucket queues) and of JPS,
    and with ``batch`` the batch drivers of :meth:`Planner.plan_many`. Once per process;
    returns the seconds taken (0.0 when warm).
    """
    took = 0.0
    for kind in _KIND_PLANNER:
        took += ensure("engine-" + kind, partial(_warm_engine, kind))
        if batch:
            took += ensure("batch-" + kind, partial(_warm_engine, kind, batch=True))
    return took


def _engine_for(spec: registry.PlannerSpec, problem: Problem, taken: dict[str, Any],
                first: PlanResult) -> _Engine | None:
    """The compiled driver for this planner, or None where there is none."""
    from navlab.planners.graph import best_first, jps
    from navlab.planners.graph.space import grid_graph

    meta = {"options": dict(first.options), "heuristic_admissible": first.heuristic_admissible,
            "optimal": first.optimal, "notes": first.notes}
    if spec.family != "graph":  # (no engine: and no search graph to build for it)
        return None
    graph = grid_graph(problem.grid, problem.moves)
    if spec.func is jps.jps:
        jm = jps.jps_map(graph)
        prune = taken.get("pruning", True)
        return _Engine("jps", graph, [jm.diag_k], [jm.esc, jm.lim, jm.margin, int(prune)],
                       meta, table=jm.table)
    params = best_first.search_params(spec.func, problem.moves, taken)
    if params is None:
        return None
    heuristic, wg, wh, tie_break = params
    st = graph.derived(("best_first", heuristic, float(wg), float(wh), tie_break),
                       lambda gr: best_first._Settings.resolve(problem, gr, heuristic, wg,
                                                               wh, tie_break))
    if st.buckets:
        return _Engine("bucket", graph, [wg, wh, st.diag_k], [st.hkind, st.margin], meta)
    return _Engine("heap", graph, [wg, wh, st.diag_k, st.tie_eps], [st.hkind, int(st.lex)],
                   meta)


class Planner:
    """A planner bound to a map and its options: resolve once, answer many queries.

    Parameters
    ----------
    grid : GridMap
        The map.
    algorithm : str
        A registered planner's name (:func:`navlab.planners.registry.names`).
    **options
        As for :func:`navlab.plan`: the move model and the planner's own options.
        Checked here, once (an unknown option is an error now, not at the first query).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Planner, plan
    >>> grid = GridMap.from_occupancy(np.zeros((4, 6), bool))
    >>> p = Planner(grid, "astar", heuristic="octile")
    >>> r = p.plan((0, 0), (5, 3))
    >>> r.found, round(r.cost, 4), r.path.tolist() == plan(grid, (0, 0), (5, 3)).path.tolist()
    (True, 6.2426, True)
    >>> b = p.plan_many([(0, 0), (1, 1)], [(5, 3), (1, 1)])
    >>> np.round(b.cost, 4).tolist(), b.expanded.tolist()
    ([6.2426, 0.0], [6, 0])
    """

    def __init__(self, grid: GridMap, algorithm: str = "astar", **options: Any):
        if not isinstance(grid, GridMap):
            raise InvalidOption(f"grid must be a GridMap, got {type(grid).__name__}")
        self.grid = grid
        self.algorithm = algorithm
        self.options = dict(options)
        self.spec, self.moves, self._taken, self._notes = split_options(
            algorithm, dict(options), strict=True)
        self._engine: _Engine | None = None
        self._checked = False  # spec.requires (map and moves only) checked once

    def __repr__(self) -> str:
        opts = "".join(f", {k}={v!r}" for k, v in self.options.items())
        return f"Planner({self.grid!r}, {self.algorithm!r}{opts})"

    # ------------------------------------------------------------------ one query
    def _generic(self, problem: Problem, budget: Budget | None, record: bool) -> PlanResult:
        why = self.spec.requires(problem)
        if why is not None:
            raise InvalidOption(f"{self.algorithm} {why}")
        result = self.spec.func(problem, budget=budget, record=record, **self._taken)
        if self._notes:
            object.__setattr__(result, "notes", result.notes + self._notes)
        return result

    def _prepare(self, problem: Problem) -> PlanResult:
        """Answer a first query the planner's own way; set up the compiled driver from it.

        The driver's tables are this first answer's ``setup_ms`` too. Its one-query
        entry is loaded (or compiled) by the next query, the driver's first, which
        reports that as its ``setup_ms`` (:meth:`_first_answer`): a one-off query (the
        command line's) never pays for it. (With an empty cache, compiling the entry
        takes several times as long as the planner's own kernel.)
        """
        watch = Stopwatch()
        result = self._generic(problem, None, False)
        self._checked = True
        eng = self._engine = _engine_for(self.spec, problem, self._taken, result)
        if eng is not None:
            eng.meta["notes"] = result.notes
        setup = watch.setup_ms()
        if setup > result.setup_ms:
            _setattr(result, "setup_ms", setup)
        if not result.compiled and watch.compiled():
            _setattr(result, "compiled", True)
        return result

    def plan(self, start: Sequence[int], goal: Sequence[int], *,
             budget: Budget | None = None, max_expansions: int | None = None,
             time_limit: float | None = None, record: bool = False) -> PlanResult:
        """Plan from ``start`` to ``goal``: :func:`navlab.plan`'s answer, with less overhead.

        Parameters and result as for :func:`navlab.plan`. With a budget or
        ``record`` the query runs through the planner's own (chunked) function.
        """
        eng = self._engine
        if (eng is not None and budget is None and max_expansions is None
                and time_limit is None and not record):
            # the hot path: exact ints go straight to the compiled entry, which checks
            # them; anything else (numpy integers, whole floats) goes through Problem below
            try:
                sx, sy = start
                gx, gy = goal
            except (TypeError, ValueError):
                pass
            else:
                if (type(sx) is int and type(sy) is int and type(gx) is int
                        and type(gy) is int):
                    if eng._one is eng._dispatcher:  # its first query (or no entry point)
                        return self._first_answer(eng, sx, sy, gx, gy)
                    return self._answer(eng, eng.plan_one(sx, sy, gx, gy), sx, sy, gx, gy)
        if budget is None and (max_expansions is not None or time_limit is not None):
            budget = Budget(max_expansions=max_expansions, time_limit=time_limit)
        elif max_expansions is not None or time_limit is not None:
            raise InvalidOption("give either budget or max_expansions/time_limit, not both")
        problem = Problem(self.grid, start, goal, self.moves)  # type: ignore[arg-type]
        if eng is None or budget is not None or record:
            if not self._checked:
                return self._prepare(problem) if budget is None and not record else \
                    self._generic(problem, budget, record)
            return self._generic(problem, budget, record)
        (sx, sy), (gx, gy) = problem.start, problem.goal
        if eng._one is eng._dispatcher:
            return self._first_answer(eng, sx, sy, gx, gy)
        return self._answer(eng, eng.plan_one(sx, sy, gx, gy), sx, sy, gx, gy)

    def _first_answer(self, eng: _Engine, sx: int, sy: int, gx: int, gy: int) -> PlanResult:
        """:meth:`_answer` of the driver's first query, which loads (or compiles) its entry.

        The entry times the search inside compiled code, so ``time_ms`` never includes
        the load; the load is this answer's ``setup_ms`` (``compiled`` true).
        """
        watch = Stopwatch()
        r = self._answer(eng, eng.plan_one(sx, sy, gx, gy), sx, sy, gx, gy)
        if watch.compiled() or watch.setup_ms():
            d = r.__dict__
            d["setup_ms"] = watch.setup_ms()
            d["compiled"] = watch.compiled()
        return r

    def _answer(self, eng: _Engine, ans: Any, sx: int, sy: int, gx: int, gy: int
                ) -> PlanResult:
        """The :class:`PlanResult` of a one-query entry's answer (or the endpoint's error)."""
        code, expanded, generated, frontier, cost, length, time_ms, cells = ans
        if code > _batch.ONE_NO_PATH:  # an endpoint off the map or blocked
            Problem(self.grid, (sx, sy), (gx, gy), self.moves)  # raises, naming it
            raise AssertionError(f"endpoints {(sx, sy)}, {(gx, gy)} refused but valid")
        # PlanResult._build's result, from a copy of a template of the fields that never
        # change (a dict copy and a few items: cheaper than a call with sixteen keywords)
        d = (eng._template or eng.template(self.spec.name)).copy()
        d["options"] = dict(d["options"])
        d["start"] = (sx, sy)
        d["goal"] = (gx, gy)
        d["expanded"] = expanded
        d["generated"] = generated
        d["max_frontier"] = frontier
        d["time_ms"] = time_ms
        if code == _batch.ONE_FOUND:
            d["status"] = _FOUND
            d["path"] = cells  # not writeable (the entry returns it typed read-only)
            d["cost"] = cost
            d["length"] = length
        else:
            d["status"] = _NO_PATH
        r = _new(PlanResult)
        _setattr(r, "__dict__", d)  # (a frozen dataclass: past its __setattr__)
        return r

    # --------------------------------------------------------------- many queries
    def plan_many(self, starts: ArrayLike, goals: ArrayLike, *, paths: bool = False,
                  workers: int = 1, chunk: int | None = None) -> BatchResult:
        """Answer every query ``starts[i] -> goals[i]``; arrays of answers.

        Parameters
        ----------
        starts, goals : array-like of int, shape (n, 2)
            Cells ``(x, y)``.
        paths : bool
            Keep every path (a list of ``(k, 2)`` cell arrays); off, only the numbers.
        workers : int
            Threads to spread the queries over (``0``: one per core). The compiled
            drivers release the GIL, so on ``k`` cores up to ``k`` batches run at once.
        chunk : int, optional
            Queries per compiled call (default: an even share per worker, in pieces
            of at most 4096 so that the threads stay balanced).

        Raises
        ------
        StartInvalid, GoalInvalid
            A query whose endpoint is off the map or blocked (its index is named).
        """
        import time

        t_wall = time.perf_counter()
        s_arr = _cells(starts, "starts")
        g_arr = _cells(goals, "goals")
        if s_arr.shape != g_arr.shape:
            raise InvalidOption(f"starts and goals differ in length ({len(s_arr)} vs "
                                f"{len(g_arr)})")
        n = len(s_arr)
        occ = self.grid.occupancy
        s_idx = np.empty(n, dtype=np.int64)
        t_idx = np.empty(n, dtype=np.int64)
        if _batch.query_indices(occ, s_arr, s_idx) >= 0:
            self._check_endpoints(s_arr, StartInvalid)
        if _batch.query_indices(occ, g_arr, t_idx) >= 0:
            self._check_endpoints(g_arr, GoalInvalid)
        if workers == 0:
            import os

            workers = os.cpu_count() or 1
        if not isinstance(workers, int) or workers < 1:
            raise InvalidOption(f"workers must be a positive integer (or 0), got {workers!r}")
        if n and not self._checked:
            first = Problem(self.grid, (int(s_arr[0, 0]), int(s_arr[0, 1])),
                            (int(g_arr[0, 0]), int(g_arr[0, 1])), self.moves)
            self._prepare(first)
        eng = self._engine
        if eng is None:
            return self._many_generic(s_arr, g_arr, paths, t_wall)
        size = chunk or max(1, min(4096, -(-n // (4 * workers)) if workers > 1 else n))
        pieces = [(a, min(a + size, n)) for a in range(0, n, size)] or [(0, 0)]

        def run(ab: tuple[int, int]) -> Any:
            a, b = ab
            return eng.run(s_idx[a:b], t_idx[a:b], paths)

        if workers > 1 and len(pieces) > 1:
            with ThreadPoolExecutor(max_workers=workers) as pool:
                outs = list(pool.map(run, pieces))
        else:
            outs = [run(p) for p in pieces]
        if len(outs) == 1:
            out_i, out_f = outs[0][0], outs[0][1]
        else:
            out_i = np.concatenate([o[0] for o in outs])
            out_f = np.concatenate([o[1] for o in outs])
        path_list = None
        if paths:
            path_list = []
            for _, _, cells, offs in outs:
                for k in range(len(offs) - 1):
                    c = cells[offs[k]:offs[k + 1]]
                    c.setflags(write=False)
                    path_list.append(c)
        return BatchResult._build(
            algorithm=self.spec.name, starts=s_arr, goals=g_arr, found=out_i[:, 0] == 0,
            cost=out_f[:, 0], length=out_f[:, 1], expanded=out_i[:, 1],
            generated=out_i[:, 2], max_frontier=out_i[:, 3], path_cells=out_i[:, 4],
            time_ms=out_f[:, 2], paths=path_list,
            wall_ms=(time.perf_counter() - t_wall) * 1e3, compiled=True,
            notes=tuple(eng.meta["notes"]))

    def _many_generic(self, s_arr: NDArray[np.int64], g_arr: NDArray[np.int64], paths: bool,
                      t_wall: float) -> BatchResult:
        import time

        rs = [self.plan((int(a[0]), int(a[1])), (int(b[0]), int(b[1])))
              for a, b in zip(s_arr, g_arr, strict=True)]
        n = len(rs)

        def col(f: Any, dtype: Any) -> Any:
            return np.array([f(r) for r in rs], dtype=dtype).reshape(n)

        return BatchResult(
            algorithm=self.spec.name, starts=s_arr, goals=g_arr,
            found=col(lambda r: r.found, bool),
            cost=col(lambda r: r.cost if r.found else np.nan, np.float64),
            length=col(lambda r: r.length if r.found else np.nan, np.float64),
            expanded=col(lambda r: r.expanded, np.int64),
            generated=col(lambda r: r.generated, np.int64),
            max_frontier=col(lambda r: r.max_frontier, np.int64),
            path_cells=col(lambda r: len(r.path) if r.found else 0, np.int64),
            time_ms=col(lambda r: r.time_ms, np.float64),
            paths=[r.path for r in rs] if paths else None,
            wall_ms=(time.perf_counter() - t_wall) * 1e3, compiled=False,
            notes=rs[0].notes if rs else ())

    def _check_endpoints(self, cells: NDArray[np.int64], err: type[StartInvalid | GoalInvalid]
                         ) -> None:
        occ = self.grid.occupancy
        h, w = occ.shape
        x, y = cells[:, 0], cells[:, 1]
        inside = (x >= 0) & (x < w) & (y >= 0) & (y < h)
        bad = ~inside
        bad[inside] = occ[y[inside], x[inside]]
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            cell = (int(x[i]), int(y[i]))
            why = (f"is outside the {w}x{h} map (x in 0..{w - 1}, y in 0..{h - 1})"
                   if not inside[i] else "is on an obstacle")
            raise err(cell, f"{why} (query {i})")


def _cells(value: ArrayLike, name: str) -> NDArray[np.int64]:
    """An (n, 2) int64 array of cells, or a clear error."""
    if (type(value) is np.ndarray and value.dtype == np.int64 and value.ndim == 2
            and value.shape[1] == 2 and value.flags.c_contiguous):
        return value
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):
        raise InvalidOption(f"{name} must be an array of cells (x, y)") from None
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidOption(f"{name} must have shape (n, 2) (cells (x, y)), got {a.shape}")
    if not np.issubdtype(a.dtype, np.integer) and (
            not np.issubdtype(a.dtype, np.number) or not np.all(np.isfinite(a))
            or not np.all(a == np.round(a))):
        raise InvalidOption(f"{name} must hold integer cells (x, y)")
    return np.ascontiguousarray(a, dtype=np.int64)


def plan_many(grid: GridMap, starts: ArrayLike, goals: ArrayLike, algorithm: str = "astar", *,
              paths: bool = False, workers: int = 1, **options: Any) -> BatchResult:
    """Answer many queries on one map in one compiled call (see :class:`Planner`).

    Parameters
    ----------
    grid : GridMap
    starts, goals : array-like of int, shape (n, 2)
        Cells ``(x, y)``; query ``i`` is ``starts[i] -> goals[i]``.
    algorithm : str
        A registered planner.
    paths : bool
        Keep the paths (default: only costs and counters).
    workers : int
        Threads (0: one per core).
    **options
        As for :func:`navlab.plan`.

    Returns
    -------
    BatchResult
        Arrays ``found``, ``cost``, ``expanded``, ... (row ``i`` = query ``i``), equal
        to what :func:`navlab.plan` gives query by query.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, plan_many
    >>> occ = np.zeros((5, 5), bool); occ[1:4, 2] = True
    >>> b = plan_many(GridMap.from_occupancy(occ), [(0, 2), (0, 0)], [(4, 2), (0, 4)])
    >>> np.round(b.cost, 4).tolist(), b.found.tolist()
    ([6.8284, 4.0], [True, True])
    """
    return _bound(grid, algorithm, options).plan_many(starts, goals, paths=paths,
                                                    workers=workers)


#: At most this many planners (one per algorithm and options) are kept per map.
PLANNERS_PER_MAP = 64


def _bound(grid: GridMap, algorithm: str, options: dict[str, Any], *,
           cached_only: bool = False) -> Any:
    """The map's :class:`Planner` for ``algorithm`` and ``options``, kept with the map.

    The map is immutable, so a planner bound to it stays valid; its options are keyed
    by value and type (``1``, ``1.0`` and ``True`` hash alike). Unhashable options, a
    grid that is not a :class:`GridMap`, and a map that already keeps
    ``PLANNERS_PER_MAP`` planners get a new planner each call (``None`` with
    ``cached_only``: :func:`navlab.plan` then runs the planner's own function).
    """
    if not isinstance(grid, GridMap):
        return None if cached_only else Planner(grid, algorithm, **options)
    cache = grid._cache
    try:
        key: Any = ("planner", algorithm,
                    frozenset((k, type(v), v) for k, v in options.items()))
        p = cache.get(key)
    except TypeError:
        return None if cached_only else Planner(grid, algorithm, **options)
    if p is None:
        if sum(1 for k in cache if type(k) is tuple and k[0] == "planner") >= PLANNERS_PER_MAP:
            return None if cached_only else Planner(grid, algorithm, **options)
        p = cache[key] = Planner(grid, algorithm, **options)
    return p
