"""The potential-field controller: it stands on navlab.cspace.potential, repels on the
robot's clearance, and stops and reports the local minimum of the U."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.cspace.potential import PointObstacles, PotentialField
from navlab.local.potential import PotentialController, RimClearance
from navlab.robot.model import RobotSpec, State
from navlab.sim import load_scenario, simulate

from ._scans import arc, observation

ROBOT = RobotSpec(radius=0.2, max_speed=0.6, max_omega=1.5)


def test_the_u_traps_local_minimum_is_reported_where_it_is():
    run = simulate(load_scenario("u-trap").with_overrides(controller="potential",
                                                           planner="none"), seed=0)
    assert run.reason == "stuck" and not run.success and run.collisions == 0
    ev = [e for e in run.events if e["kind"] == "local minimum"]
    assert len(ev) == 1
    x, y = ev[0]["where"]
    # inside the U: between its arms (y 2.6 to 5.4), in front of its back (x < 6.0)
    assert 3.8 < x < 6.0 and 2.6 < y < 5.4
    assert run.controller_report["stall_at"] == pytest.approx([x, y], abs=1e-3)
    # the run ended there, at once: the navigator's own no-progress rule did not fire
    stuck = [e for e in run.events if e["kind"] == "stuck"]
    assert len(stuck) == 1 and "local minimum" in stuck[0]["note"]
    final = run.trajectory[-1, 1:3]
    assert math.dist(final, (x, y)) < 0.3


def test_the_field_is_the_shared_one_and_repels_on_the_clearance():
    s = State(5.0, 5.0, 0.0)
    post = arc(5.8, 5.0, 0.1, 0, 2 * math.pi, 0.01)
    obs = observation(post, s, goal=(9.0, 5.0))
    c = PotentialController(ROBOT)
    c.reset((9.0, 5.0), s)
    f = c.field(obs)
    assert isinstance(f, PotentialField) and f.combine == "sum"
    # its force is minus the gradient of its potential (central differences)
    x = np.array([5.0, 5.1])
    h = 1e-5
    num = -np.array([(f.value(x + e)[0] - f.value(x - e)[0]) / (2 * h)
                     for e in (np.array([h, 0.0]), np.array([0.0, h]))])
    np.testing.assert_allclose(f.force(x)[0], num, rtol=1e-4, atol=1e-6)
    # the clearance is measured from the robot's rim
    rim = RimClearance(PointObstacles(post), ROBOT.radius)
    rho, _ = rim.distance([(5.0, 5.0)])
    assert rho[0] == pytest.approx(0.7 - ROBOT.radius, abs=1e-3)
    # the post straight ahead pushes back: the force points less at the goal
    assert f.force([(5.0, 5.0)])[0][0] < PotentialField(
        (9.0, 5.0), PointObstacles(np.zeros((0, 2)))).force([(5.0, 5.0)])[0][0]


def test_the_known_map_as_the_source():
    scen = load_scenario("corridor-box").with_overrides(
        controller="potential", planner="none",
        controller_params={"source": "map", "combine": "nearest"})
    run = simulate(scen, seed=0)
    assert run.collisions == 0 and run.reason in ("stuck", "goal reached", "time limit")
    with pytest.raises(InvalidOption, match="combine: nearest"):
        PotentialController(ROBOT, {"source": "map", "combine": "sum"})
    with pytest.raises(InvalidOption, match="rho0"):
        PotentialController(ROBOT, {"rho0": 0.0})


# ------------------------------------------------ Ge and Cui's goal beside an obstacle
GOAL_BY_WALL = """
map: {room: [6.0, 4.0], resolution: 0.1}
world: {add: [{box: [4.7, 0.1, 5.0, 3.9]}]}
start: [1.0, 2.0]
goal: [4.35, 2.0]
robot: {radius: 0.2, max_speed: 0.5}
planner: {name: none}
controller: {name: potential}
sim: {time_limit: 40}
"""


def test_ge_and_cui_gradient_is_the_potentials_and_vanishes_at_the_goal():
    from navlab.cspace.potential import PointObstacles, PotentialField

    rng = np.random.default_rng(4)
    obs = PointObstacles(rng.uniform(0, 4, (30, 2)))
    f = PotentialField((2.0, 2.0), obs, eta=0.5, rho0=1.5, combine="sum", goal_power=2.0)
    h = 1e-6
    for x in rng.uniform(0.5, 3.5, (40, 2)):
        num = [(f.value([x + e])[0] - f.value([x - e])[0]) / (2 * h)
               for e in (np.array([h, 0.0]), np.array([0.0, h]))]
        np.testing.assert_allclose(f.gradient([x])[0], num, rtol=1e-4, atol=1e-4)
    # at the goal the repulsion and its gradient are 0, whatever is near
    assert np.allclose(f.gradient([(2.0, 2.0)])[0], 0.0)
    assert f.value([(2.0, 2.0)])[0] == 0.0


def test_a_goal_beside_a_wall_is_reached_with_ge_and_cui_not_with_khatib():
    from navlab.sim import parse_scenario, simulate

    base = parse_scenario(GOAL_BY_WALL, "goal-by-wall.yaml")
    khatib = simulate(base.with_overrides(controller="potential",
                                          controller_params={"goal_power": 0.0},
                                          planner="none"), seed=0)
    assert khatib.reason == "stuck"
    assert any(e["kind"] == "local minimum" for e in khatib.events)
    ge_cui = simulate(base, seed=0)
    assert ge_cui.success and ge_cui.collisions == 0, (ge_cui.reason, ge_cui.events[-2:])
