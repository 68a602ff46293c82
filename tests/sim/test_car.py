"""Cars in the simulator: the kinematic bicycle, the trackers, the three built-in scenarios."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

from navlab.cli.app import main
from navlab.core.errors import InvalidOption, MapFormatError
from navlab.local.car import CarTracker, segments
from navlab.robot.car import CarSpec, CarState
from navlab.sim.car import CarScenario, drive_car
from navlab.sim.scenario import car_builtin_names, load_any, parse_any, parse_scenario

CAR = CarSpec()


def test_the_bicycle_drives_its_exact_arc():
    # held steering: a circle of radius L / tan(delta) about the turn centre
    delta = math.radians(20)
    r = CAR.wheelbase / math.tan(delta)
    s = CarState(0.0, 0.0, 0.0, v=0.4, steer=delta)
    for _ in range(50):
        s = CAR.step(s, 0.4, delta, 0.1)
        assert math.hypot(s.x, s.y - r) == pytest.approx(r, abs=1e-12)
    assert s.theta == pytest.approx(math.remainder(0.4 * 5.0 / r, 2 * math.pi), abs=1e-9)
    back = CAR.step(CarState(0, 0, 0, -0.2), -0.2, 0.0, 1.0)
    assert (back.x, back.y) == pytest.approx((-0.2, 0.0))


def test_limits_hold_speed_accel_and_steering_rate():
    s = CarState(0, 0, 0, v=0.0, steer=0.0)
    v, st = CAR.limits(s, 5.0, 1.5, 0.1)
    assert v == pytest.approx(CAR.max_accel * 0.1)
    assert st == pytest.approx(math.radians(CAR.max_steer_rate_deg) * 0.1)
    v, st = CAR.limits(CarState(0, 0, 0, v=-0.3, steer=CAR.max_steer), -9.0, 9.0, 1.0)
    assert v == -CAR.max_reverse_speed and st == pytest.approx(CAR.max_steer)
    assert CAR.min_turn_radius == pytest.approx(0.65 / math.tan(math.radians(35)))
    with pytest.raises(InvalidOption, match=r"robot\.width must be a number > 0"):
        CarSpec(width=0)
    with pytest.raises(InvalidOption, match=r"rear_overhang 1\.2 must be shorter"):
        CarSpec(rear_overhang=1.2)


def test_segments_split_at_the_cusps():
    assert segments(np.array([1, 1, -1, -1, -1])) == [(0, 1, 1), (1, 4, -1)]
    assert segments(np.array([-1, -1])) == [(0, 1, -1)]


@pytest.mark.parametrize("name, within", [("pure-pursuit", 0.05), ("stanley", 0.03)])
def test_the_trackers_follow_an_arc_within_a_few_centimetres(name, within):
    r = 1.2
    pts = [(x, 0.0, 0.0) for x in np.arange(0, 1.0, 0.02)]
    pts += [(1.0 + r * math.sin(a), r - r * math.cos(a), a)
            for a in np.arange(0, math.pi / 2, 0.02 / r)]
    p = np.array(pts)
    tr = CarTracker(CAR, p, np.ones(len(p), dtype=np.int8), name)
    s = CarState(0, 0, 0)
    worst = 0.0
    for _ in range(600):
        v, st = CAR.limits(s, *tr.command(s, 0.05), 0.05)
        s = CAR.step(s, v, st, 0.05)
        worst = max(worst, float(np.hypot(p[:, 0] - s.x, p[:, 1] - s.y).min()))
        if tr.done:
            break
    assert tr.done and worst < within       # pure pursuit cuts the corner a little
    assert math.hypot(s.x - p[-1, 0], s.y - p[-1, 1]) < 0.05


def _body_hits(scen, run):
    """Whether the body at any sampled pose of the run overlaps a true obstacle (shapely)."""
    world = scen.world()
    f = world.frame
    walls = unary_union([box(*f.to_world((x - .5, y + .5)), *f.to_world((x + .5, y - .5)))
                         for y, x in zip(*np.nonzero(world.true.occupancy), strict=True)])
    for t, x, y, th, _v, _s in run.trajectory:
        body = Polygon(scen.robot.footprint.outline((x, y, th), y_down=False))
        if body.intersection(walls).area > 1e-9:
            return t
    return None


@pytest.mark.parametrize("name", ["parallel-parking", "garage", "narrow-turn"])
def test_the_three_scenarios_park_and_turn_without_touching_anything(name):
    assert name in car_builtin_names()
    scen = load_any(name)
    assert isinstance(scen, CarScenario)
    # both trackers (Stanley on the parking is the slowest run: pure pursuit there)
    for ctrl in (("pure-pursuit",) if name == "parallel-parking" else
                 ("pure-pursuit", "stanley")):
        run = drive_car(scen.with_overrides(controller=ctrl))
        assert run.success and run.collisions == 0, (ctrl, run.reason, run.events)
        assert run.position_error_m <= scen.goal_tolerance
        assert run.heading_error_deg <= math.degrees(scen.heading_tolerance) + 1e-9
        assert _body_hits(scen, run) is None
        tr = run.trajectory
        v, steer = tr[:, 4], tr[:, 5]
        assert v.max() <= CAR.max_speed + 1e-9 and v.min() >= -CAR.max_reverse_speed - 1e-9
        assert np.abs(steer).max() <= CAR.max_steer + 1e-9
        dt = np.diff(tr[:, 0])
        ok = dt > 1e-9
        assert np.all(np.abs(np.diff(v))[ok] <= CAR.max_accel * dt[ok] + 1e-9)
    if name in ("parallel-parking", "garage"):
        assert run.cusps_driven >= 1 and (run.directions == -1).any()   # it reversed in


def test_an_obstacle_the_map_lacks_is_hit_and_said(tmp_path):
    text = load_any("narrow-turn").source
    assert text == "builtin:narrow-turn"
    from navlab.sim.scenario import builtin_path

    doc = builtin_path("narrow-turn").read_text()
    doc = doc.replace("robot: {kind: car", "world:\n  add:\n    - box: [2.4, 0.6, 2.6, 1.4]\n"
                                           "robot: {kind: car")
    scen = parse_any(doc, "blocked.yaml")
    run = drive_car(scen)
    assert not run.success and run.reason == "collision" and run.collisions == 1
    hit = next(e for e in run.events if e["kind"] == "collision")
    # the rear axle where the body's nose (0.8 m ahead) meets the box's face at x = 2.4
    assert hit["where"][0] + 0.8 == pytest.approx(2.4, abs=0.03)


@pytest.mark.parametrize("extra, words", [
    ("sensor: {beams: 90}\n", "sensor: sensor is not simulated for a car yet"),
    ("controller: {name: dwa}\n", "controller.name: must be one of pure-pursuit, stanley"),
    ("planner: {name: astar}\n", "planner.name: a car plans with hybrid-astar or lattice"),
])
def test_a_car_scenario_refuses_what_it_cannot_do_in_one_line(extra, words):
    from navlab.sim.scenario import builtin_path

    doc = builtin_path("garage").read_text()
    doc = "\n".join(ln for ln in doc.splitlines()
                    if not ln.startswith(("controller:", "planner:"))) + "\n" + extra
    with pytest.raises(MapFormatError) as e:
        parse_any(doc, "car.yaml")
    assert words in str(e.value) and "\n" not in str(e.value)


def test_round_robots_keep_their_reader():
    with pytest.raises(MapFormatError, match="goal_heading_deg: goes with a car"):
        parse_scenario("map: {ascii: '....', resolution: 1}\nstart: [0.5, 0.5]\n"
                       "goal: [3.5, 0.5]\ngoal_heading_deg: 90\n")
    from navlab.sim.scenario import builtin_path

    with pytest.raises(MapFormatError, match="a car's scenario"):
        parse_scenario(builtin_path("garage").read_text(), "garage.yaml")


def test_simulate_runs_a_car_from_the_command_line(capsys, tmp_path):
    png, csv = tmp_path / "g.png", tmp_path / "g.csv"
    code = main(["simulate", "builtin:garage", "--json", "--plot", str(png),
                 "--trajectory", str(csv)])
    out = capsys.readouterr().out
    d = json.loads(out)
    assert code == 0 and d["success"] and d["robot"] == "car" and d["collisions"] == 0
    from jsonschema import Draft202012Validator

    from navlab import schemas

    Draft202012Validator(schemas.schema("simulate")["$defs"]["car"]).validate(d)
    assert png.stat().st_size > 10_000
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert rows.shape[1] == 6 and rows[-1, 0] == pytest.approx(d["time_s"])
    code = main(["simulate", "builtin:garage", "--controller", "dwa"])
    err = capsys.readouterr().err
    assert code == 2 and "--controller for a car must be one of pure-pursuit, stanley" in err
    code = main(["simulate", "--list"])
    listing = capsys.readouterr().out
    assert all(n in listing for n in ("parallel-parking", "garage", "narrow-turn", "u-trap"))


def test_pictures_of_a_car_run(tmp_path):
    from PIL import Image

    from navlab.viz.car import animate_car_run, plot_car_run

    scen = load_any("narrow-turn")
    run = drive_car(scen)
    fig = plot_car_run(scen, run, tmp_path / "turn.png")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"obstacle", "plan, forward", "driven (rear axle)", "body along the drive",
            "start", "goal pose"} <= set(labels)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    gif = animate_car_run(scen, run, tmp_path / "turn.gif", max_frames=12)
    with Image.open(gif) as im:
        assert im.n_frames == 12
    with pytest.raises(InvalidOption, match=r"use a \.gif file name"):
        animate_car_run(scen, run, tmp_path / "turn.png")


def test_following_the_trajectory_in_time_arrives_when_it_says():
    from dataclasses import replace

    scen = replace(load_any("narrow-turn"), follow="trajectory")
    run = drive_car(scen)
    assert run.success and run.collisions == 0 and len(run.trajectory_s) == 1
    # the plan timed under the car's limits says when it arrives; the car keeps to it
    assert run.time_s == pytest.approx(run.trajectory_s[0], rel=0.1)
    path_run = drive_car(load_any("narrow-turn"))
    assert path_run.follow == "path" and path_run.trajectory_s == []
