"""Many queries in one compiled call: the batch drivers of the graph-search kernels.

:func:`navlab.plan` runs one query through Python: it checks the endpoints, borrows a
workspace, calls a kernel, traces the path and builds a result object, and all of
that costs tens of microseconds, more than the search itself on small maps.
These drivers take arrays of start and goal indices and do everything per query in
compiled code: a new generation stamp, the first heap (or bucket) entry, the kernel
itself (grown and resumed in place when its buffers fill), the path trace, its cost
and length, the counters and the query's own time (the monotonic clock, read in
compiled code). The answers are those of the per-query planners: the same kernels,
the same initial state, the same trace (:func:`navlab.planners.graph._core.trace_summary`).

Every array is the caller's (the workspace's, and the outputs), and a driver returns
a code only: ``DONE``, or ``GROW_HEAP`` / ``GROW_CELLS`` when a buffer is full, for the
caller to grow it and call again (the driver state ``qs`` says where to resume, mid-
query included). Returning arrays would cost a microsecond each in boxing, about as
much as a small search.

Output rows per query ``q``:

* ``out_i[q]`` = ``(status, expanded, generated, max_frontier, path cells)``, status
  ``_core.FOUND`` or ``_core.EXHAUSTED``;
* ``out_f[q]`` = ``(cost, length, time in ms)`` (``nan`` cost and length without a path);
* with ``want_paths``, the cells of path ``q`` are rows ``offsets[q]:offsets[q + 1]`` of
  ``cells``.

The drivers release the GIL, so threads can run batches side by side, each with its
own workspace.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.imputils import impl_ret_borrowed
from numba.extending import intrinsic

from navlab.core.jit import njit
from navlab.planners.graph import _core
from navlab.planners.graph import _jps as _jps_kernels
from navlab.planners.graph._core import _C, EXHAUSTED, FOUND, GROW
from navlab.planners.graph.space import STATE_SIZE

__all__ = ["DONE", "GROW_CELLS", "GROW_HEAP", "best_first_batch", "borrowed",
           "bucket_first_batch", "clock_ns", "jps_batch"]

_CLOCK_MONOTONIC = 1
#: What a driver returns: all queries answered, or a buffer to grow before calling again.
DONE, GROW_HEAP, GROW_CELLS = 0, 1, 2
#: Slots of the driver state ``qs`` (int64): the next query, whether it is under way,
#: the cells written, the generation stamp, the query's start time (ns), its kernel's
#: final status (-1 while it runs), and the size a buffer must grow to.
QS_NEXT, QS_RUNNING, QS_CELLS, QS_GEN, QS_T0, QS_STATUS, QS_NEED = range(7)
QS_SIZE = 8
_STOP = 1 << 62
_GEN_WRAP = 0xFFFFFFF0


@intrinsic
def _clock_ns(typingctx: Any) -> Any:  # pragma: no cover - compiled
    """``clock_gettime(CLOCK_MONOTONIC)`` in nanoseconds, from nopython code.

    An LLVM call to libc's symbol rather than a ctypes pointer, so that the functions
    that use it stay cacheable.
    """
    sig = types.int64()

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        i32 = ir.IntType(32)
        i64 = ir.IntType(64)
        ts_t = ir.LiteralStructType([i64, i64])
        fnty = ir.FunctionType(i32, [i32, ts_t.as_pointer()])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        ts = cgutils.alloca_once(builder, ts_t)
        builder.call(fn, [ir.Constant(i32, _CLOCK_MONOTONIC), ts])
        zero = ir.Constant(i32, 0)
        sec = builder.load(builder.gep(ts, [zero, zero]))
        nsec = builder.load(builder.gep(ts, [zero, ir.Constant(i32, 1)]))
        return builder.add(builder.mul(sec, ir.Constant(i64, 1_000_000_000)), nsec)

    return sig, codegen


@intrinsic
def borrowed(typingctx: Any, arr: Any) -> Any:  # pragma: no cover - compiled
    """A view of ``arr`` without its reference count: the same array, no owner.

    numba counts a reference to every array argument of a compiled call that is not
    inlined (an atomic increment on entry, a decrement on each exit), so a driver
    that calls the per-query helpers and the kernel with a dozen arrays pays about a
    hundred atomic operations per query, measurable on short queries. The drivers
    borrow their arrays once per call (the caller holds the real references for the
    whole call) and pass these views on: the reference counting of a view without an
    owner returns at its null check. Never return a borrowed array to Python.
    """
    if not isinstance(arr, types.Array):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        ary = context.make_array(signature.args[0])(context, builder, value=args[0])
        ary.meminfo = cgutils.get_null_value(ary.meminfo.type)
        ary.parent = cgutils.get_null_value(ary.parent.type)
        return ary._getvalue()

    return arr(arr), codegen


@intrinsic
def read_only(typingctx: Any, arr: Any) -> Any:  # pragma: no cover - compiled
    """``arr``, typed read-only: returned to Python, it is a numpy array not writeable.

    numba boxes an array of a read-only type with numpy's writeable flag off (set in
    C as the array object is made), so a one-query entry's path comes back frozen
    without a ``setflags(write=False)`` call from Python (about 0.6 us).
    """
    if not isinstance(arr, types.Array):
        return None
    frozen = arr.copy(readonly=True)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return impl_ret_borrowed(context, builder, signature.return_type, args[0])

    return frozen(arr), codegen


@njit(**_C)
def clock_ns() -> int:  # pragma: no cover - compiled
    """The monotonic clock (ns) that the drivers time each query with."""
    return _clock_ns()


@njit(**_C)
def _next_gen(seen: Any, gen: Any) -> Any:  # pragma: no cover - compiled
    """Workspace.next_generation, compiled: add 2, clearing the stamps on wrap-around."""
    if gen >= np.uint32(_GEN_WRAP):
        seen[:] = 0
        gen = np.uint32(0)
    return gen + np.uint32(2)


@njit(**_C)
def _begin(q: int, s: int, t: int, wp: int, g: Any, parent: Any, seen: Any, ctr: Any,
           qs: Any, out_i: Any, out_f: Any, cells: Any, offsets: Any,
           want_paths: bool) -> int:  # pragma: no cover - compiled
    """Start query ``q`` (stamp, source, counters); answer it at once when ``s == t``.

    Returns 1 when the search must run, 0 when it was answered (start equals goal),
    and ``-1`` when ``cells`` has no room for that answer.
    """
    qs[QS_T0] = _clock_ns()
    if s == t:
        if want_paths and qs[QS_CELLS] + 1 > cells.shape[0]:
            qs[QS_NEED] = qs[QS_CELLS] + 1
            return -1
        out_i[q, 0] = FOUND
        out_i[q, 1] = 0
        out_i[q, 2] = 0
        out_i[q, 3] = 0
        out_i[q, 4] = 1
        out_f[q, 0] = 0.0
        out_f[q, 1] = 0.0
        n_cells = qs[QS_CELLS]
        if want_paths:
            r = s // wp
            cells[n_cells, 0] = s - r * wp - 1
            cells[n_cells, 1] = r - 1
            n_cells += 1
        qs[QS_CELLS] = n_cells
        offsets[q + 1] = n_cells
        out_f[q, 2] = (_clock_ns() - qs[QS_T0]) * 1e-6
        return 0
    gen = _next_gen(seen, np.uint32(qs[QS_GEN]))
    qs[QS_GEN] = gen
    g[s] = 0.0
    parent[s] = -1
    seen[s] = gen
    ctr[:] = 0
    ctr[2] = 1
    ctr[3] = 1
    ctr[4] = 1
    ctr[0] = 1
    qs[QS_RUNNING] = 1
    qs[QS_STATUS] = -1
    return 1


@njit(**_C)
def _finish(q: int, ctr: Any, parent: Any, t: int, wp: int, diag: float, cost: Any,
            has_cost: bool, segments: bool, want_paths: bool, qs: Any, out_i: Any,
            out_f: Any, cells: Any, offsets: Any) -> bool:  # pragma: no cover - compiled
    """Record query ``q``'s answer; False (nothing written) when ``cells`` is too small."""
    status = qs[QS_STATUS]
    n_cells = qs[QS_CELLS]
    if status == FOUND:
        if want_paths:  # room for the path? (counted first: a retry costs only this walk)
            if segments:
                k = _jps_kernels.jps_path_length(parent, t, wp)
            else:
                k = 0
                x = t
                while x >= 0:
                    k += 1
                    x = parent[x]
            if n_cells + k > cells.shape[0]:
                qs[QS_NEED] = n_cells + k
                return False
        if segments:
            # JPS's links: the cells written straight into the buffer (or, without
            # paths kept, only the cost and length summed), one pass, no index array
            c, length, k = _jps_kernels.jps_cells(parent, t, wp, diag, cells, n_cells,
                                                  want_paths)
        else:
            path, c, length = _core.trace_summary(parent, t, wp, diag, cost, has_cost,
                                                  False)
            k = path.shape[0]
            if want_paths:
                cells[n_cells:n_cells + k] = path
        if want_paths:
            n_cells += k
        out_f[q, 0] = c
        out_f[q, 1] = length
        out_i[q, 4] = k
    else:
        out_f[q, 0] = np.nan
        out_f[q, 1] = np.nan
        out_i[q, 4] = 0
    out_i[q, 0] = status
    out_i[q, 1] = ctr[1]
    out_i[q, 2] = ctr[2]
    out_i[q, 3] = ctr[4]
    qs[QS_CELLS] = n_cells
    offsets[q + 1] = n_cells
    out_f[q, 2] = (_clock_ns() - qs[QS_T0]) * 1e-6
    qs[QS_RUNNING] = 0
    return True


@njit(**_C)
def best_first_batch(
    mask, cost, has_cost, wp, diag, starts, goals,
    g, parent, seen, keys, vals, sec, pos, fpar, ipar, ctr, qs, out_i, out_f, cells, offsets,
):  # pragma: no cover - compiled
    """Queries ``qs[0]`` onwards of ``starts``/``goals`` with :func:`_core.best_first`.

    ``fpar`` = ``(wg, wh, diag_k, tie_eps)``, ``ipar`` = ``(hkind, tie, want_paths)``.
    Returns ``DONE``, or ``GROW_HEAP`` / ``GROW_CELLS`` for the caller to grow that
    buffer and call again (the query in progress resumes).
    """
    # the caller holds these for the whole call (see borrowed)
    mask = borrowed(mask)
    cost = borrowed(cost)
    starts = borrowed(starts)
    goals = borrowed(goals)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    keys = borrowed(keys)
    vals = borrowed(vals)
    sec = borrowed(sec)
    pos = borrowed(pos)
    fpar = borrowed(fpar)
    ipar = borrowed(ipar)
    ctr = borrowed(ctr)
    qs = borrowed(qs)
    out_i = borrowed(out_i)
    out_f = borrowed(out_f)
    cells = borrowed(cells)
    offsets = borrowed(offsets)
    wg = fpar[0]
    wh = fpar[1]
    diag_k = fpar[2]
    tie_eps = fpar[3]
    hkind = ipar[0]
    tie = ipar[1] != 0
    want_paths = ipar[2] != 0
    order = np.empty(1, dtype=np.int32)
    n = starts.shape[0]
    while qs[QS_NEXT] < n:
        q = qs[QS_NEXT]
        s = starts[q]
        t = goals[q]
        if qs[QS_RUNNING] == 0:
            started = _begin(q, s, t, wp, g, parent, seen, ctr, qs, out_i, out_f, cells,
                             offsets, want_paths)
            if started < 0:
                return GROW_CELLS
            if started == 0:
                qs[QS_NEXT] = q + 1
                continue
            sr = s // wp
            tr = t // wp
            keys[0] = wh * _core.heuristic(hkind, abs(sr - tr),
                                           abs((s - sr * wp) - (t - tr * wp)), diag_k)
            vals[0] = s
            sec[0] = 0.0
            pos[s] = 0
        if qs[QS_STATUS] < 0:
            status = _core.best_first(
                mask, cost, has_cost, wp, diag, t, g, parent, seen, np.uint32(qs[QS_GEN]),
                keys, vals, sec, pos, ctr, wg, wh, hkind, diag_k, tie, tie_eps, _STOP,
                order, False)
            if status == GROW:
                return GROW_HEAP
            qs[QS_STATUS] = FOUND if status == FOUND else EXHAUSTED
        if not _finish(q, ctr, parent, t, wp, diag, cost, has_cost, False, want_paths, qs,
                       out_i, out_f, cells, offsets):
            return GROW_CELLS
        qs[QS_NEXT] = q + 1
    return DONE


@njit(**_C)
def bucket_first_batch(
    mask, cost, has_cost, wp, diag, starts, goals,
    g, parent, seen, heads, pool_node, pool_next, fpar, ipar, ctr, qs, out_i, out_f, cells,
    offsets,
):  # pragma: no cover - compiled
    """Queries ``qs[0]`` onwards with :func:`_core.bucket_first` (integer keys, or Dijkstra).

    ``fpar`` = ``(wg, wh, diag_k)``, ``ipar`` = ``(hkind, margin, want_paths)``;
    ``heads`` must be all -1 on entry and is left so between queries. Returns
    ``DONE``, ``GROW_HEAP`` (grow the bucket heads to ``qs[QS_NEED]`` and double the
    pool) or ``GROW_CELLS``.
    """
    # the caller holds these for the whole call (see borrowed)
    mask = borrowed(mask)
    cost = borrowed(cost)
    starts = borrowed(starts)
    goals = borrowed(goals)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    heads = borrowed(heads)
    pool_node = borrowed(pool_node)
    pool_next = borrowed(pool_next)
    fpar = borrowed(fpar)
    ipar = borrowed(ipar)
    ctr = borrowed(ctr)
    qs = borrowed(qs)
    out_i = borrowed(out_i)
    out_f = borrowed(out_f)
    cells = borrowed(cells)
    offsets = borrowed(offsets)
    wg = fpar[0]
    wh = fpar[1]
    diag_k = fpar[2]
    hkind = ipar[0]
    margin = ipar[1]
    want_paths = ipar[2] != 0
    order = np.empty(1, dtype=np.int32)
    n = starts.shape[0]
    while qs[QS_NEXT] < n:
        q = qs[QS_NEXT]
        s = starts[q]
        t = goals[q]
        if qs[QS_RUNNING] == 0:
            sr = s // wp
            tr = t // wp
            key0 = round(wh * _core.heuristic(hkind, abs(sr - tr),
                                              abs((s - sr * wp) - (t - tr * wp)), diag_k))
            if s != t and heads.shape[0] < key0 + 64:
                qs[QS_NEED] = key0 + 64
                return GROW_HEAP
            started = _begin(q, s, t, wp, g, parent, seen, ctr, qs, out_i, out_f, cells,
                             offsets, want_paths)
            if started < 0:
                return GROW_CELLS
            if started == 0:
                qs[QS_NEXT] = q + 1
                continue
            heads[key0] = 0
            pool_node[0] = s
            pool_next[0] = -1
            ctr[0] = 0
            ctr[10] = -1
            ctr[11] = key0
            ctr[12] = 1
            ctr[13] = key0
            ctr[14] = 1
            ctr[15] = 0
        if qs[QS_STATUS] < 0:
            status = _core.bucket_first(
                mask, has_cost, cost, wp, diag, t, g, parent, seen, np.uint32(qs[QS_GEN]),
                heads, pool_node, pool_next, ctr, wg, wh, hkind, diag_k, margin, _STOP,
                order, False)
            if status == GROW:
                qs[QS_NEED] = ctr[13] + 2 * margin + 64
                return GROW_HEAP
            heads[: ctr[13] + 1] = -1
            qs[QS_STATUS] = FOUND if status == FOUND else EXHAUSTED
        if not _finish(q, ctr, parent, t, wp, diag, cost, has_cost, False, want_paths, qs,
                       out_i, out_f, cells, offsets):
            return GROW_CELLS
        qs[QS_NEXT] = q + 1
    return DONE


@njit(**_C)
def jps_batch(
    table, wp, diag, starts, goals, g, parent, seen, keys, vals, fpar, ipar, ctr, qs, out_i,
    out_f, cells, offsets,
):  # pragma: no cover - compiled
    """Queries ``qs[0]`` onwards with Jump Point Search (:func:`._jps.jps_search`).

    ``table`` is the compact jump table (:func:`navlab.planners.graph.jps.jps_map`),
    ``fpar`` = ``(diag_k,)``, ``ipar`` = ``(esc, lim, margin, pruning, want_paths)``.
    Returns as :func:`best_first_batch`.
    """
    # the caller holds these for the whole call (see borrowed)
    table = borrowed(table)
    starts = borrowed(starts)
    goals = borrowed(goals)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    keys = borrowed(keys)
    vals = borrowed(vals)
    fpar = borrowed(fpar)
    ipar = borrowed(ipar)
    ctr = borrowed(ctr)
    qs = borrowed(qs)
    out_i = borrowed(out_i)
    out_f = borrowed(out_f)
    cells = borrowed(cells)
    offsets = borrowed(offsets)
    diag_k = fpar[0]
    esc = ipar[0]
    lim = ipar[1]
    margin = ipar[2]
    prune = ipar[3] != 0
    want_paths = ipar[4] != 0
    order = np.empty(1, dtype=np.int32)
    no_cost = np.ones(1, dtype=np.float64)
    n = starts.shape[0]
    while qs[QS_NEXT] < n:
        q = qs[QS_NEXT]
        s = starts[q]
        t = goals[q]
        if qs[QS_RUNNING] == 0:
            started = _begin(q, s, t, wp, g, parent, seen, ctr, qs, out_i, out_f, cells,
                             offsets, want_paths)
            if started < 0:
                return GROW_CELLS
            if started == 0:
                qs[QS_NEXT] = q + 1
                continue
            keys[0] = 0.0
            vals[0] = s
        if qs[QS_STATUS] < 0:
            # the kernel needs room for one expansion's pushes before each call
            if keys.shape[0] < ctr[0] + margin + 1:
                return GROW_HEAP
            status = _jps_kernels.jps_search(
                table, wp, diag, diag_k, esc, lim, s, t, g, parent, seen,
                np.uint32(qs[QS_GEN]), keys, vals, ctr, margin, prune, _STOP, order, False)
            if status == GROW:
                return GROW_HEAP
            qs[QS_STATUS] = FOUND if status == FOUND else EXHAUSTED
        if not _finish(q, ctr, parent, t, wp, diag, no_cost, False, True, want_paths, qs,
                       out_i, out_f, cells, offsets):
            return GROW_CELLS
        qs[QS_NEXT] = q + 1
    return DONE


# --------------------------------------------------------------------------------------
# One query per call, for :meth:`navlab.Planner.plan`. numba's dispatch costs about
# 0.25 us per array argument, 0.1 us per scalar, and a microsecond per returned array;
# a numpy item write from Python costs 0.3 us. So these entries take the endpoints as
# scalars (checked here: off the map or blocked is an answer code, for the caller to
# word the error), the workspace's arrays, its state block ``io`` and the planner's
# parameters ``par``, and return one tuple:
#
#     (code, expanded, generated, max_frontier, cost, length, time_ms, cells)
#
# ``code`` is ``ONE_FOUND`` / ``ONE_NO_PATH`` (answered), ``ONE_GROW`` (the heap or the
# buckets are full: the caller grows them and calls again with ``resume=True``, and the
# query goes on where it stopped; the bucket queue's size wanted is ``io[IO_NEED]``),
# or ``ONE_BAD_START`` / ``ONE_BAD_GOAL``. ``cells`` is the path (empty unless found),
# a new array, not writeable (:func:`read_only`).
#
# ``io`` (int64) is the workspace's own state block (:attr:`.space.Workspace.state`):
# slot ``IO_GEN`` is its generation stamp, which every planner using the workspace
# shares (``Workspace.gen`` reads it), so nothing is synchronised per call; the
# padded endpoints, the size a buffer must grow to, and the batch driver's state
# (``ctr``, ``qs``) of a query under way follow. ``par`` (float64) holds the planner's
# parameters, integers included (all small, exact in a double).
#
# The search is the batch driver's (the same code, one query), so the answers are
# those of :func:`jps_batch` / :func:`best_first_batch` / :func:`bucket_first_batch`.

IO_GEN, IO_S, IO_T, IO_NEED = range(4)
IO_CTR = 8
IO_QS = IO_CTR + 16
IO_SIZE = IO_QS + QS_SIZE
assert IO_GEN == 0 and IO_SIZE <= STATE_SIZE  # Workspace.state's layout: gen first
#: The first item of a one-query entry's answer.
ONE_FOUND, ONE_NO_PATH, ONE_GROW, ONE_BAD_START, ONE_BAD_GOAL = range(5)


@njit(**_C)
def _one_state(occ: Any, io: Any, sx: int, sy: int, gx: int, gy: int,
               resume: bool) -> Any:  # pragma: no cover - compiled
    """Check and index the endpoints, start (or resume) the query; the driver's arrays.

    Returns ``(bad, starts, goals, ctr, qs, out_i, out_f, cells, offsets)``; ``bad``
    is 0, or the answer code of an endpoint off the map or on an obstacle. The cell
    buffer starts empty: the driver's first answer asks for its path's exact size
    (counted along the parent links), and the path is that whole new array.
    """
    h, w = occ.shape
    bad = 0
    if not (0 <= sx < w and 0 <= sy < h) or occ[sy, sx]:
        bad = ONE_BAD_START
    elif not (0 <= gx < w and 0 <= gy < h) or occ[gy, gx]:
        bad = ONE_BAD_GOAL
    qs = io[IO_QS:IO_QS + QS_SIZE]
    if not resume and bad == 0:
        io[IO_S] = (sy + 1) * (w + 2) + sx + 1
        io[IO_T] = (gy + 1) * (w + 2) + gx + 1
        qs[:] = 0
        qs[QS_GEN] = io[IO_GEN]
    return (bad, io[IO_S:IO_S + 1], io[IO_T:IO_T + 1], io[IO_CTR:IO_QS], qs,
            np.empty((1, 5), dtype=np.int64), np.empty((1, 3), dtype=np.float64),
            np.empty((0, 2), dtype=np.int64), np.zeros(2, dtype=np.int64))


@njit(**_C)
def _one_answer(code: int, io: Any, qs: Any, out_i: Any, out_f: Any,
                cells: Any) -> Any:  # pragma: no cover - compiled
    """The entry's answer tuple; the stamp kept in the state block."""
    io[IO_GEN] = qs[QS_GEN]
    if code != DONE:
        io[IO_NEED] = qs[QS_NEED]
        return ONE_GROW, 0, 0, 0, np.nan, np.nan, 0.0, read_only(cells[:0])
    return (ONE_FOUND if out_i[0, 0] == FOUND else ONE_NO_PATH, out_i[0, 1], out_i[0, 2],
            out_i[0, 3], out_f[0, 0], out_f[0, 1], out_f[0, 2],
            read_only(cells[: qs[QS_CELLS]]))


@njit(**_C)
def _grown(cells: Any, qs: Any) -> Any:  # pragma: no cover - compiled
    need = qs[QS_NEED]
    bigger = np.empty((max(2 * cells.shape[0], need), 2), dtype=np.int64)
    bigger[: cells.shape[0]] = cells
    return bigger


@njit(**_C)
def jps_one(table: Any, occ: Any, g: Any, parent: Any, seen: Any, keys: Any, vals: Any,
            io: Any, par: Any, sx: int, sy: int, gx: int, gy: int,
            resume: bool) -> Any:  # pragma: no cover - compiled
    """One JPS query (:func:`jps_batch`) from ``(sx, sy)`` to ``(gx, gy)``.

    ``par`` = ``(diag, diag_k, esc, lim, margin, pruning)``.
    """
    # the caller holds these for the whole call (see borrowed)
    table = borrowed(table)
    occ = borrowed(occ)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    keys = borrowed(keys)
    vals = borrowed(vals)
    io = borrowed(io)
    par = borrowed(par)
    bad, starts, goals, ctr, qs, out_i, out_f, cells, offsets = _one_state(
        occ, io, sx, sy, gx, gy, resume)
    if bad:
        return bad, 0, 0, 0, np.nan, np.nan, 0.0, read_only(cells[:0])
    fpar = par[1:2]
    ipar = np.empty(5, dtype=np.int64)
    for k in range(4):
        ipar[k] = np.int64(par[2 + k])
    ipar[4] = 1
    while True:
        code = jps_batch(table, occ.shape[1] + 2, par[0], starts, goals, g, parent, seen,
                         keys, vals, fpar, ipar, ctr, qs, out_i, out_f, cells, offsets)
        if code != GROW_CELLS:
            return _one_answer(code, io, qs, out_i, out_f, cells)
        cells = _grown(cells, qs)


@njit(**_C)
def best_first_one(mask: Any, cost: Any, occ: Any, g: Any, parent: Any, seen: Any, keys: Any,
                   vals: Any, sec: Any, pos: Any, io: Any, par: Any, sx: int, sy: int,
                   gx: int, gy: int, resume: bool) -> Any:  # pragma: no cover - compiled
    """One best-first query (:func:`best_first_batch`) from ``(sx, sy)`` to ``(gx, gy)``.

    ``par`` = ``(diag, wg, wh, diag_k, tie_eps, has_cost, hkind, tie)``.
    """
    # the caller holds these for the whole call (see borrowed)
    mask = borrowed(mask)
    cost = borrowed(cost)
    occ = borrowed(occ)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    keys = borrowed(keys)
    vals = borrowed(vals)
    sec = borrowed(sec)
    pos = borrowed(pos)
    io = borrowed(io)
    par = borrowed(par)
    bad, starts, goals, ctr, qs, out_i, out_f, cells, offsets = _one_state(
        occ, io, sx, sy, gx, gy, resume)
    if bad:
        return bad, 0, 0, 0, np.nan, np.nan, 0.0, read_only(cells[:0])
    fpar = par[1:5]
    ipar = np.empty(3, dtype=np.int64)
    ipar[0] = np.int64(par[6])
    ipar[1] = np.int64(par[7])
    ipar[2] = 1
    has_cost = par[5] != 0.0
    while True:
        code = best_first_batch(mask, cost, has_cost, occ.shape[1] + 2, par[0], starts, goals,
                                g, parent, seen, keys, vals, sec, pos, fpar, ipar, ctr, qs,
                                out_i, out_f, cells, offsets)
        if code != GROW_CELLS:
            return _one_answer(code, io, qs, out_i, out_f, cells)
        cells = _grown(cells, qs)


@njit(**_C)
def bucket_first_one(mask: Any, cost: Any, occ: Any, g: Any, parent: Any, seen: Any,
                     heads: Any, pool_node: Any, pool_next: Any, io: Any, par: Any, sx: int,
                     sy: int, gx: int, gy: int,
                     resume: bool) -> Any:  # pragma: no cover - compiled
    """One bucket-queue query (:func:`bucket_first_batch`) from ``(sx, sy)`` to ``(gx, gy)``.

    ``par`` = ``(diag, wg, wh, diag_k, has_cost, hkind, margin)``. A ``ONE_GROW``
    answer asks for bucket heads to ``io[IO_NEED]`` and a doubled pool.
    """
    # the caller holds these for the whole call (see borrowed)
    mask = borrowed(mask)
    cost = borrowed(cost)
    occ = borrowed(occ)
    g = borrowed(g)
    parent = borrowed(parent)
    seen = borrowed(seen)
    heads = borrowed(heads)
    pool_node = borrowed(pool_node)
    pool_next = borrowed(pool_next)
    io = borrowed(io)
    par = borrowed(par)
    bad, starts, goals, ctr, qs, out_i, out_f, cells, offsets = _one_state(
        occ, io, sx, sy, gx, gy, resume)
    if bad:
        return bad, 0, 0, 0, np.nan, np.nan, 0.0, read_only(cells[:0])
    fpar = par[1:4]
    ipar = np.empty(3, dtype=np.int64)
    ipar[0] = np.int64(par[5])
    ipar[1] = np.int64(par[6])
    ipar[2] = 1
    has_cost = par[4] != 0.0
    while True:
        code = bucket_first_batch(mask, cost, has_cost, occ.shape[1] + 2, par[0], starts,
                                  goals, g, parent, seen, heads, pool_node, pool_next, fpar,
                                  ipar, ctr, qs, out_i, out_f, cells, offsets)
        if code != GROW_CELLS:
            return _one_answer(code, io, qs, out_i, out_f, cells)
        cells = _grown(cells, qs)


@njit(**_C)
def query_indices(occ: Any, cells: Any, idx: Any) -> int:  # pragma: no cover - compiled
    """Padded indices of the cells ``(x, y)`` into ``idx``; the first bad query, or -1.

    A query is bad when its cell is off the map or on an obstacle (``occ[y, x]``).
    """
    h, w = occ.shape
    wp = w + 2
    for i in range(cells.shape[0]):
        x = cells[i, 0]
        y = cells[i, 1]
        if x < 0 or x >= w or y < 0 or y >= h or occ[y, x]:
            return i
        idx[i] = (y + 1) * wp + x + 1
    return -1
