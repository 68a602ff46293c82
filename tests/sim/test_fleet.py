"""Several robots in one world (``robots:``), each with a navigation stack of its own.

Checked against what the world does, not against the fleet's own bookkeeping: each
robot's scan returns from the other robot's true disc; a contact between two robots is
the overlap of their true discs, counted for both; the built-in scenarios' promises; a
run is a pure function of its scenario and seed; bad ``robots:`` entries get one line.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.sim import load_scenario, parse_scenario, simulate
from navlab.sim.navigator import Fleet, Navigation

ROOM = """
map: {room: [8.0, 5.0], resolution: 0.1}
robot: {kind: diff-drive, radius: 0.2, max_speed: 0.5}
start: [1.0, 2.5]
goal: [7.0, 2.5]
sensor: {beams: 360, max_range: 4.0, noise_std: 0.01}
"""


def test_swap_both_robots_reach_their_goals_without_touching():
    for seed in (0, 1):
        run = simulate(load_scenario("swap"), seed=seed)
        assert [r["name"] for r in run.robots] == ["robot-1", "robot-2"]
        for r in run.robots:
            assert r["reason"] == "goal reached" and r["collisions"] == 0, (seed, r)
            assert r["min_gap_moving_m"] > 0.0
        assert run.success
        a, b = (fr.trajectory for fr in run.fleet_runs)
        # the two true discs never overlapped at any instant both recorded
        n = min(len(a), len(b))
        gap = np.hypot(a[:n, 1] - b[:n, 1], a[:n, 2] - b[:n, 2]) - 0.4
        assert gap.min() > 0.0
        # and each reached its own goal (the other's start)
        for fr, goal in zip(run.fleet_runs, [(7.0, 2.5), (1.0, 2.5)], strict=True):
            assert math.hypot(fr.trajectory[-1, 1] - goal[0],
                              fr.trajectory[-1, 2] - goal[1]) <= 0.15 + 1e-9


def test_four_robots_and_two_people_all_arrive_with_orca():
    run = simulate(load_scenario("four-robots"), seed=0)
    assert len(run.robots) == 4
    assert all(r["reason"] == "goal reached" and r["collisions"] == 0 for r in run.robots), \
        run.robots


def test_each_robot_sees_the_other_through_its_own_scan():
    fleet = Fleet(load_scenario("swap"), seed=0)
    seen = False
    while not fleet.step():
        a, b = fleet.navs
        d = math.hypot(a.state.x - b.state.x, a.state.y - b.state.y)
        if d < 3.0:
            scan = a.scan                         # the scan of this period, taken at t
            pts = scan.points()
            # the other robot where it was when the scan was taken
            bx, by = fleet.discs[1].position(scan_time(a))
            near = np.abs(np.hypot(pts[:, 0] - bx, pts[:, 1] - by) - 0.2)
            assert near.min() < 0.05
            seen = True
            break
    assert seen


def scan_time(nav):
    return round(nav.t - nav.scen.sim.dt, 9)


def test_two_robots_that_meet_both_count_the_contact():
    """Two robots that cannot see each other (no sensor range) drive head-on with no
    planner: they meet in the middle, and each reports one collision at the moment
    their true discs touch."""
    text = ROOM + """
sensor: {beams: 8, max_range: 0.05, noise_std: 0.0}
perception: {prediction: none}
planner: {name: none}
controller: {name: pure-pursuit}
robots:
  - {start: [7.0, 2.5], heading_deg: 180, goal: [1.0, 2.5]}
"""
    text = text.replace("sensor: {beams: 360, max_range: 4.0, noise_std: 0.01}\n", "")
    run = simulate(parse_scenario(text, "meet.yaml"), seed=0)
    assert [r["reason"] for r in run.robots] == ["collision", "collision"], run.robots
    a, b = (fr.trajectory for fr in run.fleet_runs)
    # where each stopped, the discs touch (within the contact test's tolerance)
    d = math.hypot(a[-1, 1] - b[-1, 1], a[-1, 2] - b[-1, 2])
    assert abs(d - 0.4) < 1e-3, d
    assert abs(a[-1, 0] - b[-1, 0]) < 1e-6          # at the same instant


def test_a_fleet_run_is_a_pure_function_of_its_seed():
    scen = load_scenario("swap")
    r1, r2, r3 = simulate(scen, seed=3), simulate(scen, seed=3), simulate(scen, seed=4)
    for a, b in zip(r1.fleet_runs, r2.fleet_runs, strict=True):
        np.testing.assert_array_equal(a.trajectory, b.trajectory)
    assert any(not np.array_equal(a.trajectory, c.trajectory) for a, c in
               zip(r1.fleet_runs, r3.fleet_runs, strict=True))


def test_the_first_robot_draws_the_same_noise_as_when_alone():
    """Robot 0's range noise comes from default_rng(seed), as a lone robot's: with the
    second robot far away and out of range, robot 0 drives exactly as alone."""
    alone = parse_scenario(ROOM.replace("[8.0, 5.0]", "[30.0, 5.0]"), "a.yaml")
    two = parse_scenario(ROOM.replace("[8.0, 5.0]", "[30.0, 5.0]") + """
robots:
  - {start: [28.0, 2.5], heading_deg: 180, goal: [22.0, 2.5]}
""", "b.yaml")
    a, b = simulate(alone, seed=5), simulate(two, seed=5)
    np.testing.assert_array_equal(a.trajectory, b.fleet_runs[0].trajectory)


def test_the_command_line_lists_every_robot_and_exits_1_unless_all_arrive(capsys, tmp_path):
    from navlab.cli.app import main

    assert main(["simulate", "swap", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in d["robots"]] == ["robot-1", "robot-2"] and d["success"]
    assert main(["simulate", "swap"]) == 0
    out = capsys.readouterr().out
    assert "2 robots" in out and "robot-2: goal reached" in out
    assert main(["simulate", "four-robots", "--controller", "dwa"]) == 1
    out = capsys.readouterr().out
    stuck = [ln for ln in out.splitlines() if ": stuck after" in ln]
    assert stuck and all(f"{ln.split(':')[0].strip()} t=" in out for ln in stuck), out
    # a time limit too short for robot-2: the run fails (exit 1)
    path = tmp_path / "slow.yaml"
    path.write_text(ROOM + """
robots:
  - {start: [7.0, 4.0], heading_deg: 180, goal: [1.0, 1.0], robot: {max_speed: 0.05}}
sim: {time_limit: 20}
""")
    assert main(["simulate", str(path), "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert [r["reason"] for r in d["robots"]] == ["goal reached", "time limit"]
    assert d["success"] is False and d["reason"] == "goal reached"


@pytest.mark.parametrize(("extra", "message"), [
    ("robots:\n  - {start: [6.0, 2.5]}\n", "robots[0]: goal: missing"),
    ("robots:\n  - {start: [1.2, 2.5], goal: [6.0, 2.5]}\n", "robots[0].start"),
    ("robots:\n  - {start: [6.0, 2.5], goal: [9.0, 2.5]}\n", "robots[0].goal"),
    ("robots:\n  - {start: [6.0, 2.5], goal: [2.0, 2.5], speed: 1}\n", "robots[0]"),
    ("robots:\n  - {start: [6.0, 2.5], goal: [2.0, 2.5], robot: {radius: -1}}\n",
     "robots[0].robot"),
    ("robots:\n  - {start: [6.0, 2.5], goal: [2.0, 2.5], controller: {name: dwx}}\n",
     "robots[0].controller.name"),
    ("robots:\n  - {name: robot-1, start: [6.0, 2.5], goal: [2.0, 2.5]}\n",
     "robots[0].name"),
    ("robots: {start: [6.0, 2.5]}\n", "robots"),
])
def test_a_bad_robots_entry_gets_one_line_naming_it(extra, message):
    with pytest.raises(MapFormatError) as e:
        parse_scenario(ROOM + extra, "fleet.yaml")
    text = str(e.value)
    assert "\n" not in text and message in text and "fleet.yaml" in text, text


def test_navigation_alone_refuses_a_fleet_scenario():
    with pytest.raises(InvalidOption, match="2 robots"):
        Navigation(load_scenario("swap"))


def test_command_line_choices_are_every_robots():
    scen = load_scenario("four-robots").with_overrides(controller="vo", time_limit=5)
    assert {s.controller for s in scen.fleet} == {"vo"}
    assert {s.sim.time_limit for s in scen.fleet} == {5}
