"""The playground's robot (``/api/simulate``): a session stepped to the end is the run that
:func:`navlab.sim.simulate` makes of the same scenario; frames in cells agree with the
run's trajectory; a wall drawn while the robot drives is sensed, learned and avoided;
bad input names its field; sessions are bounded."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fastapi.testclient import TestClient

from navlab.geometry.frame import Frame
from navlab.sim.navigator import simulate
from navlab.web.app import create_app
from navlab.web.service import Limits
from navlab.web.sessions import scenario_from_request

LIMITS = Limits(max_sessions=3, max_sim_steps=50, max_time_s=30.0)


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(LIMITS)) as c:
        yield c


def room(w=40, h=25):
    """An open room with a wall round it."""
    rows = ["#" * w] + ["#" + "." * (w - 2) + "#" for _ in range(h - 2)] + ["#" * w]
    return rows


def body(**kw):
    b = {"grid": room(), "start": [3, 12], "goal": [36, 12], "resolution": 0.1,
         "radius": 0.15}
    b.update(kw)
    return b


def drive(client, sid, steps=50, changes_at=None):
    frames, known, events, n = [], {}, [], 0
    while True:
        changes = changes_at.get(n, []) if changes_at else []
        r = client.post(f"/api/simulate/{sid}/step", json={"steps": steps, "changes": changes})
        assert r.status_code == 200, r.text
        j = r.json()
        frames += j["frames"]
        events += j["events"]
        for x, y, b in j["known_changes"]:
            known[(x, y)] = b
        n += 1
        if j["done"]:
            return j, frames, known, events
        assert n < 200


def test_a_session_stepped_to_the_end_is_simulate(client):
    req = body(hidden=[[20, y] for y in range(8, 17)], seed=3, max_range=1.0)  # seen late
    r = client.post("/api/simulate", json=req)
    assert r.status_code == 200, r.text
    s = r.json()
    assert s["radius_cells"] == pytest.approx(1.5) and s["steps"] == 0 and not s["done"]
    last, frames, _, _ = drive(client, s["session"])
    ref = simulate(scenario_from_request(req, LIMITS), seed=3)
    res = last["result"]
    for key in ("reason", "collisions", "steps", "replans", "path_length_m", "time_s",
                "final_pose", "min_clearance_m"):
        assert res[key] == ref.to_dict()[key], key
    assert res["reason"] == "goal reached" and res["collisions"] == 0 and res["replans"] >= 1
    # every frame is the run's pose after that step, in cells, heading in the cell frame
    f = Frame(scenario_from_request(req, LIMITS).known)
    traj = ref.trajectory[1:len(frames) + 1]
    cells = f.to_cell(traj[:, 1:3])
    got = np.array([[fr["x"], fr["y"]] for fr in frames])
    assert len(frames) == ref.steps
    np.testing.assert_allclose(got, cells[:len(got)], atol=2e-3)
    np.testing.assert_allclose([fr["theta"] for fr in frames], -traj[:len(got), 3], atol=2e-4)
    assert [fr["t"] for fr in frames] == pytest.approx(traj[:len(got), 0].tolist(), abs=1e-3)


def test_a_wall_drawn_while_driving_is_sensed_and_avoided(client):
    s = client.post("/api/simulate", json=body()).json()
    assert s["plan"] is None  # the first plan comes with the first step
    wall = [{"cell": [22, y], "blocked": True} for y in range(7, 18)]
    last, frames, known, events = drive(client, s["session"], steps=10,
                                        changes_at={1: wall})
    res = last["result"]
    assert res["reason"] == "goal reached" and res["collisions"] == 0
    kinds = [e["kind"] for e in events]
    assert "replan" in kinds and any(e["note"] == "path blocked" for e in events)
    # the robot's map learned the drawn wall (and nothing far from any obstacle)
    learned = {c for c, b in known.items() if b}
    assert sum((22, y) in learned for y in range(7, 18)) >= 6
    walls = {(22, y) for y in range(7, 18)}
    rows = room()
    for x, y in learned:
        near = any(abs(x - a) <= 1 and abs(y - b) <= 1 for a, b in walls) or any(
            rows[b][a] == "#" for a in range(max(x - 1, 0), min(x + 2, 40))
            for b in range(max(y - 1, 0), min(y + 2, 25)))
        assert near, (x, y)
    # it went round the wall: past x = 22 it was above row 7 or below row 17
    crossing = [fr for fr in frames if abs(fr["x"] - 22) < 0.5]
    assert crossing and all(fr["y"] < 7 - 1.4 or fr["y"] > 17 + 1.4 for fr in crossing)


def test_cells_under_the_robot_are_ignored_and_cleared_cells_open_the_way(client):
    s = client.post("/api/simulate", json=body()).json()
    under = [{"cell": [3, 12], "blocked": True}, {"cell": [4, 12], "blocked": True},
             {"cell": [30, 2], "blocked": True}]
    r = client.post(f"/api/simulate/{s['session']}/step", json={"steps": 1, "changes": under})
    j = r.json()
    assert r.status_code == 200
    assert sorted(j["ignored_changes"]) == [[3, 12], [4, 12]]
    assert len(j["frames"]) == 1 and j["plan"] is not None and len(j["plan"]) >= 2
    # a wall of the map taken away: the truth has a gap there (the robot's map still
    # shows it, and a scan may clear it only when clear_static is on)
    r = client.post(f"/api/simulate/{s['session']}/step",
                    json={"steps": 1, "changes": [{"cell": [0, 5], "blocked": False}]})
    assert r.status_code == 200 and r.json()["ignored_changes"] == []


def test_bad_input_names_its_field(client):
    def detail(r):
        assert r.status_code in (404, 422), r.text
        return r.status_code, r.json()["detail"][0]["loc"][-1]

    post = lambda **kw: client.post("/api/simulate", json=body(**kw))  # noqa: E731
    assert detail(post(controller="nope")) == (422, "controller")
    assert detail(post(planner="nope")) == (422, "planner")
    assert detail(post(start=[0, 0])) == (422, "start")
    assert detail(post(goal=[99, 1])) == (422, "goal")
    assert detail(post(radius=0.6)) == (422, "start")      # the disc overlaps the wall
    assert detail(post(hidden=[[50, 1]])) == (422, "hidden[0]")
    assert detail(post(controller_params={"nope": 1})) == (422, "controller_params")
    assert detail(post(kind="tank")) == (422, "kind")
    assert detail(post(extra=1)) == (422, "extra")
    assert detail(post(grid=["..", "."])) == (422, "grid")
    s = client.post("/api/simulate", json=body()).json()["session"]
    assert detail(client.post(f"/api/simulate/{s}/step", json={"steps": 51})) == (422, "steps")
    assert detail(client.post(f"/api/simulate/{s}/step",
                              json={"changes": [{"cell": [40, 0]}]})) == (422, "changes[0].cell")
    assert detail(client.post("/api/simulate/nope/step", json={})) == (404, "session")
    assert client.delete(f"/api/simulate/{s}").status_code == 200
    assert detail(client.delete(f"/api/simulate/{s}")) == (404, "session")


def test_sessions_are_bounded_the_oldest_goes():
    with TestClient(create_app(Limits(max_sessions=2))) as c:
        ids = [c.post("/api/simulate", json=body()).json()["session"] for _ in range(3)]
        assert c.post(f"/api/simulate/{ids[0]}/step", json={}).status_code == 404
        for sid in ids[1:]:
            assert c.post(f"/api/simulate/{sid}/step", json={}).status_code == 200
        assert len(c.app.state.sessions) == 2


def test_every_controller_drives_the_open_room(client):
    names = [c["name"] for c in client.get("/api/controllers").json()]
    assert {"dwa", "pure-pursuit", "bug1", "bug2", "vfh", "nd", "potential"} <= set(names)
    for name in names:
        # the goal well clear of the wall (a potential field stops short of a goal
        # within its repulsion's reach: a local minimum, as Koren and Borenstein showed)
        s = client.post("/api/simulate", json=body(controller=name, goal=[30, 12])).json()
        last, _, _, _ = drive(client, s["session"])
        res = last["result"]
        assert res["collisions"] == 0, name
        assert res["reason"] == "goal reached", (name, res["reason"])
        assert math.hypot(*(np.array(res["final_pose"][:2]) - (3.05, 1.25))) <= 0.15
