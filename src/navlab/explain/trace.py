"""The trace of a graph search, one expansion per step: :func:`explain`, :class:`Trace`."""


from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel, Problem
from navlab.core.result import PlanResult
from navlab.planners.graph import _core

__all__ = [
    "ALGORITHMS",
    "MAX_TRACE_CELLS",
    "Entry",
    "Step",
    "Trace",
    "Update",
    "explain",
    "open_cells",
]

#: The planners that :func:`explain` traces.
ALGORITHMS = ("bfs", "dfs", "dijkstra", "greedy", "astar", "jps")

#: Maps with more cells are traced only with a step bound (``max_steps``).
MAX_TRACE_CELLS = 1024

Cell = tuple[int, int]


@dataclass(frozen=True)
class Entry:
    """A node as the trace shows it: cell ``(x, y)``, ``g``, ``h``, ``f`` and its parent."""

    cell: Cell
    g: float
    h: float
    f: float
    parent: Cell | None

    def to_dict(self) -> dict[str, Any]:
        """``{"cell": [x, y], "g", "h", "f", "parent": [x, y] or null}``."""
        return {"cell": list(self.cell), "g": self.g, "h": self.h, "f": self.f,
                "parent": None if self.parent is None else list(self.parent)}


@dataclass(frozen=True)
class Update:
    """A node already on OPEN reached again: its old and new ``g``, ``f`` and parent."""

    cell: Cell
    old_g: float
    g: float
    old_f: float
    f: float
    h: float
    old_parent: Cell | None
    parent: Cell | None

    def to_dict(self) -> dict[str, Any]:
        """The update as JSON-ready data."""
        return {"cell": list(self.cell), "old_g": self.old_g, "g": self.g,
                "old_f": self.old_f, "f": self.f, "h": self.h,
                "old_parent": None if self.old_parent is None else list(self.old_parent),
                "parent": None if self.parent is None else list(self.parent)}


@dataclass(frozen=True)
class Step:
    """One expansion: the node taken from OPEN and what it changed.

    Attributes
    ----------
    index : int
        1 for the first expansion.
    node : Entry
        The node taken from OPEN (now closed).
    generated : list of Entry
        Neighbours seen for the first time, in the order the kernel generated them.
    updated : list of Update
        Neighbours already on OPEN whose ``g`` (or, for DFS, parent) changed.
    open : list of Entry
        OPEN after the step, in the order the queue hands its nodes out.
    closed : list of Cell
        CLOSED after the step, in expansion order.
    goal_reached : bool
        The node taken is the goal (the search stops).
    """

    index: int
    node: Entry
    generated: list[Entry]
    updated: list[Update]
    open: list[Entry]
    closed: list[Cell]
    goal_reached: bool

    def to_dict(self) -> dict[str, Any]:
        """The step as JSON-ready data."""
        return {
            "step": self.index,
            "node": self.node.to_dict(),
            "generated": [e.to_dict() for e in self.generated],
            "updated": [u.to_dict() for u in self.updated],
            "open": [e.to_dict() for e in self.open],
            "closed": [list(c) for c in self.closed],
            "goal_reached": self.goal_reached,
        }


@dataclass(frozen=True)
class Trace:
    """A traced search (see :func:`explain`).

    ``path``, ``cost`` and ``result`` are what :func:`navlab.plan` returns for the same
    query; ``complete`` is false when ``max_steps`` stopped the trace first.
    """

    algorithm: str
    grid: GridMap
    start: Cell
    goal: Cell
    moves: MoveModel
    heuristic: str
    wg: float
    wh: float
    queue: str
    steps: list[Step]
    complete: bool
    result: PlanResult
    initial_open: list[Entry] = field(default_factory=list)
    notes: tuple[str, ...] = ()

    @property
    def path(self) -> list[Cell] | None:
        """The path ``navlab plan`` finds (cells, start first), or None."""
        if not self.result.found or self.result.path is None:
            return None
        return [(int(x), int(y)) for x, y in self.result.path.tolist()]

    @property
    def cost(self) -> float | None:
        """The cost of :attr:`path`, or None."""
        return float(self.result.cost) if self.result.found else None

    def to_dict(self) -> dict[str, Any]:
        """``{"algorithm", "start", "goal", "steps", "path", "cost", ...}``."""
        return {
            "algorithm": self.algorithm,
            "start": list(self.start),
            "goal": list(self.goal),
            "steps": [s.to_dict() for s in self.steps],
            "path": None if self.path is None else [list(c) for c in self.path],
            "cost": self.cost,
            "status": self.result.status.value,
            "complete": self.complete,
            "f": _f_text(self.wg, self.wh),
            "heuristic": self.heuristic,
            "queue": self.queue,
            "moves": {"connectivity": self.moves.connectivity,
                      "diagonal_cost": self.moves.diagonal_cost,
                      "corner_cutting": self.moves.corner_cutting},
            "initial_open": [e.to_dict() for e in self.initial_open],
            "notes": list(self.notes),
        }


def _f_text(wg: float, wh: float) -> str:
    if wh == 0:
        return "g" if wg == 1 else f"{wg:g} g"
    hpart = "h" if wh == 1 else f"{wh:g} h"
    if wg == 0:
        return hpart
    return ("g" if wg == 1 else f"{wg:g} g") + " + " + hpart


class _Kernel:
    """One kernel's state and how to read it (set up as the planner sets it up)."""

    def __init__(self, problem: Problem, algorithm: str, heuristic: str, weight: float,
                 tie_break: str):
        from navlab.planners import registry
        from navlab.planners.graph.best_first import _Settings, search_params
        from navlab.planners.graph.heuristics import diag_coefficient, heuristic_code
        from navlab.planners.graph.space import Workspace, grid_graph

        self.problem = problem
        self.graph = gr = grid_graph(problem.grid, problem.moves)
        self.ws = ws = Workspace(gr.n)  # private buffers: the planner's stay untouched
        self.s, self.t = gr.index(problem.start), gr.index(problem.goal)
        self.gen, self.ctr = ws.begin(self.s)
        self.closed = self.gen + np.uint32(1)
        self.order = np.empty(gr.n, dtype=np.int32)
        self.algorithm = algorithm
        diag = problem.moves.diagonal_cost
        self.kind = algorithm
        self.wg, self.wh = 1.0, 0.0
        self.hkind, self.diag_k = _core.H_ZERO, diag_coefficient(problem.moves)
        self.heuristic = "zero"
        if algorithm == "bfs":
            self.queue_buf = ws.queue()
            self.queue_buf[0] = self.s
            self.ctr[0], self.ctr[6] = 0, 1
            self.queue = "FIFO queue (oldest first)"
            return
        if algorithm == "dfs":
            ws.vals[0] = self.s
            self.ctr[0] = 1
            self.queue = ("LIFO stack (newest first; neighbours pushed in reverse "
                          "direction order, so E, W, S, N, SE, SW, NE, NW are tried in "
                          "that order)")
            return
        if algorithm == "jps":
            from navlab.planners.graph.jps import jps_map, jps_requirement

            why = jps_requirement(problem)
            if why is not None:
                raise InvalidOption(f"jps {why}")
            self.jm = jps_map(gr)  # the compact table and its escape rule
            while ws.keys.shape[0] < self.jm.margin + 64:
                ws.grow_heap()
            self.hkind, self.heuristic = _core.H_OCTILE, "octile"
            self.wh = 1.0
            ws.keys[0], ws.vals[0] = 0.0, self.s
            self.ctr[0] = 1
            self.queue = ("4-ary heap on f over jump points; a push stays below equal keys "
                          "(older first among equal f, as the heap's shape allows)")
            return
        # the best-first family: the settings best_first_search resolves and caches
        # (heuristic, wg, wh, tie_break) as the planner itself resolves them
        spec = registry.get(algorithm)
        opts = {"heuristic": heuristic, "weight": weight, "tie_break": tie_break}
        params = search_params(spec.func, problem.moves,
                               {k: v for k, v in opts.items() if k in spec.options})
        assert params is not None
        self.heuristic, self.wg, self.wh, tie = params
        st = gr.derived(("best_first", self.heuristic, self.wg, self.wh, tie),
                        lambda g: _Settings.resolve(problem, g, self.heuristic, self.wg,
                                                    self.wh, tie))
        self.st = st
        self.hkind = heuristic_code(self.heuristic)
        sr, sc = divmod(self.s, gr.wp)
        tr, tc = divmod(self.t, gr.wp)
        h0 = float(_core.heuristic(self.hkind, abs(sr - tr), abs(sc - tc), self.diag_k))
        key = "g" if self.wh == 0 else ("h" if self.wg == 0 else "f")
        if st.buckets:
            self.kind = "buckets"
            key0 = round(self.wh * h0)
            heads, pool_node, pool_next = ws.buckets(key0 + 64)
            heads[key0] = 0
            pool_node[0], pool_next[0] = self.s, -1
            c = self.ctr
            c[10], c[11], c[12], c[13], c[14], c[15] = -1, key0, 1, key0, 1, 0
            self.bk = {"heads": heads, "node": pool_node, "next": pool_next}
            self.queue = (f"bucket queue on floor({key}) (unit-width buckets), newest "
                          "first within a bucket")
        else:
            self.kind = "heap"
            ws.keys[0], ws.vals[0], ws.sec[0], ws.pos[self.s] = self.wh * h0, self.s, 0.0, 0
            self.ctr[0] = 1
            if st.lex:
                self.queue = f"4-ary heap on ({key}, -g): larger g first among equal {key}"
            elif st.tie_eps > 0:
                self.queue = (f"4-ary heap on {key} - eps g: larger g first among equal "
                              f"{key}")
            elif st.tie_eps < 0:
                self.queue = (f"4-ary heap on {key}; a push climbs above equal keys "
                              "(newer first among equal keys, as the heap's shape allows)")
            else:
                self.queue = (f"4-ary heap on {key}; a push stays below equal keys "
                              "(older first among equal keys, as the heap's shape allows)")
        del diag

    # ------------------------------------------------------------------ running
    def step(self) -> int:
        """Run the kernel to one more expansion (or its end); returns its status code."""
        gr, ws, ctr, p = self.graph, self.ws, self.ctr, self.problem
        diag = p.moves.diagonal_cost
        while True:
            stop = int(ctr[1]) + 1
            if self.kind == "bfs":
                code = _core.breadth_first(
                    gr.mask, gr.cost, gr.has_cost, gr.wp, diag, self.t, ws.g, ws.parent,
                    ws.seen, self.gen, self.queue_buf, ctr, stop, self.order, True)
            elif self.kind == "jps":
                from navlab.planners.graph import _jps

                jm = self.jm
                code = _jps.jps_search(
                    jm.table, jm.wp, jm.diag, jm.diag_k, jm.esc, jm.lim, self.s, self.t,
                    ws.g, ws.parent, ws.seen, self.gen, ws.keys, ws.vals, ctr, jm.margin,
                    True, stop, self.order, True)
            elif self.kind == "dfs":
                code = _core.depth_first(
                    gr.mask, gr.cost, gr.has_cost, gr.wp, diag, self.t, ws.g, ws.parent,
                    ws.seen, self.gen, ws.vals, ctr, stop, self.order, True)
            elif self.kind == "buckets":
                b = self.bk
                code = _core.bucket_first(
                    gr.mask, gr.has_cost, gr.cost, gr.wp, diag, self.t, ws.g, ws.parent,
                    ws.seen, self.gen, b["heads"], b["node"], b["next"], ctr, self.wg,
                    self.wh, self.hkind, self.diag_k, self.st.margin, stop, self.order, True)
            else:
                code = _core.best_first(
                    gr.mask, gr.cost, gr.has_cost, gr.wp, diag, self.t, ws.g, ws.parent,
                    ws.seen, self.gen, ws.keys, ws.vals, ws.sec, ws.pos, ctr, self.wg,
                    self.wh, self.hkind, self.diag_k, self.st.lex, self.st.tie_eps, stop,
                    self.order, True)
            code = int(code)
            if code != _core.GROW:
                return code
            if self.kind == "buckets":
                ws.grow_buckets(int(ctr[13]) + 2 * self.st.margin + 64)
                b = self.bk
                b["heads"], b["node"], b["next"] = ws.buckets(0)
            else:
                ws.grow_heap()

    # ------------------------------------------------------------------ reading
    def h(self, i: int) -> float:
        wp = self.graph.wp
        r, c = divmod(i, wp)
        tr, tc = divmod(self.t, wp)
        if self.hkind == _core.H_ZERO:
            return 0.0
        return float(_core.heuristic(self.hkind, abs(r - tr), abs(c - tc), self.diag_k))

    def cell(self, i: int) -> Cell:
        r, c = divmod(int(i), self.graph.wp)
        return (c - 1, r - 1)

    def entry(self, i: int) -> Entry:
        g = float(self.ws.g[i])
        h = self.h(i)
        par = int(self.ws.parent[i])
        return Entry(self.cell(i), g, h, self.wg * g + self.wh * h,
                     None if par < 0 else self.cell(par))

    def open_order(self) -> list[int]:
        """OPEN as the queue would hand it out: successive pops from a copy."""
        ws, ctr, seen, closed = self.ws, self.ctr, self.ws.seen, self.closed
        out: list[int] = []
        taken: set[int] = set()

        def add(v: int) -> None:
            if seen[v] != closed and v not in taken:
                taken.add(v)
                out.append(v)

        if self.kind == "bfs":
            for v in ws.queue()[int(ctr[0]):int(ctr[6])].tolist():
                add(v)
        elif self.kind == "dfs":
            for v in ws.vals[:int(ctr[0])][::-1].tolist():
                add(v)
        elif self.kind == "jps":
            n = int(ctr[0])
            keys, vals = ws.keys[:n].copy(), ws.vals[:n].copy()
            while n > 0:
                v = int(vals[0])
                n = _core.heap_pop(keys, vals, n)
                add(v)
        elif self.kind == "buckets":
            heads, nxt, node = self.bk["heads"], self.bk["next"], self.bk["node"]
            for key in range(int(ctr[11]), int(ctr[13]) + 1):
                e = int(heads[key])
                while e >= 0:
                    add(int(node[e]))
                    e = int(nxt[e])
        else:
            n = int(ctr[0])
            keys, vals = ws.keys[:n].copy(), ws.vals[:n].copy()
            if self.st.lex:
                sec = ws.sec[:n].copy()
                while n > 0:
                    v = int(vals[0])
                    n = _core.heap_pop_tie(keys, sec, vals, n)
                    add(v)
            else:
                while n > 0:
                    v = int(vals[0])
                    n = _core.heap_pop(keys, vals, n)
                    add(v)
        return out

    def neighbours(self, i: int) -> list[int]:
        """The cells the kernel may touch when it expands ``i``, in its order.

        JPS may touch any cell (jump points lie anywhere along its lines): empty here;
        its changes are found by comparing the whole state (:meth:`snapshot`).
        """
        if self.kind == "jps":
            return []
        m = int(self.graph.mask[i])
        wp = self.graph.wp
        ks = range(7, -1, -1) if self.kind == "dfs" else range(8)
        return [i + int(_core.DR[k]) * wp + int(_core.DC[k]) for k in ks if (m >> k) & 1]

    def snapshot(self) -> tuple[NDArray[np.uint32], NDArray[np.float64], NDArray[np.int32]]:
        """Copies of ``seen``, ``g`` and ``parent`` (JPS: to find what a step changed)."""
        return self.ws.seen.copy(), self.ws.g.copy(), self.ws.parent.copy()

    def changed_since(self, snap: Any, cur: int) -> list[int]:
        """Cells generated or improved since ``snap``, by direction from ``cur``."""
        seen0, g0, par0 = snap
        ws = self.ws
        now = ws.seen == self.gen
        diff = now & ((seen0 != self.gen) | (ws.parent != par0) | (ws.g != g0))
        idx = np.nonzero(diff)[0].tolist()
        wp = self.graph.wp
        cr, cc = divmod(cur, wp)

        def direction(v: int) -> int:
            r, c = divmod(v, wp)
            dr, dc = (r > cr) - (r < cr), (c > cc) - (c < cc)
            for k in range(8):
                if int(_core.DR[k]) == dr and int(_core.DC[k]) == dc:
                    return k
            return 8  # pragma: no cover - a jump point is never the node itself

        return sorted(idx, key=lambda v: (direction(v), v))


def explain(
    grid: GridMap,
    start: Cell,
    goal: Cell,
    algorithm: str = "astar",
    *,
    heuristic: str = "auto",
    weight: float = 1.0,
    tie_break: str = "auto",
    moves: MoveModel | None = None,
    max_steps: int | None = None,
) -> Trace:
    """Trace one search of navlab's own kernels, one expansion at a time.

    Parameters
    ----------
    grid : GridMap
        At most :data:`MAX_TRACE_CELLS` cells unless ``max_steps`` bounds the trace.
    start, goal : (int, int)
        Cells ``(x, y)``.
    algorithm : str
        One of :data:`ALGORITHMS` (weighted A* is ``"astar"`` with ``weight > 1``).
    heuristic, weight, tie_break
        As for :func:`navlab.planners.graph.best_first.astar` (``heuristic`` also for
        greedy).
    moves : MoveModel, optional
        Connectivity, diagonal cost, corner rule (default: MovingAI's).
    max_steps : int, optional
        Stop the trace after this many expansions.

    Returns
    -------
    Trace

    Raises
    ------
    InvalidOption
        An algorithm it cannot trace, a map too big without ``max_steps``, bad options.
    """
    from navlab.planners.api import plan
    from navlab.planners.graph.best_first import check_weight
    from navlab.planners.graph.heuristics import HEURISTICS, resolve_heuristic

    moves = moves or MoveModel()
    if algorithm not in ALGORITHMS:
        raise InvalidOption(f"explain traces {', '.join(ALGORITHMS)} (weighted A*: astar "
                            f"--weight W); got {algorithm!r}")
    if algorithm == "jps":
        from navlab.planners.graph.jps import jps_requirement

        why = jps_requirement(Problem(grid, start, goal, moves))
        if why is not None:
            raise InvalidOption(f"jps {why}")
    if max_steps is not None and (isinstance(max_steps, bool) or int(max_steps) < 1):
        raise InvalidOption(f"--steps must be a positive integer, got {max_steps!r}")
    cells = grid.width * grid.height
    if max_steps is None and cells > MAX_TRACE_CELLS:
        raise InvalidOption(
            f"the map is {grid.width}x{grid.height} = {cells} cells; explain traces maps of "
            f"at most {MAX_TRACE_CELLS} cells (e.g. 32x32) in full: give --steps K to trace "
            "the first K expansions")
    problem = Problem(grid, start, goal, moves)
    h_name = resolve_heuristic(heuristic, moves)
    if h_name not in HEURISTICS:
        raise InvalidOption(f"unknown heuristic {heuristic!r}; choose one of auto, "
                            f"{', '.join(HEURISTICS)}")
    w = check_weight(weight)
    opts: dict[str, Any] = {"connectivity": moves.connectivity,
                            "diagonal_cost": moves.diagonal_cost,
                            "corner_cutting": moves.corner_cutting}
    if algorithm == "astar":
        opts.update(heuristic=h_name, weight=w, tie_break=tie_break)
    elif algorithm == "greedy":
        opts.update(heuristic=h_name)
    result = plan(grid, start, goal, algorithm, **opts)
    ignored = [name for name, given in (
        ("heuristic", heuristic != "auto" and algorithm not in ("astar", "greedy")),
        ("weight", w != 1.0 and algorithm != "astar"),
        ("tie_break", tie_break != "auto" and algorithm != "astar"),
    ) if given]
    notes = tuple(result.notes) + tuple(f"{algorithm} takes no {n} (ignored)" for n in ignored)

    k = _Kernel(problem, algorithm, h_name, w, tie_break)
    steps: list[Step] = []
    initial = [k.entry(k.s)]
    if problem.start == problem.goal:
        return _trace(k, algorithm, steps, True, result, initial, notes)
    expected = [k.s]
    complete = False
    while max_steps is None or len(steps) < max_steps:
        if not expected:  # OPEN is empty: no path
            complete = True
            break
        # the node to be expanded is the head of OPEN (checked below): snapshot the
        # cells its expansion may touch
        head = expected[0]
        snap = k.snapshot() if k.kind == "jps" else None
        near = k.neighbours(head)
        before = {v: (int(k.ws.seen[v]), float(k.ws.g[v]), int(k.ws.parent[v]),
                      k.entry(v) if k.ws.seen[v] == k.gen else None) for v in near}
        n_before = int(k.ctr[5])
        code = k.step()
        if int(k.ctr[5]) == n_before:  # pragma: no cover - OPEN had a live node
            raise AssertionError("explain: the kernel expanded nothing from a non-empty OPEN")
        cur = int(k.order[n_before])
        if cur != head:
            raise AssertionError(  # pragma: no cover - a bug in the queue reading
                f"explain: the kernel expanded {k.cell(cur)}, the head of OPEN was "
                f"{k.cell(head)}")
        generated: list[Entry] = []
        updated: list[Update] = []
        if snap is not None:
            near = k.changed_since(snap, cur)
            before = {v: (int(snap[0][v]), float(snap[1][v]), int(snap[2][v]),
                          _entry_at(k, v, snap) if snap[0][v] == k.gen else None)
                      for v in near}
        for v in near:
            seen0, g0, par0, e0 = before[v]
            if int(k.ws.seen[v]) != k.gen:
                continue
            if seen0 != k.gen:
                generated.append(k.entry(v))
            elif float(k.ws.g[v]) != g0 or int(k.ws.parent[v]) != par0:
                e = k.entry(v)
                assert e0 is not None
                updated.append(Update(e.cell, e0.g, e.g, e0.f, e.f, e.h, e0.parent,
                                      e.parent))
        expected = k.open_order()
        closed = [k.cell(i) for i in k.order[: int(k.ctr[5])].tolist()]
        steps.append(Step(
            index=len(steps) + 1, node=k.entry(cur), generated=generated, updated=updated,
            open=[k.entry(v) for v in expected], closed=closed,
            goal_reached=cur == k.t,
        ))
        if code != _core.PAUSED:  # found, or the queue is exhausted
            complete = True
            break
    else:
        complete = not expected
    trace = _trace(k, algorithm, steps, complete, result, initial, notes)
    if complete:
        _check_against_plan(k, trace)
    return trace


def _entry_at(k: _Kernel, v: int, snap: Any) -> Entry:
    """Node ``v`` as it stood in the snapshot ``snap``."""
    g = float(snap[1][v])
    h = k.h(v)
    par = int(snap[2][v])
    return Entry(k.cell(v), g, h, k.wg * g + k.wh * h, None if par < 0 else k.cell(par))


def _trace(k: _Kernel, algorithm: str, steps: list[Step], complete: bool,
           result: PlanResult, initial: list[Entry], notes: tuple[str, ...]) -> Trace:
    return Trace(
        algorithm=algorithm, grid=k.problem.grid, start=k.problem.start,
        goal=k.problem.goal, moves=k.problem.moves, heuristic=k.heuristic, wg=k.wg,
        wh=k.wh, queue=k.queue, steps=steps, complete=complete, result=result,
        initial_open=initial, notes=notes,
    )


def _check_against_plan(k: _Kernel, trace: Trace) -> None:
    """The traced run must be the planner's run: same expansions, same path."""
    r = trace.result
    found = bool(trace.steps) and trace.steps[-1].goal_reached
    ok = found == r.found and len(trace.steps) == r.expanded
    if ok and found:
        chain: list[int] = []
        x = k.t
        while x >= 0:
            chain.append(x)
            x = int(k.ws.parent[x])
        idx = np.array(chain[::-1], dtype=np.int64)
        if k.kind == "jps":  # the links join jump points: fill in the cells between
            from navlab.planners.graph import _jps

            idx = np.empty(_jps.jps_path_length(k.ws.parent, k.t, k.graph.wp), np.int64)
            _jps.jps_fill(k.ws.parent, k.t, k.graph.wp, idx)
        ok = [k.cell(int(i)) for i in idx] == trace.path
    if not ok:
        raise AssertionError(  # pragma: no cover - the trace and the planner diverged
            f"explain: the traced {trace.algorithm} run ({len(trace.steps)} expansions) "
            f"differs from navlab.plan's ({r.expanded} expansions, {r.status.value})")


def open_cells(trace: Trace, step: int) -> NDArray[np.int64]:
    """Cells on OPEN after ``step`` (0: before the first expansion), shape (n, 2)."""
    entries = trace.initial_open if step == 0 else trace.steps[step - 1].open
    return np.array([e.cell for e in entries], dtype=np.int64).reshape(-1, 2)
