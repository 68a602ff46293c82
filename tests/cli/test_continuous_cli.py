"""The command line with any-angle, sampling, roadmap and field planners."""

from __future__ import annotations

import json

import numpy as np
import pytest

from navlab.cli.app import main
from navlab.core.grid import GridMap
from navlab.io import read_scenarios, save_map
from navlab.io.builtin import data_path

ARENA = data_path("arena.map")
SCEN = read_scenarios(data_path("arena.map.scen"))


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("args, fragment", [
    (["-a", "rrt", "--seed", "x"], "'x' is not a valid integer"),
    (["-a", "rrt", "--seed", "1.5"], "'1.5' is not a valid integer"),
    (["-a", "rrt", "--seed", "-3"], "seed must be a non-negative integer, got -3"),
    (["-a", "rrt-star", "--iterations", "0"], "iterations must be an integer >= 1, got 0"),
    (["-a", "rrt-star", "--iterations", "many"], "'many' is not a valid integer"),
    (["-a", "prm", "-o", "connection=all"],
     "unknown connection 'all'; choose one of knn, radius, star"),
    (["-a", "prm", "-o", "k=0"], "k must be an integer >= 1, got 0"),
    (["-a", "rrt", "-o", "step=-1"], "step must be a number > 0, got -1"),
    (["-a", "rrt", "-o", "goal_bias=2"], "goal_bias must be a number >= 0 and <= 1, got 2"),
    (["-a", "potential-field", "-o", "eta=zero"], "eta must be a number > 0, got 'zero'"),
    (["-a", "rrt", "-o", "frobnicate=1"], "unknown option(s) frobnicate"),
    (["-a", "rrt", "-o", "step"], "--option: expected KEY=VALUE, got 'step'"),
    (["-a", "rrt", "-o", "seed=3"], "--option seed=3: use the --seed flag"),
])
def test_bad_values_exit_2_with_one_line(capsys, args, fragment):
    code, out, err = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", *args)
    assert code == 2 and out == ""
    assert fragment in one_line_error(err)


def test_json_has_fractional_waypoints_and_the_sampling_measures(capsys):
    s = SCEN[60]
    code, out, _ = run(capsys, "plan", ARENA, "-s", f"{s.start[0]},{s.start[1]}", "-g",
                       f"{s.goal[0]},{s.goal[1]}", "-a", "rrt-star", "--seed", "4",
                       "--iterations", "500", "--json")
    d = json.loads(out)
    assert code == 0 and d["found"] and d["options"]["seed"] == 4
    assert d["path"][0] == [float(v) for v in s.start] and d["path"][-1] == [float(v) for v in s.goal]
    assert any(x != int(x) or y != int(y) for x, y in d["path"])
    for key in ("samples", "collision_checks", "time_to_first_ms", "cost_history"):
        assert key in d
    assert d["samples"] == 500 and d["collision_checks"] >= d["samples"] - 1
    assert d["optimal"] is False
    again = json.loads(run(capsys, "plan", ARENA, "-s", f"{s.start[0]},{s.start[1]}", "-g",
                           f"{s.goal[0]},{s.goal[1]}", "-a", "rrt-star", "--seed", "4",
                           "--iterations", "500", "--json")[1])
    assert again["path"] == d["path"] and again["cost"] == d["cost"]


def test_local_minimum_exits_1_with_the_place(capsys, tmp_path):
    occ = np.zeros((31, 41), bool)
    occ[8:23, 26] = occ[8, 16:27] = occ[22, 16:27] = True
    m = tmp_path / "u.npy"
    save_map(GridMap.from_occupancy(occ), m)
    code, out, _ = run(capsys, "plan", m, "-s", "4,15", "-g", "36,15", "-a",
                       "potential-field", "--json")
    d = json.loads(out)
    assert code == 1 and d["status"] == "local_minimum" and d["stall_at"] is not None
    assert d["notes"][0].startswith("local minimum at ")
    code, out, _ = run(capsys, "plan", m, "-s", "4,15", "-g", "36,15", "-a",
                       "navigation-function")
    assert code == 0 and "navigation-function: found" in out


def test_world_and_radius_give_metres(capsys):
    code, out, _ = run(capsys, "plan", "builtin:arena", "--world", "-s", "0.25,0.25",
                       "-g", "2.75,2.75", "--radius", "0.15", "-a", "theta-star", "--json")
    d = json.loads(out)
    assert code == 0 and d["found"] and len(d["path_xy"]) == len(d["path"])
    assert d["metrics"]["collision_free"] and d["min_clearance_m"] > 0.15


def test_compare_shows_every_family_and_draws_trees(capsys, tmp_path):
    png = tmp_path / "c.png"
    names = "astar,theta-star,rrt,rrt-star,prm,visibility-graph,voronoi,potential-field"
    code, out, _ = run(capsys, "compare", ARENA, "-s", "2,6", "-g", "36,40", "--algorithms",
                       names, "--seed", "1", "--iterations", "400", "--plot", png)
    assert code == 0 and png.stat().st_size > 20_000
    for fam in ("graph", "any-angle", "sampling", "roadmap", "field"):
        assert f" {fam} " in out
    code, out, _ = run(capsys, "compare", ARENA, "-s", "2,6", "-g", "36,40", "--algorithms",
                       names, "--seed", "1", "--iterations", "400", "--json")
    rows = {r["algorithm"]: r for r in json.loads(out)["results"]}
    assert rows["rrt"]["samples"] > 0 and "samples" not in rows["astar"]


def test_planners_lists_the_capabilities(capsys):
    code, out, _ = run(capsys, "planners", "--json")
    rows = {r["name"]: r for r in json.loads(out)}
    assert code == 0 and rows["rrt-star"]["anytime"] and rows["rrt-star"]["seeded"]
    assert rows["theta-star"]["continuous"] and not rows["astar"]["continuous"]
    assert rows["prm"]["options"]["connection"] == "star"


def test_bench_never_claims_a_sampling_planner_matched_the_optimum(capsys, tmp_path):
    scen = data_path("arena.map.scen")
    code, out, _ = run(capsys, "bench", scen, "-a", "rrt,theta-star,visibility-graph",
                       "--limit", "5", "--json")
    rows = [json.loads(ln) for ln in out.splitlines()]
    assert code == 0 and len(rows) == 15
    assert all(r["claims_optimal"] is False and r["matches_optimal"] is None for r in rows)
