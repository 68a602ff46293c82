r"""MovingAI / GPPC grid maps (``.map``).

The format (Sturtevant, movingai.com/benchmarks)::

    type octile
    height H
    width W
    map
    <H rows of W characters>

Conventions of this reader:

* Line endings ``\n`` and ``\r\n`` both work (a final newline is optional), and
  trailing blank lines after the last row are ignored. Nothing else may follow the map.
* The header is strict in order (``type``, ``height``, ``width``, ``map``), except that
  ``height`` and ``width`` may come in either order. Keywords are case-insensitive. The
  type must be ``octile`` (every published map says so); another type is an error
  rather than a grid read with the wrong meaning.
* Terrain follows the GPPC loader: ``.`` ``G`` ``S`` are passable; ``@`` ``O`` ``T``
  ``W`` are blocked. Any other character (a space or tab included) is an error.
* Row ``r`` of the file is array row ``r`` and cell ``y = r``: cell ``(x, y)`` is column
  ``x`` of the ``y``-th map row, 0-based from the top-left, as in ``.scen`` files.
* Error messages give 1-based line numbers (of the file) and 1-based columns, like an
  editor does.
* The writer writes ``.`` and ``@`` only; a cost layer, a resolution or an origin is
  not carried by the format.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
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
    "BLOCKED_CHARS",
    "PASSABLE_CHARS",
    "format_movingai",
    "parse_movingai",
    "read_movingai",
    "write_movingai",
]

#: Terrain characters a unit-cost agent may enter.
PASSABLE_CHARS = ".GS"
#: Terrain characters that block.
BLOCKED_CHARS = "@OTW"

_TABLE = char_table({**dict.fromkeys(PASSABLE_CHARS, 0), **dict.fromkeys(BLOCKED_CHARS, 1)})
_HEADER_LINES = 4


def _dimension(value: str, key: str, path: PathArg, line: int) -> int:
    try:
        n = int(value, 10)
    except ValueError:
        n = 0
    if n <= 0:
        raise MapFormatError(path, f"{key} must be a positive integer, got {value!r}", line=line)
    return n


def _header_line(lines: list[str], i: int, expected: str, path: PathArg) -> list[str]:
    if i >= len(lines):
        raise MapFormatError(
            path, f"expected {expected!r}, but the file ends (header incomplete)", line=i + 1
        )
    return lines[i].split()


def parse_movingai(text: str, path: PathArg = "<string>", *, name: str = "") -> GridMap:
    r"""Parse the text of a MovingAI ``.map`` file.

    Parameters
    ----------
    text : str
        The whole file.
    path : str or PathLike, optional
        Named in error messages.
    name : str, optional
        The map's :attr:`~navlab.core.grid.GridMap.name`.

    Returns
    -------
    GridMap
        Occupancy only (no resolution, origin ``(0, 0, 0)``).

    Raises
    ------
    MapFormatError
        On a malformed header, a bad size, a wrong number of rows, a row of the wrong
        width or an unknown terrain character; the message names the line.

    Examples
    --------
    >>> g = parse_movingai("type octile\nheight 2\nwidth 3\nmap\n..@\nT.G\n")
    >>> g.width, g.height
    (3, 2)
    >>> g.occupancy.astype(int).tolist()
    [[0, 0, 1], [1, 0, 0]]
    >>> parse_movingai("type octile\nheight 1\nwidth 2\nmap\n.x\n", "a.map")
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: a.map:5: unexpected character 'x' at column 2

    """
    lines = split_lines(text)
    if not lines or not any(ln.strip() for ln in lines):
        raise MapFormatError(path, "the file is empty (expected 'type octile' first)", line=1)

    tokens = _header_line(lines, 0, "type octile", path)
    if len(tokens) != 2 or tokens[0].lower() != "type":
        raise MapFormatError(path, f"expected 'type octile', got {lines[0]!r}", line=1)
    if tokens[1].lower() != "octile":
        raise MapFormatError(
            path, f"unsupported map type {tokens[1]!r}: navlab reads 'type octile' grids", line=1
        )

    dims: dict[str, int] = {}
    for i in (1, 2):
        wanted = [k for k in ("height", "width") if k not in dims]
        expected = " or ".join(f"'{k} {k[0].upper()}'" for k in wanted)
        tokens = _header_line(lines, i, f"{wanted[0]} {wanted[0][0].upper()}", path)
        key = tokens[0].lower() if tokens else ""
        if len(tokens) != 2 or key not in wanted:
            raise MapFormatError(path, f"expected {expected}, got {lines[i]!r}", line=i + 1)
        dims[key] = _dimension(tokens[1], key, path, i + 1)
    height, width = dims["height"], dims["width"]

    tokens = _header_line(lines, 3, "map", path)
    if [t.lower() for t in tokens] != ["map"]:
        raise MapFormatError(path, f"expected 'map', got {lines[3]!r}", line=4)

    rows = lines[_HEADER_LINES : _HEADER_LINES + height]
    if len(rows) < height:
        raise MapFormatError(
            path,
            f"expected {height} map rows, found {len(rows)} (the file ends)",
            line=_HEADER_LINES + len(rows) + 1,
        )
    for j, extra in enumerate(lines[_HEADER_LINES + height :]):
        if extra.strip():
            raise MapFormatError(
                path,
                f"expected {height} map rows, found more (this line is not blank)",
                line=_HEADER_LINES + height + j + 1,
            )

    bad_width = next((r for r, row in enumerate(rows) if len(row) != width), None)
    good = rows if bad_width is None else rows[:bad_width]
    cls, bad_r, bad_c = classify_rows(good, width, _TABLE)
    if bad_r is not None and bad_c is not None:
        ch = good[bad_r][bad_c]
        raise MapFormatError(
            path,
            f"unexpected character {ch!r} at column {bad_c + 1}",
            line=_HEADER_LINES + bad_r + 1,
        )
    if bad_width is not None:
        raise MapFormatError(
            path,
            f"row has {len(rows[bad_width])} characters, expected width {width}",
            line=_HEADER_LINES + bad_width + 1,
        )
    return GridMap(cls.astype(bool), name=name)


def format_movingai(grid: GridMap) -> str:
    """Format a grid as ``.map`` text: the standard header, ``.`` free and ``@`` blocked.

    Examples
    --------
    >>> print(format_movingai(GridMap.from_occupancy([[0, 1]])), end="")
    type octile
    height 1
    width 2
    map
    .@

    """
    chars = np.where(grid.occupancy, np.uint8(ord("@")), np.uint8(ord(".")))
    newline = np.full((grid.height, 1), ord("\n"), dtype=np.uint8)
    body = np.hstack([chars, newline]).tobytes().decode("ascii")
    return f"type octile\nheight {grid.height}\nwidth {grid.width}\nmap\n{body}"


def read_movingai(path: PathArg) -> GridMap:
    """Read a MovingAI ``.map`` file; the map is named after the file stem.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "tiny.map"
    ...     write_movingai(GridMap.from_occupancy([[0, 1], [0, 0]]), p)
    ...     g = read_movingai(p)
    >>> g.name, g.occupancy.tolist()
    ('tiny', [[False, True], [False, False]])

    """
    text = decode_text(read_bytes(path), path)
    return parse_movingai(text, path, name=Path(path).stem)


def write_movingai(grid: GridMap, path: PathArg) -> None:
    """Write a grid as a MovingAI ``.map`` file (atomically)."""
    atomic_write({path: format_movingai(grid).encode("ascii")})
