"""What every planner returns: a status, the path, its cost and the search metrics.

Grid planners return a path of cells (int64); any-angle, sampling, roadmap and field
planners return waypoints in continuous cell coordinates (float64, cell ``(x, y)`` the
square ``[x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]``), joined by straight segments. The
one type carries both: :attr:`PlanResult.path_is_cells` says which, and the optional
fields (``stats``, ``roadmap``) cost the grid planners nothing (they keep their
defaults, set once per call by ``PlanResult._build``).
"""

from __future__ import annotations

import enum
import math
from dataclasses import MISSING, dataclass, field
from dataclasses import fields as dataclass_fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PlanResult", "PlanStatus", "Roadmap"]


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
    #: a sampling planner used its iterations without reaching the goal
    ITERATION_LIMIT = "iteration_limit"
    #: a potential-field descent stalled where the forces balance (not a proof that
    #: no path exists; the place is in the result's notes and ``stats["stall_at"]``)
    LOCAL_MINIMUM = "local_minimum"

    @property
    def budget_reached(self) -> bool:
        """Whether the search stopped at its budget rather than at an answer."""
        return self in _BUDGET_STATUSES


_BUDGET_STATUSES = frozenset({PlanStatus.EXPANSION_LIMIT, PlanStatus.TIME_LIMIT,
                              PlanStatus.CANCELLED, PlanStatus.ITERATION_LIMIT})


@dataclass(frozen=True, eq=False)
class Roadmap:
    """A tree or roadmap a planner built, for pictures (never needed to use the path).

    Attributes
    ----------
    kind : str
        ``"tree"`` (RRT family: one tree; ``"trees"`` for RRT-Connect's two),
        ``"roadmap"`` (PRM, visibility graph, Voronoi).
    nodes : ndarray of float64, shape (n, 2)
        Vertices, continuous cell coordinates ``(x, y)``.
    edges : ndarray of int64, shape (m, 2)
        Pairs of indices into ``nodes``.
    """

    kind: str
    nodes: NDArray[np.float64]
    edges: NDArray[np.int64]

    def segments(self) -> NDArray[np.float64]:
        """The edges as an ``(m, 2, 2)`` array of end points (for a line collection).

        Examples
        --------
        >>> rm = Roadmap("tree", np.array([[0.0, 0.0], [1.0, 2.0]]), np.array([[0, 1]]))
        >>> rm.segments().tolist()
        [[[0.0, 0.0], [1.0, 2.0]]]
        """
        if len(self.edges) == 0:
            return np.zeros((0, 2, 2))
        return np.asarray(self.nodes[self.edges], dtype=np.float64)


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
    path : ndarray, shape (n, 2)
        From start to goal inclusive; empty unless found. Grid planners: int64 cells
        ``(x, y)``, each a move from the last. Any-angle, sampling, roadmap and field
        planners: float64 waypoints in continuous cell coordinates (cell ``(x, y)``
        centred at ``(x, y)``), joined by straight segments that stay in free cells
        (closed-supercover rule, :mod:`navlab.geometry.raycast`).
    cost : float
        Sum of the move costs along the path under the query's cost model
        (``inf`` unless found). For waypoint paths: the Euclidean length, or on a map
        with cell costs the line integral of the cell costs along the segments
        (:func:`navlab.geometry.raycast.segment_integrals`), which is the grid's own
        cost for a grid move.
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
        Wall time of the planner's own work, milliseconds. One-time work is not
        included: numba compiling its kernels or loading them from the disk cache, a
        family's first-call set-up, and what is built once per map (the search graph,
        JPS+'s jump table); that is ``setup_ms``.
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
    stats : dict or None
        Planner-specific measures, JSON-ready: the sampling planners' ``samples``,
        ``collision_checks``, ``iterations``, ``time_to_first_ms`` and
        ``cost_history`` (``[[time_ms, iteration, cost], ...]`` at each improvement);
        a potential field's ``stall_at``. ``None`` for the grid planners.
    roadmap : Roadmap or None
        The tree or roadmap, kept when ``record=True`` (for pictures).
    setup_ms : float
        Wall time of the one-time work this call paid for, milliseconds, measured apart
        from ``time_ms``: kernels compiled or loaded (the first call of a process, which
        warms the planner's family up on a tiny map first), tables built for the map.
        0.0 on a call that found everything ready (:mod:`navlab.planners.timing`).
    compiled : bool
        Whether this call compiled numba kernels or loaded them from the disk cache.
    poses : ndarray of float64, shape (n, 3), or None
        The (x, y, theta) planners' path as poses: ``x, y`` as in ``path`` (which is
        their positions), ``theta`` in radians counter-clockwise as the map is drawn
        (:mod:`navlab.geometry.footprint`); consecutive poses at most one cell apart.
        ``None`` for the planners of points.
    directions : ndarray of int8, shape (n,), or None
        With ``poses``: +1 where the robot drives forward into the pose, -1 in reverse
        (the first pose takes the first motion's).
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
    stats: dict[str, Any] | None = None
    roadmap: Roadmap | None = None
    setup_ms: float = 0.0
    compiled: bool = False
    poses: NDArray[np.float64] | None = None
    directions: NDArray[np.int8] | None = None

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
        """Number of moves (segments) on the path; 0 unless found."""
        return max(len(self.path) - 1, 0)

    @property
    def path_is_cells(self) -> bool:
        """Whether ``path`` is a sequence of grid cells (int64) rather than waypoints.

        Tools that need cells (:func:`navlab.path.validate.check_path`, anything that
        indexes the map by path entries) check this.
        """
        return self.path.dtype.kind in "iu"

    @property
    def cusps(self) -> list[int]:
        """Indices of the poses where the direction flips (forward to reverse or back)."""
        if self.directions is None or len(self.directions) < 2:
            return []
        return (np.flatnonzero(np.diff(self.directions.astype(np.int64)) != 0)).tolist()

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
            "setup_ms": float(self.setup_ms),
            "compiled": bool(self.compiled),
            "optimal": self.optimal,
            "heuristic_admissible": self.heuristic_admissible,
            "options": dict(self.options),
            "notes": list(self.notes),
        }
        if self.poses is not None:
            d["poses"] = self.poses.tolist()
            d["directions"] = [] if self.directions is None else self.directions.tolist()
            d["cusps"] = self.cusps
        if self.stats is not None:
            # a family's own statistics come after the common fields and never replace
            # one (a test runs every planner to check that no name is shared)
            d.update((k, v) for k, v in self.stats.items() if k not in d)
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
