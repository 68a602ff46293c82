r"""ORCA's linear programs: the velocity nearest the preferred one within half-planes.

The new velocity of ORCA (van den Berg, Guy, Lin and Manocha 2011, section 5.2) is::

    v_new = argmin |v - v_pref|  over  v with |v| <= r_max  and every half-plane,

a half-plane being ``(point q, unit direction d)`` and allowing the left of ``d``:
``det(d, v - q) >= 0``. The disc of speeds is the one constraint that is not
linear, so the program is solved by hand, as in the paper: a deterministic
incremental algorithm (Seidel's, in the fixed order of the lines):

* :func:`lp2` takes the half-planes one at a time. When the optimum so far violates
  line ``i`` the new optimum lies on line ``i``: :func:`lp1` solves that
  one-dimensional program (the segment of line ``i`` inside the disc, cut by the
  lines before ``i``, and the point of it nearest ``v_pref``, or farthest along a
  direction).
* When the half-planes have no common point inside the disc, :func:`lp3` finds the
  velocity that violates the most violated half-plane the least (a 3-D program in
  ``(v, d)``: the least ``d`` such that every half-plane moved back by ``d`` is
  met). Taking the lines in order from the first that failed, whenever line ``i``
  is violated by more than the present ``d``, the optimum moves to where line ``i``
  is violated by as little as possible while no earlier line is violated more: the
  2-D program over the lines *of equal violation* of each earlier line ``j`` and
  line ``i`` (their bisector, oriented towards ``j``'s lesser violation), pushing
  along line ``i``'s normal. The first ``n_hard`` lines (static obstacles) are kept
  as they are: only the others are relaxed. The least violation found, :func:`solve`
  takes the velocity nearest ``v_pref`` among those that violate no line by more
  (the 2-D program over the lines moved back by it), so that the answer is unique.

Everything works on an ``(n, 4)`` array of rows ``(q_x, q_y, d_x, d_y)``;
:func:`solve` is the entry point.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navlab.core.jit import njit

__all__ = ["LPResult", "lp1", "lp2", "lp3", "solve"]

#: Lines whose directions' cross product is below this are parallel.
_PARALLEL = 1e-9


@njit(cache=True, nogil=True)
def _det(ax: float, ay: float, bx: float, by: float) -> float:  # pragma: no cover
    return ax * by - ay * bx


@njit(cache=True, nogil=True)
def lp1(lines: Any, k: int, radius: float, ox: float, oy: float,
        along: bool) -> tuple[bool, float, float]:  # pragma: no cover - compiled
    """The best point of line ``k`` within the disc and the half-planes ``0 .. k - 1``.

    Best: nearest ``(ox, oy)``, or, with ``along``, farthest in the direction
    ``(ox, oy)`` (a unit vector). Returns ``(feasible, x, y)``.
    """
    qx, qy, dx, dy = lines[k, 0], lines[k, 1], lines[k, 2], lines[k, 3]
    # the chord of the disc: q + t d with |q + t d| <= radius
    b = qx * dx + qy * dy
    disc = b * b + radius * radius - (qx * qx + qy * qy)
    if disc < 0.0:
        return False, 0.0, 0.0
    s = math.sqrt(disc)
    lo = -b - s
    hi = -b + s
    for i in range(k):
        # det(d_i, q + t d - q_i) >= 0, i.e. num + t den >= 0
        den = _det(lines[i, 2], lines[i, 3], dx, dy)
        num = _det(lines[i, 2], lines[i, 3], qx - lines[i, 0], qy - lines[i, 1])
        if abs(den) <= _PARALLEL:
            if num < 0.0:
                return False, 0.0, 0.0     # parallel, and line k lies outside line i
            continue
        t = -num / den
        if den > 0.0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo > hi:
            return False, 0.0, 0.0
    if along:
        t = hi if ox * dx + oy * dy > 0.0 else lo
    else:
        t = (ox - qx) * dx + (oy - qy) * dy
        t = min(max(t, lo), hi)
    return True, qx + t * dx, qy + t * dy


@njit(cache=True, nogil=True)
def lp2(lines: Any, n: int, radius: float, ox: float, oy: float,
        along: bool) -> tuple[int, float, float]:  # pragma: no cover - compiled
    """The best point within the disc and the half-planes ``0 .. n - 1``.

    Best as in :func:`lp1`. Returns ``(failed, x, y)``: ``failed == n`` when the
    program is feasible (``(x, y)`` its optimum), else the first line that could not
    be met (``(x, y)`` the optimum of the lines before it).
    """
    if along:
        rx = ox * radius
        ry = oy * radius
    else:
        o2 = ox * ox + oy * oy
        if o2 > radius * radius:
            o = math.sqrt(o2)
            rx = ox / o * radius
            ry = oy / o * radius
        else:
            rx = ox
            ry = oy
    for i in range(n):
        if _det(lines[i, 2], lines[i, 3], rx - lines[i, 0], ry - lines[i, 1]) < 0.0:
            ok, x, y = lp1(lines, i, radius, ox, oy, along)
            if not ok:
                return i, rx, ry
            rx = x
            ry = y
    return n, rx, ry


@njit(cache=True, nogil=True)
def lp3(lines: Any, n_hard: int, begin: int, radius: float, rx: float,
        ry: float) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """The point of the disc whose largest violation of lines ``n_hard ..`` is least.

    Lines ``0 .. n_hard - 1`` are kept as hard constraints (they must have a common
    point in the disc). ``begin`` is the line at which :func:`lp2` failed and
    ``(rx, ry)`` its point then. Returns ``(x, y, violation)``: the violation is
    ``max_i det(d_i, q_i - v)`` over the relaxed lines (``<= 0`` if none is violated).
    """
    n = lines.shape[0]
    dist = 0.0
    proj = np.empty((n, 4))
    for i in range(begin, n):
        qx, qy, dx, dy = lines[i, 0], lines[i, 1], lines[i, 2], lines[i, 3]
        if _det(dx, dy, qx - rx, qy - ry) <= dist:
            continue
        m = 0
        for j in range(n_hard):
            proj[m, 0] = lines[j, 0]
            proj[m, 1] = lines[j, 1]
            proj[m, 2] = lines[j, 2]
            proj[m, 3] = lines[j, 3]
            m += 1
        for j in range(n_hard, i):
            jx, jy, ex, ey = lines[j, 0], lines[j, 1], lines[j, 2], lines[j, 3]
            den = _det(dx, dy, ex, ey)
            if abs(den) <= _PARALLEL:
                if dx * ex + dy * ey > 0.0:
                    continue       # the same way: one of the two is never the worse
                px = 0.5 * (qx + jx)
                py = 0.5 * (qy + jy)
            else:
                t = _det(ex, ey, qx - jx, qy - jy) / den
                px = qx + t * dx
                py = qy + t * dy
            ux = ex - dx
            uy = ey - dy
            ul = math.sqrt(ux * ux + uy * uy)
            proj[m, 0] = px
            proj[m, 1] = py
            proj[m, 2] = ux / ul
            proj[m, 3] = uy / ul
            m += 1
        fail, x, y = lp2(proj, m, radius, -dy, dx, True)
        if fail == m:       # else (rounding only) keep the point we had
            rx = x
            ry = y
        dist = _det(dx, dy, qx - rx, qy - ry)
    worst = -math.inf
    for i in range(n_hard, n):
        worst = max(worst, _det(lines[i, 2], lines[i, 3], lines[i, 0] - rx, lines[i, 1] - ry))
    return rx, ry, worst


class LPResult(NamedTuple):
    """What :func:`solve` found.

    Attributes
    ----------
    v : (float, float)
        The velocity, m/s.
    feasible : bool
        Whether it meets every half-plane (else it is the 3-D program's answer).
    hard_feasible : bool
        Whether the hard half-planes had a common point (else all were relaxed).
    violation : float
        The largest violation ``det(d, q - v)`` of a relaxed half-plane (m/s, ``<= 0``
        when none is violated).
    """

    v: tuple[float, float]
    feasible: bool
    hard_feasible: bool
    violation: float


def solve(lines: NDArray[np.float64], radius: float, pref: tuple[float, float],
          n_hard: int = 0) -> LPResult:
    """ORCA's velocity: nearest ``pref`` in the disc and the half-planes, else least violating.

    Parameters
    ----------
    lines : ndarray, shape (n, 4)
        Half-planes ``(q_x, q_y, d_x, d_y)`` (``d`` a unit vector; the left of it is
        allowed), the ``n_hard`` hard ones first.
    radius : float
        The largest speed, m/s.
    pref : (float, float)
        The preferred velocity, m/s.
    n_hard : int
        How many of the first lines may not be relaxed (they are, all of them, if they
        have no common point in the disc).

    Returns
    -------
    LPResult

    Examples
    --------
    >>> L = np.array([[0.5, 0.0, 0.0, 1.0]])      # x <= 0.5
    >>> solve(L, 1.0, (1.0, 0.0)).v
    (0.5, 0.0)
    >>> L = np.array([[0.5, 0.0, 0.0, 1.0], [0.7, 0.0, 0.0, -1.0]])   # x <= 0.5, x >= 0.7
    >>> r = solve(L, 1.0, (1.0, 0.0))
    >>> r.feasible, [round(a, 9) for a in r.v], round(r.violation, 9)
    (False, [0.6, 0.0], 0.1)
    """
    L = np.ascontiguousarray(lines, dtype=np.float64).reshape(-1, 4)
    n = L.shape[0]
    px, py = float(pref[0]), float(pref[1])
    fail, x, y = lp2(L, n, float(radius), px, py, False)
    if fail == n:
        return LPResult((float(x), float(y)), True, True, _violation(L, n_hard, x, y))
    hard = int(n_hard)
    hard_ok = True
    if hard:
        f_h, hx, hy = lp2(L, hard, float(radius), px, py, False)
        if f_h < hard:
            hard_ok, hard = False, 0
        elif fail < hard:       # (rounding only: lp2 meets feasible hard lines first)
            fail, x, y = hard, hx, hy
    x, y, worst = lp3(L, hard, fail, float(radius), x, y)
    # of the velocities that violate no relaxed line by more than that, the nearest pref
    relaxed = L.copy()
    delta = max(worst, 0.0) * (1.0 + 1e-9) + 1e-12
    relaxed[hard:, 0] += delta * L[hard:, 3]
    relaxed[hard:, 1] -= delta * L[hard:, 2]
    f2, x2, y2 = lp2(relaxed, n, float(radius), px, py, False)
    if f2 == n:
        x, y = x2, y2
        worst = _violation(L, hard, x, y)
    return LPResult((float(x), float(y)), False, hard_ok, float(worst))


def _violation(lines: NDArray[np.float64], n_hard: int, x: float, y: float) -> float:
    if lines.shape[0] <= n_hard:
        return -math.inf
    q, d = lines[n_hard:, :2], lines[n_hard:, 2:]
    return float(np.max(d[:, 0] * (q[:, 1] - y) - d[:, 1] * (q[:, 0] - x)))
