"""navlab: a workbench for 2D mobile-robot path planning.

The public API in one place::

    import navlab
    grid = navlab.load_map("arena.map")
    result = navlab.plan(grid, (19, 26), (19, 29), algorithm="astar")
    result.found, result.cost, result.path

See ``navlab.planners.registry.names()`` for the planners.
"""

from typing import TYPE_CHECKING

from navlab.core.lazy import lazy_exports
from navlab.core.version import __version__

if TYPE_CHECKING:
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
    from navlab.cspace import CSpace, inflate
    from navlab.io import load_map, read_scenarios, save_map
    from navlab.planners import BatchResult, Planner, compare, plan, plan_many, registry
    from navlab.planners.graph.best_first import distance_field
    from navlab.planners.objectives import plan_robot

# Every name is imported on first use (navlab.core.lazy): ``import navlab`` costs
# neither numba nor numpy, so the command line answers --help and usage errors at
# once; ``navlab.plan`` loads the planners the first time it is read.
_EXPORTS = {
    "examples": "navlab.examples",
    **{name: "navlab.core" for name in (
        "Budget", "GoalInvalid", "GridMap", "InvalidOption", "MapFormatError",
        "MoveModel", "NavlabError", "PlanResult", "PlanStatus", "Problem",
        "StartInvalid", "UnknownAlgorithm")},
    "CSpace": "navlab.cspace",
    "inflate": "navlab.cspace",
    "load_map": "navlab.io",
    "read_scenarios": "navlab.io",
    "save_map": "navlab.io",
    **{name: "navlab.planners" for name in (
        "BatchResult", "Planner", "compare", "plan", "plan_many", "registry")},
    "distance_field": "navlab.planners.graph.best_first",
    "plan_robot": "navlab.planners.objectives",
}
__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)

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
