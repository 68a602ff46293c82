"""The configuration space of a round robot on a grid map, computed once.

A :class:`CSpace` holds what every C-space question needs, derived from one distance
transform: the clearance field, the inflated map (the cells where the robot's centre
may be), the ROS-style safety costs, and the map the planners search for a given
safety weight. It never changes; each derived map is a new
:class:`~navlab.core.grid.GridMap`.

Inflation rule: a free cell is blocked in C-space when the robot's disc, centred on
the cell's centre, touches an obstacle cell's square: ``clearance <= radius`` (with a
``1e-9``-cell tolerance, so a radius of exactly 2.5 cells inflates the same whatever
the rounding of ``2.5 * 0.05``). Because clearance is measured to the obstacle's edge,
a grid path through free C-space (no corner cutting) keeps the whole disc off every
obstacle, between the cell centres too.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace.clearance import clearance_cells, require_resolution
from navlab.cspace.costmap import (
    DEFAULT_COST_SCALING_FACTOR,
    check_cost_parameters,
    check_radius,
    normalised_safety_cost,
    ros_cost,
)
from navlab.geometry.collision import first_collision

__all__ = ["CSpace", "costmap_2d"]

_TOL = 1e-9


def _readonly(a: NDArray[np.generic]) -> NDArray[np.generic]:
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


class CSpace:
    """A map as seen by a round robot of a given radius.

    Parameters
    ----------
    grid : GridMap
        The map. It needs a resolution unless ``radius`` is 0.
    radius : float, default 0
        Robot radius, metres (ROS's inscribed radius). ``>= 0``.
    edge_is_wall : bool, default False
        Count the map edge as a wall: cells near it get a small clearance and are
        inflated like cells near an obstacle. (Paths never leave the map either way.)

    Attributes
    ----------
    grid : GridMap
        The map as given.
    radius : float
        Metres.
    radius_cells : float
        The radius in cells.
    edge_is_wall : bool
    clearance_cells : ndarray of float64, shape (H, W)
        Distance (cells) from each cell centre to the nearest obstacle; read-only.
    inflated : GridMap
        The map with every cell within the radius of an obstacle blocked: where the
        robot's centre may be (same resolution, origin and cost layer).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((5, 7), bool); occ[2, 3] = True
    >>> cs = CSpace(GridMap.from_occupancy(occ, resolution=0.1), radius=0.1)
    >>> cs.inflated.occupancy.astype(int)
    array([[0, 0, 0, 0, 0, 0, 0],
           [0, 0, 1, 1, 1, 0, 0],
           [0, 0, 1, 1, 1, 0, 0],
           [0, 0, 1, 1, 1, 0, 0],
           [0, 0, 0, 0, 0, 0, 0]])
    >>> round(float(cs.clearance_m[2, 5]), 6)
    0.15
    """

    __slots__ = ("clearance_cells", "edge_is_wall", "grid", "inflated", "radius", "radius_cells")

    grid: GridMap
    radius: float
    radius_cells: float
    edge_is_wall: bool
    clearance_cells: NDArray[np.float64]
    inflated: GridMap

    def __init__(self, grid: GridMap, radius: float = 0.0, *, edge_is_wall: bool = False):
        if not isinstance(grid, GridMap):
            raise InvalidOption(f"CSpace needs a GridMap, got {type(grid).__name__}")
        r = check_radius(radius)
        if r > 0:
            res = require_resolution(grid, f"a robot radius of {radius:g} m")
            r_cells = r / res
        else:
            r_cells = 0.0
        self.grid = grid
        self.radius = r
        self.radius_cells = r_cells
        self.edge_is_wall = bool(edge_is_wall)
        self.clearance_cells = clearance_cells(grid, edge_is_wall=self.edge_is_wall)
        blocked = grid.occupancy | (self.clearance_cells <= r_cells + _TOL)
        label = f"{grid.name} inflated {r:g} m" if grid.name else f"inflated {r:g} m"
        self.inflated = grid.replace(occupancy=blocked, name=label)

    def __repr__(self) -> str:
        edge = ", edge is a wall" if self.edge_is_wall else ""
        return f"CSpace({self.grid!r}, radius={self.radius:g} m{edge})"

    # ------------------------------------------------------------------ fields
    @property
    def resolution(self) -> float | None:
        """Metres per cell (``None`` for a map without a scale)."""
        return self.grid.resolution

    @property
    def clearance_m(self) -> NDArray[np.float64]:
        """Distance (metres) from each cell centre to the nearest obstacle; a new array."""
        res = require_resolution(self.grid, "a clearance in metres")
        return self.clearance_cells * res

    @property
    def free(self) -> NDArray[np.bool_]:
        """``True`` where the robot's centre may be (a new array)."""
        return ~self.inflated.occupancy

    def is_free(self, cell: ArrayLike) -> bool:
        """Whether the robot's centre may be at cell ``(x, y)``."""
        return self.inflated.is_free(tuple(int(v) for v in np.asarray(cell).ravel()))

    def path_free(self, points: ArrayLike) -> bool:
        """Whether a polyline (continuous cell coordinates) stays in free C-space.

        Checked exactly with the closed-supercover traversal
        (:mod:`navlab.geometry.raycast`): no segment may even touch an inflated cell.
        """
        return first_collision(self.inflated, points) < 0

    # ------------------------------------------------------------------ costs
    def _cost_inputs(
        self, inflation_radius: float | None, cost_scaling_factor: float
    ) -> tuple[NDArray[np.float64], float, float, float]:
        res = require_resolution(self.grid, "a safety cost in metres")
        inflation, k = check_cost_parameters(self.radius, inflation_radius, cost_scaling_factor)
        return self.clearance_cells * res, inflation, k, res

    def costmap_2d(
        self,
        *,
        inflation_radius: float | None = None,
        cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    ) -> NDArray[np.uint8]:
        """The ROS ``costmap_2d`` inflation layer (uint8, ``[row, col]``).

        See :mod:`navlab.cspace.costmap` for the bands; ``inflation_radius`` defaults
        to 0.55 m (or twice the radius if larger).
        """
        d, inflation, k, res = self._cost_inputs(inflation_radius, cost_scaling_factor)
        return ros_cost(d, self.radius, inflation, k, res)

    def safety_cost(
        self,
        *,
        inflation_radius: float | None = None,
        cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    ) -> NDArray[np.float64]:
        """The normalised safety cost in ``[0, 1]`` per cell (1 where inflated)."""
        d, inflation, k, res = self._cost_inputs(inflation_radius, cost_scaling_factor)
        s = normalised_safety_cost(d, self.radius, inflation, k, res)
        return np.where(self.inflated.occupancy, 1.0, s)

    def safety_grid(
        self,
        safety_weight: float,
        *,
        inflation_radius: float | None = None,
        cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    ) -> GridMap:
        """The map a planner searches to minimise length plus weighted safety cost.

        Parameters
        ----------
        safety_weight : float
            ``K >= 0``: a free cell costs ``base + K * s`` with ``s`` the normalised
            safety cost and ``base`` the map's own cost (1 without a cost layer). A
            move of length ``d`` between cells ``a`` and ``b`` then costs
            ``d * (cost[a] + cost[b]) / 2``: path length plus ``K`` times the safety
            cost integrated along it.
        inflation_radius, cost_scaling_factor : float
            ROS parameters (metres, 1/m).

        Returns
        -------
        GridMap
            Blocked where inflated; ``cost >= 1`` on free cells.

        Examples
        --------
        >>> import numpy as np
        >>> g = GridMap.from_occupancy([[0, 0, 0, 0, 1]], resolution=0.1)
        >>> CSpace(g, 0.1).safety_grid(2.0, inflation_radius=0.3).cost.round(3).tolist()
        [[1.0, 1.446, 2.213, inf, inf]]
        """
        w = float(safety_weight)
        if isinstance(safety_weight, bool) or not (math.isfinite(w) and w >= 0):
            raise InvalidOption(f"safety_weight must be a number >= 0, got {safety_weight!r}")
        s = self.safety_cost(inflation_radius=inflation_radius,
                             cost_scaling_factor=cost_scaling_factor)
        base = np.ones(self.grid.shape) if self.grid.cost is None else self.grid.cost
        cost = np.where(self.inflated.occupancy, np.inf, base + w * s)
        return self.inflated.replace(cost=cost)


def costmap_2d(
    grid: GridMap,
    inscribed_radius: float,
    *,
    inflation_radius: float | None = None,
    cost_scaling_factor: float = DEFAULT_COST_SCALING_FACTOR,
    edge_is_wall: bool = False,
) -> NDArray[np.uint8]:
    """The ROS ``costmap_2d`` inflation layer of a map, as an ``[row, col]`` uint8 array.

    Parameters
    ----------
    grid : GridMap
        A map with a resolution.
    inscribed_radius : float
        Robot radius, metres.
    inflation_radius : float, optional
        Metres; default 0.55 (ROS), or twice the inscribed radius if that is larger.
    cost_scaling_factor : float, default 10
        Decay rate, 1/m.
    edge_is_wall : bool, default False
        Whether the map edge counts as an obstacle.

    Examples
    --------
    >>> g = GridMap.from_occupancy([[0, 0, 0, 0, 1]], resolution=0.1)
    >>> costmap_2d(g, 0.1, inflation_radius=0.3).tolist()
    [[0, 56, 152, 253, 254]]
    """
    return CSpace(grid, inscribed_radius, edge_is_wall=edge_is_wall).costmap_2d(
        inflation_radius=inflation_radius, cost_scaling_factor=cost_scaling_factor
    )
