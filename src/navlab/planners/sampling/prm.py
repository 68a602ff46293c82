"""PRM: the probabilistic roadmap (Kavraki, Svestka, Latombe and Overmars 1996).

A roadmap of random free points joined by free straight segments, built once per map
and then searched for any number of queries (the multi-query planner of the lecture
notes). Three ways to choose the neighbours a new vertex tries to join
(``connection``):

* ``knn``: its ``k`` nearest vertices (default 10);
* ``radius``: every vertex within ``connect_radius`` cells;
* ``star`` (default): PRM* of Karaman and Frazzoli (2011), every vertex within
  ``r(n) = gamma * sqrt(log(n) / n)``, ``gamma = 1.1 * 2 sqrt(1.5 mu / pi)`` (``mu``
  the free area), which shrinks as the roadmap grows and makes the roadmap's shortest
  paths converge to the optimum.

A query joins start and goal to their nearest visible vertices (as the roadmap's own
vertices are joined) and runs A* on the roadmap (:mod:`navlab.planners.roadmap.graph`).
When the roadmap does not yet join them it grows by doubling, up to ``iterations``
vertices in all (then the status is ``iteration_limit``) or the time limit.

:class:`PRMRoadmap` is the reusable object: build it once, query it many times.
``navlab.plan(..., algorithm="prm")`` keeps one roadmap per map and settings (seed,
connection, k, radius) with the map, so repeated queries on one map reuse and, when
needed, grow it; a note says whether the roadmap was built, reused or grown.

``steering``: ``"straight"`` (the default: this roadmap of points) or ``"dubins"`` /
``"reeds-shepp"``: a roadmap of poses joined by a car's curves, with the pose options
``footprint``, ``min_turn_radius``, ``start_heading``, ``goal_heading``,
``start_pose``, ``goal_pose`` and ``check_step``
(:class:`navlab.planners.pose.sampling.PoseRoadmap`); the result carries ``poses`` and
``directions``.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.budget import Budget
from navlab.core.problem import Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.planners._continuous import (
    Termination,
    check_choice,
    check_int,
    check_number,
    check_seed,
    checker_for,
    moves_note,
    trivial,
    warm_on_tiny,
    waypoint_result,
)
from navlab.planners.registry import PlannerSpec, register
from navlab.planners.sampling._defaults import DEFAULT_MAX_NODES as _DEFAULT_MAX_NODES
from navlab.planners.sampling.rrt import POSE_OPTIONS, rewire_gamma, steering_choice
from navlab.planners.timing import Stopwatch

__all__ = ["CONNECTIONS", "PRMRoadmap", "prm"]

#: The neighbour rules.
CONNECTIONS = ("knn", "radius", "star")
#: Vertices in a new roadmap, and the most a query may grow it to by default.
DEFAULT_NODES = 500
DEFAULT_MAX_NODES = _DEFAULT_MAX_NODES


class PRMRoadmap:
    """A probabilistic roadmap of one map, reusable for many queries.

    Parameters
    ----------
    space : GridMap or CSpace
        The C-space (a map whose blocked cells are the obstacles, or a
        :class:`~navlab.cspace.CSpace` for a round robot).
    seed : int
        Seed of the roadmap's random samples.
    connection : {"knn", "radius", "star"}
        Neighbour rule (see the module notes).
    k : int
        Neighbours for ``knn``.
    connect_radius : float, optional
        Radius (cells) for ``radius``; default a tenth of the map's diagonal.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> occ = np.zeros((30, 40), bool); occ[5:25, 20] = True
    >>> rm = PRMRoadmap(GridMap.from_occupancy(occ), seed=2).grow(300)
    >>> a = rm.query((2, 15), (37, 15)); b = rm.query((2, 2), (37, 27))
    >>> a is not None and b is not None, rm.n
    (True, 300)
    """

    def __init__(self, space: Any, *, seed: int = 0, connection: str = "star", k: int = 10,
                 connect_radius: float | None = None):
        from navlab.cspace.validity import ValidityChecker
        from navlab.planners.sampling.nn import GrowingNeighbors

        self.checker = ValidityChecker(space)
        self.seed = check_seed(seed)
        self.connection = check_choice("connection", connection, CONNECTIONS)
        self.k = check_int("k", k)
        grid = self.checker.grid
        diag = math.hypot(grid.width, grid.height)
        self.connect_radius = (0.1 * diag if connect_radius is None
                               else check_number("connect_radius", connect_radius))
        self.gamma = rewire_gamma(self.checker.free_area)
        self.rng = np.random.default_rng(self.seed)
        self.nn = GrowingNeighbors()
        self._edges: list[tuple[int, int]] = []
        self._graph: Any = None
        self.samples = 0
        self.lock = threading.Lock()

    @property
    def n(self) -> int:
        """Vertices in the roadmap."""
        return self.nn.n

    @property
    def nodes(self) -> NDArray[np.float64]:
        """The vertices, shape (n, 2)."""
        return self.nn.points[: self.nn.n]

    def _neighbours(self, p: NDArray[np.float64], n_after: int) -> NDArray[np.int64]:
        if self.nn.n == 0:
            return np.zeros(0, np.int64)
        if self.connection == "knn":
            return self.nn.knearest(p, self.k)
        if self.connection == "radius":
            r = self.connect_radius
        else:
            r = self.gamma * math.sqrt(math.log(max(n_after, 2)) / max(n_after, 2))
        return self.nn.within(p, r)

    def grow(self, count: int, term: Termination | None = None) -> PRMRoadmap:
        """Add ``count`` vertices (fewer if ``term`` stops it), each joined to its neighbours."""
        pts = self.checker.sample_free(self.rng, int(count))
        for i in range(len(pts)):
            if term is not None and term.stop(0) is not None:
                break
            p = pts[i]
            self.samples += 1
            nb = self._neighbours(p, self.nn.n + 1)
            j = self.nn.add(p)
            if len(nb):
                free = self.checker.segments_valid(np.broadcast_to(p, (len(nb), 2)),
                                                   self.nn.points[nb])
                self._edges.extend((int(a), j) for a in nb[free])
        self._graph = None
        return self

    def graph(self) -> Any:
        """The roadmap as a :class:`~navlab.planners.roadmap.graph.RoadmapGraph`."""
        if self._graph is None:
            from navlab.planners.roadmap.graph import RoadmapGraph

            e = np.asarray(self._edges, dtype=np.int64).reshape(-1, 2)
            nodes = self.nodes.copy()
            w = self.checker.segment_costs(nodes[e[:, 0]], nodes[e[:, 1]]) if len(e) \
                else np.zeros(0)
            self._graph = RoadmapGraph(nodes, e, w)
        return self._graph

    def _links(self, p: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        nb = self._neighbours(p, self.nn.n)
        if len(nb) == 0:
            nb = self.nn.knearest(p, self.k)
        if len(nb) == 0:
            return nb, np.zeros(0)
        free = self.checker.segments_valid(np.broadcast_to(p, (len(nb), 2)),
                                           self.nn.points[nb])
        idx = nb[free]
        return idx, self.checker.segment_costs(np.broadcast_to(p, (len(idx), 2)),
                                               self.nn.points[idx])

    def query(self, start: ArrayLike, goal: ArrayLike
              ) -> tuple[NDArray[np.float64], float, int] | None:
        """The cheapest roadmap path from ``start`` to ``goal`` (points), or ``None``.

        Returns ``(points, cost, expanded)``; start and goal are joined to the roadmap
        vertices they see among their neighbours, and to each other when in sight.
        """
        s = np.asarray(start, dtype=np.float64).reshape(2)
        t = np.asarray(goal, dtype=np.float64).reshape(2)
        direct = None
        if self.checker.segment_valid(s, t):
            direct = self.checker.segment_cost(s, t)
        g = self.graph()
        return g.search(s, t, self._links(s), self._links(t), direct=direct)

    def picture(self) -> Roadmap:
        """The roadmap for pictures."""
        return self.graph().picture()


def _roadmap_for(problem: Problem, seed: int, connection: str, k: int,
                 connect_radius: float | None) -> tuple[PRMRoadmap, bool]:
    key = ("prm", seed, connection, k, connect_radius)
    cache = problem.grid._cache
    rm = cache.get(key)
    if rm is not None:
        return rm, True
    rm = cache.setdefault(key, PRMRoadmap(problem.grid, seed=seed, connection=connection,
                                          k=k, connect_radius=connect_radius))
    return rm, False


def prm(problem: Problem, *, budget: Budget | None = None, record: bool = False,
        seed: int = 0, connection: str = "star", k: int = 10,
        connect_radius: float | None = None, nodes: int = DEFAULT_NODES,
        iterations: int | None = None, steering: str = "straight", footprint: Any = None,
        min_turn_radius: Any = None, start_heading: Any = None, goal_heading: Any = None,
        start_pose: Any = None, goal_pose: Any = None, check_step: Any = None) -> PlanResult:
    """PRM on the map's kept roadmap (built with ``nodes`` vertices, grown as needed).

    ``iterations`` caps the roadmap's vertices for this query (default 32000, or no cap
    but the time limit when there is one). ``steering`` ``dubins`` or ``reeds-shepp``:
    a roadmap of poses (see the module notes).

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, Problem
    >>> occ = np.zeros((20, 30), bool); occ[3:17, 15] = True
    >>> r = prm(Problem(GridMap.from_occupancy(occ), (2, 10), (27, 10)), seed=4)
    >>> r.found, r.stats["roadmap_nodes"] >= 500
    (True, True)
    """
    algorithm = "prm"
    pose = {"footprint": footprint, "min_turn_radius": min_turn_radius,
            "start_heading": start_heading, "goal_heading": goal_heading,
            "start_pose": start_pose, "goal_pose": goal_pose, "check_step": check_step}
    steering, ignored = steering_choice(algorithm, steering, pose)
    if steering != "straight":
        from navlab.planners.pose.sampling import prm_se2

        return prm_se2(problem, steering=steering, budget=budget, record=record, seed=seed,
                       connection=connection, k=k, connect_radius=connect_radius,
                       nodes=nodes, iterations=iterations, **pose)
    t0 = Stopwatch()
    warm_on_tiny("prm", prm, nodes=30)  # the kernels, once per process (one-time work)
    checker = checker_for(problem)
    notes = moves_note(problem, algorithm) + ignored
    seed = check_seed(seed)
    connection = check_choice("connection", connection, CONNECTIONS)
    k = check_int("k", k)
    nodes = check_int("nodes", nodes)
    timed = budget is not None and budget.time_limit is not None
    cap = (2**62 if timed else DEFAULT_MAX_NODES) if iterations is None \
        else check_int("iterations", iterations)
    if connect_radius is not None:
        connect_radius = check_number("connect_radius", connect_radius)
    options = {"seed": seed, "connection": connection, "k": k,
               "connect_radius": connect_radius, "nodes": nodes, "iterations": iterations}
    if checker.cost is not None:
        notes += ("the roadmap's edges cost the line integral of the cell costs",)
    same = trivial(algorithm, problem, t0, options, notes)
    if same is not None:
        return same
    if not checker.connected(problem.start, problem.goal):
        return waypoint_result(algorithm, problem, checker, PlanStatus.NO_PATH, None, t0=t0,
                               options=options, notes=notes,
                               stats={"samples": 0, "collision_checks": 0,
                                      "time_to_first_ms": None})
    rm, reused = _roadmap_for(problem, seed, connection, k, connect_radius)
    term = Termination(cap, budget)
    with rm.lock:
        checks0 = rm.checker.checks
        samples0 = rm.samples
        built = 0
        if rm.n < nodes:
            built = min(nodes, cap) - rm.n
            rm.grow(max(built, 0), term)
        found = rm.query(problem.start, problem.goal)
        while found is None and rm.n < cap:
            why = term.stop(0)
            if why is not None:
                break
            rm.grow(min(rm.n, cap - rm.n), term)
            found = rm.query(problem.start, problem.goal)
        status: PlanStatus
        if found is not None:
            status = PlanStatus.FOUND
        else:
            status = term.stop(0) or PlanStatus.ITERATION_LIMIT
        grown = rm.samples - samples0
        checks = rm.checker.checks - checks0
        n_nodes, n_edges = rm.n, len(rm._edges)
        picture = rm.picture() if record else None
    if not reused:
        notes += (f"roadmap built: {n_nodes} vertices, {n_edges} edges",)
    elif grown:
        notes += (f"roadmap reused and grown by {grown} vertices to {n_nodes}",)
    else:
        notes += (f"roadmap reused: {n_nodes} vertices, {n_edges} edges",)
    elapsed = t0.elapsed_ms()
    return waypoint_result(
        algorithm, problem, checker, status, None if found is None else found[0], t0=t0,
        options=options, notes=notes, expanded=0 if found is None else found[2],
        generated=n_nodes, cost=None if found is None else found[1],
        stats={"samples": grown, "collision_checks": checks, "roadmap_nodes": n_nodes,
               "roadmap_edges": n_edges,
               "time_to_first_ms": elapsed if found is not None else None},
        roadmap=picture,
    )


register(PlannerSpec(
    name="prm", func=prm, family="sampling", complete=False, continuous=True, seeded=True,
    summary="PRM: probabilistic roadmap (k-nearest, radius or PRM*), kept per map",
    optimality="asymptotically with connection=star (PRM*), by the roadmap's edge costs",
    is_optimal=lambda p, o: False,
    options={"seed": 0, "connection": "star", "k": 10, "connect_radius": None,
             "nodes": DEFAULT_NODES, "iterations": None, "steering": "straight",
             **POSE_OPTIONS},
))
