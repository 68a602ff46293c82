"""Search budgets: a bound on expansions, wall time, or a cancel flag.

Compiled search kernels run in chunks of expansions; between chunks the driver asks
the budget whether to go on. That keeps the inner loop free of Python calls while a
caller can still stop a long search from another thread.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from navlab.core.errors import InvalidOption
from navlab.core.result import PlanStatus

__all__ = ["Budget"]


@dataclass(frozen=True)
class Budget:
    """Limits on one search.

    Parameters
    ----------
    max_expansions : int, optional
        Stop after this many expansions.
    time_limit : float, optional
        Stop after this many seconds of wall time (checked every few thousand
        expansions, so it may overrun by about a millisecond).
    cancel : callable, optional
        Called between chunks; the search stops when it returns ``True``
        (``threading.Event().is_set`` fits).

    Examples
    --------
    >>> Budget(max_expansions=1000).max_expansions
    1000
    >>> Budget(time_limit=-1)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: time_limit must be a positive number of seconds, got -1
    """

    max_expansions: int | None = None
    time_limit: float | None = None
    cancel: Callable[[], bool] | None = None

    def __post_init__(self) -> None:
        if self.max_expansions is not None and (
            isinstance(self.max_expansions, bool) or int(self.max_expansions) < 0
        ):
            raise InvalidOption(
                f"max_expansions must be a non-negative integer, got {self.max_expansions}"
            )
        if self.time_limit is not None and not (
            math.isfinite(self.time_limit) and self.time_limit > 0
        ):
            raise InvalidOption(
                f"time_limit must be a positive number of seconds, got {self.time_limit}"
            )

    def start(self) -> _BudgetClock:
        """Start the clock for one search."""
        return _BudgetClock(self)


class _BudgetClock:
    """A running budget: how many expansions the next chunk may take, and why to stop."""

    CHUNK = 1 << 15

    def __init__(self, budget: Budget):
        self.budget = budget
        self.t0 = time.perf_counter()

    def elapsed_ms(self) -> float:
        return (time.perf_counter() - self.t0) * 1e3

    def next_chunk(self, expanded: int) -> tuple[int, PlanStatus | None]:
        """How many more expansions may run now, or the status that stops the search."""
        b = self.budget
        if b.cancel is not None and b.cancel():
            return 0, PlanStatus.CANCELLED
        if b.time_limit is not None and time.perf_counter() - self.t0 >= b.time_limit:
            return 0, PlanStatus.TIME_LIMIT
        limit = self.CHUNK if (b.time_limit is not None or b.cancel is not None) else 1 << 62
        if b.max_expansions is not None:
            left = int(b.max_expansions) - expanded
            if left <= 0:
                return 0, PlanStatus.EXPANSION_LIMIT
            limit = min(limit, left)
        return limit, None
