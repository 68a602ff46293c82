"""Nearness Diagram: the situation follows its table on constructed scans, and the
action laws point where the paper's laws point."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from navlab.local.nd import NearnessDiagram, nearness, regions, situation
from navlab.robot.model import RobotSpec, State

from ._scans import arc, observation, segment

ROBOT = RobotSpec(radius=0.2, max_speed=0.6, max_omega=1.5)

#: The decision table of Minguez and Montano (2004), written out.
TABLE = {
    # (low safety, obstacles on both sides, goal in region, wide region)
    (True, False): "LS1",
    (True, True): "LS2",
}


def expected(low: bool, both: bool, goal: bool, wide: bool) -> str:
    if low:
        return TABLE[(True, both)]
    if goal:
        return "HSGR"
    return "HSWR" if wide else "HSNR"


@pytest.mark.parametrize("case", list(itertools.product([False, True], repeat=4)))
def test_the_situation_table(case):
    assert situation(*case) == expected(*case)


def evaluate(points, state, goal):
    c = NearnessDiagram(ROBOT)
    c.reset(goal, state)
    return c, c.evaluate(observation(points, state, goal=goal))


def deg(a: float) -> float:
    return math.degrees((a + math.pi) % (2 * math.pi) - math.pi)


def test_open_space_is_high_safety_goal_in_region():
    s = State(5.0, 5.0, 0.3)
    _, ev = evaluate(np.zeros((0, 2)), s, (8.0, 7.0))
    assert ev["situation"] == "HSGR"
    assert ev["theta"] == pytest.approx(math.atan2(2.0, 3.0))


def test_a_wide_region_past_a_wall_is_HSWR_and_heads_half_s_max_past_its_gap():
    # a wall 1.5 m ahead hides the goal; beyond its ends, open space
    s = State(2.0, 5.0, 0.0)
    wall = segment(3.5, 3.6, 3.5, 6.6)
    c, ev = evaluate(wall, s, (6.0, 5.1))
    assert ev["situation"] == "HSWR"
    step = 360 / c.params["sectors"]
    # the rising gap is the wall's upper end (the one nearer the goal's direction)
    top = math.degrees(math.atan2(1.6, 1.5))
    assert abs(ev["s_rd"] * step - top) <= 2 * step
    assert ev["sigma"] == 1
    assert deg(ev["theta"]) == pytest.approx(ev["s_rd"] * step + c.params["s_max"] / 2 * step)


def test_a_narrow_opening_is_HSNR_and_heads_for_its_middle():
    # a long wall 1.5 m ahead with a 0.8 m opening; the goal behind it, off to the
    # side so that the robot cannot slide straight to it
    s = State(2.0, 5.0, 0.0)
    wall = np.vstack([segment(3.5, 1.5, 3.5, 4.9), segment(3.5, 5.7, 3.5, 8.5)])
    c, ev = evaluate(wall, s, (6.0, 7.0))
    assert ev["situation"] == "HSNR"
    reg = ev["region"]
    assert reg["width"] <= c.params["s_max"]
    middle = math.degrees(math.atan2(5.3 - 5.0, 1.5))
    assert abs(deg(ev["theta"]) - middle) <= 4.0, (deg(ev["theta"]), middle)


def test_an_obstacle_in_the_security_zone_on_one_side_is_LS1_and_turns_away():
    s = State(5.0, 5.0, 0.0)
    post = arc(5.4, 5.3, 0.1, 0, 2 * math.pi)           # ahead, a little to the left
    c, ev = evaluate(post, s, (9.0, 5.0))
    assert ev["low_safety"] and ev["clearance"] < c.params["d_s"]
    assert ev["situation"] == "LS1"
    # away from the post: to the right of the goal's direction, more as it comes closer
    assert deg(ev["theta"]) < -1.0
    closer = arc(5.38, 5.3, 0.1, 0, 2 * math.pi)
    _, ev2 = evaluate(closer, s, (9.0, 5.0))
    assert ev2["situation"] == "LS1" and deg(ev2["theta"]) < deg(ev["theta"])


def test_obstacles_in_the_security_zone_on_both_sides_are_LS2_and_centre_the_robot():
    s = State(5.0, 5.0, 0.0)
    corridor = np.vstack([segment(4.0, 5.42, 7.0, 5.42), segment(4.0, 4.58, 7.0, 4.58)])
    _, ev = evaluate(corridor, s, (9.0, 5.0))
    assert ev["situation"] == "LS2"
    assert abs(deg(ev["theta"])) < 3.0
    # off centre, nearer the lower wall: it turns up, towards the side with more room
    _, ev2 = evaluate(corridor, State(5.0, 4.95, 0.0), (9.0, 5.0))
    assert ev2["situation"] == "LS2" and deg(ev2["theta"]) > 3.0


def test_regions_and_gaps_of_a_constructed_diagram():
    R = 0.2
    d = np.full(36, 10.0)
    d[0:6] = 1.0           # a near obstacle over 60 degrees
    d[6:9] = 1.3           # steps of less than 2R do not make a gap
    d[20:24] = 2.0
    regs = regions(d, R)
    starts = [(r["start"], r["end"], r["rise_start"], r["rise_end"]) for r in regs]
    # each gap rises towards its deeper side: into the open regions, out of the near ones
    assert starts == [(0, 8, False, False), (9, 19, True, True), (20, 23, False, False),
                      (24, 35, True, True)]
    # the nearness diagram of points puts each in the sector of its direction
    px = np.array([1.0, 0.0, -2.0])
    py = np.array([0.0, 1.5, 0.0])
    nd = nearness(px, py, 0.0, 0.0, 8)
    assert nd[0] == 1.0 and nd[2] == 1.5 and nd[4] == 2.0 and np.isinf(nd[[1, 3, 5, 6, 7]]).all()


def test_boxed_in_it_turns_on_the_spot_and_flags_blocked():
    s = State(5.0, 5.0, 0.0)
    c = NearnessDiagram(ROBOT)
    c.reset((9.0, 5.0), s)
    obs = observation(arc(5.0, 5.0, 0.45, 0, 2 * math.pi, 0.01), s)
    assert c.evaluate(obs)["situation"] is None
    cmd = c.step(obs)
    assert cmd.flag == "blocked" and cmd.v == 0.0
    assert c.report()["steps_without_region"] == 1
