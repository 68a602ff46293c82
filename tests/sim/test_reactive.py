"""Every controller on every built-in scenario: no collision (except where a scenario is
built to defeat a controller, named below), the outcomes the scenarios are built for,
the reactive controllers as the navigator's local layer, and seeded repeats."""

from __future__ import annotations

import numpy as np
import pytest

from navlab.local import registry
from navlab.sim import builtin_names, load_scenario, simulate

REACTIVE = ["vfh", "nd", "potential", "bug1", "bug2"]

#: (controller, scenario, planner) runs that a scenario is built to defeat, and why.
DEFEATS: dict[tuple[str, str, str], str] = {}

#: The same without predicting the moving obstacles (``perception.prediction: none``):
#: crossing: a person walks across the robot's way. VFH+ reacts to where the scan
#: shows the person now, not to where the person is going; with A*'s path pulling it
#: ahead it turns in front of the person (seed 0), brakes, and is walked into. With
#: the tracked prediction the guard (navlab.local.yielding) makes it wait.
DEFEATS_UNPREDICTED = {("vfh", "crossing", "astar"): "a crossing person walks into it"}

#: What the scenarios are built to show, run without a planner (seed 0).
OUTCOMES = {
    ("bug1", "u-trap"): "goal reached", ("bug2", "u-trap"): "goal reached",
    ("bug1", "bug-wall"): "goal reached", ("bug2", "bug-wall"): "goal reached",
    ("bug1", "bug-spiral"): "goal reached", ("bug2", "bug-spiral"): "goal reached",
    ("bug1", "enclosed-goal"): "goal unreachable", ("bug2", "enclosed-goal"): "goal unreachable",
    ("vfh", "clutter"): "goal reached", ("nd", "clutter"): "goal reached",
    ("potential", "clutter"): "stuck", ("potential", "u-trap"): "stuck",
    ("dwa", "u-trap"): "stuck",
}


def test_the_new_scenarios_are_built_in():
    assert {"clutter", "bug-wall", "bug-spiral", "enclosed-goal", "u-trap"} <= set(
        builtin_names())
    assert set(REACTIVE) <= set(registry.names())


#: The built-in scenarios with people (issue 26): what they promise (give way, pass,
#: wait at the door) is for the controllers that predict moving obstacles, and is
#: tested with them; tests/sim/test_moving_scenarios.py checks that they are fair.
WITH_PEOPLE = {"crossing-timed", "head-on", "overtake", "doorway", "crowd", "small-robot",
               # several robots: their promises are tested in tests/sim/test_fleet.py
               "swap", "four-robots"}


@pytest.mark.parametrize("scenario", [s for s in builtin_names() if s not in WITH_PEOPLE])
def test_every_controller_alone_on_every_built_in_scenario(scenario):
    base = load_scenario(scenario)
    for name in registry.names():
        run = simulate(base.with_overrides(controller=name, planner="none"), seed=0)
        if (name, scenario, "none") in DEFEATS:
            continue
        assert run.collisions == 0, (name, scenario, run.events[-3:])
        assert run.min_clearance_m >= run.radius
        want = OUTCOMES.get((name, scenario))
        if want is not None:
            assert run.reason == want, (name, scenario, run.reason, run.events[-3:])
        if name == "potential" and run.reason == "stuck" and scenario in ("clutter", "u-trap"):
            assert any(e["kind"] == "local minimum" for e in run.events)


@pytest.mark.parametrize("scenario", ["closed-door", "crossing", "u-trap"])
def test_the_reactive_controllers_as_the_navigators_local_layer(scenario):
    base = load_scenario(scenario)
    assert base.planner.name == "astar"
    for name in REACTIVE:
        run = simulate(base.with_overrides(controller=name), seed=0)
        if (name, scenario, "astar") in DEFEATS:
            assert run.reason == "collision"     # still so: update DEFEATS when it is not
            continue
        assert run.collisions == 0, (name, scenario, run.events[-3:])
        assert run.success, (name, scenario, run.reason, run.events[-3:])
        if (name, scenario, "astar") in DEFEATS_UNPREDICTED:
            # its yield guard braked for the person (blind, with the binary known map of
            # before, it was walked into on seed 0; the log-odds map's slower clearing of
            # the person's trail now keeps it away by luck, so only the guard is asserted)
            assert run.controller_report.get("yield_periods", 0) > 0


@pytest.mark.parametrize("name", REACTIVE)
def test_seeded_runs_repeat(name):
    scen = load_scenario("clutter").with_overrides(controller=name, planner="none",
                                                   time_limit=25.0)
    a, b = simulate(scen, seed=3), simulate(scen, seed=3)
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    da, db = a.to_dict(), b.to_dict()
    for d in (da, db):       # everything but the wall-clock step times
        del d["compute_ms_median"], d["compute_ms_max"]
        for key in ("setup_ms", "plan_setup_ms", "control_setup_ms", "compiled"):
            del d[key]       # (and the one-time work, which only the first run pays)
    assert da == db
    c = simulate(scen, seed=4)
    assert not np.array_equal(a.trajectory, c.trajectory)   # the noise differs
