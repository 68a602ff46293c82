"""People who react (navlab.sim.agents): the social force against its formula, ORCA and
the social force keeping clear of a robot in their way and of the walls, histories
that answer any time, and runs that stay a pure function of scenario and seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.sim.agents import DEFAULTS, ReactiveDisc
from navlab.sim.world import MovingDisc, World


def room(w=60, h=40, res=0.1):
    occ = np.zeros((h, w), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return GridMap.from_occupancy(occ, resolution=res)


def test_one_social_force_step_is_the_formula():
    """Helbing and Molnar 1995, computed here from the parameters alone."""
    q = DEFAULTS["social-force"]
    d = ReactiveDisc(0.25, ((0.0, 0.0), (10.0, 0.0)), 0.6)
    d.step(0.0, 0.1, [], None)                 # from rest: (v0 e - 0) / tau for 0.1 s
    v1 = np.array(d.velocity_at(0.0))
    np.testing.assert_allclose(v1, [0.6 / q["tau"] * 0.1, 0.0], atol=1e-12)
    # one agent ahead and to the left, a wall below; then the next step by hand
    p = d.position(0.1)
    other = (p[0] + 1.0, p[1] + 0.4, 0.0, 0.0, 0.3, True)
    wall = (p[0], p[1] - 0.5, 0.5)
    d.step(0.1, 0.1, [other], wall)
    dv = np.array([other[0], other[1]]) - p
    dist = float(np.hypot(*dv))
    n = -dv / dist
    heading = v1 / np.hypot(*v1)
    cos_phi = float(-n @ heading)
    w = q["lambda"] + (1 - q["lambda"]) * (1 + cos_phi) / 2
    f = (np.array([0.6, 0.0]) - v1) / q["tau"]
    f = f + q["A"] * math.exp((0.25 + 0.3 - dist) / q["B"]) * w * n
    f = f + q["A_wall"] * math.exp((0.25 - 0.5) / q["B_wall"]) * np.array([0.0, 1.0])
    # the drive points at the goal from where it is now (not exactly +x any more)
    e = np.array([10.0, 0.0]) - p
    f += (0.6 * e / np.hypot(*e) - np.array([0.6, 0.0])) / q["tau"]
    np.testing.assert_allclose(d.velocity_at(0.1), v1 + 0.1 * f, atol=1e-12)


def _closest(world, k, robot_xy, robot_r, t1, step=0.01):
    m = world.moving[k]
    ts = np.arange(0.0, t1, step)
    q = np.array([m.position(t) for t in ts])
    return float(np.min(np.hypot(q[:, 0] - robot_xy[0], q[:, 1] - robot_xy[1])) - m.radius
                 - robot_r), q


@pytest.mark.parametrize("behaviour", ["social-force", "orca"])
def test_a_person_walks_round_a_robot_standing_in_the_way_and_arrives(behaviour):
    g = room()
    d = ReactiveDisc(0.25, ((1.0, 2.0), (5.0, 2.0)), 0.5, mode="stop", behaviour=behaviour)
    w = World(g, moving=[d])
    robot = (3.0, 2.03, 0.0, 0.0, 0.2)
    for k in range(200):
        w.step_reactive(0.1 * k, 0.1, [robot])
    gap, q = _closest(w, 0, robot[:2], robot[4], 20.0)
    assert gap > 0.0, gap                                   # never touched the robot
    assert math.dist(q[-1], (5.0, 2.0)) < 0.3               # and got there
    # the walls too (the room's inside is 0.1 .. 5.9 x 0.1 .. 3.9)
    assert q[:, 1].min() - 0.25 >= 0.1 - 1e-9 and q[:, 1].max() + 0.25 <= 3.9 + 1e-9
    # the scenario's disc is not the world's: it stays at its start
    assert d.position(20.0).tolist() == [1.0, 2.0]


def test_two_orca_people_walking_at_each_other_pass_without_touching():
    g = room(80, 40)
    a = ReactiveDisc(0.25, ((1.0, 2.0), (7.0, 2.0)), 0.5, mode="stop", behaviour="orca")
    b = ReactiveDisc(0.25, ((7.0, 2.02), (1.0, 2.02)), 0.5, mode="stop", behaviour="orca")
    w = World(g, moving=[a, b])
    for k in range(250):
        w.step_reactive(0.1 * k, 0.1, [])
    ts = np.arange(0.0, 25.0, 0.01)
    pa = np.array([w.moving[0].position(t) for t in ts])
    pb = np.array([w.moving[1].position(t) for t in ts])
    assert np.min(np.hypot(*(pa - pb).T)) > 0.5 - 1e-6
    assert math.dist(pa[-1], (7.0, 2.0)) < 0.3 and math.dist(pb[-1], (1.0, 2.02)) < 0.3


def test_pieces_agree_with_positions_and_a_schedule_disc_is_seen_by_the_reactive_one():
    g = room()
    sched = MovingDisc(0.2, ((5.0, 3.0), (5.0, 1.0)), speed=0.3, mode="stop")
    d = ReactiveDisc(0.25, ((1.0, 2.0), (5.5, 2.0)), 0.5, mode="stop")
    w = World(g, moving=[sched, d])
    for k in range(120):
        w.step_reactive(0.1 * k, 0.1, [])
    m = w.moving[1]
    for ta, tb, qx, qy, ux, uy in m.pieces(0.05, 11.97):
        for s in np.linspace(ta, tb, 4):
            np.testing.assert_allclose(m.position(s), [qx + ux * (s - ta), qy + uy * (s - ta)],
                                       atol=1e-9)
    ts = np.arange(0.0, 12.0, 0.01)
    gap = min(math.dist(m.position(t), sched.position(t)) - 0.45 for t in ts)
    assert gap > 0.0
    # the oracle's truth has the reactive disc's own velocity
    _xy, v, _r = w.moving_truth(5.0)
    np.testing.assert_allclose(v[1], m.velocity_at(5.0))


def test_nearest_wall_against_brute_force():
    g = room(30, 20)
    occ = g.occupancy.copy()
    occ[8:12, 14:16] = True
    w = World(GridMap.from_occupancy(occ, resolution=0.1))
    rng = np.random.default_rng(0)
    rows, cols = np.nonzero(occ)
    for x, y in rng.uniform([0.15, 0.15], [2.85, 1.85], (40, 2)):
        wx, wy, d = w.nearest_wall(x, y, 10.0)
        # the nearest point of every blocked square
        x0 = cols * 0.1
        y0 = (20 - 1 - rows) * 0.1
        dx = np.maximum(np.maximum(x0 - x, x - (x0 + 0.1)), 0)
        dy = np.maximum(np.maximum(y0 - y, y - (y0 + 0.1)), 0)
        best = float(np.min(np.hypot(dx, dy)))
        # the transform's nearest cells of the 3 x 3 cells round the point hold its own
        assert best - 1e-9 <= d <= best + 1e-9
        assert math.isclose(math.hypot(x - wx, y - wy), d)


def test_bad_reactive_discs_are_refused():
    with pytest.raises(InvalidOption, match="behaviour"):
        ReactiveDisc(0.2, ((0, 0), (1, 0)), 0.5, behaviour="telepathy")
    with pytest.raises(InvalidOption, match="unknown orca parameter 'tau'"):
        ReactiveDisc(0.2, ((0, 0), (1, 0)), 0.5, behaviour="orca", params={"tau": 1.0})
    with pytest.raises(InvalidOption, match="two or more waypoints"):
        ReactiveDisc(0.2, ((0, 0),), 0.5)


REACTIVE_SCENARIO = """\
name: reactive-hall
map: {room: [10.0, 6.0], resolution: 0.1}
world:
  moving:
    - {radius: 0.25, waypoints: [[8.5, 3.0], [1.5, 3.1]], speed: 0.5, mode: bounce,
       behaviour: social-force}
    - {radius: 0.25, waypoints: [[5.0, 5.2], [5.0, 0.8]], speed: 0.4, mode: bounce,
       behaviour: {name: orca, time_horizon: 2.0}}
robot: {radius: 0.2, max_speed: 0.6}
start: [1.0, 3.0]
goal: [9.0, 3.0]
sim: {time_limit: 40}
"""


def test_a_scenario_with_people_who_react_runs_and_repeats():
    from navlab.sim import parse_scenario, simulate

    scen = parse_scenario(REACTIVE_SCENARIO, "hall.yaml")
    assert [type(m).__name__ for m in scen.moving] == ["ReactiveDisc", "ReactiveDisc"]
    assert scen.moving[1].params["time_horizon"] == 2.0
    a = simulate(scen, seed=0).to_dict()
    b = simulate(scen, seed=0).to_dict()
    for d in (a, b):
        for k in ("compute_ms_median", "compute_ms_max", "plan_ms_total", "setup_ms",
                  "plan_setup_ms", "control_setup_ms", "compiled"):
            d.pop(k)
        d["events"] = [{k: v for k, v in e.items() if k != "time_ms"} for e in d["events"]]
    assert a == b                       # a pure function of scenario and seed
    assert a["success"] and a["collisions"] == 0, (a["reason"], a["events"][-3:])
    # the people really reacted: the one walking at the robot left its straight line
    run = simulate(scen, seed=0)
    ys = [run.world.moving[0].position(t)[1] for t in np.arange(0.0, a["time_s"], 0.1)]
    assert max(abs(y - 3.05) for y in ys) > 0.1


@pytest.mark.parametrize("line, where, words", [
    ("behaviour: telepathy", "world.moving[0].behaviour", "social-force"),
    ("behaviour: {name: orca, tau: 1}", "world.moving[0].behaviour.tau", "time_horizon"),
    ("behaviour: {name: orca, time_horizon: -1}", "world.moving[0].behaviour.time_horizon",
     "> 0"),
])
def test_a_bad_behaviour_is_named_with_its_line(line, where, words):
    from navlab.core.errors import MapFormatError
    from navlab.sim import parse_scenario

    text = ("map: {room: [6.0, 4.0]}\nstart: [1.0, 2.0]\ngoal: [5.0, 2.0]\nworld:\n"
            "  moving:\n    - {radius: 0.2, waypoints: [[4, 1], [4, 3]], speed: 0.3, "
            + line + "}\n")
    with pytest.raises(MapFormatError) as e:
        parse_scenario(text, "s.yaml")
    msg = str(e.value)
    assert msg.startswith("s.yaml:6:") and where in msg and words in msg, msg
