"""Pieces shared by the graph-search planners: the chunked driver and the result."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget, _BudgetClock
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core
from navlab.planners.graph.space import GridGraph
from navlab.planners.timing import Stopwatch, ensure

__all__ = ["SearchRun", "drive", "ensure_compiled", "trace", "trivial_result"]

_UNBOUNDED = Budget()
_NO_ORDER = np.empty(1, dtype=np.int32)  # the kernels write to it only when recording
_UNBOUNDED_STOP = 1 << 62


def ensure_compiled(kernel: str, planner: Callable[[Problem], object]) -> float:
    """Compile (or load from numba's cache) a kernel before anything is timed.

    Runs ``planner`` once on a tiny map, once per kernel and process, as one-time work
    (:func:`navlab.planners.timing.ensure`: the caller's ``setup_ms``, not its
    ``time_ms``). Returns the seconds it took (0.0 when the kernel was warm).
    """
    def warm() -> None:
        from navlab.core.grid import GridMap

        tiny = GridMap.from_occupancy(np.zeros((2, 3), dtype=bool))
        planner(Problem(tiny, (0, 0), (2, 1)))

    return ensure(kernel, warm)


def drive(
    clock: _BudgetClock,
    expanded: Callable[[], int],
    step: Callable[[int], int],
    grow: Callable[[], None],
) -> PlanStatus:
    """Run a resumable kernel in chunks until it answers or the budget stops it."""
    b = clock.budget
    if b.max_expansions is None and b.time_limit is None and b.cancel is None:
        # unbounded: one call, re-entered only to grow a buffer
        while True:
            code = step(_UNBOUNDED_STOP)
            if code == _core.FOUND:
                return PlanStatus.FOUND
            if code == _core.EXHAUSTED:
                return PlanStatus.NO_PATH
            if code == _core.GROW:
                grow()
    while True:
        limit, why = clock.next_chunk(expanded())
        if why is not None:
            return why
        code = step(expanded() + limit)
        if code == _core.GROW:
            grow()
        elif code == _core.FOUND:
            return PlanStatus.FOUND
        elif code == _core.EXHAUSTED:
            return PlanStatus.NO_PATH


class SearchRun:
    """Collects what one query produces and turns it into a :class:`PlanResult`."""

    def __init__(
        self,
        algorithm: str,
        problem: Problem,
        graph: GridGraph,
        budget: Budget | None,
        record: bool,
        order_len: int,
        watch: Stopwatch | None = None,
    ):
        self.algorithm = algorithm
        self.problem = problem
        self.graph = graph
        self.record = record
        self.order = np.empty(order_len, dtype=np.int32) if record else _NO_ORDER
        self.clock = (budget or _UNBOUNDED).start()
        #: the query's times (started by the planner before its warm-up, if it has one)
        self.watch = watch if watch is not None else Stopwatch()

    def result(
        self,
        status: PlanStatus,
        path_idx: NDArray[np.int32] | None = None,
        *,
        parent: NDArray[np.int32] | None = None,
        goal: int = -1,
        segments: bool = False,
        expanded: int,
        generated: int,
        max_frontier: int,
        order_len: int,
        options: dict[str, Any],
        heuristic_admissible: bool | None,
        optimal: bool,
        notes: tuple[str, ...],
    ) -> PlanResult:
        """Build the result; the search time stops here.

        The path is ``path_idx`` (padded indices, root first) or, given ``parent``,
        the parent chain back from ``goal`` (jump points when ``segments``).
        """
        times = self.watch.fields()
        kwargs: dict[str, Any] = {}
        g = self.graph
        summary = None
        if status is PlanStatus.FOUND and path_idx is not None:
            summary = _core.path_summary(
                np.asarray(path_idx, dtype=np.int64), g.wp, g.moves.diagonal_cost, g.cost,
                g.has_cost,
            )
        elif status is PlanStatus.FOUND and parent is not None:
            summary = _core.trace_summary(
                parent, goal, g.wp, g.moves.diagonal_cost, g.cost, g.has_cost, segments)
        if summary is not None:
            path, cost, length = summary
            path.setflags(write=False)
            kwargs.update(path=path, cost=float(cost), length=float(length))
        order = None
        if self.record:
            order = self.graph.cells(self.order[:order_len])
            order.setflags(write=False)
        return PlanResult._build(
            algorithm=self.algorithm,
            status=status,
            start=self.problem.start,
            goal=self.problem.goal,
            expanded=int(expanded),
            generated=int(generated),
            max_frontier=int(max_frontier),
            expansion_order=order,
            options=options,
            heuristic_admissible=heuristic_admissible,
            optimal=optimal,
            notes=notes,
            **times,
            **kwargs,
        )


def trace(parent: NDArray[np.int32], node: int, g: float, expanded: int) -> NDArray[np.int32]:
    """Parent chain from ``node`` back to the root (-1), as root-first indices.

    Every move costs at least 1, so the chain has at most ``g + 1`` nodes (and at
    most ``expanded + 1``): the buffer is sized by the path, never by the map.
    """
    scratch = np.empty(min(int(g), int(expanded)) + 2, dtype=np.int32)
    n = _core.trace_parents(parent, node, scratch)
    return scratch[:n][::-1].copy()


def trivial_result(algorithm: str, problem: Problem, graph: GridGraph, *,
                   watch: Stopwatch | None = None, **meta: Any) -> PlanResult:
    """The answer when start equals goal: a one-cell path of cost 0.

    ``time_ms`` is 0; ``setup_ms`` and ``compiled`` are ``watch``'s (the planner's
    warm-up, if this was its first call).
    """
    path = np.array([problem.start], dtype=np.int64)
    path.setflags(write=False)
    return PlanResult(
        algorithm=algorithm,
        status=PlanStatus.FOUND,
        start=problem.start,
        goal=problem.goal,
        path=path,
        cost=0.0,
        length=0.0,
        expanded=0,
        generated=0,
        max_frontier=0,
        time_ms=0.0,
        expansion_order=np.zeros((0, 2), dtype=np.int64) if meta.pop("record", False) else None,
        setup_ms=watch.setup_ms() if watch is not None else 0.0,
        compiled=watch.compiled() if watch is not None else False,
        **meta,
    )
