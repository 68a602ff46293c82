"""Tables of planner results, for terminals and Markdown files."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from navlab.core.result import PlanResult

__all__ = ["comparison_table", "format_table", "guarantee_text", "outcome_text", "print_table"]

COLUMNS = ("algorithm", "family", "status", "cost", "steps", "length", "expanded",
           "generated", "frontier", "samples", "checks", "first ms", "time ms", "optimal")


def _num(v: float, digits: int = 3) -> str:
    if not math.isfinite(v):
        return "-"
    return f"{v:.{digits}f}"


def comparison_table(results: Sequence[PlanResult]) -> tuple[list[str], list[list[str]]]:
    """Headers and rows (strings) comparing results on one problem, of any family.

    ``family`` is the planner's registry family (graph, any-angle, sampling, roadmap,
    field); ``steps`` counts moves or segments; ``samples``, ``checks`` (collision
    checks) and ``first ms`` (time to the first path) are the sampling planners' own
    measures (``-`` where a planner has none). ``optimal`` says whether *this* path is
    a least-cost one (the planner guarantees it under these options and found a
    path): ``yes`` or ``no``, and ``-`` when there is no path (none exists, or the
    search stopped at its budget).

    Examples
    --------
    >>> from navlab.core.result import PlanResult, PlanStatus
    >>> head, rows = comparison_table([PlanResult("bfs", PlanStatus.NO_PATH, (0, 0), (1, 1))])
    >>> rows[0][:4]
    ['bfs', 'graph', 'no_path', '-']
    """
    from navlab.planners import registry

    def family(name: str) -> str:
        try:
            return registry.get(name).family
        except ValueError:
            return "-"

    rows = []
    for r in results:
        st = r.stats or {}
        first = st.get("time_to_first_ms")
        rows.append([
            r.algorithm,
            family(r.algorithm),
            r.status.value,
            _num(r.cost),
            str(r.steps) if r.found else "-",
            _num(r.length),
            str(r.expanded),
            str(r.generated),
            str(r.max_frontier),
            str(st["samples"]) if "samples" in st else "-",
            str(st["collision_checks"]) if "collision_checks" in st else "-",
            _num(first) if first is not None else "-",
            _num(r.time_ms),
            ("yes" if r.optimal else "no") if r.found else "-",
        ])
    return list(COLUMNS), rows


def _spec(name: str) -> Any:
    from navlab.planners import registry

    try:
        return registry.get(name)
    except ValueError:
        return None


def guarantee_text(result: PlanResult) -> str:
    """What the planner guarantees about the cost, under the options of this query.

    Examples
    --------
    >>> from navlab.core.result import PlanResult, PlanStatus
    >>> guarantee_text(PlanResult("astar", PlanStatus.EXPANSION_LIMIT, (0, 0), (1, 1),
    ...                           optimal=True))
    'a least-cost path under these options, when it finishes (astar: optimal with an admissible heuristic and weight 1)'
    >>> guarantee_text(PlanResult("greedy", PlanStatus.FOUND, (0, 0), (1, 1)))
    'none on the cost (greedy: never optimal)'
    """  # noqa: E501
    spec = _spec(result.algorithm)
    when = ""
    if spec is not None:
        opt = spec.optimality
        when = (f" ({result.algorithm}: never optimal{opt[5:]})" if opt.startswith("never")
                else f" ({result.algorithm}: optimal {opt})")
    if result.optimal:
        return "a least-cost path under these options, when it finishes" + when
    if spec is not None and not spec.optimality.startswith("never"):
        return "none on the cost under these options" + when
    return "none on the cost" + when


_STOPPED = {
    "expansion_limit": "its expansion limit",
    "time_limit": "its time limit",
    "iteration_limit": "its iterations",
    "cancelled": "a cancel request",
}


def outcome_text(result: PlanResult) -> str:
    """What this result is: a least-cost path, a path, a proof of none, or no answer.

    Examples
    --------
    >>> from navlab.core.result import PlanResult, PlanStatus
    >>> outcome_text(PlanResult("astar", PlanStatus.EXPANSION_LIMIT, (0, 0), (1, 1),
    ...                         optimal=True))
    'no answer: the search stopped at its expansion limit after 0 expansions, before reaching the goal; whether a path exists is not known'
    """  # noqa: E501
    st = result.status
    if result.found:
        if result.optimal:
            return f"a least-cost path (cost {_num(result.cost, 6)})"
        return "a path, not proven least-cost"
    if st.value == "no_path":
        return "no path exists: the search exhausted every place reachable from the start"
    if st.value == "local_minimum":
        at = (result.stats or {}).get("stall_at")
        where = f" at {at[0]:g},{at[1]:g}" if at is not None else ""
        return (f"no answer: the descent stalled in a local minimum{where}; not a proof "
                "that no path exists")
    if st.budget_reached:
        n = result.expanded
        return (f"no answer: the search stopped at {_STOPPED.get(st.value, 'its budget')} "
                f"after {n} expansion{'' if n == 1 else 's'}, before reaching the goal; "
                "whether a path exists is not known")
    return st.value.replace("_", " ")


def format_table(headers: Sequence[str], rows: Sequence[Sequence[Any]], *,
                 markdown: bool = False) -> str:
    """Align a table as text (numbers right-aligned), or as a Markdown table.

    Examples
    --------
    >>> print(format_table(["a", "n"], [["x", "1"], ["yy", "10"]]))
    a    n
    --  --
    x    1
    yy  10
    """
    cells = [[str(c) for c in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]

    def numeric(i: int) -> bool:
        vals = [r[i] for r in cells if r[i] not in ("-", "")]
        return bool(vals) and all(_is_number(v) for v in vals)

    right = [numeric(i) for i in range(len(headers))]

    def line(values: Sequence[str]) -> str:
        out = [v.rjust(w) if rt else v.ljust(w) for v, w, rt in zip(values, widths, right,
                                                                      strict=True)]
        if markdown:
            return "| " + " | ".join(out) + " |"
        return "  ".join(out).rstrip()

    if markdown:
        rule = "|" + "|".join(("-" * (w + 1) + ":") if rt else ("-" * (w + 2))
                              for w, rt in zip(widths, right, strict=True)) + "|"
    else:
        rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(list(headers)), rule] + [line(r) for r in cells])


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def print_table(table: tuple[Sequence[str], Sequence[Sequence[Any]]], *, title: str = "",
                echo: Any = print) -> None:
    """Print a ``(headers, rows)`` table with an optional title line."""
    if title:
        echo(title)
    echo(format_table(*table))
