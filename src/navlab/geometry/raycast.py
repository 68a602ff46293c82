"""Exact traversal of a segment over the grid: the one line-of-sight mechanism.

Every tool that asks "which cells does this straight line touch?" uses this module:
path simplification and smoothing, any-angle and sampling planners, the simulated
range sensor. There are no private copies.

Coordinates are *continuous cell coordinates*: ``(x, y)`` with ``x`` along columns
and ``y`` along rows (down), the centre of cell ``(i, j)`` at exactly ``(i, j)`` and its
square ``[i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]``; that is the frame of
:class:`~navlab.core.grid.GridMap` cells and of the pictures. A path of cells is a
polyline of cell centres in this frame. World points convert with
:meth:`GridMap.world_to_point` and :meth:`GridMap.cell_to_world`.

Two traversal rules, chosen with ``corners``:

``corners=True`` (default, the *closed supercover*)
    every cell whose closed square the segment meets, including the cells it only
    touches at a corner point. A diagonal step between two cell centres then touches
    the two side cells too, which is exactly the "no corner cutting" rule of the
    planners, so a grid path is collision-free under this rule if and only if the
    default move model accepts it. This is the rule for collision checks.
``corners=False`` (the *proper* crossing)
    only the cells that contain a piece of the segment of positive length (cells
    touched at a single corner point are left out). This is the rule for measuring
    what a path drives through (clearance, arc length per cell) and for planners that
    allow corner cutting.

A point within ``1e-9`` cells of a cell boundary counts as on it, so rounding never
lets a segment slip between two cells that touch at a corner. Cells come out in the
order the segment meets them, each with the parameter interval ``[t_in, t_out]``
(``0`` at ``p0``, ``1`` at ``p1``) over which it is touched.

The walk is an Amanatides-Woo style traversal: it steps from one grid-line crossing to
the next, so the work is proportional to the number of cells touched, and it is
compiled with numba (cached on disk like the search kernels).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.jit import njit

__all__ = [
    "EPS",
    "Traversal",
    "as_blocked",
    "cast_rays",
    "first_blocked",
    "segment_cost_nb",
    "segment_hit_nb",
    "segment_integrals",
    "traverse",
]

#: Distance (cells) within which a point counts as lying on a cell boundary.
EPS = 1e-9

_C: dict[str, Any] = {"cache": True, "nogil": True}


# ------------------------------------------------------------------- kernels
@njit(**_C)
def _axis_range(u: float, eps: float) -> tuple[int, int]:  # pragma: no cover - compiled
    """Cells (inclusive range) whose closed extent on one axis contains ``u``.

    ``u`` is the coordinate shifted by +0.5, so cell ``k`` spans ``[k, k + 1]``.
    """
    r = np.floor(u + 0.5)
    if abs(u - r) <= eps:
        return int(r) - 1, int(r)
    f = int(np.floor(u))
    return f, f


@njit(**_C)
def _emit(i0: int, i1: int, j0: int, j1: int, ta: float, tb: float,
          blocked: Any, check: bool, outside_blocked: bool,
          cells: Any, tin: Any, tout: Any, n: int) -> tuple[int, bool]:  # pragma: no cover
    """Record (or test) the cells ``[i0..i1] x [j0..j1]`` touched over ``[ta, tb]``.

    Returns the new record count and whether a blocked cell was met (``check`` mode).
    """
    h, w = blocked.shape
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if check:
                if i < 0 or j < 0 or i >= w or j >= h:
                    if outside_blocked:
                        return n, True
                elif blocked[j, i]:
                    return n, True
                continue
            # A cell is touched over one interval of t (its square is convex), so a
            # repeat can only be among the last two groups (at most 8 records).
            found = False
            k = n - 1
            while k >= 0 and k >= n - 8:
                if cells[k, 0] == i and cells[k, 1] == j:
                    if tb > tout[k]:
                        tout[k] = tb
                    found = True
                    break
                k -= 1
            if not found:
                cells[n, 0] = i
                cells[n, 1] = j
                tin[n] = ta
                tout[n] = tb
                n += 1
    return n, False


@njit(**_C)
def _walk(x0: float, y0: float, x1: float, y1: float, corners: bool, eps: float,
          blocked: Any, check: bool, outside_blocked: bool,
          cells: Any, tin: Any, tout: Any) -> tuple[int, float]:  # pragma: no cover
    """Traverse the segment; record cells or stop at the first blocked one.

    Returns ``(number of cells recorded, t of the first blocked cell or -1)``.
    """
    u0 = x0 + 0.5
    v0 = y0 + 0.5
    du = x1 - x0
    dv = y1 - y0
    n = 0
    span = max(abs(du), abs(dv))
    if span <= eps:
        if corners:
            ia, ib = _axis_range(u0, eps)
            ja, jb = _axis_range(v0, eps)
        else:
            ia = ib = int(np.floor(u0))
            ja = jb = int(np.floor(v0))
        n, hit = _emit(ia, ib, ja, jb, 0.0, 1.0, blocked, check, outside_blocked,
                       cells, tin, tout, n)
        return n, (0.0 if hit else -1.0)
    eps_t = eps / span
    inf = np.inf
    sx = 0
    kx = 0
    tx = inf
    if du > 0.0:
        sx = 1
        kx = int(np.floor(u0 + eps)) + 1
        tx = (kx - u0) / du
    elif du < 0.0:
        sx = -1
        kx = int(np.ceil(u0 - eps)) - 1
        tx = (kx - u0) / du
    sy = 0
    ky = 0
    ty = inf
    if dv > 0.0:
        sy = 1
        ky = int(np.floor(v0 + eps)) + 1
        ty = (ky - v0) / dv
    elif dv < 0.0:
        sy = -1
        ky = int(np.ceil(v0 - eps)) - 1
        ty = (ky - v0) / dv
    if corners:
        ia, ib = _axis_range(u0, eps)
        ja, jb = _axis_range(v0, eps)
        n, hit = _emit(ia, ib, ja, jb, 0.0, 0.0, blocked, check, outside_blocked,
                       cells, tin, tout, n)
        if hit:
            return n, 0.0
    t_prev = 0.0
    while True:
        t_ev = min(tx, ty)
        end = t_ev >= 1.0 - eps_t
        if end:
            t_ev = 1.0
        # The open piece between two crossings lies in one cell (two when it runs
        # along a grid line); its midpoint says which.
        tm = 0.5 * (t_prev + t_ev)
        ia, ib = _axis_range(u0 + tm * du, eps)
        ja, jb = _axis_range(v0 + tm * dv, eps)
        n, hit = _emit(ia, ib, ja, jb, t_prev, t_ev, blocked, check, outside_blocked,
                       cells, tin, tout, n)
        if hit:
            return n, t_prev
        if end:
            if corners:
                ia, ib = _axis_range(u0 + du, eps)
                ja, jb = _axis_range(v0 + dv, eps)
                n, hit = _emit(ia, ib, ja, jb, 1.0, 1.0, blocked, check, outside_blocked,
                               cells, tin, tout, n)
                if hit:
                    return n, 1.0
            return n, -1.0
        ex = u0 + t_ev * du
        ey = v0 + t_ev * dv
        # Crossings closer than eps are one event (a corner): snap it exactly.
        if tx <= t_ev + eps_t:
            ex = float(kx)
            kx += sx
            tx = (kx - u0) / du
        if ty <= t_ev + eps_t:
            ey = float(ky)
            ky += sy
            ty = (ky - v0) / dv
        if corners:
            ia, ib = _axis_range(ex, eps)
            ja, jb = _axis_range(ey, eps)
            n, hit = _emit(ia, ib, ja, jb, t_ev, t_ev, blocked, check, outside_blocked,
                           cells, tin, tout, n)
            if hit:
                return n, t_ev
        t_prev = t_ev


@njit(**_C)
def _first_hits(blocked: Any, seg: Any, corners: bool, outside_blocked: bool,
                eps: float) -> Any:  # pragma: no cover - compiled
    """``t`` of the first blocked cell for each segment ``(x0, y0, x1, y1)``, or -1."""
    out = np.empty(seg.shape[0], dtype=np.float64)
    cells = np.empty((1, 2), dtype=np.int64)
    tin = np.empty(1, dtype=np.float64)
    tout = np.empty(1, dtype=np.float64)
    for k in range(seg.shape[0]):
        _, t = _walk(seg[k, 0], seg[k, 1], seg[k, 2], seg[k, 3], corners, eps,
                     blocked, True, outside_blocked, cells, tin, tout)
        out[k] = t
    return out


@njit(**_C)
def segment_hit_nb(blocked: Any, x0: float, y0: float, x1: float, y1: float
                   ) -> float:  # pragma: no cover - compiled
    """Compiled line of sight for one segment, callable from other numba code.

    ``t`` of the first blocked cell the segment touches under the closed-supercover
    rule (cells off the map blocked), or -1 when it touches none: the same answer as
    :func:`first_blocked` with its defaults, without the per-call array handling, for
    planners that test segments one at a time inside compiled loops (Theta*) or from a
    Python loop (the sampling planners).
    """
    cells = np.empty((1, 2), dtype=np.int64)
    tt = np.empty(1, dtype=np.float64)
    _, t = _walk(x0, y0, x1, y1, True, EPS, blocked, True, True, cells, tt, tt)
    return t


@njit(**_C)
def segment_cost_nb(field: Any, x0: float, y0: float, x1: float, y1: float
                    ) -> float:  # pragma: no cover - compiled
    """Compiled line integral of a cell field along one segment (``inf`` off the map).

    The same as :func:`segment_integrals` for one segment: the length inside each cell
    the segment crosses (proper traversal) times the cell's value.
    """
    seg = np.empty((1, 4), dtype=np.float64)
    seg[0, 0] = x0
    seg[0, 1] = y0
    seg[0, 2] = x1
    seg[0, 3] = y1
    return _integrals(field, seg, EPS)[0]


@njit(**_C)
def _integrals(field: Any, seg: Any, eps: float) -> Any:  # pragma: no cover - compiled
    """Line integral of a cell field along each segment (proper traversal); inf off-map."""
    out = np.empty(seg.shape[0], dtype=np.float64)
    h, w = field.shape
    for k in range(seg.shape[0]):
        x0, y0, x1, y1 = seg[k, 0], seg[k, 1], seg[k, 2], seg[k, 3]
        length = np.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2)
        cap = 8 * (int(abs(x1 - x0)) + int(abs(y1 - y0)) + 4)
        cells = np.empty((cap, 2), dtype=np.int64)
        tin = np.empty(cap, dtype=np.float64)
        tout = np.empty(cap, dtype=np.float64)
        n, _ = _walk(x0, y0, x1, y1, False, eps, field, False, False, cells, tin, tout)
        total = 0.0
        i = 0
        while i < n:
            # a piece that runs along a grid line is recorded for the two cells it
            # separates, over one interval: it counts once, at their mean value
            j = i + 1
            while j < n and tin[j] == tin[i] and tout[j] == tout[i]:
                j += 1
            piece = (tout[i] - tin[i]) * length
            if piece > 0.0:
                acc = 0.0
                for q in range(i, j):
                    cx, cy = cells[q, 0], cells[q, 1]
                    if cx < 0 or cy < 0 or cx >= w or cy >= h:
                        acc = np.inf
                        break
                    acc += field[cy, cx]
                total += piece * acc / (j - i)
                if total == np.inf:
                    break
            i = j
        out[k] = total
    return out


# ------------------------------------------------------------------- public API
class Traversal(NamedTuple):
    """The cells a segment touches, in order, and where along it.

    Attributes
    ----------
    cells : ndarray of int64, shape (k, 2)
        Cells ``(x, y)``, in the order the segment meets them (may lie off any map).
    t_in, t_out : ndarray of float64, shape (k,)
        The parameter interval (``0`` at ``p0``, ``1`` at ``p1``) over which each cell
        is touched; ``t_in == t_out`` for a cell touched at a single point.
    """

    cells: NDArray[np.int64]
    t_in: NDArray[np.float64]
    t_out: NDArray[np.float64]


def _point(p: ArrayLike, what: str) -> tuple[float, float]:
    a = np.asarray(p, dtype=np.float64).reshape(-1)
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise InvalidOption(f"{what} must be a finite point (x, y), got {p!r}")
    return float(a[0]), float(a[1])


def as_blocked(grid: GridMap | ArrayLike) -> NDArray[np.bool_]:
    """The boolean ``[row, col]`` array of blocked cells of a map (or an array as given).

    Examples
    --------
    >>> as_blocked([[0, 1]]).tolist()
    [[False, True]]
    """
    if isinstance(grid, GridMap):
        return grid.occupancy
    a = np.asarray(grid)
    if a.ndim != 2:
        raise InvalidOption(f"blocked cells must be a 2D array, got shape {a.shape}")
    return a if a.dtype == np.bool_ else a != 0


_NO_MAP = np.zeros((1, 1), dtype=np.bool_)


def traverse(p0: ArrayLike, p1: ArrayLike, *, corners: bool = True) -> Traversal:
    """Every cell the segment ``p0 -> p1`` touches, in order (exact, no sampling).

    Parameters
    ----------
    p0, p1 : (float, float)
        End points in continuous cell coordinates (cell ``(i, j)`` centred at
        ``(i, j)``).
    corners : bool, default True
        Include the cells touched only at a corner point (closed supercover); with
        ``False``, only the cells crossed over a positive length.

    Returns
    -------
    Traversal
        ``cells``, ``t_in``, ``t_out``.

    Examples
    --------
    A diagonal step between two cell centres touches the two side cells at the shared
    corner, unless ``corners=False``:

    >>> traverse((0, 0), (1, 1)).cells.tolist()
    [[0, 0], [1, 0], [0, 1], [1, 1]]
    >>> t = traverse((0, 0), (1, 1), corners=False)
    >>> t.cells.tolist(), t.t_in.tolist(), t.t_out.tolist()
    ([[0, 0], [1, 1]], [0.0, 0.5], [0.5, 1.0])
    >>> traverse((0, 0), (2.4, 0.2), corners=False).cells.tolist()
    [[0, 0], [1, 0], [2, 0]]
    """
    x0, y0 = _point(p0, "p0")
    x1, y1 = _point(p1, "p1")
    cap = 8 * (int(abs(x1 - x0)) + int(abs(y1 - y0)) + 4)
    cells = np.empty((cap, 2), dtype=np.int64)
    tin = np.empty(cap, dtype=np.float64)
    tout = np.empty(cap, dtype=np.float64)
    n, _ = _walk(x0, y0, x1, y1, bool(corners), EPS, _NO_MAP, False, False, cells, tin, tout)
    return Traversal(cells[:n].copy(), tin[:n].copy(), tout[:n].copy())


def _segments(p0s: ArrayLike, p1s: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(p0s, dtype=np.float64)
    b = np.asarray(p1s, dtype=np.float64)
    if a.shape != b.shape or (a.size and a.shape[-1] != 2) or a.ndim > 2:
        raise InvalidOption(
            f"segment ends must be matching (n, 2) arrays, got shapes {a.shape} and {b.shape}"
        )
    seg = np.concatenate([a.reshape(-1, 2), b.reshape(-1, 2)], axis=1)
    if not np.all(np.isfinite(seg)):
        raise InvalidOption("segment ends must be finite numbers")
    return np.ascontiguousarray(seg)


def first_blocked(
    grid: GridMap | ArrayLike,
    p0s: ArrayLike,
    p1s: ArrayLike,
    *,
    corners: bool = True,
    outside_blocked: bool = True,
) -> NDArray[np.float64]:
    """Where each segment first touches a blocked cell, as its parameter ``t``.

    Parameters
    ----------
    grid : GridMap or array_like of bool, shape (H, W)
        The blocked cells (``[row, col]``).
    p0s, p1s : array_like, shape (2,) or (n, 2)
        Segment ends, continuous cell coordinates.
    corners : bool, default True
        Traversal rule (see the module notes).
    outside_blocked : bool, default True
        Cells off the map count as blocked (the map edge is a wall).

    Returns
    -------
    ndarray of float64, shape (n,)
        ``t`` in ``[0, 1]`` at which each segment first touches a blocked cell (the
        point ``p0 + t (p1 - p0)`` is on that cell's boundary, or inside it for
        ``t = 0``), ``-1`` for a segment that touches none.

    Examples
    --------
    >>> import numpy as np
    >>> wall = np.zeros((3, 5), bool); wall[:, 3] = True
    >>> first_blocked(wall, [(0, 1), (0, 0)], [(4, 1), (2, 2)]).tolist()
    [0.625, -1.0]
    """
    seg = _segments(p0s, p1s)
    blocked = np.ascontiguousarray(as_blocked(grid))
    return np.asarray(_first_hits(blocked, seg, bool(corners), bool(outside_blocked), EPS))


def cast_rays(
    grid: GridMap | ArrayLike,
    origin: ArrayLike,
    angles: ArrayLike,
    max_range: float,
    *,
    corners: bool = True,
) -> NDArray[np.float64]:
    """Range to the first blocked cell along each ray (a simulated range sensor).

    Parameters
    ----------
    grid : GridMap or array_like of bool
        The blocked cells; the map edge counts as a wall.
    origin : (float, float)
        Sensor position, continuous cell coordinates.
    angles : array_like of float
        Ray directions in radians in the cell frame: 0 along ``+x`` (columns), pi/2
        along ``+y`` (rows, down the picture). A world yaw ``a`` on a map with zero
        origin yaw is the cell-frame angle ``-a``.
    max_range : float
        Longest range, cells.

    Returns
    -------
    ndarray of float64, same shape as ``angles``
        Distance (cells) from ``origin`` to the boundary of the first blocked cell the
        ray touches, ``inf`` when there is none within ``max_range``.

    Examples
    --------
    >>> import numpy as np
    >>> g = np.zeros((5, 9), bool); g[:, 6] = True       # a wall at column 6
    >>> cast_rays(g, (2, 2), [0.0, np.pi, np.pi / 2], 20.0).round(3).tolist()
    [3.5, 2.5, 2.5]
    """
    ox, oy = _point(origin, "origin")
    r = float(max_range)
    if not (math.isfinite(r) and r > 0):
        raise InvalidOption(f"max_range must be a positive number, got {max_range!r}")
    a = np.asarray(angles, dtype=np.float64)
    ends = np.stack([ox + r * np.cos(a.ravel()), oy + r * np.sin(a.ravel())], axis=1)
    starts = np.broadcast_to(np.array([ox, oy]), ends.shape)
    t = first_blocked(grid, starts, ends, corners=corners)
    out = np.where(t >= 0, t * r, np.inf)
    return out.reshape(a.shape)


def segment_integrals(
    field: ArrayLike, p0s: ArrayLike, p1s: ArrayLike
) -> NDArray[np.float64]:
    """Line integral of a per-cell field along each segment.

    The sum, over the cells each segment crosses (proper traversal), of the length of
    segment inside the cell times the cell's value: the cost of driving the segment
    over a cost layer, in the planners' own model (a step between neighbouring cell
    centres costs its length times the mean of the two cells' costs). A stretch that
    runs exactly along a grid line, between two cells, counts once at the mean of
    their values. A segment that leaves the map integrates to ``inf``.

    Parameters
    ----------
    field : array_like of float, shape (H, W)
        Per-cell values, ``[row, col]`` (``inf`` allowed).
    p0s, p1s : array_like, shape (2,) or (n, 2)
        Segment ends, continuous cell coordinates.

    Examples
    --------
    >>> import numpy as np
    >>> cost = np.array([[1.0, 3.0, 1.0]])
    >>> segment_integrals(cost, [(0, 0), (0, 0)], [(1, 0), (2, 0)]).tolist()
    [2.0, 4.0]
    >>> segment_integrals([[1.0, 1.0], [3.0, 3.0]], (0, 0.5), (1, 0.5)).tolist()  # on a line
    [2.0]
    """
    seg = _segments(p0s, p1s)
    f = np.ascontiguousarray(np.asarray(field, dtype=np.float64))
    if f.ndim != 2:
        raise InvalidOption(f"field must be a 2D array, got shape {f.shape}")
    return np.asarray(_integrals(f, seg, EPS))
