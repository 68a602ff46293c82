"""The navigator on the built-in scenarios: it arrives without a collision, reactive
control alone is caught in the trap, and a run is a pure function of its seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.sim import builtin_names, load_scenario, simulate
from navlab.sim.navigator import REASONS

BUILTIN = ["closed-door", "corridor-box", "crossing", "u-trap"]


def test_the_four_built_in_scenarios_are_there():
    assert set(BUILTIN) <= set(builtin_names())


@pytest.mark.parametrize("name", BUILTIN)
@pytest.mark.parametrize("seed", [0, 7])
def test_the_navigator_reaches_the_goal_without_a_collision(name, seed):
    run = simulate(load_scenario(name), seed=seed)
    assert run.collisions == 0, run.events
    assert run.success and run.reason == "goal reached", (run.reason, run.events[-3:])
    final = run.trajectory[-1]
    assert math.hypot(final[1] - run.goal[0], final[2] - run.goal[1]) <= 0.15 + 1e-9
    # the robot never came closer to a true obstacle than its own radius
    assert run.min_clearance_m >= run.radius
    # the path length is what the trajectory covers
    seg = np.hypot(*np.diff(run.trajectory[:, 1:3], axis=0).T)
    assert run.path_length_m >= seg.sum() - 1e-9


@pytest.mark.parametrize("controller", ["pure-pursuit"])
@pytest.mark.parametrize("name", BUILTIN)
def test_other_controllers_as_the_local_layer(name, controller):
    run = simulate(load_scenario(name).with_overrides(controller=controller), seed=0)
    assert run.collisions == 0 and run.success, (run.reason, run.events[-3:])


def test_the_re_planning_scenarios_re_plan():
    door = simulate(load_scenario("closed-door"), seed=0)
    assert door.replans >= 1
    assert any(e["kind"] == "replan" and e["note"] == "path blocked" for e in door.events)
    # the last plan goes round the wall's far end, not through the door
    last = door.plans[-1].path_xy
    assert last[:, 1].max() > 6.6


def test_dwa_alone_is_caught_in_the_trap():
    run = simulate(load_scenario("u-trap").with_overrides(planner="none"), seed=0)
    assert not run.success and run.reason in ("stuck", "time limit")
    assert run.collisions == 0
    # it ends inside the U (between its arms, in front of its back)
    x, y = run.trajectory[-1, 1:3]
    assert 3.8 < x < 6.0 and 2.6 < y < 5.4


def test_seeded_runs_repeat_to_the_bit():
    s = load_scenario("crossing")
    a, b = simulate(s, seed=3), simulate(s, seed=3)
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    assert a.to_dict()["events"] == b.to_dict()["events"]
    c = simulate(s, seed=4)
    assert not np.array_equal(a.trajectory, c.trajectory)   # the noise differs


def test_a_collision_stops_the_run_and_is_counted():
    # pure pursuit without a planner cannot go round; with on_collision continue and
    # no safety stop it would hit: give it a zero margin and no scan to stop for
    from navlab.sim import parse_scenario

    scen = parse_scenario("""
map: {room: [4.0, 2.0], resolution: 0.1}
world: {add: [{box: [2.0, 0.1, 2.2, 1.9]}]}
robot: {radius: 0.2, max_speed: 0.5, max_accel: 5.0}
start: [0.5, 1.0]
goal: [3.5, 1.0]
sensor: {beams: 1, fov_deg: 1, max_range: 0.01}
planner: {name: none}
controller: {name: pure-pursuit, params: {safety_margin: 0.0}}
sim: {time_limit: 20}
""")
    run = simulate(scen, seed=0)
    assert run.reason == "collision" and run.collisions == 1
    # it stopped at the contact: touching the wall's face at x = 2.0
    assert run.trajectory[-1, 1] == pytest.approx(2.0 - 0.2, abs=1e-6)


def test_reasons_are_the_documented_ones():
    for name in BUILTIN[:1]:
        run = simulate(load_scenario(name).with_overrides(time_limit=1.0), seed=0)
        assert run.reason == "time limit" and run.reason in REASONS
        d = run.to_dict()
        for key in ("scenario", "controller", "planner", "seed", "success", "reason",
                    "collisions", "time_s", "path_length_m", "min_clearance_m", "replans",
                    "steps", "moving_obstacles", "compute_ms_median", "compute_ms_max"):
            assert key in d
        assert d["time_s"] == pytest.approx(1.0)


@pytest.mark.parametrize("name", ["closed-door", "u-trap"])
def test_the_global_dwa_alone_goes_round_by_its_navigation_function(name):
    """Without a global planner, the global DWA's navigation function (repaired as the
    scans show the door shut, or the U) leads it round; its progress is measured along
    that function, so going away from the goal to get round is not being stuck. The
    classic DWA alone is caught in the U."""
    scen = load_scenario(name).with_overrides(planner="none", controller="dwa",
                                              controller_params={"objective": "global"})
    run = simulate(scen, seed=0)
    assert run.reason == "goal reached" and run.collisions == 0, (run.reason, run.events[-3:])
    report = run.controller_report
    assert report["navigation_function_repairs"] > 0
    classic = simulate(load_scenario("u-trap").with_overrides(planner="none"), seed=0)
    assert classic.reason == "stuck"
