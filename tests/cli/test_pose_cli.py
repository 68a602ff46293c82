"""``navlab plan`` / ``compare`` in (x, y, theta): the flags, the JSON fields, the errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from navlab.cli.app import POSE_PLANNERS, main
from navlab.io import load_map
from navlab.io.builtin import builtin_map, data_path
from navlab.planners import registry

ARENA = "builtin:arena"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def test_the_cli_knows_every_pose_planner():
    assert set(POSE_PLANNERS) == {s.name for s in registry.specs() if s.family == "pose"}


def test_plan_with_headings_footprint_and_radius_in_cells(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "--start", "2,6,0", "--goal", "36,40,90",
                       "--kinematics", "car", "--min-turn-radius", "3",
                       "--footprint", "rect:3,1.5,1", "--json")
    d = json.loads(out)
    assert code == 0 and d["found"] and d["algorithm"] == "hybrid-astar"
    poses = np.array(d["poses"])
    assert poses.shape == (len(d["path"]), 3)
    np.testing.assert_allclose(poses[:, :2], d["path"])
    assert np.hypot(*np.diff(poses[:, :2], axis=0).T).max() <= 1.0
    np.testing.assert_allclose(poses[0], [2, 6, 0], atol=1e-9)
    np.testing.assert_allclose(poses[-1], [36, 40, math.pi / 2], atol=1e-9)
    assert len(d["directions"]) == len(poses) and set(d["directions"]) <= {-1, 1}
    assert d["cusps"] == np.flatnonzero(np.diff(d["directions"]) != 0).tolist()
    assert d["min_turn_radius"] >= 3 - 1e-9
    assert d["options"]["footprint"] == "rect:3,1.5,1"
    assert d["length"] == pytest.approx(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())
    assert "poses_xy" not in d
    code, out, _ = run(capsys, "plan", ARENA, "--start", "2,6,0", "--goal", "36,40,90",
                       "--min-turn-radius", "3", "--footprint", "rect:3,1.5,1")
    assert code == 0 and "hybrid-astar: found" in out
    assert "end       36,40 facing 90 deg" in out and "tightest turn 3 cells" in out


def test_world_metres_in_and_out(capsys):
    grid = builtin_map("arena")
    res = grid.resolution
    code, out, _ = run(capsys, "plan", ARENA, "--world", "-s", "0.3,2.8,0", "-g", "1.85,1.0,90",
                       "--footprint", "rect:0.15,0.08,0.04", "--min-turn-radius", "0.15",
                       "--json")
    d = json.loads(out)
    assert code == 0 and d["found"]
    xy = np.array(d["poses_xy"])
    np.testing.assert_allclose(xy[:, :2], grid.cell_to_world(np.array(d["poses"])[:, :2]),
                               atol=1e-8)
    np.testing.assert_allclose(xy[0], [0.3, 2.8, 0.0], atol=1e-8)
    np.testing.assert_allclose(xy[-1], [1.85, 1.0, math.pi / 2], atol=1e-8)
    assert d["min_turn_radius_m"] == pytest.approx(d["min_turn_radius"] * res)
    assert d["min_turn_radius_m"] >= 0.15 - 1e-9
    assert d["options"]["min_turn_radius"] == pytest.approx(0.15 / res)
    assert d["length_m"] == pytest.approx(d["length"] * res)


def test_a_goal_without_heading_takes_any_and_diff_turns_on_the_spot(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "-s", "10,10,180", "-g", "30,10",
                       "--kinematics", "diff", "--min-turn-radius", "0", "--json")
    d = json.loads(out)
    assert code == 0 and d["found"] and d["options"]["goal_heading"] is None
    assert d["min_turn_radius"] == 0.0            # it turned round where it stood
    assert d["poses"][-1][:2] == pytest.approx([30, 10])


def test_compare_runs_the_pose_planners(capsys):
    code, out, _ = run(capsys, "compare", ARENA, "-s", "2,6,0", "-g", "36,40,90",
                       "--min-turn-radius", "3", "--json")
    d = json.loads(out)
    assert code == 0 and [r["algorithm"] for r in d["results"]] == list(POSE_PLANNERS)
    assert all("poses" in r for r in d["results"] if r["found"])
    code, out, _ = run(capsys, "compare", ARENA, "-s", "2,6,0", "-g", "36,40,90")
    assert code == 0 and "hybrid-astar" in out


def test_no_room_to_turn_is_no_path(capsys, tmp_path):
    p = tmp_path / "corridor.map"
    rows = ["@" * 30] + ["@" + "." * 28 + "@"] * 3 + ["@" * 30]
    p.write_text(f"type octile\nheight {len(rows)}\nwidth 30\nmap\n" + "\n".join(rows) + "\n")
    assert load_map(p).shape == (5, 30)
    code, out, _ = run(capsys, "plan", p, "-s", "5,2,0", "-g", "5,2,180",
                       "--kinematics", "car-forward", "--min-turn-radius", "4", "--json")
    assert code == 1 and json.loads(out)["status"] == "no_path"


@pytest.mark.parametrize("args, words", [
    (["--footprint", "rect:0,1"], "footprint 'rect:0,1': LENGTH and WIDTH must be > 0"),
    (["--footprint", "hexagon:2"], "unknown kind 'hexagon'"),
    (["--min-turn-radius", "-1"], "--min-turn-radius must be a number >= 0"),
    (["--kinematics", "car", "--min-turn-radius", "0"], "min_turn_radius must be a number > 0"),
    (["-a", "jps", "--kinematics", "car"], "-a jps plans for a point or a disc"),
    (["--radius", "0.2"], "--radius does not apply to (x, y, theta) planning (a round robot is "
                          "--footprint disc:R)"),
    (["--heuristic", "octile"], "--heuristic does not apply"),
    (["--footprint", "rect:40,2"], "start 2,6 facing 0 deg: the footprint rect:40,2 touches"),
])
def test_bad_flags_get_one_line_and_exit_2(capsys, args, words):
    code, _, err = run(capsys, "plan", ARENA, "-s", "2,6,0", "-g", "36,40,90", *args)
    assert code == 2
    assert words in one_line_error(err)


def test_bad_poses(capsys):
    code, _, err = run(capsys, "plan", ARENA, "-s", "2,6,north", "-g", "36,40,90")
    assert code == 2 and "--start: expected X,Y,THETA (cells, THETA in degrees)" in \
        one_line_error(err)
    code, _, err = run(capsys, "plan", ARENA, "--world", "-s", "0.3,2.8,0", "-g", "1,1,0,0")
    assert code == 2 and "--goal: expected X,Y,THETA (metres" in one_line_error(err)
    code, _, err = run(capsys, "plan", data_path("arena.map"), "--world", "-s", "1,2,0",
                       "-g", "3,4,0")
    assert code == 2 and "has no resolution" in one_line_error(err)


def test_trajectory_csv_in_time_under_the_limits(capsys, tmp_path):
    csv = tmp_path / "out" / "t.csv"
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6,0", "-g", "36,40,90",
                       "--min-turn-radius", "3", "--footprint", "rect:3,1.5,1",
                       "--trajectory", csv, "--max-speed", "0.4", "--json")
    d = json.loads(out)
    assert code == 0 and d["duration_s"] > 0
    assert csv.read_text().splitlines()[0] == "t,x,y,theta,v,omega"
    t, x, y, _th, v, _w = np.loadtxt(csv, delimiter=",", skiprows=1).T
    assert t[0] == 0 and np.all(np.diff(t) >= 0) and t[-1] == pytest.approx(d["duration_s"])
    assert np.abs(v).max() <= 0.4 + 1e-9
    assert (v < 0).any() == bool(d["cusps"])              # the reverse part drives backwards
    grid = builtin_map("arena")
    np.testing.assert_allclose([x[0], y[0]], grid.cell_to_world((2, 6)), atol=1e-9)
    np.testing.assert_allclose([x[-1], y[-1]], grid.cell_to_world((36, 40)), atol=1e-9)
    # any path: a grid path at the default limits, and a smoothed one for a round robot
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40",
                       "--trajectory", tmp_path / "g.csv", "--json")
    d = json.loads(out)
    assert code == 0 and d["duration_s"] >= d["length"] * grid.resolution / 0.5
    code, out, _ = run(capsys, "plan", ARENA, "--world", "-s", "0.25,0.25", "-g", "2.75,2.75",
                       "--radius", "0.15", "--smooth", "--trajectory", tmp_path / "r.csv")
    assert code == 0 and "duration" in out


@pytest.mark.parametrize("args, words", [
    (["--max-speed", "0.3"], "--max-speed goes with --trajectory FILE.csv"),
    (["--trajectory", "t.txt"], "--trajectory t.txt: use a .csv file name"),
    (["--trajectory", "t.csv", "--max-accel", "-1"], "--max-accel must be a number > 0"),
    (["-a", "sipp", "--trajectory", "t.csv"], "--trajectory does not apply to -a sipp"),
])
def test_bad_trajectory_flags(capsys, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", *args)
    assert code == 2 and words in one_line_error(err)
    assert not (tmp_path / "t.csv").exists()


def test_the_sampling_planners_steer_along_curves_from_the_cli(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6,0", "-g", "36,40,90",
                       "--min-turn-radius", "3", "-a", "rrt-star", "--iterations", "1500",
                       "--seed", "2", "--json")
    d = json.loads(out)
    assert code == 0 and d["found"] and d["options"]["steering"] == "reeds-shepp"
    np.testing.assert_allclose(d["poses"][0], [2, 6, 0], atol=1e-9)
    np.testing.assert_allclose(d["poses"][-1], [36, 40, math.pi / 2], atol=1e-6)
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6,0", "-g", "36,40,90",
                       "--kinematics", "car-forward", "--min-turn-radius", "3", "-a", "rrt",
                       "--iterations", "1500", "--json")
    d = json.loads(out)
    assert d["options"]["steering"] == "dubins" and set(d["directions"]) <= {1}
    code, _, err = run(capsys, "plan", ARENA, "-s", "2,6,0", "-g", "36,40,90",
                       "--kinematics", "diff", "-a", "prm")
    assert code == 2 and "-a prm steers along Dubins or Reeds-Shepp curves" in \
        one_line_error(err)
