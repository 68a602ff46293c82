"""The command line: output, JSON fields, exit codes and one-line errors."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from navlab.cli.app import main
from navlab.io import read_scenarios
from navlab.io.builtin import data_path
from navlab.planners import registry

ARENA = data_path("arena.map")
SCEN = read_scenarios(data_path("arena.map.scen"))


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture
def walled(tmp_path):
    p = tmp_path / "walled.map"
    p.write_text("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n")
    return p


def test_plan_json_matches_published_optimum(capsys):
    s = SCEN[100]
    code, out, err = run(capsys, "plan", ARENA, "--start", f"{s.start[0]},{s.start[1]}",
                         "--goal", f"{s.goal[0]},{s.goal[1]}", "--json")
    assert code == 0, err
    d = json.loads(out)
    for key in ("algorithm", "found", "cost", "path", "expanded", "time_ms", "generated",
                "max_frontier", "status", "length", "steps"):
        assert key in d
    assert d["algorithm"] == "astar" and d["found"] is True and d["status"] == "found"
    assert abs(d["cost"] - s.optimal) < 1e-6
    assert d["path"][0] == list(s.start) and d["path"][-1] == list(s.goal)
    assert isinstance(d["expanded"], int) and d["steps"] == len(d["path"]) - 1


@pytest.mark.parametrize("name", registry.names())
def test_every_registered_algorithm_runs_from_the_cli(capsys, name):
    s = SCEN[60]
    code, out, _ = run(capsys, "plan", ARENA, "-s", f"{s.start[0]},{s.start[1]}",
                       "-g", f"{s.goal[0]},{s.goal[1]}", "-a", name, "--json")
    d = json.loads(out)
    spec = registry.get(name)
    if spec.complete or spec.seeded:  # complete, or probabilistically complete
        assert code == 0 and d["found"] and d["algorithm"] == name
    else:  # a potential field may stall: exit 1 with its status, never an error
        assert (code, d["found"]) in ((0, True), (1, False)) and d["algorithm"] == name
        assert d["status"] in ("found", "local_minimum")
    if d["optimal"]:
        assert abs(d["cost"] - s.optimal) < 1e-6


def test_plan_text_output(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "--start", "19,26", "--goal", "19,29")
    assert code == 0
    assert "astar: found" in out and "cost      3" in out and "19,26 19,27 19,28 19,29" in out


def test_no_path_exits_1_and_still_prints_json(capsys, walled):
    code, out, _ = run(capsys, "plan", walled, "--start", "0,0", "--goal", "4,2", "--json")
    d = json.loads(out)
    assert code == 1 and d["found"] is False and d["path"] == [] and d["cost"] is None
    assert d["status"] == "no_path"


def test_budget_exit_3(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "--start", "1,10", "--goal", "40,40",
                       "--max-expansions", "5", "--json")
    assert code == 3 and json.loads(out)["status"] == "expansion_limit"


@pytest.mark.parametrize("args, fragment", [
    (["--start", "2,0", "--goal", "4,2"], "start 2,0 is on an obstacle"),
    (["--start", "0,0", "--goal", "2,1"], "goal 2,1 is on an obstacle"),
    (["--start", "9,0", "--goal", "4,2"], "start 9,0 is outside the 5x3 map"),
    (["--start", "0,0", "--goal", "4,-1"], "goal 4,-1 is outside the 5x3 map"),
    (["--start", "0,0", "--goal", "4,2", "-a", "astra"], "unknown algorithm 'astra'"),
    (["--start", "0,0", "--goal", "4,2", "--weight", "0.5"], "weight must be a number >= 1, got 0.5"),
    (["--start", "0,0", "--goal", "4,2", "--heuristic", "l2"], "unknown heuristic 'l2'"),
    (["--start", "0,0", "--goal", "4,2", "--connectivity", "6"], "connectivity must be 4 or 8, got 6"),
    (["--start", "0,0", "--goal", "4,2", "--diagonal-cost", "0.5"], "diagonal_cost must be"),
    (["--start", "0;0", "--goal", "4,2"], "--start: expected X,Y (two integers), got '0;0'"),
    (["--start", "0,0", "--goal", "4,2", "--plot", "out.txt"], "--plot out.txt"),
    (["--start", "0,0", "--goal", "4,2", "--time-limit", "-1"], "time_limit"),
    (["--start", "0,0"], "Missing option '--goal'"),
    (["--start", "0,0", "--goal", "4,2", "--frobnicate"], "--frobnicate"),
])
def test_bad_input_exits_2_with_one_line(capsys, walled, args, fragment):
    code, out, err = run(capsys, "plan", walled, *args)
    assert code == 2
    line = one_line_error(err)
    assert fragment in line, line
    assert out == ""


@pytest.mark.parametrize("text, fragment", [
    ("type octile\nheight 3\nwidth 5\nmap\n..@..\n..x..\n..@..\n", ":6:"),
    ("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@.\n..@..\n", ":6:"),
    ("type octile\nheigth 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n", ":2:"),
    ("type hex\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n", ":1:"),
    ("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n", "walled.map"),
])
def test_malformed_map_exits_2_naming_file_and_line(capsys, tmp_path, text, fragment):
    p = tmp_path / "walled.map"
    p.write_text(text)
    code, _, err = run(capsys, "plan", p, "--start", "0,0", "--goal", "4,2")
    assert code == 2
    line = one_line_error(err)
    assert str(p) in line and fragment in line, line


def test_missing_map_file(capsys, tmp_path):
    code, _, err = run(capsys, "plan", tmp_path / "nope.map", "--start", "0,0", "--goal", "1,1")
    assert code == 2 and "nope.map" in one_line_error(err)


def test_plan_plot_writes_png(capsys, tmp_path):
    png = tmp_path / "pics" / "a.png"
    code, out, _ = run(capsys, "plan", ARENA, "-s", "1,10", "-g", "40,40", "--plot", png)
    assert code == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture: {png}" in out


def test_compare_table_json_and_plot(capsys, tmp_path):
    code, out, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40")
    assert code == 0
    for name in registry.names():
        assert f"\n{name} " in out
    code, out, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40", "--json",
                       "--algorithms", "astar,dijkstra,bfs")
    d = json.loads(out)
    assert [r["algorithm"] for r in d["results"]] == ["astar", "dijkstra", "bfs"]
    costs = {r["algorithm"]: r["cost"] for r in d["results"]}
    assert math.isclose(costs["astar"], costs["dijkstra"])
    png = tmp_path / "c.png"
    code, _, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40", "--plot", png)
    assert code == 0 and png.stat().st_size > 10_000


def test_compare_names_each_planner_it_leaves_out_and_why(capsys):
    code, out, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40",
                       "--corner-cutting")
    assert code == 0 and "\njps " not in out
    assert "left out: jps: needs diagonal moves without corner cutting" in out
    code, out, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40",
                       "--corner-cutting", "--json")
    d = json.loads(out)
    ran = {r["algorithm"] for r in d["results"]}
    gone = {x["algorithm"] for x in d["left_out"]}
    # every registered planner is either run or named with its reason, never both
    assert ran | gone == set(registry.names()) and not ran & gone and gone == {"jps"}
    code, out, _ = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40", "--json")
    assert json.loads(out)["left_out"] == []


def test_compare_unknown_algorithm(capsys):
    code, _, err = run(capsys, "compare", ARENA, "-s", "1,10", "-g", "40,40",
                       "--algorithms", "astar,nope")
    assert code == 2 and "unknown algorithm 'nope'" in one_line_error(err)


def test_compare_no_path_exits_1(capsys, walled):
    code, out, _ = run(capsys, "compare", walled, "-s", "0,0", "-g", "4,2", "--json")
    assert code == 1
    assert not any(r["found"] for r in json.loads(out)["results"])


def test_planners_listing(capsys):
    code, out, _ = run(capsys, "planners", "--json")
    rows = json.loads(out)
    assert code == 0 and [r["name"] for r in rows] == registry.names()
    assert next(r for r in rows if r["name"] == "astar")["options"] == {
        "heuristic": "auto", "weight": 1.0, "tie_break": "auto"}


def test_demo_writes_pictures_and_report(capsys, tmp_path):
    code, out, _ = run(capsys, "demo", "--out", tmp_path / "d")
    assert code == 0
    files = sorted(p.name for p in (tmp_path / "d").iterdir())
    assert files == sorted([
        "mdp-arena.png", "movingai-arena.png", "report.md", "robot-arena.png",
        "study-scenario-1-movingai-model.png", "study-scenario-1-study-model.png",
        "study-scenario-2-movingai-model.png", "study-scenario-2-study-model.png",
    ])
    assert "matches the published optimum on 130 of 130 arena problems" in out
    assert "mdp-policy" in out and "astar-open-loop" in out
    assert "study-scenario-1" in out and "study-scenario-2" in out
    assert (tmp_path / "d" / "report.md").read_text().count("planner") >= 4


def test_python_dash_m_and_console_script(tmp_path):
    r = subprocess.run([sys.executable, "-m", "navlab", "plan", str(ARENA), "--start", "19,26",
                        "--goal", "19,29", "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["cost"] == 3.0
    r = subprocess.run([sys.executable, "-m", "navlab", "plan", str(ARENA), "--start", "0,0",
                        "--goal", "19,29"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stderr.strip() == "navlab: error: start 0,0 is on an obstacle"


def test_version_and_help(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and "navlab" in out
    code, out, _ = run(capsys, "plan", "--help")
    assert code == 0 and "--corner-cutting" in out and "--diagonal-cost" in out
