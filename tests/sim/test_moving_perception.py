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
