"""Core types: the map, the query, the result, budgets and errors."""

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
