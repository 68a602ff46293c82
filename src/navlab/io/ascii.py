r"""ASCII-art maps (``.txt``, ``.ascii``): one text line per map row.

Characters:

* free: ``.`` (dot), `` `` (space), ``0``, ``_``, and the markers ``S`` (start) and
  ``G`` (goal), which are free cells;
* blocked: ``#`` ``@`` ``X`` ``x`` ``1`` ``T`` ``O`` ``W``.

Conventions:

* Lines starting with ``;`` are comments, skipped anywhere. Error messages still give
  the file's real 1-based line numbers, and 1-based columns.
* Only the line ending (``\n`` or ``\r\n``) is stripped: a space is a free cell, so
  trailing spaces count.
* Empty lines before the first row and after the last are ignored; an empty line
  between rows is an error, as is a row whose width differs from the first row's.
* Cell ``(x, y)`` is character ``x`` of the ``y``-th row (comments and leading empty
  lines not counted), 0-based from the top-left.
* At most one ``S`` and one ``G``; :func:`parse_ascii_with_markers` returns their cells.
* The writer writes ``#`` and ``.`` (and ``S``/``G`` when given).
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import Cell, GridMap
from navlab.io._common import (
    PathArg,
    atomic_write,
    char_table,
    classify_rows,
    decode_text,
    read_bytes,
    split_lines,
)

__all__ = [
    "ASCII_BLOCKED",
    "ASCII_FREE",
    "AsciiMap",
    "format_ascii",
    "parse_ascii",
    "parse_ascii_with_markers",
    "read_ascii",
    "read_ascii_markers",
    "write_ascii",
]

#: Characters of free cells (the markers ``S`` and ``G`` are free too).
ASCII_FREE = ". 0_SG"
#: Characters of blocked cells.
ASCII_BLOCKED = "#@Xx1TOW"

_FREE, _BLOCKED, _START, _GOAL = 0, 1, 2, 3
_TABLE = char_table(
    {
        **dict.fromkeys(". 0_", _FREE),
        **dict.fromkeys(ASCII_BLOCKED, _BLOCKED),
        "S": _START,
        "G": _GOAL,
    }
)


class AsciiMap(NamedTuple):
    """A map read from ASCII art, with the start and goal markers (``None`` if absent)."""

    grid: GridMap
    start: Cell | None
    goal: Cell | None


def parse_ascii_with_markers(text: str, path: PathArg = "<string>", *, name: str = "") -> AsciiMap:
    r"""Parse ASCII art into a map and the cells of its ``S`` and ``G`` markers.

    Raises
    ------
    MapFormatError
        For an unknown character (line and column), a row of another width, an empty
        row between rows, no rows at all, or a second ``S`` or ``G``.

    Examples
    --------
    >>> grid, start, goal = parse_ascii_with_markers("S.#\n..G\n")
    >>> start, goal, grid.occupancy.astype(int).tolist()
    ((0, 0), (2, 1), [[0, 0, 1], [0, 0, 0]])

    """
    numbered = [(i, ln) for i, ln in enumerate(split_lines(text), start=1)]
    numbered = [(i, ln) for i, ln in numbered if not ln.startswith(";")]
    while numbered and numbered[0][1] == "":
        numbered.pop(0)
    while numbered and numbered[-1][1] == "":
        numbered.pop()
    if not numbered:
        raise MapFormatError(path, "no map rows (the file is empty or only comments)")

    width = len(numbered[0][1])
    bad = next((k for k, (_, ln) in enumerate(numbered) if len(ln) != width), None)
    good = numbered if bad is None else numbered[:bad]
    cls, bad_r, bad_c = classify_rows([ln for _, ln in good], width, _TABLE)
    if bad_r is not None and bad_c is not None:
        line, row = good[bad_r]
        raise MapFormatError(
            path, f"unexpected character {row[bad_c]!r} at column {bad_c + 1}", line=line
        )
    if bad is not None:
        line, row = numbered[bad]
        what = "an empty line between map rows" if row == "" else f"a row of width {len(row)}"
        raise MapFormatError(
            path,
            f"{what}; rows must all have width {width} (as on line {numbered[0][0]})",
            line=line,
        )

    markers: dict[int, Cell] = {}
    for code, label in ((_START, "start 'S'"), (_GOAL, "goal 'G'")):
        found = np.argwhere(cls == code)
        if len(found) > 1:
            (r0, c0), (r1, c1) = found[0], found[1]
            raise MapFormatError(
                path,
                f"a second {label} marker at column {c1 + 1} "
                f"(the first is on line {good[r0][0]}, column {c0 + 1})",
                line=good[r1][0],
            )
        if len(found) == 1:
            markers[code] = (int(found[0][1]), int(found[0][0]))
    grid = GridMap(cls == _BLOCKED, name=name)
    return AsciiMap(grid, markers.get(_START), markers.get(_GOAL))


def parse_ascii(text: str, path: PathArg = "<string>", *, name: str = "") -> GridMap:
    r"""Parse ASCII art into a map (markers ``S`` and ``G`` are free cells).

    Examples
    --------
    >>> g = parse_ascii("; a comment\n..#\n#..\n")
    >>> g.occupancy.astype(int).tolist()
    [[0, 0, 1], [1, 0, 0]]
    >>> parse_ascii("..#\n#.\n", "room.txt")
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: room.txt:2: a row of width 2; rows must all have width 3 ...

    """
    return parse_ascii_with_markers(text, path, name=name).grid


def format_ascii(grid: GridMap, *, start: Cell | None = None, goal: Cell | None = None) -> str:
    """ASCII art of a map: ``#`` blocked, ``.`` free, optional ``S`` and ``G`` markers.

    Examples
    --------
    >>> print(format_ascii(GridMap.from_occupancy([[0, 1], [0, 0]]), start=(0, 1)), end="")
    .#
    S.

    """
    chars = np.where(grid.occupancy, "#", ".").astype("<U1")
    for cell, mark in ((start, "S"), (goal, "G")):
        if cell is not None:
            x, y = (int(v) for v in cell)
            if not grid.is_free((x, y)):
                raise InvalidOption(f"marker {mark} at {x},{y} is not a free cell of the map")
            chars[y, x] = mark
    return "".join("".join(row) + "\n" for row in chars)


def read_ascii_markers(path: PathArg) -> AsciiMap:
    r"""Read an ASCII map file with its ``S``/``G`` markers; named after the file stem.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "hall.txt"
    ...     _ = p.write_text("S..\n##.\nG..\n")
    ...     grid, start, goal = read_ascii_markers(p)
    >>> grid.name, start, goal
    ('hall', (0, 0), (0, 2))

    """
    text = decode_text(read_bytes(path), path)
    return parse_ascii_with_markers(text, path, name=Path(path).stem)


def read_ascii(path: PathArg) -> GridMap:
    """Read an ASCII map file; named after the file stem."""
    return read_ascii_markers(path).grid


def write_ascii(
    grid: GridMap, path: PathArg, *, start: Cell | None = None, goal: Cell | None = None
) -> None:
    """Write a map as ASCII art (atomically), ``#`` blocked and ``.`` free."""
    atomic_write({path: format_ascii(grid, start=start, goal=goal).encode("ascii")})
