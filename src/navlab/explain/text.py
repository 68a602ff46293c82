"""A traced search as text: one small table per step, then the path (``navlab explain``)."""

from __future__ import annotations

import math
from collections.abc import Callable

from navlab.explain.trace import Cell, Entry, Trace, _f_text

__all__ = ["format_trace"]


def _n(v: float) -> str:
    if not math.isfinite(v):
        return "inf"
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def _c(cell: Cell | None) -> str:
    return "-" if cell is None else f"{cell[0]},{cell[1]}"


def _table(rows: list[list[str]], indent: str = "  ") -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return [indent + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
            for r in rows]


def format_trace(trace: Trace, *, echo: Callable[[str], None] = print,
                 max_list: int = 12) -> None:
    """The trace as text: a header, then one small table per step, then the path.

    ``max_list`` caps how many OPEN and CLOSED entries each step lists (the rest
    are counted); 0 lists them all.
    """
    g = trace.grid
    name = g.name or "map"
    label = trace.algorithm
    if trace.algorithm == "astar" and trace.wh != 1:
        label = f"weighted A* (w = {trace.wh:g})"
    m = trace.moves
    echo(f"{label} on {name} ({g.width}x{g.height}), start {_c(trace.start)}, "
         f"goal {_c(trace.goal)}")
    echo(f"  moves: {m.describe()}")
    if trace.algorithm not in ("bfs", "dfs"):
        echo(f"  f = {_f_text(trace.wg, trace.wh)}, h = {trace.heuristic}")
    echo(f"  OPEN: {trace.queue}")
    for note in trace.notes:
        echo(f"  note: {note}")
    echo(f"  start: OPEN = [{_c(trace.start)}]")

    def lst(entries: list[Entry]) -> str:
        shown = entries if max_list <= 0 else entries[:max_list]
        key = "g" if trace.algorithm in ("bfs", "dfs") else "f"
        text = " ".join(f"{_c(e.cell)}({key}={_n(getattr(e, key))})" for e in shown)
        if len(shown) < len(entries):
            text += f" ... (+{len(entries) - len(shown)})"
        return text or "(empty)"

    informed = trace.algorithm not in ("bfs", "dfs")  # the others have no h, f = g
    for s in trace.steps:
        echo("")
        e = s.node
        goal = "  <- the goal: stop" if s.goal_reached else ""
        hf = f" h={_n(e.h)} f={_n(e.f)}" if informed else ""
        echo(f"step {s.index}: take {_c(e.cell)} from OPEN  g={_n(e.g)}{hf} "
             f"parent={_c(e.parent)}{goal}")
        rows = [["", "cell", "g", "h", "f", "parent"]]
        for x in s.generated:
            rows.append(["new", _c(x.cell), _n(x.g), _n(x.h), _n(x.f), _c(x.parent)])
        for u in s.updated:
            rows.append(["better" if u.g < u.old_g else "re-parent", _c(u.cell),
                         f"{_n(u.old_g)} -> {_n(u.g)}", _n(u.h),
                         f"{_n(u.old_f)} -> {_n(u.f)}",
                         f"{_c(u.old_parent)} -> {_c(u.parent)}"])
        if not informed:
            rows = [[r[0], r[1], r[2], r[5]] for r in rows]
        if len(rows) > 1:
            for line in _table(rows):
                echo(line)
        elif not s.goal_reached:
            echo("  no new or better neighbours")
        echo(f"  OPEN   ({len(s.open)}): {lst(s.open)}")
        closed = s.closed if max_list <= 0 else s.closed[-max_list:]
        more = "" if len(closed) == len(s.closed) else f"({len(s.closed) - len(closed)} earlier) "
        echo(f"  CLOSED ({len(s.closed)}): {more}{' '.join(_c(c) for c in closed)}")
    echo("")
    if not trace.complete:
        echo(f"(trace stopped after {len(trace.steps)} steps; navlab plan expands "
             f"{trace.result.expanded})")
    if trace.path is not None:
        if trace.complete:
            chain = " <- ".join(_c(c) for c in reversed(trace.path))
            echo(f"path traced back through the parents: {chain}")
        which = "start first" if trace.complete else "of the whole search, as navlab plan finds it"
        echo(f"path ({which}): {' '.join(_c(c) for c in trace.path)}")
        echo(f"cost {_n(float(trace.cost or 0.0))}, {len(trace.path) - 1} moves, "
             f"{trace.result.expanded} expansions")
    else:
        echo(f"no path: {trace.result.status.value} after {trace.result.expanded} expansions")
