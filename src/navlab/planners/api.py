"""``plan`` and ``compare``: the calls that the command line and the tools make."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.core.problem import Problem
from navlab.core.result import PlanResult
from navlab.planners import registry
from navlab.planners.options import split_options

__all__ = ["compare", "left_out", "plan", "plan_unbound"]

def plan(
    grid: GridMap,
    start: Sequence[int],
    goal: Sequence[int],
    algorithm: str = "astar",
    *,
    budget: Budget | None = None,
    max_expansions: int | None = None,
    time_limit: float | None = None,
    record: bool = False,
    **options: Any,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` on ``grid`` with a registered planner.

    Parameters
    ----------
    grid : GridMap
        The map.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row), 0-based from the top-left.
    algorithm : str
        A name from :func:`navlab.planners.registry.names`: ``bfs``, ``dfs``,
        ``dijkstra``, ``greedy``, ``astar``, ``bidirectional``.
    budget : Budget, optional
        Limits; or give ``max_expansions`` / ``time_limit`` (seconds) directly.
    record : bool
        Keep the expansion order (``result.expansion_order``) for pictures.
    **options
        The move model: ``connectivity`` (4 or 8, default 8), ``diagonal_cost``
        (default sqrt 2), ``corner_cutting`` (default False); and the planner's own
        options: ``heuristic`` (zero, manhattan, chebyshev, octile, euclidean;
        default octile) and ``weight`` (A* only, >= 1). An option that this planner
        does not take is ignored with a note in the result; an option that no
        planner takes is an error.

    Returns
    -------
    PlanResult
        ``found``, ``path``, ``cost``, ``expanded``, ... ; no path is a status, not an
        exception.

    Raises
    ------
    StartInvalid, GoalInvalid
        An endpoint outside the map or on an obstacle.
    UnknownAlgorithm, InvalidOption
        A bad name or option value.

    Notes
    -----
    Without a budget or ``record``, the query goes through a :class:`navlab.Planner`
    bound to the map and these options, kept on the map (which is immutable) from
    the first such call: the same answers as the planner's own function
    (:func:`plan_unbound`), at the cost of one :meth:`navlab.Planner.plan` call
    (tens of microseconds less per query than resolving the options and the planner
    again). Keep a :class:`navlab.Planner` yourself to skip even the look-up.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, plan
    >>> grid = GridMap.from_occupancy(np.zeros((4, 6), bool))
    >>> r = plan(grid, (0, 0), (5, 3))
    >>> r.found, round(r.cost, 4), len(r.path)
    (True, 6.2426, 6)
    >>> plan(grid, (0, 0), (5, 3), algorithm="bfs", connectivity=4).cost
    8.0
    """
    if budget is None and max_expansions is None and time_limit is None and not record:
        # the map's bound planner for these options (built on the first such call):
        # the same answers, without resolving the options and the planner every call
        bound = _bound_planner()(grid, algorithm, options, cached_only=True)
        if bound is not None and (bound._engine is not None or not bound._checked):
            return bound.plan(start, goal)
    return plan_unbound(grid, start, goal, algorithm, budget=budget,
                        max_expansions=max_expansions, time_limit=time_limit, record=record,
                        **options)


_BOUND: Any = None


def _bound_planner() -> Any:
    """:func:`navlab.planners.bound._bound`, imported on first use (it imports this module)."""
    global _BOUND
    if _BOUND is None:
        from navlab.planners.bound import _bound

        _BOUND = _bound
    return _BOUND


def plan_unbound(
    grid: GridMap,
    start: Sequence[int],
    goal: Sequence[int],
    algorithm: str = "astar",
    *,
    budget: Budget | None = None,
    max_expansions: int | None = None,
    time_limit: float | None = None,
    record: bool = False,
    **options: Any,
) -> PlanResult:
    """:func:`plan` through the planner's own function, every time (no bound planner).

    What :func:`plan` does with a budget or ``record``, and the reference that the
    compiled one-query and batch entries are tested against.
    """
    if budget is None and (max_expansions is not None or time_limit is not None):
        budget = Budget(max_expansions=max_expansions, time_limit=time_limit)
    elif max_expansions is not None or time_limit is not None:
        raise InvalidOption("give either budget or max_expansions/time_limit, not both")
    spec, moves, taken, notes = split_options(algorithm, dict(options), strict=True)
    problem = Problem(grid, start, goal, moves)  # type: ignore[arg-type]
    why = spec.requires(problem)
    if why is not None:
        raise InvalidOption(f"{algorithm} {why}")
    result = spec.func(problem, budget=budget, record=record, **taken)
    if notes:
        object.__setattr__(result, "notes", result.notes + notes)
    return result


def compare(
    grid: GridMap,
    start: Sequence[int],
    goal: Sequence[int],
    algorithms: Iterable[str] | None = None,
    *,
    budget: Budget | None = None,
    record: bool = False,
    **options: Any,
) -> list[PlanResult]:
    """Run several planners (default: every registered one) on the same problem.

    Options are shared; each planner takes those it declares and ignores the rest
    silently (``heuristic`` means nothing to BFS). With the default list, planners
    that cannot solve this kind of problem (JPS on a map with cell costs, say) are
    left out; naming one explicitly is an error.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap, compare
    >>> grid = GridMap.from_occupancy(np.zeros((5, 5), bool))
    >>> [(r.algorithm, round(r.cost, 3)) for r in compare(grid, (0, 0), (4, 4))][:3]
    [('bfs', 5.657), ('dfs', 24.0), ('dijkstra', 5.657)]
    """
    explicit = algorithms is not None
    names = list(algorithms) if algorithms is not None else registry.names()
    if not names:
        raise InvalidOption("no algorithms to compare")
    results = []
    for name in names:
        spec, moves, taken, _ = split_options(name, dict(options), strict=False)
        problem = Problem(grid, start, goal, moves)  # type: ignore[arg-type]
        if not explicit and not spec.supports(problem):
            continue
        results.append(spec.func(problem, budget=budget, record=record, **taken))
    return results


def left_out(
    grid: GridMap,
    start: Sequence[int],
    goal: Sequence[int],
    algorithms: Iterable[str] | None = None,
    **options: Any,
) -> list[tuple[str, str]]:
    """The planners :func:`compare` leaves out of its default list, each with why.

    Only the default list (``algorithms=None``) leaves planners out; a list given
    explicitly is run whole, so this returns ``[]`` for it.

    Examples
    --------
    >>> import numpy as np
    >>> from navlab import GridMap
    >>> grid = GridMap.from_occupancy(np.zeros((5, 5), bool))
    >>> [name for name, why in left_out(grid, (0, 0), (4, 4), corner_cutting=True)]
    ['jps']
    """
    if algorithms is not None:
        return []
    out = []
    for name in registry.names():
        spec, moves, _, _ = split_options(name, dict(options), strict=False)
        why = spec.requires(Problem(grid, start, goal, moves))  # type: ignore[arg-type]
        if why is not None:
            out.append((name, why))
    return out


def suboptimality(result: PlanResult, optimum: float) -> float:
    """``cost / optimum`` (1.0 is optimal; ``inf`` when not found; 1.0 for a zero optimum)."""
    if not result.found:
        return math.inf
    if optimum == 0:
        return 1.0 if result.cost == 0 else math.inf
    return result.cost / optimum
