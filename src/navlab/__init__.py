"""navlab: a workbench for 2D mobile-robot path planning.

The public API in one place::

    import navlab
    grid = navlab.load_map("arena.map")
    result = navlab.plan(grid, (19, 26), (19, 29), algorithm="astar")
    result.found, result.cost, result.path

See ``navlab.planners.registry.names()`` for the planners.
"""

from navlab import examples
from navlab.core import (
    Budget,
    GoalInvalid,
    GridMap,
    InvalidOption,
    MapFormatError,
    MoveModel,
    NavlabError,
    PlanResult,
    PlanStatus,
    Problem,
    StartInvalid,
    UnknownAlgorithm,
)
from navlab.core.version import __version__
from navlab.io import load_map, read_scenarios, save_map
from navlab.planners import BatchResult, Planner, compare, plan, plan_many, registry
from navlab.planners.graph.best_first import distance_field

# Robot planning pulls in scipy.ndimage: loaded on first use, not with ``import navlab``.
_LAZY = {"CSpace": "navlab.cspace", "inflate": "navlab.cspace",
         "plan_robot": "navlab.planners.objectives"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'navlab' has no attribute {name!r}")

__all__ = [
    "BatchResult",
    "Budget",
    "CSpace",
    "GoalInvalid",
    "GridMap",
    "InvalidOption",
    "MapFormatError",
    "MoveModel",
    "NavlabError",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "Problem",
    "StartInvalid",
    "UnknownAlgorithm",
    "__version__",
    "compare",
    "distance_field",
    "examples",
    "inflate",
    "load_map",
    "plan",
    "plan_many",
    "plan_robot",
    "read_scenarios",
    "registry",
    "save_map",
]
