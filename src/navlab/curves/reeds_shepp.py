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
from collections.abc import Callable, Sequence

from navlab.curves.dubins import Curve, _curve, _inputs

__all__ = ["reeds_shepp", "reeds_shepp_length"]

_PI = math.pi
_HALF = math.pi / 2.0
_ZERO = 10.0 * 2.220446049250313e-16


def _mod(a: float) -> float:
    """``a`` in (-pi, pi]."""
    v = math.fmod(a, 2.0 * _PI)
    if v < -_PI:
        v += 2.0 * _PI
    elif v > _PI:
        v -= 2.0 * _PI
    return v


def _polar(x: float, y: float) -> tuple[float, float]:
    return math.hypot(x, y), math.atan2(y, x)


def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple[float, float]:
    delta = _mod(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _mod(t1 + _PI) if t2 < 0 else _mod(t1)
    return tau, _mod(tau - u + v - phi)


Pieces = list[tuple[str, float]]


# each base word: the pieces for the goal (x, y, phi), or None (Reeds and Shepp's
# formulas 8.1-8.11, with the validity conditions on the signs of the pieces)
def _lsl(x: float, y: float, phi: float) -> Pieces | None:
    u, t = _polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if t >= -_ZERO:
        v = _mod(phi - t)
        if v >= -_ZERO:
            return [("L", t), ("S", u), ("L", v)]
    return None


def _lsr(x: float, y: float, phi: float) -> Pieces | None:
    u1, t1 = _polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
    u1 = u1 * u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        theta = math.atan2(2.0, u)
        t = _mod(t1 + theta)
        v = _mod(t - phi)
        if t >= -_ZERO and v >= -_ZERO:
            return [("L", t), ("S", u), ("R", v)]
    return None


def _lrl(x: float, y: float, phi: float) -> Pieces | None:
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    u1, theta = _polar(xi, eta)
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = _mod(theta + 0.5 * u + _PI)
        v = _mod(phi - t + u)
        if t >= -_ZERO and u <= _ZERO:
            return [("L", t), ("R", u), ("L", v)]
    return None


def _lrlr_a(x: float, y: float, phi: float) -> Pieces | None:        # LpRupLumRm
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = 0.25 * (2.0 + math.hypot(xi, eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = _tau_omega(u, -u, xi, eta, phi)
        if t >= -_ZERO and v <= _ZERO:
            return [("L", t), ("R", u), ("L", -u), ("R", v)]
    return None


def _lrlr_b(x: float, y: float, phi: float) -> Pieces | None:        # LpRumLumRp
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -_HALF:
            t, v = _tau_omega(u, u, xi, eta, phi)
            if t >= -_ZERO and v >= -_ZERO:
                return [("L", t), ("R", u), ("L", u), ("R", v)]
    return None


def _lrsl(x: float, y: float, phi: float) -> Pieces | None:          # LpRmSmLm
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    rho, theta = _polar(xi, eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = _mod(theta + math.atan2(r, -2.0))
        v = _mod(phi - _HALF - t)
        if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
            return [("L", t), ("R", -_HALF), ("S", u), ("L", v)]
    return None


def _lrsr(x: float, y: float, phi: float) -> Pieces | None:          # LpRmSmRm
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, theta = _polar(-eta, xi)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = _mod(t + _HALF - phi)
        if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
            return [("L", t), ("R", -_HALF), ("S", u), ("R", v)]
    return None


def _lrslr(x: float, y: float, phi: float) -> Pieces | None:         # LpRmSLmRp
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, _theta = _polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= _ZERO:
            t = _mod(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod(t - phi)
            if t >= -_ZERO and v >= -_ZERO:
                return [("L", t), ("R", -_HALF), ("S", u), ("L", -_HALF), ("R", v)]
    return None


_SWAP = {"L": "R", "R": "L", "S": "S"}

#: the base words, and whether their backwards form is a word of its own
_FAMILIES: tuple[tuple[Callable[[float, float, float], Pieces | None], bool], ...] = (
    (_lsl, False), (_lsr, False),                   # CSC
    (_lrl, True),                                   # CCC
    (_lrlr_a, False), (_lrlr_b, False),             # CCCC
    (_lrsl, True), (_lrsr, True),                   # CCSC
    (_lrslr, False),                                # CCSCC
)


def _candidates(x: float, y: float, phi: float) -> list[Pieces]:
    out: list[Pieces] = []
    xb = x * math.cos(phi) + y * math.sin(phi)
    yb = x * math.sin(phi) - y * math.cos(phi)
    for base, backwards in _FAMILIES:
        goals = [(x, y, phi, False)] + ([(xb, yb, phi, True)] if backwards else [])
        for gx, gy, gphi, back in goals:
            for flip in (False, True):
                for mirror in (False, True):
                    p = base(-gx if flip else gx, -gy if mirror else gy,
                             -gphi if flip != mirror else gphi)
                    if p is None:
                        continue
                    if flip:
                        p = [(k, -s) for k, s in p]
                    if mirror:
                        p = [(_SWAP[k], s) for k, s in p]
                    if back:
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
    """The length of :func:`reeds_shepp` ``(q0, q1, radius)``."""
    _start, pieces = _solve(q0, q1, radius)
    return float(sum(abs(v) for _k, v in pieces) * radius)
