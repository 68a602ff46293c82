"""Compiled search kernels over flat arrays (numba, cached).

The grid is padded with a one-cell blocked border and flattened: padded cell
``(row + 1, col + 1)`` has index ``(row + 1) * wp + col + 1`` with ``wp = width + 2``.
Each cell carries an 8-bit mask of its legal moves (bit ``k`` = direction ``k`` of
``DR``/``DC``), built once per map and move model, so the inner loop has no bounds
checks and no corner tests.

Per-query state is reused across queries through *generation stamps*: ``seen[i] ==
gen`` means node ``i`` was generated in this query (its ``g`` and ``parent`` are
valid), ``seen[i] == gen + 1`` that it is closed. A new query adds 2 to ``gen``
instead of clearing O(N) memory.

Every kernel is *resumable*: it runs until it finds the goal, exhausts the frontier,
reaches ``stop_at`` expansions, or needs a bigger heap/stack, and returns a status
code; all its state lives in the arrays passed in, so the Python driver can check a
time budget, grow a buffer, or report progress between calls and then continue.

Counters (``ctr``, int64):

======  ==============================================================
index   meaning
======  ==============================================================
0       heap / stack / queue size (queue: head)
1       expanded
2       generated (pushes)
3       open count (distinct nodes on the frontier)
4       peak open count
5       expansion-order length
6       queue tail (BFS only)
7       meeting edge, forward side (bidirectional)
8       meeting edge, reverse side (bidirectional)
9       peak of both frontiers together (bidirectional)
======  ==============================================================
"""

from __future__ import annotations

import numpy as np

from navlab.core.jit import njit

# Directions: E, W, S, N, then SE, SW, NE, NW. Straight moves are bits 0-3.
DR = np.array([0, 0, 1, -1, 1, 1, -1, -1], dtype=np.int64)
DC = np.array([1, -1, 0, 0, 1, -1, 1, -1], dtype=np.int64)

FOUND = 0
EXHAUSTED = 1
PAUSED = 2
GROW = 3

H_ZERO, H_MANHATTAN, H_CHEBYSHEV, H_OCTILE, H_EUCLIDEAN = 0, 1, 2, 3, 4

_C = {"cache": True, "nogil": True, "boundscheck": False}


@njit(**_C)
def heuristic(kind, dr, dc, diag_k):  # pragma: no cover - compiled
    """Distance estimate for offsets ``dr``, ``dc`` (non-negative)."""
    if kind == H_ZERO:
        return 0.0
    if kind == H_MANHATTAN:
        return float(dr + dc)
    lo = dr if dr < dc else dc
    if kind == H_CHEBYSHEV:
        return float(dr + dc - lo)
    if kind == H_OCTILE:
        # exact 8-connected free-space distance: (dx + dy) + (min(d, 2) - 2) * min
        return float(dr + dc) + diag_k * lo
    return np.sqrt(float(dr * dr + dc * dc))


@njit(**_C)
def _h_at(i, wp, goal_r, goal_c, kind, diag_k):  # pragma: no cover - compiled
    r = i // wp
    c = i - r * wp
    dr = r - goal_r if r > goal_r else goal_r - r
    dc = c - goal_c if c > goal_c else goal_c - c
    return heuristic(kind, dr, dc, diag_k)


# The priority queues are 4-ary min-heaps: half the depth of a binary heap, and the
# four children of a node are adjacent in memory, so a pop touches fewer cache lines
# (A* 1.3-1.8x faster than on a binary heap, timed kernel against kernel on the
# benchmark's 1024x1024 maps). Children of ``i`` are ``4i + 1 .. 4i + 4``; the parent
# of ``i`` is ``(i - 1) >> 2``. These functions serve JPS, bidirectional search and the
# (f, -g) tie heap; the best-first kernel writes its own indexed copy out in full.
_I = dict(_C, inline="always")


@njit(**_I)
def heap_push(keys, vals, n, key, val):  # pragma: no cover - compiled
    """Push below entries of an equal key onto a heap of ``n`` entries; returns the new size."""
    i = n
    while i > 0:
        p = (i - 1) >> 2
        if keys[p] <= key:
            break
        keys[i] = keys[p]
        vals[i] = vals[p]
        i = p
    keys[i] = key
    vals[i] = val
    return n + 1


@njit(**_I)
def heap_pop(keys, vals, n):  # pragma: no cover - compiled
    """Remove the root of a heap of ``n > 0`` entries; returns the new size."""
    n -= 1
    key = keys[n]
    val = vals[n]
    i = 0
    while True:
        c = 4 * i + 1
        if c >= n:
            break
        # the least of the (up to four) children; the first one among equals
        best = c
        bk = keys[c]
        end = c + 4 if c + 4 <= n else n
        for j in range(c + 1, end):
            if keys[j] < bk:
                bk = keys[j]
                best = j
        if bk >= key:
            break
        keys[i] = bk
        vals[i] = vals[best]
        i = best
    if n > 0:
        keys[i] = key
        vals[i] = val
    return n


@njit(**_I)
def heap_push_tie(keys, sec, vals, n, key, s, val):  # pragma: no cover - compiled
    """Push onto a min-heap ordered by ``(key, sec)``; returns the new size."""
    i = n
    while i > 0:
        p = (i - 1) >> 2
        kp = keys[p]
        if kp < key or (kp == key and sec[p] <= s):
            break
        keys[i] = kp
        sec[i] = sec[p]
        vals[i] = vals[p]
        i = p
    keys[i] = key
    sec[i] = s
    vals[i] = val
    return n + 1


@njit(**_I)
def heap_pop_tie(keys, sec, vals, n):  # pragma: no cover - compiled
    """Remove the root of a ``(key, sec)`` heap of ``n > 0`` entries; returns the new size."""
    n -= 1
    key = keys[n]
    s = sec[n]
    val = vals[n]
    i = 0
    while True:
        c = 4 * i + 1
        if c >= n:
            break
        best = c
        bk = keys[c]
        bs = sec[c]
        end = c + 4 if c + 4 <= n else n
        for j in range(c + 1, end):
            kj = keys[j]
            if kj < bk or (kj == bk and sec[j] < bs):
                bk = kj
                bs = sec[j]
                best = j
        if bk > key or (bk == key and bs >= s):
            break
        keys[i] = bk
        sec[i] = bs
        vals[i] = vals[best]
        i = best
    if n > 0:
        keys[i] = key
        sec[i] = s
        vals[i] = val
    return n


@njit(**_C)
def _step_cost(i, j, k, cost, has_cost, diag):  # pragma: no cover - compiled
    d = 1.0 if k < 4 else diag
    if has_cost:
        return d * 0.5 * (cost[i] + cost[j])
    return d


@njit(**_C)
def _offsets(wp, diag):  # pragma: no cover - compiled
    """Flat index offset and step length of each direction."""
    off = np.empty(8, dtype=np.int64)
    step = np.empty(8, dtype=np.float64)
    for k in range(8):
        off[k] = DR[k] * wp + DC[k]
        step[k] = 1.0 if k < 4 else diag
    return off, step


@njit(**_C)
def best_first(
    mask, cost, has_cost, wp, diag, goal,
    g, parent, seen, gen, hkeys, hvals, hsec, pos, ctr,
    wg, wh, hkind, diag_k, tie, tie_eps, stop_at, order, record,
):  # pragma: no cover - compiled
    """Best-first search on ``f = wg * g + wh * h`` (one kernel, four planners).

    Dijkstra is ``(1, 0)``, A* ``(1, 1)``, weighted A* ``(1, w)``, greedy best-first
    ``(0, 1)``. Closed nodes are never reopened, which keeps A* optimal for
    consistent heuristics and weighted A* within its weight of optimal.

    The frontier is an *indexed* 4-ary heap: ``pos[v]`` is the slot of open node
    ``v``, so a better path to an open node lowers its key in place (decrease-key)
    instead of pushing a second entry. The heap then holds each open node once
    (its size is the open count) and every pop is a real expansion: 1.2-1.5x faster
    than lazy deletion on the 1024x1024 benchmark maps, where A* improves an open
    node for about every second expansion. ``tie_eps < 0`` sifts a key above equal
    keys (newest first among ties). Where every ``f`` is an integer, ``tie_eps > 0``
    breaks ties toward larger ``g`` through the key ``f - tie_eps * g`` (with
    ``tie_eps * g < 1/2``, distinct ``f`` keep their order). With ``tie`` the heap
    is ordered by ``(f, -g)`` instead (``hsec``), on the heap functions with lazy
    deletion: the rare, exact-ties path.

    The heap's sifts are written out here rather than called: numba's calls, even
    inlined ones, cost this loop 10-30% (measured on the 1024x1024 benchmark maps).
    Counters live in locals during the loop and go back to ``ctr`` on return.
    """
    goal_r = goal // wp
    goal_c = goal - goal_r * wp
    closed = gen + np.uint32(1)
    cap = hkeys.shape[0]
    off, step = _offsets(wp, diag)
    n = ctr[0]
    expanded = ctr[1]
    generated = ctr[2]
    n_open = ctr[3]
    peak = ctr[4]
    n_order = ctr[5]
    use_h = wh != 0.0
    lifo = tie_eps < 0.0
    status = EXHAUSTED
    while n > 0:
        if expanded >= stop_at:
            status = PAUSED
            break
        if n + 8 > cap:
            status = GROW
            break
        cur = hvals[0]
        if tie:
            n = heap_pop_tie(hkeys, hsec, hvals, n)
            if seen[cur] == closed:
                continue  # a stale entry (lazy deletion)
        else:
            # pop: sift the last entry down from the root, keeping pos up to date
            n -= 1
            key = hkeys[n]
            val = hvals[n]
            i = 0
            while True:
                ch = 4 * i + 1
                if ch >= n:
                    break
                best = ch
                bk = hkeys[ch]
                end = ch + 4 if ch + 4 <= n else n
                for j in range(ch + 1, end):
                    if hkeys[j] < bk:
                        bk = hkeys[j]
                        best = j
                if bk >= key:
                    break
                hkeys[i] = bk
                v = hvals[best]
                hvals[i] = v
                pos[v] = i
                i = best
            if n > 0:
                hkeys[i] = key
                hvals[i] = val
                pos[val] = i
        seen[cur] = closed
        expanded += 1
        n_open -= 1
        if record:
            order[n_order] = cur
            n_order += 1
        if cur == goal:
            status = FOUND
            break
        m = mask[cur]
        gcur = g[cur]
        r = cur // wp
        c = cur - r * wp
        for k in range(8):
            if not (m >> k) & 1:
                continue
            nb = cur + off[k]
            s = seen[nb]
            if s == closed:
                continue
            if has_cost:
                ng = gcur + step[k] * 0.5 * (cost[cur] + cost[nb])
            else:
                ng = gcur + step[k]
            if s == gen:
                if ng >= g[nb]:
                    continue
                g[nb] = ng
                parent[nb] = cur
                if wg == 0.0:
                    continue  # greedy: the key (h) did not change
                i = pos[nb]  # decrease-key: sift up from the node's slot
            else:
                seen[nb] = gen
                g[nb] = ng
                parent[nb] = cur
                n_open += 1
                if n_open > peak:
                    peak = n_open
                i = n  # push: sift up from a new slot at the end
            f = wg * ng
            if use_h:
                dr = r + DR[k] - goal_r
                dc = c + DC[k] - goal_c
                f += wh * heuristic(hkind, abs(dr), abs(dc), diag_k)
            generated += 1
            if tie:
                n = heap_push_tie(hkeys, hsec, hvals, n, f, -ng, nb)
                continue
            if i == n:
                n += 1
            if tie_eps > 0.0:
                f -= tie_eps * ng
            while i > 0:
                p = (i - 1) >> 2
                kp = hkeys[p]
                if kp < f or (kp == f and not lifo):
                    break
                hkeys[i] = kp
                v = hvals[p]
                hvals[i] = v
                pos[v] = i
                i = p
            hkeys[i] = f
            hvals[i] = nb
            pos[nb] = i
    ctr[0] = n
    ctr[1] = expanded
    ctr[2] = generated
    ctr[3] = n_open
    ctr[4] = peak
    ctr[5] = n_order
    return status


@njit(**_C)
def bucket_first(
    mask, has_cost, cost, wp, diag, goal,
    g, parent, seen, gen, heads, pool_node, pool_next, ctr,
    wg, wh, hkind, diag_k, margin, stop_at, order, record,
):  # pragma: no cover - compiled
    """Best-first search with a bucket queue of unit-width buckets (``floor(f)``).

    Exact in two cases. Where every step costs an integer and the heuristic is
    integer-valued (unit steps with manhattan, chebyshev or octile-with-diagonal-1),
    ``f`` takes integer values and a bucket per value is an exact priority queue.
    For Dijkstra (``wg = 1, wh = 0``) on any of navlab's graphs every move costs at
    least 1, the bucket width: a node's best predecessor always lies in a lower
    bucket, so each bucket can be settled in any order and every node is still
    closed with its optimal ``g`` (Dial, 1969; Delta-stepping with Delta <= the
    lightest edge). Buckets are stacks (newest first, the LIFO tie-breaking of the
    heap kernel); push and pop are O(1).
    ``heads[f]`` is the first pool entry of bucket ``f``; entries are recycled
    through a free list (``ctr[10]``, its length ``ctr[15]``); ``ctr[11]`` is the
    lowest bucket that may be non-empty, ``ctr[12]`` the number of live entries,
    ``ctr[13]`` the highest bucket used (so the driver can clear ``heads`` cheaply),
    ``ctr[14]`` the pool entries ever used. Before each expansion it returns ``GROW``
    unless the pool has room for 8 entries and ``heads`` for keys up to
    ``ctr[13] + margin`` (``margin`` bounds the key increase of one move), so an
    expansion is never cut short.
    """
    goal_r = goal // wp
    goal_c = goal - goal_r * wp
    closed = gen + np.uint32(1)
    nheads = heads.shape[0]
    cap = pool_node.shape[0]
    off, step = _offsets(wp, diag)
    expanded = ctr[1]
    generated = ctr[2]
    n_open = ctr[3]
    peak = ctr[4]
    n_order = ctr[5]
    free_list = ctr[10]
    low = ctr[11]
    live = ctr[12]
    high = ctr[13]
    n_pool = ctr[14]
    n_free = ctr[15]
    use_h = wh != 0.0
    status = EXHAUSTED
    while live > 0:
        if expanded >= stop_at:
            status = PAUSED
            break
        if (cap - n_pool) + n_free < 8 or high + margin >= nheads:
            status = GROW
            break
        while heads[low] < 0:
            low += 1
        e = heads[low]
        heads[low] = pool_next[e]
        cur = pool_node[e]
        pool_next[e] = free_list
        free_list = e
        n_free += 1
        live -= 1
        if seen[cur] == closed:
            continue
        seen[cur] = closed
        expanded += 1
        n_open -= 1
        if record:
            order[n_order] = cur
            n_order += 1
        if cur == goal:
            status = FOUND
            break
        m = mask[cur]
        gcur = g[cur]
        r = cur // wp
        c = cur - r * wp
        for k in range(8):
            if not (m >> k) & 1:
                continue
            nb = cur + off[k]
            s = seen[nb]
            if s == closed:
                continue
            if has_cost:
                ng = gcur + step[k] * 0.5 * (cost[cur] + cost[nb])
            else:
                ng = gcur + step[k]
            if s == gen:
                if ng >= g[nb]:
                    continue
            f = wg * ng
            if use_h:
                dr = r + DR[k] - goal_r
                dc = c + DC[k] - goal_c
                f += wh * heuristic(hkind, abs(dr), abs(dc), diag_k)
            key = np.int64(f)  # floor: f >= 0
            if s != gen:
                seen[nb] = gen
                n_open += 1
                if n_open > peak:
                    peak = n_open
            g[nb] = ng
            parent[nb] = cur
            if free_list >= 0:
                e = free_list
                free_list = pool_next[e]
                n_free -= 1
            else:
                e = n_pool
                n_pool += 1
            pool_node[e] = nb
            pool_next[e] = heads[key]
            heads[key] = e
            live += 1
            if key < low:
                low = key
            if key > high:
                high = key
            generated += 1
    ctr[1] = expanded
    ctr[2] = generated
    ctr[3] = n_open
    ctr[4] = peak
    ctr[5] = n_order
    ctr[10] = free_list
    ctr[11] = low
    ctr[12] = live
    ctr[13] = high
    ctr[14] = n_pool
    ctr[15] = n_free
    return status


@njit(**_C)
def breadth_first(
    mask, cost, has_cost, wp, diag, goal,
    g, parent, seen, gen, queue, ctr, stop_at, order, record,
):  # pragma: no cover - compiled
    """Breadth-first search (FIFO): fewest moves, whatever they cost.

    Every node enters the queue once, so ``queue`` needs at most one slot per cell;
    ``ctr[0]`` is the head and ``ctr[6]`` the tail.
    """
    closed = gen + np.uint32(1)
    while ctr[0] < ctr[6]:
        if ctr[1] >= stop_at:
            return PAUSED
        cur = queue[ctr[0]]
        ctr[0] += 1
        seen[cur] = closed
        ctr[1] += 1
        ctr[3] -= 1
        if record:
            order[ctr[5]] = cur
            ctr[5] += 1
        if cur == goal:
            return FOUND
        m = mask[cur]
        for k in range(8):
            if not (m >> k) & 1:
                continue
            nb = cur + DR[k] * wp + DC[k]
            s = seen[nb]
            if s == gen or s == closed:
                continue
            seen[nb] = gen
            g[nb] = g[cur] + _step_cost(cur, nb, k, cost, has_cost, diag)
            parent[nb] = cur
            queue[ctr[6]] = nb
            ctr[6] += 1
            ctr[2] += 1
            ctr[3] += 1
            if ctr[3] > ctr[4]:
                ctr[4] = ctr[3]
    return EXHAUSTED


@njit(**_C)
def depth_first(
    mask, cost, has_cost, wp, diag, goal,
    g, parent, seen, gen, stack, ctr, stop_at, order, record,
):  # pragma: no cover - compiled
    """Depth-first search (LIFO), graph version: a node is expanded at most once.

    A node may sit on the stack more than once; its parent is the last node that
    pushed it, which is the entry popped first, so the parent chain is always a
    path of expanded nodes back to the start. Neighbours are pushed in reverse
    direction order so that direction 0 is tried first.
    """
    closed = gen + np.uint32(1)
    cap = stack.shape[0]
    while ctr[0] > 0:
        if ctr[1] >= stop_at:
            return PAUSED
        if ctr[0] + 8 > cap:
            return GROW
        ctr[0] -= 1
        cur = stack[ctr[0]]
        if seen[cur] == closed:
            continue
        seen[cur] = closed
        ctr[1] += 1
        ctr[3] -= 1
        if record:
            order[ctr[5]] = cur
            ctr[5] += 1
        if cur == goal:
            return FOUND
        m = mask[cur]
        for kk in range(8):
            k = 7 - kk
            if not (m >> k) & 1:
                continue
            nb = cur + DR[k] * wp + DC[k]
            s = seen[nb]
            if s == closed:
                continue
            if s != gen:
                seen[nb] = gen
                ctr[3] += 1
                if ctr[3] > ctr[4]:
                    ctr[4] = ctr[3]
            g[nb] = g[cur] + _step_cost(cur, nb, k, cost, has_cost, diag)
            parent[nb] = cur
            stack[ctr[0]] = nb
            ctr[0] += 1
            ctr[2] += 1
    return EXHAUSTED


@njit(**_C)
def _clean_top(keys, vals, n, seen, closed):  # pragma: no cover - compiled
    """Drop stale (already closed) entries from the top of a heap; returns the size."""
    while n > 0 and seen[vals[0]] == closed:
        n = heap_pop(keys, vals, n)
    return n


@njit(**_C)
def bidirectional(
    mask, cost, has_cost, wp, diag, start, goal,
    g_f, parent_f, seen_f, keys_f, vals_f, gen_f,
    g_r, parent_r, seen_r, keys_r, vals_r, gen_r,
    ctr_f, ctr_r, best, hkind, diag_k, stop_at, order, record,
):  # pragma: no cover - compiled
    """Bidirectional A* with the average potential (Ikeda et al.; Goldberg & Harrelson).

    Both searches are Dijkstra on reduced costs with ``p_f(v) = (h_goal(v) -
    h_start(v)) / 2`` and ``p_r = -p_f``; with consistent heuristics the reduced
    costs are non-negative, so closed nodes are final, and the search may stop as
    soon as ``top_f + top_r >= mu`` (``mu`` the best meeting cost, ``best[0]``).
    The side with the smaller frontier expands next. With the zero heuristic this is
    bidirectional Dijkstra. ``ctr_f[7], ctr_f[8]`` hold the best meeting edge
    (forward node, reverse node); ``ctr_f[9]`` the peak of both frontiers together.
    """
    sr = start // wp
    sc = start - sr * wp
    gr = goal // wp
    gc = goal - gr * wp
    closed_f = gen_f + np.uint32(1)
    closed_r = gen_r + np.uint32(1)
    cap_f = keys_f.shape[0]
    cap_r = keys_r.shape[0]
    while True:
        ctr_f[0] = _clean_top(keys_f, vals_f, ctr_f[0], seen_f, closed_f)
        ctr_r[0] = _clean_top(keys_r, vals_r, ctr_r[0], seen_r, closed_r)
        if ctr_f[0] == 0 or ctr_r[0] == 0:
            return FOUND if best[0] < np.inf else EXHAUSTED
        if keys_f[0] + keys_r[0] >= best[0]:
            return FOUND
        if ctr_f[1] + ctr_r[1] >= stop_at:
            return PAUSED
        if ctr_f[0] + 8 > cap_f or ctr_r[0] + 8 > cap_r:
            return GROW
        forward = ctr_f[3] <= ctr_r[3]
        if forward:
            g, parent, seen, keys, vals, ctr = g_f, parent_f, seen_f, keys_f, vals_f, ctr_f
            gen, closed = gen_f, closed_f
            g_o, seen_o, gen_o, closed_o = g_r, seen_r, gen_r, closed_r
            sign = 1.0
        else:
            g, parent, seen, keys, vals, ctr = g_r, parent_r, seen_r, keys_r, vals_r, ctr_r
            gen, closed = gen_r, closed_r
            g_o, seen_o, gen_o, closed_o = g_f, seen_f, gen_f, closed_f
            sign = -1.0
        cur = vals[0]
        ctr[0] = heap_pop(keys, vals, ctr[0])
        seen[cur] = closed
        ctr[1] += 1
        ctr[3] -= 1
        if record:
            order[ctr_f[5]] = cur
            ctr_f[5] += 1
        m = mask[cur]
        gcur = g[cur]
        for k in range(8):
            if not (m >> k) & 1:
                continue
            nb = cur + DR[k] * wp + DC[k]
            step = _step_cost(cur, nb, k, cost, has_cost, diag)
            so = seen_o[nb]
            if so == gen_o or so == closed_o:
                total = gcur + step + g_o[nb]
                if total < best[0]:
                    best[0] = total
                    if forward:
                        ctr_f[7] = cur
                        ctr_f[8] = nb
                    else:
                        ctr_f[7] = nb
                        ctr_f[8] = cur
            s = seen[nb]
            if s == closed:
                continue
            ng = gcur + step
            if s == gen:
                if ng >= g[nb]:
                    continue
            else:
                seen[nb] = gen
                ctr[3] += 1
                if ctr[3] > ctr[4]:
                    ctr[4] = ctr[3]
                if ctr_f[3] + ctr_r[3] > ctr_f[9]:
                    ctr_f[9] = ctr_f[3] + ctr_r[3]
            g[nb] = ng
            parent[nb] = cur
            key = ng
            if hkind != H_ZERO:
                p = 0.5 * (
                    _h_at(nb, wp, gr, gc, hkind, diag_k) - _h_at(nb, wp, sr, sc, hkind, diag_k)
                )
                key += sign * p
            ctr[0] = heap_push(keys, vals, ctr[0], key, nb)
            ctr[2] += 1


@njit(**_C)
def trace_parents(parent, node, out):  # pragma: no cover - compiled
    """Write the chain ``node, parent[node], ...`` (until -1) into ``out``; returns its length."""
    n = 0
    while node >= 0:
        out[n] = node
        n += 1
        node = parent[node]
    return n


@njit(**_C)
def fill_segments(jumps, wp):  # pragma: no cover - compiled
    """Expand a chain of straight or diagonal segments (JPS's jump points) into every cell."""
    total = 1
    for i in range(1, jumps.shape[0]):
        dr = abs(jumps[i] // wp - jumps[i - 1] // wp)
        dc = abs(jumps[i] % wp - jumps[i - 1] % wp)
        total += dr if dr > dc else dc
    out = np.empty(total, dtype=np.int64)
    n = 0
    out[n] = jumps[0]
    n += 1
    for i in range(1, jumps.shape[0]):
        a = jumps[i - 1]
        b = jumps[i]
        ar = a // wp
        ac = a - ar * wp
        br = b // wp
        bc = b - br * wp
        dr = (br > ar) - (br < ar)
        dc = (bc > ac) - (bc < ac)
        step = dr * wp + dc
        x = a
        while x != b:
            x += step
            out[n] = x
            n += 1
    return out[:n]


@njit(**_C)
def parent_chain(parent, node):  # pragma: no cover - compiled
    """The chain of ``parent`` links from the root to ``node`` (int64, root first).

    Walked twice (to size the array, then to fill it from the end), so nothing
    proportional to the map is allocated.
    """
    n = 0
    x = node
    while x >= 0:
        n += 1
        x = parent[x]
    chain = np.empty(n, dtype=np.int64)
    x = node
    for i in range(n - 1, -1, -1):
        chain[i] = x
        x = parent[x]
    return chain


@njit(**_C)
def trace_summary(parent, node, wp, diag, cost, has_cost, segments):  # pragma: no cover
    """The path to ``node`` along ``parent`` links: cells, cost and length, in one call.

    ``segments``: the links join jump points, and the cells between are filled in.
    """
    chain = parent_chain(parent, node)
    if segments:
        chain = fill_segments(chain, wp)
    return path_summary(chain, wp, diag, cost, has_cost)


@njit(**_C)
def path_summary(path, wp, diag, cost, has_cost):  # pragma: no cover - compiled
    """Cells ``(x, y)``, cost and geometric length of a path of padded indices, one pass.

    The cost is the cost model's own sum of the moves (``d * (c_a + c_b) / 2`` with a
    cost layer); the length counts straight steps 1 and diagonal steps sqrt 2. The
    cells follow the moves (a division only for the first cell and after a step that
    is not a move within a row's bounds, not one per cell: a division costs tens of
    cycles, microseconds on a path of a few hundred cells).
    """
    n = path.shape[0]
    cells = np.empty((n, 2), dtype=np.int64)
    total = 0.0
    straight = 0
    diagonal = 0
    if n == 0:
        return cells, total, 0.0
    r = path[0] // wp
    c = path[0] - r * wp
    cells[0, 0] = c - 1
    cells[0, 1] = r - 1
    for i in range(1, n):
        step = path[i] - path[i - 1]
        if step == 1:
            c += 1
        elif step == -1:
            c -= 1
        elif step == wp:
            r += 1
        elif step == -wp:
            r -= 1
        elif step == wp + 1:
            r += 1
            c += 1
        elif step == wp - 1:
            r += 1
            c -= 1
        elif step == 1 - wp:
            r -= 1
            c += 1
        elif step == -wp - 1:
            r -= 1
            c -= 1
        else:  # not one move: the cell from its index
            c = -1
        if c < 0 or c >= wp:  # (r, c) keeps r * wp + c == path[i]; off the row: divide
            r = path[i] // wp
            c = path[i] - r * wp
        cells[i, 0] = c - 1
        cells[i, 1] = r - 1
        if step < 0:
            step = -step
        d = 1.0
        if step == 1 or step == wp:
            straight += 1
        else:
            diagonal += 1
            d = diag
        if has_cost:
            d *= 0.5 * (cost[path[i - 1]] + cost[path[i]])
        total += d
    return cells, total, straight + np.sqrt(2.0) * diagonal
