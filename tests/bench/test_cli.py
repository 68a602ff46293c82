"""navlab bench / navlab report from the command line: output, exit codes, kill and resume."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from navlab.bench.store import ROW_FIELDS
from navlab.cli.app import main
from navlab.io import read_scenarios, write_scenarios

from .conftest import make_suite


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_json_lines_one_per_query(capsys, small_scen, tmp_path):
    code, out, err = run(capsys, "bench", small_scen, "-a", "astar,bfs", "--json",
                         "--db", tmp_path / "r.sqlite")
    assert code == 0 and err == ""  # no progress bar: stderr is not a terminal
    rows = [json.loads(ln) for ln in out.splitlines()]
    assert len(rows) == 60
    for key in ("map", "start", "goal", "optimal", "cost", "algorithm", "expanded", "time_ms",
                "bucket", "suboptimality", "path_cells", "generated", "max_frontier",
                "matches_optimal", "claims_optimal", "line", "scen", "run", "status"):
        assert key in rows[0], key
    astar = [r for r in rows if r["algorithm"] == "astar"]
    assert all(r["matches_optimal"] is True and abs(r["cost"] - r["optimal"]) < 1e-6
               for r in astar)
    assert all(r["map"] == "rnd.map" and len(r["start"]) == 2 for r in rows)
    assert {r["matches_optimal"] for r in rows if r["algorithm"] == "bfs"} == {None}
    # the same command again: everything is stored, every row is printed once more
    code, out2, _ = run(capsys, "bench", small_scen, "-a", "bfs,astar", "--json",
                        "--db", tmp_path / "r.sqlite")
    rows2 = [json.loads(ln) for ln in out2.splitlines()]
    key = lambda r: (r["line"], r["algorithm"])  # noqa: E731
    assert code == 0 and sorted(map(key, rows2)) == sorted(map(key, rows))
    assert {r["session"] for r in rows2} == {1}


def test_text_output_filters_and_forced_progress(capsys, small_scen):
    rows = read_scenarios(small_scen)
    top = max(r.bucket for r in rows)
    code, out, err = run(capsys, "bench", small_scen, "-a", "dijkstra", "--buckets", str(top),
                         "--json")
    assert {json.loads(ln)["bucket"] for ln in out.splitlines()} == {top}
    assert len(out.splitlines()) == sum(r.bucket == top for r in rows)
    code, out, err = run(capsys, "bench", small_scen, "-a", "dijkstra", "--limit", "4",
                         "--buckets", f"0-{top}", "--progress")
    assert code == 0
    assert "4 queries" in out and "rnd.map" in out and "dijkstra" in out
    assert "matched the published optimum (4 queries)" in out
    assert "not stored" in out
    assert "4/4" in err and "q/s" in err


def test_a_missed_optimum_exits_4_and_is_listed(capsys, small_scen):
    rows = read_scenarios(small_scen)
    s = rows[3]
    rows[3] = s.__class__(s.bucket, s.map, s.width, s.height, s.start, s.goal, s.optimal + 1.0)
    write_scenarios(small_scen, rows)
    code, out, _ = run(capsys, "bench", small_scen, "-a", "astar,greedy")
    assert code == 4
    assert "1 query missed the published optimum" in out
    assert f"rnd-random-1.scen:5 astar: cost {s.optimal:.8f}, published {s.optimal + 1:.8f}" in out
    code, out, err = run(capsys, "bench", small_scen, "-a", "astar", "--json")
    assert code == 4 and len(out.splitlines()) == len(rows)
    assert "1 query missed the published optimum" in one_line(err)


@pytest.mark.parametrize("args, message", [
    (["-a", "astar,nope"], "unknown algorithm 'nope'"),
    (["--buckets", "1-"], "--buckets: expected a list"),
    (["--limit", "0"], "--limit must be a positive integer, got 0"),
    (["--workers", "2", "--processes", "2"], "at most one of --workers"),
    (["--processes", "0"], "--processes must be a positive integer"),
    (["--time-limit", "-1"], "--time-limit must be a positive number"),
    (["--chunk", "0"], "--chunk must be a positive integer"),
    (["--workers", "x"], "'x' is not a valid integer"),
])
def test_bad_arguments_exit_2_with_one_line(capsys, small_scen, args, message):
    code, _, err = run(capsys, "bench", small_scen, *args)
    assert code == 2 and message in one_line(err)


def test_bad_files_exit_2_naming_file_and_line(capsys, tmp_path, small_scen):
    bad = tmp_path / "bad.scen"
    bad.write_text("version 1\n0\trnd.map\t32\t24\t1\t1\t99\t1\t3.0\n")
    code, _, err = run(capsys, "bench", bad)
    assert code == 2 and "bad.scen:2: goal 99,1 lies outside the 32x24 map" in one_line(err)
    code, _, err = run(capsys, "bench", tmp_path / "none.scen")
    assert code == 2 and "none.scen: no such file" in one_line(err)
    code, _, err = run(capsys, "bench", small_scen, "--db", tmp_path / "no" / "r.sqlite")
    assert code == 2 and "does not exist" in one_line(err)
    code, _, err = run(capsys, "bench", small_scen, "--map-dir", tmp_path / "nodir")
    assert code == 2 and "--map-dir" in one_line(err)


def test_workers_without_dask_exit_2(capsys, small_scen, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    code, _, err = run(capsys, "bench", small_scen, "--workers", "2")
    assert code == 2 and "pip install 'navlab[dask]'" in one_line(err)
    code, _, err = run(capsys, "bench", small_scen, "--scheduler", "tcp://127.0.0.1:1")
    assert code == 2 and "need dask.distributed" in one_line(err)


def test_workers_runs_on_a_local_dask_cluster(capsys, small_scen, tmp_path):
    pytest.importorskip("distributed")
    db = tmp_path / "d.sqlite"
    code, out, err = run(capsys, "bench", small_scen, "-a", "astar,dijkstra", "--workers", "2",
                         "--chunk", "5", "--db", db, "--json")
    assert code == 0, err
    rows = [json.loads(ln) for ln in out.splitlines()]
    assert len(rows) == 60 and all(r["matches_optimal"] for r in rows)
    conn = sqlite3.connect(db)
    (executor,), = conn.execute("SELECT executor FROM sessions").fetchall()
    assert executor.startswith("dask:local:2")
    conn.close()


# ------------------------------------------------------------- kill and resume
def _count(db):
    try:
        conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        try:
            return conn.execute("SELECT COUNT(*) FROM results").fetchone()[0]
        finally:
            conn.close()
    except sqlite3.OperationalError:  # not created yet
        return 0


def _bench_cmd(scen, db, *extra):
    return [sys.executable, "-m", "navlab", "bench", str(scen), "-a", "dijkstra,astar,bfs",
            "--db", str(db), "--no-progress", *extra]


def _stored(db):
    conn = sqlite3.connect(db)
    conn.row_factory = sqlite3.Row
    rows = [dict(r) for r in conn.execute("SELECT * FROM results")]
    sessions = [dict(r) for r in conn.execute("SELECT * FROM sessions ORDER BY session")]
    runs = [dict(r) for r in conn.execute("SELECT * FROM runs")]
    ok = conn.execute("PRAGMA integrity_check").fetchone()[0]
    conn.close()
    return rows, sessions, runs, ok


def _kill_part_way(scen, db, sig, min_rows=40):
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(_bench_cmd(scen, db), env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while _count(db) < min_rows:
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
        assert time.monotonic() < deadline, "the run never wrote rows"
        time.sleep(0.005)
    os.kill(proc.pid, sig)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err.decode()


def test_kill_minus_9_part_way_then_resume(tmp_path):
    scen = make_suite(tmp_path, size=(60, 60), lines=500, density=0.25, seed=5)
    total = 500 * 3
    db = tmp_path / "k.sqlite"
    rc, _ = _kill_part_way(scen, db, signal.SIGKILL)
    assert rc == -signal.SIGKILL
    rows, sessions, runs, ok = _stored(db)
    assert ok == "ok"
    assert 40 <= len(rows) < total, len(rows)
    # whole rows only: every field a runner writes is there and sane
    for r in rows:
        assert all(r[f] is not None for f in ROW_FIELDS if f not in
                   ("cost", "suboptimality", "length", "matches_optimal")), r
        assert r["status"] == "found" and r["cost"] > 0 and r["time_ms"] >= 0
    assert [s["outcome"] for s in sessions] == ["running"] and sessions[0]["ended_at"] is None
    assert runs[0]["finished_at"] is None and runs[0]["total"] == total
    before = {(r["line"], r["algorithm"]): (r["cost"], r["expanded"]) for r in rows}

    done = subprocess.run(_bench_cmd(scen, db, "--json"), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    printed = [json.loads(ln) for ln in done.stdout.splitlines()]
    rows, sessions, runs, ok = _stored(db)
    keys = [(r["scen"], r["line"], r["algorithm"]) for r in rows]
    assert ok == "ok" and len(keys) == len(set(keys)) == total
    assert len(printed) == total and len({(r["line"], r["algorithm"]) for r in printed}) == total
    assert [s["outcome"] for s in sessions] == ["running", "complete"]
    assert runs[0]["finished_at"] is not None
    assert {r["session"] for r in rows} == {1, 2}
    after = {(r["line"], r["algorithm"]): (r["cost"], r["expanded"]) for r in rows}
    assert all(after[k] == v for k, v in before.items())  # finished rows untouched
    # the same results as a clean run
    fresh = tmp_path / "fresh.sqlite"
    assert subprocess.run(_bench_cmd(scen, fresh), capture_output=True, timeout=300).returncode == 0
    clean, _, _, _ = _stored(fresh)
    assert after == {(r["line"], r["algorithm"]): (r["cost"], r["expanded"]) for r in clean}


def test_ctrl_c_exits_130_and_marks_the_session(tmp_path):
    scen = make_suite(tmp_path, size=(60, 60), lines=500, density=0.25, seed=6)
    db = tmp_path / "i.sqlite"
    rc, err = _kill_part_way(scen, db, signal.SIGINT)
    assert rc == 130 and "interrupted" in err, (rc, err[-3000:])
    rows, sessions, _, ok = _stored(db)
    assert ok == "ok" and [s["outcome"] for s in sessions] == ["interrupted"]
    assert 40 <= len(rows) < 1500


# ---------------------------------------------------------------------- report
def test_report_renders_tables_and_plots_from_a_real_run(capsys, small_scen, tmp_path):
    db = tmp_path / "r.sqlite"
    other = make_suite(tmp_path, name="other", size=(20, 20), lines=12, seed=3)
    assert run(capsys, "bench", small_scen, other, "--db", db,
               "-a", "astar,greedy,dfs")[0] == 0
    code, out, err = run(capsys, "report", db, "--out", tmp_path / "rep")
    assert code == 0, err
    assert "rnd.map" in out and "other.map" in out and "greedy" in out and "30/30" in out
    files = {p.name: p for p in (tmp_path / "rep").iterdir()}
    assert set(files) == {"report.md", "summary.csv", "buckets.csv", "time_vs_length.png",
                          "expanded_vs_length.png"}
    md = files["report.md"].read_text()
    assert "## Summary per map and planner" in md and "| rnd.map" in md and "![time]" in md
    summary = files["summary.csv"].read_text().splitlines()
    assert summary[0].startswith("map,algorithm,queries,solved,mean ms,median ms")
    assert len(summary) == 1 + 2 * 3
    buckets = files["buckets.csv"].read_text().splitlines()
    assert buckets[0] == "map,algorithm,bucket,queries,solved,mean subopt,max subopt,median ms"
    for name in ("time_vs_length.png", "expanded_vs_length.png"):
        assert files[name].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert files[name].stat().st_size > 10_000
    # default folder beside the database; a run-id prefix
    code, out, _ = run(capsys, "report", db, "--run", out.split()[1][:6].rstrip(":"))
    assert code == 0 and (tmp_path / "r-report" / "report.md").is_file()


def test_report_bad_input_exits_2(capsys, tmp_path):
    code, _, err = run(capsys, "report", tmp_path / "none.sqlite")
    assert code == 2 and "none.sqlite: no such file" in one_line(err)
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"junk" * 100)
    code, _, err = run(capsys, "report", junk)
    assert code == 2 and "not a navlab results database" in one_line(err)
    from navlab.bench import ResultStore

    ResultStore(tmp_path / "empty.sqlite").close()
    code, _, err = run(capsys, "report", tmp_path / "empty.sqlite")
    assert code == 2 and "no benchmark results" in one_line(err)
    code, _, err = run(capsys, "report", tmp_path / "empty.sqlite", "--run", "zz")
    assert code == 2 and "--run zz" in one_line(err)


def test_report_keeps_two_runs_apart_and_counts_match_the_scenario_files(
        capsys, small_scen, tmp_path):
    db = tmp_path / "r.sqlite"
    assert run(capsys, "bench", small_scen, "-a", "astar", "--db", db)[0] == 0
    # a second run into the same file: another planner set, so another run id
    assert run(capsys, "bench", small_scen, "-a", "astar,greedy", "--db", db)[0] == 0
    lines = len(read_scenarios(small_scen))
    code, out, err = run(capsys, "report", db, "--out", tmp_path / "rep")
    assert code == 0, err
    # each run's own line: its lines times its planners, never the two runs summed
    assert f"{lines}/{lines} queries" in out and f"{2 * lines}/{2 * lines} queries" in out
    summary = (tmp_path / "rep" / "summary.csv").read_text().splitlines()
    head = summary[0].split(",")
    assert head[:3] == ["run", "map", "algorithm"]
    body = [dict(zip(head, ln.split(","), strict=True)) for ln in summary[1:]]
    # astar twice (once per run), greedy once; never one row of both runs summed
    assert sorted(r["algorithm"] for r in body) == ["astar", "astar", "greedy"]
    assert {r["queries"] for r in body} == {str(lines)}
    assert len({r["run"] for r in body}) == 2
    # one run asked for: no run column, the scenario file's count
    rid = next(r["run"] for r in body if r["algorithm"] == "greedy")
    assert run(capsys, "report", db, "--run", rid, "--out", tmp_path / "one")[0] == 0
    one = (tmp_path / "one" / "summary.csv").read_text().splitlines()
    assert one[0].startswith("map,algorithm,queries") and len(one) == 1 + 2
    assert all(ln.split(",")[2] == str(lines) for ln in one[1:])
