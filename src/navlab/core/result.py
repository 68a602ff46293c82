"""What every planner returns: a status, the path, its cost and the search metrics."""

from __future__ import annotations

import enum
import math
from dataclasses import MISSING, dataclass, field
from dataclasses import fields as dataclass_fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PlanResult", "PlanStatus"]


class PlanStatus(enum.Enum):
    """How a search ended. Only ``FOUND`` carries a path.

    ``NO_PATH`` is a proof (the reachable region was exhausted); the budget statuses
    say nothing about whether a path exists.
    """

    FOUND = "found"
    NO_PATH = "no_path"
    EXPANSION_LIMIT = "expansion_limit"
    TIME_LIMIT = "time_limit"
    CANCELLED = "cancelled"

    @property
    def budget_reached(self) -> bool:
        """Whether the search stopped at its budget rather than at an answer."""
        return self in (PlanStatus.EXPANSION_LIMIT, PlanStatus.TIME_LIMIT, PlanStatus.CANCELLED)


_EMPTY_PATH = np.zeros((0, 2), dtype=np.int64)
_EMPTY_PATH.setflags(write=False)


@dataclass(frozen=True, eq=False)
class PlanResult:
    """The outcome of one planning query; the same type for every planner.

    Attributes
    ----------
    algorithm : str
        Registry name of the planner (``"astar"``, ``"bfs"``, ...).
    status : PlanStatus
        How the search ended.
    start, goal : (int, int)
        The query, as ``(x, y)`` cells.
    path : ndarray of int64, shape (n, 2)
        Cells ``(x, y)`` from start to goal inclusive; empty unless found.
    cost : float
        Sum of the move costs along the path under the query's cost model
        (``inf`` unless found).
    length : float
        Geometric length of the path in cells (straight step 1, diagonal sqrt 2),
        whatever the cost model; ``length * resolution`` is metres.
    expanded : int
        Nodes taken off the frontier and expanded (both directions for
        bidirectional search).
    generated : int
        Nodes put on the frontier, counting a re-insertion with a better cost again.
    max_frontier : int
        Peak number of distinct nodes on the frontier.
    time_ms : float
        Wall time of the search, milliseconds (the map's search graph, built once per
        map and connectivity, is not included).
    expansion_order : ndarray of int64, shape (k, 2), or None
        Cells in the order they were expanded, when asked for (``record=True``).
    options : dict
        The resolved options of the query (heuristic, weight, connectivity, ...).
    heuristic_admissible : bool or None
        Whether the heuristic never overestimates under these options (``None`` for
        planners that use none).
    optimal : bool
        Whether this planner guarantees an optimal cost under these options.
    notes : tuple of str
        Warnings and remarks (an inadmissible heuristic, a relaxed guarantee).
    """

    algorithm: str
    status: PlanStatus
    start: tuple[int, int]
    goal: tuple[int, int]
    path: NDArray[np.int64] = field(default_factory=lambda: _EMPTY_PATH)
    cost: float = math.inf
    length: float = math.inf
    expanded: int = 0
    generated: int = 0
    max_frontier: int = 0
    time_ms: float = 0.0
    expansion_order: NDArray[np.int64] | None = None
    options: dict[str, Any] = field(default_factory=dict)
    heuristic_admissible: bool | None = None
    optimal: bool = False
    notes: tuple[str, ...] = ()

    @classmethod
    def _build(cls, **fields: Any) -> PlanResult:
        """The dataclass constructor's result, without its per-field frozen setattr.

        For the planners' hot path (a frozen dataclass's ``__init__`` costs about
        2.5 us for 16 fields, a tenth of a small query). Fields left out take their
        defaults; ``options`` must be given (its default is a fresh dict).
        """
        obj = object.__new__(cls)
        d = obj.__dict__
        d.update(_DEFAULTS)
        d.update(fields)
        return obj

    @property
    def found(self) -> bool:
        """Whether a path was found."""
        return self.status is PlanStatus.FOUND

    @property
    def steps(self) -> int:
        """Number of moves on the path (cells after the start); 0 unless found."""
        return max(len(self.path) - 1, 0)

    def to_dict(self, *, include_order: bool = False) -> dict[str, Any]:
        """A JSON-ready dict: plain ints, floats (``None`` for infinity) and lists.

        Examples
        --------
        >>> r = PlanResult("astar", PlanStatus.NO_PATH, (0, 0), (3, 0))
        >>> d = r.to_dict()
        >>> d["found"], d["cost"], d["path"]
        (False, None, [])
        """

        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        d: dict[str, Any] = {
            "algorithm": self.algorithm,
            "status": self.status.value,
            "found": self.found,
            "start": list(self.start),
            "goal": list(self.goal),
            "cost": num(self.cost),
            "length": num(self.length),
            "steps": self.steps,
            "path": self.path.tolist(),
            "expanded": int(self.expanded),
            "generated": int(self.generated),
            "max_frontier": int(self.max_frontier),
            "time_ms": float(self.time_ms),
            "optimal": self.optimal,
            "heuristic_admissible": self.heuristic_admissible,
            "options": dict(self.options),
            "notes": list(self.notes),
        }
        if include_order and self.expansion_order is not None:
            d["expansion_order"] = self.expansion_order.tolist()
        return d

    def __repr__(self) -> str:
        body = f"cost={self.cost:.6g}, steps={self.steps}" if self.found else self.status.value
        return (
            f"PlanResult({self.algorithm}, {body}, expanded={self.expanded}, "
            f"time_ms={self.time_ms:.3g})"
        )


_DEFAULTS: dict[str, Any] = {
    f.name: f.default for f in dataclass_fields(PlanResult) if f.default is not MISSING
}
_DEFAULTS["path"] = _EMPTY_PATH
