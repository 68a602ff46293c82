"""Inflation of obstacles by a robot radius: the C-space of a round robot."""

from __future__ import annotations

from navlab.core.grid import GridMap
from navlab.cspace.space import CSpace

__all__ = ["inflate"]


def inflate(grid: GridMap, radius: float, *, edge_is_wall: bool = False) -> GridMap:
    """Block every cell where a disc of ``radius`` metres around its centre touches an obstacle.

    Distances are exact (Euclidean distance transform) and measured to the obstacle
    cells' squares (:mod:`navlab.cspace.clearance`). The result is a new map with the
    same resolution, origin and cost layer; the input is not modified.

    Parameters
    ----------
    grid : GridMap
        A map with a resolution (unless ``radius`` is 0).
    radius : float
        Robot radius, metres, ``>= 0``.
    edge_is_wall : bool, default False
        Inflate from the map edge too, as from a wall just outside it.

    Raises
    ------
    InvalidOption
        A negative or non-finite radius, or a positive radius on a map without
        resolution.

    Examples
    --------
    >>> import numpy as np
    >>> g = GridMap.from_occupancy(np.zeros((3, 5), bool), resolution=0.5)
    >>> inflate(g, 0.25, edge_is_wall=True).occupancy.astype(int)
    array([[1, 1, 1, 1, 1],
           [1, 0, 0, 0, 1],
           [1, 1, 1, 1, 1]])
    >>> inflate(g, -1.0)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: radius must be a number >= 0 (metres), got -1.0
    """
    return CSpace(grid, radius, edge_is_wall=edge_is_wall).inflated
