r"""The velocity obstacle of a disc, its time to collision and its ORCA half-plane.

A neighbour ``j`` is a disc seen from the robot: its centre at ``p`` (relative to the
robot's centre, metres), its velocity ``v_j`` (m/s), the *combined* radius ``R``
(its radius + the robot's + a safety margin, metres) and a ``growth`` ``g`` (m/s:
the radius ``t`` seconds ahead is ``R + g t``, the uncertainty of a prediction). A
static obstacle is a disc with ``v_j = 0`` and ``g = 0``.

**Velocity obstacle** (Fiorini and Shiller 1998), truncated at a time horizon
``tau``: the robot's velocities ``v`` whose *relative* velocity ``u = v - v_j``
brings the two discs into contact within ``tau`` seconds::

    VO = { v : |p - (v - v_j) t| <= R + g t  for some t in [0, tau] }.

Divided by ``t``, ``|p / t - u| <= R / t + g``: ``VO - v_j`` is the union over
``t <= tau`` of the discs centred ``p / t`` of radius ``R / t``, grown by ``g``
(a Minkowski sum with a disc of radius ``g``). Without growth it is the cone of
apex ``0`` tangent to the disc ``(p, R)`` cut off by the disc ``(p / tau, R / tau)``
(van den Berg et al. 2011, figure 2); growth moves every boundary out by ``g``: the
cone's apex to ``-(g / R) p``, its legs parallel to the old ones, the cut-off
disc's radius to ``R / tau + g``. Both sets are convex.

**Time to collision** of ``u``: the least ``t >= 0`` with
``|p - u t| = R + g t``, the smaller root of the quadratic
``(|u|^2 - g^2) t^2 - 2 (p . u + R g) t + |p|^2 - R^2 = 0`` (:func:`time_to_collision`);
``v`` lies in ``VO`` exactly when it is at most ``tau``.

**ORCA half-plane** (van den Berg et al. 2011, section 4): with ``u`` the smallest
change of the relative velocity that takes it to the boundary of ``VO - v_j``
(:func:`orca_line`), the half-plane of the velocities ``v`` with
``(v - (v_opt + share u)) . n >= 0``, ``n`` the boundary's outward normal there;
``share = 1`` against an obstacle that does not react (the robot takes the whole
avoidance on itself), ``1/2`` against a robot that runs ORCA too. A half-plane is
``(point, direction)``: the allowed side is the left of the direction,
``det(direction, v - point) >= 0``. With ``share = 1`` a supporting line of the
convex ``VO`` at the point nearest ``v_opt``: every velocity it allows lies outside
the velocity obstacle.

When the discs overlap already (``|p| <= R``) the half-plane is the one that
separates them within one control period ``dt`` (the cut-off disc
``(p / dt, R / dt + g)``), as in the paper's implementation.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.jit import njit

__all__ = ["clear_of", "orca_line", "orca_lines", "time_to_collision", "times_to_collision"]

_INF = math.inf


@njit(cache=True, nogil=True)
def time_to_collision(px: float, py: float, ux: float, uy: float, r: float,
                      g: float) -> float:  # pragma: no cover - compiled
    """Seconds until a disc at ``p`` (radius ``r + g t``) meets the origin moving at ``u``.

    The least ``t >= 0`` with ``|p - u t| <= r + g t``; ``inf`` if never. When they
    overlap already (``|p| <= r``) it is ``0`` if the overlap deepens (``p . u + r g
    > 0``), else the time at which a growing disc catches up again (``inf`` if it
    does not).

    Parameters
    ----------
    px, py : float
        The disc's centre relative to the robot's, metres.
    ux, uy : float
        The robot's velocity relative to the disc's, m/s.
    r : float
        Combined radius, metres.
    g : float
        Growth of the radius, m/s (``>= 0``).

    Returns
    -------
    float
        Seconds.

    Examples
    --------
    >>> time_to_collision(3.0, 0.0, 1.0, 0.0, 1.0, 0.0)
    2.0
    >>> time_to_collision(3.0, 0.0, 1.0, 0.0, 1.0, 1.0)   # |3 - t| = 1 + t
    1.0
    >>> time_to_collision(3.0, 0.0, 0.0, 1.0, 1.0, 0.0)
    inf
    """
    c = px * px + py * py - r * r
    b = px * ux + py * uy + r * g
    a = ux * ux + uy * uy - g * g
    if c <= 0.0:
        if b > 0.0:
            return 0.0
        if a >= 0.0:
            return _INF
        d = b * b - a * c
        if d <= 0.0:
            return 0.0       # the growing disc never lets go
        return (b - math.sqrt(d)) / a      # the larger root: where it catches up
    # f(t) = a t^2 - 2 b t + c, f(0) = c > 0: its first zero, by the stable form
    # c / (b + sqrt(b^2 - a c)) of the smaller root (a = 0 included)
    d = b * b - a * c
    if d < 0.0:
        return _INF
    s = b + math.sqrt(d)
    if s <= 0.0:
        return _INF
    return c / s


@njit(cache=True, nogil=True)
def clear_of(points: Any, xy: Any, rad: Any, slack: float) -> Any:  # pragma: no cover
    """Which ``points (k, 2)`` lie farther than ``rad[j] + slack`` from every ``xy[j]``.

    Examples
    --------
    >>> clear_of(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 0.1]]),
    ...          np.array([0.2]), 0.0).tolist()
    [False, True]
    """
    k = points.shape[0]
    out = np.ones(k, dtype=np.bool_)
    for i in range(k):
        for j in range(xy.shape[0]):
            dx = points[i, 0] - xy[j, 0]
            dy = points[i, 1] - xy[j, 1]
            r = rad[j] + slack
            if dx * dx + dy * dy <= r * r:
                out[i] = False
                break
    return out


@njit(cache=True, nogil=True)
def times_to_collision(cand: Any, rel: Any, vel: Any, rad: Any, growth: Any,
                       horizon: Any) -> Any:  # pragma: no cover - compiled
    """For each candidate velocity, its least time to collision as a fraction of the horizon.

    ``out[k] = min_j ttc_j(cand[k] - vel[j]) / horizon[j]`` (``inf`` without
    neighbours): candidate ``k`` lies outside every truncated velocity obstacle
    exactly when ``out[k] >= 1``.

    Parameters
    ----------
    cand : ndarray, shape (m, 2)
        The robot's velocities, m/s (world frame).
    rel, vel : ndarray, shape (n, 2)
        The neighbours' centres relative to the robot (m) and velocities (m/s).
    rad, growth, horizon : ndarray, shape (n,)
        Combined radii (m), growths (m/s), time horizons (s, ``> 0``).

    Returns
    -------
    ndarray of float64, shape (m,)
    """
    m = cand.shape[0]
    n = rel.shape[0]
    out = np.full(m, _INF)
    for k in range(m):
        best = _INF
        for j in range(n):
            t = time_to_collision(rel[j, 0], rel[j, 1], cand[k, 0] - vel[j, 0],
                                  cand[k, 1] - vel[j, 1], rad[j], growth[j])
            f = t / horizon[j]
            if f < best:
                best = f
        out[k] = best
    return out


@njit(cache=True, nogil=True)
def orca_line(px: float, py: float, wx: float, wy: float, r: float, g: float, tau: float,
              dt: float) -> tuple[float, float, float, float]:  # pragma: no cover
    """The smallest change ``u`` that takes a relative velocity to the edge of ``VO``.

    Parameters
    ----------
    px, py : float
        The disc's centre relative to the robot's, metres.
    wx, wy : float
        The relative velocity ``v_opt - v_j``, m/s.
    r, g : float
        Combined radius (m, ``> 0``) and its growth (m/s).
    tau : float
        Time horizon, seconds (``> 0``).
    dt : float
        The control period, seconds: the horizon when the discs overlap already.

    Returns
    -------
    ux, uy, dx, dy : float
        ``u`` (m/s) and the unit direction of the boundary at ``v + u``, oriented so
        that the outside of ``VO`` (the allowed side) lies on its left.

    Examples
    --------
    A disc 2 m ahead, combined radius 1, horizon 2 s; relative velocity (0.8, 0):
    the nearest edge is the cut-off circle (centre (1, 0), radius 0.5) at (0.5, 0).

    >>> [round(a, 9) for a in orca_line(2.0, 0.0, 0.8, 0.0, 1.0, 0.0, 2.0, 0.1)]
    [-0.3, 0.0, 0.0, 1.0]
    """
    dist2 = px * px + py * py
    r2 = r * r
    if dist2 > r2:
        inv = 1.0 / tau
        rho = r * inv + g
        # w: from the cut-off disc's centre to the relative velocity
        cx = wx - inv * px
        cy = wy - inv * py
        wl2 = cx * cx + cy * cy
        dot = cx * px + cy * py
        if dot < 0.0 and dot * dot > r2 * wl2:
            # nearest to the cut-off circle
            wl = math.sqrt(wl2)
            nx = cx / wl
            ny = cy / wl
            return (rho - wl) * nx, (rho - wl) * ny, ny, -nx
        # nearest to a leg: a line through the apex a = -(g / r) p
        leg = math.sqrt(dist2 - r2)
        if px * cy - py * cx > 0.0:      # the left leg (p turned counter-clockwise)
            dx = (px * leg - py * r) / dist2
            dy = (px * r + py * leg) / dist2
        else:                            # the right leg, pointing back to the apex
            dx = -(px * leg + py * r) / dist2
            dy = -(-px * r + py * leg) / dist2
        ax = -(g / r) * px
        ay = -(g / r) * py
        s = (wx - ax) * dx + (wy - ay) * dy
        return ax + s * dx - wx, ay + s * dy - wy, dx, dy
    # overlapping now: leave the overlap within one period
    inv = 1.0 / dt
    rho = r * inv + g
    cx = wx - inv * px
    cy = wy - inv * py
    wl = math.sqrt(cx * cx + cy * cy)
    if wl > 1e-12:
        nx = cx / wl
        ny = cy / wl
    else:
        pl = math.sqrt(dist2)
        if pl > 1e-12:
            nx = -px / pl
            ny = -py / pl
        else:
            nx = 1.0
            ny = 0.0
    return (rho - wl) * nx, (rho - wl) * ny, ny, -nx


@njit(cache=True, nogil=True)
def _orca_lines(vx: float, vy: float, rel: Any, vel: Any, rad: Any, growth: Any,
                horizon: Any, share: Any, dt: float) -> Any:  # pragma: no cover
    n = rel.shape[0]
    out = np.empty((n, 4))
    for j in range(n):
        ux, uy, dx, dy = orca_line(rel[j, 0], rel[j, 1], vx - vel[j, 0], vy - vel[j, 1],
                                   rad[j], growth[j], horizon[j], dt)
        out[j, 0] = vx + share[j] * ux
        out[j, 1] = vy + share[j] * uy
        out[j, 2] = dx
        out[j, 3] = dy
    return out


def orca_lines(v_opt: tuple[float, float], rel: NDArray[np.float64],
               vel: NDArray[np.float64], rad: NDArray[np.float64],
               growth: NDArray[np.float64], horizon: NDArray[np.float64],
               share: NDArray[np.float64], dt: float) -> NDArray[np.float64]:
    """Every neighbour's ORCA half-plane, rows ``(point_x, point_y, dir_x, dir_y)``.

    ``point = v_opt + share_j u_j`` with ``u_j`` and the direction from
    :func:`orca_line` (allowed: the left of the direction).

    Parameters
    ----------
    v_opt : (float, float)
        The velocity the half-planes are built about (the robot's present one), m/s.
    rel, vel : ndarray, shape (n, 2)
        Centres relative to the robot (m), velocities (m/s).
    rad, growth, horizon, share : ndarray, shape (n,)
        Combined radii, growths, time horizons, responsibilities (1 or 1/2).
    dt : float
        The control period, seconds.

    Returns
    -------
    ndarray of float64, shape (n, 4)
    """
    return _orca_lines(float(v_opt[0]), float(v_opt[1]), np.ascontiguousarray(rel, np.float64),
                       np.ascontiguousarray(vel, np.float64),
                       np.ascontiguousarray(rad, np.float64),
                       np.ascontiguousarray(growth, np.float64),
                       np.ascontiguousarray(horizon, np.float64),
                       np.ascontiguousarray(share, np.float64), float(dt))
