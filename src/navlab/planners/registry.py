"""The one list of planners.

Every planner registers a :class:`PlannerSpec` under its command-line name, with what
it declares: its family, whether it is complete, when it guarantees an optimal cost,
and which options it takes (with defaults). The command line, ``compare``, the tests
and the benchmarks all iterate over this registry, so a planner is tested and
compared the day it is registered.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from navlab.core.errors import UnknownAlgorithm
from navlab.core.problem import Problem
from navlab.core.result import PlanResult
from navlab.core.suggest import unknown_name

__all__ = ["BUILTIN", "PlannerFunc", "PlannerSpec", "get", "known_names", "names", "register",
           "specs"]


#: The one entry point every planner has:
#: ``func(problem, *, budget=None, record=False, **its_options) -> PlanResult``.
PlannerFunc = Callable[..., PlanResult]


@dataclass(frozen=True)
class PlannerSpec:
    """What a planner declares about itself.

    Attributes
    ----------
    name : str
        Registry and command-line name.
    func : callable
        ``func(problem, *, budget=None, record=False, **options) -> PlanResult``.
    summary : str
        One line for listings.
    family : str
        ``"graph"`` for the grid graph searches, ``"incremental"`` for LPA* and
        D* Lite, ``"any-angle"`` (Theta*), ``"sampling"`` (PRM, RRT family),
        ``"roadmap"`` (visibility graph, Voronoi), ``"field"`` (potential fields,
        navigation function), ``"pose"`` (the (x, y, theta) planners: Hybrid A*).
        Tests and tools that rely on grid-search behaviour
        (expansion order, expansion budgets, paths of grid moves) select
        ``family == "graph"``.
    complete : bool
        Finds a path whenever one exists (given an unlimited budget).
    optimality : str
        When the cost is guaranteed optimal, in words.
    is_optimal : callable
        ``is_optimal(problem, options) -> bool``, the same rule as code.
    options : mapping
        Option names the planner takes, with their defaults.
    requires : callable
        ``requires(problem) -> str | None``: why the planner cannot solve this kind
        of problem (``"needs uniform costs"``), or ``None`` when it can.
    continuous : bool
        The path is waypoints in continuous cell coordinates (float64, may be
        fractional) joined by straight segments, not a sequence of grid moves; the
        move model does not apply (segments are free under the closed-supercover rule).
    anytime : bool
        The planner keeps improving its path until its budget (``iterations`` or the
        time limit) runs out, and returns the best found.
    seeded : bool
        The planner is randomised: it takes ``seed`` (a non-negative integer; the same
        seed gives the same result) and reports ``samples``, ``collision_checks`` and
        ``time_to_first_ms`` in ``stats``.
    """

    name: str
    func: PlannerFunc
    summary: str
    family: str
    complete: bool
    optimality: str
    is_optimal: Callable[[Problem, Mapping[str, Any]], bool]
    options: Mapping[str, Any] = field(default_factory=dict)
    requires: Callable[[Problem], str | None] = field(default=lambda problem: None)
    continuous: bool = False
    anytime: bool = False
    seeded: bool = False

    def supports(self, problem: Problem) -> bool:
        """Whether the planner can solve ``problem`` (see ``requires``)."""
        return self.requires(problem) is None

    def __post_init__(self) -> None:
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))

    @property
    def claims_optimal(self) -> bool:
        """Whether the planner is optimal under at least some options (grid cost model).

        Waypoint planners (``continuous``) never claim it: whatever they guarantee in
        the plane (the visibility graph's Euclidean optimum, RRT*'s asymptotic one) is
        not the grid optimum that tools verify.
        """
        return self.optimality != "never" and not self.continuous


_REGISTRY: dict[str, PlannerSpec] = {}


def register(spec: PlannerSpec) -> PlannerSpec:
    """Add a planner; its name must be new."""
    if spec.name in _REGISTRY:
        raise ValueError(f"planner {spec.name!r} is already registered")
    _REGISTRY[spec.name] = spec
    _ORDER_CACHE.clear()
    return spec


#: The built-in planners: each module and the names it registers, in the order of
#: listings and comparison tables. The names are written here as well, so that
#: ``get("astar")`` imports one module (and its kernels), not all twelve, and a
#: misspelt name is refused before any kernel is loaded; a test checks that every
#: module registers exactly the names listed for it.
BUILTIN: dict[str, tuple[str, ...]] = {
    "navlab.planners.graph.uninformed": ("bfs", "dfs"),
    "navlab.planners.graph.best_first": ("dijkstra", "greedy", "astar"),
    "navlab.planners.graph.bidirectional": ("bidirectional",),
    "navlab.planners.graph.jps": ("jps",),
    "navlab.planners.incremental.lpa": ("lpastar",),
    "navlab.planners.incremental.dstar_lite": ("dstar-lite",),
    "navlab.planners.anyangle.theta": ("theta-star", "lazy-theta-star"),
    "navlab.planners.sampling.prm": ("prm",),
    "navlab.planners.sampling.rrt": ("rrt", "rrt-connect", "rrt-star", "informed-rrt-star"),
    "navlab.planners.roadmap.visibility": ("visibility-graph",),
    "navlab.planners.roadmap.voronoi": ("voronoi",),
    "navlab.planners.fields.potential": ("potential-field", "navigation-function"),
    "navlab.planners.pose.hybrid_astar": ("hybrid-astar",),
    "navlab.planners.pose.lattice": ("lattice",),
}
_BUILTIN = tuple(BUILTIN)
_MODULE_OF = {name: module for module, names in BUILTIN.items() for name in names}


_LOADED: list[bool] = []
_ORDER_CACHE: list[PlannerSpec] = []


def _load_builtin() -> None:
    # Importing a planner module registers its planners. Once per process.
    if _LOADED:
        return
    for module in _BUILTIN:
        importlib.import_module(module)
    _LOADED.append(True)


def known_names() -> list[str]:
    """Every planner name, built-in or registered so far, without importing a planner.

    What the command line checks a typed name against before it loads any kernel.

    Examples
    --------
    >>> known_names()[:3]
    ['bfs', 'dfs', 'dijkstra']
    """
    return list(_MODULE_OF) + [n for n in _REGISTRY if n not in _MODULE_OF]


def _ordered() -> list[PlannerSpec]:
    """Built-in planners in the order of ``_BUILTIN``, then the others as registered.

    The order does not depend on which module happened to be imported first.
    """
    if not _ORDER_CACHE:
        rank = {m: i for i, m in enumerate(_BUILTIN)}
        pos = {name: i for i, name in enumerate(_REGISTRY)}
        _ORDER_CACHE.extend(sorted(
            _REGISTRY.values(),
            key=lambda s: (rank.get(s.func.__module__, len(rank)), pos[s.name])))
    return list(_ORDER_CACHE)


def get(name: str) -> PlannerSpec:
    """The spec registered as ``name``; :class:`UnknownAlgorithm` otherwise.

    The error lists the registered names and suggests the closest ones
    (:func:`navlab.core.suggest.did_you_mean`).

    Examples
    --------
    >>> get("astar").options["heuristic"]
    'auto'
    >>> get("a-star")
    Traceback (most recent call last):
    ...
    navlab.core.errors.UnknownAlgorithm: unknown algorithm 'a-star'; choose one of bfs, dfs, ...
    >>> get("dijsktra")
    Traceback (most recent call last):
    ...
    navlab.core.errors.UnknownAlgorithm: unknown algorithm 'dijsktra'; ...; did you mean 'dijkstra'?
    """
    try:
        if name not in _REGISTRY and name in _MODULE_OF:
            importlib.import_module(_MODULE_OF[name])  # this planner's module only
        return _REGISTRY[name]
    except (KeyError, TypeError):  # TypeError: not even hashable (a list, say)
        raise UnknownAlgorithm(unknown_name("algorithm", name, known_names())) from None


def names() -> list[str]:
    """Registered planner names, in registration order.

    Examples
    --------
    >>> names()[:6]
    ['bfs', 'dfs', 'dijkstra', 'greedy', 'astar', 'bidirectional']
    """
    _load_builtin()
    return [s.name for s in _ordered()]


def specs() -> Iterator[PlannerSpec]:
    """All registered specs, in registration order."""
    _load_builtin()
    return iter(_ordered())
