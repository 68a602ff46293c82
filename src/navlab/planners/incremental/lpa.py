"""Lifelong Planning A* (Koenig, Likhachev & Furcy 2004): A* that repairs its answer.

LPA* keeps, for every cell, ``g`` (its cost from the start as last computed) and
``rhs`` (the one-step look-ahead ``min over predecessors of g + c``); a cell is
*consistent* when they agree, and the queue U holds the inconsistent ones in the
order A* would expand them. After edge costs change only the cells whose ``rhs``
changed are re-queued, and ``ComputeShortestPath`` re-expands just the part of the
search that the change affects. It is D* Lite's procedure searching from the start
with ``k_m = 0`` (:mod:`._kernels` carries the D* Lite paper's line numbers and the
mapping of names).

The start is LPA*'s root: :meth:`LPAStar.move_to` makes the new cell the root
(``rhs = 0``) and gives the old one its ordinary ``rhs``. That is correct but not
cheap: every ``g`` is a cost *from the start*, so moving the start invalidates most
of them, and the next re-plan redoes much of the search. That is the reason D* Lite
searches from the goal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from navlab.core.budget import Budget
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel, Problem
from navlab.core.result import PlanResult
from navlab.planners.incremental import _kernels as K
from navlab.planners.incremental._base import LifelongSearch
from navlab.planners.incremental.warm import warm_up
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["LPAStar", "lpastar"]


class LPAStar(LifelongSearch):
    """LPA* bound to a map: ``update``, ``move_to``, ``replan``.

    Parameters are those of :class:`navlab.planners.incremental.DStarLite`.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> p = LPAStar(GridMap.from_occupancy(np.zeros((5, 7), bool)), (0, 2), (6, 2))
    >>> p.replan().cost
    6.0
    >>> p.update([(3, 1), (3, 2), (3, 3)], blocked=True)
    3
    >>> r = p.replan(); round(r.cost, 4), r.path[0].tolist(), r.path[-1].tolist()
    (7.6569, [0, 2], [6, 2])
    """

    algorithm = "lpastar"

    def __init__(self, grid: GridMap, start: Sequence[int], goal: Sequence[int],
                 moves: MoveModel | None = None, **move_options: Any):
        watch = Stopwatch()
        warm_up(type(self))
        super().__init__(grid, start, goal, moves, **move_options)
        self.root = self.index(self.start)
        self.focus = self.index(self.goal)
        self._initialize()
        self._pending_setup = (watch.setup_ms(), watch.compiled())

    def move_to(self, cell: Sequence[int]) -> None:
        """The robot is at ``cell``: it becomes the root (rhs 0), the old root an ordinary cell."""
        old = self.root
        super().move_to(cell)
        new = self.index(self.start)
        if new == old:
            return
        self._reserve(2)
        self.root = new
        K.set_root(old, new, self.mask, self.cost, self.wp, self.diag, self.focus, self.km,
                   self.hkind, self.diag_k, self.g, self.rhs, self.hk1, self.hk2, self.hv,
                   self.pos, self.ctr)

    def _orient(self, path_idx: Any) -> Any:
        return path_idx[::-1].copy()  # descend ran from the goal back to the start


def lpastar(problem: Problem, *, budget: Budget | None = None,
            record: bool = False) -> PlanResult:
    """LPA* as a one-shot planner: the first search of a fresh :class:`LPAStar` (A*'s order).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> r = lpastar(Problem(GridMap.from_occupancy(np.zeros((3, 3), bool)), (0, 0), (2, 2)))
    >>> r.found, round(r.cost, 4), r.expanded
    (True, 2.8284, 3)
    """
    return LPAStar(problem.grid, problem.start, problem.goal, problem.moves).replan(
        budget=budget, record=record)


register(PlannerSpec(
    name="lpastar", func=lpastar, family="incremental", complete=True,
    summary="LPA*: lifelong planning A*, repairs its search when cells change",
    optimality="always", is_optimal=lambda p, o: True,
))
