r"""Hybrid A* (Dolgov, Thrun, Montemerlo and Diebel 2008): A* over continuous poses.

The search is A* over the cells of (x, y, theta) (the map's cells times ``headings``
bins), but each cell keeps the *continuous* pose that reached it first at the least
cost, and children are made by driving the kinematics' motion primitives from it:

* ``car``: arcs of the least turning radius ``R`` to the left and right and a line,
  each forward and in reverse; ``car-forward``: forward only; ``diff``: those forward
  and in reverse, plus turns on the spot by one heading bin.
* Each primitive turns exactly ``m`` heading bins, ``m`` the least number with an arc
  of at least ``sqrt(2)`` cells (so every child leaves its parent's cell): length
  ``L = m R 2 pi / headings``; the line has the same length.

Costs are lengths, with multipliers for reversing (``reverse_penalty``) and for arcs
(``steering_penalty``), plus ``direction_change_penalty`` cells at every cusp and, for
``diff``, ``rotation_penalty`` cells per radian turned on the spot. The heuristic is
the larger of two lower bounds on the length (Dolgov et al.): the curve without
obstacles (Reeds-Shepp for ``car``, Dubins for ``car-forward``, the straight line for
``diff``) and the 2D distance on the grid without the kinematics (Dijkstra from the
goal over the cells where the footprint's inscribed disc fits).

**Analytic expansion**: from an expanded pose, the curve to the goal (Reeds-Shepp,
Dubins, or turn-drive-turn for ``diff``) is tried, more often as the goal nears (every
``h / (4 L)`` expansions); when it is collision-free it ends the search, so the goal
pose is reached exactly. With no goal heading given, eight headings are tried.

Collisions are exact for the footprint (:mod:`navlab.geometry.footprint`) at samples
no more than ``check_step`` apart for any of its points, grown by half a step in
between: no path returned touches an obstacle. ``NO_PATH`` means the lattice of
reachable cells was exhausted (resolution-complete only), or that the goal is out of
reach even without the kinematics (a proof).

``stats``: ``arc_length`` (length driven, arcs measured as arcs), ``min_turn_radius``
(the least radius driven; ``null`` when the path is straight), ``kinematics``,
``footprint``, ``collision_checks``, ``analytic_expansions`` (tried) and
``primitive_length``.
"""

from __future__ import annotations

import heapq
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.planners._continuous import (
    check_number,
    moves_note,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.pose._common import PoseQuery, motion_poses, pose_stats, wrap
from navlab.planners.pose._kernels import (
    H_DUBINS,
    H_EUCLID,
    H_REEDS_SHEPP,
    expand,
    lattice_key,
)
from navlab.planners.pose._kernels import heuristic as _heuristic
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.timing import Stopwatch

__all__ = ["hybrid_astar"]

_SQRT2 = math.sqrt(2.0)
_TAU = 2.0 * math.pi

Motion = tuple[float, float]     # (curvature or nan for a turn on the spot, signed length)


def _primitives(q: PoseQuery) -> tuple[list[Motion], float]:
    """The motion primitives of the query's kinematics, and their length."""
    dth = _TAU / q.headings
    forward_only = q.kinematics == "car-forward"
    out: list[Motion] = []
    if q.radius > 0:
        m = max(1, math.ceil(_SQRT2 / (q.radius * dth) - 1e-9))
        length = m * q.radius * dth
        for direction in ((1.0,) if forward_only else (1.0, -1.0)):
            for kappa in (0.0, 1.0 / q.radius, -1.0 / q.radius):
                out.append((kappa, direction * length))
    else:
        length = _SQRT2
        out += [(0.0, length), (0.0, -length)]
    if q.kinematics == "diff":
        out += [(math.nan, dth), (math.nan, -dth)]
    return out, length


def _curve_motions(q: PoseQuery, a: tuple[float, float, float],
                   b: tuple[float, float, float], w: dict[str, float],
                   last_dir: float) -> list[Motion] | None:
    """The obstacle-free curve from ``a`` to ``b`` (Y-up) as motions."""
    if q.kinematics == "diff":
        dx, dy = b[0] - a[0], b[1] - a[1]
        d = math.hypot(dx, dy)
        if d < 1e-12:
            return [(math.nan, wrap(b[2] - a[2]))]
        go = math.atan2(dy, dx)
        # turn, drive, turn: forward, or in reverse if that costs less
        ways = [[(math.nan, wrap(face - a[2])), (0.0, sign * d), (math.nan, wrap(b[2] - face))]
                for face, sign in ((go, 1.0), (wrap(go + math.pi), -1.0))]
        return min(ways, key=lambda m: _cost(q, m, last_dir, w)[0])
    from navlab.curves import dubins, reeds_shepp

    curve = (reeds_shepp if q.kinematics == "car" else dubins)(a, b, q.radius)
    out: list[Motion] = []
    for kind, s in curve.segments:
        if s == 0.0:
            continue
        kappa = 0.0 if kind == "S" else (1.0 if kind == "L" else -1.0) / q.radius
        out.append((kappa, s))
    return out


def _cost(q: PoseQuery, motions: list[Motion], last_dir: float, w: dict[str, float]
          ) -> tuple[float, float]:
    """The search cost of ``motions`` after driving ``last_dir`` (0: not yet).

    And the direction driven last.
    """
    c = 0.0
    d = last_dir
    for kappa, s in motions:
        if math.isnan(kappa):
            c += w["rotation_penalty"] * abs(s)
            continue
        mult = w["reverse_penalty"] if s < 0 else 1.0
        if kappa != 0.0:
            mult *= w["steering_penalty"]
        c += mult * abs(s)
        nd = 1.0 if s > 0 else -1.0
        if d != 0.0 and nd != d:
            c += w["direction_change_penalty"]
        d = nd
    return c, d


def _directions(motions: list[Motion], first: float) -> list[float]:
    """The direction driven just before each motion (``first`` before the first)."""
    out, d = [], first
    for kappa, s in motions:
        out.append(d)
        if not math.isnan(kappa) and s != 0.0:
            d = 1.0 if s > 0 else -1.0
    return out


def _shortcut(q: PoseQuery, w: dict[str, float], start: tuple[float, float, float],
              motions: list[Motion], rho: float, tries: int = 200) -> list[Motion]:
    """The path smoothed by shortcuts.

    A stretch of motions between two of its poses is replaced by the obstacle-free
    curve between them (Reeds-Shepp, Dubins, or turn-drive-turn) when that costs less
    and is collision-free. Every curve is driven at the least radius, so the curvature
    bound holds, and is tested as any motion is, so the clearance does; the poses at
    the stretch's ends are kept.
    """
    ends = [start]
    for m in motions:
        p = motion_poses(ends[-1], [m], q.step, rho)
        ends.append(ends[-1] if len(p) == 0 else (float(p[-1, 0]), float(p[-1, 1]),
                                                  float(p[-1, 2])))
    before = _directions(motions, 0.0)
    out: list[Motion] = []
    i, n = 0, len(motions)
    while i < n:
        # spans of 2, 4, 8, ... motions: the one whose shortcut saves most, of those
        # that are free (a longer span is tried while the last one was free)
        best: tuple[float, int, list[Motion]] | None = None
        span = 2
        while i + 1 < n and tries > 0:
            j = min(n, i + span)
            tries -= 1
            cand = _curve_motions(q, ends[i], ends[j], w, before[i])
            if not cand:
                break
            saving = _cost(q, motions[i:j], before[i], w)[0] - _cost(q, cand, before[i], w)[0]
            if saving > 1e-9:
                if not q.samples_free(motion_poses(ends[i], cand, q.step, rho)):
                    break
                if best is None or saving > best[0]:
                    best = (saving, j, cand)
            if j == n:
                break
            span *= 2
        if best is None:
            out.append(motions[i])
            i += 1
        else:
            out.extend(best[2])
            i = best[1]
    return out


def _lower_bounds(q: PoseQuery) -> tuple[NDArray[np.float64], Any]:
    """The 2D distance field to the goal (cells) and the curve-length function."""
    from navlab.cspace.clearance import clearance_cells
    from navlab.planners.graph.best_first import distance_field

    grid = q.problem.grid
    r_in = q.footprint.inscribed_radius
    clear = clearance_cells(grid, edge_is_wall=True)
    # a pose anywhere in a cell whose centre is this close cannot hold the inscribed disc
    blocked = grid.occupancy | (clear <= r_in - _SQRT2 / 2.0)
    gx, gy = round(q.goal[0]), round(q.goal[1])
    blocked = blocked.copy()
    blocked[gy, gx] = False
    field = distance_field(grid.replace(occupancy=blocked, cost=None), (gx, gy),
                           corner_cutting=True)
    return field, None


def hybrid_astar(problem: Problem, *, budget: Budget | None = None, record: bool = False,
                 kinematics: str = "car", min_turn_radius: Any = "auto",
                 footprint: Any = None, headings: int = 72, start_heading: Any = None,
                 goal_heading: Any = None, start_pose: Any = None, goal_pose: Any = None,
                 reverse_penalty: float = 2.0, direction_change_penalty: float = 2.0,
                 steering_penalty: float = 1.05, rotation_penalty: float = 1.0,
                 check_step: float = 0.5, weight: float = 1.0, smooth: bool = True,
                 max_expansions: int | None = None) -> PlanResult:
    """Hybrid A* from the start pose to the goal pose (see the module's notes).

    Parameters
    ----------
    problem : Problem
        The map and the start and goal cells (the poses' positions, unless
        ``start_pose`` / ``goal_pose`` give them).
    kinematics : {"car", "car-forward", "diff"}
    min_turn_radius : float or "auto"
        The least turning radius, cells (``auto``: 2 cells, or 1.5 times the footprint's
        circumscribed radius when larger). ``diff`` may take 0 (lines and turns on the
        spot only).
    footprint : Footprint or str, optional
        In cells (``rect:LENGTH,WIDTH[,X_OFFSET]``, ...); default a point.
    headings : int
        Heading bins of the search (72: 5 degrees).
    start_heading, goal_heading : float, optional
        Radians, counter-clockwise as drawn. Default: the start faces the goal; any
        heading at the goal.
    start_pose, goal_pose : (x, y, theta), optional
        Continuous poses (cells, radians) instead of the problem's cells.
    reverse_penalty, steering_penalty : float
        Multipliers (>= 1) of the length driven in reverse, and on arcs.
    direction_change_penalty, rotation_penalty : float
        Cells added per cusp, and per radian turned on the spot (``diff``).
    check_step : float
        The most any point of the footprint moves between two collision tests (cells).
    weight : float
        Heuristic weight ``>= 1`` (``f = g + weight h``): larger is faster and the
        path may be longer.
    smooth : bool
        Shorten the path found by shortcuts: a stretch of it replaced by the curve
        between its end poses when that costs less and is free (the curvature bound and
        the clearance kept; :func:`_shortcut`).
    max_expansions : int, optional
        Expansions at most (or the budget's).

    Examples
    --------
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((20, 30), bool); occ[8:12, 10:20] = True
    >>> r = hybrid_astar(Problem(GridMap.from_occupancy(occ), (2, 10), (27, 10)),
    ...                  min_turn_radius=4.0, start_heading=0.0, goal_heading=0.0)
    >>> r.found, r.poses.shape[1], r.poses[-1].round(6).tolist()
    (True, 3, [27.0, 10.0, 0.0])
    >>> r.stats["min_turn_radius"] >= 4.0 - 1e-9
    True
    """
    algorithm = "hybrid-astar"
    t0 = Stopwatch()
    warm_on_tiny("hybrid-astar", hybrid_astar, min_turn_radius=2.0)
    w = {"reverse_penalty": check_number("reverse_penalty", reverse_penalty, low=1.0,
                                         strict=False),
         "steering_penalty": check_number("steering_penalty", steering_penalty, low=1.0,
                                          strict=False),
         "direction_change_penalty": check_number("direction_change_penalty",
                                                  direction_change_penalty, strict=False),
         "rotation_penalty": check_number("rotation_penalty", rotation_penalty, strict=False)}
    wh = check_number("weight", weight, low=1.0, strict=False)
    q = PoseQuery.build(problem, kinematics=kinematics, min_turn_radius=min_turn_radius,
                        footprint=footprint, headings=headings, start_heading=start_heading,
                        goal_heading=goal_heading, start_pose=start_pose,
                        goal_pose=goal_pose, check_step=check_step)
    limit = math.inf
    if max_expansions is not None:
        limit = check_number("max_expansions", max_expansions)
    if budget is not None and budget.max_expansions is not None:
        limit = min(limit, float(budget.max_expansions))
    deadline = math.inf
    import time

    if budget is not None and budget.time_limit is not None:
        deadline = time.perf_counter() + float(budget.time_limit)
    cancel = budget.cancel if budget is not None else None

    prims, plen = _primitives(q)
    options: dict[str, Any] = {
        "kinematics": q.kinematics, "min_turn_radius": q.radius, "footprint": q.footprint.spec,
        "headings": q.headings, "start_heading": q.start[2],
        "goal_heading": None if q.goal_heading_free else q.goal[2],
        "start_pose": list(q.start),
        "goal_pose": [q.goal[0], q.goal[1], None if q.goal_heading_free else q.goal[2]], **w,
        "check_step": q.step, "weight": wh, "smooth": bool(smooth)}
    notes = moves_note(problem, algorithm)
    if problem.grid.has_cost:
        notes += (f"{algorithm} plans by length; the map's cell costs are not in its "
                  "search (the reported cost is their line integral along the path)",)
    field, _ = _lower_bounds(q)
    H, W = field.shape
    K = q.headings
    rho = q.rho

    start_up, goal_up = q.up(q.start), q.up(q.goal)
    goals_up = [goal_up] if not q.goal_heading_free else [
        (goal_up[0], goal_up[1], wrap(goal_up[2] + k * _TAU / 8)) for k in range(8)]
    free_goals = [gp for gp in goals_up if not q.collides(np.array([q.up(gp)]))[0]]

    hmode = {"car": H_REEDS_SHEPP, "car-forward": H_DUBINS}.get(q.kinematics, H_EUCLID)
    goals_arr = np.array(free_goals if free_goals else [goal_up], dtype=np.float64)
    radius_h = q.radius if q.radius > 0 else 1.0
    fp_x = np.ascontiguousarray(q.footprint.vertices[:, 0])
    fp_y = np.ascontiguousarray(q.footprint.vertices[:, 1])
    prim_arr = np.array(prims, dtype=np.float64).reshape(-1, 2)
    ends = np.empty((len(prims), 3))
    keys = np.empty(len(prims), dtype=np.int64)
    hs = np.empty(len(prims))
    # each primitive's cost, and whether it drives (a turn on the spot does not)
    prim_cost = [_cost(q, [m], 0.0, w)[0] for m in prims]
    prim_dir = [0.0 if math.isnan(m[0]) else (1.0 if m[1] > 0 else -1.0) for m in prims]
    cusp = w["direction_change_penalty"]

    def key(x: float, y_up: float, th: float) -> int:
        return int(lattice_key(x, y_up, th, K, H, W))

    def heuristic1(x: float, y_up: float, th: float) -> float:
        return float(_heuristic(x, y_up, th, hmode, goals_arr, radius_h, field))

    def result(status: PlanStatus, nodes: list[Any] | None = None, last: int = -1,
               tail: list[Motion] | None = None, expanded: int = 0, generated: int = 0,
               frontier: int = 0, tried: int = 0) -> PlanResult:
        poses_up: list[NDArray[np.float64]] = []
        dirs: list[NDArray[np.int8]] = []
        arc = 0.0
        rmin = math.inf
        if status is PlanStatus.FOUND and nodes is not None:
            chain = []
            i = last
            while i >= 0:
                chain.append(i)
                i = nodes[i][4]
            chain.reverse()
            motions: list[Motion] = [nodes[i][5] for i in chain[1:]] + list(tail or [])
            if smooth and len(motions) > 1:
                motions = _shortcut(q, w, start_up, motions, rho)
            pose = start_up
            poses_up.append(np.array([start_up]))
            dirs.append(np.zeros(1, dtype=np.int8))
            for kappa, s in motions:
                p = motion_poses(pose, [(kappa, s)], q.step, rho)
                if len(p) == 0:
                    continue
                poses_up.append(p)
                # a turn on the spot drives neither way: 0 here, the neighbours' below
                dirs.append(np.full(len(p), 0 if math.isnan(kappa) else (1 if s > 0 else -1),
                                    dtype=np.int8))
                pose = (float(p[-1, 0]), float(p[-1, 1]), float(p[-1, 2]))
                if math.isnan(kappa):
                    rmin = 0.0
                else:
                    arc += abs(s)
                    if kappa != 0.0:
                        rmin = min(rmin, 1.0 / abs(kappa))
        if poses_up:
            up = np.concatenate(poses_up)
            cells = q.cells(up)
            cells[:, 2] = np.mod(cells[:, 2] + math.pi, _TAU) - math.pi
            end = q.up(tuple(goal_pose_found))  # type: ignore[arg-type]
            cells[-1] = end
            d = np.concatenate(dirs)
            # turns on the spot (and the start) take the direction of the next motion
            # that drives (else the last one), so that turning never makes a cusp
            nz = np.flatnonzero(d)
            if len(nz) == 0:
                d[:] = 1
            else:
                nxt = np.searchsorted(nz, np.arange(len(d)))
                d = d[nz[np.minimum(nxt, len(nz) - 1)]]
            cells.setflags(write=False)
            d.setflags(write=False)
        else:
            cells, d = None, None
        rm = None
        if record and nodes is not None:
            pts = np.array([[n[0], -n[1]] for n in nodes], dtype=np.float64).reshape(-1, 2)
            edges = np.array([[n[4], i] for i, n in enumerate(nodes) if n[4] >= 0],
                             dtype=np.int64).reshape(-1, 2)
            rm = Roadmap("tree", pts, edges)
        stats = pose_stats(q, arc, rmin, {"analytic_expansions": tried,
                                          "primitive_length": plen})
        from navlab.cspace.validity import ValidityChecker

        checker = ValidityChecker(problem.grid) if problem.grid.has_cost else None
        r = waypoint_result(algorithm, problem, checker, status,
                            None if cells is None else cells[:, :2], t0=t0, options=options,
                            notes=notes, expanded=expanded, generated=generated,
                            max_frontier=frontier, stats=stats, roadmap=rm)
        if cells is not None:
            r.__dict__["poses"] = cells
            r.__dict__["directions"] = d
        return r

    goal_pose_found: list[float] = list(goal_up)
    if not math.isfinite(heuristic1(*start_up)) or not free_goals:
        return result(PlanStatus.NO_PATH)

    # the trivial query: already there
    for gp in free_goals:
        if (math.hypot(gp[0] - start_up[0], gp[1] - start_up[1]) < 1e-9
                and abs(wrap(gp[2] - start_up[2])) < 1e-9):
            goal_pose_found = list(gp)
            nodes0 = [(start_up[0], start_up[1], start_up[2], 0.0, -1, (0.0, 0.0), 0.0)]
            return result(PlanStatus.FOUND, nodes0, 0, [])

    # node: (x, y_up, theta, g, parent, motion, direction)
    nodes: list[tuple[float, float, float, float, int, Motion, float]] = [
        (start_up[0], start_up[1], start_up[2], 0.0, -1, (0.0, 0.0), 0.0)]
    best: dict[int, float] = {key(*start_up): 0.0}
    closed: set[int] = set()
    h0 = heuristic1(*start_up)
    heap: list[tuple[float, int, int]] = [(wh * h0, 0, 0)]
    counter = 1
    expanded = generated = frontier = tried = 0
    status = PlanStatus.NO_PATH
    next_try = 0
    while heap:
        if expanded >= limit:
            status = PlanStatus.EXPANSION_LIMIT
            break
        if deadline != math.inf and time.perf_counter() >= deadline:
            status = PlanStatus.TIME_LIMIT
            break
        if cancel is not None and cancel():
            status = PlanStatus.CANCELLED
            break
        frontier = max(frontier, len(heap))
        f, _, i = heapq.heappop(heap)
        x, y, th, g, _parent, _m, last_dir = nodes[i]
        k = key(x, y, th)
        if k in closed:
            continue
        closed.add(k)
        expanded += 1
        here = (x, y, th)
        h_here = (f - g) / wh
        # analytic expansion, more often near the goal
        if expanded >= next_try:
            tried += 1
            # the goal's headings by the cost of the curve to each, cheapest first
            tries = []
            for goal in free_goals:
                motions = _curve_motions(q, here, goal, w, last_dir)
                if motions is not None:
                    tries.append((_cost(q, motions, last_dir, w)[0], goal, motions))
            tries.sort(key=lambda t: t[0])
            for _c, goal, motions in tries:
                samples = motion_poses(here, motions, q.step, rho)
                if q.samples_free(samples):
                    goal_pose_found = list(goal)
                    return result(PlanStatus.FOUND, nodes, i, motions, expanded, generated,
                                  frontier, tried)
            next_try = expanded + max(1, int(h_here / (4.0 * plen)))
        # children: driven, checked, keyed and estimated in one compiled call
        expand(q.blocked, q.clear, fp_x, fp_y, q.footprint.radius, rho, q.step, prim_arr,
               x, y, th, K, field, hmode, goals_arr, radius_h, ends, keys, hs,
               q.footprint.cover)
        q.checks += len(prims)
        for j in range(len(prims)):
            ck = int(keys[j])
            if ck < 0 or ck == k or ck in closed:
                continue
            nd = prim_dir[j]
            g2 = g + prim_cost[j] + (cusp if nd != 0.0 and last_dir != 0.0 and nd != last_dir
                                     else 0.0)
            if nd == 0.0:
                nd = last_dir
            if g2 >= best.get(ck, math.inf) - 1e-12:
                continue
            h2 = float(hs[j])
            if not math.isfinite(h2):
                continue
            best[ck] = g2
            e = ends[j]
            nodes.append((float(e[0]), float(e[1]), float(e[2]), g2, i, prims[j], nd))
            heapq.heappush(heap, (g2 + wh * h2, counter, len(nodes) - 1))
            counter += 1
            generated += 1
    if status is PlanStatus.NO_PATH:
        notes += ("no pose of the search's lattice reaches the goal (Hybrid A* is complete "
                  "only to its resolution: try more headings or a smaller min_turn_radius)",)
    return result(status, nodes, -1, None, expanded, generated, frontier, tried)


register(PlannerSpec(
    name="hybrid-astar", func=hybrid_astar,
    summary="Hybrid A*: continuous (x, y, theta) poses, car or diff-drive arcs",
    family="pose", complete=False, optimality="never", is_optimal=lambda p, o: False,
    continuous=True,
    options={"kinematics": "car", "min_turn_radius": "auto", "footprint": None,
             "headings": 72, "start_heading": None, "goal_heading": None,
             "start_pose": None, "goal_pose": None, "reverse_penalty": 2.0,
             "direction_change_penalty": 2.0, "steering_penalty": 1.05,
             "rotation_penalty": 1.0, "check_step": 0.5, "weight": 1.0, "smooth": True,
             "max_expansions": None},
))
