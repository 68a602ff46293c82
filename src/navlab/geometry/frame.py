"""Metres and continuous cell coordinates of one map, shared by the simulator and the robot."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap

__all__ = ["Frame"]


class Frame:
    """Metres <-> continuous cell coordinates for one map (origin yaw 0).

    Cell ``(i, j)`` is centred at ``(i, j)`` in the cell frame (``y`` down the rows);
    in metres, ``x`` runs right and ``y`` up. Headings flip sign between the two.

    Examples
    --------
    >>> g = GridMap.from_occupancy(np.zeros((10, 20), bool), resolution=0.5)
    >>> f = Frame(g)
    >>> f.to_cell((0.25, 0.25)).tolist(), f.to_world((0.0, 9.0)).tolist()
    ([0.0, 9.0], [0.25, 0.25])
    """

    __slots__ = ("height", "ox", "oy", "res", "width")

    def __init__(self, grid: GridMap) -> None:
        if grid.resolution is None:
            raise InvalidOption(
                f"map {grid.name or ''} has no resolution: the simulator works in metres "
                "(give 'resolution' in the scenario)".replace("  ", " "))
        if grid.origin[2] != 0.0:
            raise InvalidOption(
                f"map origin yaw {grid.origin[2]} is not 0: the simulator needs an "
                "axis-aligned map")
        self.res = float(grid.resolution)
        self.ox, self.oy = grid.origin[0], grid.origin[1]
        self.height, self.width = grid.height, grid.width

    def to_cell(self, xy: ArrayLike) -> NDArray[np.float64]:
        """World points (m) as continuous cell coordinates."""
        p = np.asarray(xy, dtype=np.float64)
        return np.stack([(p[..., 0] - self.ox) / self.res - 0.5,
                         self.height - (p[..., 1] - self.oy) / self.res - 0.5], axis=-1)

    def to_world(self, pt: ArrayLike) -> NDArray[np.float64]:
        """Continuous cell coordinates as world points (m)."""
        p = np.asarray(pt, dtype=np.float64)
        return np.stack([self.ox + (p[..., 0] + 0.5) * self.res,
                         self.oy + (self.height - p[..., 1] - 0.5) * self.res], axis=-1)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """The cell ``(x, y)`` containing a world point (may lie off the map)."""
        return (math.floor((x - self.ox) / self.res),
                int(self.height - 1 - math.floor((y - self.oy) / self.res)))

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` of the map, metres."""
        return (self.ox, self.ox + self.width * self.res,
                self.oy, self.oy + self.height * self.res)
