"""A path a robot can drive: the post-processing steps in order, each measured.

:func:`postprocess` runs the steps asked for, always in this order, on the C-space of
a :class:`~navlab.cspace.CSpace` (every step keeps the path collision-free there):

1. ``shortcut``: the fewest waypoints with line of sight (:func:`~navlab.path.simplify.shortcut`);
2. ``rdp``: Ramer-Douglas-Peucker within a tolerance (:func:`~navlab.path.simplify.rdp`);
3. ``smooth``: gradient smoothing (:func:`~navlab.path.smooth.smooth`);
4. ``thin``: a minimum waypoint spacing (:func:`~navlab.path.simplify.thin`).

Each step reports the path's :class:`~navlab.path.metrics.PathMetrics` (length,
clearance, turning, curvature) before and after.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.geometry.collision import as_points
from navlab.path.metrics import PathMetrics, path_metrics
from navlab.path.simplify import rdp, shortcut, thin
from navlab.path.smooth import smooth as smooth_path

if TYPE_CHECKING:  # pragma: no cover
    from navlab.cspace.space import CSpace

__all__ = ["ProcessStep", "ProcessedPath", "postprocess"]


@dataclass(frozen=True)
class ProcessStep:
    """One post-processing step and its effect.

    Attributes
    ----------
    name : str
        ``shortcut``, ``rdp``, ``smooth`` or ``thin``.
    parameters : dict
        What it was given (metres where it has units).
    before, after : PathMetrics
    """

    name: str
    parameters: dict[str, Any]
    before: PathMetrics
    after: PathMetrics

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {"step": self.name, "parameters": dict(self.parameters),
                "before": self.before.to_dict(), "after": self.after.to_dict()}


@dataclass(frozen=True, eq=False)
class ProcessedPath:
    """The result of :func:`postprocess`.

    Attributes
    ----------
    points : ndarray of float64, shape (n, 2)
        The final waypoints, continuous cell coordinates.
    points_xy : ndarray of float64, shape (n, 2), or None
        The same in metres (``None`` without a resolution).
    steps : tuple of ProcessStep
    metrics : PathMetrics
        Of the final waypoints.
    """

    points: NDArray[np.float64]
    points_xy: NDArray[np.float64] | None
    steps: tuple[ProcessStep, ...] = field(default=())
    metrics: PathMetrics | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``waypoints_xy`` (or ``waypoints`` in cells), ``steps``, ``metrics``."""
        d: dict[str, Any] = {"waypoints": np.round(self.points, 9).tolist()}
        if self.points_xy is not None:
            d["waypoints_xy"] = np.round(self.points_xy, 9).tolist()
        d["steps"] = [s.to_dict() for s in self.steps]
        d["metrics"] = None if self.metrics is None else self.metrics.to_dict()
        return d


def _metres_to_cells(space: CSpace, value: float, what: str) -> float:
    from navlab.cspace.clearance import require_resolution

    res = require_resolution(space.grid, f"{what} in metres")
    v = float(value)
    if not (np.isfinite(v) and v >= 0):
        raise InvalidOption(f"{what} must be a number >= 0 (metres), got {value!r}")
    return v / res


def postprocess(
    points: ArrayLike,
    space: CSpace,
    *,
    shortcut_path: bool = False,
    rdp_tolerance_m: float | None = None,
    smooth: bool = False,
    min_spacing_m: float | None = None,
    corners: bool = True,
    smooth_options: dict[str, Any] | None = None,
    grid: GridMap | None = None,
) -> ProcessedPath:
    """Simplify, smooth and thin a path in the free C-space of ``space``.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        A collision-free path in ``space`` (a planner's path of cells works as it is).
    space : CSpace
        The map and robot radius.
    shortcut_path : bool
        Run the line-of-sight shortcut.
    rdp_tolerance_m : float, optional
        Run RDP with this tolerance (metres).
    smooth : bool
        Run the gradient smoother (``smooth_options`` go to
        :func:`navlab.path.smooth.smooth`; with ``min_spacing_m`` its ``max_step``
        defaults to half that spacing).
    min_spacing_m : float, optional
        Thin the waypoints to this spacing (metres).
    corners : bool, default True
        Traversal rule (``False`` for corner-cutting paths).
    grid : GridMap, optional
        The map the steps keep the path in: default ``space.inflated``; give the
        planner's map (:attr:`navlab.cspace.RobotPlan.planning_grid`) to keep the
        objective too (its blocked cells, and its cost layer for the simplifiers).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab.core.grid import GridMap
    >>> from navlab.cspace import CSpace
    >>> from navlab.planners.objectives import plan_robot
    >>> occ = np.zeros((20, 20), bool); occ[5:15, 8:12] = True
    >>> plan = plan_robot(GridMap.from_occupancy(occ, resolution=0.1), (0, 10), (19, 10),
    ...                   radius=0.2)
    >>> out = postprocess(plan.result.path, plan.space, shortcut_path=True, smooth=True,
    ...                   min_spacing_m=0.3, grid=plan.planning_grid)
    >>> [s.name for s in out.steps], out.metrics.collision_free
    (['shortcut', 'smooth', 'thin'], True)
    >>> out.metrics.waypoints < len(plan.result.path)
    True
    """
    p = as_points(points)
    blocked = space.inflated if grid is None else grid
    steps: list[ProcessStep] = []
    current = path_metrics(p, space, corners=corners)
    tol_cells = (None if rdp_tolerance_m is None
                 else _metres_to_cells(space, rdp_tolerance_m, "the RDP tolerance"))
    spacing_cells = (None if min_spacing_m is None
                     else _metres_to_cells(space, min_spacing_m, "the minimum spacing"))

    def record(name: str, params: dict[str, Any], new: NDArray[np.float64]) -> None:
        nonlocal p, current
        after = path_metrics(new, space, corners=corners)
        steps.append(ProcessStep(name, params, current, after))
        p, current = new, after

    if shortcut_path:
        record("shortcut", {}, shortcut(p, blocked, corners=corners))
    if tol_cells is not None:
        record("rdp", {"tolerance_m": rdp_tolerance_m}, rdp(p, tol_cells, blocked,
                                                             corners=corners))
    if smooth:
        opts = dict(smooth_options or {})
        if spacing_cells is not None:
            # Smooth at about half the final spacing, so thinning has points to choose
            # from without the dense sampling that hugs every corner.
            opts.setdefault("max_step", max(1.0, spacing_cells / 2))
        record("smooth", opts, smooth_path(p, blocked, corners=corners, **opts))
    if spacing_cells is not None:
        record("thin", {"min_spacing_m": min_spacing_m}, thin(p, spacing_cells, blocked,
                                                              corners=corners))
    xy = space.grid.cell_to_world(p) if space.grid.resolution is not None and len(p) else None
    return ProcessedPath(points=p, points_xy=xy, steps=tuple(steps), metrics=current)
