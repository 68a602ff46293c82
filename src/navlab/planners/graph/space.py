"""The grid as a search graph: padded flat arrays, move masks, reusable buffers.

A :class:`GridGraph` is built once per map and move model (and cached on the map,
which is immutable, so the cache cannot go stale). It owns the per-query work
buffers, reused through generation stamps, so repeated queries on one map allocate
nothing proportional to the map.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Hashable
from typing import Any, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.planners.graph import _core
from navlab.planners.timing import one_time

__all__ = ["GridGraph", "Workspace", "grid_graph", "move_masks"]

T = TypeVar("T")


def move_masks(free: NDArray[np.bool_], moves: MoveModel) -> NDArray[np.uint8]:
    """Per-cell bit masks of legal moves on a padded free-space array.

    Parameters
    ----------
    free : ndarray of bool, shape (H + 2, W + 2)
        Free cells, with a blocked one-cell border.
    moves : MoveModel
        Connectivity and corner rule.

    Returns
    -------
    ndarray of uint8, same shape
        Bit ``k`` set where direction ``k`` (``_core.DR[k], _core.DC[k]``) is legal.
    """
    hp, wp = free.shape
    mask = np.zeros((hp, wp), dtype=np.uint8)
    inner = free[1:-1, 1:-1]
    ndir = 4 if moves.connectivity == 4 else 8
    for k in range(ndir):
        dr, dc = int(_core.DR[k]), int(_core.DC[k])
        ok = inner & free[1 + dr : hp - 1 + dr, 1 + dc : wp - 1 + dc]
        if k >= 4 and not moves.corner_cutting:
            ok &= free[1 + dr : hp - 1 + dr, 1:-1] & free[1:-1, 1 + dc : wp - 1 + dc]
        mask[1:-1, 1:-1] |= ok.astype(np.uint8) << np.uint8(k)
    return mask


#: Slots of :attr:`Workspace.state` (the one-query entries use up to 32).
STATE_SIZE = 32


class Workspace:
    """Per-query buffers for one search direction, reused across queries."""

    def __init__(self, n: int):
        self.g = np.empty(n, dtype=np.float64)
        self.parent = np.empty(n, dtype=np.int32)
        self.seen = np.zeros(n, dtype=np.uint32)
        #: heap slot of each open node (the best-first kernel's decrease-key)
        self.pos = np.empty(n, dtype=np.int32)
        self.keys = np.empty(1024, dtype=np.float64)
        self.vals = np.empty(1024, dtype=np.int32)
        self.sec = np.empty(1024, dtype=np.float64)
        #: small int64 state shared with the compiled one-query entries: slot 0 is the
        #: generation stamp (:attr:`gen`), the rest is theirs
        #: (:mod:`navlab.planners.graph._batch`)
        self.state = np.zeros(STATE_SIZE, dtype=np.int64)
        self._queue: NDArray[np.int32] | None = None
        self._heads: NDArray[np.int32] | None = None
        self._pool_node: NDArray[np.int32] | None = None
        self._pool_next: NDArray[np.int32] | None = None

    @property
    def gen(self) -> np.uint32:
        """The generation stamp (``seen[i] == gen``: seen this query, ``gen + 1``: closed).

        Kept in :attr:`state` (slot 0), where compiled code reads and advances it too.
        """
        return np.uint32(self.state[0])

    @gen.setter
    def gen(self, value: Any) -> None:
        self.state[0] = int(value)

    def buckets(
        self, nheads: int
    ) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.int32]]:
        """Bucket-queue buffers (heads, all -1; entry nodes; entry links), kept for reuse.

        ``heads`` has at least ``nheads`` slots; callers leave it all -1 when done.
        """
        if self._heads is None or self._heads.shape[0] < nheads:
            self._heads = np.full(max(nheads, 1024), -1, dtype=np.int32)
        if self._pool_node is None:
            self._pool_node = np.empty(1024, dtype=np.int32)
            self._pool_next = np.empty(1024, dtype=np.int32)
        assert self._pool_next is not None
        return self._heads, self._pool_node, self._pool_next

    def grow_buckets(self, nheads: int) -> None:
        """Make room for keys below ``nheads`` and double the entry pool."""
        if self._heads is not None and self._heads.shape[0] < nheads:
            old = self._heads
            self._heads = np.full(max(nheads, 2 * old.shape[0]), -1, dtype=np.int32)
            self._heads[: old.shape[0]] = old
        if self._pool_node is not None and self._pool_next is not None:
            n = 2 * self._pool_node.shape[0]
            self._pool_node = np.resize(self._pool_node, n)
            self._pool_next = np.resize(self._pool_next, n)

    def queue(self) -> NDArray[np.int32]:
        """An int32 buffer with one slot per cell (the BFS queue), allocated once."""
        if self._queue is None:
            self._queue = np.empty(self.g.shape[0], dtype=np.int32)
        return self._queue

    def begin(self, source: int) -> tuple[np.uint32, NDArray[np.int64]]:
        """Start a query from padded cell ``source``: a new stamp, the source generated.

        Returns the stamp and a fresh counter array (see :mod:`._core`) with the
        source counted as generated and open.
        """
        gen = self.next_generation()
        self.g[source] = 0.0
        self.parent[source] = -1
        self.seen[source] = gen
        ctr = np.zeros(16, dtype=np.int64)
        ctr[2] = ctr[3] = ctr[4] = 1
        return gen, ctr

    def next_generation(self) -> np.uint32:
        """Advance the stamp (by 2: 'seen' and 'closed'); clear on wrap-around."""
        if int(self.gen) >= 0xFFFFFFF0:
            self.seen[:] = 0
            self.gen = np.uint32(0)
        self.gen = np.uint32(int(self.gen) + 2)
        return self.gen

    def grow_heap(self) -> None:
        """Double the heap (or stack) capacity, keeping its contents."""
        n = self.keys.shape[0] * 2
        self.keys = np.resize(self.keys, n)
        self.vals = np.resize(self.vals, n)
        self.sec = np.resize(self.sec, n)

    @property
    def nbytes(self) -> int:
        """Bytes held by this workspace."""
        q = sum(a.nbytes for a in (self._queue, self._heads, self._pool_node, self._pool_next)
                if a is not None)
        return (
            self.g.nbytes + self.parent.nbytes + self.seen.nbytes + self.pos.nbytes
            + self.keys.nbytes + self.vals.nbytes + self.sec.nbytes + q
        )


class GridGraph:
    """A GridMap under a MoveModel, laid out for the compiled kernels.

    Attributes
    ----------
    wp : int
        Padded width (``width + 2``).
    mask : ndarray of uint8, shape (N,)
        Legal-move bits per padded cell.
    cost : ndarray of float64
        Padded per-cell cost (length 1 when the map has none).
    """

    def __init__(self, grid: GridMap, moves: MoveModel):
        self.grid = grid
        self.moves = moves
        h, w = grid.shape
        self.hp, self.wp = h + 2, w + 2
        free = np.zeros((self.hp, self.wp), dtype=bool)
        free[1:-1, 1:-1] = ~grid.occupancy
        self.mask = move_masks(free, moves).ravel()
        self.has_cost = grid.cost is not None
        if grid.cost is not None:
            c = np.ones((self.hp, self.wp), dtype=np.float64)
            c[1:-1, 1:-1] = np.where(grid.occupancy, 1.0, grid.cost)
            self.cost = c.ravel()
        else:
            self.cost = np.ones(1, dtype=np.float64)
        self.n = self.hp * self.wp
        free_cost = grid.cost[~grid.occupancy] if grid.cost is not None else None
        #: the largest cell cost on a free cell (1 without a cost layer)
        self.max_cost = float(free_cost.max()) if free_cost is not None and free_cost.size else 1.0
        self._spare: list[Workspace] = []
        self._derived: dict[Hashable, Any] = {}
        # re-entrant: a derived structure's build may ask for another (a table built on
        # the free cells asks for them)
        self._lock = threading.RLock()

    def derived(self, key: Hashable, build: Callable[[GridGraph], T]) -> T:
        """Something per map that a planner needs, built on first use and kept.

        JPS's jump table, a planner's resolved settings. Like the move masks it is
        part of the map's search structure, shared by all queries and never rebuilt:
        the map is immutable. The build is one-time work
        (:func:`navlab.planners.timing.one_time`): it is in the query's ``setup_ms``,
        not its ``time_ms``.
        """
        value = self._derived.get(key)
        if value is None:
            with self._lock, one_time():
                value = self._derived.get(key)
                if value is None:
                    value = self._derived[key] = build(self)
        return cast(T, value)

    def free_padded(self) -> NDArray[np.uint8]:
        """Free cells as a flat padded uint8 array (1 = free), built on first use."""
        return self.derived("free_padded", _free_padded)

    def index(self, cell: tuple[int, int]) -> int:
        """Padded flat index of cell ``(x, y)``."""
        return (cell[1] + 1) * self.wp + cell[0] + 1

    def cells(self, idx: NDArray[np.integer]) -> NDArray[np.int64]:
        """Cells ``(x, y)`` of padded flat indices, shape (n, 2)."""
        idx = np.asarray(idx, dtype=np.int64)
        r, c = np.divmod(idx, self.wp)
        return np.stack([c - 1, r - 1], axis=-1)

    def workspaces(self, count: int = 1) -> _Borrow:
        """Borrow ``count`` workspaces for one query (thread-safe; reused afterwards).

        Use as ``with graph.workspaces(2) as (fw, rv): ...``.
        """
        return _Borrow(self, count)

    @property
    def nbytes(self) -> int:
        """Bytes of the graph structure plus its idle workspaces."""
        return (self.mask.nbytes + self.cost.nbytes + sum(w.nbytes for w in self._spare)
                + sum(a.nbytes for a in self._derived.values() if isinstance(a, np.ndarray)))


def _free_padded(graph: GridGraph) -> NDArray[np.uint8]:
    f = np.zeros((graph.hp, graph.wp), dtype=np.uint8)
    f[1:-1, 1:-1] = ~graph.grid.occupancy
    return f.ravel()


class _Borrow:
    """The context manager of :meth:`GridGraph.workspaces` (a class: cheaper than a generator)."""

    __slots__ = ("count", "got", "graph")

    def __init__(self, graph: GridGraph, count: int):
        self.graph = graph
        self.count = count
        self.got: list[Workspace] = []

    def __enter__(self) -> list[Workspace]:
        # list.pop and list.extend are atomic, so no lock: a thread that finds no
        # spare workspace makes its own
        spare = self.graph._spare
        got = self.got = []
        for _ in range(self.count):
            try:
                got.append(spare.pop())
            except IndexError:
                got.append(Workspace(self.graph.n))
        return got

    def __exit__(self, *exc: object) -> None:
        self.graph._spare.extend(self.got)


def grid_graph(grid: GridMap, moves: MoveModel) -> GridGraph:
    """The cached :class:`GridGraph` of ``grid`` under ``moves`` (built on first use).

    The build is one-time work (a query's ``setup_ms``, not its ``time_ms``).
    """
    key = ("grid_graph", moves)
    g = grid._cache.get(key)
    if g is None:
        with one_time():
            g = GridGraph(grid, moves)
        grid._cache[key] = g
    return g
