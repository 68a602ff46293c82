"""Smoothing that never leaves free C-space.

:func:`smooth` is the classic gradient smoother of a polyline ``x`` (kept fixed) into
``y``: each interior point moves by

    ``weight_data * (x_i - y_i) + weight_smooth * (y_{i-1} + y_{i+1} - 2 y_i)``

a gradient step on ``weight_data * |x - y|^2 + weight_smooth * |second difference of
y|^2`` (to first order), with the end points fixed. The points are updated in two
interleaved halves (odd, then even indices), so the two segments beside each moving
point join fixed neighbours and can be checked exactly with the traversal of
:mod:`navlab.geometry.raycast`; a move that would make either segment touch a blocked
cell is not taken. The path is collision-free before every step, hence after the
last one.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.geometry.collision import as_points, segments_free
from navlab.path.simplify import Blocked, collapse_collinear, require_free

__all__ = ["densify", "smooth"]


def densify(points: ArrayLike, max_step: float) -> NDArray[np.float64]:
    """Insert evenly spaced points so that no segment is longer than ``max_step``.

    The new points lie on the polyline, so it touches the same cells.

    Examples
    --------
    >>> densify([(0, 0), (2, 0), (2, 1)], 1.0).tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
    """
    step = float(max_step)
    if not (math.isfinite(step) and step > 0):
        raise InvalidOption(f"max_step must be a positive number, got {max_step!r}")
    p = as_points(points)
    if len(p) < 2:
        return p
    out = [p[:1]]
    for a, b in itertools.pairwise(p):
        k = max(math.ceil(float(np.hypot(*(b - a))) / step - 1e-9), 1)
        t = np.arange(1, k + 1, dtype=np.float64)[:, None] / k
        out.append(a + t * (b - a))
    return np.concatenate(out)


def _number(value: float, name: str, *, lo: float, hi: float = math.inf) -> float:
    v = float(value)
    if isinstance(value, bool) or not (math.isfinite(v) and lo <= v <= hi):
        raise InvalidOption(f"{name} must be a number in [{lo:g}, {hi:g}], got {value!r}")
    return v


def smooth(
    points: ArrayLike,
    grid: Blocked,
    *,
    weight_data: float = 0.1,
    weight_smooth: float = 0.4,
    max_step: float = 1.0,
    iterations: int = 500,
    tolerance: float = 1e-4,
    corners: bool = True,
) -> NDArray[np.float64]:
    """Smooth a collision-free polyline without letting it touch a blocked cell.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        A collision-free polyline, continuous cell coordinates.
    grid : GridMap or ndarray of bool
        Blocked cells (the inflated map for a round robot).
    weight_data : float, default 0.1
        Pull toward the input, in ``[0, 1]``.
    weight_smooth : float, default 0.4
        Pull toward the neighbours' midpoint, in ``[0, 0.5]``.
    max_step : float, default 1
        The path is first straightened of collinear runs and resampled
        (:func:`densify`) so that points are at most this far apart (cells).
    iterations : int, default 500
        Most sweeps.
    tolerance : float, default 1e-4
        Stop when no point moves farther than this in a sweep (cells).
    corners : bool, default True
        Traversal rule of the collision test.

    Returns
    -------
    ndarray of float64, shape (m, 2)
        The smoothed path: same end points, collision-free on ``grid``.

    Raises
    ------
    InvalidOption
        A parameter out of range, or an input path that collides.

    Examples
    --------
    >>> import numpy as np
    >>> free = np.zeros((6, 6), bool)
    >>> corner = [(0, 0), (5, 0), (5, 5)]
    >>> out = smooth(corner, free)
    >>> out[0].tolist(), out[-1].tolist(), len(out) > 3
    ([0.0, 0.0], [5.0, 5.0], True)
    >>> bool(np.hypot(*(out - (5, 0)).T).min() > 0.5)      # the corner is rounded off
    True
    """
    a = _number(weight_data, "weight_data", lo=0.0, hi=1.0)
    b = _number(weight_smooth, "weight_smooth", lo=0.0, hi=0.5)
    tol = _number(tolerance, "tolerance", lo=0.0)
    if isinstance(iterations, bool) or int(iterations) != iterations or iterations < 0:
        raise InvalidOption(f"iterations must be an integer >= 0, got {iterations!r}")
    p = as_points(points)
    require_free(grid, p, corners, "smooth")
    if len(p) < 3:
        return p
    x = densify(collapse_collinear(p), max_step)
    y = x.copy()
    n = len(y)
    halves = [np.arange(1, n - 1, 2), np.arange(2, n - 1, 2)]
    for _ in range(int(iterations)):
        moved = 0.0
        for idx in halves:
            if idx.size == 0:
                continue
            prop = y[idx] + a * (x[idx] - y[idx]) + b * (y[idx - 1] + y[idx + 1] - 2 * y[idx])
            ok = (segments_free(grid, y[idx - 1], prop, corners=corners)
                  & segments_free(grid, prop, y[idx + 1], corners=corners))
            if ok.any():
                step = np.hypot(*(prop[ok] - y[idx[ok]]).T)
                moved = max(moved, float(step.max()))
                y[idx[ok]] = prop[ok]
        if moved <= tol:
            break
    return y
