r"""A disc in motion: exact first contact with grid squares and with moving discs.

The simulator's collision check (:mod:`navlab.sim`) and its bumper ask one question:
*when does a round robot driving a straight line or a circular arc first overlap an
obstacle?* This module answers it exactly for the blocked squares of a grid, and to
a stated tolerance for discs that move at bounded speed.

Frame and units are those of :mod:`navlab.geometry.raycast`: continuous cell
coordinates, cell ``(i, j)`` the square ``[i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]``,
lengths in cells. The simulator converts from metres (a similarity: arcs stay arcs).

A **trajectory** is the motion of the disc's centre over ``t`` in ``[0, T]`` at constant
speed ``v`` and turn rate ``w`` from ``(x0, y0)`` with heading ``h0``: a circular arc
of radius ``|v / w|`` (the exact unicycle solution), a straight line when ``w == 0``.
A holonomic robot's straight motion is the case ``w = 0`` with ``h0`` its direction.

**Contact** means overlap: the disc of radius ``r`` and the closed square share a
region of positive area, that is, the centre comes closer than ``r`` to the square.
Touching (distance exactly ``r``) is not a collision; a disc that starts touching and
moves away never collides. The set of centres within ``r`` of a square is the square
grown by ``r`` with rounded corners, bounded by pieces of eight lines and four
circles; the trajectory's inside/outside state can only change where it crosses one
of them, so the first contact is the left end of the first interval between such
crossings whose midpoint is inside. All crossings are closed-form (line/line,
circle/line, circle/circle), so the answer is exact up to floating point.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.jit import njit
from navlab.geometry.raycast import as_blocked

__all__ = [
    "arc_point",
    "first_contact",
    "first_contact_discs",
    "obstacle_distance",
    "ray_disc_distance",
]

_C: dict[str, Any] = {"cache": True, "nogil": True}
_TWO_PI = 2.0 * math.pi
#: Overlap deeper than this (cells) counts as contact; shallower is touching.
TOL = 1e-9
#: Turn rates below this are straight lines (an arc of radius > 1e12 cells).
W_EPS = 1e-12


# ------------------------------------------------------------------- kernels
@njit(**_C)
def arc_point(x0: float, y0: float, h0: float, v: float, w: float,
              t: float) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Centre and heading after ``t`` of constant ``(v, w)`` (exact unicycle solution)."""
    if abs(w) <= W_EPS:
        return x0 + v * t * math.cos(h0), y0 + v * t * math.sin(h0), h0
    h = h0 + w * t
    rr = v / w
    return (x0 + rr * (math.sin(h) - math.sin(h0)),
            y0 - rr * (math.cos(h) - math.cos(h0)), h)


@njit(**_C)
def _square_distance(px: float, py: float, i: int, j: int) -> float:  # pragma: no cover
    dx = max(abs(px - i) - 0.5, 0.0)
    dy = max(abs(py - j) - 0.5, 0.0)
    return math.sqrt(dx * dx + dy * dy)


@njit(**_C)
def _add_angle(psi: float, psi0: float, w: float, t_end: float, buf: Any,
               n: int) -> int:  # pragma: no cover - compiled
    """Append every ``t`` in ``(0, t_end)`` at which the arc's polar angle is ``psi``."""
    period = _TWO_PI / abs(w)
    t = ((psi - psi0) / w) % period
    while t < t_end and n < buf.shape[0]:
        if t > 0.0:
            buf[n] = t
            n += 1
        t += period
    return n


@njit(**_C)
def _arc_line_x(a: float, cx: float, rho: float, psi0: float, w: float, t_end: float,
                buf: Any, n: int) -> int:  # pragma: no cover - compiled
    c = (a - cx) / rho
    if c < -1.0 or c > 1.0:
        return n
    base = math.acos(c)
    n = _add_angle(base, psi0, w, t_end, buf, n)
    return _add_angle(-base, psi0, w, t_end, buf, n)


@njit(**_C)
def _arc_line_y(b: float, cy: float, rho: float, psi0: float, w: float, t_end: float,
                buf: Any, n: int) -> int:  # pragma: no cover - compiled
    s = (b - cy) / rho
    if s < -1.0 or s > 1.0:
        return n
    base = math.asin(s)
    n = _add_angle(base, psi0, w, t_end, buf, n)
    return _add_angle(math.pi - base, psi0, w, t_end, buf, n)


@njit(**_C)
def _arc_circle(kx: float, ky: float, r: float, cx: float, cy: float, rho: float,
                psi0: float, w: float, t_end: float, buf: Any,
                n: int) -> int:  # pragma: no cover - compiled
    dx = kx - cx
    dy = ky - cy
    d = math.sqrt(dx * dx + dy * dy)
    if d == 0.0:
        return n
    c = (rho * rho + d * d - r * r) / (2.0 * rho * d)
    if c < -1.0 or c > 1.0:
        return n
    beta = math.atan2(dy, dx)
    g = math.acos(c)
    n = _add_angle(beta + g, psi0, w, t_end, buf, n)
    return _add_angle(beta - g, psi0, w, t_end, buf, n)


@njit(**_C)
def _cell_first_contact(i: int, j: int, x0: float, y0: float, h0: float, v: float,
                        w: float, t_end: float, r: float, tol: float,
                        buf: Any) -> float:  # pragma: no cover - compiled
    """First ``t`` in ``[0, t_end]`` at which the disc overlaps square ``(i, j)``, or -1."""
    if _square_distance(x0, y0, i, j) < r - tol:
        return 0.0
    lo_x, hi_x, lo_y, hi_y = i - 0.5, i + 0.5, j - 0.5, j + 0.5
    n = 0
    if abs(w) <= W_EPS:
        ux = v * math.cos(h0)
        uy = v * math.sin(h0)
        for a in (lo_x - r, hi_x + r, lo_x, hi_x):
            if ux != 0.0:
                t = (a - x0) / ux
                if 0.0 < t < t_end:
                    buf[n] = t
                    n += 1
        for b in (lo_y - r, hi_y + r, lo_y, hi_y):
            if uy != 0.0:
                t = (b - y0) / uy
                if 0.0 < t < t_end:
                    buf[n] = t
                    n += 1
        qa = ux * ux + uy * uy
        if qa > 0.0:
            for kx, ky in ((lo_x, lo_y), (hi_x, lo_y), (lo_x, hi_y), (hi_x, hi_y)):
                fx = x0 - kx
                fy = y0 - ky
                qb = 2.0 * (fx * ux + fy * uy)
                qc = fx * fx + fy * fy - r * r
                disc = qb * qb - 4.0 * qa * qc
                if disc >= 0.0:
                    sq = math.sqrt(disc)
                    for t in ((-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)):
                        if 0.0 < t < t_end:
                            buf[n] = t
                            n += 1
    else:
        rr = v / w
        cx = x0 - rr * math.sin(h0)
        cy = y0 + rr * math.cos(h0)
        rho = abs(rr)
        if rho == 0.0:
            return -1.0  # turning on the spot: the disc sweeps nothing new
        psi0 = math.atan2(y0 - cy, x0 - cx)
        for a in (lo_x - r, hi_x + r, lo_x, hi_x):
            n = _arc_line_x(a, cx, rho, psi0, w, t_end, buf, n)
        for b in (lo_y - r, hi_y + r, lo_y, hi_y):
            n = _arc_line_y(b, cy, rho, psi0, w, t_end, buf, n)
        for kx, ky in ((lo_x, lo_y), (hi_x, lo_y), (lo_x, hi_y), (hi_x, hi_y)):
            n = _arc_circle(kx, ky, r, cx, cy, rho, psi0, w, t_end, buf, n)
    # sort the crossings (few: insertion sort) and test each open interval once
    for a in range(1, n):
        key = buf[a]
        b = a - 1
        while b >= 0 and buf[b] > key:
            buf[b + 1] = buf[b]
            b -= 1
        buf[b + 1] = key
    left = 0.0
    for k in range(n + 1):
        right = buf[k] if k < n else t_end
        if right > left:
            px, py, _ = arc_point(x0, y0, h0, v, w, 0.5 * (left + right))
            if _square_distance(px, py, i, j) < r - tol:
                return left
        left = right
    return -1.0


@njit(**_C)
def _arc_bounds(x0: float, y0: float, h0: float, v: float, w: float,
                t_end: float) -> tuple[float, float, float, float]:  # pragma: no cover
    """Bounding box of the centre's path over ``[0, t_end]``."""
    x1, y1, _ = arc_point(x0, y0, h0, v, w, t_end)
    xmin, xmax = min(x0, x1), max(x0, x1)
    ymin, ymax = min(y0, y1), max(y0, y1)
    if abs(w) > W_EPS:
        rr = v / w
        cx = x0 - rr * math.sin(h0)
        cy = y0 + rr * math.cos(h0)
        rho = abs(rr)
        psi0 = math.atan2(y0 - cy, x0 - cx)
        buf = np.empty(16, dtype=np.float64)
        for k in range(4):
            m = _add_angle(k * 0.5 * math.pi, psi0, w, t_end, buf, 0)
            if m > 0:
                px = cx + rho * math.cos(k * 0.5 * math.pi)
                py = cy + rho * math.sin(k * 0.5 * math.pi)
                xmin, xmax = min(xmin, px), max(xmax, px)
                ymin, ymax = min(ymin, py), max(ymax, py)
    return xmin, xmax, ymin, ymax


@njit(**_C)
def _first_contact_piece(blocked: Any, x0: float, y0: float, h0: float, v: float, w: float,
                         t_end: float, r: float, outside_blocked: bool, tol: float,
                         buf: Any) -> tuple[float, int, int]:  # pragma: no cover - compiled
    """:func:`_first_contact` for a motion that turns at most half a revolution."""
    hgt, wid = blocked.shape
    xmin, xmax, ymin, ymax = _arc_bounds(x0, y0, h0, v, w, t_end)
    i0 = math.floor(xmin - r + 0.5)
    i1 = math.floor(xmax + r + 0.5)
    j0 = math.floor(ymin - r + 0.5)
    j1 = math.floor(ymax + r + 0.5)
    best = -1.0
    bi = 0
    bj = 0
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if i < 0 or j < 0 or i >= wid or j >= hgt:
                if not outside_blocked:
                    continue
            elif not blocked[j, i]:
                continue
            t = _cell_first_contact(i, j, x0, y0, h0, v, w, t_end, r, tol, buf)
            if t >= 0.0 and (best < 0.0 or t < best):
                best = t
                bi = i
                bj = j
                if t == 0.0:
                    return best, bi, bj
    return best, bi, bj


@njit(**_C)
def _first_contact(blocked: Any, x0: float, y0: float, h0: float, v: float, w: float,
                   t_end: float, r: float, outside_blocked: bool,
                   tol: float) -> tuple[float, int, int]:  # pragma: no cover - compiled
    """Earliest contact with a blocked (or off-map) square: ``(t, i, j)``, ``t = -1`` if none.

    A long arc is cut into pieces of at most half a revolution (each crossing list
    then stays short and each bounding box tight).
    """
    buf = np.empty(64, dtype=np.float64)
    piece = t_end if abs(w) <= W_EPS else min(t_end, math.pi / abs(w))
    t0 = 0.0
    px, py, ph = x0, y0, h0
    while True:
        dur = min(piece, t_end - t0)
        t, i, j = _first_contact_piece(blocked, px, py, ph, v, w, dur, r, outside_blocked,
                                       tol, buf)
        if t >= 0.0:
            return t0 + t, i, j
        t0 += dur
        if t0 >= t_end:
            return -1.0, 0, 0
        px, py, ph = arc_point(x0, y0, h0, v, w, t0)


@njit(**_C)
def _obstacle_distance(blocked: Any, px: float, py: float, reach: float,
                       outside_blocked: bool) -> float:  # pragma: no cover - compiled
    """Distance from a point to the nearest blocked square within ``reach`` (else inf)."""
    hgt, wid = blocked.shape
    i0 = math.floor(px - reach + 0.5)
    i1 = math.floor(px + reach + 0.5)
    j0 = math.floor(py - reach + 0.5)
    j1 = math.floor(py + reach + 0.5)
    best = np.inf
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if i < 0 or j < 0 or i >= wid or j >= hgt:
                if not outside_blocked:
                    continue
            elif not blocked[j, i]:
                continue
            d = _square_distance(px, py, i, j)
            if d < best:
                best = d
    return best if best <= reach else np.inf


@njit(**_C)
def _first_contact_discs(x0: float, y0: float, h0: float, v: float, w: float,
                         t_end: float, r: float, pieces: Any,
                         tol: float) -> tuple[float, int]:  # pragma: no cover - compiled
    """Conservative advancement against discs moving linearly over time pieces.

    ``pieces`` rows: ``(index, t_a, t_b, qx, qy, ux, uy, radius)``: disc ``index`` is
    at ``(qx, qy) + (t - t_a) (ux, uy)`` for ``t`` in ``[t_a, t_b]``. The gap
    ``f(t) = |p(t) - q(t)| - (r + radius)`` changes no faster than ``|v| + |u|``, so a
    step of ``f / (|v| + |u|)`` can never pass through the disc. Within ``tol`` of
    touching, the two are in contact if they are closing; otherwise the step is
    ``1e-7`` (they may slide past each other touching).
    """
    best = -1.0
    who = -1
    speed = abs(v)
    for k in range(pieces.shape[0]):
        ta = pieces[k, 1]
        tb = min(pieces[k, 2], t_end)
        if tb < ta or (best >= 0.0 and ta >= best):
            continue
        qx, qy, ux, uy, rad = pieces[k, 3], pieces[k, 4], pieces[k, 5], pieces[k, 6], pieces[k, 7]
        lip = speed + math.sqrt(ux * ux + uy * uy)
        t = ta
        for _ in range(1000000):
            px, py, h = arc_point(x0, y0, h0, v, w, t)
            dx = px - (qx + (t - ta) * ux)
            dy = py - (qy + (t - ta) * uy)
            dist = math.sqrt(dx * dx + dy * dy)
            gap = dist - (r + rad)
            if gap < tol:
                closing = dx * (v * math.cos(h) - ux) + dy * (v * math.sin(h) - uy) < 0.0
                if gap < -tol or closing:
                    if best < 0.0 or t < best:
                        best = t
                        who = int(pieces[k, 0])
                    break
                step = max(tol, 1e-7)
            else:
                step = gap
            if lip == 0.0:
                break
            t += step / lip
            if t > tb:
                break
    return best, who


# ------------------------------------------------------------------- public API
def _trajectory(x0: float, y0: float, h0: float, v: float, w: float, t_end: float,
                r: float) -> tuple[float, float, float, float, float, float, float]:
    vals = (x0, y0, h0, v, w, t_end, r)
    if not all(math.isfinite(float(a)) for a in vals):
        raise InvalidOption(f"trajectory values must be finite numbers, got {vals}")
    if t_end < 0 or r < 0:
        raise InvalidOption(f"duration and radius must be >= 0, got {t_end} and {r}")
    return tuple(float(a) for a in vals)  # type: ignore[return-value]


def first_contact(
    grid: Any,
    start: ArrayLike,
    heading: float,
    v: float,
    w: float,
    duration: float,
    radius: float,
    *,
    outside_blocked: bool = True,
) -> tuple[float, tuple[int, int] | None]:
    """When a disc driving an arc (or line) first overlaps a blocked square.

    Parameters
    ----------
    grid : GridMap or array_like of bool
        Blocked cells ``[row, col]``.
    start : (float, float)
        The centre at ``t = 0``, continuous cell coordinates.
    heading : float
        Direction of motion at ``t = 0``, radians in the cell frame (0 along ``+x``,
        pi/2 along ``+y``, that is down the picture).
    v, w : float
        Constant speed (cells per unit time; negative drives backwards) and turn rate
        (radians per unit time; 0 for a straight line).
    duration : float
        ``T``: the motion lasts ``t`` in ``[0, T]``.
    radius : float
        Disc radius, cells.
    outside_blocked : bool, default True
        Cells off the map are obstacles (the map edge is a wall).

    Returns
    -------
    (float, (int, int) or None)
        The first ``t`` of overlap (``0`` when the disc already overlaps) and the cell
        it overlaps then; ``(-1.0, None)`` when the motion is free.

    Examples
    --------
    A disc of radius 0.5 driving along row 0 towards a blocked cell at column 4 meets
    its face ``x = 3.5`` when the centre reaches ``x = 3``:

    >>> import numpy as np
    >>> g = np.zeros((3, 6), bool); g[0, 4] = True
    >>> first_contact(g, (0, 0), 0.0, 1.0, 0.0, 10.0, 0.5)
    (3.0, (4, 0))
    >>> first_contact(g, (0, 2), 0.0, 1.0, 0.0, 10.0, 0.5, outside_blocked=False)
    (-1.0, None)
    """
    x0, y0 = (float(a) for a in np.asarray(start, dtype=np.float64).reshape(2))
    vals = _trajectory(x0, y0, heading, v, w, duration, radius)
    blocked = np.ascontiguousarray(as_blocked(grid))
    t, i, j = _first_contact(blocked, *vals, bool(outside_blocked), TOL)
    return (float(t), (int(i), int(j))) if t >= 0 else (-1.0, None)


def first_contact_discs(
    start: ArrayLike,
    heading: float,
    v: float,
    w: float,
    duration: float,
    radius: float,
    pieces: ArrayLike,
    *,
    tol: float = TOL,
) -> tuple[float, int]:
    """When a disc driving an arc first overlaps one of several moving discs.

    Parameters
    ----------
    start, heading, v, w, duration, radius
        As for :func:`first_contact` (any consistent frame and units).
    pieces : array_like, shape (k, 8)
        Rows ``(index, t_a, t_b, qx, qy, ux, uy, radius)``: obstacle ``index`` is at
        ``(qx, qy) + (t - t_a) (ux, uy)`` for ``t`` in ``[t_a, t_b]`` (a motion that
        changes velocity in the interval is several rows).
    tol : float
        The answer is within ``tol`` (a distance) of the exact first contact, and
        never after it: conservative advancement steps by the gap divided by the
        largest closing speed.

    Returns
    -------
    (float, int)
        First ``t`` of contact and the obstacle's index, or ``(-1.0, -1)``.

    Examples
    --------
    Two unit discs approaching head-on at a closing speed of 2 from 6 apart touch when
    the gap of 4 has closed, at ``t = 2``:

    >>> t, k = first_contact_discs((0, 0), 0.0, 1.0, 0.0, 5.0, 1.0,
    ...                            [(7, 0.0, 5.0, 6.0, 0.0, -1.0, 0.0, 1.0)])
    >>> round(t, 6), k
    (2.0, 7)
    """
    x0, y0 = (float(a) for a in np.asarray(start, dtype=np.float64).reshape(2))
    vals = _trajectory(x0, y0, heading, v, w, duration, radius)
    p = np.ascontiguousarray(np.asarray(pieces, dtype=np.float64).reshape(-1, 8))
    if not np.all(np.isfinite(p)):
        raise InvalidOption("moving-disc pieces must be finite numbers")
    t, k = _first_contact_discs(*vals, p, float(tol))
    return float(t), int(k)


def obstacle_distance(grid: Any, point: ArrayLike, reach: float, *,
                      outside_blocked: bool = True) -> float:
    """Exact distance from a point to the nearest blocked square, ``inf`` beyond ``reach``.

    Examples
    --------
    >>> import numpy as np
    >>> g = np.zeros((3, 6), bool); g[0, 4] = True
    >>> obstacle_distance(g, (1.0, 0.0), 10.0, outside_blocked=False)
    2.5
    >>> obstacle_distance(g, (1.0, 0.0), 2.0, outside_blocked=False)
    inf
    """
    px, py = (float(a) for a in np.asarray(point, dtype=np.float64).reshape(2))
    blocked = np.ascontiguousarray(as_blocked(grid))
    return float(_obstacle_distance(blocked, px, py, float(reach), bool(outside_blocked)))


def ray_disc_distance(
    origin: ArrayLike, angles: ArrayLike, centres: ArrayLike, radii: ArrayLike
) -> NDArray[np.float64]:
    """Distance along each ray to the nearest of several discs (``inf`` for a miss).

    A ray that starts inside a disc has distance 0.

    Examples
    --------
    >>> ray_disc_distance((0, 0), [0.0, 3.14159], [(5, 0)], [1.0]).round(6).tolist()
    [4.0, inf]
    """
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    a = np.asarray(angles, dtype=np.float64).reshape(-1)
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    rad = np.asarray(radii, dtype=np.float64).reshape(-1)
    out = np.full(a.shape, np.inf)
    if c.shape[0] == 0:
        return out
    ux, uy = np.cos(a)[:, None], np.sin(a)[:, None]
    fx, fy = (c[:, 0] - o[0])[None, :], (c[:, 1] - o[1])[None, :]
    along = fx * ux + fy * uy
    perp2 = fx * fx + fy * fy - along * along
    half2 = rad[None, :] ** 2 - perp2
    inside = fx * fx + fy * fy <= rad[None, :] ** 2
    with np.errstate(invalid="ignore"):
        entry = along - np.sqrt(np.where(half2 >= 0, half2, np.nan))
    hit = (half2 >= 0) & (entry >= 0)
    d = np.where(inside, 0.0, np.where(hit, entry, np.inf))
    out = d.min(axis=1)
    return out
