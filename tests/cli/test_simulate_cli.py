"""``navlab simulate``: listing, JSON fields, trials, files, exit codes, scenario errors."""

from __future__ import annotations

import csv
import json

import pytest
from PIL import Image

from navlab.cli.app import main

FIELDS = {"scenario", "controller", "planner", "seed", "success", "reason", "collisions",
          "time_s", "path_length_m", "min_clearance_m", "replans", "steps",
          "moving_obstacles", "compute_ms_median", "compute_ms_max"}
REASONS = {"goal reached", "collision", "time limit", "no path", "stuck", "goal unreachable"}


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_list_names_every_built_in_first(capsys):
    code, out, _ = run(capsys, "simulate", "--list")
    assert code == 0
    names = [ln.split()[0] for ln in out.splitlines()]
    assert {"corridor-box", "u-trap", "crossing", "closed-door"} <= set(names)
    code, out, _ = run(capsys, "simulate", "--list-controllers")
    assert code == 0 and "dwa" in out and "pure-pursuit" in out


def test_json_fields_and_exit_codes(capsys):
    code, out, _ = run(capsys, "simulate", "corridor-box", "--json", "--seed", "2")
    d = json.loads(out)
    assert code == 0 and set(d) >= FIELDS and d["success"] is True
    assert d["replanner"] == "scratch"
    assert d["reason"] == "goal reached" and d["seed"] == 2 and d["collisions"] == 0
    assert isinstance(d["collisions"], int) and isinstance(d["steps"], int)
    code, out, _ = run(capsys, "simulate", "u-trap", "--planner", "none", "--json")
    d = json.loads(out)
    assert code == 1 and d["success"] is False and d["reason"] in REASONS
    assert d["planner"] == "none" and d["replanner"] == "none" and d["moving_obstacles"] == 0


def test_trials_summarise_seeds_in_order(capsys):
    code, out, _ = run(capsys, "simulate", "crossing", "--trials", "2", "--seed", "5", "--json",
                       "--time-limit", "8")
    d = json.loads(out)
    assert code == 1   # 8 s is too short to arrive
    assert [t["seed"] for t in d["trials"]] == [5, 6]
    assert all(set(t) >= FIELDS for t in d["trials"])
    s = d["summary"]
    assert s["trials"] == 2 and s["success_rate"] == 0.0 and s["reasons"] == {"time limit": 2}
    assert s["time_s_mean"] == pytest.approx(8.0)


def test_a_lidar_with_a_minimum_range_drives_the_scenario(capsys, tmp_path):
    # a TurtleBot3-like lidar (0.12-3.5 m): the scenario is accepted and still solved
    f = tmp_path / "lds.yaml"
    f.write_text("map: {room: [4, 2], resolution: 0.05}\nstart: [0.5, 1]\ngoal: [3.5, 1]\n"
                 "world: {add: [{box: [1.8, 0.0, 2.2, 1.2]}]}\n"
                 "robot: {radius: 0.1, max_speed: 0.22}\n"
                 "sensor: {beams: 360, max_range: 3.5, min_range: 0.12}\n"
                 "sim: {time_limit: 60}\n")
    code, out, err = run(capsys, "simulate", f, "--json")
    d = json.loads(out)
    assert code == 0, err
    assert d["success"] and d["collisions"] == 0


def test_pictures_and_trajectory_files(capsys, tmp_path):
    png, gif, traj = tmp_path / "run.png", tmp_path / "run.gif", tmp_path / "run.csv"
    code, _out, _ = run(capsys, "simulate", "crossing", "--time-limit", "3", "--plot", png,
                       "--gif", gif, "--trajectory", traj)
    assert code == 1 and png.exists() and gif.exists() and traj.exists()
    with Image.open(png) as im:
        assert im.size[0] > 500
    with Image.open(gif) as im:
        assert im.n_frames > 10
    with traj.open() as fh:
        rows = list(csv.DictReader(fh))
    assert rows[0]["t"] == "0" and float(rows[-1]["t"]) == pytest.approx(3.0)
    assert {"x", "y", "theta", "v", "omega", "clearance"} <= set(rows[0])


@pytest.mark.parametrize("body, where", [
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nrobot: {max_speed: -1}\n",
     ":4: robot.max_speed"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nrobot: {radious: 0.2}\n",
     ":4: robot.radious: unknown key"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [9, 1]\n", ":3: goal:"),
    ("map: {room: [4, 2]}\nstart: [0.05, 1]\ngoal: [3, 1]\n", ":2: start: the robot"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\ncontroller: {name: dwa, params:\n"
     "  {v_samples: 0}}\n", ":5: controller.params.v_samples"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\ncontroller: {name: rocket}\n",
     ":4: controller.name: unknown controller 'rocket'"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nplanner: {name: a-star}\n",
     ":4: planner.name: unknown algorithm 'a-star'"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nworld:\n  moving:\n"
     "    - {radius: 0.2, waypoints: [[1, 1]], speed: 1}\n", ":6: world.moving[0]"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nworld:\n  add:\n    - cone: [1, 2]\n",
     ":6: world.add[0]: unknown shape 'cone'"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\n", "goal: missing"),
    ("map: {file: nowhere.map, resolution: 0.1}\nstart: [1, 1]\ngoal: [3, 1]\n", "nowhere.map"),
    ("map: {ascii: \"..#\\n..\", resolution: 0.5}\nstart: [0.2, 0.2]\ngoal: [0.7, 0.2]\n",
     "map.ascii"),
    ("map: [\n", "not valid YAML"),
    ("sim: {dt: 0}\nmap: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\n", ":1: sim.dt"),
    ("map: {room: [4, 2]}\nstart: [1, 1]\ngoal: [3, 1]\nsensor: {max_range: 3.5,\n"
     "  min_range: 4}\n", ":5: sensor.min_range: must be below sensor.max_range"),
])
def test_bad_scenario_files_exit_2_naming_the_key(capsys, tmp_path, body, where):
    f = tmp_path / "bad.yaml"
    f.write_text(body)
    code, out, err = run(capsys, "simulate", f)
    assert code == 2, (out, err)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err
    assert where in lines[0], lines[0]


@pytest.mark.parametrize("args, what", [
    (["nowhere"], "no such scenario"),
    (["corridor-box", "--controller", "rocket"], "unknown controller"),
    (["corridor-box", "--planner", "a-star"], "unknown algorithm"),
    (["corridor-box", "--param", "horizon"], "KEY=VALUE"),
    (["corridor-box", "--param", "horizn=2"], "controller.params.horizn"),
    (["corridor-box", "--seed", "x"], "--seed"),
    (["corridor-box", "--plot", "x.txt"], "--plot"),
    (["corridor-box", "--time-limit", "-1"], "--time-limit"),
    ([], "SCENARIO"),
])
def test_bad_flags_exit_2(capsys, args, what):
    code, _, err = run(capsys, "simulate", *args)
    assert code == 2 and what in err and "Traceback" not in err
