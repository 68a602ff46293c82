"""Compiled path geometry for :class:`navlab.local.base.PathCursor` (one call per step)."""

from __future__ import annotations

import math
from typing import Any

from navlab.core.jit import njit
from navlab.geometry.sweep import _first_contact

_C: dict[str, Any] = {"cache": True, "nogil": True}


@njit(**_C)
def project(points: Any, cum: Any, s_now: float, window: float, qx: float,
            qy: float) -> tuple[float, float]:  # pragma: no cover - compiled
    """Closest point to ``q`` as ``(arc length, distance)``, at most ``window`` behind ``s_now``."""
    best_d = math.inf
    best_s = s_now
    lo_s = s_now - window
    for k in range(points.shape[0] - 1):
        if cum[k + 1] < lo_s:
            continue
        ax, ay = points[k, 0], points[k, 1]
        dx, dy = points[k + 1, 0] - ax, points[k + 1, 1] - ay
        L2 = dx * dx + dy * dy
        if L2 > 0.0:
            L = math.sqrt(L2)
            u = ((qx - ax) * dx + (qy - ay) * dy) / L2
            u_lo = min(max((lo_s - cum[k]) / L, 0.0), 1.0)
            u = min(max(u, u_lo), 1.0)
        else:
            L = 0.0
            u = 0.0
        fx, fy = ax + u * dx, ay + u * dy
        d = math.sqrt((qx - fx) ** 2 + (qy - fy) ** 2)
        if d < best_d:
            best_d = d
            best_s = cum[k] + u * L
    return best_s, best_d


@njit(**_C)
def point_at(points: Any, cum: Any, s: float) -> tuple[float, float]:  # pragma: no cover
    """The point at arc length ``s`` (clamped to the path)."""
    n = points.shape[0]
    total = cum[n - 1]
    s = min(max(s, 0.0), total)
    k = 0
    while k < n - 2 and cum[k + 1] <= s:
        k += 1
    seg = cum[k + 1] - cum[k]
    u = 0.0 if seg <= 0.0 else (s - cum[k]) / seg
    return (points[k, 0] + u * (points[k + 1, 0] - points[k, 0]),
            points[k, 1] + u * (points[k + 1, 1] - points[k, 1]))


@njit(**_C)
def farthest_clear(occ: Any, points: Any, cum: Any, s0: float, s1: float, step: float,
                   x: float, y: float, ox: float, oy: float, res: float, r: float,
                   tol: float) -> tuple[float, float]:  # pragma: no cover - compiled
    """The last path point in ``[s0, s1]`` that a disc slides to in a line from ``(x, y)``.

    Points every ``step`` metres of arc length (and ``s1``); the disc has radius ``r``
    metres and must reach every point before it too. Metres in and out; the check is
    in the cell frame of the map ``occ`` with origin ``(ox, oy)`` and resolution ``res``.
    """
    h = occ.shape[0]
    ax = (x - ox) / res - 0.5
    ay = h - (y - oy) / res - 0.5
    rc = r / res
    bx, by = point_at(points, cum, s0)
    s = s0
    while True:
        px, py = point_at(points, cum, s)
        cx = (px - ox) / res - 0.5
        cy = h - (py - oy) / res - 0.5
        dx, dy = cx - ax, cy - ay
        length = math.sqrt(dx * dx + dy * dy)
        if length > 1e-12:
            t, _, _ = _first_contact(occ, ax, ay, math.atan2(dy, dx), length, 0.0, 1.0, rc,
                                     True, tol)
            if t >= 0.0:
                break
        bx, by = px, py
        if s >= s1:
            break
        s = min(s + step, s1)
    return bx, by
