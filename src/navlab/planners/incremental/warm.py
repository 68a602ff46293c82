"""Compile (or load from numba's cache) a re-planner's kernels before anything is timed."""

from __future__ import annotations

from typing import Any

from navlab.planners.timing import ensure


def warm_up(cls: type) -> float:
    """Run re-planner class ``cls`` once on a tiny map, once per process.

    Called by each re-planner's constructor with its own class (this module imports
    none of them): the first re-planner a process builds pays numba's compilation or
    cache load here, as one-time work (:func:`navlab.planners.timing.ensure`), outside
    every ``time_ms`` it reports; its first answer reports it as ``setup_ms``. Returns
    the seconds taken (0.0 when the class was warm).
    """

    def warm() -> None:
        import numpy as np

        from navlab.core.grid import GridMap
        from navlab.core.problem import MoveModel

        grid = GridMap.from_occupancy(np.zeros((3, 4), dtype=bool))
        p: Any = cls(grid, (0, 0), (3, 2), MoveModel())
        p.replan(record=True)
        p.update([(1, 1)], blocked=True)
        p.move_to((0, 1))
        p.replan()

    return ensure(f"replanner-{cls.__module__}.{cls.__qualname__}", warm)
