"""``navlab simulate --compare``: one table, JSON, one picture, and its bad flags."""

from __future__ import annotations

import json

import pytest
from PIL import Image

from navlab.cli.app import main


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_compare_table_and_json(capsys, tmp_path):
    png = tmp_path / "cmp.png"
    code, out, _ = run(capsys, "simulate", "enclosed-goal", "--compare", "bug1,bug2,potential",
                       "--plot", png)
    assert code == 1                         # nobody reaches an enclosed goal
    lines = out.splitlines()
    assert lines[0].startswith("enclosed-goal: alone, seeds 0..0")
    rows = {ln.split()[0]: ln for ln in lines[2:5]}
    assert set(rows) == {"bug1", "bug2", "potential"}
    assert "goal unreachable 1" in rows["bug1"] and "goal unreachable 1" in rows["bug2"]
    assert any("bug1 (seed 0)" in ln and "unreachable" in ln for ln in lines)
    with Image.open(png) as im:
        assert im.size[0] > 500

    code, out, _ = run(capsys, "simulate", "clutter", "--compare", "vfh,potential",
                       "--trials", "2", "--seed", "4", "--json", "--time-limit", "40")
    d = json.loads(out)
    # exit 1: potential is stuck in both trials, so not every run reached the goal
    assert code == 1 and d["scenario"] == "clutter" and d["planner"] == "none"
    assert d["seeds"] == [4, 5]
    by = {c["controller"]: c for c in d["controllers"]}
    assert list(by) == ["vfh", "potential"]
    for c in by.values():
        assert [t["seed"] for t in c["trials"]] == [4, 5]
        assert all(t["controller"] == c["controller"] for t in c["trials"])
        s = c["summary"]
        assert s["trials"] == 2 and s["successes"] == sum(t["success"] for t in c["trials"])
        assert s["collisions_total"] == 0
    assert by["vfh"]["summary"]["success_rate"] == 1.0
    assert by["potential"]["summary"]["reasons"] == {"stuck": 2}


def test_compare_runs_with_the_scenarios_planner_or_the_one_given(capsys):
    code, out, _ = run(capsys, "simulate", "corridor-box", "--compare", "vfh,nd", "--json")
    d = json.loads(out)
    assert d["planner"] == "astar"
    ok = all(t["success"] for c in d["controllers"] for t in c["trials"])
    assert code == (0 if ok else 1)  # 0 only when every run of every controller arrived
    code, out, _ = run(capsys, "simulate", "corridor-box", "--compare", "nd", "--planner",
                       "none", "--json")
    assert json.loads(out)["planner"] == "none"


@pytest.mark.parametrize("args, what", [
    (["--compare", "vfh,rocket"], "unknown controller 'rocket'"),
    (["--compare", "vfh,vfh"], "named twice"),
    (["--compare", ","], "--compare"),
    (["--compare", "vfh", "--controller", "nd"], "--controller does not go with --compare"),
    (["--compare", "vfh", "--param", "d_s=0.1"], "--param does not go with --compare"),
    (["--compare", "vfh", "--planner", "a-star"], "unknown algorithm"),
])
def test_bad_compare_flags_exit_2(capsys, args, what):
    code, _, err = run(capsys, "simulate", "clutter", *args)
    assert code == 2 and what in err and "Traceback" not in err
