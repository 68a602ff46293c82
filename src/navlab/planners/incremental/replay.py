"""Replay a sequence of changes through a re-planner, beside A* from scratch.

:func:`replay` is what ``navlab replan`` runs: the first plan, then for every
:class:`~navlab.io.changes.ChangeStep` the robot's move, the cell changes, and a
re-plan, each step also answered by ``navlab.plan(..., "astar")`` from scratch on a
``GridMap`` of the changed map (an independent check of the cost, and the baseline
for the expansions and the time).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.grid import GridMap
from navlab.core.result import PlanResult
from navlab.io.changes import ChangeStep
from navlab.planners.api import plan
from navlab.planners.incremental import make_replanner
from navlab.planners.timing import work_clock

__all__ = ["ReplayStep", "replay"]


@dataclass
class ReplayStep:
    """One step of a replay: the re-planner's answer and A*'s from scratch.

    ``time_ms`` is the wall time of the re-planner's ``move_to``, ``update`` and
    ``replan`` for the step; ``astar_time_ms`` that of A*'s search (building its
    ``GridMap`` not counted).
    """

    step: int
    position: tuple[int, int]
    blocked: list[tuple[int, int]]
    freed: list[tuple[int, int]]
    result: PlanResult
    time_ms: float
    astar: PlanResult | None
    occupancy: NDArray[np.bool_] = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of the step (``navlab replan --json``)."""
        r, a = self.result, self.astar

        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        d: dict[str, Any] = {
            "step": self.step,
            "position": list(self.position),
            "blocked": [list(c) for c in self.blocked],
            "freed": [list(c) for c in self.freed],
            "status": r.status.value,
            "found": r.found,
            "cost": num(r.cost),
            "path": r.path.tolist(),
            "expanded": int(r.expanded),
            "generated": int(r.generated),
            "time_ms": float(self.time_ms),
        }
        if a is not None:
            d.update(astar_expanded=int(a.expanded), astar_cost=num(a.cost),
                     astar_time_ms=float(a.time_ms))
        return d


def replay(grid: GridMap, start: Sequence[int], goal: Sequence[int],
           steps: Sequence[ChangeStep], algorithm: str = "dstar-lite", *,
           astar: bool = True, record: bool = False,
           **move_options: Any) -> list[ReplayStep]:
    """Run the first plan and every step; returns ``[initial, step 1, step 2, ...]``.

    Parameters
    ----------
    grid : GridMap
        The map at the start.
    start, goal : (int, int)
        Cells ``(x, y)``.
    steps : sequence of ChangeStep
        As read by :func:`navlab.io.changes.read_changes` (checked there).
    algorithm : {"dstar-lite", "lpastar", "astar"}
        The re-planner.
    astar : bool
        Also answer every step with A* from scratch.
    record : bool
        Keep each re-plan's expansion order (for pictures).
    **move_options
        ``connectivity``, ``diagonal_cost``, ``corner_cutting``, or ``moves=MoveModel()``.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> grid = GridMap.from_occupancy(np.zeros((5, 9), bool))
    >>> out = replay(grid, (0, 2), (8, 2), [ChangeStep((2, 2), blocked=((4, 1), (4, 2), (4, 3)))])
    >>> [(s.step, round(s.result.cost, 3), round(s.astar.cost, 3)) for s in out]
    [(0, 8.0, 8.0), (1, 8.243, 8.243)]
    """
    rp = make_replanner(algorithm, grid, start, goal, **move_options)
    out = []

    def answer(i: int, st: ChangeStep | None) -> None:
        t0 = work_clock()  # one-time work (a kernel's first load) left out
        if st is not None:
            if st.position is not None:
                rp.move_to(st.position)
            if st.blocked:
                rp.update(list(st.blocked), blocked=True)
            if st.freed:
                rp.update(list(st.freed), blocked=False)
        r = rp.replan(record=record)
        ms = (work_clock() - t0) * 1e3
        a = None
        if astar:
            now = rp.grid()
            if now.is_free(rp.start) and now.is_free(rp.goal):
                m = rp.moves
                a = plan(now, rp.start, rp.goal, "astar", connectivity=m.connectivity,
                         diagonal_cost=m.diagonal_cost, corner_cutting=m.corner_cutting)
            else:  # A* takes no query from or to an obstacle; the answer is no path
                a = PlanResult("astar", r.status, rp.start, rp.goal)
        out.append(ReplayStep(
            step=i, position=rp.start,
            blocked=list(st.blocked) if st is not None else [],
            freed=list(st.freed) if st is not None else [],
            result=r, time_ms=ms, astar=a, occupancy=rp.occupancy))

    answer(0, None)
    for i, st in enumerate(steps, start=1):
        answer(i, st)
    return out
