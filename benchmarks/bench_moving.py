"""Moving obstacles: seeded scenario families, every local controller, IR-SIM beside them.

    python benchmarks/bench_moving.py [--variants N] [--families a,b] [--controllers a,b]
        [--planner astar] [--prediction tracked,oracle] [--workers 1|2] [--json FILE]
        [--quick] [--no-peer] [--irsim-mode rvo|vo|hrvo]

(``bash benchmarks/run.sh moving [...]`` installs IR-SIM into ``benchmarks/.venv``
first and runs this script there.)

Issue 26 asks how often the robot drives into people. Each **family** is a generator
of scenarios, a pure function of ``(family, variant, --seed)``; each scenario is a
mapping in navlab's scenario format (the YAML of ``src/navlab/data/scenarios``), loaded
through navlab's own loader (:func:`navlab.sim.scenario.parse_scenario`):

``crossing``
    a 12 x 8 m hall; a person crosses the robot's straight line at 30-150 degrees,
    timed to be at the crossing point when the robot would be there, had it driven
    straight at full speed (from rest, at its acceleration limit);
``head-on``
    a corridor 1.8-2.4 m wide inside its walls; a person walks down it toward the robot;
``overtake``
    a corridor 2.4-3.0 m wide; a slower person (0.25-0.55 of the robot's top speed)
    walks ahead the same way;
``doorway``
    two rooms, a wall with a 1.0-1.4 m door between the robot and its goal; someone
    comes through the door the other way, timed (within a second) to be in it when
    the robot would be;
``crowd-5``, ``crowd-10``, ``crowd-20``
    a 10 x 10 m room, that many people walking between random points (2-4
    waypoints, ``bounce`` or ``loop``).

Every scenario is **fair by construction**, checked by :func:`fairness` (a sample
that fails is drawn again): no moving obstacle faster than 0.8 of the robot's top
speed; none nearer than 2 m to the robot's centre at t = 0 (the nearest point of its
disc); none on the goal at t = 0, none coming to rest near it; every route inside the
free space; the start and goal free and joined by a path on the static map (A* through
``navlab.plan`` on the map grown by the robot's radius); and the straight line from
start to goal free of static obstacles (so that a peer without a global planner, as
IR-SIM's ``rvo`` robot is, has a fair chance too). The people are ghosts to one
another (they walk through each other), as navlab's moving discs are.

Every controller (``--controllers``; default: every registered one, a controller
with an ``objective`` choice, the DWA, once per objective) runs every variant with
the global planner (``--planner``, default ``astar``; ``none``: the controller alone)
and the noise seed = the variant's number. A run is a pure function of its scenario
and seed, so the whole table is one too (but the step times). Per family a Markdown
table: collision rate (runs with any collision), success rate, median time to the
goal (of the runs that arrived), median least gap to anything (m, the least
clearance minus the radius), median control-step time (ms, the median of each run's
``compute_ms``), and why the others stopped; then a line against issue 26's targets
(the DWA with each objective, ``vo`` and ``orca``: no collision in any variant up to
crowds of 10, at most 1% in crowds of 20; success at least 95% in every family).

``--prediction tracked,oracle``: runs each controller once per prediction, when the
scenario format has the ``perception: {prediction: ...}`` block (checked by parsing
one); otherwise a note says so and the scenarios keep the navigator's own default.

**IR-SIM** (PyPI ``ir-sim`` 2.x), when it is installed: the same variant as an
IR-SIM world (a YAML file written to a temporary folder): the static map's outline
as ``linestring`` obstacles (what IR-SIM's RVO avoids as line obstacles), the people
as ``omni`` discs driven each step by the velocity that puts them exactly where
navlab's moving discs are (the same waypoints, speeds, modes and start times), and a
differential-drive robot with the same radius, speed, turn-rate and acceleration
limits with IR-SIM's ``rvo`` behaviour toward the goal (``--irsim-mode``: the RVO
variant, IR-SIM's default ``rvo``), stepped at the scenario's ``dt`` with
``collision_mode: unobstructed_obstacles`` (the robot stops at a contact; the people
do not). Collision: IR-SIM's own flag; success: its ``arrive`` flag (``goal_threshold``
= the scenario's goal tolerance) without a collision before the time limit; the
least gap from the states (navlab's exact distance of the robot's centre to the true
world at that instant, minus the radius); the step time is the RVO behaviour's own
(``gen_vel``), not the simulator's. IR-SIM's robot knows every obstacle's true
position and velocity (no sensor) and has no global planner: its row is a reference
for the families, not the same task. A peer that is absent is reported as "not
installed".
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import importlib.util
import io
import itertools
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time
import zlib
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

FAMILIES = ("crossing", "head-on", "overtake", "doorway", "crowd-5", "crowd-10", "crowd-20")

#: The robot of every family (the built-in ``crossing`` scenario's).
ROBOT = {"kind": "diff-drive", "radius": 0.2, "max_speed": 0.6, "max_omega": 1.5,
         "max_accel": 0.8, "max_alpha": 3.0}
SENSOR = {"beams": 360, "fov_deg": 360, "max_range": 4.0, "noise_std": 0.01}
DT = 0.1
RES = 0.1
SPEED_RATIO = 0.8        # no obstacle faster than this times the robot's top speed
START_CLEAR = 2.0        # m from the robot's centre to the nearest obstacle at t = 0
TARGET_CONTROLLERS = ("dwa", "vo", "orca")
PEER = "IR-SIM rvo"

_PEER_SAME = ("the same map (its outline as line obstacles), people (driven along "
              "navlab's schedules) and robot limits; its robot knows every person's true "
              "position and velocity and heads straight for the goal (no sensor, no "
              "global planner)")
#: How faithfully each family is reproduced in IR-SIM.
PEER_FIDELITY = {
    "crossing": f"reproduced: {_PEER_SAME}.",
    "head-on": f"reproduced: {_PEER_SAME}.",
    "overtake": f"reproduced: {_PEER_SAME}.",
    "doorway": f"reproduced: {_PEER_SAME}; the straight line runs through the door by "
               "construction, so no planner is needed to find it.",
    "crowd-5": f"reproduced: {_PEER_SAME}; the people walk through each other in both.",
    "crowd-10": f"reproduced: {_PEER_SAME}; the people walk through each other in both.",
    "crowd-20": f"reproduced: {_PEER_SAME}; the people walk through each other in both.",
}


# ------------------------------------------------------------------ geometry helpers
def _r(v: float, nd: int = 3) -> float:
    return round(float(v), nd)


def _pt(p: Sequence[float]) -> list[float]:
    return [_r(p[0]), _r(p[1])]


def time_at_full_speed(d: float, vmax: float, accel: float) -> float:
    """Seconds to drive ``d`` metres from rest at ``accel`` up to ``vmax``."""
    ramp = vmax * vmax / (2.0 * accel)
    if d <= ramp:
        return math.sqrt(2.0 * d / accel)
    return vmax / accel + (d - ramp) / vmax


def _inside(p: np.ndarray, lo: tuple[float, float], hi: tuple[float, float]) -> bool:
    return lo[0] <= p[0] <= hi[0] and lo[1] <= p[1] <= hi[1]


def _reach(p: np.ndarray, u: np.ndarray, lo: tuple[float, float],
           hi: tuple[float, float]) -> float:
    """How far from ``p`` along the unit vector ``u`` the box ``[lo, hi]`` goes on."""
    s = math.inf
    for k in range(2):
        if u[k] > 1e-12:
            s = min(s, (hi[k] - p[k]) / u[k])
        elif u[k] < -1e-12:
            s = min(s, (lo[k] - p[k]) / u[k])
    return max(s, 0.0)


def timed_route(points: Sequence[Sequence[float]], speed: float, meet_index: int,
                t_meet: float) -> tuple[list[list[float]], float]:
    """Waypoints and a start time so that the walker is at ``points[meet_index]`` at ``t_meet``.

    A walker that would need to start before t = 0 starts part-way along the route
    instead (the route cut there), with no wait.
    """
    pts = np.asarray(points, dtype=np.float64)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    lm = float(cum[meet_index])
    if speed * t_meet >= lm:
        return [_pt(p) for p in pts], _r(t_meet - lm / speed)
    s0 = lm - speed * t_meet
    k = int(np.searchsorted(cum, s0, side="right")) - 1
    u = (s0 - cum[k]) / seg[k] if seg[k] > 0 else 0.0
    first = pts[k] + u * (pts[k + 1] - pts[k])
    return [_pt(first)] + [_pt(p) for p in pts[k + 1:]], 0.0


def _walker(radius: float, waypoints: list[list[float]], speed: float, mode: str,
            start_time: float = 0.0) -> dict[str, Any]:
    d: dict[str, Any] = {"radius": _r(radius), "waypoints": waypoints, "speed": _r(speed, 4),
                         "mode": mode}
    if start_time > 0:
        d["start_time"] = _r(start_time)
    return d


def _spec(name: str, description: str, room: tuple[float, float], walls: list[list[float]],
          moving: list[dict[str, Any]], start: Sequence[float], goal: Sequence[float],
          time_limit: float) -> dict[str, Any]:
    heading = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    m: dict[str, Any] = {"room": [_r(room[0], 1), _r(room[1], 1)], "resolution": RES}
    if walls:
        m["walls"] = [[_r(v, 1) for v in w] for w in walls]
    return {
        "name": name, "description": description, "map": m,
        "world": {"moving": moving}, "robot": dict(ROBOT), "start": _pt(start),
        "heading_deg": _r(heading, 2), "goal": _pt(goal), "goal_tolerance": 0.15,
        "sensor": dict(SENSOR), "planner": {"name": "astar", "margin": 0.1},
        "controller": {"name": "dwa"},
        "sim": {"dt": DT, "time_limit": float(time_limit)},
    }


# ------------------------------------------------------------------ the families
def _crossing(rng: np.random.Generator, name: str) -> dict[str, Any]:
    W, H = 12.0, 8.0
    vmax, acc, rr = ROBOT["max_speed"], ROBOT["max_accel"], ROBOT["radius"]
    y0 = rng.uniform(3.0, 5.0)
    start = np.array([1.2, y0])
    goal = np.array([W - 1.2, y0 + rng.uniform(-0.6, 0.6)])
    e = (goal - start) / np.linalg.norm(goal - start)
    length = float(np.linalg.norm(goal - start))
    d = rng.uniform(0.3, 0.7) * length
    p = start + d * e
    angle = math.radians(rng.uniform(30.0, 150.0)) * rng.choice([-1.0, 1.0])
    u = np.array([e[0] * math.cos(angle) - e[1] * math.sin(angle),
                  e[0] * math.sin(angle) + e[1] * math.cos(angle)])
    radius = rng.uniform(0.2, 0.35)
    speed = rng.uniform(0.4, SPEED_RATIO) * vmax
    m = radius + RES + 0.05
    lo, hi = (m, m), (W - m, H - m)
    back, ahead = _reach(p, -u, lo, hi), _reach(p, u, lo, hi)
    t_meet = time_at_full_speed(d, vmax, acc)
    wps, t0 = timed_route([p - back * u, p, p + ahead * u], speed, 1, t_meet)
    desc = (f"A person crossing the robot's straight line at {abs(math.degrees(angle)):.0f} "
            f"degrees, {speed:.2f} m/s, timed to meet it {d:.1f} m out if it drove "
            f"straight at full speed; the robot of radius {rr} m must give way.")
    return _spec(name, desc, (W, H), [], [_walker(radius, wps, speed, "stop", t0)],
                 start, goal, 60)


def _corridor(rng: np.random.Generator, length: tuple[float, float],
              width: tuple[float, float]) -> tuple[float, float, float, float]:
    """A corridor's outer length ``W``, inner width, outer height ``H`` and mid-line (m)."""
    W = round(rng.uniform(*length), 1)
    inner = round(rng.uniform(*width), 1)
    H = inner + 2 * RES
    return W, inner, H, H / 2


def _head_on(rng: np.random.Generator, name: str) -> dict[str, Any]:
    W, inner, H, yc = _corridor(rng, (12.0, 16.0), (1.8, 2.4))
    vmax = ROBOT["max_speed"]
    start, goal = np.array([1.0, yc]), np.array([W - 1.0, yc])
    radius = rng.uniform(0.2, 0.3)
    speed = rng.uniform(0.3, SPEED_RATIO) * vmax
    off = rng.uniform(-0.3, 0.3)
    x0 = rng.uniform(0.5 * W, W - 1.8)
    end = RES + radius + 0.05
    wps = [_pt((x0, yc + off)), _pt((end, yc + off))]
    desc = (f"A corridor {inner:.1f} m wide; a person walks down it toward the robot at "
            f"{speed:.2f} m/s; the robot must keep to one side and pass.")
    return _spec(name, desc, (W, H), [], [_walker(radius, wps, speed, "stop",
                                                  rng.uniform(0.0, 2.0))],
                 start, goal, 60)


def _overtake(rng: np.random.Generator, name: str) -> dict[str, Any]:
    W, inner, H, yc = _corridor(rng, (14.0, 18.0), (2.4, 3.0))
    vmax = ROBOT["max_speed"]
    start, goal = np.array([1.0, yc]), np.array([W - 3.0, yc])
    radius = rng.uniform(0.2, 0.3)
    speed = rng.uniform(0.25, 0.55) * vmax
    off = rng.uniform(-0.3, 0.3)
    x0 = 1.0 + radius + rng.uniform(START_CLEAR + 0.3, 4.5)
    end = W - RES - radius - 0.05
    wps = [_pt((x0, yc + off)), _pt((end, yc + off))]
    desc = (f"A corridor {inner:.1f} m wide; a person walks ahead the same way at "
            f"{speed:.2f} m/s; the robot must pass them without touching.")
    return _spec(name, desc, (W, H), [], [_walker(radius, wps, speed, "stop")],
                 start, goal, 90)


def _doorway(rng: np.random.Generator, name: str) -> dict[str, Any]:
    W, H = 12.0, 8.0
    vmax, acc, rr = ROBOT["max_speed"], ROBOT["max_accel"], ROBOT["radius"]
    xw = round(rng.uniform(5.5, 6.5), 1)
    door = round(rng.uniform(1.0, 1.4), 1)
    yd = round(rng.uniform(3.0, 5.0), 1)
    lo_door, hi_door = round(yd - door / 2, 1), round(yd - door / 2 + door, 1)
    yd = (lo_door + hi_door) / 2
    walls = [[xw, 0.0, xw + 0.2, lo_door], [xw, hi_door, xw + 0.2, H]]
    start = np.array([rng.uniform(1.2, 2.5), yd + rng.uniform(-1.5, 1.5)])
    goal = np.array([W - rng.uniform(1.2, 2.5), yd + rng.uniform(-1.5, 1.5)])
    xm = xw + 0.1
    radius = rng.uniform(0.2, 0.3)
    speed = rng.uniform(0.4, SPEED_RATIO) * vmax
    far = np.array([xw + rng.uniform(2.5, 4.5), yd + rng.uniform(-2.0, 2.0)])
    near = np.array([xw - rng.uniform(2.0, 3.5), yd + rng.uniform(-2.0, 2.0)])
    route = [far, (xm + 0.8, yd), (xm, yd), (xm - 0.8, yd), near]
    # when the robot's centre would reach the door's line, driving straight at full speed
    e = goal - start
    s_door = (xm - start[0]) / e[0] * float(np.linalg.norm(e))
    t_meet = time_at_full_speed(s_door, vmax, acc) + rng.uniform(-1.0, 1.0)
    wps, t0 = timed_route(route, speed, 2, max(t_meet, 0.5))
    desc = (f"A wall with a {door:.1f} m door between the robot and its goal; someone comes "
            f"through the door the other way at {speed:.2f} m/s when the robot (radius "
            f"{rr} m) gets there; it must let them through, then pass.")
    return _spec(name, desc, (W, H), walls, [_walker(radius, wps, speed, "stop", t0)],
                 start, goal, 60)


def _crowd(rng: np.random.Generator, name: str, n: int) -> dict[str, Any]:
    W = H = 10.0
    vmax, rr = ROBOT["max_speed"], ROBOT["radius"]
    start = np.array([1.0, rng.uniform(1.0, H - 1.0)])
    goal = np.array([W - 1.0, rng.uniform(1.0, H - 1.0)])
    people = []
    for _ in range(n):
        for _attempt in range(200):
            radius = rng.uniform(0.2, 0.3)
            m = RES + radius + 0.1
            k = int(rng.integers(2, 5))
            pts = rng.uniform((m, m), (W - m, H - m), size=(k, 2))
            if np.linalg.norm(pts[0] - start) - radius < START_CLEAR + 0.05:
                continue
            if np.linalg.norm(pts[0] - goal) - radius < rr + 0.2:
                continue
            if np.min(np.hypot(*np.diff(pts, axis=0).T)) < 1.0:
                continue
            break
        mode = "bounce" if k == 2 else str(rng.choice(["loop", "bounce"]))
        people.append(_walker(radius, [_pt(p) for p in pts], rng.uniform(0.3, SPEED_RATIO)
                              * vmax, mode, rng.uniform(0.0, 2.0)))
    desc = (f"A 10 x 10 m room with {n} people walking between random points; the robot "
            f"must cross it without touching anyone.")
    return _spec(name, desc, (W, H), [], people, start, goal, 60)


GENERATORS: dict[str, Callable[[np.random.Generator, str], dict[str, Any]]] = {
    "crossing": _crossing,
    "head-on": _head_on,
    "overtake": _overtake,
    "doorway": _doorway,
    "crowd-5": lambda rng, name: _crowd(rng, name, 5),
    "crowd-10": lambda rng, name: _crowd(rng, name, 10),
    "crowd-20": lambda rng, name: _crowd(rng, name, 20),
}


# ------------------------------------------------------------------ building and checking
def to_scenario(spec: dict[str, Any]) -> Any:
    """The scenario of a mapping, through navlab's own loader (its checks included)."""
    from navlab.sim.scenario import parse_scenario

    return parse_scenario(yaml.safe_dump(spec, sort_keys=False), f"<{spec['name']}>")


def _static_world(scen: Any) -> Any:
    from navlab.sim.world import World

    return World(scen.known, add=scen.add, remove=scen.remove)


def static_path_exists(scen: Any) -> bool:
    """Whether A* (``navlab.plan``) joins start and goal on the static true map, grown."""
    import navlab
    from navlab.cspace import CSpace
    from navlab.geometry.frame import Frame

    true = _static_world(scen).true
    space = CSpace(true, scen.robot.radius, edge_is_wall=True)
    f = Frame(true)
    s, g = f.cell_of(*scen.start), f.cell_of(*scen.goal)
    free = space.inflated.occupancy
    if free[s[1], s[0]] or free[g[1], g[0]]:
        return False
    return bool(navlab.plan(space.inflated, s, g, "astar").found)


def _route_samples(m: Any, step: float = 0.1) -> np.ndarray:
    """Points along a moving disc's whole route (its first 60 s for a constant velocity)."""
    if m.velocity is not None:
        return np.array([m.position(t) for t in np.arange(0.0, 60.0, 0.25)])
    pts = np.asarray(m.waypoints, dtype=np.float64)
    if m.mode == "loop" and len(pts) > 2:
        pts = np.vstack([pts, pts[:1]])
    out = [pts[0]]
    for a, b in itertools.pairwise(pts):
        n = max(math.ceil(np.linalg.norm(b - a) / step), 1)
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return np.array(out)


def fairness(scen: Any, *, straight_line: bool = True) -> list[str]:
    """What makes a scenario unfair (empty when it is fair); see the module notes."""
    problems = []
    robot = scen.robot
    sx, sy = scen.start
    gx, gy = scen.goal
    static = _static_world(scen)
    for k, m in enumerate(scen.moving):
        if m.max_speed > SPEED_RATIO * robot.max_speed + 1e-9:
            problems.append(f"moving[{k}] at {m.max_speed:.3f} m/s is faster than "
                            f"{SPEED_RATIO} x {robot.max_speed} m/s")
        c = m.position(0.0)
        if math.hypot(c[0] - sx, c[1] - sy) - m.radius < START_CLEAR - 1e-9:
            problems.append(f"moving[{k}] starts within {START_CLEAR} m of the robot")
        if math.hypot(c[0] - gx, c[1] - gy) < m.radius + robot.radius:
            problems.append(f"moving[{k}] is on the goal at t = 0")
        if m.velocity is None and m.mode == "stop":
            e = np.asarray(m.waypoints[-1])
            if math.hypot(e[0] - gx, e[1] - gy) < m.radius + robot.radius + 0.3:
                problems.append(f"moving[{k}] comes to rest on the goal")
        for x, y in _route_samples(m):
            if static.clearance(float(x), float(y), 0.0, m.radius + 0.5) < m.radius:
                problems.append(f"moving[{k}]'s route runs into a static obstacle near "
                                f"({x:.2f}, {y:.2f})")
                break
    if not static_path_exists(scen):
        problems.append("no path from start to goal on the static map")
    if straight_line:
        n = max(int(math.hypot(gx - sx, gy - sy) / 0.05), 1)
        for k in range(n + 1):
            x, y = sx + (gx - sx) * k / n, sy + (gy - sy) * k / n
            if static.clearance(x, y, 0.0, robot.radius + 0.5) < robot.radius + 0.05:
                problems.append("the straight line from start to goal is blocked")
                break
    return problems


def variant_rng(family: str, index: int, seed: int = 0) -> np.random.Generator:
    """The generator's random numbers for one variant (a pure function of its arguments)."""
    return np.random.default_rng([zlib.crc32(family.encode()), int(index), int(seed)])


def generate(family: str, index: int, seed: int = 0, *, attempts: int = 200) -> dict[str, Any]:
    """Variant ``index`` of ``family``: a scenario mapping that passes :func:`fairness`."""
    if family not in GENERATORS:
        raise ValueError(f"unknown family {family!r}; choose from {', '.join(FAMILIES)}")
    rng = variant_rng(family, index, seed)
    last: list[str] = []
    for _ in range(attempts):
        spec = GENERATORS[family](rng, f"{family}-{index}")
        last = fairness(to_scenario(spec))
        if not last:
            return spec
    raise RuntimeError(f"{family} variant {index}: no fair sample in {attempts} draws "
                       f"(last: {'; '.join(last)})")


_TINY = "map: {ascii: '....', resolution: 0.5}\nstart: [0.25, 0.25]\ngoal: [1.75, 0.25]\n"


def prediction_supported() -> bool:
    """Whether the scenario format has ``perception: {prediction: ...}``."""
    from navlab.core.errors import NavlabError
    from navlab.sim.scenario import parse_scenario

    try:
        parse_scenario(_TINY + "perception: {prediction: oracle}\n")
    except NavlabError:
        return False
    return True


def default_prediction() -> str | None:
    """The prediction of a scenario that does not say (``None``: the format has none)."""
    from navlab.sim.scenario import parse_scenario

    perception = getattr(parse_scenario(_TINY), "perception", None)
    return getattr(perception, "prediction", None)


# ------------------------------------------------------------------ controllers
def controller_specs(names: Iterable[str] | None) -> list[tuple[str, dict[str, Any]]]:
    """``(name, params)`` to run: ``dwa`` (one per objective), ``dwa:objective=global``."""
    from navlab.local import registry

    out: list[tuple[str, dict[str, Any]]] = []
    for item in (list(names) if names else registry.names()):
        name, _, rest = item.partition(":")
        cls = registry.get(name)
        if rest:
            params = {}
            for kv in rest.split(","):
                k, _, v = kv.partition("=")
                params[k] = _value(v)
            out.append((name, params))
        elif "objective" in dict(cls.choices):
            out.extend((name, {"objective": o}) for o in dict(cls.choices)["objective"])
        else:
            out.append((name, {}))
    return out


def _value(v: str) -> Any:
    for cast in (int, float):
        try:
            return cast(v)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(v.lower(), v)


def label(name: str, params: dict[str, Any], prediction: str | None = None) -> str:
    text = name
    if params:
        text += " (" + ", ".join(str(v) if k == "objective" else f"{k}={v}"
                                 for k, v in params.items()) + ")"
    if prediction:
        text += f" / {prediction}"
    return text


# ------------------------------------------------------------------ one run
def run_navlab(spec: dict[str, Any], name: str, params: dict[str, Any], planner: str,
               prediction: str | None, seed: int) -> dict[str, Any]:
    from navlab.sim.navigator import simulate

    spec = dict(spec)
    if prediction:
        spec["perception"] = {"prediction": prediction}
    scen = to_scenario(spec).with_overrides(controller=name, controller_params=dict(params),
                                            planner=planner)
    run = simulate(scen, seed=seed)
    standing = [e for e in run.events if e["kind"] == "collision"
                and e.get("robot_speed_m_s", 1.0) < 0.01]
    return {"success": bool(run.success), "reason": run.reason,
            "collisions": int(run.collisions), "time_s": float(run.time_s),
            "hit_standing": bool(standing),
            "min_gap_m": float(run.min_clearance_m - run.radius),
            "step_ms": float(run.compute_ms_median)}


def irsim_installed() -> bool:
    return importlib.util.find_spec("irsim") is not None


def wall_segments(occ: np.ndarray, res: float, ox: float = 0.0,
                  oy: float = 0.0) -> list[list[list[float]]]:
    """The outline of a grid's blocked cells as merged segments ``[[x0, y0], [x1, y1]]``.

    ``occ[row, col]``, row 0 at the top (navlab's layout); metres, ``y`` up. A segment
    is an edge between a blocked and a free cell (the map's outer edge counts as
    blocked beyond it, so a wall at the edge gives only its inner face).
    """
    h, w = occ.shape
    pad = np.ones((h + 2, w + 2), dtype=bool)
    pad[1:-1, 1:-1] = occ
    segs: list[list[list[float]]] = []
    # horizontal edges: between rows j-1 and j of pad (top of cell row j-1 ... )
    for j in range(1, h + 2):
        diff = pad[j - 1, 1:-1] != pad[j, 1:-1]
        y = oy + (h - (j - 1)) * res
        segs += [[[ox + a * res, y], [ox + b * res, y]] for a, b in _runs(diff)]
    for i in range(1, w + 2):
        diff = pad[1:-1, i - 1] != pad[1:-1, i]
        x = ox + (i - 1) * res
        segs += [[[x, oy + (h - b) * res], [x, oy + (h - a) * res]] for a, b in _runs(diff)]
    return [[[_r(p[0], 4), _r(p[1], 4)] for p in s] for s in segs]


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    out = []
    k, n = 0, len(mask)
    while k < n:
        if mask[k]:
            j = k
            while j < n and mask[j]:
                j += 1
            out.append((k, j))
            k = j
        else:
            k += 1
    return out


WALL_PIECE = 0.5          # m: IR-SIM's walls are cut into pieces of at most this length
NEIGHBOURS = 3.0          # m: IR-SIM's rvo neighbor_threshold (its default)


def _pieces(seg: list[list[float]], step: float = WALL_PIECE) -> list[list[list[float]]]:
    (x0, y0), (x1, y1) = seg
    n = max(math.ceil(math.hypot(x1 - x0, y1 - y0) / step), 1)
    pts = [(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n) for k in range(n + 1)]
    return [[[_r(a[0], 4), _r(a[1], 4)], [_r(b[0], 4), _r(b[1], 4)]]
            for a, b in itertools.pairwise(pts)]


def irsim_world(scen: Any, mode: str = "rvo") -> dict[str, Any]:
    """The IR-SIM world (the YAML mapping) of a navlab scenario."""
    from navlab.geometry.frame import Frame

    world = _static_world(scen)
    f = Frame(world.true)
    xmin, xmax, ymin, ymax = f.extent
    r = scen.robot
    robot = {
        "name": "robot", "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": r.radius},
        "state": [scen.start[0], scen.start[1], scen.heading],
        "goal": [scen.goal[0], scen.goal[1], 0.0],
        "vel_min": [r.min_speed, -r.max_omega], "vel_max": [r.max_speed, r.max_omega],
        "acce": [r.max_accel, r.max_alpha], "goal_threshold": scen.goal_tolerance,
        "arrive_mode": "position",
        "behavior": {"name": "rvo", "vxmax": r.max_speed, "vymax": r.max_speed,
                     "acce": r.max_accel * scen.sim.dt, "factor": 1.0, "mode": mode,
                     "neighbor_threshold": NEIGHBOURS},
    }
    obstacles: list[dict[str, Any]] = []
    for k, m in enumerate(scen.moving):
        c = m.position(0.0)
        obstacles.append({"name": f"person{k}", "kinematics": {"name": "omni"},
                          "shape": {"name": "circle", "radius": m.radius},
                          "state": [float(c[0]), float(c[1]), 0.0],
                          "vel_min": [-10.0, -10.0], "vel_max": [10.0, 10.0]})
    pieces = [p for seg in wall_segments(world.true.occupancy, f.res, f.ox, f.oy)
              for p in _pieces(seg)]
    for k, seg in enumerate(pieces):
        obstacles.append({"name": f"wall{k}", "shape": {"name": "linestring",
                                                         "vertices": seg},
                          "state": [0.0, 0.0, 0.0], "static": True})
    return {"world": {"height": ymax - ymin, "width": xmax - xmin,
                      "offset": [xmin, ymin], "step_time": scen.sim.dt,
                      "sample_time": scen.sim.dt, "collision_mode": "unobstructed_obstacles",
                      "control_mode": "auto"},
            "robot": [robot], "obstacle": obstacles}


def _segment_distance(x: float, y: float, seg: Sequence[float]) -> float:
    x1, y1, x2, y2 = seg
    dx, dy = x2 - x1, y2 - y1
    L2 = dx * dx + dy * dy
    u = 0.0 if L2 <= 0 else min(max(((x - x1) * dx + (y - y1) * dy) / L2, 0.0), 1.0)
    return math.hypot(x - x1 - u * dx, y - y1 - u * dy)


def run_irsim(spec: dict[str, Any], mode: str = "rvo", walls: str = "near") -> dict[str, Any]:
    """One variant in IR-SIM (see the module notes).

    ``walls="near"``: the rvo behaviour is given the wall pieces within its
    neighbour threshold, as it is given the discs (IR-SIM hands it every line
    obstacle, and a line's velocity obstacle has no time horizon: inside a closed
    room they leave no velocity free); ``"all"``: every wall piece, as IR-SIM does.
    Collisions are IR-SIM's own, with every wall and person, either way.
    """
    with contextlib.redirect_stdout(io.StringIO()):  # its notes on matplotlib's backends
        import irsim

    scen = to_scenario(spec)
    truth = scen.world()
    dt, limit = scen.sim.dt, scen.sim.time_limit
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{scen.name}.yaml"
        path.write_text(yaml.safe_dump(irsim_world(scen, mode), sort_keys=False))
        env = irsim.make(str(path), display=False, headless=True, log_level="ERROR")
    robot = env.robot
    people = [env.get_object_by_name(f"person{k}") for k in range(len(scen.moving))]
    others = robot.external_objects
    wall_objs = [(o, o.rvo_line_segments[0]) for o in others if o.shape == "linestring"]
    discs = [o for o in others if o.shape != "linestring"]
    reach = NEIGHBOURS
    t, steps = 0.0, 0
    step_ms: list[float] = []
    min_gap = math.inf
    reason = "time limit"
    collisions = 0
    while True:
        x, y = float(robot.state[0, 0]), float(robot.state[1, 0])
        min_gap = min(min_gap, truth.clearance(x, y, t, 10.0) - scen.robot.radius)
        if robot.collision:
            collisions, reason = 1, "collision"
            break
        if robot.arrive:
            reason = "goal reached"
            break
        if t >= limit - 1e-9:
            break
        if walls == "near":
            seen = discs + [o for o, seg in wall_objs if _segment_distance(x, y, seg) <= reach]
        else:
            seen = others
        t0 = time.perf_counter()
        vel = robot.obj_behavior.gen_vel(robot.ego_object, seen)
        step_ms.append((time.perf_counter() - t0) * 1e3)
        action: dict[str, Any] = {"robot": vel}
        for k, (m, obj) in enumerate(zip(scen.moving, people, strict=True)):
            here = np.array([obj.state[0, 0], obj.state[1, 0]])
            v = (m.position(t + dt) - here) / dt
            action[f"person{k}"] = v.reshape(2, 1)
        env.step(action)
        steps += 1
        t = round(t + dt, 9)
    return {"success": reason == "goal reached", "reason": reason, "collisions": collisions,
            "time_s": t, "min_gap_m": float(min_gap),
            "step_ms": float(statistics.median(step_ms)) if step_ms else 0.0}


# ------------------------------------------------------------------ the benchmark
def _task(task: tuple[Any, ...]) -> dict[str, Any]:
    family, index, seed, ctrl, params, planner, prediction, peer_opts = task
    spec = generate(family, index, seed)
    if ctrl == PEER:
        out = run_irsim(spec, *peer_opts)
    else:
        out = run_navlab(spec, ctrl, params, planner, prediction, seed + index)
    out.update({"family": family, "variant": index,
                "controller": (params.get("label", PEER) if ctrl == PEER
                               else label(ctrl, params, prediction))})
    return out


def summarize(runs: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(runs)
    ok = [r for r in runs if r["success"]]
    hit = sum(1 for r in runs if r["collisions"])
    others = Counter(r["reason"] for r in runs if not r["success"])
    standing = sum(1 for r in runs if r.get("hit_standing"))
    gaps = [r["min_gap_m"] for r in runs if math.isfinite(r["min_gap_m"])]
    return {"runs": n, "collision_rate": hit / n if n else 0.0, "collided": hit,
            "success_rate": len(ok) / n if n else 0.0, "succeeded": len(ok),
            "time_s_median": statistics.median(r["time_s"] for r in ok) if ok else None,
            "min_gap_m_median": statistics.median(gaps) if gaps else None,
            "step_ms_median": statistics.median(r["step_ms"] for r in runs) if runs else None,
            "not_arrived": dict(others), "hit_standing": standing}


def _fmt(v: float | None, nd: int) -> str:
    return "–" if v is None else f"{v:.{nd}f}"


def table(family: str, rows: dict[str, dict[str, Any]], notes: dict[str, str]) -> list[str]:
    out = ["| controller | collisions | success | median time to goal (s) | "
           "median min gap (m) | median step (ms) | not arrived |",
           "|---|---|---|---|---|---|---|"]
    for name, sm in rows.items():
        n = sm["runs"]
        why = ", ".join(f"{k} {v}" for k, v in sorted(sm["not_arrived"].items())) or "–"
        if sm.get("hit_standing"):
            why += f" (hit standing still: {sm['hit_standing']})"
        out.append(f"| {name} | {100 * sm['collision_rate']:.0f}% ({sm['collided']}/{n}) | "
                   f"{100 * sm['success_rate']:.0f}% ({sm['succeeded']}/{n}) | "
                   f"{_fmt(sm['time_s_median'], 1)} | {_fmt(sm['min_gap_m_median'], 2)} | "
                   f"{_fmt(sm['step_ms_median'], 3)} | {why} |")
    for name, note in notes.items():
        out.append(f"| {name} | {note} | | | | | |")
    return out


def targets(family: str, rows: dict[str, dict[str, Any]], registered: Sequence[str]) -> str:
    """Issue 26's targets for this family, for the DWA (each objective), vo and orca."""
    crowd = int(family.split("-")[1]) if family.startswith("crowd-") else 0
    max_coll = 0.01 if crowd > 10 else 0.0
    bits = []
    for c in TARGET_CONTROLLERS:
        if c not in registered:
            bits.append(f"{c}: not registered")
            continue
        mine = {k: v for k, v in rows.items() if k == c or k.startswith(c + " ")}
        if not mine:
            bits.append(f"{c}: not run")
            continue
        for k, sm in mine.items():
            col_ok = sm["collision_rate"] <= max_coll + 1e-12
            suc_ok = sm["success_rate"] >= 0.95 - 1e-12
            verdict = "met" if col_ok and suc_ok else "NOT met"
            bits.append(f"{k}: {verdict} (collisions {100 * sm['collision_rate']:.0f}% "
                        f"{'<=' if col_ok else '>'} {100 * max_coll:.0f}%, success "
                        f"{100 * sm['success_rate']:.0f}% {'>=' if suc_ok else '<'} 95%)")
    limit = "<= 1%" if max_coll else "none"
    return f"targets (collisions {limit}, success >= 95%): " + "; ".join(bits)


def machine() -> str:
    load = " ".join(f"{v:.2f}" for v in os.getloadavg())
    return (f"{datetime.datetime.now().astimezone().isoformat(timespec='seconds')}, "
            f"{platform.machine()}, {os.cpu_count()} cores, load average {load}, "
            f"{platform.python_implementation()} {platform.python_version()}")


def step_timings(repeat: int = 3) -> list[str]:
    """Issue 26's speed targets: the DWA step among 10 predicted people, the tracker's scan.

    The DWA: the ``crowd-10`` family's variant 0 with ``prediction: oracle`` (all ten
    people predicted at every step, as ten confirmed tracks would be), each objective;
    the median of the run's control steps over its first 20 s (the work's own time:
    compilation apart), the median over ``repeat`` runs. The tracker: the 360-beam
    scans that a tracked run of the same scene recorded, replayed through a fresh
    :class:`~navlab.perception.tracking.Tracker`, the median time per scan (the first
    ten scans, its warm-up, left out).
    """
    from navlab.perception.tracking import Tracker
    from navlab.sim.navigator import simulate

    base = to_scenario(generate("crowd-10", 0)).with_overrides(time_limit=20.0)
    lines = []
    for objective in ("classic", "global"):
        scen = base.with_overrides(controller="dwa", controller_params={"objective": objective},
                                   prediction="oracle")
        meds = [simulate(scen, seed=0).compute_ms_median for _ in range(repeat)]
        ms = statistics.median(meds)
        lines.append(f"- DWA ({objective}) step among 10 predicted people: {ms:.3f} ms median "
                     f"(target <= 1 ms: {'met' if ms <= 1.0 else 'NOT met'})")
    run = simulate(base.with_overrides(controller="dwa"), seed=0, record=True,
                   scan_every=base.sim.dt)
    beams = len(run.frame_scans[0][1].ranges) if run.frame_scans else 0
    per_scan = []
    for _ in range(repeat):
        tr = Tracker(base.known.occupancy, run.world.frame)
        ts = []
        for t, scan in run.frame_scans:
            t0 = time.perf_counter()
            tr.update(scan, t)
            ts.append((time.perf_counter() - t0) * 1e3)
        per_scan.append(statistics.median(ts[10:]) if len(ts) > 10 else math.nan)
    ms = statistics.median(per_scan)
    lines.append(f"- tracking, {beams} beams, {len(run.frame_scans)} scans among 10 people: "
                 f"{ms:.3f} ms per scan median (target <= 0.3 ms: "
                 f"{'met' if ms <= 0.3 else 'NOT met'})")
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=50, help="per family (default 50)")
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--controllers", default=None,
                    help="comma-separated; NAME:key=value sets parameters (default: every "
                    "registered controller, the DWA once per objective)")
    ap.add_argument("--planner", default="astar", help="global planner, or none")
    ap.add_argument("--prediction", default=None,
                    help="comma-separated perception.prediction modes (tracked,oracle,none)")
    ap.add_argument("--seed", type=int, default=0, help="the generator's seed (default 0)")
    ap.add_argument("--workers", type=int, default=1, choices=(1, 2))
    ap.add_argument("--json", dest="json_out", default=None, metavar="FILE")
    ap.add_argument("--quick", action="store_true", help="5 variants per family")
    ap.add_argument("--no-peer", action="store_true", help="leave IR-SIM out")
    ap.add_argument("--no-timing", action="store_true",
                    help="leave out the step-time targets (DWA step, tracker scan)")
    ap.add_argument("--irsim-mode", default="rvo", choices=("rvo", "hrvo", "vo"),
                    help="IR-SIM's rvo behaviour's variant (default rvo)")
    ap.add_argument("--irsim-walls", default="near", choices=("near", "all"),
                    help="wall pieces IR-SIM's rvo behaviour is given: those within its "
                    "neighbour threshold (default), or all")
    args = ap.parse_args(argv)
    if args.quick:
        args.variants = min(args.variants, 5)
    families = [f for f in args.families.split(",") if f]
    bad = [f for f in families if f not in GENERATORS]
    if bad:
        ap.error(f"unknown family {bad[0]!r}; choose from {', '.join(FAMILIES)}")

    from navlab.local import registry

    specs = controller_specs(args.controllers.split(",") if args.controllers else None)
    notes_all: list[str] = []
    predictions: list[str | None] = [None]
    if args.prediction:
        if prediction_supported():
            predictions = [p for p in args.prediction.split(",") if p]
        else:
            notes_all.append("--prediction: the scenario format has no perception.prediction "
                             "block yet; the runs use the navigator's default")
    elif default_prediction() is not None:
        notes_all.append(f"prediction: the scenario format's default "
                         f"({default_prediction()}); --prediction tracked,oracle runs each")
    peer = not args.no_peer and irsim_installed()
    peer_note = {} if peer or args.no_peer else {
        PEER: "not installed (bash benchmarks/run.sh moving installs ir-sim)"}
    peer_label = PEER + "".join(f" ({v})" for v, d in ((args.irsim_mode, "rvo"),
                                                       (f"walls {args.irsim_walls}", "walls near"))
                                if v != d)

    print(f"# bench_moving: {args.variants} variants per family, planner {args.planner}, "
          f"seed {args.seed}")
    started = machine()
    print(f"\nstarted {started}")
    for n in notes_all:
        print(f"\nnote: {n}")
    tasks = []
    for fam in families:
        for i in range(args.variants):
            for name, params in specs:
                for pred in predictions:
                    tasks.append((fam, i, args.seed, name, params, args.planner, pred,
                                  None))
            if peer:
                tasks.append((fam, i, args.seed, PEER, {"label": peer_label}, args.planner,
                              None, (args.irsim_mode, args.irsim_walls)))
    results: list[dict[str, Any]] = []
    t_start = time.perf_counter()

    def progress(k: int, r: dict[str, Any]) -> None:
        print(f"\r[{k}/{len(tasks)}] {r['family']} #{r['variant']} {r['controller']}: "
              f"{r['reason']}".ljust(78), end="", file=sys.stderr, flush=True)

    if args.workers > 1:
        import multiprocessing

        with multiprocessing.get_context("fork").Pool(args.workers) as pool:
            for k, r in enumerate(pool.imap(_task, tasks, chunksize=1), 1):
                results.append(r)
                progress(k, r)
    else:
        for k, task in enumerate(tasks, 1):
            r = _task(task)
            results.append(r)
            progress(k, r)
    print(file=sys.stderr)
    wall = time.perf_counter() - t_start

    summary: dict[str, dict[str, Any]] = {}
    for fam in families:
        rows: dict[str, list[dict[str, Any]]] = {}
        for r in results:
            if r["family"] == fam:
                rows.setdefault(r["controller"], []).append(r)
        sums = {k: summarize(v) for k, v in rows.items()}
        summary[fam] = sums
        print(f"\n## {fam} ({args.variants} variants)\n")
        for line in table(fam, sums, peer_note):
            print(line)
        if peer:
            print(f"\n{peer_label}: {PEER_FIDELITY[fam]}")
        print(f"\n{targets(fam, sums, registry.names())}")
    if not args.no_timing:
        print("\n## step times\n")
        for line in step_timings():
            print(line)
    finished = machine()
    print(f"\nfinished {finished}; {len(tasks)} runs in {wall:.0f} s")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump({"args": vars(args), "started": started, "finished": finished,
                       "wall_s": wall, "summary": summary,
                       "runs": results, "notes": notes_all + list(peer_note.values())},
                      fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
