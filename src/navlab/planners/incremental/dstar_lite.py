"""D* Lite (Koenig & Likhachev 2002, the optimised version): re-planning as the robot moves.

D* Lite searches from the goal towards the robot, so that ``g(s)`` is the cost from
``s`` *to the goal* and stays valid when the robot moves: only the heuristic, which
measures from the robot, changes. Instead of re-ordering the queue after every move
it adds ``k_m += h(s_last, s_start)`` to every new key (the key modifier): old keys
stay lower bounds, and a vertex popped with an out-of-date key is re-queued (line
{15''}). The procedures are in :mod:`._kernels`, commented with the paper's line
numbers; this module is its ``Main()``:

================================  =============================================
paper, ``Main()``                 here
================================  =============================================
{29''}-{31''} Initialize, plan    ``DStarLite(grid, start, goal)``, ``replan()``
{34''}-{35''} move to s_start     ``move_to(cell)``: ``k_m += h(s_last, cell)``
{36''}-{47''} changed edges       ``update(cells, blocked=...)`` / ``cost=...``
{48''} ComputeShortestPath        ``replan()``
================================  =============================================

The key modifier is added when the robot moves (as gonum's ``MoveTo`` does) rather
than when the next change is seen (the paper): both keep every key in U a lower
bound on its current value, so changes and moves may come in any order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from navlab.core.budget import Budget
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel, Problem
from navlab.core.result import PlanResult
from navlab.planners.incremental._base import LifelongSearch
from navlab.planners.incremental._kernels import _h
from navlab.planners.incremental.warm import warm_up
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["DStarLite", "dstar_lite"]


class DStarLite(LifelongSearch):
    """D* Lite bound to a map: ``update``, ``move_to``, ``replan``.

    Parameters
    ----------
    grid : GridMap
        The map at the start (copied).
    start, goal : (int, int)
        The robot's cell and the goal, ``(x, y)``.
    moves : MoveModel, optional
        Or ``connectivity=``, ``diagonal_cost=``, ``corner_cutting=`` as for
        :func:`navlab.plan`.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> d = DStarLite(GridMap.from_occupancy(np.zeros((5, 7), bool)), (0, 2), (6, 2))
    >>> r = d.replan(); r.cost, r.expanded
    (6.0, 7)
    >>> d.update([(3, 1), (3, 2), (3, 3)], blocked=True)   # a wall appears
    3
    >>> d.move_to((1, 2)); r = d.replan()
    >>> round(r.cost, 4), r.path.tolist()
    (7.2426, [[1, 2], [2, 3], [2, 4], [3, 4], [4, 4], [5, 3], [6, 2]])
    """

    algorithm = "dstar-lite"

    def __init__(self, grid: GridMap, start: Sequence[int], goal: Sequence[int],
                 moves: MoveModel | None = None, **move_options: Any):
        watch = Stopwatch()
        warm_up(type(self))
        super().__init__(grid, start, goal, moves, **move_options)
        self.root = self.index(self.goal)      # s_goal
        self.focus = self.index(self.start)    # s_start
        self.s_last = self.focus               # {29''} s_last = s_start
        self._initialize()                     # {30''}
        self._pending_setup = (watch.setup_ms(), watch.compiled())

    def move_to(self, cell: Sequence[int]) -> None:
        """The robot is at ``cell``; adds ``h(s_last, cell)`` to the key modifier ``k_m``."""
        super().move_to(cell)
        self.focus = self.index(self.start)
        self.km += float(_h(self.s_last, self.focus, self.wp, self.hkind, self.diag_k))
        self.s_last = self.focus


def dstar_lite(problem: Problem, *, budget: Budget | None = None,
               record: bool = False) -> PlanResult:
    """D* Lite as a one-shot planner: the first search of a fresh :class:`DStarLite`.

    It searches from the goal, so its expansion order starts there.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> r = dstar_lite(Problem(GridMap.from_occupancy(np.zeros((3, 3), bool)), (0, 0), (2, 2)))
    >>> r.found, round(r.cost, 4), r.path.tolist()
    (True, 2.8284, [[0, 0], [1, 1], [2, 2]])
    """
    return DStarLite(problem.grid, problem.start, problem.goal, problem.moves).replan(
        budget=budget, record=record)


register(PlannerSpec(
    name="dstar-lite", func=dstar_lite, family="incremental", complete=True,
    summary="D* Lite: incremental A* from the goal, re-plans as the robot moves",
    optimality="always", is_optimal=lambda p, o: True,
))
