"""Compiled kernels of LPA* and D* Lite (numba, cached) on the padded grid of ``_core``.

The grid is laid out as in :mod:`navlab.planners.graph._core`: a one-cell blocked
border, flattened, with an 8-bit mask of legal moves per cell. Unlike the graph
search's masks, these are *mutable*: the planner owns its copy of the free-cell,
cost and mask arrays, and :func:`apply_changes` rewrites them cell by cell.

Every move of navlab's grids is reversible at the same cost (``d * (c_a + c_b) / 2``,
and the corner rule looks at the same two cells both ways), so ``Pred(s) = Succ(s)``
and ``c(s, s') = c(s', s)`` and one neighbour loop serves both.

The procedures follow Koenig & Likhachev, *D* Lite*, AAAI 2002, Figure 4 (the
optimised version); the comments carry its line numbers ``{nn''}``. Names map as::

    paper (D* Lite)      here          LPA* (same kernel)
    s_goal               root          s_start   (rhs(root) = 0; the search grows from it)
    s_start              focus         s_goal    (the cell whose key ends the search)
    h(s_start, s)        h(focus, s)   h(s, s_goal)
    k_m                  km            0

LPA* (Koenig, Likhachev & Furcy 2004) is D* Lite without ``k_m`` searching from
the start; that is how the D* Lite paper derives one from the other.

One liberty, for speed: ``UpdateVertex(s)`` is called only where ``rhs(s)`` has just
changed (or, line {28''}, for ``u`` itself). On a vertex whose ``g`` and ``rhs`` did not
change it could only refresh the key of a vertex already in U, and an out-of-date
key is refreshed lazily when it reaches the top (line {15''}) anyway; every key in U
stays a lower bound on the current one, which is all the algorithm needs.

The priority queue U is an indexed 4-ary min-heap on the two-part key
``(k1, k2)`` compared lexicographically: ``pos[v]`` is the slot of ``v`` or -1 when
``v`` is not in U, so Update and Remove are O(log n) and the heap holds each vertex
once.

Counters (``ctr``, int64):

=====  =====================================================================
index  meaning
=====  =====================================================================
0      heap size |U|
1      expanded (vertices made consistent or underconsistent, lines 16-28)
2      generated (insertions into U)
3      peak |U|
4      expansion-order length
5      key updates (line 15: a vertex popped with an out-of-date key)
=====  =====================================================================
"""

from __future__ import annotations

import numpy as np

from navlab.core.jit import njit
from navlab.planners.graph._core import DC, DR, heuristic

DONE = 0  # ComputeShortestPath returned (the caller reads rhs(focus) to say found or not)
PAUSED = 2
GROW = 3

_C = {"cache": True, "nogil": True, "boundscheck": False}
_I = dict(_C, inline="always")

INF = np.inf


@njit(**_I)
def _less(a1, a2, b1, b2):  # pragma: no cover - compiled
    """``[a1; a2] < [b1; b2]`` (the paper's key order)."""
    return a1 < b1 or (a1 == b1 and a2 < b2)


@njit(**_I)
def _before(a1, b1):  # pragma: no cover - compiled
    """The loop test of line {10''}, robust to rounding: ``a1 <= b1`` up to 1e-9 relative.

    The paper goes on while ``U.TopKey() < CalculateKey(s_start)``. Keys are sums of
    float step costs and heuristics, so two keys equal in exact arithmetic can come
    out an ulp apart, and an inconsistent cell whose key ties the robot's on ``k1``
    (and would come first on ``k2``) can sort just after it: stopping there leaves
    it unexpanded on the shortest path (found by the property tests: an 8-connected
    map, a blocked cell next to the robot). So the loop goes on while the top's
    ``k1`` is not clearly above the robot's, whatever ``k2`` says. That is nearly
    the paper's rule anyway: on a ``k1`` tie the robot has the largest ``k2`` of all
    (``g(s) + h(s_start, s) = g(s_start)`` means ``g(s) <= g(s_start)``), so the
    paper expands the whole tie too, the robot's own cell aside.
    """
    if b1 == INF:
        return a1 < INF
    return a1 <= b1 + 1e-9 * (1.0 + abs(b1))


@njit(**_I)
def _h(u, focus, wp, hkind, diag_k):  # pragma: no cover - compiled
    ur = u // wp
    uc = u - ur * wp
    fr = focus // wp
    fc = focus - fr * wp
    dr = ur - fr if ur > fr else fr - ur
    dc = uc - fc if uc > fc else fc - uc
    return heuristic(hkind, dr, dc, diag_k)


@njit(**_I)
def _edge(u, k, mask, cost, wp, diag):  # pragma: no cover - compiled
    """``c(u, u + off[k])``: the move's cost, or inf when the mask forbids it."""
    if not (mask[u] >> k) & 1:
        return INF
    v = u + DR[k] * wp + DC[k]
    d = 1.0 if k < 4 else diag
    return d * 0.5 * (cost[u] + cost[v])


# ----------------------------------------------------------------- the queue U
@njit(**_I)
def _sift_up(hk1, hk2, hv, pos, i, k1, k2, v):  # pragma: no cover - compiled
    while i > 0:
        p = (i - 1) >> 2
        if not _less(k1, k2, hk1[p], hk2[p]):
            break
        hk1[i] = hk1[p]
        hk2[i] = hk2[p]
        w = hv[p]
        hv[i] = w
        pos[w] = i
        i = p
    hk1[i] = k1
    hk2[i] = k2
    hv[i] = v
    pos[v] = i


@njit(**_I)
def _sift_down(hk1, hk2, hv, pos, n, i, k1, k2, v):  # pragma: no cover - compiled
    while True:
        c = 4 * i + 1
        if c >= n:
            break
        best = c
        b1 = hk1[c]
        b2 = hk2[c]
        end = c + 4 if c + 4 <= n else n
        for j in range(c + 1, end):
            if _less(hk1[j], hk2[j], b1, b2):
                best = j
                b1 = hk1[j]
                b2 = hk2[j]
        if not _less(b1, b2, k1, k2):
            break
        hk1[i] = b1
        hk2[i] = b2
        w = hv[best]
        hv[i] = w
        pos[w] = i
        i = best
    hk1[i] = k1
    hk2[i] = k2
    hv[i] = v
    pos[v] = i


@njit(**_I)
def u_insert(hk1, hk2, hv, pos, ctr, v, k1, k2):  # pragma: no cover - compiled
    """U.Insert(v, [k1; k2])."""
    n = ctr[0]
    _sift_up(hk1, hk2, hv, pos, n, k1, k2, v)
    ctr[0] = n + 1
    ctr[2] += 1
    if n + 1 > ctr[3]:
        ctr[3] = n + 1


@njit(**_I)
def u_update(hk1, hk2, hv, pos, ctr, v, k1, k2):  # pragma: no cover - compiled
    """U.Update(v, [k1; k2]) for a vertex in U."""
    i = pos[v]
    if _less(k1, k2, hk1[i], hk2[i]):
        _sift_up(hk1, hk2, hv, pos, i, k1, k2, v)
    else:
        _sift_down(hk1, hk2, hv, pos, ctr[0], i, k1, k2, v)


@njit(**_I)
def u_remove(hk1, hk2, hv, pos, ctr, v):  # pragma: no cover - compiled
    """U.Remove(v) for a vertex in U."""
    i = pos[v]
    pos[v] = -1
    n = ctr[0] - 1
    ctr[0] = n
    if i == n:
        return
    # move the last entry into the hole, up or down as its key says
    l1 = hk1[n]
    l2 = hk2[n]
    lv = hv[n]
    if _less(l1, l2, hk1[i], hk2[i]):
        _sift_up(hk1, hk2, hv, pos, i, l1, l2, lv)
    else:
        _sift_down(hk1, hk2, hv, pos, n, i, l1, l2, lv)


# ------------------------------------------------------- the paper's procedures
@njit(**_I)
def update_vertex(u, g, rhs, focus, km, wp, hkind, diag_k,
                  hk1, hk2, hv, pos, ctr):  # pragma: no cover - compiled
    """UpdateVertex(u), lines {07''}-{09''}."""
    inq = pos[u] >= 0
    if g[u] != rhs[u]:
        # CalculateKey(u), line {01''}: [min(g, rhs) + h(s_start, u) + k_m; min(g, rhs)]
        k2 = g[u] if g[u] < rhs[u] else rhs[u]
        k1 = k2 + _h(u, focus, wp, hkind, diag_k) + km
        if inq:
            u_update(hk1, hk2, hv, pos, ctr, u, k1, k2)       # {07''}
        else:
            u_insert(hk1, hk2, hv, pos, ctr, u, k1, k2)       # {08''}
    elif inq:
        u_remove(hk1, hk2, hv, pos, ctr, u)                   # {09''}


@njit(**_I)
def best_successor_value(s, mask, cost, wp, diag, g):  # pragma: no cover - compiled
    """``min over s' in Succ(s) of c(s, s') + g(s')`` (lines {27''} and {46''})."""
    m = mask[s]
    best = INF
    for k in range(8):
        if not (m >> k) & 1:
            continue
        v = s + DR[k] * wp + DC[k]
        d = 1.0 if k < 4 else diag
        val = d * 0.5 * (cost[s] + cost[v]) + g[v]
        if val < best:
            best = val
    return best


@njit(**_C)
def compute_shortest_path(
    mask, cost, wp, diag, root, focus, km, hkind, diag_k,
    g, rhs, hk1, hk2, hv, pos, ctr, stop_at, order, record,
):  # pragma: no cover - compiled
    """ComputeShortestPath(), lines {10''}-{28''}; resumable.

    Returns ``DONE`` when the loop condition fails (``rhs[focus]`` is then the cost
    of a shortest path, inf when there is none), ``PAUSED`` after ``stop_at``
    expansions, ``GROW`` when U (or the order buffer) needs room for one more
    expansion. All state is in the arrays, so the caller may grow a buffer, check a
    budget, and call again.
    """
    cap = hk1.shape[0]
    ocap = order.shape[0]
    while True:
        n = ctr[0]
        # {10''} while (U.TopKey() < CalculateKey(s_start) OR rhs(s_start) > g(s_start))
        f1 = (g[focus] if g[focus] < rhs[focus] else rhs[focus]) + km  # h(s_start, s_start) = 0
        if n == 0:
            break  # U.TopKey() = [inf; inf]; U holds every inconsistent vertex, so rhs = g
        if not (_before(hk1[0], f1) or rhs[focus] > g[focus]):
            break
        if ctr[1] >= stop_at:
            return PAUSED
        if n + 9 > cap or (record and ctr[4] >= ocap):
            return GROW
        u = hv[0]                                              # {11''} u = U.Top()
        o1 = hk1[0]                                            # {12''} k_old = U.TopKey()
        o2 = hk2[0]
        n2 = g[u] if g[u] < rhs[u] else rhs[u]                 # {13''} k_new = CalculateKey(u)
        n1 = n2 + _h(u, focus, wp, hkind, diag_k) + km
        if _less(o1, o2, n1, n2):                              # {14''} if (k_old < k_new)
            u_update(hk1, hk2, hv, pos, ctr, u, n1, n2)        # {15''}   U.Update(u, k_new)
            ctr[5] += 1
            continue
        ctr[1] += 1
        if record:
            order[ctr[4]] = u
            ctr[4] += 1
        m = mask[u]
        if g[u] > rhs[u]:                                      # {16''} else if (g(u) > rhs(u))
            g[u] = rhs[u]                                      # {17''}
            u_remove(hk1, hk2, hv, pos, ctr, u)                # {18''}
            for k in range(8):                                 # {19''} for all s in Pred(u)
                if not (m >> k) & 1:
                    continue
                s = u + DR[k] * wp + DC[k]
                if s != root:                                  # {20''}
                    c = (1.0 if k < 4 else diag) * 0.5 * (cost[s] + cost[u])
                    if c + g[u] < rhs[s]:
                        rhs[s] = c + g[u]
                        update_vertex(s, g, rhs, focus, km, wp, hkind, diag_k,  # {21''}
                                      hk1, hk2, hv, pos, ctr)
        else:                                                  # {22''} else
            g_old = g[u]                                       # {23''}
            g[u] = INF                                         # {24''}
            for k in range(8):                                 # {25''} for all s in Pred(u) ...
                if not (m >> k) & 1:
                    continue
                s = u + DR[k] * wp + DC[k]
                c = (1.0 if k < 4 else diag) * 0.5 * (cost[s] + cost[u])
                if rhs[s] == c + g_old:                        # {26''}
                    if s != root:                              # {27''}
                        rhs[s] = best_successor_value(s, mask, cost, wp, diag, g)
                        update_vertex(s, g, rhs, focus, km, wp, hkind, diag_k,  # {28''}
                                      hk1, hk2, hv, pos, ctr)
            # ... and s = u: no move leads from u to u (c(u, u) = inf), so line {26''}
            # never holds and rhs(u) stays; only {28''} UpdateVertex(u)
            update_vertex(u, g, rhs, focus, km, wp, hkind, diag_k, hk1, hk2, hv, pos, ctr)
    return DONE


# ------------------------------------------------------------- the map changes
@njit(**_I)
def cell_mask(u, free, wp, conn8, corner_cutting):  # pragma: no cover - compiled
    """The legal-move bits of padded cell ``u`` (the rule of ``space.move_masks``)."""
    if not free[u]:
        return np.uint8(0)
    m = 0
    ndir = 8 if conn8 else 4
    for k in range(ndir):
        v = u + DR[k] * wp + DC[k]
        if not free[v]:
            continue
        if k >= 4 and not corner_cutting:
            if not (free[u + DR[k] * wp] and free[u + DC[k]]):
                continue
        m |= 1 << k
    return np.uint8(m)


@njit(**_C)
def affected_cells(idx, wp, hp, mark):  # pragma: no cover - compiled
    """The interior cells of the 3x3 blocks around ``idx``, each once.

    A changed cell changes its own moves, its neighbours' moves into it, and (by the
    corner rule) the diagonal moves between two of its neighbours: every changed
    edge has both ends in these blocks. ``mark`` (all zero, one byte per cell) is
    left all zero.
    """
    out = np.empty(9 * idx.shape[0], dtype=np.int64)
    n = 0
    for i in range(idx.shape[0]):
        c = idx[i]
        for dr in range(-1, 2):
            for dc in range(-1, 2):
                u = c + dr * wp + dc
                r = u // wp
                col = u - r * wp
                if r < 1 or r > hp - 2 or col < 1 or col > wp - 2 or mark[u]:
                    continue
                mark[u] = 1
                out[n] = u
                n += 1
    for i in range(n):
        mark[out[i]] = 0
    return out[:n]


@njit(**_C)
def stage_changes(xy, wp, free, cost, blocked, new_cost, mark):  # pragma: no cover - compiled
    """The cells of ``xy`` (``(n, 2)`` cells) whose state would change, each once.

    ``blocked`` (uint8: 0 free, 1 blocked, 2 unchanged) and ``new_cost`` (nan:
    unchanged) have one entry per row of ``xy`` or one for all; a cell listed twice
    takes its last entry. Returns padded indices, new free bytes, new costs.
    ``mark`` (one byte per cell, all zero) is left all zero.
    """
    n = xy.shape[0]
    idx = np.empty(n, dtype=np.int64)
    nf = np.empty(n, dtype=np.uint8)
    nc = np.empty(n, dtype=np.float64)
    m = 0
    for ii in range(n):
        i = n - 1 - ii  # from the last entry back: the last word on a cell wins
        u = (xy[i, 1] + 1) * wp + xy[i, 0] + 1
        if mark[u]:
            continue
        mark[u] = 1
        b = blocked[i if blocked.shape[0] > 1 else 0]
        c = new_cost[i if new_cost.shape[0] > 1 else 0]
        f = free[u] if b == 2 else np.uint8(1 - b)
        cc = cost[u] if c != c else c
        if f == free[u] and cc == cost[u]:
            continue
        idx[m] = u
        nf[m] = f
        nc[m] = cc
        m += 1
    for i in range(n):
        mark[(xy[i, 1] + 1) * wp + xy[i, 0] + 1] = 0
    return idx[:m][::-1].copy(), nf[:m][::-1].copy(), nc[:m][::-1].copy()


@njit(**_C)
def set_cells(idx, new_free, new_cost, affected, free, cost, mask, wp, conn8,
              corner_cutting):  # pragma: no cover - compiled
    """Write the cells' new state and recompute the masks of ``affected``."""
    for i in range(idx.shape[0]):
        free[idx[i]] = new_free[i]
        cost[idx[i]] = new_cost[i]
    for i in range(affected.shape[0]):
        u = affected[i]
        mask[u] = cell_mask(u, free, wp, conn8, corner_cutting)


@njit(**_C)
def apply_changes(
    idx, new_free, new_cost, affected, free, cost, mask, wp, diag, conn8, corner_cutting,
    root, focus, km, hkind, diag_k, g, rhs, hk1, hk2, hv, pos, ctr,
):  # pragma: no cover - compiled
    """Change cells and repair rhs along every changed edge: lines {40''}-{47''}.

    ``affected`` (from :func:`affected_cells`) holds both ends of every edge whose
    cost can change. U must have room for ``len(affected)`` more entries.
    """
    na = affected.shape[0]
    old = np.empty((na, 8), dtype=np.float64)
    for i in range(na):
        for k in range(8):
            old[i, k] = _edge(affected[i], k, mask, cost, wp, diag)
    set_cells(idx, new_free, new_cost, affected, free, cost, mask, wp, conn8, corner_cutting)
    changed = 0
    for i in range(na):                                        # {40''} for all directed
        u = affected[i]                                        #   edges (u, v) with
        for k in range(8):                                     #   changed edge costs
            c_old = old[i, k]                                  # {41''}
            c_new = _edge(u, k, mask, cost, wp, diag)          # {42''} (updated above)
            if c_new == c_old:
                continue
            changed += 1
            v = u + DR[k] * wp + DC[k]
            before = rhs[u]
            if c_old > c_new:                                  # {43''}
                if u != root and c_new + g[v] < rhs[u]:        # {44''}
                    rhs[u] = c_new + g[v]
            elif rhs[u] == c_old + g[v]:                       # {45''}
                if u != root:                                  # {46''}
                    rhs[u] = best_successor_value(u, mask, cost, wp, diag, g)
            if rhs[u] != before:
                update_vertex(u, g, rhs, focus, km, wp, hkind, diag_k,  # {47''}
                              hk1, hk2, hv, pos, ctr)
    return changed


@njit(**_C)
def set_root(old_root, new_root, mask, cost, wp, diag, focus, km, hkind, diag_k,
             g, rhs, hk1, hk2, hv, pos, ctr):  # pragma: no cover - compiled
    """Move LPA*'s start: rhs(old) takes its definition, rhs(new) = 0; UpdateVertex both."""
    rhs[old_root] = best_successor_value(old_root, mask, cost, wp, diag, g)
    update_vertex(old_root, g, rhs, focus, km, wp, hkind, diag_k, hk1, hk2, hv, pos, ctr)
    rhs[new_root] = 0.0
    update_vertex(new_root, g, rhs, focus, km, wp, hkind, diag_k, hk1, hk2, hv, pos, ctr)


@njit(**_C)
def descend(frm, to, mask, cost, wp, diag, g, rhs, out):  # pragma: no cover - compiled
    """Follow ``argmin c(s, s') + g(s')`` from ``frm`` to ``to`` (ties: smaller rhs).

    The path extraction of the paper (D* Lite's Main, line {34''}; LPA* traces from
    the goal the same way). Writes the cells into ``out`` and returns their count,
    or -1 when the walk meets an infinite value or does not arrive within
    ``len(out)`` cells (it cannot when the values are those of a finished search,
    since every step lowers ``g`` by at least 1).
    """
    cap = out.shape[0]
    cur = frm
    n = 0
    out[0] = cur
    while cur != to:
        if n + 1 >= cap:
            return -1
        m = mask[cur]
        best = -1
        bv = INF
        br = INF
        for k in range(8):
            if not (m >> k) & 1:
                continue
            s = cur + DR[k] * wp + DC[k]
            d = 1.0 if k < 4 else diag
            val = d * 0.5 * (cost[cur] + cost[s]) + g[s]
            if val < bv or (val == bv and rhs[s] < br):
                best = s
                bv = val
                br = rhs[s]
        if best < 0 or bv == INF:
            return -1
        cur = best
        n += 1
        out[n] = cur
    return n + 1
