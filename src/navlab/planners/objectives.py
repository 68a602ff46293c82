"""Planning for a round robot: shortest, balanced and safest paths, in cells or metres.

The three objectives (every registered planner runs them unchanged, because each is
just a :class:`~navlab.core.grid.GridMap` to search: blocked cells and a cost layer
``>= 1``):

``shortest``
    Inflate the obstacles by the robot radius, then plain path length (octile with
    the default move model). The path hugs the inflated obstacles.
``balanced``
    Length plus ``safety_weight`` (default 2) times the ROS-style safety cost
    integrated along the path (:mod:`navlab.cspace.costmap`): the path keeps away
    from obstacles where that is cheap and still takes the short way round.
``safest``
    First the largest clearance any path can keep, then length plus a large safety
    weight (default 20). The widest *bottleneck* ``B`` is computed exactly
    (:func:`bottleneck_clearance`): the largest clearance such that some legal path
    touches only cells at least that far from the obstacles. The cells nearer than
    ``B`` are blocked as well (the C-space of the largest robot that still gets
    through), and among the remaining paths the planner minimises length plus the
    weighted safety cost. Hence the safest path's minimum clearance is ``B``, never
    below that of any other path, the shortest included.

The clearance of a path (:mod:`navlab.path.metrics`) is the clearance of the cells
it touches; for a grid path without corner cutting it is a lower bound on the true
distance between the robot's centre and the obstacles all along the path.

Bad input and no path (exit codes 2 and 1 on the command line):

* an error (:class:`~navlab.core.errors.NavlabError`): a negative or non-finite
  radius or weight, an unknown objective, world coordinates or a radius in metres on
  a map without resolution, a start or goal outside the map or on an obstacle *of the
  map itself*;
* no path (a :class:`~navlab.core.result.PlanResult` with status ``NO_PATH`` and the
  reason in :attr:`RobotPlan.reason` and the result's notes): the start or goal is
  free in the map but inside an inflated obstacle (the robot does not fit there), or
  every way between them is narrower than the robot. The question was well posed;
  the answer is that this robot cannot do it, and the reason names the clearance and
  the radius.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from navlab.core.budget import Budget
from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid
from navlab.core.grid import GridMap
from navlab.core.problem import SQRT2, MoveModel
from navlab.core.result import PlanResult, PlanStatus
from navlab.core.suggest import unknown_name
from navlab.cspace.clearance import require_resolution
from navlab.cspace.costmap import DEFAULT_COST_SCALING_FACTOR, check_cost_parameters
from navlab.cspace.space import CSpace
from navlab.path.metrics import PathMetrics, path_metrics

__all__ = [
    "DEFAULT_SAFETY_WEIGHT",
    "OBJECTIVES",
    "RobotPlan",
    "bottleneck_clearance",
    "plan_in_space",
    "plan_robot",
    "touches_corners",
]

#: The objectives, in the order the command line lists them.
OBJECTIVES = ("shortest", "balanced", "safest")
#: Safety weight of each objective when none is given.
DEFAULT_SAFETY_WEIGHT = {"shortest": 0.0, "balanced": 2.0, "safest": 20.0}


# ------------------------------------------------------------------ bottleneck
def touches_corners(moves: MoveModel) -> bool:
    """Whether paths under ``moves`` count the cells they touch at a corner.

    Without corner cutting a diagonal step needs both side cells free, so a path
    "touches" them (the closed traversal of :mod:`navlab.geometry.raycast`); with
    corner cutting it only crosses its own cells.
    """
    return not (moves.connectivity == 8 and moves.corner_cutting)


def bottleneck_clearance(
    space: CSpace,
    start: Sequence[int],
    goal: Sequence[int],
    moves: MoveModel = MoveModel(),
) -> float:
    """The largest clearance (cells) that some path from start to goal can keep.

    The maximum, over the legal paths in free C-space, of the smallest clearance among
    the cells a path touches (its own cells and, without corner cutting, the side
    cells of its diagonal steps). Such a path keeping ``B`` exists exactly when start
    and goal are connected through cells of clearance ``>= B`` (4-connected; 8 with
    corner cutting), so bisection over the distinct clearance values, with one
    connected-component labelling (:func:`scipy.ndimage.label`) per step, finds it.

    Returns
    -------
    float
        Clearance in cells; ``-inf`` when start and goal are not connected in C-space.

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((7, 9), bool); occ[3, 2:] = True; occ[3, 0] = True   # gap at x=1
    >>> space = CSpace(GridMap.from_occupancy(occ))
    >>> bottleneck_clearance(space, (8, 0), (8, 6))     # through the gap: half a cell
    0.5
    """
    free = space.free
    sx, sy = int(start[0]), int(start[1])
    gx, gy = int(goal[0]), int(goal[1])
    c = space.clearance_cells
    if not (free[sy, sx] and free[gy, gx]):
        return -math.inf
    top = min(float(c[sy, sx]), float(c[gy, gx]))
    if (sx, sy) == (gx, gy):
        return top
    structure = np.ones((3, 3), bool) if not touches_corners(moves) else None

    def connected(threshold: float) -> bool:
        labels, _ = ndimage.label(free & (c >= threshold), structure=structure)
        return bool(labels[sy, sx] == labels[gy, gx])

    values = np.unique(c[free & (c <= top)])
    if not connected(float(values[0])):
        return -math.inf
    lo, hi = 0, len(values) - 1            # values[lo] connects; find the largest that does
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if connected(float(values[mid])):
            lo = mid
        else:
            hi = mid - 1
    return float(values[lo])


# ------------------------------------------------------------------ results
@dataclass(frozen=True, eq=False)
class RobotPlan:
    """A plan for a round robot, with the measures a robot cares about.

    Attributes
    ----------
    result : PlanResult
        What the planner returned, on :attr:`planning_grid` (cells, cost under that
        map's cost layer). ``result.path`` is the path of cells.
    objective : str
        ``shortest``, ``balanced`` or ``safest``.
    space : CSpace
        The map, radius and clearance field.
    planning_grid : GridMap
        The map the planner searched (inflated, with the objective's cost layer).
    safety_weight : float
    inflation_radius, cost_scaling_factor : float or None
        The ROS parameters used (``None`` for ``shortest`` or without resolution).
    start_xy, goal_xy : (float, float) or None
        The query in metres, as given with ``world=True`` (else the cells' centres;
        ``None`` without a resolution).
    bottleneck_m : float or None
        ``safest`` only: the clearance its path keeps at least.
    metrics : PathMetrics or None
        Length, clearance, turning of the path (``None`` unless found).
    reason : str or None
        Why there is no path, when there is none.
    """

    result: PlanResult
    objective: str
    space: CSpace
    planning_grid: GridMap
    safety_weight: float
    inflation_radius: float | None
    cost_scaling_factor: float | None
    start_xy: tuple[float, float] | None
    goal_xy: tuple[float, float] | None
    bottleneck_m: float | None = None
    metrics: PathMetrics | None = None
    reason: str | None = None

    @property
    def found(self) -> bool:
        """Whether a path was found."""
        return self.result.found

    @property
    def path_xy(self) -> NDArray[np.float64]:
        """The path as world points (metres): the centres of its cells."""
        res = self.space.grid.resolution
        if res is None or not self.found:
            return np.zeros((0, 2))
        return self.space.grid.cell_to_world(self.result.path)

    def to_dict(self) -> dict[str, Any]:
        """``result.to_dict()`` plus the robot fields (metres where there is a scale).

        Added keys: ``objective``, ``radius_m``, ``edge_is_wall``, ``safety_weight``,
        ``inflation_radius_m``, ``cost_scaling_factor``, ``start_xy``, ``goal_xy``,
        ``path_xy``, ``length_m``, ``min_clearance_m``, ``mean_clearance_m``,
        ``bottleneck_m``, ``metrics`` and ``reason``.
        """
        d = self.result.to_dict()
        m = self.metrics.to_dict() if self.metrics is not None else None

        def xy(p: tuple[float, float] | None) -> list[float] | None:
            return None if p is None else [round(float(p[0]), 9), round(float(p[1]), 9)]

        d.update({
            "objective": self.objective,
            "radius_m": self.space.radius,
            "edge_is_wall": self.space.edge_is_wall,
            "safety_weight": self.safety_weight,
            "inflation_radius_m": self.inflation_radius,
            "cost_scaling_factor": self.cost_scaling_factor,
            "start_xy": xy(self.start_xy),
            "goal_xy": xy(self.goal_xy),
            "path_xy": np.round(self.path_xy, 9).tolist(),
            "length_m": None if m is None else m["length_m"],
            "min_clearance_m": None if m is None else m["min_clearance_m"],
            "mean_clearance_m": None if m is None else m["mean_clearance_m"],
            "bottleneck_m": self.bottleneck_m,
            "metrics": m,
            "reason": self.reason,
        })
        return d


# ------------------------------------------------------------------ planning
def _check_objective(objective: str) -> str:
    if not isinstance(objective, str) or objective not in OBJECTIVES:
        raise InvalidOption(unknown_name("objective", objective, OBJECTIVES))
    return objective


def _check_weight(objective: str, safety_weight: float | None) -> float:
    if safety_weight is None:
        return DEFAULT_SAFETY_WEIGHT[objective]
    try:
        w = float(safety_weight)
    except (TypeError, ValueError):
        raise InvalidOption(f"safety_weight must be a number >= 0, got {safety_weight!r}") from None
    if isinstance(safety_weight, bool) or not (math.isfinite(w) and w >= 0):
        raise InvalidOption(f"safety_weight must be a number >= 0, got {safety_weight!r}")
    if objective == "shortest" and w != 0:
        raise InvalidOption(
            f"safety_weight {safety_weight!r} applies to the balanced and safest objectives; "
            "shortest plans on length alone"
        )
    return w


def _endpoint(
    grid: GridMap, value: Sequence[float], role: str, world: bool
) -> tuple[tuple[int, int], tuple[float, float] | None, str]:
    """The cell, the world point and a label (``"5,54 (0.25, 0.25 m)"``) of an endpoint."""
    err = StartInvalid if role == "start" else GoalInvalid
    if world:
        require_resolution(grid, f"a {role} in metres (world coordinates)")
        try:
            x, y = (float(v) for v in value)
        except (TypeError, ValueError):
            raise InvalidOption(f"{role} must be a point (x, y) in metres, got {value!r}") from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise InvalidOption(f"{role} must be a point (x, y) in metres, got {value!r}")
        cell = tuple(int(c) for c in grid.world_to_cell((x, y)).tolist())
        where = f"(world {x:g}, {y:g} m)"
        xy: tuple[float, float] | None = (x, y)
    else:
        try:
            cx, cy = value
            cell = (int(cx), int(cy))
            if cell != (cx, cy):
                raise ValueError
        except (TypeError, ValueError):
            raise InvalidOption(
                f"{role} must be a cell (x, y) of two integers, got {value!r}"
            ) from None
        where = ""
        xy = None
        if grid.resolution is not None and grid.in_bounds(cell):
            wx, wy = grid.cell_to_world(cell).tolist()
            xy = (wx, wy)
    c2 = (cell[0], cell[1])
    if not grid.in_bounds(c2):
        raise err(c2, f"{where + ' ' if where else ''}is outside the {grid.width}x{grid.height} "
                  f"map (x in 0..{grid.width - 1}, y in 0..{grid.height - 1})")
    if not grid.is_free(c2):
        raise err(c2, f"{where + ' ' if where else ''}is on an obstacle")
    label = f"{c2[0]},{c2[1]}" + (f" {where}" if where else "")
    return c2, xy, label


def _no_path_reason(
    space: CSpace, start: tuple[int, int], goal: tuple[int, int], labels: tuple[str, str],
    moves: MoveModel,
) -> str:
    """Why a robot of this radius has no path (the endpoints themselves, or a passage)."""
    res = space.grid.resolution
    unit = (lambda c: f"{c * res:.3g} m") if res is not None else (lambda c: f"{c:.3g} cells")
    radius = unit(space.radius_cells)
    for cell, role, label in ((start, "start", labels[0]), (goal, "goal", labels[1])):
        if not space.is_free(cell):
            c = float(space.clearance_cells[cell[1], cell[0]])
            return (f"no path: the {role} {label} is inside an inflated obstacle: it is "
                    f"{unit(c)} from the nearest obstacle, not more than the robot radius "
                    f"{radius}")
    point = CSpace(space.grid, edge_is_wall=space.edge_is_wall)
    widest = bottleneck_clearance(point, start, goal, moves)
    if widest == -math.inf:
        return "no path: start and goal are not connected even for a point robot"
    return (f"no path: every way from start to goal is too narrow for the robot: the widest "
            f"keeps only {unit(widest)} from the obstacles, not more than the robot radius "
            f"{radius}")


def plan_in_space(
    space: CSpace,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    objective: str = "shortest",
    safety_weight: float | None = None,
    inflation_radius: float | None = None,
    cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    world: bool = False,
    algorithm: str = "astar",
    budget: Budget | None = None,
    max_expansions: int | None = None,
    time_limit: float | None = None,
    record: bool = False,
    **options: Any,
) -> RobotPlan:
    """:func:`plan_robot` on a configuration space already built (to reuse it).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((20, 20), bool); occ[8:12, 8:12] = True
    >>> space = CSpace(GridMap.from_occupancy(occ, resolution=0.1), radius=0.2)
    >>> short = plan_in_space(space, (0, 19), (19, 0))
    >>> safe = plan_in_space(space, (0, 19), (19, 0), objective="safest")
    >>> short.metrics.min_clearance_m <= safe.metrics.min_clearance_m
    True
    """
    objective = _check_objective(objective)
    weight = _check_weight(objective, safety_weight)
    grid = space.grid
    moves = MoveModel(
        connectivity=options.get("connectivity", 8),
        diagonal_cost=options.get("diagonal_cost", SQRT2),
        corner_cutting=options.get("corner_cutting", False),
    )
    s, s_xy, s_label = _endpoint(grid, start, "start", world)
    g, g_xy, g_label = _endpoint(grid, goal, "goal", world)
    inflation: float | None = None
    k: float | None = None
    if objective != "shortest":
        require_resolution(grid, f"the {objective} objective (safety costs in metres)")
        inflation, k = check_cost_parameters(space.radius, inflation_radius, cost_scaling_factor)
    common: dict[str, Any] = {
        "objective": objective, "space": space, "safety_weight": weight,
        "inflation_radius": inflation, "cost_scaling_factor": k,
        "start_xy": s_xy, "goal_xy": g_xy,
    }

    def no_path(result: PlanResult | None, planning: GridMap) -> RobotPlan:
        reason = _no_path_reason(space, s, g, (s_label, g_label), moves)
        if result is None:
            result = PlanResult(algorithm, PlanStatus.NO_PATH, s, g, notes=(reason,))
        else:
            object.__setattr__(result, "notes", (*result.notes, reason))
        return RobotPlan(result=result, planning_grid=planning, reason=reason, **common)

    if not (space.is_free(s) and space.is_free(g)):
        from navlab.planners import registry

        registry.get(algorithm)  # a bad name is still an error, not "no path"
        return no_path(None, space.inflated)

    bottleneck_m = None
    if objective == "shortest":
        planning = space.inflated
    else:
        planning = space.safety_grid(weight, inflation_radius=inflation,
                                     cost_scaling_factor=cost_scaling_factor)
    if objective == "safest":
        b = bottleneck_clearance(space, s, g, moves)
        if b == -math.inf:
            return no_path(None, space.inflated)
        bottleneck_m = b * grid.resolution if grid.resolution is not None else None
        narrow = space.clearance_cells < b
        if narrow.any():
            planning = planning.replace(occupancy=planning.occupancy | narrow)

    from navlab.planners.api import plan

    result = plan(planning, s, g, algorithm, budget=budget, max_expansions=max_expansions,
                  time_limit=time_limit, record=record, **options)
    if result.status is PlanStatus.NO_PATH:
        return no_path(result, planning)
    metrics = (path_metrics(result.path, space, corners=touches_corners(moves))
               if result.found else None)
    return RobotPlan(result=result, planning_grid=planning, bottleneck_m=bottleneck_m,
                     metrics=metrics, **common)


def plan_robot(
    grid: GridMap,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    radius: float = 0.0,
    objective: str = "shortest",
    safety_weight: float | None = None,
    inflation_radius: float | None = None,
    cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    edge_is_wall: bool = False,
    world: bool = False,
    algorithm: str = "astar",
    budget: Budget | None = None,
    max_expansions: int | None = None,
    time_limit: float | None = None,
    record: bool = False,
    **options: Any,
) -> RobotPlan:
    """Plan for a round robot of ``radius`` metres under one of the three objectives.

    Parameters
    ----------
    grid : GridMap
        The map (with a resolution for a radius, world coordinates, or the balanced
        and safest objectives).
    start, goal : (x, y)
        Cells, or metres in the world frame with ``world=True`` (each is snapped to
        the cell that contains it; the path runs through cell centres).
    radius : float, default 0
        Robot radius, metres (ROS's inscribed radius).
    objective : {"shortest", "balanced", "safest"}
        See the module notes.
    safety_weight : float, optional
        ``K >= 0`` on the safety cost (default 2 for balanced, 20 for safest; must be
        0 or omitted for shortest).
    inflation_radius, cost_scaling_factor : float
        ROS parameters of the safety cost: metres (default 0.55, or twice the radius
        if larger) and 1/m (default 10).
    edge_is_wall : bool, default False
        Count the map edge as a wall for clearance and inflation.
    world : bool, default False
        ``start`` and ``goal`` are metres.
    algorithm, budget, max_expansions, time_limit, record, **options
        As for :func:`navlab.plan` (``connectivity``, ``diagonal_cost``,
        ``corner_cutting``, ``heuristic``, ``weight``).

    Returns
    -------
    RobotPlan
        The planner's :class:`PlanResult` plus ``path_xy``, ``metrics`` (length,
        minimum and mean clearance, turning, curvature) and, when there is no path,
        ``reason``.

    Raises
    ------
    InvalidOption, StartInvalid, GoalInvalid
        Bad input (see the module notes for what is an error and what is no path).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((30, 30), bool); occ[10:20, 10:20] = True
    >>> grid = GridMap.from_occupancy(occ, resolution=0.1)
    >>> p = plan_robot(grid, (0.25, 0.25), (2.75, 2.75), radius=0.3, world=True,
    ...                objective="safest")
    >>> p.found, p.metrics.min_clearance_m >= 0.3, p.path_xy[0].tolist()
    (True, True, [0.25, 0.25])
    >>> plan_robot(grid, (5, 5), (29, 29), radius=0.8).reason
    'no path: the start 5,5 is inside an inflated obstacle: it is 0.636 m from the ...'
    """
    space = CSpace(grid, radius, edge_is_wall=edge_is_wall)
    return plan_in_space(
        space, start, goal, objective=objective, safety_weight=safety_weight,
        inflation_radius=inflation_radius, cost_scaling_factor=cost_scaling_factor,
        world=world, algorithm=algorithm, budget=budget, max_expansions=max_expansions,
        time_limit=time_limit, record=record, **options,
    )
