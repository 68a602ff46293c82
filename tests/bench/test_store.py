"""The SQLite store: schema, unique rows, sessions, refusal of foreign files."""

from __future__ import annotations

import sqlite3

import pytest

from navlab import MapFormatError
from navlab.bench.store import RESULT_COLUMNS, ROW_FIELDS, SCHEMA_VERSION, ResultStore


def _row(line, algorithm="astar", **kw):
    r = {c: 0 for c in ROW_FIELDS}
    r.update(scen="/s.scen", line=line, algorithm=algorithm, map="m.map", map_file="/m.map",
             optimal=1.0, status="found", cost=1.0, worker="w", finished_at="t")
    r.update(kw)
    return r


def test_rows_are_unique_per_run_line_planner(tmp_path):
    db = tmp_path / "r.sqlite"
    with ResultStore(db) as st:
        s1 = st.begin_run("run1", {"a": 1}, total=3, executor="serial")
        assert st.add_rows("run1", s1, [_row(2), _row(2, "bfs")]) == 2
        assert st.add_rows("run1", s1, [_row(2, cost=5.0), _row(3)]) == 1
        assert st.done_keys("run1") == {("/s.scen", 2, "astar"), ("/s.scen", 2, "bfs"),
                                        ("/s.scen", 3, "astar")}
        st.end_session("run1", s1, "complete")
        rows = list(st.iter_rows())
        assert [r["cost"] for r in rows if r["line"] == 2 and r["algorithm"] == "astar"] == [1.0]
        (run,) = st.runs()
        assert run["done"] == 3 and run["finished_at"] and run["params"] == {"a": 1}
        assert run["navlab_version"] and set(run["machine"]) >= {"host", "cpus"}
        s2 = st.begin_run("run1", {"a": 1}, total=3, executor="processes:2")
        assert s2 == 2 and [s["outcome"] for s in st.sessions("run1")] == ["complete", "running"]
    conn = sqlite3.connect(db)
    with pytest.raises(sqlite3.IntegrityError):  # the key itself refuses a duplicate
        conn.execute("INSERT INTO results SELECT * FROM results LIMIT 1")
    cols = [r[1] for r in conn.execute("PRAGMA table_info(results)")]
    assert cols == [c for c, _ in RESULT_COLUMNS]
    conn.close()


def test_an_unfinished_run_has_no_finished_at(tmp_path):
    with ResultStore(tmp_path / "r.sqlite") as st:
        s = st.begin_run("r", {}, total=2, executor="serial")
        st.add_rows("r", s, [_row(2)])
        st.end_session("r", s, "complete")
        assert st.runs()[0]["finished_at"] is None


def test_foreign_or_newer_files_are_refused(tmp_path):
    text = tmp_path / "notes.sqlite"
    text.write_text("hello, not sqlite at all " * 20)
    with pytest.raises(MapFormatError, match="not a navlab results database"):
        ResultStore(text)
    other = tmp_path / "other.sqlite"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE t (x)")
    conn.commit()
    conn.close()
    with pytest.raises(MapFormatError, match="no meta table"):
        ResultStore(other)
    newer = tmp_path / "newer.sqlite"
    ResultStore(newer).close()
    conn = sqlite3.connect(newer)
    conn.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION + 1),))
    conn.commit()
    conn.close()
    with pytest.raises(MapFormatError, match="schema version"):
        ResultStore(newer)
    with pytest.raises(MapFormatError, match="no such file"):
        ResultStore(tmp_path / "absent.sqlite", create=False)
