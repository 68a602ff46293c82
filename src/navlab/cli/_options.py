"""Options and helpers that several commands share, in a module of their own.

The commands' modules (``app``, ``robot``, ``replan``, ``policy``, ``simulate``, ...) all
import from here and none imports another's, so there are no import cycles.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from navlab.core.errors import EXIT_BUDGET, EXIT_NO_PATH, EXIT_OK, InvalidOption
from navlab.core.result import PlanResult

__all__ = [
    "VIEW_NAMES",
    "check_plot_path",
    "echo",
    "fmt",
    "load_map_argument",
    "map_dict",
    "move_options",
    "parse_cell",
    "print_result",
    "status_code",
    "view_option",
    "with_move_options",
]

#: the views of :data:`navlab.viz.view.VIEWS`, named here so that the command line does
#: not import matplotlib (via navlab.viz) before it draws; a test checks that they agree
VIEW_NAMES = ("known", "full", "path")


def view_option() -> Any:
    """``--view known|full|path``: what a picture frames (every command that draws one)."""
    return click.option(
        "--view", type=click.Choice(list(VIEW_NAMES)), default="known", show_default=True,
        help="What the picture frames: the known region of the map (free and occupied "
        "cells; all of a map without unknown cells) with the start, goal and path, the "
        "path alone, or the whole map; always with a margin.")


def move_options() -> list[Any]:
    """The move model's options, as every command that searches a grid takes them.

    ``--connectivity``, ``--diagonal-cost``, ``--corner-cutting`` (decorators, in order).
    """
    return [
        click.option("--connectivity", type=int, default=8, show_default=True,
                     help="4 or 8 neighbours."),
        click.option("--diagonal-cost", type=float, default=math.sqrt(2.0),
                     help="Cost of a diagonal step (default sqrt 2; 1 = textbook grids)."),
        click.option("--corner-cutting/--no-corner-cutting", default=False,
                     help="Allow diagonal moves past obstacle corners (default: no, "
                     "the MovingAI rule)."),
    ]


def with_move_options(f: Any) -> Any:
    """Decorate a command with :func:`move_options`."""
    for opt in reversed(move_options()):
        f = opt(f)
    return f


def parse_cell(text: str, flag: str) -> tuple[int, int]:
    """Parse ``"X,Y"`` into a cell; a one-line error names the flag and the value.

    Examples
    --------
    >>> parse_cell("3, 4", "--start")
    (3, 4)
    >>> parse_cell("3", "--start")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --start: expected X,Y (two integers), got '3'
    """
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (int(parts[0]), int(parts[1]))
    except ValueError:
        raise InvalidOption(f"{flag}: expected X,Y (two integers), got {text!r}") from None


def load_map_argument(path: Path, unknown: str) -> Any:
    """The MAP argument: a file (any format navlab reads) or ``builtin:NAME``."""
    from navlab.io import load_map

    if str(path).startswith("builtin:"):  # e.g. builtin:arena, the robot room
        from navlab.io.builtin import builtin_map

        return builtin_map(str(path)[len("builtin:"):])
    return load_map(path, unknown=unknown)


def echo(text: str = "") -> None:
    """One line on stdout."""
    click.echo(text)


def map_dict(grid: Any, path: Path) -> dict[str, Any]:
    """The ``map`` object of a command's JSON."""
    return {"file": str(path), "name": grid.name, "width": grid.width, "height": grid.height}


def check_plot_path(path: Path) -> None:
    """A picture file name with a suffix matplotlib writes."""
    if path.suffix.lower() not in (".png", ".svg", ".pdf", ".jpg", ".jpeg"):
        raise InvalidOption(f"--plot {path}: use a .png (or .svg/.pdf/.jpg) file name")


def status_code(results: list[PlanResult]) -> int:
    """The exit code of a command that planned: 0 found, 3 budget, 1 no path."""
    if any(r.found for r in results):
        return EXIT_OK
    if any(r.status.budget_reached for r in results):
        return EXIT_BUDGET
    return EXIT_NO_PATH


def fmt(v: float, digits: int = 4) -> str:
    """A number for a table: ``-`` for infinity, no trailing zeros."""
    return "-" if not math.isfinite(v) else f"{v:.{digits}f}".rstrip("0").rstrip(".")


def print_result(r: PlanResult, grid: Any) -> None:
    """``navlab plan``'s text report of one result."""
    head = f"{r.algorithm}: {r.status.value}"
    echo(head)
    if r.found:
        echo(f"  cost      {fmt(r.cost, 6)}")
        length = fmt(r.length, 6)
        if grid.resolution is not None:
            length += f" cells = {fmt(r.length * grid.resolution, 4)} m"
        echo(f"  length    {length}")
        echo(f"  steps     {r.steps}")
    echo(f"  expanded  {r.expanded}")
    echo(f"  generated {r.generated}")
    echo(f"  frontier  {r.max_frontier} (peak)")
    st = r.stats or {}
    if "samples" in st:
        echo(f"  samples   {st['samples']}")
    if "collision_checks" in st:
        echo(f"  checks    {st['collision_checks']} (collision)")
    if st.get("time_to_first_ms") is not None:
        echo(f"  first     {fmt(st['time_to_first_ms'], 3)} ms (time to the first path)")
    echo(f"  time      {fmt(r.time_ms, 3)} ms")
    from navlab.bench.tables import guarantee_text, outcome_text

    echo(f"  guarantee {guarantee_text(r)}")
    echo(f"  result    {outcome_text(r)}")
    for note in r.notes:
        echo(f"  note: {note}")
    if r.found:
        if r.path_is_cells:
            cells = " ".join(f"{x},{y}" for x, y in r.path.tolist())
        else:
            cells = " ".join(f"{fmt(x)},{fmt(y)}" for x, y in r.path.tolist())
        echo(f"  path      {cells}")
