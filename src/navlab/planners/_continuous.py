"""What the any-angle, sampling, roadmap and field planners share.

Option checks (so that a bad value is an :class:`~navlab.core.errors.InvalidOption`,
exit 2, naming the option and the value), the termination condition of the anytime
planners (OMPL's ``PlannerTerminationCondition``: iterations, wall time or a cancel
flag, whichever comes first) and the construction of the common
:class:`~navlab.core.result.PlanResult` from waypoints.

This module imports nothing heavy: the planners import the validity checker
(:mod:`navlab.cspace.validity`, which brings scipy) when they first run, so listing
the registry stays fast.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.budget import Budget
from navlab.core.errors import InvalidOption
from navlab.core.problem import MoveModel, Problem
from navlab.core.result import PlanResult, PlanStatus, Roadmap
from navlab.planners.timing import Stopwatch, ensure, work_clock

if TYPE_CHECKING:  # pragma: no cover
    from navlab.cspace.validity import ValidityChecker

__all__ = [
    "Termination",
    "check_choice",
    "check_int",
    "check_number",
    "check_seed",
    "checker_for",
    "moves_note",
    "trivial",
    "warm_on_tiny",
    "waypoint_result",
]

_DEFAULT_MOVES = MoveModel()
_NO_POINTS = np.zeros((0, 2), dtype=np.float64)
_NO_POINTS.setflags(write=False)


def check_seed(seed: Any) -> int:
    """A seed: a non-negative integer (``True``/``False`` and ``1.5`` are not).

    Examples
    --------
    >>> check_seed(7), check_seed(np.int64(3))
    (7, 3)
    >>> check_seed("x")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: seed must be a non-negative integer, got 'x'
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InvalidOption(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def check_int(name: str, value: Any, low: int = 1) -> int:
    """An integer option ``>= low``.

    Examples
    --------
    >>> check_int("iterations", 0)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: iterations must be an integer >= 1, got 0
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise InvalidOption(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def check_number(name: str, value: Any, *, low: float = 0.0, strict: bool = True,
                 high: float = math.inf) -> float:
    """A finite number ``> low`` (``>= low`` when not ``strict``) and ``<= high``.

    Examples
    --------
    >>> check_number("step", 2)
    2.0
    >>> check_number("goal_bias", 1.5, strict=False, high=1.0)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: goal_bias must be a number >= 0 and <= 1, got 1.5
    """
    ok = not isinstance(value, bool) and isinstance(value, int | float | np.number)
    v = float(value) if ok else math.nan
    if not (ok and math.isfinite(v) and (v > low if strict else v >= low) and v <= high):
        rng = f"{'>' if strict else '>='} {low:g}" + (
            f" and <= {high:g}" if math.isfinite(high) else "")
        raise InvalidOption(f"{name} must be a number {rng}, got {value!r}")
    return v


def check_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """One of ``choices``.

    Examples
    --------
    >>> check_choice("connection", "knn", ("knn", "radius", "star"))
    'knn'
    >>> check_choice("connection", "all", ("knn", "radius", "star"))
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: unknown connection 'all'; choose one of knn, radius, star
    """
    if value not in choices:
        raise InvalidOption(f"unknown {name} {value!r}; choose one of {', '.join(choices)}")
    return str(value)


def moves_note(problem: Problem, algorithm: str) -> tuple[str, ...]:
    """A note when the query names a move model, which waypoint planners do not use."""
    if problem.moves == _DEFAULT_MOVES:
        return ()
    return (f"{algorithm} plans straight segments (free under the closed-supercover rule); "
            f"the move model ({problem.moves.describe()}) does not apply",)


def checker_for(problem: Problem) -> ValidityChecker:
    """The validity checker of the problem's map (its blocked cells are the C-space)."""
    from navlab.cspace.validity import ValidityChecker

    return ValidityChecker(problem.grid)


class Termination:
    """When an anytime planner stops: ``iterations``, the budget's time or its cancel flag.

    The budget's ``max_expansions`` also bounds the iterations (an iteration is one
    sample drawn), so one budget serves every planner. :meth:`elapsed_ms` (the
    sampling planners' ``time_to_first_ms`` and ``cost_history``) leaves one-time work
    out, as ``time_ms`` does; the time limit is wall time.
    """

    __slots__ = ("cancel", "deadline", "iterations", "t0", "w0")

    def __init__(self, iterations: int, budget: Budget | None):
        self.t0 = time.perf_counter()
        self.w0 = work_clock()
        self.iterations = iterations
        self.deadline = math.inf
        self.cancel = None
        if budget is not None:
            if budget.max_expansions is not None:
                self.iterations = min(self.iterations, int(budget.max_expansions))
            if budget.time_limit is not None:
                self.deadline = self.t0 + float(budget.time_limit)
            self.cancel = budget.cancel

    def stop(self, iteration: int) -> PlanStatus | None:
        """The status to stop with before ``iteration`` (0-based), or ``None`` to go on."""
        if iteration >= self.iterations:
            return PlanStatus.ITERATION_LIMIT
        if self.deadline != math.inf and time.perf_counter() >= self.deadline:
            return PlanStatus.TIME_LIMIT
        if self.cancel is not None and self.cancel():
            return PlanStatus.CANCELLED
        return None

    def elapsed_ms(self) -> float:
        """Milliseconds of work since the planner started (one-time work left out)."""
        return (work_clock() - self.w0) * 1e3


def waypoint_result(
    algorithm: str,
    problem: Problem,
    checker: ValidityChecker | None,
    status: PlanStatus,
    points: ArrayLike | None,
    *,
    t0: Stopwatch,
    options: dict[str, Any],
    optimal: bool = False,
    notes: tuple[str, ...] = (),
    expanded: int = 0,
    generated: int = 0,
    max_frontier: int = 0,
    stats: dict[str, Any] | None = None,
    roadmap: Roadmap | None = None,
    cost: float | None = None,
    expansion_order: NDArray[np.int64] | None = None,
) -> PlanResult:
    """A :class:`PlanResult` whose path is float64 waypoints (continuous cell coordinates).

    ``cost`` defaults to the checker's path cost (length, or the line integral of the
    cell costs); ``length`` is the Euclidean length. The path is empty unless found.
    ``t0`` is the planner's :class:`~navlab.planners.timing.Stopwatch`, started when it
    was called: ``time_ms``, ``setup_ms`` and ``compiled`` are read off it here.
    """
    times = t0.fields()
    kw: dict[str, Any] = {"path": _NO_POINTS}
    if status is PlanStatus.FOUND and points is not None:
        path = np.array(points, dtype=np.float64).reshape(-1, 2)
        path.setflags(write=False)
        seg = np.hypot(*np.diff(path, axis=0).T) if len(path) > 1 else np.zeros(0)
        length = float(math.fsum(seg.tolist()))
        if cost is None:
            cost = checker.path_cost(path) if checker is not None else length
        kw.update(path=path, cost=float(cost), length=length)
    return PlanResult._build(
        algorithm=algorithm, status=status, start=problem.start, goal=problem.goal,
        expanded=int(expanded), generated=int(generated), max_frontier=int(max_frontier),
        options=options, optimal=optimal, notes=notes, stats=stats, roadmap=roadmap,
        expansion_order=expansion_order, **times, **kw,
    )


def trivial(algorithm: str, problem: Problem, t0: Stopwatch, options: dict[str, Any],
            notes: tuple[str, ...] = (), stats: dict[str, Any] | None = None
            ) -> PlanResult | None:
    """The answer when start equals goal (a one-point path of cost 0), else ``None``."""
    if problem.start != problem.goal:
        return None
    return waypoint_result(algorithm, problem, None, PlanStatus.FOUND, [problem.start],
                           t0=t0, options=options, notes=notes, stats=stats, cost=0.0)


def warm_on_tiny(name: str, planner: Any, **options: Any) -> float:
    """Warm kernel set ``name`` up once per process: ``planner`` on a tiny free map.

    :func:`navlab.planners.timing.ensure` with a 3x4 map from its corner ``(0, 0)`` to
    ``(3, 2)``: the validity checker (and scipy, which it imports) and the planner's
    kernels are loaded before the caller's first query, as one-time work. Returns the
    seconds it took (0.0 when warm already).
    """

    def warm() -> None:
        from navlab.core.grid import GridMap

        tiny = GridMap.from_occupancy(np.zeros((3, 4), dtype=bool))
        planner(Problem(tiny, (0, 0), (3, 2)), **options)

    return ensure(name, warm)
