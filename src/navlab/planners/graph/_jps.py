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

The layout (padded flat grid, move masks, generation stamps, resumable chunks) and
the counters are those of :mod:`navlab.planners.graph._core`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from navlab.planners.graph._core import (
    _C,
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
)

# Direction indices (see _core.DR / _core.DC): E=0, W=1, S=2, N=3, SE=4, SW=5, NE=6, NW=7.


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
