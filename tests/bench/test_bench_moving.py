"""benchmarks/bench_moving.py: its controller list, tables, target lines and a tiny run.

(The scenario families themselves are checked in tests/sim/test_moving_scenarios.py.)
"""

from __future__ import annotations

import json

from navlab.local import registry
from tests.sim.test_moving_scenarios import load_bench


def test_controllers_default_to_every_registered_one_the_dwa_once_per_objective():
    bench = load_bench()
    specs = bench.controller_specs(None)
    names = [n for n, _ in specs]
    assert set(names) == set(registry.names())
    objectives = dict(registry.get("dwa").choices)["objective"]
    assert [p for n, p in specs if n == "dwa"] == [{"objective": o} for o in objectives]
    assert bench.controller_specs(["dwa:objective=global,horizon=2.5"]) == [
        ("dwa", {"objective": "global", "horizon": 2.5})]
    assert bench.label("dwa", {"objective": "global"}, "oracle") == "dwa (global) / oracle"


def _summary(bench, collided, succeeded, n=50):
    runs = [{"success": k < succeeded, "reason": "goal reached" if k < succeeded else "collision",
             "collisions": int(k >= n - collided), "time_s": 20.0, "min_gap_m": 0.3,
             "step_ms": 0.5} for k in range(n)]
    return bench.summarize(runs)


def test_targets_line_reads_the_issue_26_thresholds():
    bench = load_bench()
    registered = ["dwa", "vo"]
    rows = {"dwa (classic)": _summary(bench, 0, 48), "dwa (global)": _summary(bench, 1, 49),
            "vo": _summary(bench, 0, 47)}
    line = bench.targets("crowd-10", rows, registered)
    assert "dwa (classic): met" in line and "dwa (global): NOT met" in line
    assert "vo: NOT met" in line and "orca: not registered" in line
    # crowds of 20 allow 1% (here 1 run in 100)
    rows = {"dwa (classic)": _summary(bench, 1, 97, n=100)}
    assert "dwa (classic): met" in bench.targets("crowd-20", rows, ["dwa"])
    assert "dwa (classic): NOT met" in bench.targets("crowd-10", rows, ["dwa"])


def test_a_tiny_run_prints_a_table_per_family_and_the_peer_as_not_installed(
        capsys, tmp_path, monkeypatch):
    bench = load_bench()
    monkeypatch.setattr(bench, "irsim_installed", lambda: False)
    out_json = tmp_path / "m.json"
    code = bench.main(["--variants", "1", "--families", "crossing,crowd-5", "--controllers",
                       "pure-pursuit", "--prediction", "oracle", "--no-timing", "--json",
                       str(out_json)])
    assert code == 0
    out = capsys.readouterr().out
    assert "## crossing (1 variants)" in out and "## crowd-5 (1 variants)" in out
    assert "| controller | collisions | success |" in out
    assert "IR-SIM rvo | not installed" in out
    assert "load average" in out and "targets (collisions none" in out
    data = json.loads(out_json.read_text())
    assert {r["family"] for r in data["runs"]} == {"crossing", "crowd-5"}
    assert set(data["summary"]["crossing"]) <= {"pure-pursuit", "pure-pursuit / oracle"}
    # the same runs again: the same outcomes (a run is a pure function of scenario and seed)
    again = [bench._task(("crossing", 0, 0, "pure-pursuit", {}, "astar", None, None))
             for _ in range(2)]
    for r in again:
        r.pop("step_ms")
    assert again[0] == again[1]


def test_step_timings_print_the_dwa_and_tracker_targets_read_from_their_numbers():
    import re

    bench = load_bench()
    lines = bench.step_timings(repeat=1)
    assert len(lines) == 3
    for line, limit in zip(lines, (1.0, 1.0, 0.3), strict=True):
        m = re.search(r": ([0-9.]+) ms .*target <= ([0-9.]+) ms: (met|NOT met)\)$", line)
        assert m, line
        ms, target, verdict = float(m[1]), float(m[2]), m[3]
        assert ms > 0 and target == limit
        assert verdict == ("met" if ms <= limit else "NOT met")
    assert "DWA (classic)" in lines[0] and "DWA (global)" in lines[1]
    assert "360 beams" in lines[2]
