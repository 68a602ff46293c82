r"""MovingAI scenario files (``.scen``): lists of start/goal problems on a map.

The format (version 1)::

    version 1
    bucket<TAB>map<TAB>width<TAB>height<TAB>sx<TAB>sy<TAB>gx<TAB>gy<TAB>optimal

Conventions of this reader:

* The first line must be ``version 1`` (``version 1.0`` is accepted too).
* Fields are tab-separated; a row that does not split into 9 fields on tabs is split
  on any whitespace instead (hand-edited files), so map names may contain spaces only
  in properly tab-separated files.
* Blank lines are skipped; line endings ``\n`` and ``\r\n`` both work.
* ``start`` and ``goal`` are cells ``(x, y) = (column, row)``, 0-based from the
  top-left, as in the ``.map`` file; they must lie inside ``width x height``.
* :attr:`Scenario.line` is the 1-based line of the row in its file (0 for a scenario
  built in code). It is provenance only, so it takes no part in ``==`` or hashing.
* The writer writes ``optimal`` with 8 decimals, as the benchmark files do.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import Cell
from navlab.io._common import PathArg, atomic_write, decode_text, read_bytes, split_lines

__all__ = [
    "Scenario",
    "format_scenarios",
    "parse_scenarios",
    "read_scenarios",
    "scenario_map_path",
    "write_scenarios",
]

_FIELDS = "bucket map width height sx sy gx gy optimal"


@dataclass(frozen=True)
class Scenario:
    """One problem of a MovingAI scenario file.

    Parameters
    ----------
    bucket : int
        The benchmark's difficulty bucket (``floor(optimal / 4)`` in the standard sets).
    map : str
        The map file named by the row, as written (often a bare file name).
    width, height : int
        The map's size, as the row states it.
    start, goal : (int, int)
        Cells ``(x, y)``, 0-based from the top-left.
    optimal : float
        The octile (no corner cutting) optimal path length the file states.
    line : int, optional
        1-based line of the row in its file; 0 when not read from a file. Not compared.

    Examples
    --------
    >>> s = Scenario(0, "arena.map", 49, 49, (1, 2), (3, 4), 2.82842712)
    >>> s.start, s.goal
    ((1, 2), (3, 4))

    """

    bucket: int
    map: str
    width: int
    height: int
    start: Cell
    goal: Cell
    optimal: float
    line: int = field(default=0, compare=False)


def _int(value: str, what: str, path: PathArg, line: int, minimum: int) -> int:
    try:
        n = int(value, 10)
    except ValueError:
        message = f"{what}: expected an integer, got {value!r}"
        raise MapFormatError(path, message, line=line) from None
    if n < minimum:
        bound = "a positive" if minimum == 1 else "a non-negative"
        raise MapFormatError(path, f"{what}: expected {bound} integer, got {n}", line=line)
    return n


def _parse_row(raw: str, path: PathArg, line: int) -> Scenario:
    parts = raw.split("\t")
    if len(parts) != 9:
        parts = raw.split()
    if len(parts) != 9:
        raise MapFormatError(
            path,
            f"expected 9 tab-separated fields ({_FIELDS}), found {len(parts)}",
            line=line,
        )
    parts = [p.strip() for p in parts]
    bucket = _int(parts[0], "bucket", path, line, 0)
    map_name = parts[1]
    if not map_name:
        raise MapFormatError(path, "map: the map name is empty", line=line)
    width = _int(parts[2], "width", path, line, 1)
    height = _int(parts[3], "height", path, line, 1)
    sx, sy, gx, gy = (
        _int(v, k, path, line, 0)
        for v, k in zip(parts[4:8], ("sx", "sy", "gx", "gy"), strict=True)
    )
    for role, (x, y) in (("start", (sx, sy)), ("goal", (gx, gy))):
        if x >= width or y >= height:
            raise MapFormatError(
                path, f"{role} {x},{y} lies outside the {width}x{height} map", line=line
            )
    try:
        optimal = float(parts[8])
    except ValueError:
        optimal = math.nan
    if not (math.isfinite(optimal) and optimal >= 0):
        raise MapFormatError(
            path, f"optimal: expected a non-negative number, got {parts[8]!r}", line=line
        )
    return Scenario(bucket, map_name, width, height, (sx, sy), (gx, gy), optimal, line)


def parse_scenarios(text: str, path: PathArg = "<string>") -> list[Scenario]:
    r"""Parse the text of a ``.scen`` file.

    Raises
    ------
    MapFormatError
        On a missing or wrong ``version`` line or a malformed row; the message names
        the line.

    Examples
    --------
    >>> text = "version 1\n0\tarena.map\t49\t49\t1\t2\t3\t2\t2.00000000\n"
    >>> [(s.start, s.goal, s.optimal, s.line) for s in parse_scenarios(text)]
    [((1, 2), (3, 2), 2.0, 2)]
    >>> parse_scenarios("version 1\n0\ta.map\t4\t4\t1\t2\n", "a.scen")
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    navlab.core.errors.MapFormatError: a.scen:2: expected 9 tab-separated fields (...), found 6

    """
    lines = split_lines(text)
    head = lines[0].split() if lines else []
    if len(head) != 2 or head[0].lower() != "version" or head[1] not in ("1", "1.0"):
        got = repr(lines[0]) if lines else "an empty file"
        raise MapFormatError(path, f"expected 'version 1', got {got}", line=1)
    return [
        _parse_row(raw, path, i)
        for i, raw in enumerate(lines[1:], start=2)
        if raw.strip()
    ]


def format_scenarios(scenarios: Iterable[Scenario]) -> str:
    r"""Format scenarios as ``.scen`` text (``version 1``, tab-separated, 8 decimals).

    Examples
    --------
    >>> text = format_scenarios([Scenario(0, "a.map", 4, 4, (0, 1), (2, 3), 2.828427)])
    >>> text.splitlines()[0]
    'version 1'
    >>> text.splitlines()[1].split("\t")
    ['0', 'a.map', '4', '4', '0', '1', '2', '3', '2.82842700']

    """
    out = ["version 1\n"]
    for s in scenarios:
        if "\t" in s.map or "\n" in s.map:
            raise InvalidOption(f"scenario map name {s.map!r} contains a tab or newline")
        out.append(
            f"{s.bucket}\t{s.map}\t{s.width}\t{s.height}\t"
            f"{s.start[0]}\t{s.start[1]}\t{s.goal[0]}\t{s.goal[1]}\t{s.optimal:.8f}\n"
        )
    return "".join(out)


def read_scenarios(path: PathArg) -> list[Scenario]:
    """Read a MovingAI ``.scen`` file.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "tiny.map.scen"
    ...     write_scenarios(p, [Scenario(0, "tiny.map", 4, 4, (0, 0), (3, 0), 3.0)])
    ...     scen = read_scenarios(p)
    >>> scen[0].map, scen[0].goal, scen[0].line
    ('tiny.map', (3, 0), 2)

    """
    return parse_scenarios(decode_text(read_bytes(path), path), path)


def write_scenarios(path: PathArg, scenarios: Iterable[Scenario]) -> None:
    """Write scenarios as a ``.scen`` file (atomically)."""
    data = format_scenarios(scenarios).encode("utf-8")
    atomic_write({path: data})


def scenario_map_path(scen_path: PathArg, scenario: Scenario) -> Path:
    """Where the map of a scenario most likely is, relative to its ``.scen`` file.

    Tries the map name as written (relative to the scenario file's folder), then its
    bare file name in that folder; returns the first that exists, else the first guess.

    Examples
    --------
    >>> s = Scenario(0, "maps/dao/arena.map", 49, 49, (0, 0), (1, 1), 1.41421356)
    >>> scenario_map_path("/nowhere/arena.map.scen", s).as_posix()
    '/nowhere/maps/dao/arena.map'

    """
    folder = Path(scen_path).parent
    candidates = [folder / scenario.map, folder / Path(scenario.map.replace("\\", "/")).name]
    return next((c for c in candidates if c.is_file()), candidates[0])
