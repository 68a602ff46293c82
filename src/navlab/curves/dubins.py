r"""Dubins curves: the shortest forward path between two poses at a bounded curvature.

Dubins (1957) showed that the shortest path of a car that only drives forward, with
turning radius at least ``r``, between two poses is one of six *words* of at most
three pieces: arcs of radius ``r`` turning left (``L``) or right (``R``) and straight
lines (``S``): ``LSL``, ``RSR``, ``LSR``, ``RSL``, ``RLR``, ``LRL``. Each word's piece
lengths have a closed form in the scaled problem (Shkel and Lumelsky 2001: the start
at the origin facing ``alpha``, the goal ``d = D / r`` away on the x axis facing
``beta``); the shortest feasible word is the curve. Lengths of arcs are ``r`` times
their turn; :meth:`Curve.sample` integrates the pieces exactly.

Examples
--------
>>> c = dubins((0.0, 0.0, 0.0), (3.0, 1.0, 1.5707963267948966), 1.0)
>>> c.word, round(c.length, 9), [(t, round(s, 9)) for t, s in c.segments]
('LSL', 3.570796327, [('L', 0.0), ('S', 2.0), ('L', 1.570796327)])
>>> c.sample(0.5)[-1].round(9).tolist()
[3.0, 1.0, 1.570796327]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.jit import njit

__all__ = ["WORDS", "Curve", "dubins", "dubins_length", "dubins_lengths"]

#: the six candidate words
WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")

_TAU = 2.0 * math.pi
#: how far below zero a square (or beyond 1 a cosine) may fall by rounding alone
_EPS = 1e-10


@njit(cache=True)
def _mod(a: float) -> float:
    """``a`` in [0, 2 pi)."""
    m = a - _TAU * math.floor(a / _TAU)
    return m if m < _TAU else 0.0


@njit(cache=True)
def _word_k(k: int, a: float, b: float, d: float) -> tuple[bool, float, float, float]:
    """Word ``WORDS[k]``: whether it exists, and its scaled piece lengths ``(t, p, q)``.

    Turns in radians; compiled, for the lengths alone (:func:`dubins_lengths`).
    """
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    if k == 0:      # LSL
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
        if p2 < -_EPS:
            return False, 0.0, 0.0, 0.0
        p2 = max(p2, 0.0)   # a tangent word at the edge of existing (a quarter circle)
        th = math.atan2(cb - ca, d + sa - sb)
        return True, _mod(th - a), math.sqrt(p2), _mod(b - th)
    if k == 1:      # RSR
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
        if p2 < -_EPS:
            return False, 0.0, 0.0, 0.0
        p2 = max(p2, 0.0)   # a tangent word at the edge of existing (a quarter circle)
        th = math.atan2(ca - cb, d - sa + sb)
        return True, _mod(a - th), math.sqrt(p2), _mod(th - b)
    if k == 2:      # LSR
        p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
        if p2 < -_EPS:
            return False, 0.0, 0.0, 0.0
        p2 = max(p2, 0.0)   # a tangent word at the edge of existing (a quarter circle)
        p = math.sqrt(p2)
        th = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        return True, _mod(th - a), p, _mod(th - b)
    if k == 3:      # RSL
        p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb)
        if p2 < -_EPS:
            return False, 0.0, 0.0, 0.0
        p2 = max(p2, 0.0)   # a tangent word at the edge of existing (a quarter circle)
        p = math.sqrt(p2)
        th = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        return True, _mod(a - th), p, _mod(b - th)
    if k == 4:      # RLR
        c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
        if abs(c) > 1.0 + _EPS:
            return False, 0.0, 0.0, 0.0
        c = min(max(c, -1.0), 1.0)
        p = _mod(_TAU - math.acos(c))
        t = _mod(a - math.atan2(ca - cb, d - sa + sb) + p / 2.0)
        return True, t, p, _mod(a - b - t + p)
    # LRL
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
    if abs(c) > 1.0 + _EPS:
        return False, 0.0, 0.0, 0.0
    c = min(max(c, -1.0), 1.0)
    p = _mod(_TAU - math.acos(c))
    t = _mod(-a - math.atan2(ca - cb, d + sa - sb) + p / 2.0)
    return True, t, p, _mod(b - a - t + p)


def _word(word: str, a: float, b: float, d: float) -> tuple[float, float, float] | None:
    """The scaled piece lengths ``(t, p, q)`` of ``word`` (turns in radians), or ``None``."""
    ok, t, p, q = _word_k(WORDS.index(word), a, b, d)
    return (t, p, q) if ok else None


@njit(cache=True)
def _pose_length(x0: float, y0: float, t0: float, x1: float, y1: float, t1: float,
                 radius: float) -> float:
    """The shortest word's length from ``(x0, y0, t0)`` to ``(x1, y1, t1)``."""
    dx, dy = x1 - x0, y1 - y0
    d = math.sqrt(dx * dx + dy * dy) / radius
    phi = math.atan2(dy, dx) if d > 0 else 0.0
    a, b = _mod(t0 - phi), _mod(t1 - phi)
    best = math.inf
    for k in range(6):
        ok, t, p, q = _word_k(k, a, b, d)
        if ok:
            best = min(best, t + p + q)
    return best * radius


@njit(cache=True)
def _lengths(q0: NDArray[np.float64], q1: NDArray[np.float64],
             radius: float) -> NDArray[np.float64]:
    n = max(len(q0), len(q1))
    out = np.empty(n)
    for i in range(n):
        a = q0[i if len(q0) > 1 else 0]
        b = q1[i if len(q1) > 1 else 0]
        out[i] = _pose_length(a[0], a[1], a[2], b[0], b[1], b[2], radius)
    return out


@dataclass(frozen=True)
class Curve:
    """A shortest path of pieces: arcs of radius ``radius`` and straight lines.

    Attributes
    ----------
    start : (float, float, float)
        ``(x, y, theta)``.
    radius : float
    word : str
        Its pieces' kinds, e.g. ``"LSR"``.
    segments : tuple of (str, float)
        Each piece's kind (``L``, ``S``, ``R``) and length (in the poses' units;
        positive: forward).
    """

    start: tuple[float, float, float]
    radius: float
    word: str
    segments: tuple[tuple[str, float], ...]

    @property
    def length(self) -> float:
        """The path's length: the sum of its pieces'."""
        return float(sum(abs(s) for _k, s in self.segments))

    def sample(self, step: float) -> NDArray[np.float64]:
        """Poses along the curve, ``(n, 3)``: the start, then at most ``step`` apart, the end.

        Each piece is integrated exactly from where the last ended (no drift).
        """
        if not (step > 0 and math.isfinite(step)):
            raise InvalidOption(f"step must be a number > 0, got {step!r}")
        x, y, th = self.start
        r = self.radius
        out = [(x, y, th)]
        for kind, length in self.segments:
            n = max(math.ceil(abs(length) / step), 1) if length else 0
            x0, y0, t0 = x, y, th
            for k in range(1, n + 1):
                s = length * k / n
                if kind == "S":
                    x, y, th = x0 + s * math.cos(t0), y0 + s * math.sin(t0), t0
                else:
                    turn = s / r if kind == "L" else -s / r
                    side = 1.0 if kind == "L" else -1.0
                    x = x0 + side * r * (math.sin(t0 + turn) - math.sin(t0))
                    y = y0 - side * r * (math.cos(t0 + turn) - math.cos(t0))
                    th = t0 + turn
                out.append((x, y, th))
        a = np.array(out, dtype=np.float64)
        a[:, 2] = np.mod(a[:, 2] + math.pi, _TAU) - math.pi
        return a


def _check(q: Sequence[float], name: str) -> tuple[float, float, float]:
    try:
        x, y, th = (float(v) for v in q)
    except (TypeError, ValueError):
        raise InvalidOption(f"{name} must be (x, y, theta), got {q!r}") from None
    if not all(math.isfinite(v) for v in (x, y, th)):
        raise InvalidOption(f"{name} must be finite, got {q!r}")
    return x, y, th


def _inputs(q0: Sequence[float], q1: Sequence[float], radius: float) -> tuple[
        tuple[float, float, float], tuple[float, float, float]]:
    """The two poses as floats, checked with the radius (one line for what is wrong)."""
    if not (isinstance(radius, (int, float)) and math.isfinite(radius) and radius > 0):
        raise InvalidOption(f"radius must be a number > 0, got {radius!r}")
    return _check(q0, "q0"), _check(q1, "q1")


def _curve(start: tuple[float, float, float], radius: float,
           pieces: Sequence[tuple[str, float]]) -> Curve:
    """The :class:`Curve` of scaled pieces (turns in radians, lines in radii)."""
    segs = tuple((k, float(v * radius) + 0.0) for k, v in pieces)
    return Curve(start, float(radius), "".join(k for k, _v in pieces), segs)


def _solve(q0: Sequence[float], q1: Sequence[float],
           radius: float) -> tuple[tuple[float, float, float], str, tuple[float, float, float]]:
    a0, a1 = _inputs(q0, q1, radius)
    dx, dy = a1[0] - a0[0], a1[1] - a0[1]
    d = math.hypot(dx, dy) / radius
    phi = math.atan2(dy, dx) if d > 0 else 0.0
    a, b = _mod(a0[2] - phi), _mod(a1[2] - phi)
    best: tuple[float, str, tuple[float, float, float]] | None = None
    for w in WORDS:
        tpq = _word(w, a, b, d)
        if tpq is None:
            continue
        total = tpq[0] + tpq[1] + tpq[2]
        if best is None or total < best[0]:
            best = (total, w, tpq)
    assert best is not None           # LSL or RSR always exists (Dubins 1957)
    return a0, best[1], best[2]


def dubins(q0: Sequence[float], q1: Sequence[float], radius: float) -> Curve:
    """The shortest forward path from pose ``q0`` to ``q1`` at turning radius ``radius``.

    Parameters
    ----------
    q0, q1 : (float, float, float)
        ``(x, y, theta)``, theta in radians.
    radius : float
        The least turning radius (> 0), in the poses' units.

    Returns
    -------
    Curve
    """
    start, word, tpq = _solve(q0, q1, radius)
    return _curve(start, radius, list(zip(word, tpq, strict=True)))


def dubins_length(q0: Sequence[float], q1: Sequence[float], radius: float) -> float:
    """The length of :func:`dubins` ``(q0, q1, radius)``.

    Examples
    --------
    >>> round(dubins_length((0, 0, 0), (0, 0, 3.141592653589793), 1.0), 6)   # 7 pi / 3
    7.330383
    """
    a0, a1 = _inputs(q0, q1, radius)
    return float(_pose_length(*a0, *a1, float(radius)))


def dubins_lengths(q0: ArrayLike, q1: ArrayLike, radius: float) -> NDArray[np.float64]:
    """:func:`dubins_length` of many pose pairs: ``(n, 3)`` arrays (or one pose each).

    Examples
    --------
    >>> dubins_lengths([(0, 0, 0), (1, 0, 0)], (3, 0, 0), 1.0).round(9).tolist()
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
