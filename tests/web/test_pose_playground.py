"""The playground in (x, y, theta): headings, a footprint, the kinematics and a turning radius.

API: ``/api/plan`` and ``/api/compare`` pass ``start_heading_deg``, ``goal_heading_deg``,
``kinematics``, ``min_turn_radius`` and ``footprint`` to the pose planners (hybrid-astar,
lattice) and answer their poses, directions and cusps, the footprint once and the poses
to draw it at; the poses start at the start pose and end at the goal pose, a cell apart
at most, the footprint clear of every wall (checked here with shapely); a grid planner
ignores the fields with a note naming them; bad values answer 422 naming the field.
Page (headless Chromium, as ``test_page.py``): choosing hybrid-astar shows the pose
inputs, running it draws the poses (footprints, reverse parts, cusps, heading arrows).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient
from shapely.geometry import Point, Polygon, box
from shapely.ops import unary_union

from navlab import GridMap, plan
from navlab.geometry.footprint import Footprint
from navlab.web.app import create_app
from navlab.web.service import Limits

LIMITS = Limits(max_side=300, max_cells=300 * 300, max_expansions=500_000, max_time_s=10.0,
                max_compare=5)
ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(LIMITS)) as c:
        yield c


def room(w, h, block=None):
    """A room with a wall round it (and a block ``(x0, y0, x1, y1)`` of walls, inclusive)."""
    occ = np.zeros((h, w), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    if block:
        x0, y0, x1, y1 = block
        occ[y0:y1 + 1, x0:x1 + 1] = True
    return ["".join("#" if b else "." for b in r) for r in occ], occ


def field(resp):
    return [tuple(d["loc"]) for d in resp.json()["detail"]]


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def outline(fp, pose):
    x, y, th = pose
    if fp.is_disc:
        return Point(x, y).buffer(max(fp.radius, 1e-9), quad_segs=32)
    c, s = math.cos(th), math.sin(th)
    return Polygon([(x + c * vx - s * vy, y - (s * vx + c * vy)) for vx, vy in fp.vertices])


def check_poses(d, occ, start, goal):
    """The answer's poses: from the start pose to the goal pose, a cell apart, clear."""
    poses = np.array(d["poses"])
    n = len(poses)
    assert d["found"] and poses.shape == (n, 3) and n >= 2
    assert len(d["directions"]) == n and set(d["directions"]) <= {-1, 1}
    np.testing.assert_allclose(poses[:, :2], np.array(d["path"]), atol=1e-9)
    for pose, want in ((poses[0], start), (poses[-1], goal)):
        assert math.hypot(pose[0] - want[0], pose[1] - want[1]) <= 0.05, (pose, want)
        if want[2] is not None:
            assert abs(wrap(pose[2] - math.radians(want[2]))) <= math.radians(1), (pose, want)
    assert np.hypot(*np.diff(poses[:, :2], axis=0).T).max() <= 1.0 + 1e-9
    assert d["cusps"] == np.flatnonzero(np.diff(d["directions"]) != 0).tolist()
    # the footprint, sent once, clear of every wall at every pose
    shape = d["footprint_shape"]
    fp = Footprint.parse(shape["spec"])
    assert shape["kind"] == fp.kind and np.allclose(np.reshape(shape["vertices"], (-1, 2)),
                                                          fp.vertices)
    h, w = occ.shape
    walls = unary_union([box(x - .5, y - .5, x + .5, y + .5)
                         for y, x in zip(*np.nonzero(occ), strict=True)])
    inside = box(-0.5, -0.5, w - 0.5, h - 0.5)
    for p in poses:
        o = outline(fp, p)
        assert inside.contains(o) and not o.intersects(walls), p
    # the poses to draw the footprint at: the ends, every cusp, spaced between
    idx = d["outline_indices"]
    assert idx == sorted(set(idx)) and {0, n - 1, *d["cusps"]} <= set(idx)
    assert all(0 <= i < n for i in idx)
    return poses


# ------------------------------------------------------------------ the API
@pytest.mark.parametrize("algorithm", ["hybrid-astar", "lattice"])
def test_a_pose_plan_goes_from_the_start_pose_to_the_goal_pose(client, algorithm):
    rows, occ = room(40, 25, block=(15, 6, 22, 18))
    body = {"grid": rows, "start": [5, 12], "goal": [33, 8], "algorithm": algorithm,
            "start_heading_deg": 90, "goal_heading_deg": -45, "footprint": "rect:4,2,1",
            "kinematics": "car", "min_turn_radius": 3}
    r = client.post("/api/plan", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    check_poses(d, occ, (5, 12, 90), (33, 8, -45))
    assert d["options"]["footprint"] == "rect:4,2,1" and d["options"]["kinematics"] == "car"
    assert d["options"]["min_turn_radius"] == 3.0
    assert d["min_turn_radius"] is None or d["min_turn_radius"] >= 3.0 - 1e-6
    assert d["arc_length"] >= d["length"] - 1e-9
    assert "expansion_order" in d
    # the API is a thin layer: the library's answer for the same options
    lib = plan(GridMap.from_occupancy(occ), (5, 12), (33, 8), algorithm,
               start_pose=(5.0, 12.0, math.radians(90)),
               goal_pose=(33.0, 8.0, math.radians(-45)), footprint="rect:4,2,1",
               kinematics="car", min_turn_radius=3.0)
    np.testing.assert_allclose(d["poses"], lib.poses, atol=1e-9)
    assert d["cusps"] == lib.cusps


def test_turning_round_in_a_corridor_reverses_with_cusps(client):
    rows, occ = room(30, 9)
    body = {"grid": rows, "start": [8, 4], "goal": [8, 4], "algorithm": "hybrid-astar",
            "start_heading_deg": 0, "goal_heading_deg": 180, "footprint": "rect:4,2,1",
            "kinematics": "car", "min_turn_radius": 3}
    d = client.post("/api/plan", json=body).json()
    check_poses(d, occ, (8, 4, 0), (8, 4, 180))
    assert d["cusps"] and -1 in d["directions"]
    # forward only, the same turn has no cusp (or no path in so narrow a corridor)
    d = client.post("/api/plan", json={**body, "kinematics": "car-forward"}).json()
    assert not d["found"] or (d["cusps"] == [] and set(d["directions"]) == {1})
    assert d["status"] in ("found", "no_path", "expansion_limit", "time_limit")


def test_any_heading_at_the_goal_and_the_defaults(client):
    rows, occ = room(40, 25)
    body = {"grid": rows, "start": [5, 12], "goal": [30, 6], "algorithm": "hybrid-astar",
            "start_heading_deg": 180, "goal_heading_deg": None, "footprint": "disc:1"}
    d = client.post("/api/plan", json=body).json()
    check_poses(d, occ, (5, 12, 180), (30, 6, None))
    assert d["options"]["goal_pose"][2] is None
    assert d["footprint_shape"] == {"spec": "disc:1", "kind": "disc", "radius": 1.0,
                                    "vertices": []}
    # no pose field at all: the planner's defaults (a point facing the goal)
    d = client.post("/api/plan", json={"grid": rows, "start": [5, 12], "goal": [30, 6],
                                       "algorithm": "lattice"}).json()
    assert d["found"] and d["footprint_shape"]["spec"] == "disc:0"
    assert d["options"]["kinematics"] == "car"


def test_no_path_still_answers_the_pose_fields(client):
    rows, _ = room(30, 12)
    rows[6] = "#" * 30                          # a wall across: no way through
    d = client.post("/api/plan", json={"grid": rows, "start": [4, 3], "goal": [25, 9],
                                       "algorithm": "hybrid-astar", "start_heading_deg": 0,
                                       "min_turn_radius": 2}).json()
    assert d["found"] is False
    assert d["poses"] == [] and d["directions"] == [] and d["cusps"] == []
    assert d["outline_indices"] == [] and d["footprint_shape"]["kind"] == "disc"
    assert d["options"]["start_pose"][:2] == [4.0, 3.0]


def test_a_grid_planner_ignores_the_pose_fields_with_a_note(client):
    rows, _ = room(30, 12)
    base = {"grid": rows, "start": [3, 3], "goal": [25, 8], "algorithm": "astar"}
    plain = client.post("/api/plan", json=base).json()
    r = client.post("/api/plan", json={**base, "start_heading_deg": 30, "goal_heading_deg": 0,
                                       "footprint": "rect:4,2,1", "kinematics": "diff",
                                       "min_turn_radius": 2})
    assert r.status_code == 200
    d = r.json()
    assert d["path"] == plain["path"] and d["cost"] == plain["cost"]
    note = " ".join(d["notes"])
    for name in ("start_heading_deg", "goal_heading_deg", "footprint", "kinematics",
                 "min_turn_radius", "hybrid-astar", "lattice"):
        assert name in note, note
    assert "poses" not in d and "footprint_shape" not in d
    # a bad value is refused whatever the planner
    r = client.post("/api/plan", json={**base, "footprint": "square:1"})
    assert r.status_code == 422 and ("body", "footprint") in field(r)


def test_compare_passes_the_pose_fields_to_the_pose_planners(client):
    rows, occ = room(40, 25, block=(15, 6, 22, 18))
    body = {"grid": rows, "start": [5, 12], "goal": [33, 8],
            "algorithms": ["astar", "hybrid-astar", "lattice"], "start_heading_deg": 90,
            "goal_heading_deg": 0, "footprint": "rect:3,1.5,0.5", "min_turn_radius": 3}
    r = client.post("/api/compare", json=body)
    assert r.status_code == 200, r.text
    res = {x["algorithm"]: x for x in r.json()["results"]}
    assert "poses" not in res["astar"] and res["astar"]["found"]
    for name in ("hybrid-astar", "lattice"):
        check_poses(res[name], occ, (5, 12, 90), (33, 8, 0))
        assert res[name]["options"]["footprint"] == "rect:3,1.5,0.5"
    r = client.post("/api/compare", json={**body, "min_turn_radius": -2})
    assert r.status_code == 422 and ("body", "min_turn_radius") in field(r)


GOOD = {"grid": room(30, 12)[0], "start": [6, 6], "goal": [22, 6], "algorithm": "hybrid-astar"}


@pytest.mark.parametrize("extra, where", [
    ({"footprint": "rect:0,1"}, "footprint"),
    ({"footprint": "square:1"}, "footprint"),
    ({"footprint": "rect:a,b"}, "footprint"),
    ({"footprint": "disc:-1"}, "footprint"),
    ({"footprint": "polygon:0,0;2,2;2,0;0,2"}, "footprint"),        # crosses itself
    ({"footprint": "polygon:" + ";".join(f"{math.cos(a):.3f},{math.sin(a):.3f}"
                                         for a in np.linspace(0, 6.2, 80))}, "footprint"),
    ({"footprint": ""}, "footprint"),
    ({"footprint": 3}, "footprint"),
    ({"min_turn_radius": -1}, "min_turn_radius"),
    ({"min_turn_radius": 0}, "min_turn_radius"),                     # a car needs one
    ({"min_turn_radius": 1000}, "min_turn_radius"),                  # beyond the limit
    ({"min_turn_radius": "big"}, "min_turn_radius"),
    ({"start_heading_deg": "north"}, "start_heading_deg"),
    ({"start_heading_deg": True}, "start_heading_deg"),
    ({"start_heading_deg": [0]}, "start_heading_deg"),
    ({"goal_heading_deg": "east"}, "goal_heading_deg"),
    ({"kinematics": "boat"}, "kinematics"),
    ({"footprint": "rect:40,2"}, "start"),                           # leaves the map
])
def test_bad_pose_fields_name_the_field(client, extra, where):
    r = client.post("/api/plan", json={**GOOD, **extra})
    assert 400 <= r.status_code < 500, r.text
    assert r.headers["content-type"].startswith("application/json")
    assert ("body", where) in field(r), r.json()


def test_nan_and_infinite_headings_are_refused(client):
    import json

    # (weight: any float field; the 422 echoes the value as text, never a 500)
    for name in ("start_heading_deg", "goal_heading_deg", "min_turn_radius", "weight"):
        for text in ("NaN", "Infinity", "-Infinity"):
            raw = json.dumps(GOOD)[:-1] + f', "{name}": {text}}}'
            r = client.post("/api/plan", content=raw,
                            headers={"content-type": "application/json"})
            assert r.status_code == 422, (name, text, r.text)
            assert ("body", name) in field(r)


def test_a_turn_on_the_spot_needs_no_radius(client):
    _, occ = room(30, 12)
    d = client.post("/api/plan", json={**GOOD, "kinematics": "diff", "min_turn_radius": 0,
                                       "start_heading_deg": 90, "goal_heading_deg": -90,
                                       "footprint": "rect:2,1.5"}).json()
    check_poses(d, occ, (6, 6, 90), (22, 6, -90))


def test_the_schema_names_the_pose_fields(client):
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    for model in ("PlanRequest", "CompareRequest"):
        props = schema[model]["properties"]
        assert {"start_heading_deg", "goal_heading_deg", "kinematics", "min_turn_radius",
                "footprint"} <= set(props), model


# ------------------------------------------------------------------ the page
def open_page(browser, url):
    page = browser.new_page(viewport={"width": 1400, "height": 950})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url + "/")
    page.wait_for_selector("body[data-ready='1']", timeout=30000)
    return page, errors


def test_choosing_hybrid_astar_shows_the_pose_inputs(browser, server_url):
    page, errors = open_page(browser, server_url)
    assert not page.is_visible("#pose")
    page.select_option("#algorithm", "hybrid-astar")
    for sel in ("#start-heading", "#goal-heading", "#goal-any", "#footprint", "#kinematics",
                "#turn-radius", "#start-dial", "#goal-dial"):
        assert page.is_visible(sel), sel
    assert page.input_value("#footprint") == "rect:4,2,1"
    # before a plan: the start's and goal's footprints and heading arrows (a preview)
    page.evaluate("() => { const g = window.navlab.grid; g.start = [6, 12]; g.goal = [33, 12]; }")
    page.fill("#goal-heading", "90")
    drawn = page.evaluate("window.navlab.painter.drawn")
    assert drawn["outlines"] == 2 and drawn["arrows"] == 2
    # the dial points the heading: its top is 90 degrees, its left 180
    box = page.locator("#start-dial").bounding_box()
    page.mouse.click(box["x"] + box["width"] / 2, box["y"] + 2)
    assert page.input_value("#start-heading") == "90"
    page.mouse.click(box["x"] + 2, box["y"] + box["height"] / 2)
    assert page.input_value("#start-heading") == "180"
    # any heading at the goal: no goal arrow, the number disabled
    page.check("#goal-any")
    assert page.is_disabled("#goal-heading")
    assert page.evaluate("window.navlab.painter.drawn")["arrows"] == 1
    page.select_option("#algorithm", "astar")
    assert not page.is_visible("#pose")
    assert errors == []
    page.close()


def test_planning_a_pose_path_draws_it(browser, server_url):
    page, errors = open_page(browser, server_url)
    # a narrow corridor: turning round needs reversing (cusps, dashed parts)
    page.evaluate("""() => {
      const g = window.navlab.grid;
      for (let x = 0; x < g.width; x++) for (let y = 0; y < g.height; y++) if (y < 8 || y > 16) g.set(x, y, 1);
      g.start = [10, 12]; g.goal = [10, 12];
    }""")
    page.select_option("#algorithm", "hybrid-astar")
    page.fill("#start-heading", "0")
    page.fill("#goal-heading", "180")
    page.fill("#footprint", "rect:4,2,1")
    page.select_option("#kinematics", "car")
    page.fill("#turn-radius", "3")
    page.click("#run")
    row = page.wait_for_selector("#results tbody tr[data-algorithm='hybrid-astar']",
                                 timeout=60000)
    page.wait_for_function("window.navlab.layers.poses !== undefined", timeout=30000)
    assert row.query_selector("td.status").inner_text() == "found"
    assert page.inner_text("#message").startswith("hybrid-astar: found")
    r = page.evaluate("window.navlab.lastResult")
    assert len(r["poses"]) > 2 and r["cusps"]
    assert r["options"]["footprint"] == "rect:4,2,1" and r["options"]["min_turn_radius"] == 3
    assert abs(r["options"]["start_pose"][2]) < 1e-9
    assert abs(abs(r["poses"][-1][2]) - math.pi) < math.radians(1)
    drawn = page.evaluate("window.navlab.painter.drawn")
    assert drawn["forward"] >= 1 and drawn["reverse"] >= 1
    assert drawn["cusps"] == len(r["cusps"]) and drawn["arrows"] == 2
    assert drawn["outlines"] == len(r["outline_indices"])
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "playground-pose.png"))
    # a bad footprint: the API refuses it and the page says which field
    page.fill("#footprint", "rect:0,1")
    page.click("#run")
    page.wait_for_selector("#message.error")
    assert "footprint" in page.inner_text("#message")
    assert errors == []
    page.close()
