r"""Reeds-Shepp curves: the shortest path forward and in reverse at a bounded curvature.

Reeds and Shepp (1990) showed that the shortest path of a car that may reverse, with
turning radius at least ``r``, is among 48 words of at most five pieces, arcs (``L``,
``R``) and lines (``S``), each driven forward or in reverse, in nine families: ``CSC``,
``CCC``, ``CCCC``, ``CCSC``, ``CCSCC`` (``C`` an arc). Each family has a closed form
for a goal ``(x, y, phi)`` scaled by ``1 / r`` relative to the start; three symmetries
give the other words of a family from one: *time-flip* (drive every piece the other
way: the goal ``(-x, y, -phi)``), *reflection* (swap left and right: ``(x, -y,
-phi)``) and, for the families that are not their own mirror in time, *backwards*
(the pieces in reverse order, for the goal as seen from its own pose). The shortest
valid candidate is the curve. Piece lengths are signed: negative is reverse.

Examples
--------
>>> c = reeds_shepp((0.0, 0.0, 0.0), (-2.0, 0.0, 0.0), 1.0)    # straight back
>>> c.word, [(k, round(s, 9)) for k, s in c.segments if s]
('LSL', [('S', -2.0)])
>>> round(reeds_shepp_length((0, 0, 0), (0, 0, 3.141592653589793), 1.0), 6)
3.141593
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.jit import njit
from navlab.curves.dubins import Curve, _curve, _inputs

__all__ = ["reeds_shepp", "reeds_shepp_length", "reeds_shepp_lengths"]

_PI = math.pi
_HALF = math.pi / 2.0
_ZERO = 10.0 * 2.220446049250313e-16


@njit(cache=True)
def _mod(a: float) -> float:
    """``a`` in (-pi, pi]."""
    v = a - 2.0 * _PI * math.trunc(a / (2.0 * _PI))      # fmod (numba has no math.fmod)
    if v < -_PI:
        v += 2.0 * _PI
    elif v > _PI:
        v -= 2.0 * _PI
    return v


@njit(cache=True)
def _polar(x: float, y: float) -> tuple[float, float]:
    return math.hypot(x, y), math.atan2(y, x)


@njit(cache=True)
def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple[float, float]:
    delta = _mod(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _mod(t1 + _PI) if t2 < 0 else _mod(t1)
    return tau, _mod(tau - u + v - phi)


Pieces = list[tuple[str, float]]
#: a base word's answer: whether it exists, then its (up to five) signed piece lengths
Found = tuple[bool, float, float, float, float, float]


# each base word: the signed pieces for the goal (x, y, phi) (Reeds and Shepp's formulas
# 8.1-8.11, with the validity conditions on the signs of the pieces); compiled, so that
# the lengths alone (reeds_shepp_lengths, the planners' heuristic) cost a microsecond
@njit(cache=True)
def _lsl(x: float, y: float, phi: float) -> Found:
    u, t = _polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if t >= -_ZERO:
        v = _mod(phi - t)
        if v >= -_ZERO:
            return (True, t, u, v, 0.0, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lsr(x: float, y: float, phi: float) -> Found:
    u1, t1 = _polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
    u1 = u1 * u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        theta = math.atan2(2.0, u)
        t = _mod(t1 + theta)
        v = _mod(t - phi)
        if t >= -_ZERO and v >= -_ZERO:
            return (True, t, u, v, 0.0, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrl(x: float, y: float, phi: float) -> Found:
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    u1, theta = _polar(xi, eta)
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = _mod(theta + 0.5 * u + _PI)
        v = _mod(phi - t + u)
        if t >= -_ZERO and u <= _ZERO:
            return (True, t, u, v, 0.0, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrlr_a(x: float, y: float, phi: float) -> Found:        # LpRupLumRm
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = 0.25 * (2.0 + math.hypot(xi, eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = _tau_omega(u, -u, xi, eta, phi)
        if t >= -_ZERO and v <= _ZERO:
            return (True, t, u, -u, v, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrlr_b(x: float, y: float, phi: float) -> Found:        # LpRumLumRp
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -_HALF:
            t, v = _tau_omega(u, u, xi, eta, phi)
            if t >= -_ZERO and v >= -_ZERO:
                return (True, t, u, u, v, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrsl(x: float, y: float, phi: float) -> Found:          # LpRmSmLm
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    rho, theta = _polar(xi, eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = _mod(theta + math.atan2(r, -2.0))
        v = _mod(phi - _HALF - t)
        if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
            return (True, t, -_HALF, u, v, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrsr(x: float, y: float, phi: float) -> Found:          # LpRmSmRm
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, theta = _polar(-eta, xi)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = _mod(t + _HALF - phi)
        if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
            return (True, t, -_HALF, u, v, 0.0)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def _lrslr(x: float, y: float, phi: float) -> Found:         # LpRmSLmRp
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, _theta = _polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= _ZERO:
            t = _mod(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod(t - phi)
            if t >= -_ZERO and v >= -_ZERO:
                return (True, t, -_HALF, u, -_HALF, v)
    return (False, 0.0, 0.0, 0.0, 0.0, 0.0)


_SWAP = {"L": "R", "R": "L", "S": "S"}

#: the base words' kinds, and whether their backwards form is a word of its own
_KINDS = ("LSL", "LSR", "LRL", "LRLR", "LRLR", "LRSL", "LRSR", "LRSLR")
_BACKWARDS = (False, False, True, False, False, True, True, False)


@njit(cache=True)
def _base(k: int, x: float, y: float, phi: float) -> Found:
    """Base word ``k`` of :data:`_KINDS` for the goal ``(x, y, phi)``."""
    if k == 0:
        return _lsl(x, y, phi)
    if k == 1:
        return _lsr(x, y, phi)
    if k == 2:
        return _lrl(x, y, phi)
    if k == 3:
        return _lrlr_a(x, y, phi)
    if k == 4:
        return _lrlr_b(x, y, phi)
    if k == 5:
        return _lrsl(x, y, phi)
    if k == 6:
        return _lrsr(x, y, phi)
    return _lrslr(x, y, phi)


@njit(cache=True)
def _variant(k: int, v: int, x: float, y: float, phi: float) -> Found:
    """Variant ``v`` (bits: time-flip, reflection, backwards) of base word ``k``."""
    flip, mirror, back = (v & 1) != 0, (v & 2) != 0, (v & 4) != 0
    if back:
        x, y = x * math.cos(phi) + y * math.sin(phi), x * math.sin(phi) - y * math.cos(phi)
    return _base(k, -x if flip else x, -y if mirror else y, -phi if flip != mirror else phi)


@njit(cache=True)
def _scaled_length(x: float, y: float, phi: float) -> float:
    """The shortest word's length for the goal ``(x, y, phi)`` scaled by ``1 / r``."""
    best = math.inf
    for k in range(8):
        for v in range(8 if _BACKWARDS[k] else 4):
            f = _variant(k, v, x, y, phi)
            if f[0]:
                total = abs(f[1]) + abs(f[2]) + abs(f[3]) + abs(f[4]) + abs(f[5])
                best = min(best, total)
    return best


@njit(cache=True)
def _lengths(q0: NDArray[np.float64], q1: NDArray[np.float64],
             radius: float) -> NDArray[np.float64]:
    n = max(len(q0), len(q1))
    out = np.empty(n)
    for i in range(n):
        a = q0[i if len(q0) > 1 else 0]
        b = q1[i if len(q1) > 1 else 0]
        dx, dy = (b[0] - a[0]) / radius, (b[1] - a[1]) / radius
        c, s = math.cos(a[2]), math.sin(a[2])
        out[i] = radius * _scaled_length(c * dx + s * dy, -s * dx + c * dy, b[2] - a[2])
    return out


def _candidates(x: float, y: float, phi: float) -> list[Pieces]:
    out: list[Pieces] = []
    for k, kinds in enumerate(_KINDS):
        for v in range(8 if _BACKWARDS[k] else 4):
            f = _variant(k, v, x, y, phi)
            if not f[0]:
                continue
            p = list(zip(kinds, f[1:1 + len(kinds)], strict=True))
            if v & 1:
                p = [(kind, -s) for kind, s in p]
            if v & 2:
                p = [(_SWAP[kind], s) for kind, s in p]
            if v & 4:
                p = p[::-1]
            out.append(p)
    return out


def _solve(q0: Sequence[float], q1: Sequence[float],
           radius: float) -> tuple[tuple[float, float, float], Pieces]:
    a0, a1 = _inputs(q0, q1, radius)
    dx, dy = (a1[0] - a0[0]) / radius, (a1[1] - a0[1]) / radius
    c, s = math.cos(a0[2]), math.sin(a0[2])
    x, y, phi = c * dx + s * dy, -s * dx + c * dy, a1[2] - a0[2]
    best = min(_candidates(x, y, phi), key=lambda p: sum(abs(v) for _k, v in p))
    return a0, best


def reeds_shepp(q0: Sequence[float], q1: Sequence[float], radius: float) -> Curve:
    """The shortest path from pose ``q0`` to ``q1``, forward or in reverse, at ``radius``.

    Parameters
    ----------
    q0, q1 : (float, float, float)
        ``(x, y, theta)``, theta in radians.
    radius : float
        The least turning radius (> 0), in the poses' units.

    Returns
    -------
    Curve
        Its ``segments`` have signed lengths (negative: reverse); ``word`` the kinds.
    """
    start, pieces = _solve(q0, q1, radius)
    return _curve(start, radius, pieces)


def reeds_shepp_length(q0: Sequence[float], q1: Sequence[float], radius: float) -> float:
    """The length of :func:`reeds_shepp` ``(q0, q1, radius)`` (compiled, a microsecond)."""
    a0, a1 = _inputs(q0, q1, radius)
    return float(_lengths(np.array([a0]), np.array([a1]), float(radius))[0])


def reeds_shepp_lengths(q0: ArrayLike, q1: ArrayLike, radius: float) -> NDArray[np.float64]:
    """:func:`reeds_shepp_length` of many pose pairs: ``(n, 3)`` arrays (or one pose each).

    Examples
    --------
    >>> reeds_shepp_lengths([(0, 0, 0), (1, 0, 0)], (3, 0, 0), 1.0).round(9).tolist()
    [3.0, 2.0]
    """
    a = np.ascontiguousarray(q0, dtype=np.float64).reshape(-1, 3)
    b = np.ascontiguousarray(q1, dtype=np.float64).reshape(-1, 3)
    if not (isinstance(radius, int | float) and math.isfinite(radius) and radius > 0):
        raise InvalidOption(f"radius must be a number > 0, got {radius!r}")
    if len(a) != len(b) and len(a) != 1 and len(b) != 1:
        raise InvalidOption(f"q0 and q1 must have the same number of poses (or one); got "
                            f"{len(a)} and {len(b)}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InvalidOption("a pose is not a finite number")
    return _lengths(a, b, float(radius))
