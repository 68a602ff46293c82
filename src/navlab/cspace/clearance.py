"""The clearance field: how far each cell is from the nearest obstacle.

A free cell's clearance is the Euclidean distance from its *centre* to the nearest
point of an obstacle cell's *square* (to the obstacle's edge, not to its centre):
exactly how far the robot's centre, standing there, is from the obstacle. Obstacle
cells have clearance 0; a cell beside one has half a cell. So a robot of radius ``r``
whose centre is on a cell of clearance ``> r`` touches no obstacle.

It is computed exactly with :func:`scipy.ndimage.distance_transform_edt` on a lattice
of half cells (``sampling = resolution / 2``): the nearest point of an obstacle square
to a cell centre always has half-cell coordinates, so the distance transform of the
lattice with the obstacle squares filled is the exact distance, with no sampling
error. With ``edge_is_wall=True`` everything outside the map is an obstacle too (a
cell on the border has clearance half a cell); otherwise the edge is not an obstacle,
and a map without obstacles has infinite clearance everywhere.

ROS ``costmap_2d`` measures from cell centre to obstacle cell *centre* instead: its
distances are larger by half a cell along a row or column and by up to
``resolution / sqrt(2)`` diagonally, which lets a robot inflated by its radius overlap
an obstacle's corner by that much. navlab's rule never does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap

__all__ = ["clearance", "clearance_cells", "nearest_obstacle_points", "require_resolution"]


def require_resolution(grid: GridMap, what: str) -> float:
    """The map's resolution, or an :class:`InvalidOption` saying why ``what`` needs one.

    Examples
    --------
    >>> require_resolution(GridMap.from_occupancy([[0]], name="tiny"), "a radius in metres")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: map 'tiny' has no resolution (metres per cell), so ...
    """
    if grid.resolution is None:
        label = f"map {grid.name!r}" if grid.name else "the map"
        raise InvalidOption(
            f"{label} has no resolution (metres per cell), so {what} is undefined"
        )
    return grid.resolution


def _lattice(grid: GridMap, edge_is_wall: bool) -> NDArray[np.bool_]:
    """Obstacle squares on the half-cell lattice.

    Cell ``(x, y)`` is centred at lattice point ``(2y + 1, 2x + 1)`` and its closed
    square covers lattice rows ``2y .. 2y + 2`` and columns ``2x .. 2x + 2``.
    """
    occ = grid.occupancy
    h, w = occ.shape
    lat = np.zeros((2 * h + 1, 2 * w + 1), dtype=bool)
    lat[1::2, 1::2] = occ
    lat = ndimage.binary_dilation(lat, structure=np.ones((3, 3), dtype=bool))
    if edge_is_wall:
        lat[0, :] = lat[-1, :] = lat[:, 0] = lat[:, -1] = True
    return np.asarray(lat, dtype=bool)


def nearest_obstacle_points(
    grid: GridMap, cells: NDArray[np.int64], *, edge_is_wall: bool = False
) -> NDArray[np.float64]:
    """For each cell ``(x, y)``, the nearest point of any obstacle (cell coordinates).

    The point whose distance is the cell's clearance (on the obstacle square's edge,
    or on the map edge with ``edge_is_wall``); ``nan`` when there is no obstacle.

    Examples
    --------
    >>> g = GridMap.from_occupancy([[0, 0, 0, 1]])
    >>> nearest_obstacle_points(g, np.array([[0, 0]])).tolist()
    [[2.5, 0.0]]
    """
    lat = _lattice(grid, edge_is_wall)
    c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if not lat.any():
        return np.full(c.shape, np.nan)
    _, (ri, ci) = ndimage.distance_transform_edt(~lat, return_indices=True)
    r = ri[2 * c[:, 1] + 1, 2 * c[:, 0] + 1]
    q = ci[2 * c[:, 1] + 1, 2 * c[:, 0] + 1]
    return np.stack([q / 2.0 - 0.5, r / 2.0 - 0.5], axis=1)


def clearance_cells(grid: GridMap, *, edge_is_wall: bool = False) -> NDArray[np.float64]:
    """Distance (cells) from each cell centre to the nearest obstacle (its square).

    Parameters
    ----------
    grid : GridMap
        The map (any, with or without a resolution).
    edge_is_wall : bool, default False
        Count everything outside the map as an obstacle.

    Returns
    -------
    ndarray of float64, shape (H, W)
        A new read-only array: 0 on obstacles, ``inf`` everywhere when there is no
        obstacle at all.

    Examples
    --------
    >>> g = GridMap.from_occupancy([[0, 0, 0, 1]])
    >>> clearance_cells(g).tolist()
    [[2.5, 1.5, 0.5, 0.0]]
    >>> clearance_cells(g, edge_is_wall=True).tolist()
    [[0.5, 0.5, 0.5, 0.0]]
    >>> round(float(clearance_cells(GridMap.from_occupancy([[0, 0], [0, 1]]))[0, 0]), 4)
    0.7071
    """
    lat = _lattice(grid, edge_is_wall)
    if not lat.any():
        d = np.full(grid.shape, np.inf)
    else:
        d = np.asarray(ndimage.distance_transform_edt(~lat, sampling=0.5),
                       dtype=np.float64)[1::2, 1::2]
    d = np.array(d, dtype=np.float64, copy=True)
    d.setflags(write=False)
    return d


def clearance(grid: GridMap, *, edge_is_wall: bool = False) -> NDArray[np.float64]:
    """Distance (metres) from each cell centre to the nearest obstacle (its square).

    :func:`clearance_cells` times the resolution (the same as the distance transform
    with ``sampling = resolution / 2`` on the half-cell lattice).

    Raises
    ------
    InvalidOption
        If the map has no resolution.

    Examples
    --------
    >>> g = GridMap.from_occupancy([[0, 0, 1]], resolution=0.05)
    >>> clearance(g).round(6).tolist()
    [[0.075, 0.025, 0.0]]
    """
    res = require_resolution(grid, "a clearance in metres")
    d = clearance_cells(grid, edge_is_wall=edge_is_wall) * res
    d.setflags(write=False)
    return d
