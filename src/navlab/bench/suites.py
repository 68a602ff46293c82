"""Benchmark suites: MovingAI scenario files, their maps, and the queries they make.

A *suite* is what ``navlab bench SCEN...`` runs: the scenario lines of one or more
``.scen`` files (after the ``--buckets``, ``--limit`` and ``--sample`` filters), the
maps they name, loaded and checked once on the client, and the planners to run on
every line. Everything here is pure and runs before any search, so every bad input
(a missing map, a line whose size or endpoints disagree with its map, a bad bucket
list) is an error naming the file and line before a single query has run.

Conventions:

* A scenario's map is looked up in ``map_dir`` (the name as written, then its bare
  file name) when one is given, else beside the ``.scen`` file
  (:func:`navlab.io.scenario_map_path`). MAPF files name their map
  (``random-32-32-20.map``) rather than repeating their own stem, so the lookup is by
  the row's map column, never by the scenario file's name.
* Filters apply per file, in this order: buckets, then either the first ``limit``
  lines or a seeded random sample of ``sample`` lines (kept in file order).
* Queries run under MovingAI's move model (8-connected, diagonal sqrt 2, no corner
  cutting), the model the published optimal lengths are computed in.
* :func:`run_identity` turns the arguments into a run id: the same files (by
  absolute path *and* content hash), maps (by content hash), planners, filters and
  budget give the same id, so a rerun resumes; a changed file gives a new run.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel
from navlab.io import load_map, read_scenarios
from navlab.io._common import PathArg, read_bytes
from navlab.io.scenarios import Scenario, scenario_map_path
from navlab.planners import registry

__all__ = [
    "BENCH_MOVES",
    "Batch",
    "MapEntry",
    "Suite",
    "SuiteLine",
    "load_suite",
    "make_batches",
    "parse_algorithms",
    "parse_buckets",
    "run_identity",
]

#: The move model of every benchmark query: MovingAI's (octile, no corner cutting).
BENCH_MOVES = MoveModel()


@dataclass(frozen=True, eq=False)
class MapEntry:
    """A map of the suite, loaded once on the client.

    Attributes
    ----------
    key : str
        Short id from the file's content hash (``"m-" + 16 hex digits``).
    path : pathlib.Path
        The resolved map file.
    sha256 : str
        Hash of the file's bytes.
    grid : GridMap
        The loaded map.
    """

    key: str
    path: Path
    sha256: str
    grid: GridMap


@dataclass(frozen=True)
class SuiteLine:
    """One scenario line of the suite: the file it came from, the row, and its map."""

    scen: str
    scenario: Scenario
    map_key: str


@dataclass(frozen=True, eq=False)
class Suite:
    """Scenario lines and maps to benchmark (see :func:`load_suite`).

    Attributes
    ----------
    lines : tuple of SuiteLine
        The selected scenario lines, file by file, in file order.
    maps : dict
        ``MapEntry`` by key.
    files : tuple of dict
        Per scenario file: ``file`` (absolute path), ``sha256``, ``lines`` (rows in the
        file) and ``selected``.
    filters : dict
        ``limit``, ``sample``, ``seed`` and ``buckets`` as applied.
    """

    lines: tuple[SuiteLine, ...]
    maps: dict[str, MapEntry]
    files: tuple[dict[str, Any], ...]
    filters: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.lines)


@dataclass(frozen=True)
class Batch:
    """A unit of work for one worker: lines of one map, each with planners to run.

    Attributes
    ----------
    batch_id : str
        Unique within a run (``<map key>-<scen index>-<chunk>``).
    map_key : str
        The map every line of the batch is on.
    scen : str
        The scenario file (absolute path) the lines come from.
    map_file : str
        The map's resolved file (recorded in every row).
    items : tuple of (Scenario, tuple of str)
        Each line with the planners still to run on it.
    time_limit : float or None
        Per-query wall-time budget, seconds.
    """

    batch_id: str
    map_key: str
    scen: str
    map_file: str
    items: tuple[tuple[Scenario, tuple[str, ...]], ...]
    time_limit: float | None = None

    @property
    def size(self) -> int:
        """Number of queries (line x planner) in the batch."""
        return sum(len(algs) for _, algs in self.items)


# ------------------------------------------------------------------ arguments
def parse_buckets(text: str | None) -> frozenset[int] | None:
    """Parse a bucket list such as ``"0,3,5-9"`` (``None`` or empty: every bucket).

    Examples
    --------
    >>> sorted(parse_buckets("0,3,5-7"))
    [0, 3, 5, 6, 7]
    >>> parse_buckets("2-x")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --buckets: expected a list like 0,3,5-9, got '2-x'
    """
    if text is None or not text.strip():
        return None
    out: set[int] = set()
    try:
        for part in text.replace(" ", "").split(","):
            if not part:
                continue
            lo, sep, hi = part.partition("-")
            a = int(lo)
            b = int(hi) if sep else a
            if a < 0 or b < a:
                raise ValueError
            out.update(range(a, b + 1))
    except ValueError:
        raise InvalidOption(
            f"--buckets: expected a list like 0,3,5-9, got {text!r}"
        ) from None
    return frozenset(out)


def parse_algorithms(text: str | Sequence[str] | None) -> tuple[str, ...]:
    """Planner names from ``"a,b,..."`` (``None``: every registered planner), checked.

    Duplicates are dropped, the order kept.

    Examples
    --------
    >>> parse_algorithms("astar, dijkstra,astar")
    ('astar', 'dijkstra')
    >>> parse_algorithms("astar,a-star")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    navlab.core.errors.UnknownAlgorithm: unknown algorithm 'a-star'; choose one of ...
    """
    if text is None:
        return tuple(registry.names())
    parts = text.split(",") if isinstance(text, str) else list(text)
    names = [p.strip() for p in parts if p.strip()]
    if not names:
        raise InvalidOption("--algorithms: no planner named")
    for name in names:
        registry.get(name)
    return tuple(dict.fromkeys(names))


# ---------------------------------------------------------------------- suites
def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _find_map(scen: Path, s: Scenario, map_dir: Path | None) -> Path:
    if map_dir is None:
        return scenario_map_path(scen, s)
    name = s.map.replace("\\", "/")
    candidates = [map_dir / name, map_dir / Path(name).name]
    found = next((c for c in candidates if c.is_file()), None)
    if found is None:
        raise MapFormatError(
            scen, f"map {s.map!r} not found in --map-dir {map_dir}", line=s.line
        )
    return found


def _select(
    rows: list[Scenario],
    buckets: frozenset[int] | None,
    limit: int | None,
    sample: int | None,
    seed: int,
) -> list[Scenario]:
    if buckets is not None:
        rows = [s for s in rows if s.bucket in buckets]
    if limit is not None:
        rows = rows[:limit]
    if sample is not None and sample < len(rows):
        pick = np.random.default_rng(seed).choice(len(rows), size=sample, replace=False)
        rows = [rows[i] for i in sorted(pick.tolist())]
    return rows


def _check_line(scen: Path, s: Scenario, entry: MapEntry) -> None:
    g = entry.grid
    if (s.width, s.height) != (g.width, g.height):
        raise MapFormatError(
            scen,
            f"the line says the map is {s.width}x{s.height}, but {entry.path} "
            f"is {g.width}x{g.height}",
            line=s.line,
        )
    for role, cell in (("start", s.start), ("goal", s.goal)):
        if not g.is_free(cell):
            raise MapFormatError(
                scen,
                f"{role} {cell[0]},{cell[1]} is on an obstacle of {entry.path.name}",
                line=s.line,
            )


def load_suite(
    scen_files: Iterable[PathArg],
    *,
    map_dir: PathArg | None = None,
    buckets: frozenset[int] | None = None,
    limit: int | None = None,
    sample: int | None = None,
    seed: int = 0,
) -> Suite:
    r"""Read scenario files, select lines, load and check their maps.

    Parameters
    ----------
    scen_files : iterable of path
        MovingAI ``.scen`` files.
    map_dir : path, optional
        Folder of the maps; default: beside each scenario file.
    buckets : set of int, optional
        Keep only lines of these buckets (:func:`parse_buckets`).
    limit : int, optional
        Keep at most the first ``limit`` lines of each file.
    sample : int, optional
        Keep a random sample of ``sample`` lines of each file (seeded by ``seed``),
        in file order. Not with ``limit``.
    seed : int
        Seed of the sample.

    Returns
    -------
    Suite

    Raises
    ------
    MapFormatError
        A missing or malformed scenario or map file, a line whose width and height
        differ from its map's, or whose start or goal is blocked; names file and line.
    InvalidOption
        Bad ``limit`` / ``sample`` values, or no scenario file.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from navlab.io import write_scenarios
    >>> with tempfile.TemporaryDirectory() as d:
    ...     d = pathlib.Path(d)
    ...     _ = (d / "box.map").write_text("type octile\nheight 2\nwidth 3\nmap\n...\n...\n")
    ...     write_scenarios(d / "box.map.scen", [
    ...         Scenario(0, "box.map", 3, 2, (0, 0), (2, 1), 2.41421356),
    ...         Scenario(0, "box.map", 3, 2, (0, 1), (2, 0), 2.41421356)])
    ...     suite = load_suite([d / "box.map.scen"], limit=1)
    >>> len(suite), [s.scenario.line for s in suite.lines]
    (1, [2])
    """
    paths = [Path(p) for p in scen_files]
    if not paths:
        raise InvalidOption("no scenario file given")
    for what, v in (("--limit", limit), ("--sample", sample)):
        if v is not None and (isinstance(v, bool) or int(v) < 1):
            raise InvalidOption(f"{what} must be a positive integer, got {v}")
    if limit is not None and sample is not None:
        raise InvalidOption("give --limit or --sample, not both")
    mdir = Path(map_dir) if map_dir is not None else None
    if mdir is not None and not mdir.is_dir():
        raise InvalidOption(f"--map-dir {mdir}: no such folder")
    maps: dict[str, MapEntry] = {}
    by_path: dict[Path, MapEntry] = {}
    lines: list[SuiteLine] = []
    files: list[dict[str, Any]] = []
    seen: set[Path] = set()
    for p in paths:
        scen_bytes = read_bytes(p)  # a MapFormatError naming the file when missing
        resolved = p.resolve()
        if resolved in seen:
            continue
        seen.add(resolved)
        rows = read_scenarios(p)
        chosen = _select(rows, buckets, limit, sample, seed)
        for s in chosen:
            mpath = _find_map(p, s, mdir).resolve()
            entry = by_path.get(mpath)
            if entry is None:
                if not mpath.is_file():
                    raise MapFormatError(p, f"map {s.map!r} not found: no {mpath}", line=s.line)
                sha = _sha256(read_bytes(mpath))
                entry = MapEntry("m-" + sha[:16], mpath, sha, load_map(mpath))
                by_path[mpath] = entry
                maps.setdefault(entry.key, entry)
            _check_line(p, s, entry)
            lines.append(SuiteLine(str(resolved), s, entry.key))
        files.append({"file": str(resolved), "sha256": _sha256(scen_bytes),
                      "lines": len(rows), "selected": len(chosen)})
    filters = {"buckets": sorted(buckets) if buckets is not None else None,
               "limit": limit, "sample": sample, "seed": seed if sample is not None else None}
    return Suite(tuple(lines), maps, tuple(files), filters)


def run_identity(
    suite: Suite, algorithms: Sequence[str], *, time_limit: float | None = None
) -> tuple[str, dict[str, Any]]:
    """The run id and the canonical parameters it is the hash of.

    The id is the first 16 hex digits of the SHA-256 of the parameters as canonical
    JSON: scenario files (absolute path and content hash, sorted), map content
    hashes, planners (sorted), filters, time limit and move model. How the run is
    executed (serial, processes, Dask, how many workers) is not part of it, so a run
    started on one executor resumes on another.

    Examples
    --------
    >>> suite = Suite((), {}, ({"file": "/a.scen", "sha256": "0", "lines": 0, "selected": 0},))
    >>> rid, params = run_identity(suite, ["dijkstra", "astar"])
    >>> len(rid), params["algorithms"]
    (16, ['astar', 'dijkstra'])
    >>> run_identity(suite, ["astar", "dijkstra"])[0] == rid
    True
    """
    if time_limit is not None and not (math.isfinite(time_limit) and time_limit > 0):
        raise InvalidOption(f"--time-limit must be a positive number of seconds, got {time_limit}")
    params = {
        "scenarios": sorted(
            ({"file": f["file"], "sha256": f["sha256"]} for f in suite.files),
            key=lambda f: f["file"],
        ),
        "maps": sorted(m.sha256 for m in suite.maps.values()),
        "algorithms": sorted(set(algorithms)),
        "filters": dict(suite.filters),
        "time_limit": time_limit,
        "moves": BENCH_MOVES.describe(),
    }
    text = json.dumps(params, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16], params


def make_batches(
    suite: Suite,
    algorithms: Sequence[str],
    *,
    done: set[tuple[str, int, str]] | frozenset[tuple[str, int, str]] = frozenset(),
    chunk: int = 64,
    time_limit: float | None = None,
) -> list[Batch]:
    """Split the queries still to run into batches of at most ``chunk`` lines of one map.

    Parameters
    ----------
    suite : Suite
    algorithms : sequence of str
        Planners to run on every line.
    done : set of (scen, line, algorithm)
        Queries already in the store; they are left out.
    chunk : int
        Lines per batch (a worker loads a batch's map once, then runs all its lines).
    time_limit : float, optional
        Per-query budget carried by every batch.

    Examples
    --------
    >>> s = Scenario(0, "m.map", 4, 4, (0, 0), (1, 1), 1.41421356, line=2)
    >>> suite = Suite((SuiteLine("/x.scen", s, "m-1"),), {}, ())
    >>> [b.size for b in make_batches(suite, ["astar", "bfs"])]
    [2]
    >>> make_batches(suite, ["astar"], done={("/x.scen", 2, "astar")})
    []
    """
    if isinstance(chunk, bool) or int(chunk) < 1:
        raise InvalidOption(f"--chunk must be a positive integer, got {chunk}")
    groups: dict[tuple[str, str], list[tuple[Scenario, tuple[str, ...]]]] = {}
    for ln in suite.lines:
        todo = tuple(a for a in algorithms if (ln.scen, ln.scenario.line, a) not in done)
        if todo:
            groups.setdefault((ln.map_key, ln.scen), []).append((ln.scenario, todo))
    batches: list[Batch] = []
    scen_index = {f["file"]: i for i, f in enumerate(suite.files)}
    for (map_key, scen), items in groups.items():
        entry = suite.maps.get(map_key)
        map_file = str(entry.path) if entry is not None else ""
        for k in range(0, len(items), chunk):
            batches.append(Batch(
                f"{map_key}-{scen_index.get(scen, 0)}-{k // chunk}",
                map_key, scen, map_file, tuple(items[k:k + chunk]), time_limit,
            ))
    return batches
