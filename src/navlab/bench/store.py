"""The benchmark results store: one SQLite file.

Schema (version 1)::

    meta(key TEXT PRIMARY KEY, value TEXT)            -- schema_version = 1

    runs(                                             -- one row per run identity
        run_id         TEXT PRIMARY KEY,              -- hash of the arguments (run_identity)
        params         TEXT NOT NULL,                 -- those arguments, canonical JSON
        total          INTEGER NOT NULL,              -- queries in the run (lines x planners)
        navlab_version TEXT NOT NULL,                 -- of the invocation that created the run
        git_revision   TEXT,                          -- of navlab's checkout, when it is one
        machine        TEXT NOT NULL,                 -- JSON: host, platform, python, cpus
        started_at     TEXT NOT NULL,                 -- ISO 8601 UTC, first invocation
        finished_at    TEXT)                          -- set when every query has its row

    sessions(                                         -- every invocation of a run (resumes too)
        run_id TEXT, session INTEGER,                 -- PRIMARY KEY (run_id, session)
        navlab_version TEXT, git_revision TEXT, machine TEXT,
        executor TEXT,                                -- serial | processes:N | dask:ADDRESS
        started_at TEXT, ended_at TEXT,
        outcome TEXT)                                 -- running | complete | interrupted | failed

    results(                                          -- one row per query
        run_id TEXT, scen TEXT, line INTEGER, algorithm TEXT,   -- PRIMARY KEY
        session INTEGER,                              -- the invocation that computed it
        map TEXT, map_file TEXT, bucket INTEGER,      -- map as the line names it; resolved file
        sx INTEGER, sy INTEGER, gx INTEGER, gy INTEGER,
        optimal REAL,                                 -- the published optimal length
        status TEXT,                                  -- found | no_path | time_limit | ...
        cost REAL, suboptimality REAL,                -- NULL unless found; cost / optimal
        length REAL, path_cells INTEGER,              -- geometric length; cells on the path
        expanded INTEGER, generated INTEGER, max_frontier INTEGER,
        time_ms REAL,                                 -- search wall time
        claims_optimal INTEGER,                       -- 1: the planner guarantees the optimum
        matches_optimal INTEGER,                      -- 1/0 (cost within 1e-4 relative); NULL
                                                      --   when not claimed or stopped at a budget
        worker TEXT, finished_at TEXT)                -- host:pid; ISO 8601 UTC

``results`` has ``PRIMARY KEY (run_id, scen, line, algorithm)``: a query can never
have two rows. ``scen`` is the scenario file's absolute path and ``line`` its 1-based
line number.

Writes: the file is in WAL mode; every batch of rows is one transaction
(``INSERT ... ON CONFLICT DO NOTHING``), so a process killed at any moment leaves
whole rows only, every committed row stays, and the next run with the same arguments
(the same ``run_id``) skips them. ``synchronous=NORMAL``: a killed process loses
nothing committed; a power cut may lose the last transactions, never the file.
"""

from __future__ import annotations

import json
import os
import platform
import socket
import sqlite3
import subprocess
from collections.abc import Iterable, Iterator, Mapping, Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.io._common import PathArg

__all__ = [
    "RESULT_COLUMNS",
    "ROW_FIELDS",
    "SCHEMA",
    "SCHEMA_VERSION",
    "ResultStore",
    "git_revision",
    "machine_info",
    "utc_now",
]

SCHEMA_VERSION = 1

#: Columns of ``results``, in order, with their SQL types.
RESULT_COLUMNS: tuple[tuple[str, str], ...] = (
    ("run_id", "TEXT NOT NULL"),
    ("scen", "TEXT NOT NULL"),
    ("line", "INTEGER NOT NULL"),
    ("algorithm", "TEXT NOT NULL"),
    ("session", "INTEGER NOT NULL"),
    ("map", "TEXT NOT NULL"),
    ("map_file", "TEXT NOT NULL"),
    ("bucket", "INTEGER NOT NULL"),
    ("sx", "INTEGER NOT NULL"),
    ("sy", "INTEGER NOT NULL"),
    ("gx", "INTEGER NOT NULL"),
    ("gy", "INTEGER NOT NULL"),
    ("optimal", "REAL NOT NULL"),
    ("status", "TEXT NOT NULL"),
    ("cost", "REAL"),
    ("suboptimality", "REAL"),
    ("length", "REAL"),
    ("path_cells", "INTEGER NOT NULL"),
    ("expanded", "INTEGER NOT NULL"),
    ("generated", "INTEGER NOT NULL"),
    ("max_frontier", "INTEGER NOT NULL"),
    ("time_ms", "REAL NOT NULL"),
    ("claims_optimal", "INTEGER NOT NULL"),
    ("matches_optimal", "INTEGER"),
    ("worker", "TEXT NOT NULL"),
    ("finished_at", "TEXT NOT NULL"),
)
_RESULT_NAMES = tuple(c for c, _ in RESULT_COLUMNS)
#: Row fields a runner produces (every column but the run and session, which the store adds).
ROW_FIELDS = tuple(c for c in _RESULT_NAMES if c not in ("run_id", "session"))

SCHEMA = f"""
CREATE TABLE IF NOT EXISTS meta (
    key TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    run_id TEXT PRIMARY KEY,
    params TEXT NOT NULL,
    total INTEGER NOT NULL,
    navlab_version TEXT NOT NULL,
    git_revision TEXT,
    machine TEXT NOT NULL,
    started_at TEXT NOT NULL,
    finished_at TEXT
);
CREATE TABLE IF NOT EXISTS sessions (
    run_id TEXT NOT NULL REFERENCES runs(run_id),
    session INTEGER NOT NULL,
    navlab_version TEXT NOT NULL,
    git_revision TEXT,
    machine TEXT NOT NULL,
    executor TEXT NOT NULL,
    started_at TEXT NOT NULL,
    ended_at TEXT,
    outcome TEXT NOT NULL,
    PRIMARY KEY (run_id, session)
);
CREATE TABLE IF NOT EXISTS results (
    {", ".join(f"{c} {t}" for c, t in RESULT_COLUMNS)},
    PRIMARY KEY (run_id, scen, line, algorithm),
    FOREIGN KEY (run_id, session) REFERENCES sessions(run_id, session)
);
CREATE INDEX IF NOT EXISTS results_by_map ON results (run_id, map, algorithm);
"""


def utc_now() -> str:
    """The current time as ISO 8601 UTC with milliseconds (``2026-01-02T03:04:05.678Z``)."""
    return datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"


def machine_info() -> dict[str, Any]:
    """Host name, platform, Python version and CPU count of this process's machine.

    Examples
    --------
    >>> sorted(machine_info())
    ['cpus', 'host', 'platform', 'python']
    """
    return {
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
    }


def git_revision() -> str | None:
    """The git commit of navlab's source checkout, or ``None`` when it is not one.

    Read-only (``git rev-parse HEAD``), with a short timeout.
    """
    here = Path(__file__).resolve()
    root = next((p for p in here.parents if (p / ".git").exists()), None)
    if root is None:
        return None
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True, text=True, timeout=5, check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    rev = out.stdout.strip()
    return rev if out.returncode == 0 and rev else None


def _version() -> str:
    from navlab.core.version import __version__

    return __version__


class ResultStore:
    """A benchmark results database (see the module docstring for the schema).

    Parameters
    ----------
    path : path or ":memory:"
        The SQLite file; created with the schema when missing.

    Raises
    ------
    MapFormatError
        When the file exists but is not a navlab results database (or is of a newer
        schema version).

    Examples
    --------
    >>> store = ResultStore(":memory:")
    >>> store.begin_run("r1", {"algorithms": ["astar"]}, total=1, executor="serial")
    1
    >>> store.done_keys("r1")
    set()
    >>> store.close()
    """

    def __init__(self, path: PathArg | str = ":memory:", *, create: bool = True) -> None:
        self.path = str(path)
        memory = self.path == ":memory:"
        if not memory:
            p = Path(self.path)
            if p.is_dir():
                raise InvalidOption(f"--db {p}: is a folder, not a file")
            if not p.exists() and not create:
                raise MapFormatError(p, "no such file")
            if not p.exists() and not p.parent.is_dir():
                raise InvalidOption(f"--db {p}: folder {p.parent} does not exist")
        try:
            self._conn = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            self._conn.row_factory = sqlite3.Row
            if not memory and create:  # WAL is persistent: readers need not set it
                self._conn.execute("PRAGMA journal_mode=WAL")
            self._conn.execute("PRAGMA synchronous=NORMAL")
            self._conn.execute("PRAGMA foreign_keys=ON")
            self._init_schema(create)
        except sqlite3.DatabaseError as e:
            self._close_quietly()
            raise MapFormatError(self.path, f"not a navlab results database ({e})") from None

    # ----------------------------------------------------------------- plumbing
    def _close_quietly(self) -> None:
        conn = getattr(self, "_conn", None)
        if conn is not None:
            conn.close()

    def _init_schema(self, create: bool) -> None:
        tables = {r[0] for r in self._conn.execute(
            "SELECT name FROM sqlite_master WHERE type='table'")}
        if "meta" in tables:
            row = self._conn.execute(
                "SELECT value FROM meta WHERE key='schema_version'").fetchone()
            version = int(row[0]) if row is not None else 0
            if version != SCHEMA_VERSION:
                raise MapFormatError(
                    self.path, f"results schema version {version}; this navlab reads "
                    f"version {SCHEMA_VERSION}")
            return
        if tables or not create:
            raise MapFormatError(self.path, "not a navlab results database (no meta table)")
        with self._tx():
            for stmt in SCHEMA.split(";"):
                if stmt.strip():
                    self._conn.execute(stmt)
            self._conn.execute("INSERT INTO meta VALUES ('schema_version', ?)",
                               (str(SCHEMA_VERSION),))

    def _tx(self) -> _Transaction:
        return _Transaction(self._conn)

    def close(self) -> None:
        """Close the connection (the WAL is checkpointed into the file)."""
        self._conn.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --------------------------------------------------------------------- runs
    def begin_run(
        self, run_id: str, params: Mapping[str, Any], *, total: int, executor: str
    ) -> int:
        """Record the run (when new) and open a session for this invocation.

        Returns
        -------
        int
            The session number (1 for the first invocation of the run).
        """
        now = utc_now()
        machine = json.dumps(machine_info(), sort_keys=True)
        version, rev = _version(), git_revision()
        with self._tx():
            self._conn.execute(
                "INSERT INTO runs (run_id, params, total, navlab_version, git_revision, "
                "machine, started_at) VALUES (?, ?, ?, ?, ?, ?, ?) "
                "ON CONFLICT(run_id) DO NOTHING",
                (run_id, json.dumps(params, sort_keys=True), int(total), version, rev,
                 machine, now),
            )
            row = self._conn.execute(
                "SELECT COALESCE(MAX(session), 0) + 1 FROM sessions WHERE run_id = ?",
                (run_id,)).fetchone()
            session = int(row[0])
            self._conn.execute(
                "INSERT INTO sessions VALUES (?, ?, ?, ?, ?, ?, ?, NULL, 'running')",
                (run_id, session, version, rev, machine, executor, now),
            )
        return session

    def end_session(self, run_id: str, session: int, outcome: str) -> None:
        """Close a session: ``complete``, ``interrupted`` or ``failed``.

        A complete session marks the run finished when every query has its row.
        """
        now = utc_now()
        with self._tx():
            self._conn.execute(
                "UPDATE sessions SET ended_at = ?, outcome = ? WHERE run_id = ? AND session = ?",
                (now, outcome, run_id, session))
            if outcome == "complete":
                self._conn.execute(
                    "UPDATE runs SET finished_at = ? WHERE run_id = ? AND finished_at IS NULL "
                    "AND total <= (SELECT COUNT(*) FROM results WHERE run_id = ?)",
                    (now, run_id, run_id))

    def runs(self) -> list[dict[str, Any]]:
        """Every run, oldest first, with its parameters decoded and its row count."""
        rows = self._conn.execute(
            "SELECT r.*, (SELECT COUNT(*) FROM results x WHERE x.run_id = r.run_id) AS done "
            "FROM runs r ORDER BY started_at, run_id").fetchall()
        out = []
        for r in rows:
            d = dict(r)
            d["params"] = json.loads(d["params"])
            d["machine"] = json.loads(d["machine"])
            out.append(d)
        return out

    def sessions(self, run_id: str) -> list[dict[str, Any]]:
        """The invocations of a run, in order."""
        return [dict(r) for r in self._conn.execute(
            "SELECT * FROM sessions WHERE run_id = ? ORDER BY session", (run_id,))]

    # ------------------------------------------------------------------ results
    def done_keys(self, run_id: str) -> set[tuple[str, int, str]]:
        """``(scen, line, algorithm)`` of every query of the run already stored."""
        return {(r[0], int(r[1]), r[2]) for r in self._conn.execute(
            "SELECT scen, line, algorithm FROM results WHERE run_id = ?", (run_id,))}

    def add_rows(self, run_id: str, session: int, rows: Sequence[Mapping[str, Any]]) -> int:
        """Insert rows in one transaction; returns how many were new.

        A row whose key is already stored is left as it is (never duplicated).
        """
        if not rows:
            return 0
        names = ", ".join(_RESULT_NAMES)
        marks = ", ".join("?" for _ in _RESULT_NAMES)
        sql = (f"INSERT INTO results ({names}) VALUES ({marks}) "
               "ON CONFLICT(run_id, scen, line, algorithm) DO NOTHING")
        values = [
            (run_id, r["scen"], r["line"], r["algorithm"], session,
             *(r[c] for c in _RESULT_NAMES[5:]))
            for r in rows
        ]
        with self._tx():
            before = self._conn.total_changes
            self._conn.executemany(sql, values)
            return self._conn.total_changes - before

    def count(self, run_id: str | None = None) -> int:
        """Number of result rows (of one run, or of all)."""
        if run_id is None:
            return int(self._conn.execute("SELECT COUNT(*) FROM results").fetchone()[0])
        return int(self._conn.execute(
            "SELECT COUNT(*) FROM results WHERE run_id = ?", (run_id,)).fetchone()[0])

    def iter_rows(self, run_ids: Iterable[str] | None = None) -> Iterator[dict[str, Any]]:
        """Result rows as dicts (of the given runs, or of all), in key order."""
        if run_ids is None:
            cur = self._conn.execute(
                "SELECT * FROM results ORDER BY run_id, scen, line, algorithm")
        else:
            ids = list(run_ids)
            marks = ", ".join("?" for _ in ids)
            cur = self._conn.execute(
                f"SELECT * FROM results WHERE run_id IN ({marks}) "
                "ORDER BY run_id, scen, line, algorithm", ids)
        for r in cur:
            yield dict(r)

    def mismatches(self, run_id: str) -> list[dict[str, Any]]:
        """Rows of the run whose planner claims optimality but missed the published optimum."""
        return [dict(r) for r in self._conn.execute(
            "SELECT * FROM results WHERE run_id = ? AND matches_optimal = 0 "
            "ORDER BY scen, line, algorithm", (run_id,))]


class _Transaction:
    """``BEGIN IMMEDIATE`` ... ``COMMIT``; ``ROLLBACK`` on any exception.

    Safe against a ``KeyboardInterrupt`` arriving at any bytecode: a transaction
    left open by an interrupt (even one between ``BEGIN`` and the ``with`` body) is
    rolled back, here or at the start of the next one, never committed half-done.
    """

    def __init__(self, conn: sqlite3.Connection) -> None:
        self._conn = conn

    def _rollback(self) -> None:
        if self._conn.in_transaction:
            self._conn.execute("ROLLBACK")

    def __enter__(self) -> None:
        self._rollback()  # a transaction an interrupt left open
        try:
            self._conn.execute("BEGIN IMMEDIATE")
        except BaseException:
            self._rollback()
            raise

    def __exit__(self, exc_type: object, *rest: object) -> None:
        if exc_type is not None:
            self._rollback()
            return
        try:
            self._conn.execute("COMMIT")
        except BaseException:
            self._rollback()
            raise
