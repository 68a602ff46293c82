"""``navlab plan`` with robot options: metres, objectives, post-processing, export, errors."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml

from navlab.cli.app import main
from navlab.core.grid import GridMap
from navlab.io import save_map
from navlab.io.builtin import arena_room, data_path
from tests.reference import point_clearance, sample

ARENA_ROOM = "builtin:arena"
QUERY = ["--world", "-s", "0.25,0.25", "-g", "2.75,2.75", "--radius", "0.15"]


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_world_query_reports_metres_and_keeps_every_plan_field(capsys):
    code, out, err = run(capsys, "plan", ARENA_ROOM, *QUERY, "--objective", "safest", "--json")
    assert code == 0, err
    d = json.loads(out)
    for key in ("algorithm", "status", "found", "cost", "length", "steps", "path", "expanded",
                "generated", "max_frontier", "time_ms", "optimal", "options", "notes", "map"):
        assert key in d
    assert d["objective"] == "safest" and d["radius_m"] == 0.15
    assert d["start_xy"] == [0.25, 0.25] and d["goal_xy"] == [2.75, 2.75]
    assert len(d["path_xy"]) == len(d["path"]) and d["length_m"] == pytest.approx(d["length"] * 0.05)
    assert d["min_clearance_m"] == pytest.approx(d["bottleneck_m"])
    assert d["mean_clearance_m"] > d["min_clearance_m"] > 0.15
    # the robot's disc stays clear of every obstacle along the path, walls included
    sc = arena_room()
    pts = sc.grid.world_to_point(np.array(d["path_xy"]))
    assert point_clearance(sample(pts, 0.01), sc.grid.occupancy).min() * 0.05 > 0.15


def test_objectives_in_text(capsys):
    lengths = {}
    for objective in ("shortest", "balanced", "safest"):
        code, out, _ = run(capsys, "plan", ARENA_ROOM, *QUERY, "--objective", objective)
        assert code == 0
        assert f"objective {objective}: robot radius 0.15 m" in out
        assert "clearance min" in out and "mean" in out
        line = next(ln for ln in out.splitlines() if ln.startswith("  length") and ln.endswith(" m")
                    and "cells" not in ln)
        lengths[objective] = float(line.split()[1])
    assert lengths["shortest"] < lengths["balanced"] < lengths["safest"]


def test_post_processing_and_export(capsys, tmp_path):
    files = {s: tmp_path / f"w.{s}" for s in ("csv", "json", "yaml")}
    for f in files.values():
        code, out, err = run(capsys, "plan", ARENA_ROOM, *QUERY, "--objective", "safest",
                             "--simplify", "--smooth", "--min-spacing", "0.25", "--export", f,
                             "--frame-id", "map", "--json")
        assert code == 0, err
        d = json.loads(out)
        assert [s["step"] for s in d["postprocess"]["steps"]] == ["shortcut", "smooth", "thin"]
        for s in d["postprocess"]["steps"]:
            for when in ("before", "after"):
                m = s[when]
                assert {"length_m", "min_clearance_m", "mean_clearance_m", "max_turn_deg",
                        "max_curvature_per_m", "waypoints"} <= set(m)
        assert d["postprocess"]["metrics"]["collision_free"] is True
        assert d["export"] == str(f)
    want = json.loads(out)["waypoints_xy"]
    with open(files["csv"], newline="") as fh:
        rows = list(csv.DictReader(fh))
    np.testing.assert_allclose([[float(r["x"]), float(r["y"])] for r in rows], want, atol=1e-6)
    doc = json.loads(files["json"].read_text())
    np.testing.assert_allclose([[w["x"], w["y"]] for w in doc["waypoints"]], want, atol=1e-6)
    ros = yaml.safe_load(files["yaml"].read_text())
    assert ros["header"]["frame_id"] == "map"
    np.testing.assert_allclose(
        [[p["pose"]["position"]["x"], p["pose"]["position"]["y"]] for p in ros["poses"]], want,
        atol=1e-6)


def test_text_post_processing_table_and_plot(capsys, tmp_path):
    png = tmp_path / "r.png"
    code, out, _ = run(capsys, "plan", ARENA_ROOM, *QUERY, "--simplify", "--rdp", "0.05",
                       "--plot", png)
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"
    assert "post-processing" in out and "shortcut" in out and "rdp" in out
    assert "waypoints (m)" in out and f"picture: {png}" in out


def test_cells_without_world_on_a_ros_map(capsys, tmp_path):
    yaml_map = tmp_path / "room.yaml"
    save_map(arena_room().grid, yaml_map)
    code, out, err = run(capsys, "plan", yaml_map, "-s", "5,56", "-g", "55,6", "--radius", "0.15",
                         "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["path"][0] == [5, 56] and d["path_xy"][0] == pytest.approx([0.225, 0.225])


@pytest.fixture
def corridor(tmp_path):
    occ = np.ones((7, 12), bool)
    occ[3, :] = False
    occ[1:6, :3] = False
    occ[1:6, 9:] = False
    p = tmp_path / "corridor.npz"
    save_map(GridMap.from_occupancy(occ, resolution=0.1, name="corridor"), p)
    return p


def test_no_path_exits_1_with_the_reason_on_stderr(capsys, corridor):
    code, out, err = run(capsys, "plan", corridor, "-s", "1,3", "-g", "10,3", "--radius", "0.06",
                         "--json")
    assert code == 1
    d = json.loads(out)
    assert d["status"] == "no_path" and d["reason"].startswith("no path: every way")
    assert one_line(err) == f"navlab: {d['reason']}"
    code, out, err = run(capsys, "plan", ARENA_ROOM, "--world", "-s", "0.25,0.25",
                         "-g", "2.75,2.75", "--radius", "0.3")
    assert code == 1
    line = one_line(err)
    assert line.startswith("navlab: no path: the start 5,56 (world 0.25, 0.25 m) is inside an "
                           "inflated obstacle")
    assert "0.225 m" in line and "0.3 m" in line and "no_path" in out


MOVINGAI = data_path("arena.map")


@pytest.mark.parametrize("args, fragment", [
    ([ARENA_ROOM, *QUERY[:-1], "-0.1"], "radius must be a number >= 0 (metres), got -0.1"),
    ([MOVINGAI, "--world", "-s", "1,1", "-g", "2,2"], "--world: map"),
    ([MOVINGAI, "-s", "2,6", "-g", "36,40", "--radius", "0.2"], "--radius: map"),
    ([MOVINGAI, "-s", "2,6", "-g", "36,40", "--objective", "safest"], "--objective: map"),
    ([MOVINGAI, "-s", "2,6", "-g", "36,40", "--export", "w.csv"], "--export: map"),
    ([ARENA_ROOM, *QUERY, "--objective", "fastest"], "'fastest' is not one of"),
    ([ARENA_ROOM, *QUERY, "--safety-weight", "3"], "safety_weight 3.0 applies to the balanced"),
    ([ARENA_ROOM, *QUERY, "--objective", "safest", "--safety-weight", "-1"],
     "safety_weight must be a number >= 0, got -1.0"),
    ([ARENA_ROOM, *QUERY, "--objective", "balanced", "--inflation-radius", "0.1"],
     "inflation_radius 0.1 m is less than the inscribed radius 0.15 m"),
    ([ARENA_ROOM, *QUERY, "--export", "w.txt"], "--export w.txt: use a .csv, .json or .yaml"),
    ([ARENA_ROOM, *QUERY, "--min-spacing", "-1"], "the minimum spacing must be a number >= 0"),
    ([ARENA_ROOM, "--world", "-s", "a,b", "-g", "1,1"], "--start: expected X,Y in metres"),
    ([ARENA_ROOM, "--world", "-s", "9,9", "-g", "1,1"], "start 181,-120 (world 9, 9 m) is outside"),
    ([ARENA_ROOM, "--world", "-s", "1.5,1.5", "-g", "1,1"], "(world 1.5, 1.5 m) is on an obstacle"),
    (["builtin:room", "--world", "-s", "1,1", "-g", "2,2"], "unknown built-in map 'room'"),
])
def test_bad_input_exits_2_with_one_line(capsys, args, fragment):
    code, out, err = run(capsys, "plan", *args)
    assert code == 2, (out, err)
    line = one_line(err)
    assert fragment in line, line
    assert out == ""


def test_plain_plan_is_unchanged_without_robot_options(capsys):
    code, out, _ = run(capsys, "plan", MOVINGAI, "--start", "19,26", "--goal", "19,29", "--json")
    d = json.loads(out)
    assert code == 0 and "objective" not in d and "path_xy" not in d


def test_cli_objective_names_are_the_cspace_objectives():
    from navlab.cli.robot import OBJECTIVE_NAMES
    from navlab.planners.objectives import OBJECTIVES

    assert OBJECTIVE_NAMES == OBJECTIVES
