"""Core types: the map, the query, the result, budgets and errors.

The names are imported on first use (:mod:`navlab.core.lazy`): ``from navlab.core
import GridMap`` works as ever, and ``import navlab.core.errors`` costs no numpy.
"""

from typing import TYPE_CHECKING

from navlab.core.lazy import lazy_exports

if TYPE_CHECKING:
    from navlab.core.budget import Budget
    from navlab.core.errors import (
        GoalInvalid,
        InvalidOption,
        MapFormatError,
        NavlabError,
        StartInvalid,
        UnknownAlgorithm,
    )
    from navlab.core.grid import GridMap
    from navlab.core.problem import MoveModel, Problem
    from navlab.core.result import PlanResult, PlanStatus

_EXPORTS = {
    "Budget": "navlab.core.budget",
    "GoalInvalid": "navlab.core.errors",
    "InvalidOption": "navlab.core.errors",
    "MapFormatError": "navlab.core.errors",
    "NavlabError": "navlab.core.errors",
    "StartInvalid": "navlab.core.errors",
    "UnknownAlgorithm": "navlab.core.errors",
    "GridMap": "navlab.core.grid",
    "MoveModel": "navlab.core.problem",
    "Problem": "navlab.core.problem",
    "PlanResult": "navlab.core.result",
    "PlanStatus": "navlab.core.result",
}
__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)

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
]
