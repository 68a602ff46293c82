"""navlab: a workbench for 2D mobile-robot path planning.

The public API in one place::

    import navlab
    grid = navlab.load_map("arena.map")
    result = navlab.plan(grid, (19, 26), (19, 29), algorithm="astar")
    result.found, result.cost, result.path

See ``navlab.planners.registry.names()`` for the planners.
"""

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
from navlab.io import load_map, read_scenarios, save_map
from navlab.planners import compare, plan, registry

__version__ = "0.1.0"

__all__ = [
    "Budget",
    "GoalInvalid",
    "GridMap",
    "InvalidOption",
    "MapFormatError",
    "MoveModel",
    "NavlabError",
    "PlanResult",
    "PlanStatus",
    "Problem",
    "StartInvalid",
    "UnknownAlgorithm",
    "__version__",
    "compare",
    "load_map",
    "plan",
    "read_scenarios",
    "registry",
    "save_map",
]
