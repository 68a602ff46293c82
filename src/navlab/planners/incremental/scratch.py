"""A* from scratch behind the re-planner interface (the baseline that re-plans in full).

It keeps the same mutable map as LPA* and D* Lite (:class:`._base.Replanner`) and
answers every :meth:`AStarReplanner.replan` with a new A* search (the compiled
best-first kernel of :mod:`navlab.planners.graph._core`, octile or manhattan,
newest-first ties, as ``navlab.plan(..., "astar")``) on its own mask and cost
arrays, so no ``GridMap`` is rebuilt between re-plans.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from navlab.core.budget import Budget
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core
from navlab.planners.graph._common import drive, trace
from navlab.planners.graph.space import Workspace
from navlab.planners.incremental._base import Replanner
from navlab.planners.incremental.warm import warm_up
from navlab.planners.timing import Stopwatch

__all__ = ["AStarReplanner"]

_UNBOUNDED = Budget()


class AStarReplanner(Replanner):
    """Re-planning from scratch with A*: the same ``update``/``move_to``/``replan``.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> a = AStarReplanner(GridMap.from_occupancy(np.zeros((5, 7), bool)), (0, 2), (6, 2))
    >>> a.update([(3, 1), (3, 2), (3, 3)], blocked=True)
    3
    >>> round(a.replan().cost, 4)
    7.6569
    """

    algorithm = "astar"

    def __init__(self, grid: GridMap, start: Sequence[int], goal: Sequence[int],
                 moves: MoveModel | None = None, **move_options: Any):
        watch = Stopwatch()
        warm_up(type(self))
        super().__init__(grid, start, goal, moves, **move_options)
        self._ws = Workspace(self.n)
        self._has_cost = grid.cost is not None
        self._pending_setup = (watch.setup_ms(), watch.compiled())

    def update(self, cells: Any, *, blocked: Any = None, cost: Any = None) -> int:  # noqa: D102
        if cost is not None:
            self._has_cost = True
        return super().update(cells, blocked=blocked, cost=cost)

    update.__doc__ = Replanner.update.__doc__

    def replan(self, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
        """A* from the robot's cell to the goal on the current map, from scratch."""
        t0 = Stopwatch()
        s, t = self.index(self.start), self.index(self.goal)
        if not (self.free[s] and self.free[t]):
            return self._result(PlanStatus.NO_PATH, None, t0=t0, expanded=0, generated=0,
                                max_frontier=0, order=np.zeros(0, np.int32) if record else None,
                                notes=self._blocked_note())
        if s == t:
            return self._result(PlanStatus.FOUND, np.array([s], dtype=np.int64), t0=t0,
                                expanded=0, generated=0, max_frontier=0,
                                order=np.zeros(0, np.int32) if record else None)
        ws = self._ws
        gen, ctr = ws.begin(s)
        tr, tc = divmod(t, self.wp)
        sr, sc = divmod(s, self.wp)
        h0 = float(_core.heuristic(self.hkind, abs(sr - tr), abs(sc - tc), self.diag_k))
        ws.keys[0], ws.vals[0], ws.sec[0], ws.pos[s] = h0, s, 0.0, 0
        ctr[0] = 1
        order = np.empty(self.n if record else 1, dtype=np.int32)

        def step(stop_at: int) -> int:
            return int(_core.best_first(
                self.mask, self.cost, self._has_cost, self.wp, self.diag, t,
                ws.g, ws.parent, ws.seen, gen, ws.keys, ws.vals, ws.sec, ws.pos, ctr,
                1.0, 1.0, self.hkind, self.diag_k, False, -1.0, stop_at, order, record,
            ))

        status = drive((budget or _UNBOUNDED).start(), lambda: int(ctr[1]), step, ws.grow_heap)
        path_idx = None
        if status is PlanStatus.FOUND:
            path_idx = trace(ws.parent, t, float(ws.g[t]), int(ctr[1])).astype(np.int64)
        return self._result(status, path_idx, t0=t0, expanded=int(ctr[1]),
                            generated=int(ctr[2]), max_frontier=int(ctr[4]),
                            order=order[: int(ctr[5])].copy() if record else None)
