"""The navigator's moving-obstacle perception, against the simulator's ground truth."""

from __future__ import annotations

import pytest

from navlab.core.errors import MapFormatError
from navlab.sim import load_scenario, parse_scenario, simulate


def test_the_crossing_person_is_tracked_with_one_id_and_small_errors():
    run = simulate(load_scenario("crossing"), seed=0)
    tr = run.to_dict()["tracks"]
    assert tr["prediction"] == "tracked"
    assert tr["ids"] >= 1 and tr["false_tracks"] == 0 and tr["id_switches"] == 0
    assert tr["position_rms_m"] < 0.1 and tr["velocity_rms_m_s"] < 0.25
    # the closest the robot's rim came to the person's, from the trajectory and the truth
    d = run.to_dict()
    assert d["min_gap_moving_m"] is not None and d["min_gap_moving_m"] > 0
    assert d["min_gap_moving_m"] >= d["min_gap_m"] - 1e-9


def test_a_static_map_has_no_moving_track_and_no_moving_gap():
    d = simulate(load_scenario("corridor-box"), seed=0).to_dict()
    assert d["tracks"]["ids"] == 0 and d["tracks"]["false_tracks"] == 0
    assert d["min_gap_moving_m"] is None
    assert d["success"]


def test_the_oracle_and_no_prediction():
    base = load_scenario("crossing")
    oracle = simulate(base.with_overrides(prediction="oracle"), seed=0).to_dict()
    assert oracle["tracks"]["prediction"] == "oracle"
    assert oracle["tracks"]["position_rms_m"] == 0.0 and oracle["tracks"]["id_switches"] == 0
    none = simulate(base.with_overrides(prediction="none"), seed=0).to_dict()
    assert none["tracks"]["ids"] == 0 and none["tracks"]["prediction"] == "none"


BASE = """\
map: {room: [6.0, 4.0]}
start: [1.0, 2.0]
goal: [5.0, 2.0]
"""


@pytest.mark.parametrize("block, where, words", [
    ("perception: {prediction: psychic}", "perception.prediction", "tracked"),
    ("perception: {predicton: oracle}", "perception.predicton", "prediction"),
    ("perception: {tracker: {gat: 3}}", "perception.tracker.gat", "gate"),
    ("perception: {tracker: {gate: -1}}", "perception.tracker", "gate"),
    ("perception: {min_speed: -0.5}", "perception.min_speed", ">= 0"),
])
def test_a_bad_perception_block_is_named_with_its_line(block, where, words):
    with pytest.raises(MapFormatError) as e:
        parse_scenario(BASE + block + "\n", "s.yaml")
    msg = str(e.value)
    assert msg.startswith("s.yaml:4:") and where in msg and words in msg, msg


DOOR_HELD = """\
name: door-held
map:
  room: [8.0, 4.0]
  resolution: 0.1
  walls: [[3.9, 0.1, 4.1, 1.5], [3.9, 2.5, 4.1, 3.9]]
world:
  moving:
    - {radius: 0.3, waypoints: [[4.0, 2.0], [4.0, 3.0], [7.0, 3.0]], speed: 0.4,
       mode: stop, start_time: 12.0}
robot: {radius: 0.2, max_speed: 0.5}
start: [1.0, 2.0]
goal: [7.0, 1.0]
sim: {time_limit: 60}
"""


def test_waiting_is_a_plan_when_someone_stands_in_the_only_door():
    """A person stands in the one door for 12 s, then walks out of it. Tracked, the
    robot waits (a ``wait`` event) and goes through once it is free; blind to what
    moves (prediction none) the same map has no path and the run ends so at 2 s."""
    scen = parse_scenario(DOOR_HELD, "door-held.yaml")
    run = simulate(scen, seed=0)
    kinds = [e["kind"] for e in run.events]
    assert "wait" in kinds and kinds.index("no path") < kinds.index("wait")
    assert run.success and run.collisions == 0, (run.reason, run.events[-3:])
    assert run.time_s > 12.0
    blind = simulate(scen.with_overrides(prediction="none"), seed=0)
    assert blind.reason == "no path" and blind.time_s <= 2.5


def test_a_collision_says_how_fast_the_robot_was_going():
    import numpy as np

    scen = load_scenario("crossing-timed").with_overrides(controller="pure-pursuit",
                                                          prediction="none")
    run = simulate(scen, seed=0)
    (ev,) = [e for e in run.events if e["kind"] == "collision"]
    tr = run.trajectory
    k = int(np.searchsorted(tr[:, 0], ev["t"], side="right")) - 1
    # the speed of the period in which it was hit: the trajectory's speed column there
    # (the sample at the period's start or end)
    near = np.abs(tr[max(k - 1, 0):k + 2, 4])
    assert ev["robot_speed_m_s"] >= 0 and np.min(np.abs(near - ev["robot_speed_m_s"])) < 0.1
