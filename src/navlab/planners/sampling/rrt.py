"""The RRT family: RRT, RRT-Connect, RRT* and Informed RRT*.

* ``rrt`` (LaValle 1998): grow a tree from the start toward uniform samples of free
  space (the goal itself with probability ``goal_bias``), at most ``step`` cells per
  extension; stop when the goal joins the tree.
* ``rrt-connect`` (Kuffner and LaValle 2000): two trees, from start and goal; each
  iteration extends one toward a sample and then pulls the other toward the new vertex
  as far as it can go; stop when they meet.
* ``rrt-star`` (Karaman and Frazzoli 2011): RRT whose new vertex takes the cheapest
  parent among its neighbours within the rewiring radius
  ``r(n) = min(gamma * sqrt(log(n) / n), step)``, ``gamma = 1.1 * 2 sqrt(1.5 mu / pi)``
  (``1.1`` times the paper's bound for the plane, ``mu`` the free area), and then
  offers itself as parent to them (rewiring). Anytime: it keeps improving until its
  iterations or its time run out, and returns the best path.
* ``informed-rrt-star`` (Gammell, Srinivasa and Barfoot 2014): RRT* that, once it has a
  path of cost ``c``, samples only the ellipse of points ``x`` with
  ``|x - start| + |x - goal| <= c`` (the only ones that can improve it), uniformly.

Every motion is checked by the one validity checker (:mod:`navlab.cspace.validity`:
exact closed-supercover traversal of the segment); nearest neighbours come from
scipy's k-d tree (:mod:`navlab.planners.sampling.nn`). Samples are drawn from a
``numpy.random.Generator`` seeded with ``seed``, so a run repeats exactly. The trees
grow by length; on a map with cell costs the reported ``cost`` is the line integral of
the cell costs along the path, and a note says the planner ignored them.

``stats``: ``samples`` (samples drawn), ``collision_checks`` (segment and point
checks), ``iterations``, ``tree_nodes``, ``time_to_first_ms`` (wall time until the
first path) and ``cost_history`` (``[time_ms, iteration, cost]`` at each improvement).

``steering``: ``"straight"`` (the default: the planners above, for a point) or
``"dubins"`` / ``"reeds-shepp"``: the same planners in (x, y, theta) for a car, with the
pose options ``footprint``, ``min_turn_radius``, ``start_heading``, ``goal_heading``,
``start_pose``, ``goal_pose`` and ``check_step`` (:mod:`navlab.planners.pose.sampling`);
their results carry ``poses`` and ``directions``. ``rrt-connect`` plans straight only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.jit import njit
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.geometry.raycast import segment_hit_nb
from navlab.planners._continuous import (
    Termination,
    check_choice,
    check_int,
    check_number,
    check_seed,
    checker_for,
    moves_note,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.sampling._defaults import (
    ANYTIME_ITERATIONS,
    FIRST_PATH_ITERATIONS,
    MIN_STEP,
    POSE_OPTIONS,
    STEERINGS,
    STEP_FRACTION,
)
from navlab.planners.sampling.nn import GrowingNeighbors
from navlab.planners.timing import Stopwatch

_C: dict[str, Any] = {"cache": True, "nogil": True}

__all__ = ["POSE_OPTIONS", "STEERINGS", "informed_rrt_star", "rewire_gamma", "rrt", "rrt_connect",
           "rrt_star", "steering_choice"]

_BLOCK = 1024


def steering_choice(algorithm: str, steering: Any,
                    pose: dict[str, Any]) -> tuple[str, tuple[str, ...]]:
    """The checked ``steering``, and a note when pose options come with straight steering."""
    steering = check_choice("steering", steering, STEERINGS)
    given = [k for k, v in pose.items() if v is not None]
    if steering != "straight" or not given:
        return steering, ()
    return "straight", (f"{algorithm} with steering 'straight' plans a point: "
                        f"{', '.join(given)} ignored (steering 'dubins' or 'reeds-shepp' "
                        f"plans poses with them)",)


def rewire_gamma(free_area: float, factor: float = 1.1) -> float:
    """Karaman and Frazzoli's RRT* radius constant in the plane, times ``factor``.

    ``gamma* = 2 (1 + 1/d)^(1/d) (mu / zeta_d)^(1/d)`` with ``d = 2``, ``zeta_2 = pi``.

    Examples
    --------
    >>> round(rewire_gamma(math.pi, factor=1.0), 6)       # unit disc of free area
    2.44949
    """
    return factor * 2.0 * math.sqrt(1.5) * math.sqrt(free_area / math.pi)


class _Options:
    def __init__(self, problem: Problem, checker: Any, budget: Budget | None, seed: Any,
                 iterations: Any, step: Any, goal_bias: Any, anytime: bool):
        self.seed = check_seed(seed)
        if iterations is None:  # with a time limit: until the time is up
            timed = budget is not None and budget.time_limit is not None
            iters = 2**62 if timed else ANYTIME_ITERATIONS if anytime \
                else FIRST_PATH_ITERATIONS
        else:
            iters = check_int("iterations", iterations)
        self.iterations = iters
        diag = math.hypot(problem.grid.width, problem.grid.height)
        self.step = max(MIN_STEP, STEP_FRACTION * diag) if step == "auto" \
            else check_number("step", step)
        self.goal_bias = check_number("goal_bias", goal_bias, strict=False, high=1.0)
        self.term = Termination(iters, budget)
        self.options: dict[str, Any] = {"seed": self.seed, "iterations": None if iterations is None
                        else iters, "step": step if step == "auto" else self.step,
                        "goal_bias": self.goal_bias}


class _Sampler:
    """Uniform samples of free space (or of the informed ellipse), drawn in blocks."""

    def __init__(self, checker: Any, rng: np.random.Generator, goal: NDArray[np.float64],
                 goal_bias: float):
        self.checker = checker
        self.rng = rng
        self.goal = goal
        self.bias = goal_bias
        self.buf = np.zeros((0, 2))
        self.u = np.zeros(0)
        self.i = 0
        self.drawn = 0

    def _refill(self) -> None:
        self.buf = self.checker.sample_free(self.rng, _BLOCK)
        self.u = self.rng.random(_BLOCK)
        self.i = 0

    def sample(self) -> tuple[float, float]:
        if self.i >= len(self.buf):
            self._refill()
        i = self.i
        self.i += 1
        self.drawn += 1
        if self.u[i] < self.bias:
            return float(self.goal[0]), float(self.goal[1])
        return float(self.buf[i, 0]), float(self.buf[i, 1])


def _ellipse_sample(rng: np.random.Generator, a: NDArray[np.float64], b: NDArray[np.float64],
                    c_best: float) -> tuple[float, float]:
    """A uniform point of ``{x : |x - a| + |x - b| <= c_best}`` (Gammell et al., eq. 8)."""
    c_min = float(np.hypot(*(b - a)))
    centre = 0.5 * (a + b)
    r1 = 0.5 * c_best
    r2 = 0.5 * math.sqrt(max(c_best * c_best - c_min * c_min, 0.0))
    th = rng.random() * 2.0 * math.pi
    rad = math.sqrt(rng.random())
    x, y = rad * math.cos(th) * r1, rad * math.sin(th) * r2
    if c_min > 0:
        ux, uy = (b - a) / c_min
    else:
        ux, uy = 1.0, 0.0
    return float(centre[0] + ux * x - uy * y), float(centre[1] + uy * x + ux * y)


@njit(**_C)
def _choose_and_rewire(blocked: Any, pts: Any, cost: Any, cand: Any, x: float, y: float,
                       near: int, near_c: float) -> Any:  # pragma: no cover - compiled
    """RRT*'s two steps for a new vertex at ``(x, y)`` among its neighbours ``cand``.

    The cheapest parent whose segment is free (``near``, already checked, unless a
    neighbour is cheaper), then the neighbours that the new vertex would make cheaper
    over a free segment. Returns ``(parent, cost, rewire indices, their new costs,
    segment checks)``.
    """
    m = cand.shape[0]
    dist = np.empty(m)
    via = np.empty(m)
    for j in range(m):
        k = cand[j]
        dist[j] = np.sqrt((pts[k, 0] - x) ** 2 + (pts[k, 1] - y) ** 2)
        via[j] = cost[k] + dist[j]
    order = np.argsort(via, kind="mergesort")
    best = near
    best_c = near_c
    checks = 0
    for jj in range(m):
        j = order[jj]
        if via[j] >= best_c:
            break
        k = cand[j]
        checks += 1
        if segment_hit_nb(blocked, pts[k, 0], pts[k, 1], x, y) < 0:
            best = k
            best_c = via[j]
            break
    out_k = np.empty(m, dtype=np.int64)
    out_c = np.empty(m)
    n = 0
    for j in range(m):
        k = cand[j]
        if k == best:
            continue
        c = best_c + dist[j]
        if c < cost[k] - 1e-12:
            checks += 1
            if segment_hit_nb(blocked, x, y, pts[k, 0], pts[k, 1]) < 0:
                out_k[n] = k
                out_c[n] = c
                n += 1
    return best, best_c, out_k[:n], out_c[:n], checks


class _Tree:
    """A tree of points with parents, costs and children (RRT, RRT*)."""

    def __init__(self, root: NDArray[np.float64]):
        self.nn = GrowingNeighbors()
        self.nn.add((float(root[0]), float(root[1])))
        self.parent = np.full(1024, -1, dtype=np.int64)
        self.cost = np.zeros(1024)
        self.children: list[list[int]] = [[]]

    def add(self, p: tuple[float, float], parent: int, cost: float) -> int:
        i = self.nn.add(p)
        if i == len(self.cost):
            self.cost = np.resize(self.cost, 2 * i)
            self.parent = np.resize(self.parent, 2 * i)
        self.parent[i] = parent
        self.cost[i] = cost
        self.children.append([])
        self.children[parent].append(i)
        return i

    def reparent(self, i: int, new_parent: int, new_cost: float) -> None:
        old = int(self.parent[i])
        self.children[old].remove(i)
        self.children[new_parent].append(i)
        self.parent[i] = new_parent
        delta = new_cost - self.cost[i]
        stack = [i]
        cost = self.cost
        children = self.children
        while stack:
            j = stack.pop()
            cost[j] += delta
            stack.extend(children[j])

    def branch(self, i: int) -> NDArray[np.float64]:
        """Points from the root to ``i``."""
        chain = []
        while i >= 0:
            chain.append(i)
            i = int(self.parent[i])
        return self.nn.points[chain[::-1]].copy()

    def picture(self, kind: str = "tree") -> Roadmap:
        n = self.nn.n
        nodes = self.nn.points[:n].copy()
        par = self.parent[:n]
        edges = np.stack([par[1:], np.arange(1, n)], axis=1) if n > 1 \
            else np.zeros((0, 2), np.int64)
        return Roadmap(kind, nodes, edges)


def _steer(fx: float, fy: float, tx: float, ty: float, step: float
           ) -> tuple[float, float, float]:
    d = math.hypot(tx - fx, ty - fy)
    if d <= step:
        return tx, ty, d
    k = step / d
    return fx + k * (tx - fx), fy + k * (ty - fy), step


def _common(problem: Problem, algorithm: str) -> tuple[Any, tuple[str, ...],
                                                       NDArray[np.float64],
                                                       NDArray[np.float64]]:
    checker = checker_for(problem)
    notes = moves_note(problem, algorithm)
    if checker.cost is not None:
        notes += (f"{algorithm} grows its tree by length (cell costs are not weighed); "
                  "cost is the line integral of the cell costs along the path",)
    return (checker, notes, np.array(problem.start, dtype=np.float64),
            np.array(problem.goal, dtype=np.float64))


def _stats(sampler: _Sampler, checker: Any, iterations: int, nodes: int,
           first_ms: float | None, history: list[list[float]]) -> dict[str, Any]:
    return {"samples": sampler.drawn, "collision_checks": checker.checks,
            "iterations": iterations, "tree_nodes": nodes, "time_to_first_ms": first_ms,
            "cost_history": history}


def _grow(problem: Problem, algorithm: str, *, star: bool, informed: bool,
          budget: Budget | None, record: bool, seed: Any, iterations: Any, step: Any,
          goal_bias: Any, rewire_factor: Any = 1.1, steering: Any = "straight",
          pose: dict[str, Any] | None = None) -> PlanResult:
    """RRT, RRT* and Informed RRT*: one loop (in (x, y, theta) with a car's steering)."""
    pose = pose or {}
    steering, ignored = steering_choice(algorithm, steering, pose)
    if steering != "straight":
        from navlab.planners.pose.sampling import grow_se2

        return grow_se2(problem, algorithm, star=star, informed=informed, steering=steering,
                        budget=budget, record=record, seed=seed, iterations=iterations,
                        step=step, goal_bias=goal_bias, rewire_factor=rewire_factor, **pose)
    t0 = Stopwatch()
    warm_up(star)
    checker, notes, s, t = _common(problem, algorithm)
    notes += ignored
    opt = _Options(problem, checker, budget, seed, iterations, step, goal_bias,
                   anytime=star)
    options = dict(opt.options)
    if star:
        options["rewire_factor"] = check_number("rewire_factor", rewire_factor)
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options=options, notes=notes,
                               stats={"samples": 0, "collision_checks": 0, "iterations": 0,
                                      "tree_nodes": 1, "time_to_first_ms": None,
                                      "cost_history": []})
    rng = np.random.default_rng(opt.seed)
    sampler = _Sampler(checker, rng, t, opt.goal_bias)
    tree = _Tree(s)
    blocked = checker.blocked
    gx, gy = float(t[0]), float(t[1])
    goal_node = -1
    if problem.start == problem.goal:
        goal_node = 0
    first_ms: float | None = 0.0 if goal_node == 0 else None
    history: list[list[float]] = [] if goal_node < 0 else [[0.0, 0, 0.0]]
    step_len = opt.step
    gamma = rewire_gamma(checker.free_area, float(options.get("rewire_factor", 1.1)))
    checks = 0
    it = 0
    status: PlanStatus | None = PlanStatus.FOUND if goal_node == 0 else None
    while goal_node != 0:
        why = opt.term.stop(it)
        if why is not None:
            status = why
            break
        it += 1
        if informed and goal_node >= 0:
            c_best = float(tree.cost[goal_node])
            qx, qy = _ellipse_sample(rng, s, t, c_best)
            sampler.drawn += 1
            checks += 1
            if segment_hit_nb(blocked, qx, qy, qx, qy) >= 0:
                continue
        else:
            qx, qy = sampler.sample()
        near = tree.nn.nearest((qx, qy))
        nx, ny = tree.nn.points[near]
        x, y, d = _steer(float(nx), float(ny), qx, qy, step_len)
        if d == 0.0:
            continue
        checks += 1
        if segment_hit_nb(blocked, float(nx), float(ny), x, y) >= 0:
            continue
        is_goal = x == gx and y == gy
        if is_goal and goal_node >= 0:
            continue  # the goal is in the tree already; rewiring improves it
        if not star:
            new = tree.add((x, y), near, float(tree.cost[near]) + d)
        else:
            n = tree.nn.n
            r = min(gamma * math.sqrt(math.log(n + 1) / (n + 1)), step_len)
            cand = tree.nn.within((x, y), r)
            best, best_c, rew_k, rew_c, nc = _choose_and_rewire(
                blocked, tree.nn.points, tree.cost, cand, x, y, near,
                float(tree.cost[near]) + d)
            checks += nc
            new = tree.add((x, y), int(best), float(best_c))
            for k, c in zip(rew_k.tolist(), rew_c.tolist(), strict=True):
                if c < tree.cost[k] - 1e-12:  # an earlier rewiring may have helped it
                    tree.reparent(k, new, c)
        if is_goal:
            goal_node = new
            if first_ms is None:
                first_ms = opt.term.elapsed_ms()
            if not star:
                history.append([first_ms, it, float(tree.cost[new])])
                status = PlanStatus.FOUND
                break
        if star and goal_node >= 0:
            c = float(tree.cost[goal_node])
            if not history or c < history[-1][2] - 1e-12:
                history.append([opt.term.elapsed_ms(), it, c])
    checker.checks += checks
    if goal_node >= 0:  # anytime: the best path so far, whatever stopped the loop
        status = PlanStatus.FOUND
    points = tree.branch(goal_node) if goal_node >= 0 else None
    if points is not None:
        points[-1] = t  # exactly the goal
    assert status is not None
    return waypoint_result(
        algorithm, problem, checker, status, points, t0=t0, options=options, notes=notes,
        expanded=it, generated=tree.nn.n, max_frontier=0,
        stats=_stats(sampler, checker, it, tree.nn.n, first_ms, history),
        roadmap=tree.picture() if record else None,
    )


def _pose(footprint: Any, min_turn_radius: Any, start_heading: Any, goal_heading: Any,
          start_pose: Any, goal_pose: Any, check_step: Any) -> dict[str, Any]:
    return {"footprint": footprint, "min_turn_radius": min_turn_radius,
            "start_heading": start_heading, "goal_heading": goal_heading,
            "start_pose": start_pose, "goal_pose": goal_pose, "check_step": check_step}


def warm_up(star: bool = True) -> float:
    """Load (or compile) the RRT family's kernels once per process, as one-time work.

    ``star=False``: RRT's and RRT-Connect's (segment checks, the nearest-neighbour
    scan, the validity checker and scipy); ``True`` adds RRT*'s and Informed RRT*'s
    (the choice of parent and rewiring, the radius scan). Returns the seconds taken
    (0.0 when warm).
    """
    took = warm_on_tiny("rrt", rrt)
    if star:
        took += warm_on_tiny("rrt-star", rrt_star, iterations=100)
    return took


def rrt(problem: Problem, *, budget: Budget | None = None, record: bool = False,
        seed: int = 0, iterations: int | None = None, step: Any = "auto",
        goal_bias: float = 0.05, steering: str = "straight", footprint: Any = None,
        min_turn_radius: Any = None, start_heading: Any = None, goal_heading: Any = None,
        start_pose: Any = None, goal_pose: Any = None, check_step: Any = None) -> PlanResult:
    """RRT: a tree toward random samples until it reaches the goal.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((20, 30), bool); occ[3:17, 15] = True
    >>> r = rrt(Problem(GridMap.from_occupancy(occ), (2, 10), (27, 10)), seed=1)
    >>> r.found, r.path[0].tolist(), r.path[-1].tolist(), r.stats["samples"] > 0
    (True, [2.0, 10.0], [27.0, 10.0], True)
    """
    return _grow(problem, "rrt", star=False, informed=False, budget=budget, record=record,
                 seed=seed, iterations=iterations, step=step, goal_bias=goal_bias,
                 steering=steering, pose=_pose(footprint, min_turn_radius, start_heading,
                                               goal_heading, start_pose, goal_pose,
                                               check_step))


def rrt_star(problem: Problem, *, budget: Budget | None = None, record: bool = False,
             seed: int = 0, iterations: int | None = None, step: Any = "auto",
             goal_bias: float = 0.05, rewire_factor: float = 1.1, steering: str = "straight",
             footprint: Any = None, min_turn_radius: Any = None, start_heading: Any = None,
             goal_heading: Any = None, start_pose: Any = None, goal_pose: Any = None,
             check_step: Any = None) -> PlanResult:
    """RRT*: RRT with the cheapest parent in the rewiring radius, and rewiring.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> p = Problem(GridMap.from_occupancy(np.zeros((20, 30), bool)), (0, 0), (29, 19))
    >>> r = rrt_star(p, seed=3, iterations=1500)
    >>> r.found, bool(r.cost < 1.05 * np.hypot(29, 19))
    (True, True)
    """
    return _grow(problem, "rrt-star", star=True, informed=False, budget=budget,
                 record=record, seed=seed, iterations=iterations, step=step,
                 goal_bias=goal_bias, rewire_factor=rewire_factor, steering=steering,
                 pose=_pose(footprint, min_turn_radius, start_heading, goal_heading,
                            start_pose, goal_pose, check_step))


def informed_rrt_star(problem: Problem, *, budget: Budget | None = None,
                      record: bool = False, seed: int = 0, iterations: int | None = None,
                      step: Any = "auto", goal_bias: float = 0.05,
                      rewire_factor: float = 1.1, steering: str = "straight",
                      footprint: Any = None, min_turn_radius: Any = None,
                      start_heading: Any = None, goal_heading: Any = None,
                      start_pose: Any = None, goal_pose: Any = None,
                      check_step: Any = None) -> PlanResult:
    """Informed RRT*: RRT* sampling only the ellipse that can improve the path."""
    return _grow(problem, "informed-rrt-star", star=True, informed=True, budget=budget,
                 record=record, seed=seed, iterations=iterations, step=step,
                 goal_bias=goal_bias, rewire_factor=rewire_factor, steering=steering,
                 pose=_pose(footprint, min_turn_radius, start_heading, goal_heading,
                            start_pose, goal_pose, check_step))


def rrt_connect(problem: Problem, *, budget: Budget | None = None, record: bool = False,
                seed: int = 0, iterations: int | None = None, step: Any = "auto",
                goal_bias: float = 0.0, steering: str = "straight") -> PlanResult:
    """RRT-Connect: trees from both ends, each pulled toward the other's new vertex.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((20, 30), bool); occ[3:17, 15] = True
    >>> r = rrt_connect(Problem(GridMap.from_occupancy(occ), (2, 10), (27, 10)), seed=1)
    >>> r.found, r.stats["tree_nodes"] >= 2
    (True, True)
    """
    algorithm = "rrt-connect"
    if steering_choice(algorithm, steering, {})[0] != "straight":
        raise InvalidOption(f"rrt-connect plans with steering 'straight' only (joining two "
                            f"trees needs a curve to end exactly on the other tree), got "
                            f"{steering!r}; rrt, rrt-star and informed-rrt-star take it")
    t0 = Stopwatch()
    warm_up(False)
    checker, notes, s, t = _common(problem, algorithm)
    opt = _Options(problem, checker, budget, seed, iterations, step, goal_bias,
                   anytime=False)
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options=opt.options, notes=notes,
                               stats={"samples": 0, "collision_checks": 0, "iterations": 0,
                                      "tree_nodes": 2, "time_to_first_ms": None,
                                      "cost_history": []})
    rng = np.random.default_rng(opt.seed)
    sampler = _Sampler(checker, rng, t, 0.0)
    trees = [_Tree(s), _Tree(t)]
    blocked = checker.blocked
    step_len = opt.step
    checks = 0
    it = 0
    meet: tuple[int, int] | None = None
    status = PlanStatus.FOUND
    if problem.start == problem.goal:
        meet = (0, 0)
    while meet is None:
        why = opt.term.stop(it)
        if why is not None:
            status = why
            break
        a, b = trees[it % 2], trees[(it + 1) % 2]
        it += 1
        qx, qy = sampler.sample()
        near = a.nn.nearest((qx, qy))
        nx, ny = (float(v) for v in a.nn.points[near])
        x, y, d = _steer(nx, ny, qx, qy, step_len)
        if d == 0.0:
            continue
        checks += 1
        if segment_hit_nb(blocked, nx, ny, x, y) >= 0:
            continue
        na = a.add((x, y), near, a.cost[near] + d)
        # connect: pull b toward the new vertex until it arrives or is blocked
        nb = b.nn.nearest((x, y))
        while True:
            bx, by = (float(v) for v in b.nn.points[nb])
            cx, cy, dd = _steer(bx, by, x, y, step_len)
            if dd == 0.0:
                meet = (na, nb) if it % 2 == 1 else (nb, na)
                break
            checks += 1
            if segment_hit_nb(blocked, bx, by, cx, cy) >= 0:
                break
            nb = b.add((cx, cy), nb, b.cost[nb] + dd)
            if cx == x and cy == y:
                meet = (na, nb) if it % 2 == 1 else (nb, na)
                break
    checker.checks += checks
    points = None
    first_ms = None
    history: list[list[float]] = []
    if meet is not None:
        status = PlanStatus.FOUND
        head = trees[0].branch(meet[0])
        tail = trees[1].branch(meet[1])[::-1]
        points = np.concatenate([head, tail[1:]]) if len(tail) else head
        points[0], points[-1] = s, t
        first_ms = opt.term.elapsed_ms()
        history = [[first_ms, it, float(np.hypot(*np.diff(points, axis=0).T).sum())]]
    rm = None
    if record:
        p0, p1 = trees[0].picture(), trees[1].picture()
        rm = Roadmap("trees", np.concatenate([p0.nodes, p1.nodes]),
                     np.concatenate([p0.edges, p1.edges + len(p0.nodes)]))
    n_nodes = trees[0].nn.n + trees[1].nn.n
    return waypoint_result(
        algorithm, problem, checker, status, points, t0=t0, options=opt.options,
        notes=notes, expanded=it, generated=n_nodes,
        stats=_stats(sampler, checker, it, n_nodes, first_ms, history), roadmap=rm,
    )


_SAMPLING: dict[str, Any] = dict(family="sampling", continuous=True, seeded=True, complete=False,
                 is_optimal=lambda p, o: False)
_BASE = {"seed": 0, "iterations": None, "step": "auto", "goal_bias": 0.05}
_STEER = {"steering": "straight", **POSE_OPTIONS}

register(PlannerSpec(
    name="rrt", func=rrt, summary="RRT: rapidly-exploring random tree (first path)",
    optimality="never", options={**_BASE, **_STEER}, **_SAMPLING,
))
register(PlannerSpec(
    name="rrt-connect", func=rrt_connect,
    summary="RRT-Connect: two trees grown toward each other (first path)",
    optimality="never", options={**_BASE, "goal_bias": 0.0, "steering": "straight"},
    **_SAMPLING,
))
register(PlannerSpec(
    name="rrt-star", func=rrt_star, anytime=True,
    summary="RRT*: rewiring RRT, anytime (asymptotically optimal)",
    optimality="asymptotically (in the limit of samples, by length)",
    options={**_BASE, "rewire_factor": 1.1, **_STEER}, **_SAMPLING,
))
register(PlannerSpec(
    name="informed-rrt-star", func=informed_rrt_star, anytime=True,
    summary="Informed RRT*: RRT* sampling the ellipse that can improve the path",
    optimality="asymptotically (in the limit of samples, by length)",
    options={**_BASE, "rewire_factor": 1.1, **_STEER}, **_SAMPLING,
))
