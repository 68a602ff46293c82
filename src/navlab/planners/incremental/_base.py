"""The state that every re-planner keeps: its own copy of the map, changed cell by cell.

A :class:`Replanner` is bound to one map, start and goal. Its map is mutable (the
``GridMap`` it started from never changes): :meth:`Replanner.update` blocks, frees or
re-costs cells, :meth:`Replanner.move_to` moves the robot (the start), and
:meth:`Replanner.replan` answers on the map as it now is with the common
:class:`~navlab.core.result.PlanResult`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.problem import SQRT2, MoveModel, Problem
from navlab.core.result import PlanResult, PlanStatus
from navlab.planners.graph import _core
from navlab.planners.graph._common import drive
from navlab.planners.graph.heuristics import diag_coefficient, heuristic_code, resolve_heuristic
from navlab.planners.graph.space import move_masks
from navlab.planners.incremental import _kernels as K
from navlab.planners.timing import Stopwatch

__all__ = ["LifelongSearch", "Replanner"]

_UNBOUNDED = Budget()
_NO_ORDER = np.empty(0, dtype=np.int32)
_UNCHANGED = np.full(1, 2, dtype=np.uint8)  # stage_changes: keep the cell's free state
_BLOCKED = np.ones(1, dtype=np.uint8)
_FREED = np.zeros(1, dtype=np.uint8)
_NO_COST = np.full(1, np.nan)  # stage_changes: keep the cell's cost


def _moves(moves: MoveModel | None, options: dict[str, Any]) -> MoveModel:
    if moves is not None:
        if options:
            raise InvalidOption("give either moves= or the move options, not both")
        return moves
    unknown = sorted(set(options) - {"connectivity", "diagonal_cost", "corner_cutting"})
    if unknown:
        raise InvalidOption(f"unknown option(s) {', '.join(unknown)}; re-planners take "
                            "connectivity, diagonal_cost, corner_cutting")
    return MoveModel(
        connectivity=options.get("connectivity", 8),
        diagonal_cost=options.get("diagonal_cost", SQRT2),
        corner_cutting=options.get("corner_cutting", False),
    )


class Replanner:
    """A planner bound to a map that changes: the map state and the shared checks.

    Parameters
    ----------
    grid : GridMap
        The map at the start (copied; later changes go through :meth:`update`).
    start, goal : (int, int)
        Cells ``(x, y)``, free on ``grid``.
    moves : MoveModel, optional
        Or give ``connectivity``, ``diagonal_cost``, ``corner_cutting``.
    """

    #: registry name reported in results
    algorithm = "replanner"

    def __init__(self, grid: GridMap, start: Sequence[int], goal: Sequence[int],
                 moves: MoveModel | None = None, **move_options: Any):
        self.moves = _moves(moves, dict(move_options))
        problem = Problem(grid, start, goal, self.moves)  # type: ignore[arg-type]
        self._grid0 = grid
        h, w = grid.shape
        self.height, self.width = h, w
        self.hp, self.wp = h + 2, w + 2
        self.n = self.hp * self.wp
        free = np.zeros((self.hp, self.wp), dtype=bool)
        free[1:-1, 1:-1] = ~grid.occupancy
        self.free = free.astype(np.uint8).ravel()
        self.mask = move_masks(free, self.moves).ravel()
        c = np.ones((self.hp, self.wp), dtype=np.float64)
        if grid.cost is not None:
            c[1:-1, 1:-1] = np.where(grid.occupancy, 1.0, grid.cost)
        self.cost = c.ravel()
        self.diag = float(self.moves.diagonal_cost)
        self.conn8 = self.moves.connectivity == 8
        heuristic = resolve_heuristic("auto", self.moves)
        self.heuristic = heuristic
        self.hkind = heuristic_code(heuristic)
        self.diag_k = diag_coefficient(self.moves)
        self.start: tuple[int, int] = problem.start
        self.goal: tuple[int, int] = problem.goal
        self.replans = 0
        self.last: PlanResult | None = None
        #: the constructor's one-time work (its class's warm-up), reported by the first
        #: answer: (setup_ms, compiled)
        self._pending_setup: tuple[float, bool] = (0.0, False)

    # ------------------------------------------------------------- cells
    def index(self, cell: Sequence[int]) -> int:
        """Padded flat index of cell ``(x, y)``."""
        return (int(cell[1]) + 1) * self.wp + int(cell[0]) + 1

    def _cells(self, cells: ArrayLike, what: str = "cell") -> NDArray[np.int64]:
        if isinstance(cells, np.ndarray) and cells.dtype == np.int64 and cells.ndim == 2:
            a = cells
        else:
            a = np.asarray(cells)
        if a.size == 0:
            return np.zeros((0, 2), dtype=np.int64)
        integral = a.dtype.kind in "iu" or (
            a.dtype.kind == "f" and bool(np.all(np.isfinite(a))) and bool(np.all(a == np.round(a))))
        if not integral:
            raise InvalidOption(f"{what}s must be (x, y) pairs of integers, got {cells!r}")
        if a.ndim == 1 and a.shape[0] == 2:
            a = a.reshape(1, 2)
        if a.ndim != 2 or a.shape[1] != 2:
            raise InvalidOption(f"{what}s must be (x, y) pairs, got an array of shape {a.shape}")
        a = a.astype(np.int64)
        out = (a[:, 0] < 0) | (a[:, 0] >= self.width) | (a[:, 1] < 0) | (a[:, 1] >= self.height)
        if out.any():
            x, y = a[np.flatnonzero(out)[0]]
            raise InvalidOption(f"{what} {x},{y} is outside the {self.width}x{self.height} map "
                                f"(x in 0..{self.width - 1}, y in 0..{self.height - 1})")
        return a

    def _cell(self, cell: Sequence[int], what: str) -> tuple[int, int]:
        if (isinstance(cell, tuple | list) and len(cell) == 2
                and all(type(v) is int for v in cell)):  # the common case, without numpy
            x, y = cell
            if 0 <= x < self.width and 0 <= y < self.height:
                return (x, y)
        a = self._cells(cell, what)
        if a.shape[0] != 1:
            raise InvalidOption(f"{what} must be one cell (x, y), got {cell!r}")
        return (int(a[0, 0]), int(a[0, 1]))

    def is_free(self, cell: Sequence[int]) -> bool:
        """Whether cell ``(x, y)`` is free on the current map."""
        x, y = self._cell(cell, "cell")
        return bool(self.free[self.index((x, y))])

    @property
    def occupancy(self) -> NDArray[np.bool_]:
        """The current obstacles, ``[row, col]``, ``True`` = blocked (a new array)."""
        return self.free.reshape(self.hp, self.wp)[1:-1, 1:-1] == 0

    def grid(self) -> GridMap:
        """The current map as a new :class:`GridMap` (with a cost layer when it has one)."""
        occ = self.occupancy
        c = self.cost.reshape(self.hp, self.wp)[1:-1, 1:-1]
        cost = None if (self._grid0.cost is None and np.all(c == 1.0)) else c
        return self._grid0.replace(occupancy=occ, cost=cost, unknown=None)

    # ------------------------------------------------------------- changes
    def update(self, cells: ArrayLike, *, blocked: bool | ArrayLike | None = None,
               cost: float | ArrayLike | None = None) -> int:
        """Change cells: block or free them, or set their traversal cost.

        Parameters
        ----------
        cells : (x, y) or sequence of (x, y) or ndarray of shape (n, 2)
            The cells that changed.
        blocked : bool or array of bool, optional
            ``True``: they are now obstacles; ``False``: they are now free.
        cost : float or array of float, optional
            Their new traversal cost (finite, >= 1), kept while a cell is blocked.

        Returns
        -------
        int
            How many cells actually changed (the others already were so).
        """
        if blocked is None and cost is None:
            raise InvalidOption("update needs blocked=True/False or cost=...")
        a = self._cells(cells)
        n = a.shape[0]
        if n == 0:
            return 0
        if blocked is None:
            b = _UNCHANGED
        elif blocked is True or blocked is False:
            b = _BLOCKED if blocked else _FREED
        else:
            arr = np.asarray(blocked)
            if arr.dtype != np.bool_ or arr.size not in (1, n):
                raise InvalidOption(f"blocked must be True/False (or one per cell), "
                                    f"got {blocked!r}")
            b = arr.astype(np.uint8).ravel()
        if cost is None:
            c = _NO_COST
        else:
            c = np.asarray(cost, dtype=np.float64).ravel()
            if c.size not in (1, n):
                raise InvalidOption(f"cost must be one number or one per cell, got {c.size} "
                                    f"for {n} cells")
            bad = ~(np.isfinite(c) & (c >= 1.0))
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                x, y = a[i if c.size > 1 else 0]
                raise InvalidOption(f"cost must be finite and >= 1; cell {x},{y} got {c[i]}")
        idx, new_free, new_cost = K.stage_changes(a, self.wp, self.free, self.cost, b, c,
                                                  self._marks())
        if idx.shape[0]:
            self._apply(idx, new_free, new_cost)
        return int(idx.shape[0])

    def set_occupancy(self, occupancy: ArrayLike | GridMap) -> int:
        """Make the map's obstacles ``occupancy`` (``[row, col]``, True = blocked).

        The cells that differ are passed to :meth:`update`; returns their number.
        """
        occ = occupancy.occupancy if isinstance(occupancy, GridMap) else np.asarray(occupancy)
        if occ.shape != (self.height, self.width):
            raise InvalidOption(f"occupancy has shape {occ.shape}, the map "
                                f"{(self.height, self.width)}")
        diff = (occ != 0) != self.occupancy
        ys, xs = np.nonzero(diff)
        if ys.size == 0:
            return 0
        cells = np.stack([xs, ys], axis=1)
        return self.update(cells, blocked=(occ != 0)[ys, xs])

    def set_map(self, grid: GridMap) -> int:
        """Make the current map ``grid``: its obstacles and its cell costs.

        For a map that is rebuilt whole (a C-space with safety costs after the robot
        sensed something): the cells whose state or cost differ go to
        :meth:`update`; returns their number.
        """
        occ = grid.occupancy
        if occ.shape != (self.height, self.width):
            raise InvalidOption(f"the map has shape {occ.shape}, the re-planner's "
                                f"{(self.height, self.width)}")
        cur = self.cost.reshape(self.hp, self.wp)[1:-1, 1:-1]
        want = np.where(occ, cur, 1.0 if grid.cost is None else grid.cost)
        diff = (occ != self.occupancy) | (want != cur)
        ys, xs = np.nonzero(diff)
        if ys.size == 0:
            return 0
        return self.update(np.stack([xs, ys], axis=1).astype(np.int64), blocked=occ[ys, xs],
                           cost=want[ys, xs])

    def _apply(self, idx: NDArray[np.int64], new_free: NDArray[np.uint8],
               new_cost: NDArray[np.float64]) -> None:
        mark = self._marks()
        affected = K.affected_cells(idx, self.wp, self.hp, mark)
        K.set_cells(idx, new_free, new_cost, affected, self.free, self.cost, self.mask,
                    self.wp, self.conn8, self.moves.corner_cutting)

    def _marks(self) -> NDArray[np.uint8]:
        """A byte per cell, all zero (scratch for :func:`._kernels.affected_cells`)."""
        mark: NDArray[np.uint8] | None = getattr(self, "_mark", None)
        if mark is None:
            mark = np.zeros(self.n, dtype=np.uint8)
            self._mark = mark
        return mark

    def move_to(self, cell: Sequence[int]) -> None:
        """The robot is now at ``cell``: the next :meth:`replan` starts from there.

        It may be any cell of the map; on an obstacle, the next answer is ``NO_PATH``.
        """
        self.start = self._cell(cell, "position")

    # ------------------------------------------------------------- answers
    def replan(self, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
        """A shortest path from the robot's cell to the goal on the current map."""
        raise NotImplementedError

    @property
    def path(self) -> NDArray[np.int64]:
        """The last answer's path (cells ``(x, y)``; empty before the first or without one)."""
        return self.last.path if self.last is not None else np.zeros((0, 2), dtype=np.int64)

    @property
    def found(self) -> bool:
        """Whether the last answer found a path."""
        return self.last is not None and self.last.found

    @property
    def cost_to_goal(self) -> float:
        """The last answer's cost (inf without a path)."""
        return self.last.cost if self.last is not None else math.inf

    @property
    def expanded(self) -> int:
        """Cells expanded by the last :meth:`replan`."""
        return self.last.expanded if self.last is not None else 0

    def _blocked_note(self) -> tuple[str, ...]:
        notes = []
        if not self.free[self.index(self.start)]:
            notes.append(f"the robot's cell {self.start[0]},{self.start[1]} is blocked")
        if not self.free[self.index(self.goal)]:
            notes.append(f"the goal {self.goal[0]},{self.goal[1]} is blocked")
        return tuple(notes)

    def _result(self, status: PlanStatus, path_idx: NDArray[np.int64] | None, *, t0: Stopwatch,
                expanded: int, generated: int, max_frontier: int,
                order: NDArray[np.int32] | None, notes: tuple[str, ...] = ()) -> PlanResult:
        kwargs: dict[str, Any] = {}
        if status is PlanStatus.FOUND and path_idx is not None:
            cells, cost, length = _core.path_summary(path_idx, self.wp, self.diag, self.cost, True)
            cells.setflags(write=False)
            kwargs.update(path=cells, cost=float(cost), length=float(length))
        times = t0.fields()
        setup_ms, compiled = self._pending_setup
        if setup_ms or compiled:  # the first answer: the constructor's warm-up too
            times["setup_ms"] += setup_ms
            times["compiled"] = times["compiled"] or compiled
            self._pending_setup = (0.0, False)
        exp_order = None
        if order is not None:
            idx = np.asarray(order, dtype=np.int64)
            r, c = np.divmod(idx, self.wp)
            exp_order = np.stack([c - 1, r - 1], axis=-1)
            exp_order.setflags(write=False)
        self.replans += 1
        result = PlanResult._build(
            algorithm=self.algorithm, status=status, start=self.start, goal=self.goal,
            expanded=int(expanded), generated=int(generated), max_frontier=int(max_frontier),
            expansion_order=exp_order, options={},
            heuristic_admissible=True, optimal=True, notes=notes, **times, **kwargs,
        )
        self.last = result
        return result


class LifelongSearch(Replanner):
    """What LPA* and D* Lite share: g, rhs, the queue U, the repair of changed edges.

    Subclasses say which cell is the *root* (rhs = 0: the start for LPA*, the goal
    for D* Lite) and which the *focus* (whose key ends a search: the goal for LPA*,
    the robot for D* Lite), and how the robot moves.
    """

    def __init__(self, grid: GridMap, start: Sequence[int], goal: Sequence[int],
                 moves: MoveModel | None = None, **move_options: Any):
        super().__init__(grid, start, goal, moves, **move_options)
        self.g = np.full(self.n, np.inf)
        self.rhs = np.full(self.n, np.inf)
        self.pos = np.full(self.n, -1, dtype=np.int32)
        cap = 1024
        self.hk1 = np.empty(cap, dtype=np.float64)
        self.hk2 = np.empty(cap, dtype=np.float64)
        self.hv = np.empty(cap, dtype=np.int32)
        self.ctr = np.zeros(8, dtype=np.int64)
        self.km = 0.0
        self._order = _NO_ORDER

    # -- to be set by subclasses
    root: int
    focus: int

    def _initialize(self) -> None:
        """Initialize(), lines {02''}-{06''}: rhs(root) = 0, U = {root}."""
        self.rhs[self.root] = 0.0
        K.update_vertex(self.root, self.g, self.rhs, self.focus, self.km, self.wp,
                        self.hkind, self.diag_k, self.hk1, self.hk2, self.hv, self.pos,
                        self.ctr)

    def _reserve(self, extra: int) -> None:
        """Room in U for ``extra`` more entries."""
        need = int(self.ctr[0]) + extra
        cap = self.hk1.shape[0]
        if need <= cap:
            return
        new = max(need, 2 * cap)
        for name in ("hk1", "hk2", "hv"):
            old = getattr(self, name)
            a = np.empty(new, dtype=old.dtype)
            a[:cap] = old
            setattr(self, name, a)

    def _apply(self, idx: NDArray[np.int64], new_free: NDArray[np.uint8],
               new_cost: NDArray[np.float64]) -> None:
        mark = self._marks()
        affected = K.affected_cells(idx, self.wp, self.hp, mark)
        self._reserve(affected.shape[0])
        K.apply_changes(
            idx, new_free, new_cost, affected, self.free, self.cost, self.mask, self.wp,
            self.diag, self.conn8, self.moves.corner_cutting, self.root, self.focus, self.km,
            self.hkind, self.diag_k, self.g, self.rhs, self.hk1, self.hk2, self.hv, self.pos,
            self.ctr,
        )

    def _step(self, stop_at: int, record: bool) -> int:
        code = K.compute_shortest_path(
            self.mask, self.cost, self.wp, self.diag, self.root, self.focus, self.km,
            self.hkind, self.diag_k, self.g, self.rhs, self.hk1, self.hk2, self.hv, self.pos,
            self.ctr, stop_at, self._order, record,
        )
        if code == K.DONE:
            return _core.FOUND if self.rhs[self.focus] < np.inf else _core.EXHAUSTED
        return int(code)

    def _grow(self) -> None:
        self._reserve(9 + 1)
        if self._record and int(self.ctr[4]) >= self._order.shape[0]:
            o = np.empty(max(1024, 2 * self._order.shape[0]), dtype=np.int32)
            o[: self._order.shape[0]] = self._order
            self._order = o

    def _path_indices(self) -> NDArray[np.int64] | None:
        """The cells of the path, root last (``descend`` from the focus)."""
        value = float(self.rhs[self.focus])
        cap = int(min(self.n, value + 2)) if math.isfinite(value) else 0
        out = np.empty(max(cap, 1), dtype=np.int64)
        n = K.descend(self.focus, self.root, self.mask, self.cost, self.wp, self.diag,
                      self.g, self.rhs, out)
        if n < 0:
            return None
        return out[:n]

    def replan(self, *, budget: Budget | None = None, record: bool = False) -> PlanResult:
        """ComputeShortestPath() on the current map, then the path from the robot.

        ``expanded`` counts the cells expanded by this call only (a cell made
        underconsistent and then consistent again counts twice); ``generated`` the
        insertions into U; ``max_frontier`` the peak size of U. With a budget the
        search may stop early (a budget status); the next call continues it.
        """
        t0 = Stopwatch()
        ctr = self.ctr
        ctr[1] = ctr[2] = ctr[4] = ctr[5] = 0
        ctr[3] = ctr[0]
        self._record = record
        self._order = np.empty(1024, dtype=np.int32) if record else _NO_ORDER
        notes = self._blocked_note()
        if notes:  # no path from or to an obstacle (not even when start = goal)
            return self._result(PlanStatus.NO_PATH, None, t0=t0, expanded=0, generated=0,
                                max_frontier=int(ctr[0]), notes=notes,
                                order=np.zeros(0, np.int32) if record else None)
        clock = (budget or _UNBOUNDED).start()
        status = drive(clock, lambda: int(ctr[1]), lambda stop: self._step(stop, record),
                       self._grow)
        path_idx = None
        if status is PlanStatus.FOUND:
            path_idx = self._path_indices()
            if path_idx is None:  # pragma: no cover - a broken invariant, never seen
                raise RuntimeError(f"{self.algorithm}: path extraction failed from "
                                   f"{self.start} (please report)")
            path_idx = self._orient(path_idx)
        order = self._order[: int(ctr[4])].copy() if record else None
        return self._result(status, path_idx, t0=t0, expanded=int(ctr[1]),
                            generated=int(ctr[2]), max_frontier=int(ctr[3]), order=order,
                            notes=notes)

    def _orient(self, path_idx: NDArray[np.int64]) -> NDArray[np.int64]:
        """The path from the robot to the goal (``descend`` runs from the focus)."""
        return path_idx

    @property
    def values(self) -> NDArray[np.float64]:
        """``g`` of every cell, ``[row, col]`` (inf where not yet, or never, reached).

        For D* Lite the cost-to-goal, for LPA* the cost-from-start, where the last
        search made them consistent.
        """
        return self.g.reshape(self.hp, self.wp)[1:-1, 1:-1].copy()
