"""The compiled inner loop of the (x, y, theta) searches: one expansion's children.

:func:`expand` drives every motion primitive from one pose (Y-up frame, as in
:mod:`navlab.planners.pose._common`), samples it exactly as
:func:`~navlab.planners.pose._common.motion_poses` does (the same count, the same
closed-form poses), tests each sample with the footprint grown by half a step
(:func:`navlab.geometry.footprint._pose_hits`), and gives each child its lattice key
and its heuristic: the larger of the curve length to the nearest goal pose without
obstacles (Reeds-Shepp, Dubins, or the straight line) and the 2D distance field at its
cell. One call per expansion instead of some forty small numpy calls.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navlab.core.jit import njit
from navlab.curves.dubins import _pose_length as _dubins_length
from navlab.curves.reeds_shepp import _scaled_length as _rs_scaled
from navlab.geometry.footprint import _pose_hits

__all__ = ["H_DUBINS", "H_EUCLID", "H_REEDS_SHEPP", "expand", "lattice_key", "sample_count"]

H_EUCLID, H_REEDS_SHEPP, H_DUBINS = 0, 1, 2
_EIGHTH = math.pi / 8.0


@njit(cache=True)
def sample_count(kappa: float, length: float, step: float, rho: float) -> int:
    """How many samples a motion takes (the start left out).

    So that no point of a footprint of circumscribed radius ``rho`` moves more than
    ``step``, and no sample turns more than 22.5 degrees.
    """
    if math.isnan(kappa):
        travel = rho * abs(length)
        turn = abs(length)
    else:
        travel = abs(length) * (1.0 + rho * abs(kappa))
        turn = abs(length * kappa)
    return max(1, math.ceil(travel / step - 1e-9), math.ceil(turn / _EIGHTH - 1e-9))


@njit(cache=True)
def sample_at(x: float, y: float, th: float, kappa: float, length: float, k: int,
              n: int) -> tuple[float, float, float]:
    """Sample ``k`` of ``n`` (``1..n``) along one motion from ``(x, y, th)`` (Y-up)."""
    s = length * k / n
    if math.isnan(kappa):                  # a turn on the spot by angle ``length``
        return x, y, th + s
    if kappa == 0.0:
        return x + s * math.cos(th), y + s * math.sin(th), th
    t1 = th + kappa * s
    return (x + (math.sin(t1) - math.sin(th)) / kappa,
            y - (math.cos(t1) - math.cos(th)) / kappa, t1)


@njit(cache=True)
def lattice_key(x: float, y_up: float, th: float, headings: int, h: int, w: int) -> int:
    """The (x, y, theta) cell of a pose, as one integer; -1 off the map."""
    ix = math.floor(x + 0.5)
    iy = math.floor(-y_up + 0.5)
    if ix < 0 or ix >= w or iy < 0 or iy >= h:
        return -1
    k = math.floor(th / (2.0 * math.pi / headings) + 0.5) % headings
    return (k * h + iy) * w + ix


@njit(cache=True)
def heuristic(x: float, y: float, th: float, hmode: int, goals: NDArray[np.float64],
              radius: float, field: NDArray[np.float64]) -> float:
    """Max of the curve length to the nearest goal (no obstacles) and the 2D field."""
    best = math.inf
    for g in range(len(goals)):
        gx, gy, gt = goals[g, 0], goals[g, 1], goals[g, 2]
        if hmode == H_REEDS_SHEPP:
            dx, dy = (gx - x) / radius, (gy - y) / radius
            c, s = math.cos(th), math.sin(th)
            v = radius * _rs_scaled(c * dx + s * dy, -s * dx + c * dy, gt - th)
        elif hmode == H_DUBINS:
            v = _dubins_length(x, y, th, gx, gy, gt, radius)
        else:
            v = math.sqrt((gx - x) ** 2 + (gy - y) ** 2)
        best = min(best, v)
    h, w = field.shape
    ix = math.floor(x + 0.5)
    iy = math.floor(-y + 0.5)
    f = field[iy, ix] if 0 <= ix < w and 0 <= iy < h else math.inf
    return max(best, f)


@njit(cache=True)
def expand(blocked: NDArray[np.bool_], clear: NDArray[np.float64],
           vx: NDArray[np.float64], vy: NDArray[np.float64], disc: float, reach: float,
           step: float, prims: NDArray[np.float64], x: float, y: float, th: float,
           headings: int, field: NDArray[np.float64], hmode: int,
           goals: NDArray[np.float64], radius: float, ends: NDArray[np.float64],
           keys: NDArray[np.int64], hs: NDArray[np.float64],
           cover: NDArray[np.float64]) -> None:
    """Every primitive from ``(x, y, th)``, into ``ends``, ``keys``, ``hs``.

    Its end pose, its key (-1: blocked or off the map) and its heuristic.
    """
    hh, ww = blocked.shape
    pad = 0.5 * step
    wx = np.empty(max(len(vx), 1))
    wy = np.empty(max(len(vx), 1))
    for j in range(len(prims)):
        kappa, length = prims[j, 0], prims[j, 1]
        n = sample_count(kappa, length, step, reach)
        ok = True
        # the end first: a motion into an obstacle is refused at its first test
        for k in range(n, 0, -1):
            px, py, pt = sample_at(x, y, th, kappa, length, k, n)
            if _pose_hits(blocked, clear, vx, vy, disc, reach, px, -py, pt, pad, True, wx, wy,
                          cover):
                ok = False
                break
        px, py, pt = sample_at(x, y, th, kappa, length, n, n)
        ends[j, 0], ends[j, 1], ends[j, 2] = px, py, pt
        keys[j] = lattice_key(px, py, pt, headings, hh, ww) if ok else -1
        hs[j] = heuristic(px, py, pt, hmode, goals, radius, field) if ok else math.inf
