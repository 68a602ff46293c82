r"""SIPP: Safe Interval Path Planning on the occupancy grid (Phillips and Likhachev 2011).

M. Phillips and M. Likhachev, "SIPP: Safe Interval Path Planning for Dynamic
Environments", IEEE ICRA 2011. The robot moves from cell centre to cell centre (4 or 8
neighbours, no corner cutting past blocked cells) at ``speed`` m/s, and may wait in a
cell while the cell stays safe. Moving obstacles are discs whose positions are known at
any time. Each free cell's time line, over ``[start_time, horizon]``, splits into *safe
intervals* (maximal stretches when no obstacle is near) and the search state is (cell,
safe interval), reached at the earliest possible time. A* over these states with an
admissible heuristic gives the earliest arrival at the goal (optimal over every plan of
moves and waits that the safety model below admits).

The safety model, in full
-------------------------
*Occupancy.* A cell ``c`` is unsafe at time ``t`` when, for some obstacle of radius
``r`` centred at ``p(t)``,

.. code-block:: text

    |p(t) - centre(c)| < r + robot_radius + resolution * sqrt(2) / 2

that is, the obstacle's disc grown by the robot's radius and by **half a cell
diagonal** reaches the cell centre. Half the diagonal is the radius of the disc that
holds the whole cell, so a robot centred anywhere in a safe cell is clear of every
obstacle (touching at most). Cells that the map blocks are never entered; the map is
taken as the robot's configuration space for the static walls (inflate it first).

*Moves.* A move from ``c`` to ``c'`` that departs at ``t`` takes ``T = step / speed``
(``step`` = 1 or sqrt(2) cells times the resolution). On the straight segment between
the centres the robot is inside ``c`` for the first half of the move and inside ``c'``
for the second (a diagonal segment passes through the shared corner), so the move is
allowed when ``c`` is safe over ``[t, t + T/2]`` and ``c'`` over ``[t + T/2, t + T]``:
the source's interval holds the first half, the destination's interval the second half
and the arrival. With the occupancy above, this makes the whole swept motion
collision-free. Waiting is staying in a cell within one of its safe intervals
(``wait=False``: never, not even at the start).

*Safe intervals*, two ways (``intervals``):

``exact``
    In closed form, for obstacles that describe their motion as linear pieces
    (a ``pieces(t0, t1)`` method returning ``(ta, tb, qx, qy, ux, uy)`` tuples, the
    position ``q + u (t - ta)`` on ``[ta, tb]``, metres and m/s, as
    :class:`navlab.sim.world.MovingDisc` does): on each piece ``|q + u s - c|^2 <
    R^2`` is a quadratic in ``s``, whose roots bound the unsafe (open) interval.
    Exact up to floating point: the safe intervals are closed, the unsafe ones open.
``sampled``
    For any obstacle with ``radius`` and ``position(t)``: the positions at the samples
    ``t_k = start_time + k dt``, ``k = 0 .. floor((horizon - start_time) / dt)``.
    Sample ``k`` stands for the time nearest to it, ``[t_k - dt/2, t_k + dt/2]``:
    unsafe at ``t_k`` makes that stretch unsafe (open), and a run of safe samples
    ``a .. b`` is the safe interval ``[t_a - dt/2, t_b + dt/2]`` (clipped to
    ``[start_time, horizon]``). When every move lasts a whole number ``m`` of ``dt``,
    and since a wait ends on a sample (safety is known at the samples: a departure
    after a wait is rounded up to the next sample time), this is exactly a search on
    the time grid where a wait needs the cell safe at the next sample and a move from
    ``(c, k)`` needs ``c`` safe at samples ``k .. k + floor(m/2)`` and ``c'`` at
    ``k + ceil(m/2) .. k + m`` (each sample is charged to the cell the robot is nearer
    to). Between samples an
    obstacle is not looked at: one moving at ``v`` m/s may come ``v dt / 2`` nearer
    than the model says; add that to ``robot_radius`` for a guarantee.
``auto`` (default)
    ``exact`` when every obstacle has ``pieces``, else ``sampled``.

*Horizon.* Nothing is known after ``horizon``: the plan must arrive by then; a search
that could only arrive later ends without a path and says so in its notes.

*Goal.* The plan ends on arriving at the goal cell; whether the goal stays safe after
that is not asked.

Examples
--------
>>> import numpy as np
>>> from navlab.core.grid import GridMap
>>> class Disc:  # crosses cell (2, 0) of a corridor at 3 m/s, at t = 2.5 s
...     radius = 0.2
...     def position(self, t):
...         return (2.5, 0.5 + 3.0 * (t - 2.5))
>>> grid = GridMap.from_occupancy(np.zeros((1, 6), bool), resolution=1.0)
>>> r = sipp(grid, (0, 0), (5, 0), [Disc()], speed=1.0, dt=0.05, horizon=30.0)
>>> r.found, r.method, r.waits                   # sampled: no pieces(t0, t1)
(True, 'sampled', 1)
>>> round(r.departures[1], 3), round(r.arrival_time_s, 3)  # waits in cell (1, 0)
(2.35, 6.35)
"""

from __future__ import annotations

import heapq
import math
from bisect import bisect_left
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption, StartInvalid
from navlab.core.grid import GridMap
from navlab.core.problem import SQRT2, Problem
from navlab.core.result import PlanResult, PlanStatus

__all__ = ["HALF_DIAGONAL", "INTERVALS", "MovingObstacle", "SafeIntervals", "SippResult",
           "safe_intervals", "sipp"]

#: the growth of every obstacle, in cells: half a cell's diagonal (the disc round the cell)
HALF_DIAGONAL = SQRT2 / 2.0
#: how the safe intervals are computed (module notes)
INTERVALS = ("auto", "exact", "sampled")
#: seconds: times this close count as equal (sums of move durations are not exact)
EPS = 1e-9


class MovingObstacle(Protocol):
    """What SIPP needs of an obstacle: a radius (m) and a position (m) at any time (s).

    :class:`navlab.sim.world.MovingDisc` is one. An obstacle that also has
    ``pieces(t0, t1)`` (its motion as linear pieces, see the module notes) gets exact
    safe intervals.
    """

    @property
    def radius(self) -> float:
        """Metres."""
        ...

    def position(self, t: float) -> ArrayLike:
        """The centre ``(x, y)`` at time ``t`` (s), metres."""
        ...


@dataclass(frozen=True)
class SafeIntervals:
    """Every free cell's safe intervals over ``[t0, horizon]``.

    ``by_cell`` maps a flat cell index ``y * width + x`` to the interval starts and ends
    (two sorted lists of seconds); a free cell that is not in it is safe throughout.
    """

    t0: float
    horizon: float
    method: str
    width: int
    by_cell: dict[int, tuple[list[float], list[float]]]

    def of(self, cell: tuple[int, int]) -> list[tuple[float, float]]:
        """The safe intervals ``[(lo, hi), ...]`` of ``cell`` (s), in order."""
        v = cell[1] * self.width + cell[0]
        los, his = self.by_cell.get(v, ([self.t0], [self.horizon]))
        return list(zip(los, his, strict=True))

    @property
    def count(self) -> int:
        """Intervals stored (cells safe throughout are not counted)."""
        return sum(len(lo) for lo, _ in self.by_cell.values())


@dataclass(frozen=True)
class SippResult:
    """What :func:`sipp` returns.

    Attributes
    ----------
    found : bool
        Whether the goal is reached by the horizon.
    status : str
        ``found``, ``no_path`` (none by the horizon: see ``notes``) or
        ``expansion_limit``.
    start, goal : (int, int)
        Cells.
    path : tuple of (int, int)
        The cells from start to goal, each once (a wait is a later departure).
    times : tuple of float
        Arrival time at each cell of ``path``, seconds (the start's: ``start_time``).
    departures : tuple of float
        When the robot leaves each cell (the goal's: its arrival); ``departures[i] >
        times[i]`` is a wait.
    path_xy : tuple of (float, float)
        The cell centres in metres.
    arrival_time_s : float
        Arrival at the goal (``inf`` without a path).
    waits, wait_time_s : int, float
        How many times, and how long in all, the robot waits.
    length_m : float
        The path's length (``inf`` without a path).
    expansions : int
        States (cell, safe interval) taken off OPEN.
    time_ms, setup_ms : float
        Wall time of the work (safe intervals, heuristic and search), and of one-time
        work apart (kernels compiled or loaded for the heuristic's distance field).
    intervals_ms : float
        Of ``time_ms``, the safe intervals' computation.
    method : str
        ``exact`` or ``sampled`` (module notes); ``dt`` is the sampling step used.
    horizon : float
        The horizon used, seconds.
    intervals : int
        Safe intervals of the cells that some obstacle touches.
    notes : tuple of str
        Remarks: why there is no path, the horizon.
    """

    found: bool
    status: str
    start: tuple[int, int]
    goal: tuple[int, int]
    path: tuple[tuple[int, int], ...] = ()
    times: tuple[float, ...] = ()
    departures: tuple[float, ...] = ()
    path_xy: tuple[tuple[float, float], ...] = ()
    arrival_time_s: float = math.inf
    waits: int = 0
    wait_time_s: float = 0.0
    length_m: float = math.inf
    expansions: int = 0
    generated: int = 0
    time_ms: float = 0.0
    setup_ms: float = 0.0
    intervals_ms: float = 0.0
    method: str = "exact"
    dt: float = 0.1
    horizon: float = math.inf
    speed: float = 0.5
    intervals: int = 0
    moving_obstacles: int = 0
    options: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    def stats(self) -> dict[str, Any]:
        """The temporal fields, JSON-ready (``navlab plan -a sipp --json`` adds them)."""
        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        return {
            "times": [float(t) for t in self.times],
            "departures": [float(t) for t in self.departures],
            "arrival_time_s": num(self.arrival_time_s),
            "waits": int(self.waits),
            "wait_time_s": float(self.wait_time_s),
            "speed_mps": float(self.speed),
            "horizon_s": num(self.horizon),
            "intervals_method": self.method,
            "dt_s": float(self.dt),
            "safe_intervals": int(self.intervals),
            "moving_obstacles": int(self.moving_obstacles),
        }

    def to_plan_result(self) -> PlanResult:
        """The same answer as a :class:`~navlab.core.result.PlanResult`.

        ``algorithm`` ``sipp``, cost and length in cells, the temporal fields in ``stats``;
        ``optimal`` is false (the arrival time is optimal, the cost is not minimised).
        """
        status = PlanStatus(self.status)
        cells = np.asarray(self.path, dtype=np.int64).reshape(-1, 2)
        if self.found:
            d = np.abs(np.diff(cells, axis=0))
            length = float(np.sum(np.where(d.sum(axis=1) == 2, SQRT2, 1.0)))
        else:
            length = math.inf
        return PlanResult(
            algorithm="sipp", status=status, start=self.start, goal=self.goal, path=cells,
            cost=length, length=length, expanded=self.expansions, generated=self.generated,
            max_frontier=0, time_ms=self.time_ms, setup_ms=self.setup_ms,
            options=dict(self.options), heuristic_admissible=True, optimal=False,
            notes=(*self.notes, "sipp minimises the arrival time (arrival_time_s, optimal), "
                   "not the path's length") if self.found else self.notes, stats=self.stats())


# ------------------------------------------------------------------ safe intervals
def _cell_units(grid: GridMap) -> tuple[GridMap, float]:
    res = grid.resolution
    if res is None:  # a map without a scale: one metre per cell
        return grid.replace(resolution=1.0), 1.0
    return grid, float(res)


def _reach(ob: Any, robot_radius: float, res: float) -> float:
    r = float(ob.radius)
    if not (math.isfinite(r) and r >= 0):
        raise InvalidOption(f"a moving obstacle's radius must be a number >= 0, got {ob.radius!r}")
    return (r + robot_radius) / res + HALF_DIAGONAL


def _complement(cell: NDArray[np.int64], lo: NDArray[np.float64], hi: NDArray[np.float64],
                t0: float, horizon: float) -> dict[int, tuple[list[float], list[float]]]:
    """Each cell's open unsafe intervals merged; the closed gaps between them are safe.

    ``cell``, ``lo``, ``hi``: one unsafe interval ``(lo, hi)`` of cell ``cell`` a row, in
    any order. Intervals that touch (within ``EPS``) merge.
    """
    out: dict[int, tuple[list[float], list[float]]] = {}
    if len(cell) == 0:
        return out
    order = np.lexsort((lo, cell))
    cell, lo, hi = cell[order], lo[order], hi[order]
    # the running end of the unsafe time within each cell, on exact integers: times in
    # units of 2**-30 s from t0 (1 ns), the cell's rank above them
    rank = np.concatenate([[0], np.cumsum(cell[1:] != cell[:-1])])
    quantum = 2.0 ** 30
    span = max(math.ceil((horizon - t0) * quantum) + 4, 1)
    qhi = rank * span + np.round((np.clip(hi, t0, horizon) - t0) * quantum).astype(np.int64)
    qlo = rank * span + np.round((np.clip(lo, t0, horizon) - t0) * quantum).astype(np.int64)
    reach = np.maximum.accumulate(qhi)
    new = np.ones(len(cell), dtype=bool)
    new[1:] = (cell[1:] != cell[:-1]) | (qlo[1:] > reach[:-1] + 2)  # 2 ns: EPS
    starts = np.flatnonzero(new)
    m_cell, m_lo = cell[starts], lo[starts]
    m_hi = np.maximum.reduceat(hi, starts)
    # the safe gaps: before each merged run, and after the last run of each cell
    first = np.ones(len(starts), dtype=bool)
    first[1:] = m_cell[1:] != m_cell[:-1]
    last = np.ones(len(starts), dtype=bool)
    last[:-1] = m_cell[1:] != m_cell[:-1]
    prev_hi = np.where(first, t0, np.concatenate([[t0], m_hi[:-1]]))
    g_cell = np.concatenate([m_cell, m_cell[last]])
    g_lo = np.concatenate([prev_hi, m_hi[last]])
    g_hi = np.concatenate([np.minimum(m_lo, horizon), np.full(int(last.sum()), horizon)])
    keep = g_hi - g_lo > EPS
    for v in np.unique(m_cell).tolist():
        out[v] = ([], [])  # a cell unsafe throughout keeps no interval
    order = np.lexsort((g_lo[keep], g_cell[keep]))
    k_cell = g_cell[keep][order]
    k_lo, k_hi = g_lo[keep][order].tolist(), g_hi[keep][order].tolist()
    bounds = np.flatnonzero(np.diff(k_cell)) + 1
    begins = [0, *bounds.tolist()]
    ends = [*bounds.tolist(), len(k_cell)]
    for v, a_, b_ in zip(k_cell[begins].tolist() if len(k_cell) else [], begins, ends,
                         strict=False):
        out[v] = (k_lo[a_:b_], k_hi[a_:b_])
    return out


def _exact(grid: GridMap, free: NDArray[np.bool_], obstacles: Sequence[Any],
           robot_radius: float, res: float, t0: float, horizon: float
           ) -> dict[int, tuple[list[float], list[float]]]:
    h, w = free.shape
    cells: list[NDArray[np.int64]] = []
    los: list[NDArray[np.float64]] = []
    his: list[NDArray[np.float64]] = []
    for ob in obstacles:
        big_r = _reach(ob, robot_radius, res)
        for ta, tb, qx, qy, ux, uy in ob.pieces(t0, horizon):
            a0, tb = max(float(ta), t0), min(float(tb), horizon)
            if tb <= a0:
                continue
            # the position at a0 (the piece gives it at its own start, ta)
            qx, qy = qx + ux * (a0 - ta), qy + uy * (a0 - ta)
            ta = a0
            p0 = grid.world_to_point((qx, qy))
            du = grid.world_to_point((qx + ux, qy + uy)) - p0  # cells per second
            length = tb - ta
            p1 = p0 + du * length
            x0 = max(math.floor(min(p0[0], p1[0]) - big_r), 0)
            x1 = min(math.ceil(max(p0[0], p1[0]) + big_r), w - 1)
            y0 = max(math.floor(min(p0[1], p1[1]) - big_r), 0)
            y1 = min(math.ceil(max(p0[1], p1[1]) + big_r), h - 1)
            if x1 < x0 or y1 < y0:
                continue
            cy, cx = np.mgrid[y0:y1 + 1, x0:x1 + 1]
            cx, cy = cx.ravel(), cy.ravel()
            keep = free[cy, cx]
            cx, cy = cx[keep], cy[keep]
            dx, dy = p0[0] - cx, p0[1] - cy
            a = float(du[0] * du[0] + du[1] * du[1])
            c = dx * dx + dy * dy - big_r * big_r
            if a <= 1e-18:
                hit = c < 0
                lo = np.full(hit.shape, 0.0)
                hi = np.full(hit.shape, length)
            else:
                b = dx * du[0] + dy * du[1]
                disc = b * b - a * c
                hit = disc > 0
                sq = np.sqrt(np.where(hit, disc, 0.0))
                lo = np.maximum((-b - sq) / a, 0.0)
                hi = np.minimum((-b + sq) / a, length)
                hit &= lo < hi
            cells.append((cy * w + cx)[hit])
            los.append(ta + lo[hit])
            his.append(ta + hi[hit])
    if not cells:
        return {}
    return _complement(np.concatenate(cells), np.concatenate(los), np.concatenate(his),
                       t0, horizon)


def _sampled(grid: GridMap, free: NDArray[np.bool_], obstacles: Sequence[Any],
             robot_radius: float, res: float, t0: float, horizon: float, dt: float
             ) -> dict[int, tuple[list[float], list[float]]]:
    h, w = free.shape
    kmax = math.floor((horizon - t0) / dt + 1e-9)
    ks = np.arange(kmax + 1, dtype=np.int64)
    ts = t0 + ks * dt
    cells_l: list[NDArray[np.int64]] = []
    ks_l: list[NDArray[np.int64]] = []
    for ob in obstacles:
        big_r = _reach(ob, robot_radius, res)
        pos = np.array([np.asarray(ob.position(float(t)), dtype=np.float64).reshape(2)
                        for t in ts])
        p = grid.world_to_point(pos).reshape(-1, 2)
        r = math.ceil(big_r + 0.5)
        off = np.arange(-r, r + 1)
        ox, oy = (a.ravel() for a in np.meshgrid(off, off))
        base = np.rint(p).astype(np.int64)
        cx = base[:, :1] + ox[None, :]
        cy = base[:, 1:] + oy[None, :]
        inside = (cx >= 0) & (cx < w) & (cy >= 0) & (cy < h)
        cxc, cyc = np.clip(cx, 0, w - 1), np.clip(cy, 0, h - 1)
        hit = inside & free[cyc, cxc] & (
            (cx - p[:, :1]) ** 2 + (cy - p[:, 1:]) ** 2 < big_r * big_r)
        ks_l.append(np.broadcast_to(ks[:, None], cx.shape)[hit])
        cells_l.append(cy[hit] * w + cx[hit])
    if not cells_l or sum(len(c) for c in cells_l) == 0:
        return {}
    cell_all, k_all = np.concatenate(cells_l), np.concatenate(ks_l)
    # a (touched cell x sample) table of unsafe samples, padded with a safe column each side
    touched = np.zeros(h * w, dtype=bool)
    touched[cell_all] = True
    rows = np.flatnonzero(touched)
    row_of = np.zeros(h * w, dtype=np.int64)
    row_of[rows] = np.arange(len(rows))
    table = np.zeros((len(rows), kmax + 3), dtype=np.int8)
    table[row_of[cell_all], k_all + 1] = 1
    edge = np.diff(table, axis=1)  # +1: a run of unsafe samples starts; -1: one ended
    sr, sk = np.nonzero(edge == 1)  # row-major: by cell, then by sample
    _, ek = np.nonzero(edge == -1)
    half = dt / 2.0
    return _complement(rows[sr], t0 + sk * dt - half, t0 + (ek - 1) * dt + half, t0, horizon)


def safe_intervals(grid: GridMap, obstacles: Sequence[MovingObstacle], *,
                   robot_radius: float = 0.0, start_time: float = 0.0,
                   horizon: float = 60.0, dt: float = 0.1,
                   intervals: str = "auto") -> SafeIntervals:
    """Every free cell's safe intervals over ``[start_time, horizon]`` (module notes).

    Examples
    --------
    >>> import numpy as np
    >>> class Still:  # on cell (1, 0) until t = 2 s; sample 1.5 s stands for [1.25, 1.75]
    ...     radius = 0.2
    ...     def position(self, t):
    ...         return (1.5, 0.5) if t < 2.0 else (9.0, 9.0)
    >>> grid = GridMap.from_occupancy(np.zeros((1, 3), bool), resolution=1.0)
    >>> si = safe_intervals(grid, [Still()], horizon=5.0, dt=0.5)
    >>> si.method, si.of((1, 0)), si.of((2, 0))
    ('sampled', [(1.75, 5.0)], [(0.0, 5.0)])
    """
    if intervals not in INTERVALS:
        raise InvalidOption(f"intervals must be one of {', '.join(INTERVALS)}, got {intervals!r}")
    obstacles = list(obstacles)
    exact_ok = all(callable(getattr(ob, "pieces", None)) for ob in obstacles)
    if intervals == "exact" and not exact_ok:
        raise InvalidOption("intervals='exact' needs obstacles with pieces(t0, t1) "
                            "(piecewise-linear motion); use 'sampled'")
    method = "exact" if (intervals == "exact" or (intervals == "auto" and exact_ok)) \
        else "sampled"
    gm, res = _cell_units(grid)
    free = ~gm.occupancy
    if method == "exact":
        by_cell = _exact(gm, free, obstacles, robot_radius, res, start_time, horizon)
    else:
        by_cell = _sampled(gm, free, obstacles, robot_radius, res, start_time, horizon, dt)
    return SafeIntervals(start_time, horizon, method, gm.width, by_cell)


# ------------------------------------------------------------------ the search
_STRAIGHT = ((1, 0), (-1, 0), (0, 1), (0, -1))
_DIAGONAL = ((1, 1), (1, -1), (-1, 1), (-1, -1))


def _check(name: str, value: Any, *, lo: float = 0.0, strict: bool = True) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = value > lo if strict else value >= lo
    if not ok:
        raise InvalidOption(f"{name} must be a number {'>' if strict else '>='} {lo:g}, "
                            f"got {value!r}")
    return float(value)


def sipp(grid: GridMap, start: Sequence[int], goal: Sequence[int],
         obstacles: Sequence[MovingObstacle] = (), *, robot_radius: float = 0.0,
         speed: float = 0.5, connectivity: int = 8, horizon: float | None = None,
         dt: float = 0.1, start_time: float = 0.0, wait: bool = True,
         max_expansions: int | None = None, intervals: str = "auto",
         heuristic: str = "static") -> SippResult:
    """The earliest arrival at ``goal`` among moving obstacles (module notes).

    Parameters
    ----------
    grid : GridMap
        The static map (blocked cells are never entered), metres through its
        resolution and origin (without a resolution: 1 m per cell). Cell costs are
        ignored: the cost is time.
    start, goal : (int, int)
        Cells ``(x, y)``.
    obstacles : sequence of MovingObstacle
        Discs with ``radius`` (m) and ``position(t)`` (m).
    robot_radius : float
        Metres, added to every obstacle's radius (with half a cell diagonal).
    speed : float
        m/s along every move (0.5: navlab's default robot).
    connectivity : {4, 8}
        Moves to the 4 or 8 neighbours; diagonal moves never cut a blocked corner.
    horizon : float, optional
        Seconds (absolute, like ``start_time``): the plan must arrive by then.
        Default: ``start_time + 2 * T + 30`` where ``T`` is the static shortest
        path's duration.
    dt : float
        Seconds between samples (``sampled`` intervals only).
    start_time : float
        When the robot is at ``start``, seconds.
    wait : bool
        May the robot wait in a cell? Without, the state is (cell, time) and the search
        finds the earliest arrival of plans that never stop.
    max_expansions : int, optional
        Stop (status ``expansion_limit``) after that many expansions.
    intervals : {"auto", "exact", "sampled"}
        How the safe intervals are computed (module notes).
    heuristic : {"static", "euclidean"}
        ``static``: the static map's shortest-path distance to the goal (a Dijkstra
        from the goal) over ``speed``; ``euclidean``: the straight-line distance over
        ``speed``. Both are admissible and consistent (a wait only adds time); the
        static one dominates and also proves at once that the static map has no path.

    Returns
    -------
    SippResult

    Raises
    ------
    StartInvalid
        The start is off the map, blocked, or unsafe at ``start_time`` (inside an
        obstacle's grown disc).
    GoalInvalid
        The goal is off the map or blocked.
    InvalidOption
        An option out of range.
    """
    from navlab.planners.timing import Stopwatch

    watch = Stopwatch()
    problem = Problem(grid, tuple(start), tuple(goal))  # type: ignore[arg-type]
    s, g = problem.start, problem.goal
    speed = _check("speed", speed)
    dt = _check("dt", dt)
    robot_radius = _check("robot_radius", robot_radius, strict=False)
    start_time = _check("start_time", start_time, lo=-math.inf)
    if isinstance(connectivity, bool) or connectivity not in (4, 8):
        raise InvalidOption(f"connectivity must be 4 or 8, got {connectivity!r}")
    if heuristic not in ("static", "euclidean"):
        raise InvalidOption(f"heuristic must be static or euclidean, got {heuristic!r}")
    if max_expansions is not None and (isinstance(max_expansions, bool)
                                       or not isinstance(max_expansions, int)
                                       or max_expansions < 0):
        raise InvalidOption(f"max_expansions must be an integer >= 0, got {max_expansions!r}")
    obstacles = list(obstacles)
    gm, res = _cell_units(grid)
    h, w = gm.height, gm.width
    n = h * w
    tstep = res / speed  # seconds per straight move
    free = ~gm.occupancy
    options = {"speed": speed, "robot_radius": robot_radius, "connectivity": connectivity,
               "dt": dt, "start_time": start_time, "wait": bool(wait),
               "intervals": intervals, "heuristic": heuristic}

    # the heuristic: seconds to the goal, inf where the static map cannot reach it
    if heuristic == "static":
        from navlab.planners.graph.best_first import distance_field

        dist = distance_field(gm.replace(cost=None), g, connectivity=connectivity)
        hv = (dist.ravel() * tstep).tolist()
    else:
        yy, xx = np.divmod(np.arange(n), w)
        d = np.hypot(xx - g[0], yy - g[1]) * tstep
        d[gm.occupancy.ravel()] = math.inf
        hv = d.tolist()
    sv, gv = s[1] * w + s[0], g[1] * w + g[0]
    t_static = hv[sv]
    if horizon is None:
        horizon = start_time + (2.0 * t_static + 30.0 if math.isfinite(t_static) else 30.0)
    horizon = _check("horizon", horizon, lo=-math.inf)
    if horizon < start_time:
        raise InvalidOption(f"horizon {horizon:g} s is before start_time {start_time:g} s")
    options["horizon"] = horizon

    def answer(status: str, notes: tuple[str, ...], **kw: Any) -> SippResult:
        return SippResult(
            found=status == "found", status=status, start=s, goal=g,
            time_ms=watch.elapsed_ms(tables=True), setup_ms=watch.kernel_ms(),
            dt=dt, horizon=horizon, speed=speed, moving_obstacles=len(obstacles),
            options=options, notes=notes, **kw)

    t_iv = watch.elapsed_ms(tables=True)
    si = safe_intervals(gm, obstacles, robot_radius=robot_radius, start_time=start_time,
                        horizon=horizon, dt=dt, intervals=intervals)
    iv_ms = watch.elapsed_ms(tables=True) - t_iv
    by_cell = si.by_cell
    common = {"method": si.method, "intervals": si.count, "intervals_ms": iv_ms}

    full = ([start_time], [horizon])
    s_los, s_his = by_cell.get(sv, full)
    j0 = -1
    for j, (lo, hi) in enumerate(zip(s_los, s_his, strict=True)):
        if lo <= start_time + EPS and hi >= start_time - EPS:
            j0 = j
            break
    if j0 < 0:
        c = gm.cell_to_world(s)
        worst, near = -math.inf, -1
        for i, ob in enumerate(obstacles):
            p = np.asarray(ob.position(start_time), dtype=np.float64).reshape(2)
            over = float(ob.radius) + robot_radius + HALF_DIAGONAL * res - float(
                np.hypot(*(p - c)))
            if over > worst:
                worst, near = over, i
        who = f"moving obstacle {near}" if near >= 0 else "a moving obstacle"
        raise StartInvalid(s, f"is unsafe at t = {start_time:g} s: {who} (its radius grown "
                           f"by robot_radius {robot_radius:g} m and half a cell diagonal) "
                           "covers its centre")
    if not math.isfinite(t_static):
        return answer("no_path", ("the goal cannot be reached on the static map",), **common)

    moves = [(dx, dy, 1.0) for dx, dy in _STRAIGHT]
    if connectivity == 8:
        moves += [(dx, dy, SQRT2) for dx, dy in _DIAGONAL]
    free_l = free.ravel().tolist()
    snap = si.method == "sampled"
    limit = max_expansions if max_expansions is not None else -1

    # a state: interval index j of cell v, as the int j * n + v; without waiting, also
    # the arrival time (in nanoseconds): several arrivals in one interval are different
    k0: Any = j0 * n + sv if wait else (j0 * n + sv, round(start_time * 1e9))
    best: dict[Any, float] = {k0: start_time}
    parent: dict[Any, tuple[Any, float]] = {}
    closed: set[Any] = set()
    heap: list[tuple[float, float, int, float, Any]] = [
        (start_time + t_static, -start_time, 0, start_time, k0)]
    push = heapq.heappush
    pop = heapq.heappop
    counter = 1
    expansions = 0
    cut_by_horizon = False
    goal_key: Any = None
    status = "no_path"
    while heap:
        _, _, _, gt, key = pop(heap)
        if key in closed:
            continue
        if limit >= 0 and expansions >= limit:
            status = "expansion_limit"
            break
        closed.add(key)
        expansions += 1
        ij = key if wait else key[0]
        j, v = divmod(ij, n)
        if v == gv:
            goal_key = key
            status = "found"
            break
        src_hi = by_cell.get(v, full)[1][j]
        y, x = divmod(v, w)
        for dx, dy, step in moves:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h):
                continue
            u = ny * w + nx
            if not free_l[u]:
                continue
            if dx and dy and not (free_l[y * w + nx] and free_l[ny * w + x]):
                continue  # no corner cutting past a blocked cell
            hu = hv[u]
            if hu == math.inf:
                continue
            dur = step * tstep
            half = dur / 2.0
            if gt + dur > horizon + EPS:
                cut_by_horizon = True
                continue
            dep_max = src_hi - half if wait else gt
            if dep_max < gt - EPS or src_hi < gt + half - EPS:
                continue  # the source does not stay safe for the first half
            los, his = by_cell.get(u, full)
            i = bisect_left(his, gt + dur - EPS)
            while i < len(los):
                lo = los[i]
                dep = lo - half
                if dep > gt:
                    if snap:  # sampled: safety is known at the samples, a wait ends on one
                        dep = start_time + math.ceil((dep - start_time) / dt - 1e-9) * dt
                else:
                    dep = gt
                if dep > dep_max + EPS:
                    break
                hi = his[i]
                arr = dep + dur
                if arr <= hi + EPS:
                    k2: Any = i * n + u if wait else (i * n + u, round(arr * 1e9))
                    if k2 not in closed and arr < best.get(k2, math.inf) - EPS:
                        best[k2] = arr
                        parent[k2] = (key, dep)
                        push(heap, (arr + hu, -arr, counter, arr, k2))
                        counter += 1
                    if not wait:
                        break
                elif hi >= horizon - EPS:
                    cut_by_horizon = True
                i += 1

    common.update(expansions=expansions, generated=counter)
    if status != "found":
        notes: tuple[str, ...] = ()
        if status == "expansion_limit":
            notes = (f"stopped after {expansions} expansions (max_expansions)",)
        elif cut_by_horizon:
            notes = (f"no arrival by the horizon ({horizon:g} s); a later horizon may find one",)
        else:
            notes = ("every way to the goal is closed by the moving obstacles",)
        return answer(status, notes, **common)

    chain: list[tuple[int, float, float]] = []  # (cell, arrival, departure)
    k = goal_key
    arr_t = best[k]
    dep_t = arr_t
    while True:
        ij = k if wait else k[0]
        chain.append((ij % n, best[k], dep_t))
        if k not in parent:
            break
        k, dep_t = parent[k]
    chain.reverse()
    cells = tuple((v % w, v // w) for v, _, _ in chain)
    times = tuple(a for _, a, _ in chain)
    deps = tuple(d for _, _, d in chain)
    waited = [d - a for _, a, d in chain if d > a + EPS]
    xy = gm.cell_to_world(np.asarray(cells, dtype=np.float64))
    steps = np.abs(np.diff(np.asarray(cells), axis=0)).sum(axis=1)
    length_m = float(np.sum(np.where(steps == 2, SQRT2, 1.0))) * res if len(cells) > 1 else 0.0
    return answer("found", (), path=cells, times=times, departures=deps,
                  path_xy=tuple((float(a), float(b)) for a, b in xy), arrival_time_s=arr_t,
                  waits=len(waited), wait_time_s=float(sum(waited)), length_m=length_m,
                  **common)
