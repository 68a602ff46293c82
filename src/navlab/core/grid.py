"""The occupancy grid that every planner, format and tool in navlab shares.

Conventions (one set, everywhere):

* Arrays are indexed ``[row, col]``; public cells are ``(x, y) = (col, row)``,
  0-based, with ``(0, 0)`` the top-left cell, as in MovingAI files.
* ``occupancy`` is a boolean array, ``True`` = blocked.
* ``cost`` is an optional per-cell traversal cost, ``>= 1`` on free cells. A move
  between neighbouring cells ``a`` and ``b`` of step length ``d`` (1 straight, the
  diagonal cost diagonally) costs ``d * (cost[a] + cost[b]) / 2``; without a cost
  layer it costs ``d``. Costs of at least 1 keep every distance heuristic admissible.
* World coordinates are metres, ``y`` up, as in ROS ``map_server``: ``origin`` is the
  pose ``(x, y, yaw)`` of the lower-left corner of the lower-left cell, so the top
  image row is the largest world ``y``. Only the map converts between cells and
  metres (:meth:`GridMap.cell_to_world`, :meth:`GridMap.world_to_cell`).

A ``GridMap`` never changes: its arrays are read-only copies, and every derived layer
is a new object. That is what lets planners cache per-map search structures safely.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption

__all__ = ["Cell", "GridMap"]

Cell = tuple[int, int]


def _readonly(a: NDArray[Any]) -> NDArray[Any]:
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


class GridMap:
    """An immutable 2D occupancy grid with optional costs, resolution and origin.

    Parameters
    ----------
    occupancy : array_like of bool, shape (H, W)
        ``True`` where a cell is blocked, indexed ``[row, col]``.
    cost : array_like of float, shape (H, W), optional
        Traversal cost per cell, ``>= 1`` (and finite) on every free cell.
    resolution : float, optional
        Metres per cell. ``None`` for maps without a scale (MovingAI, ASCII).
    origin : (float, float, float), optional
        World pose ``(x, y, yaw)`` of the lower-left corner of the map, metres and
        radians. Default ``(0, 0, 0)``.
    unknown : array_like of bool, shape (H, W), optional
        Cells whose state the source did not know (ROS ``-1``); kept for pictures
        and round trips. How they were resolved is already in ``occupancy``.
    name : str, optional
        A label for tables and plots (a file stem, a scenario name).

    Examples
    --------
    >>> import numpy as np
    >>> occ = np.zeros((3, 4), dtype=bool)
    >>> occ[1, 2] = True                        # row 1, column 2
    >>> grid = GridMap.from_occupancy(occ)
    >>> grid.width, grid.height
    (4, 3)
    >>> grid.is_free((2, 1))                    # cell (x=2, y=1) is that obstacle
    False
    >>> grid.occupancy.flags.writeable
    False
    """

    __slots__ = ("_cache", "cost", "name", "occupancy", "origin", "resolution", "unknown")

    occupancy: NDArray[np.bool_]
    cost: NDArray[np.float64] | None
    unknown: NDArray[np.bool_] | None
    resolution: float | None
    origin: tuple[float, float, float]
    name: str

    def __init__(
        self,
        occupancy: ArrayLike,
        cost: ArrayLike | None = None,
        *,
        resolution: float | None = None,
        origin: Iterable[float] = (0.0, 0.0, 0.0),
        unknown: ArrayLike | None = None,
        name: str = "",
    ) -> None:
        occ = np.asarray(occupancy)
        if occ.ndim != 2 or occ.shape[0] == 0 or occ.shape[1] == 0:
            raise InvalidOption(f"occupancy must be a non-empty 2D array, got shape {occ.shape}")
        if occ.dtype != np.bool_:
            if not np.issubdtype(occ.dtype, np.number):
                raise InvalidOption(f"occupancy must be boolean or numeric, got dtype {occ.dtype}")
            occ = occ != 0
        self.occupancy = _readonly(occ)
        if cost is not None:
            c = np.asarray(cost, dtype=np.float64)
            if c.shape != occ.shape:
                raise InvalidOption(f"cost has shape {c.shape}, occupancy {occ.shape}")
            free = ~occ
            bad = free & ~(np.isfinite(c) & (c >= 1.0))
            if bad.any():
                r, col = np.argwhere(bad)[0]
                raise InvalidOption(
                    f"cost must be finite and >= 1 on free cells; cell {col},{r} has {c[r, col]}"
                )
            c = np.where(free, c, np.inf)
            self.cost = _readonly(c)
        else:
            self.cost = None
        if unknown is not None:
            u = np.asarray(unknown, dtype=bool)
            if u.shape != occ.shape:
                raise InvalidOption(f"unknown has shape {u.shape}, occupancy {occ.shape}")
            self.unknown = _readonly(u)
        else:
            self.unknown = None
        if resolution is not None:
            resolution = float(resolution)
            if not (math.isfinite(resolution) and resolution > 0):
                raise InvalidOption(f"resolution must be a positive number, got {resolution}")
        self.resolution = resolution
        o = tuple(float(v) for v in origin)
        if len(o) == 2:
            o = (o[0], o[1], 0.0)
        if len(o) != 3 or not all(math.isfinite(v) for v in o):
            raise InvalidOption(f"origin must be (x, y) or (x, y, yaw), got {tuple(origin)}")
        self.origin = (o[0], o[1], o[2])
        self.name = str(name)
        self._cache: dict[Any, Any] = {}

    # ------------------------------------------------------------------ builders
    @classmethod
    def from_occupancy(cls, occupancy: ArrayLike, **kwargs: Any) -> GridMap:
        """Build a map from a boolean array indexed ``[row, col]``, ``True`` = obstacle.

        Keyword arguments are those of :class:`GridMap` (``cost``, ``resolution``,
        ``origin``, ``unknown``, ``name``).

        Examples
        --------
        >>> GridMap.from_occupancy([[0, 1], [0, 0]]).occupancy.tolist()
        [[False, True], [False, False]]
        """
        return cls(occupancy, **kwargs)

    def replace(self, **changes: Any) -> GridMap:
        """Return a new map with some fields changed (the arrays are shared, read-only).

        Examples
        --------
        >>> g = GridMap.from_occupancy([[0, 0]]).replace(resolution=0.05)
        >>> g.resolution
        0.05
        """
        fields: dict[str, Any] = {
            "occupancy": self.occupancy,
            "cost": self.cost,
            "resolution": self.resolution,
            "origin": self.origin,
            "unknown": self.unknown,
            "name": self.name,
        }
        unknown_fields = set(changes) - set(fields)
        if unknown_fields:
            raise TypeError(f"GridMap has no field(s) {sorted(unknown_fields)}")
        fields.update(changes)
        occ = fields.pop("occupancy")
        return GridMap(occ, **fields)

    # ------------------------------------------------------------------ pickling
    def __getstate__(self) -> dict[str, Any]:
        # The derived-layer cache (search graphs, their locks and buffers) is not
        # data: it is dropped, so a map that has been searched still pickles (Dask
        # and process pools move maps between processes) and is rebuilt on use.
        return {k: getattr(self, k) for k in self.__slots__ if k != "_cache"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        for key, value in state.items():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)  # unpickled arrays come back writeable
            setattr(self, key, value)
        self._cache = {}

    # ---------------------------------------------------------------- properties
    @property
    def height(self) -> int:
        """Number of rows."""
        return int(self.occupancy.shape[0])

    @property
    def width(self) -> int:
        """Number of columns."""
        return int(self.occupancy.shape[1])

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)``, the array shape."""
        return (self.height, self.width)

    @property
    def free(self) -> NDArray[np.bool_]:
        """Boolean array, ``True`` where a cell is free (a new array)."""
        return ~self.occupancy

    @property
    def has_cost(self) -> bool:
        """Whether the map carries a per-cell cost layer."""
        return self.cost is not None

    def __repr__(self) -> str:
        extra = []
        if self.name:
            extra.append(f"name={self.name!r}")
        if self.resolution is not None:
            extra.append(f"resolution={self.resolution:g}")
        if self.cost is not None:
            extra.append("cost")
        blocked = int(self.occupancy.sum())
        tail = (", " + ", ".join(extra)) if extra else ""
        return f"GridMap({self.width}x{self.height}, {blocked} blocked{tail})"

    # ------------------------------------------------------------------- queries
    def in_bounds(self, cell: Iterable[int]) -> bool:
        """Whether cell ``(x, y)`` lies on the map."""
        x, y = cell
        return 0 <= x < self.width and 0 <= y < self.height

    def is_free(self, cell: Iterable[int]) -> bool:
        """Whether cell ``(x, y)`` lies on the map and is not blocked."""
        x, y = (int(v) for v in cell)
        return self.in_bounds((x, y)) and not bool(self.occupancy[y, x])

    def cell_cost(self, cell: Iterable[int]) -> float:
        """Traversal cost of a free cell (1 without a cost layer, inf if blocked)."""
        x, y = (int(v) for v in cell)
        if self.occupancy[y, x]:
            return math.inf
        return 1.0 if self.cost is None else float(self.cost[y, x])

    # -------------------------------------------------------------- cell <-> world
    def _require_resolution(self) -> float:
        if self.resolution is None:
            label = f" {self.name!r}" if self.name else ""
            raise InvalidOption(
                f"map{label} has no resolution, so world coordinates (metres) are undefined"
            )
        return self.resolution

    def cell_to_world(self, cells: ArrayLike) -> NDArray[np.float64]:
        """World coordinates (metres) of cell centres.

        Parameters
        ----------
        cells : array_like, shape (2,) or (N, 2)
            Cells as ``(x, y)``.

        Returns
        -------
        ndarray of float, same shape
            ``(x, y)`` in metres.

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 20), bool), resolution=0.5,
        ...                            origin=(-1.0, 2.0, 0.0))
        >>> g.cell_to_world((0, 9)).tolist()       # bottom-left cell
        [-0.75, 2.25]
        """
        res = self._require_resolution()
        c = np.asarray(cells, dtype=np.float64)
        col = c[..., 0] + 0.5
        row_up = self.height - c[..., 1] - 0.5
        lx, ly = col * res, row_up * res
        ox, oy, yaw = self.origin
        if yaw:
            cs, sn = math.cos(yaw), math.sin(yaw)
            lx, ly = cs * lx - sn * ly, sn * lx + cs * ly
        return np.stack([ox + lx, oy + ly], axis=-1)

    def _world_to_map_frame(
        self, xy: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World points in the map frame (origin undone, yaw undone), in cells."""
        res = self._require_resolution()
        p = np.asarray(xy, dtype=np.float64)
        ox, oy, yaw = self.origin
        lx, ly = p[..., 0] - ox, p[..., 1] - oy
        if yaw:
            cs, sn = math.cos(yaw), math.sin(yaw)
            lx, ly = cs * lx + sn * ly, -sn * lx + cs * ly
        return lx / res, ly / res

    def world_to_cell(self, xy: ArrayLike) -> NDArray[np.int64]:
        """The cells ``(x, y)`` that contain world points (metres); may lie off the map.

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 20), bool), resolution=0.5)
        >>> g.world_to_cell((0.1, 0.1)).tolist()     # near the origin: bottom-left cell
        [0, 9]
        >>> g.world_to_cell(g.cell_to_world((7, 3))).tolist()
        [7, 3]
        """
        lx, ly = self._world_to_map_frame(xy)
        col = np.floor(lx)
        row = self.height - 1 - np.floor(ly)
        return np.stack([col, row], axis=-1).astype(np.int64)

    def world_to_point(self, xy: ArrayLike) -> NDArray[np.float64]:
        """World points (metres) as continuous cell coordinates (no rounding).

        Cell ``(i, j)`` is centred at ``(i, j)``, so ``world_to_cell`` is this rounded
        to the nearest integers; :meth:`cell_to_world` is its inverse and accepts such
        points too.

        Examples
        --------
        >>> g = GridMap.from_occupancy(np.zeros((10, 20), bool), resolution=0.5)
        >>> g.world_to_point((0.25, 0.25)).tolist()      # the bottom-left cell's centre
        [0.0, 9.0]
        >>> g.cell_to_world(g.world_to_point((3.1, 1.2))).round(9).tolist()
        [3.1, 1.2]
        """
        lx, ly = self._world_to_map_frame(xy)
        return np.stack([lx - 0.5, self.height - ly - 0.5], axis=-1)
