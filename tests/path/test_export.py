"""Waypoint export: CSV, JSON, ROS nav_msgs/Path YAML, atomic writes."""

from __future__ import annotations

import csv
import json
import math
import os

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.path import headings, waypoints_xy, write_waypoints

points = st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=1, max_size=30)


def expected_yaw(p):
    """Heading of the next distinct move (the last point keeps the one it arrives with)."""
    out = []
    for i in range(len(p)):
        nxt = next((j for j in range(i, len(p) - 1) if p[j + 1] != p[j]), None)
        if nxt is None:
            prev = next((j for j in range(len(p) - 2, -1, -1) if p[j + 1] != p[j]), None)
            if prev is None:
                out.append(0.0)
                continue
            nxt = prev
        out.append(math.atan2(p[nxt + 1][1] - p[nxt][1], p[nxt + 1][0] - p[nxt][0]))
    return out


@given(points)
def test_headings_follow_the_path(p):
    np.testing.assert_allclose(headings(p), expected_yaw(p), atol=1e-12)


@given(points)
def test_three_formats_round_trip(tmp_path_factory, p):
    d = tmp_path_factory.mktemp("w")
    yaw = expected_yaw(p)
    with open(write_waypoints(d / "w.csv", p), newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [list(r) for r in rows[:1]] == [["x", "y", "yaw"]] or not rows
    np.testing.assert_allclose([[float(r["x"]), float(r["y"])] for r in rows], p, atol=1e-6)
    np.testing.assert_allclose([float(r["yaw"]) for r in rows], yaw, atol=1e-6)

    doc = json.loads(write_waypoints(d / "w.json", p, frame_id="odom").read_text())
    assert doc["frame_id"] == "odom" and doc["units"] == "m"
    np.testing.assert_allclose([[w["x"], w["y"]] for w in doc["waypoints"]], p, atol=1e-6)

    ros = yaml.safe_load(write_waypoints(d / "w.yaml", p, frame_id="map").read_text())
    assert ros["header"]["frame_id"] == "map" and set(ros["header"]["stamp"]) == {"sec", "nanosec"}
    assert len(ros["poses"]) == len(p)
    for pose, (x, y), a in zip(ros["poses"], p, yaw, strict=True):
        assert pose["header"]["frame_id"] == "map"
        pos, q = pose["pose"]["position"], pose["pose"]["orientation"]
        assert pos["x"] == pytest.approx(x, abs=1e-6) and pos["y"] == pytest.approx(y, abs=1e-6)
        assert pos["z"] == 0.0 and q["x"] == 0.0 and q["y"] == 0.0
        assert math.hypot(q["z"], q["w"]) == pytest.approx(1.0, abs=1e-5)
        back = 2 * math.atan2(q["z"], q["w"])
        assert math.cos(back - a) == pytest.approx(1.0, abs=1e-6)


def test_waypoints_xy_uses_the_map_frame():
    g = GridMap.from_occupancy(np.zeros((10, 10), bool), resolution=0.05, origin=(1, 2, 0))
    np.testing.assert_allclose(waypoints_xy(g, [(0, 9), (2.5, 9)]), [[1.025, 2.025],
                                                                      [1.15, 2.025]])
    with pytest.raises(InvalidOption, match="no resolution"):
        waypoints_xy(g.replace(resolution=None), [(0, 0)])


def test_bad_suffix_and_empty_path(tmp_path):
    with pytest.raises(InvalidOption, match=r"use a \.csv, \.json or \.yaml"):
        write_waypoints(tmp_path / "w.txt", [(0, 0)])
    with pytest.raises(InvalidOption, match="no waypoints"):
        write_waypoints(tmp_path / "w.csv", np.zeros((0, 2)))


def test_writes_are_atomic(tmp_path, monkeypatch):
    target = tmp_path / "w.csv"
    target.write_text("old\n")

    def boom(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(MapFormatError, match="cannot write: No space left on device"):
        write_waypoints(target, [(0, 0), (1, 1)])
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.csv"]
    monkeypatch.undo()
    with pytest.raises(MapFormatError, match="the directory does not exist"):
        write_waypoints(tmp_path / "nope" / "w.json", [(0, 0)])
