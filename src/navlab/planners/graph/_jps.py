"""Compiled Jump Point Search (numba, cached), the no-corner-cutting variant.

Jump Point Search (Harabor & Grastien, AAAI 2011) prunes the symmetric paths of a
uniform-cost 8-connected grid: from each node it *jumps* in a straight line or a
diagonal until it meets the goal, a dead end, or a node with a *forced neighbour*,
and only such jump points go on the open list. This is the variant for grids where
diagonal moves may not cut corners (both orthogonal neighbours must be free), as in
MovingAI's benchmarks (Harabor & Grastien, ICAPS 2014): there, only straight moves
have forced neighbours.

Rules, travelling in direction ``d`` into cell ``x``:

* straight ``d``: ``x`` is a jump point if a cell beside ``x`` (perpendicular to
  ``d``) is free while the cell beside the previous cell on that side is blocked;
  its successors are then ``d``, the perpendicular move to that side and the
  diagonal between them;
* diagonal ``d = (dr, dc)``: ``x`` is a jump point if a straight jump from ``x``
  along ``(0, dc)`` or ``(dr, 0)`` finds one; its successors are those two straight
  moves and ``d``.

Jumps are looked up, not scanned (the JPS+ idea of Rabin, *Game AI Pro 2*, 2015):
:func:`jump_table` stores, once per map, for every cell and direction, the distance
to the next jump point in that direction (positive) or the number of free steps
before a wall (zero or negative). A query then costs O(1) per successor, plus the
goal tests: a straight jump stops at the goal when the goal lies on its line within
reach; a diagonal jump towards a goal in its quadrant stops where it comes level
with the goal's row or column (a *target* jump point), from which a straight jump
reaches the goal. The jump points are those of scanning JPS, so the path cost is
the same (A*'s optimum); expansion counts differ by the target points only.

The planner runs :func:`jps_search` (below), on a compact copy of the table (int8,
one 8-byte row per cell, an escape code for jumps longer than 127 cells) and by
default with *jump-point pruning* (Harabor & Grastien, ICAPS 2014, their jps2 /
jps2+): a diagonal jump generates the ends of the straight jumps from its
intermediate points directly, instead of stopping at each such point. :func:`jps`
and :func:`jump_table` are the classic kernel on the exact table: the reference the
compact table is tested against, and the "old" rows of ``benchmarks/bench_jps.py``.

Compiled entries for a batch loop (all state in arrays, nothing Python-side):
:func:`jps_query` (one query under a stamp the caller gives; grows the heap and the
path buffer itself and returns them), :func:`jps_batch` (a loop over many queries,
the reference use of :func:`jps_query`), :func:`jps_plan` (one query from Python:
stamp, search, cells, cost and counters in one call). :func:`jps_cells` turns the
parent links into cells, cost and length in one forward pass (every driver's path).

The layout (padded flat grid, move masks, generation stamps, resumable chunks) and
the counters are those of :mod:`navlab.planners.graph._core`.
"""

from __future__ import annotations

import numpy as np

from navlab.core.jit import njit
from navlab.planners.graph._core import (
    _C,
    _I,
    DC,
    DR,
    EXHAUSTED,
    FOUND,
    GROW,
    PAUSED,
    _offsets,
    heap_pop,
    heap_push,
    heuristic,
    parent_chain,
)

# Direction indices (see _core.DR / _core.DC): E=0, W=1, S=2, N=3, SE=4, SW=5, NE=6, NW=7.

# Arguments that compiled callers pass as constants are module globals, not literals in
# the call: numba types a literal argument (``False``, ``1 << 62``) as a Literal type
# and compiles the callee once more for it (seconds for jps_search), where a global has
# the plain type of the call from Python, whose compiled code is then shared.
_NO_STOP = 1 << 62
_NO_RECORD = False
_WRITE = True
_AT_START = 0


@njit(**_C)
def _dir_index(dr, dc):  # pragma: no cover - compiled
    if dr == 0:
        return 0 if dc > 0 else 1
    if dc == 0:
        return 2 if dr > 0 else 3
    if dr > 0:
        return 4 if dc > 0 else 5
    return 6 if dc > 0 else 7


@njit(**_C)
def _straight_jump_point(prev, x, side, free):  # pragma: no cover - compiled
    """Whether ``x``, entered from ``prev``, has a forced neighbour (``side``: the normal)."""
    return (free[x + side] and not free[prev + side]) or (free[x - side] and not free[prev - side])


@njit(**_C)
def jump_table(mask, free, wp, table):  # pragma: no cover - compiled
    """Fill ``table[k, x]``: jump distance from padded cell ``x`` in direction ``k``.

    ``d > 0``: the next jump point is ``d`` steps away (a straight jump point for
    straight ``k``; for diagonal ``k``, the first diagonal step from which a straight
    jump along either component finds one). ``d <= 0``: no jump point; ``-d`` free
    steps before the way is blocked. Each entry follows from its neighbour's one
    step further on, so each direction is one pass in the order that visits that
    neighbour first (descending index for offsets > 0).
    """
    n = mask.shape[0]
    off = np.empty(8, dtype=np.int64)
    for k in range(8):
        off[k] = DR[k] * wp + DC[k]
    for k in range(8):
        step = off[k]
        kh = 0 if DC[k] > 0 else 1
        kv = 2 if DR[k] > 0 else 3
        side = wp if DR[k] == 0 else 1
        for t in range(n):
            x = n - 1 - t if step > 0 else t
            if not (mask[x] >> k) & 1:
                table[k, x] = 0
                continue
            nx = x + step
            if k < 4:
                hit = _straight_jump_point(x, nx, side, free)
            else:
                hit = table[kh, nx] > 0 or table[kv, nx] > 0
            if hit:
                table[k, x] = 1
            else:
                d = table[k, nx]
                table[k, x] = d + 1 if d > 0 else d - 1


@njit(**_C)
def jps(
    mask, free, table, wp, diag, start, goal,
    g, parent, seen, gen, hkeys, hvals, ctr,
    diag_k, stop_at, order, record,
):  # pragma: no cover - compiled
    """A* over jump points with the octile heuristic; uniform costs only.

    ``table`` is the map's :func:`jump_table`.
    """
    goal_r = goal // wp
    goal_c = goal - goal_r * wp
    closed = gen + np.uint32(1)
    cap = hkeys.shape[0]
    off, _ = _offsets(wp, diag)
    n = ctr[0]
    expanded = ctr[1]
    generated = ctr[2]
    n_open = ctr[3]
    peak = ctr[4]
    n_order = ctr[5]
    dirs = np.empty(8, dtype=np.int64)
    status = EXHAUSTED
    while n > 0:
        if expanded >= stop_at:
            status = PAUSED
            break
        if n + 8 > cap:
            status = GROW
            break
        cur = hvals[0]
        n = heap_pop(hkeys, hvals, n)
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
        r = cur // wp
        c = cur - r * wp
        # successor directions, pruned by the direction we arrived in
        nd = 0
        if cur == start:
            for k in range(8):
                dirs[nd] = k
                nd += 1
        else:
            p = parent[cur]
            pr = p // wp
            pc = p - pr * wp
            dr = (r > pr) - (r < pr)
            dc = (c > pc) - (c < pc)
            if dr != 0 and dc != 0:
                dirs[0] = _dir_index(0, dc)
                dirs[1] = _dir_index(dr, 0)
                dirs[2] = _dir_index(dr, dc)
                nd = 3
            else:
                kin = _dir_index(dr, dc)
                dirs[0] = kin
                nd = 1
                prev = cur - off[kin]
                for sgn in (-1, 1):
                    if dr == 0:
                        side = sgn * wp
                        sr, sc = sgn, 0
                    else:
                        side = sgn
                        sr, sc = 0, sgn
                    if free[cur + side] and not free[prev + side]:
                        dirs[nd] = _dir_index(sr, sc)
                        dirs[nd + 1] = _dir_index(dr + sr, dc + sc)
                        nd += 2
        gcur = g[cur]
        for i in range(nd):
            k = dirs[i]
            d = table[k, cur]
            reach = d if d > 0 else -d  # steps this way before a jump point or a wall
            if reach == 0:
                continue
            gr = (goal_r - r) * DR[k]  # goal offsets along the direction (> 0: ahead)
            gc = (goal_c - c) * DC[k]
            jp = -1
            if k < 4:
                # the goal on this line, within reach, ends the jump
                if DR[k] == 0:
                    if goal_r == r and 0 < gc <= reach:
                        jp = goal
                elif goal_c == c and 0 < gr <= reach:
                    jp = goal
            elif gr > 0 and gc > 0:
                # a goal in this quadrant: stop level with its row or column (target point)
                m = gr if gr < gc else gc
                if m <= reach:
                    jp = cur + m * off[k]
            if jp < 0:
                if d <= 0:
                    continue
                jp = cur + d * off[k]
            s = seen[jp]
            if s == closed:
                continue
            jr = jp // wp
            jc = jp - jr * wp
            ar = jr - r if jr > r else r - jr
            ac = jc - c if jc > c else c - jc
            ng = gcur + (ar + ac if k < 4 else diag * ar)
            if s == gen:
                if ng >= g[jp]:
                    continue
            else:
                seen[jp] = gen
                n_open += 1
                if n_open > peak:
                    peak = n_open
            g[jp] = ng
            parent[jp] = cur
            hr = jr - goal_r if jr > goal_r else goal_r - jr
            hc = jc - goal_c if jc > goal_c else goal_c - jc
            n = heap_push(hkeys, hvals, n, ng + heuristic(3, hr, hc, diag_k), jp)
            generated += 1
    ctr[0] = n
    ctr[1] = expanded
    ctr[2] = generated
    ctr[3] = n_open
    ctr[4] = peak
    ctr[5] = n_order
    return status


# --------------------------------------------------------------------------------------
# The compact table and the pruning kernel (jps2+ in Harabor & Grastien's terms).
#
# ``table[x, k]`` (one row of 8 entries per padded cell, so a cell's eight jump
# distances share one 8-byte word) holds the same distances as :func:`jump_table`,
# clipped: an entry ``lim`` or less in magnitude is exact; a longer one is the escape
# code ``esc`` (-128 for int8). The recurrence of the table (each entry is its
# neighbour's one step further on, plus or minus one) makes the escape cheap to
# resolve: ``lim`` steps on, the entry is ``lim`` smaller in magnitude, so a long jump
# reads one more entry per ``lim`` cells (:func:`_jump_long`) and needs no side table.


@njit(**_C)
def jump_table_compact(mask, free, wp, table, lim, esc):  # pragma: no cover - compiled
    """Fill ``table[x, k]`` (shape ``(N, 8)``) with the clipped jump distances.

    The rule is :func:`jump_table`'s; entries beyond ``+-lim`` become ``esc``. The
    exact distances of one direction live in an int32 scratch row while it is built,
    and the diagonal passes need only the sign of the straight ones (a bit per cell
    and direction), so the extra memory is 5 bytes per cell, freed on return.
    """
    n = mask.shape[0]
    row = np.empty(n, dtype=np.int32)
    ahead = np.zeros(n, dtype=np.uint8)  # bit k: straight k has a jump point ahead
    for k in range(8):
        step = DR[k] * wp + DC[k]
        kh = 0 if DC[k] > 0 else 1
        kv = 2 if DR[k] > 0 else 3
        side = wp if DR[k] == 0 else 1
        for t in range(n):
            x = n - 1 - t if step > 0 else t
            if not (mask[x] >> k) & 1:
                row[x] = 0
                continue
            nx = x + step
            if k < 4:
                hit = _straight_jump_point(x, nx, side, free)
            else:
                hit = ((ahead[nx] >> kh) & 1) != 0 or ((ahead[nx] >> kv) & 1) != 0
            if hit:
                row[x] = 1
            else:
                d = row[nx]
                row[x] = d + 1 if d > 0 else d - 1
        for x in range(n):
            v = row[x]
            if k < 4 and v > 0:
                ahead[x] |= np.uint8(1 << k)
            table[x, k] = v if -lim <= v <= lim else esc


@njit(**_C)
def _jump_long(table, x, k, step, esc, lim):  # pragma: no cover - compiled
    """The exact entry of ``x`` in direction ``k`` where the table holds the escape code.

    ``lim`` steps on, the entry is ``lim`` smaller in magnitude: read on ``lim``
    cells at a time until the code ends. Out of line (it is rare): the kernel reads
    the table itself and calls this only for ``esc``.
    """
    total = np.int64(0)
    v = np.int64(esc)
    while v == esc:
        total += lim
        x += lim * step
        v = np.int64(table[x, k])
    return total + v if v > 0 else v - total


@njit(**_I)
def _straight(e, y, yr, yc, ks, step, goal, goal_r, goal_c):  # pragma: no cover - compiled
    """The successor of a straight jump from ``y`` along ``ks``: ``(node, steps)``.

    ``e`` is the exact table entry of ``y`` along ``ks`` (an escape code resolved by
    :func:`_jump_long`). The goal when it lies on the line within reach, else the
    table's jump point; ``(-1, 0)`` when there is neither. Scalars only: an inlined
    helper that takes an array costs an atomic reference-count pair per call.
    """
    reach = e if e > 0 else -e
    if reach == 0:
        return -1, 0
    if DR[ks] == 0:
        if goal_r == yr:
            gc = (goal_c - yc) * DC[ks]
            if 0 < gc <= reach:
                return goal, gc
    elif goal_c == yc:
        gr = (goal_r - yr) * DR[ks]
        if 0 < gr <= reach:
            return goal, gr
    if e > 0:
        return y + e * step, e
    return -1, 0


@njit(**_C)
def jps_search(
    table, wp, diag, diag_k, esc, lim, start, goal,
    g, parent, seen, gen, hkeys, hvals, ctr,
    margin, prune, stop_at, order, record,
):  # pragma: no cover - compiled
    """A* over jump points on a compact table (:func:`jump_table_compact`).

    With ``prune`` (jump-point pruning, Harabor & Grastien, ICAPS 2014: the jps2
    idea) a diagonal jump does not stop at an *intermediate* jump point (a diagonal
    step from which a straight jump finds a jump point): it generates those
    straight jumps' ends directly, as successors of the node being expanded, and
    runs on to the wall. Such a successor's parent link is then a diagonal run
    followed by a straight one; its arrival direction (the straight one) follows
    from the link itself (a link with unequal, both non-zero offsets), so nothing
    is stored per node beyond the parent. Without ``prune`` this is the classic
    rule of :func:`jps` (every intermediate point on the open list).

    The state and the counters are :func:`jps`'s; ``margin`` is the most entries one
    expansion may push (the kernel returns ``GROW`` unless the heap has room for it),
    at most ``8 * min(rows, cols) + 16`` with pruning.
    """
    goal_r = goal // wp
    goal_c = goal - goal_r * wp
    closed = gen + np.uint32(1)
    cap = hkeys.shape[0]
    n = ctr[0]
    expanded = ctr[1]
    generated = ctr[2]
    n_open = ctr[3]
    peak = ctr[4]
    n_order = ctr[5]
    # the direction offsets, unrolled (no per-call allocation)
    o0 = np.int64(1)
    o2 = np.int64(wp)
    status = EXHAUSTED
    while n > 0:
        if expanded >= stop_at:
            status = PAUSED
            break
        if n + margin > cap:
            status = GROW
            break
        cur = hvals[0]
        n -= 1  # heap_pop, by hand (inlined helpers would count references to the arrays)
        _key = hkeys[n]
        _val = hvals[n]
        _i = 0
        while True:
            _c = 4 * _i + 1
            if _c >= n:
                break
            _best = _c
            _bk = hkeys[_c]
            _end = _c + 4 if _c + 4 <= n else n
            for _j in range(_c + 1, _end):
                if hkeys[_j] < _bk:
                    _bk = hkeys[_j]
                    _best = _j
            if _bk >= _key:
                break
            hkeys[_i] = _bk
            hvals[_i] = hvals[_best]
            _i = _best
        if n > 0:
            hkeys[_i] = _key
            hvals[_i] = _val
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
        r = cur // wp
        c = cur - r * wp
        gcur = g[cur]
        # successor directions as a bit set, pruned by the direction of arrival
        dirs = 0
        if cur == start:
            dirs = 0xFF
        else:
            p = parent[cur]
            pr = p // wp
            pc = p - pr * wp
            dr = r - pr
            dc = c - pc
            adr = dr if dr > 0 else -dr
            adc = dc if dc > 0 else -dc
            sr = 1 if dr > 0 else (-1 if dr < 0 else 0)
            sc = 1 if dc > 0 else (-1 if dc < 0 else 0)
            if adr == adc:  # a diagonal arrival: both components and the diagonal
                dirs = ((1 << _dir_index(0, sc)) | (1 << _dir_index(sr, 0))
                        | (1 << _dir_index(sr, sc)))
            else:
                # a straight arrival (a pure straight link, or diagonal-then-straight)
                if adr > adc:
                    sc = 0
                else:
                    sr = 0
                kin = _dir_index(sr, sc)
                dirs = 1 << kin
                prev = cur - (sr * o2 + sc * o0)
                for sgn in (-1, 1):
                    if sr == 0:
                        tr, tc = sgn, 0
                    else:
                        tr, tc = 0, sgn
                    ks = _dir_index(tr, tc)
                    # a forced neighbour: free beside cur, blocked beside prev
                    if table[cur, ks] != 0 and table[prev, ks] == 0:
                        dirs |= (1 << ks) | (1 << _dir_index(sr + tr, sc + tc))
        for k in range(8):
            if not (dirs >> k) & 1:
                continue
            dk_r = DR[k]
            dk_c = DC[k]
            step = dk_r * o2 + dk_c * o0
            if k < 4:
                _e = np.int64(table[cur, k])
                if _e == esc:
                    _e = _jump_long(table, cur, k, step, esc, lim)
                jp, dist = _straight(_e, cur, r, c, k, step, goal, goal_r, goal_c)
                if jp < 0:
                    continue
                _jp = jp
                _s = seen[_jp]
                if _s != closed:
                    _ng = gcur + dist
                    if _s != gen or _ng < g[_jp]:
                        if _s != gen:
                            seen[_jp] = gen
                            n_open += 1
                            if n_open > peak:
                                peak = n_open
                        g[_jp] = _ng
                        parent[_jp] = cur
                        _jr = r + dist * dk_r
                        _jc = c + dist * dk_c
                        _hr = _jr - goal_r if _jr > goal_r else goal_r - _jr
                        _hc = _jc - goal_c if _jc > goal_c else goal_c - _jc
                        _key = _ng + heuristic(3, _hr, _hc, diag_k)
                        _i = n  # heap_push, by hand
                        while _i > 0:
                            _p = (_i - 1) >> 2
                            if hkeys[_p] <= _key:
                                break
                            hkeys[_i] = hkeys[_p]
                            hvals[_i] = hvals[_p]
                            _i = _p
                        hkeys[_i] = _key
                        hvals[_i] = _jp
                        n += 1
                        generated += 1
                continue
            gr = (goal_r - r) * dk_r  # goal offsets along the direction (> 0: ahead)
            gc = (goal_c - c) * dk_c
            tgt = (gr if gr < gc else gc) if (gr > 0 and gc > 0) else -1
            kh = 0 if dk_c > 0 else 1
            kv = 2 if dk_r > 0 else 3
            sh = dk_c * o0
            sv = dk_r * o2
            if not prune:
                d = np.int64(table[cur, k])
                if d == esc:
                    d = _jump_long(table, cur, k, step, esc, lim)
                reach = d if d > 0 else -d
                jp = -1
                if 0 < tgt <= reach:
                    jp = cur + tgt * step  # the target point, level with the goal
                    dist = tgt
                elif d > 0:
                    jp = cur + d * step
                    dist = d
                if jp < 0:
                    continue
                _jp = jp
                _s = seen[_jp]
                if _s != closed:
                    _ng = gcur + diag * dist
                    if _s != gen or _ng < g[_jp]:
                        if _s != gen:
                            seen[_jp] = gen
                            n_open += 1
                            if n_open > peak:
                                peak = n_open
                        g[_jp] = _ng
                        parent[_jp] = cur
                        _jr = r + dist * dk_r
                        _jc = c + dist * dk_c
                        _hr = _jr - goal_r if _jr > goal_r else goal_r - _jr
                        _hc = _jc - goal_c if _jc > goal_c else goal_c - _jc
                        _key = _ng + heuristic(3, _hr, _hc, diag_k)
                        _i = n  # heap_push, by hand
                        while _i > 0:
                            _p = (_i - 1) >> 2
                            if hkeys[_p] <= _key:
                                break
                            hkeys[_i] = hkeys[_p]
                            hvals[_i] = hvals[_p]
                            _i = _p
                        hkeys[_i] = _key
                        hvals[_i] = _jp
                        n += 1
                        generated += 1
                continue
            # pruning: walk the diagonal from one intermediate point to the next
            steps = 0
            y = cur
            while True:
                d = np.int64(table[y, k])
                if d == esc:
                    d = _jump_long(table, y, k, step, esc, lim)
                run = d if d > 0 else -d
                if run == 0:
                    break
                if tgt > steps and tgt <= steps + run and (d <= 0 or tgt < steps + d):
                    # the target point comes first: the goal is one straight run away
                    t = cur + tgt * step
                    jp = -1
                    if gr == gc:
                        jp = t  # the goal itself, on the diagonal
                        dist = 0
                    else:
                        tr = r + tgt * dk_r
                        tc = c + tgt * dk_c
                        if gr < gc:
                            _e = np.int64(table[t, kh])
                            if _e == esc:
                                _e = _jump_long(table, t, kh, sh, esc, lim)
                            q, dist = _straight(_e, t, tr, tc, kh, sh, goal, goal_r, goal_c)
                        else:
                            _e = np.int64(table[t, kv])
                            if _e == esc:
                                _e = _jump_long(table, t, kv, sv, esc, lim)
                            q, dist = _straight(_e, t, tr, tc, kv, sv, goal, goal_r, goal_c)
                        if q == goal:
                            jp = goal
                    if jp >= 0:
                        _jp = jp
                        _s = seen[_jp]
                        if _s != closed:
                            _ng = gcur + diag * tgt + dist
                            if _s != gen or _ng < g[_jp]:
                                if _s != gen:
                                    seen[_jp] = gen
                                    n_open += 1
                                    if n_open > peak:
                                        peak = n_open
                                g[_jp] = _ng
                                parent[_jp] = cur
                                _jr = goal_r
                                _jc = goal_c
                                _hr = _jr - goal_r if _jr > goal_r else goal_r - _jr
                                _hc = _jc - goal_c if _jc > goal_c else goal_c - _jc
                                _key = _ng + heuristic(3, _hr, _hc, diag_k)
                                _i = n  # heap_push, by hand
                                while _i > 0:
                                    _p = (_i - 1) >> 2
                                    if hkeys[_p] <= _key:
                                        break
                                    hkeys[_i] = hkeys[_p]
                                    hvals[_i] = hvals[_p]
                                    _i = _p
                                hkeys[_i] = _key
                                hvals[_i] = _jp
                                n += 1
                                generated += 1
                    if gr == gc:
                        break  # nothing beyond the goal on this diagonal is needed
                if d <= 0:
                    break
                steps += d
                y += d * step
                if y == goal:
                    _jp = y
                    _s = seen[_jp]
                    if _s != closed:
                        _ng = gcur + diag * steps
                        if _s != gen or _ng < g[_jp]:
                            if _s != gen:
                                seen[_jp] = gen
                                n_open += 1
                                if n_open > peak:
                                    peak = n_open
                            g[_jp] = _ng
                            parent[_jp] = cur
                            _jr = goal_r
                            _jc = goal_c
                            _hr = _jr - goal_r if _jr > goal_r else goal_r - _jr
                            _hc = _jc - goal_c if _jc > goal_c else goal_c - _jc
                            _key = _ng + heuristic(3, _hr, _hc, diag_k)
                            _i = n  # heap_push, by hand
                            while _i > 0:
                                _p = (_i - 1) >> 2
                                if hkeys[_p] <= _key:
                                    break
                                hkeys[_i] = hkeys[_p]
                                hvals[_i] = hvals[_p]
                                _i = _p
                            hkeys[_i] = _key
                            hvals[_i] = _jp
                            n += 1
                            generated += 1
                    break
                yr = r + steps * dk_r
                yc = c + steps * dk_c
                gy = gcur + diag * steps
                for ks in (kh, kv):
                    ss = sh if ks == kh else sv
                    _e = np.int64(table[y, ks])
                    if _e == esc:
                        _e = _jump_long(table, y, ks, ss, esc, lim)
                    q, dist = _straight(_e, y, yr, yc, ks, ss, goal, goal_r, goal_c)
                    if q < 0:
                        continue
                    if ks == kh:
                        qr, qc = yr, yc + dist * dk_c
                    else:
                        qr, qc = yr + dist * dk_r, yc
                    _jp = q
                    _s = seen[_jp]
                    if _s != closed:
                        _ng = gy + dist
                        if _s != gen or _ng < g[_jp]:
                            if _s != gen:
                                seen[_jp] = gen
                                n_open += 1
                                if n_open > peak:
                                    peak = n_open
                            g[_jp] = _ng
                            parent[_jp] = cur
                            _jr = qr
                            _jc = qc
                            _hr = _jr - goal_r if _jr > goal_r else goal_r - _jr
                            _hc = _jc - goal_c if _jc > goal_c else goal_c - _jc
                            _key = _ng + heuristic(3, _hr, _hc, diag_k)
                            _i = n  # heap_push, by hand
                            while _i > 0:
                                _p = (_i - 1) >> 2
                                if hkeys[_p] <= _key:
                                    break
                                hkeys[_i] = hkeys[_p]
                                hvals[_i] = hvals[_p]
                                _i = _p
                            hkeys[_i] = _key
                            hvals[_i] = _jp
                            n += 1
                            generated += 1
    ctr[0] = n
    ctr[1] = expanded
    ctr[2] = generated
    ctr[3] = n_open
    ctr[4] = peak
    ctr[5] = n_order
    return status


@njit(**_C)
def jps_path_length(parent, goal, wp):  # pragma: no cover - compiled
    """Cells on the path to ``goal`` along ``parent`` links (jump points), filled in."""
    total = 1
    b = goal
    a = parent[b]
    while a >= 0:
        dr = b // wp - a // wp
        dc = b % wp - a % wp
        dr = dr if dr > 0 else -dr
        dc = dc if dc > 0 else -dc
        total += dr if dr > dc else dc
        b = a
        a = parent[b]
    return total


@njit(**_C)
def jps_cells(parent, goal, wp, diag, cells, at, write):  # pragma: no cover - compiled
    """Cost, length and cell count of the path to ``goal``; with ``write``, its cells too.

    One forward pass over the parent links (jump points), each a diagonal run then a
    straight run (the form of every link :func:`jps_search` makes): with ``write``,
    the cells ``(x, y)``, root first, go into ``cells[at:at + count]`` (it needs
    :func:`jps_path_length` rows from ``at``), each a step from the one before, so
    there is no division per cell and no index array. The cost is summed move by move
    from the start: the same additions in the same order as :func:`._core.path_summary`
    over the path :func:`jps_fill` writes, so it is equal to the bit. Only the jump
    points are stored.
    """
    pts = parent_chain(parent, goal)
    m = pts.shape[0]
    total = 0.0
    straight = 0
    diagonal = 0
    ar = pts[0] // wp
    ac = pts[0] - ar * wp
    n = at
    if write:
        cells[n, 0] = ac - 1
        cells[n, 1] = ar - 1
    n += 1
    for j in range(1, m):
        b = pts[j]
        br = b // wp
        bc = b - br * wp
        sr = 1 if br > ar else (-1 if br < ar else 0)
        sc = 1 if bc > ac else (-1 if bc < ac else 0)
        adr = br - ar if br > ar else ar - br
        adc = bc - ac if bc > ac else ac - bc
        nd = adr if adr < adc else adc
        ns = (adr if adr > adc else adc) - nd
        for _ in range(nd):
            total += diag
        for _ in range(ns):
            total += 1.0
        if write:
            r = ar
            c = ac
            for _ in range(nd):
                r += sr
                c += sc
                cells[n, 0] = c - 1
                cells[n, 1] = r - 1
                n += 1
            # the straight run: along the rows or the columns, whichever is longer
            tr = sr if adr > adc else 0
            tc = 0 if adr > adc else sc
            for _ in range(ns):
                r += tr
                c += tc
                cells[n, 0] = c - 1
                cells[n, 1] = r - 1
                n += 1
        else:
            n += nd + ns
        diagonal += nd
        straight += ns
        ar = br
        ac = bc
    return total, straight + np.sqrt(2.0) * diagonal, n - at


@njit(**_C)
def jps_fill(parent, goal, wp, out):  # pragma: no cover - compiled
    """Write the path to ``goal`` (padded indices, root first) into ``out[:m]``; returns ``m``.

    ``out`` needs :func:`jps_path_length` slots. Each parent link is a diagonal run
    followed by a straight one (either may be empty): the form of every link that
    :func:`jps_search` makes, with or without pruning.
    """
    m = jps_path_length(parent, goal, wp)
    i = m - 1
    out[i] = goal
    b = goal
    a = parent[b]
    while a >= 0:
        ar = a // wp
        ac = a - ar * wp
        br = b // wp
        bc = b - br * wp
        sr = 1 if br > ar else (-1 if br < ar else 0)
        sc = 1 if bc > ac else (-1 if bc < ac else 0)
        adr = br - ar if br > ar else ar - br
        adc = bc - ac if bc > ac else ac - bc
        # walk back from b: the straight part first, then the diagonal
        x = b
        if adr > adc:
            for _ in range(adr - adc):
                x -= sr * wp
                i -= 1
                out[i] = x
        else:
            for _ in range(adc - adr):
                x -= sc
                i -= 1
                out[i] = x
        dstep = sr * wp + sc
        for _ in range(adr if adr < adc else adc):
            x -= dstep
            i -= 1
            out[i] = x
        b = a
        a = parent[b]
    return m


@njit(**_C)
def next_gen(seen, gen):  # pragma: no cover - compiled
    """The next generation stamp after ``gen`` (by 2), clearing ``seen`` on wrap-around."""
    if gen >= np.uint32(0xFFFFFFF0):
        seen[:] = 0
        gen = np.uint32(0)
    return np.uint32(gen + np.uint32(2))


@njit(**_C)
def jps_begin(start, g, parent, seen, gen, hkeys, hvals, ctr):  # pragma: no cover
    """Start a query from ``start``: the source generated under stamp ``gen``, on the heap."""
    g[start] = 0.0
    parent[start] = -1
    seen[start] = gen
    hkeys[0] = 0.0
    hvals[0] = start
    ctr[0] = 1  # heap size
    ctr[1] = 0  # expanded
    ctr[2] = 1  # generated
    ctr[3] = 1  # open
    ctr[4] = 1  # peak open
    ctr[5] = 0  # order length


_NO_ORDER = np.empty(1, dtype=np.int32)


@njit(**_C)
def jps_path_cost(idx, m, wp, diag):  # pragma: no cover - compiled
    """The cost of the filled path ``idx[:m]``, summed move by move from the start.

    The order of ``_core.path_summary``, so a batch answer equals ``plan``'s to the bit.
    """
    total = 0.0
    for i in range(1, m):
        s = idx[i] - idx[i - 1]
        if s == 1 or s == -1 or s == wp or s == -wp:
            total += 1.0
        else:
            total += diag
    return total


@njit(**_C)
def jps_run(
    table, wp, diag, diag_k, esc, lim, margin, prune, start, goal,
    g, parent, seen, gen, hkeys, hvals, ctr,
):  # pragma: no cover - compiled
    """Begin a query and search to its end, growing the heap: ``(status, hkeys, hvals)``."""
    jps_begin(start, g, parent, seen, gen, hkeys, hvals, ctr)
    order = np.empty(1, dtype=np.int32)
    while True:
        if hkeys.shape[0] < ctr[0] + margin + 1:
            cap = 2 * hkeys.shape[0]
            while cap < ctr[0] + margin + 1:
                cap *= 2
            nk = np.empty(cap, dtype=hkeys.dtype)
            nv = np.empty(cap, dtype=hvals.dtype)
            nk[: hkeys.shape[0]] = hkeys
            nv[: hvals.shape[0]] = hvals
            hkeys = nk
            hvals = nv
        status = jps_search(table, wp, diag, diag_k, esc, lim, start, goal, g, parent, seen,
                            gen, hkeys, hvals, ctr, margin, prune, _NO_STOP, order,
                            _NO_RECORD)
        if status != GROW:
            break
    return status, hkeys, hvals


@njit(**_C)
def jps_query(
    table, wp, diag, diag_k, esc, lim, margin, prune, start, goal,
    g, parent, seen, gen, hkeys, hvals, ctr, scratch,
):  # pragma: no cover - compiled
    """One unbounded query, callable from compiled code: ``(status, hkeys, hvals, scratch, m)``.

    The per-query entry for a compiled batch loop. All state lives in the arrays
    passed in: ``g`` (float64), ``parent`` (int32), ``seen`` (uint32) of one slot
    per padded cell, the heap ``hkeys`` (float64) / ``hvals`` (int32), ``ctr``
    (int64, 6 or more slots), and ``scratch`` (int64) for the path. The caller gives
    each query a fresh stamp ``gen`` (:func:`next_gen`, in compiled code too) and
    nothing else needs resetting. The heap and the scratch buffer are grown here
    when they are too small (a new array, returned: keep the returned ones for the
    next query). On ``FOUND`` the path, padded indices root first, is
    ``scratch[:m]`` (``m = 0`` otherwise); counters are in ``ctr`` (``ctr[1]``
    expanded, ``ctr[2]`` generated, ``ctr[4]`` peak open).
    """
    status, hkeys, hvals = jps_run(table, wp, diag, diag_k, esc, lim, margin, prune, start,
                                   goal, g, parent, seen, gen, hkeys, hvals, ctr)
    m = 0
    if status == FOUND:
        m = jps_path_length(parent, goal, wp)
        if scratch.shape[0] < m:
            scratch = np.empty(2 * m, dtype=np.int64)
        jps_fill(parent, goal, wp, scratch)
    return status, hkeys, hvals, scratch, m


@njit(**_C)
def jps_batch(
    table, wp, diag, diag_k, esc, lim, margin, prune, starts, goals,
    g, parent, seen, gen, hkeys, hvals, cost, expanded, paths,
):  # pragma: no cover - compiled
    """Many queries in one call (padded start/goal indices): a reference batch loop.

    Writes ``cost`` (inf: no path) and ``expanded`` per query; with ``paths``, also
    returns every path's padded indices concatenated with offsets (``off[i]:off[i+1]``).
    Returns ``(gen, hkeys, hvals, flat, off)``: the last stamp used and the heap
    arrays (store them back in the workspace: they may have grown).
    """
    q = starts.shape[0]
    ctr = np.zeros(8, dtype=np.int64)
    scratch = np.empty(1024, dtype=np.int64)
    off = np.zeros(q + 1, dtype=np.int64)
    flat = np.empty(1024 if paths else 0, dtype=np.int64)
    used = 0
    for i in range(q):
        s = starts[i]
        t = goals[i]
        if s == t:
            cost[i] = 0.0
            expanded[i] = 0
            m = 1
            scratch[0] = s
        else:
            gen = next_gen(seen, gen)
            _, hkeys, hvals, scratch, m = jps_query(
                table, wp, diag, diag_k, esc, lim, margin, prune, s, t,
                g, parent, seen, gen, hkeys, hvals, ctr, scratch)
            expanded[i] = ctr[1]
            cost[i] = jps_path_cost(scratch, m, wp, diag) if m > 0 else np.inf
        if paths:
            if used + m > flat.shape[0]:
                nf = np.empty(2 * (used + m), dtype=np.int64)
                nf[:used] = flat[:used]
                flat = nf
            flat[used:used + m] = scratch[:m]
            used += m
        off[i + 1] = used
    return gen, hkeys, hvals, flat[:used], off


@njit(**_C)
def jps_plan(
    table, wp, diag, diag_k, esc, lim, margin, prune, start, goal,
    g, parent, seen, gen, hkeys, hvals,
):  # pragma: no cover - compiled
    """One whole query in one call from Python: stamp, search, path, cost, counters.

    Returns ``(status, gen, hkeys, hvals, cells, cost, length, expanded, generated,
    peak)``: the stamp used (store it back), the heap arrays (new ones if they had to
    grow), and the path as cells ``(x, y)`` (empty unless ``FOUND``), with the cost
    and length of ``_core.path_summary``.
    """
    gen = next_gen(seen, gen)
    ctr = np.empty(6, dtype=np.int64)
    status, hkeys, hvals = jps_run(table, wp, diag, diag_k, esc, lim, margin, prune, start,
                                   goal, g, parent, seen, gen, hkeys, hvals, ctr)
    if status == FOUND:
        cells = np.empty((jps_path_length(parent, goal, wp), 2), dtype=np.int64)
        cost, length, _ = jps_cells(parent, goal, wp, diag, cells, _AT_START, _WRITE)
    else:
        cells = np.empty((0, 2), dtype=np.int64)
        cost = np.inf
        length = 0.0
    return status, gen, hkeys, hvals, cells, cost, length, ctr[1], ctr[2], ctr[4]
