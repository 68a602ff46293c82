"""Load (or compile) every planner family's kernels once, before anything is timed.

Each planner warms its own family up on its first call (:mod:`navlab.planners.timing`),
so nothing here is needed for honest times; :func:`warm_planners` does it for all of
them at once, so that numba's disk cache holds every kernel and later processes only
load them (``navlab warmup``; :func:`navlab.bench.warmup.warm_all` adds the simulator's
and the MDP's).

Examples
--------
>>> FAMILIES
('graph', 'graph-drivers', 'incremental', 'any-angle', 'sampling', 'roadmap', 'field', 'pose',
 'robot')
>>> warm_family("graph") >= 0.0         # seconds: the compilations, or the cache loads
True
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

__all__ = ["FAMILIES", "warm_family", "warm_planners"]

#: The planner families, in the order they are warmed (``PlannerSpec.family`` names, and
#: ``graph-drivers``: the compiled one-query and batch drivers of :class:`navlab.Planner`;
#: ``robot``: planning for a round robot, :func:`navlab.planners.objectives.plan_robot`).
FAMILIES = ("graph", "graph-drivers", "incremental", "any-angle", "sampling", "roadmap",
            "field", "pose", "robot")


def _tiny() -> object:
    from navlab.core.grid import GridMap

    occ = np.zeros((5, 6), dtype=bool)
    occ[1:4, 3] = True  # a wall to go round: the searches expand, the segments hit
    return GridMap.from_occupancy(occ)


def _registered(family: str) -> None:
    """Every registered planner of ``family`` once on a tiny map (their own warm-ups run)."""
    from navlab.core.grid import GridMap
    from navlab.core.problem import MoveModel, Problem
    from navlab.planners import registry

    grid = _tiny()
    assert isinstance(grid, GridMap)
    for spec in registry.specs():
        if spec.family != family:
            continue
        for moves in (MoveModel(), MoveModel(connectivity=4)):
            problem = Problem(grid, (0, 2), (5, 2), moves)
            if spec.supports(problem):
                spec.func(problem)


def _pose() -> None:
    """The (x, y, theta) planners, and the sampling planners steered along curves."""
    from navlab.core.problem import Problem
    from navlab.planners import registry

    _registered("pose")
    grid = _tiny()
    for spec in registry.specs():
        # the planners that steer along curves (rrt-connect takes straight steering only)
        if "steering" in spec.options and "min_turn_radius" in spec.options:
            for steering in ("dubins", "reeds-shepp"):
                spec.func(Problem(grid, (0, 2), (5, 2)),  # type: ignore[arg-type]
                          steering=steering, iterations=50, min_turn_radius=1.0)


def _drivers() -> None:
    from navlab.planners import bound

    bound.warm_up(batch=True)


def _incremental() -> None:
    from navlab.planners.incremental import REPLANNERS
    from navlab.planners.incremental.warm import warm_up

    for cls in REPLANNERS.values():
        warm_up(cls)
    _registered("incremental")


def _robot() -> None:
    from navlab.core.grid import GridMap
    from navlab.planners.objectives import plan_robot

    occ = np.zeros((8, 10), dtype=bool)
    occ[2:6, 5] = True
    grid = GridMap.from_occupancy(occ, resolution=0.1)
    for objective in ("shortest", "balanced", "safest"):
        plan_robot(grid, (1, 4), (8, 4), radius=0.1, objective=objective)


_WARM: dict[str, Callable[[], None]] = {
    "graph": lambda: _registered("graph"),
    "graph-drivers": _drivers,
    "incremental": _incremental,
    "any-angle": lambda: _registered("any-angle"),
    "sampling": lambda: _registered("sampling"),
    "roadmap": lambda: _registered("roadmap"),
    "field": lambda: _registered("field"),
    "pose": lambda: _pose(),
    "robot": _robot,
}


def warm_family(family: str) -> float:
    """Load (or compile) one family's kernels; the seconds it took (small when warm).

    Parameters
    ----------
    family : str
        One of :data:`FAMILIES`.

    Returns
    -------
    float
        Wall seconds of the warm-up (the family's planners on a tiny map).
    """
    try:
        warm = _WARM[family]
    except KeyError:
        from navlab.core.errors import InvalidOption

        raise InvalidOption(f"unknown planner family {family!r}; choose one of "
                            f"{', '.join(FAMILIES)}") from None
    t = time.perf_counter()
    warm()
    return time.perf_counter() - t


def warm_planners(progress: Callable[[str, float], None] | None = None) -> dict[str, float]:
    """Load (or compile) every planner family's kernels, family by family.

    Parameters
    ----------
    progress : callable, optional
        ``progress(family, seconds)`` after each family.

    Returns
    -------
    dict of str to float
        Seconds per family, in the order of :data:`FAMILIES`.
    """
    out: dict[str, float] = {}
    for family in FAMILIES:
        out[family] = warm_family(family)
        if progress is not None:
            progress(family, out[family])
    return out
