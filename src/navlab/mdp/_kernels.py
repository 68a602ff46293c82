"""Compiled value iteration, policy extraction and Monte Carlo execution (numba, cached).

The grid is the padded flat layout of :mod:`navlab.planners.graph._core` (a blocked
one-cell border, legal-move bits per cell, directions ``DR``/``DC``). An action is a
direction ``k`` whose move is legal from the cell; it arrives in direction ``k`` with
probability ``1 - p`` and in each of the two neighbouring directions ``left[k]``,
``right[k]`` (45 degrees off on 8-connected grids, 90 on 4-connected ones) with
``p / 2``. An outcome whose move is not legal (an obstacle, the map's edge, a cut
corner) leaves the robot where it is: a bump. An action costs the length of its
intended move times the mean cell cost, as for the planners, plus ``collision`` for
each expected bump.

For one action ``k`` at cell ``s`` with bump probability ``b`` and the other outcomes
``s_j`` (probabilities ``P_j``), the Bellman equation has ``V(s)`` on both sides::

    Q_k(s) = c_k + collision * b + b * V(s) + sum_j P_j V(s_j)

so the Gauss-Seidel sweep solves it for ``V(s)``: ``(c_k + collision b + sum_j P_j
V(s_j)) / (1 - b)``, and ``V(s) = min_k`` of that (the same fixed point, since
``min_k (a_k + b_k V) = V`` exactly when ``V = min_k a_k / (1 - b_k)``). With ``p = 0``
the update is ``c_k + V(s_k)`` to the bit, as in Dijkstra.
"""

from __future__ import annotations

import numpy as np

from navlab.core.jit import njit
from navlab.planners.graph._core import DC, DR

_C = {"cache": True, "nogil": True, "boundscheck": False}
_I = dict(_C, inline="always")

INF = np.inf


@njit(**_I)
def _q_solved(s, k, mask, cost, wp, diag, p, collision, left, right, V):  # pragma: no cover
    """``Q_k(s)`` with the bump self-loop solved for ``V(s)`` (the sweep's update)."""
    m = mask[s]
    t = s + DR[k] * wp + DC[k]
    c = (1.0 if k < 4 else diag) * 0.5 * (cost[s] + cost[t])
    if p == 0.0:
        return c + V[t]
    half = 0.5 * p
    acc = (1.0 - p) * V[t]
    bump = 0.0
    lk = left[k]
    if (m >> lk) & 1:
        acc += half * V[s + DR[lk] * wp + DC[lk]]
    else:
        bump += half
    rk = right[k]
    if (m >> rk) & 1:
        acc += half * V[s + DR[rk] * wp + DC[rk]]
    else:
        bump += half
    if bump == 0.0:
        return c + acc
    return (c + collision * bump + acc) / (1.0 - bump)


@njit(**_I)
def _q_plain(s, k, mask, cost, wp, diag, p, collision, left, right, V):  # pragma: no cover
    """``Q_k(s)`` as the Bellman equation states it (``V(s)`` on the right for a bump)."""
    m = mask[s]
    t = s + DR[k] * wp + DC[k]
    c = (1.0 if k < 4 else diag) * 0.5 * (cost[s] + cost[t])
    if p == 0.0:
        return c + V[t]
    half = 0.5 * p
    q = c + (1.0 - p) * V[t]
    lk = left[k]
    if (m >> lk) & 1:
        q += half * V[s + DR[lk] * wp + DC[lk]]
    else:
        q += half * (collision + V[s])
    rk = right[k]
    if (m >> rk) & 1:
        q += half * V[s + DR[rk] * wp + DC[rk]]
    else:
        q += half * (collision + V[s])
    return q


@njit(**_C)
def sweep(cells, forward, mask, cost, wp, diag, p, collision, left, right,
          V):  # pragma: no cover - compiled
    """One Gauss-Seidel sweep over ``cells`` in order (or in reverse); the largest change.

    The same update as :func:`_q_solved`, written out with each neighbour's value
    loaded once per cell (8 loads instead of 3 per action).
    """
    n = cells.shape[0]
    big = 0.0
    off = np.empty(8, dtype=np.int64)
    step = np.empty(8, dtype=np.float64)
    for k in range(8):
        off[k] = DR[k] * wp + DC[k]
        step[k] = 1.0 if k < 4 else diag
    nv = np.empty(8, dtype=np.float64)
    half = 0.5 * p
    stay = 1.0 - p
    for ii in range(n):
        s = cells[ii] if forward else cells[n - 1 - ii]
        m = mask[s]
        for j in range(8):
            if (m >> j) & 1:
                nv[j] = V[s + off[j]]
        cs = cost[s]
        best = INF
        for k in range(8):
            if not (m >> k) & 1:
                continue
            c = step[k] * 0.5 * (cs + cost[s + off[k]])
            if p == 0.0:
                q = c + nv[k]
            else:
                acc = stay * nv[k]
                bump = 0.0
                lk = left[k]
                if (m >> lk) & 1:
                    acc += half * nv[lk]
                else:
                    bump += half
                rk = right[k]
                if (m >> rk) & 1:
                    acc += half * nv[rk]
                else:
                    bump += half
                if bump == 0.0:
                    q = c + acc
                else:
                    q = (c + collision * bump + acc) / (1.0 - bump)
            if q < best:
                best = q
        old = V[s]
        if best != old:
            if old == INF or best == INF:
                big = INF
            else:
                d = abs(best - old)
                if d > big:
                    big = d
            V[s] = best
    return big


@njit(**_C)
def bellman_residual(cells, mask, cost, wp, diag, p, collision, left, right, V):  # pragma: no cover
    """``max over cells of |min_k Q_k(s) - V(s)|`` (0 where both are inf)."""
    big = 0.0
    for i in range(cells.shape[0]):
        s = cells[i]
        m = mask[s]
        best = INF
        for k in range(8):
            if (m >> k) & 1:
                q = _q_plain(s, k, mask, cost, wp, diag, p, collision, left, right, V)
                if q < best:
                    best = q
        if best == V[s]:
            continue
        if best == INF or V[s] == INF:
            return INF
        d = abs(best - V[s])
        if d > big:
            big = d
    return big


@njit(**_C)
def greedy_policy(cells, mask, cost, wp, diag, p, collision, left, right, V,
                  out):  # pragma: no cover - compiled
    """``out[s] = argmin_k Q_k(s)`` (first direction among ties; -1 where every Q is inf)."""
    for i in range(cells.shape[0]):
        s = cells[i]
        m = mask[s]
        best = INF
        arg = -1
        for k in range(8):
            if (m >> k) & 1:
                q = _q_plain(s, k, mask, cost, wp, diag, p, collision, left, right, V)
                if q < best:
                    best = q
                    arg = k
        out[s] = arg


@njit(**_C)
def simulate(mask, cost, wp, diag, p, collision, left, right, start, goal, policy,
             actions, open_loop, episodes, max_steps, rng, keep, trace):  # pragma: no cover
    """Run ``episodes`` seeded episodes; returns (cost, steps, bumps, reached) per episode.

    Closed loop: the action is ``policy[cell]`` (-1: none, the episode ends). Open
    loop: the actions are ``actions[t]`` whatever happened (a move that is not legal
    from where the robot is bumps; its cost is the step length times the current
    cell's cost). An episode ends at the goal, after ``max_steps`` actions, or when
    no action is left. The first ``keep`` episodes' cells go into ``trace`` (rows
    padded with -1).
    """
    ep_cost = np.zeros(episodes, dtype=np.float64)
    ep_steps = np.zeros(episodes, dtype=np.int64)
    ep_bumps = np.zeros(episodes, dtype=np.int64)
    ep_goal = np.zeros(episodes, dtype=np.bool_)
    half = 0.5 * p
    for e in range(episodes):
        cur = start
        if e < keep:
            trace[e, 0] = cur
        t = 0
        total = 0.0
        bumps = 0
        while cur != goal and t < max_steps:
            if open_loop:
                if t >= actions.shape[0]:
                    break
                k = actions[t]
            else:
                k = policy[cur]
            if k < 0:
                break
            m = mask[cur]
            d = 1.0 if k < 4 else diag
            if (m >> k) & 1:
                total += d * 0.5 * (cost[cur] + cost[cur + DR[k] * wp + DC[k]])
            else:
                total += d * cost[cur]
            u = rng.random()
            j = k
            if u >= 1.0 - p:
                j = left[k] if u < 1.0 - half else right[k]
            if (m >> j) & 1:
                cur = cur + DR[j] * wp + DC[j]
            else:
                bumps += 1
                total += collision
            t += 1
            if e < keep:
                trace[e, t] = cur
        ep_cost[e] = total
        ep_steps[e] = t
        ep_bumps[e] = bumps
        ep_goal[e] = cur == goal
    return ep_cost, ep_steps, ep_bumps, ep_goal
