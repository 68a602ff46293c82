"""A planning query: the map, the endpoints, and the move model that defines cost."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from navlab.core.errors import GoalInvalid, InvalidOption, StartInvalid
from navlab.core.grid import GridMap

__all__ = ["SQRT2", "MoveModel", "Problem"]

SQRT2 = math.sqrt(2.0)


@dataclass(frozen=True)
class MoveModel:
    """Which moves exist on the grid and what a step costs.

    Parameters
    ----------
    connectivity : {4, 8}
        4: straight moves only; 8: straight and diagonal.
    diagonal_cost : float
        Length of a diagonal step, ``>= 1``: ``sqrt(2)`` (default, geometric) or 1
        (textbook grids where every move costs 1). Straight steps cost 1.
    corner_cutting : bool
        With ``False`` (default, MovingAI convention) a diagonal move needs both
        orthogonal neighbours free; with ``True`` any diagonal move into a free cell
        is allowed, even between two diagonal obstacles.

    Examples
    --------
    >>> MoveModel().describe()
    '8-connected, diagonal 1.41421, no corner cutting'
    >>> MoveModel(connectivity=6)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: connectivity must be 4 or 8, got 6
    """

    connectivity: int = 8
    diagonal_cost: float = SQRT2
    corner_cutting: bool = False

    def __post_init__(self) -> None:
        if isinstance(self.connectivity, bool) or self.connectivity not in (4, 8):
            raise InvalidOption(f"connectivity must be 4 or 8, got {self.connectivity}")
        d = self.diagonal_cost
        if isinstance(d, bool) or not isinstance(d, int | float) or not math.isfinite(d) or d < 1:
            raise InvalidOption(f"diagonal_cost must be a finite number >= 1, got {d}")
        object.__setattr__(self, "diagonal_cost", float(d))
        object.__setattr__(self, "corner_cutting", bool(self.corner_cutting))

    @property
    def uniform_steps(self) -> bool:
        """Whether every legal move has the same length (BFS is then optimal)."""
        return self.connectivity == 4 or self.diagonal_cost == 1.0

    def describe(self) -> str:
        """A short human description."""
        if self.connectivity == 4:
            return "4-connected"
        cut = "corner cutting" if self.corner_cutting else "no corner cutting"
        return f"8-connected, diagonal {self.diagonal_cost:g}, {cut}"


def _as_cell(value: Sequence[int], role: str) -> tuple[int, int]:
    if type(value) is tuple and len(value) == 2 and type(value[0]) is int \
            and type(value[1]) is int:
        return value  # already a cell (the common case)
    xi: int | None = None
    yi: int | None = None
    try:
        x, y = value
        xi, yi = int(x), int(y)
    except (TypeError, ValueError):
        pass
    if xi is None or yi is None or xi != x or yi != y:
        raise InvalidOption(f"{role} must be a cell (x, y) of two integers, got {value!r}")
    return (xi, yi)


@dataclass(frozen=True, eq=False)
class Problem:
    """One query: go from ``start`` to ``goal`` on ``grid`` under ``moves``.

    Construction validates the endpoints: outside the map or on an obstacle is a
    :class:`~navlab.core.errors.StartInvalid` / :class:`~navlab.core.errors.GoalInvalid`.

    Examples
    --------
    >>> import numpy as np
    >>> grid = GridMap.from_occupancy(np.eye(3, dtype=bool))
    >>> Problem(grid, (1, 0), (0, 1)).start
    (1, 0)
    >>> Problem(grid, (0, 0), (2, 0))
    Traceback (most recent call last):
    ...
    navlab.core.errors.StartInvalid: start 0,0 is on an obstacle
    """

    grid: GridMap
    start: tuple[int, int]
    goal: tuple[int, int]
    moves: MoveModel = MoveModel()

    def __post_init__(self) -> None:
        s = _as_cell(self.start, "start")
        g = _as_cell(self.goal, "goal")
        object.__setattr__(self, "start", s)
        object.__setattr__(self, "goal", g)
        occ = self.grid.occupancy
        h, w = occ.shape
        for cell, err in ((s, StartInvalid), (g, GoalInvalid)):
            x, y = cell
            if 0 <= x < w and 0 <= y < h and not occ[y, x]:
                continue  # the common case, checked without method calls
            if not self.grid.in_bounds(cell):
                raise err(
                    cell,
                    f"is outside the {self.grid.width}x{self.grid.height} map "
                    f"(x in 0..{self.grid.width - 1}, y in 0..{self.grid.height - 1})",
                )
            if not self.grid.is_free(cell):
                raise err(cell, "is on an obstacle")
