"""The playground's robot: simulator sessions stepped by the page, a few periods a request.

``POST /api/simulate`` turns a drawn map into a scenario (the map as the robot knows it,
cells hidden from it, a robot, a controller and a global planner) and keeps a
:class:`~navlab.sim.navigator.Navigation` for it; ``POST /api/simulate/{id}/step``
applies the cells drawn since (``changes``: the truth changes, the robot's map is not
told) and advances up to :attr:`Limits.max_sim_steps` control periods; ``DELETE`` drops
it. A session stepped to the end is the run that ``navlab simulate`` would make of the
same scenario and seed.

Everything the page draws is in **cells**: positions as continuous cell coordinates
(the centre of cell ``(x, y)`` is ``(x, y)``, y down the rows), headings measured in
that frame (``theta_cell = -theta``, the rows run down), radii in cells.

At most :attr:`Limits.max_sessions` sessions live at once; a new one evicts the one
used longest ago, and a session idle for :attr:`Limits.session_idle_s` is dropped.
"""

from __future__ import annotations

import math
import secrets
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import yaml

from navlab.core.errors import NavlabError
from navlab.geometry.sweep import _square_distance
from navlab.web.service import FieldError, Limits, grid_from_rows

__all__ = ["SimSessions", "scenario_from_request"]

#: Scenario keys (as ``parse_scenario`` names them) -> the request field at fault.
_FIELDS = {
    "map": "grid", "world": "hidden", "start": "start", "goal": "goal",
    "heading_deg": "heading_deg", "robot.kind": "kind", "robot.radius": "radius",
    "robot.max_speed": "max_speed", "robot.max_omega": "max_omega", "robot": "radius",
    "sensor.beams": "beams", "sensor.max_range": "max_range",
    "sensor.noise_std": "noise_std", "planner.name": "planner",
    "planner.replanner": "replanner", "planner.margin": "margin",
    "planner.objective": "objective", "planner.options": "planner",
    "controller.name": "controller", "controller.params": "controller_params",
    "sim.time_limit": "time_limit", "sim": "time_limit",
}


def _field_of(key: str) -> str:
    k = key
    while k:
        if k in _FIELDS:
            return _FIELDS[k]
        k = k.rsplit(".", 1)[0] if "." in k else ""
    return "body"


def scenario_from_request(req: dict[str, Any], limits: Limits) -> Any:
    """The :class:`~navlab.sim.scenario.Scenario` of a ``POST /api/simulate`` body.

    The map is ``grid`` (rows of ``.`` and ``#``) at ``resolution`` m a cell, origin
    ``(0, 0)``; ``hidden`` cells are obstacles of the truth that the map lacks. The
    scenario is written as a scenario file's YAML and read by
    :func:`~navlab.sim.scenario.parse_scenario`, so every check of the file format
    applies; an error names the request field.

    Examples
    --------
    >>> s = scenario_from_request({"grid": ["....", "...."], "start": [0, 1],
    ...                            "goal": [3, 0], "resolution": 0.5}, Limits())
    >>> s.start, s.goal, s.controller, s.planner.name
    ((0.25, 0.25), (1.75, 0.75), 'dwa', 'astar')
    """
    from navlab.core.errors import MapFormatError
    from navlab.sim.scenario import parse_scenario

    rows = req["grid"]
    grid = grid_from_rows(rows, limits)
    res = float(req.get("resolution") or 0.1)
    h = grid.height

    def centre(cell: Any, name: str) -> list[float]:
        x, y = int(cell[0]), int(cell[1])
        if not grid.in_bounds((x, y)):
            raise FieldError(name, f"cell {x},{y} is outside the {grid.width}x{h} grid")
        if not grid.is_free((x, y)):
            raise FieldError(name, f"cell {x},{y} is on an obstacle")
        return [(x + 0.5) * res, (h - 1 - y + 0.5) * res]

    start, goal = centre(req["start"], "start"), centre(req["goal"], "goal")
    hidden = [[int(c[0]), int(c[1])] for c in req.get("hidden") or []]
    for i, (x, y) in enumerate(hidden):
        if not grid.in_bounds((x, y)):
            raise FieldError(f"hidden[{i}]", f"cell {x},{y} is outside the {grid.width}x{h} grid")
    radius = req.get("radius") or 0.35 * res
    robot: dict[str, Any] = {"kind": req.get("kind") or "diff-drive", "radius": float(radius)}
    for k in ("max_speed", "max_omega"):
        if req.get(k) is not None:
            robot[k] = float(req[k])
    heading = req.get("heading_deg")
    if heading is None:  # facing the goal
        heading = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    planner = req.get("planner") or "astar"
    doc: dict[str, Any] = {
        "name": "playground",
        "map": {"ascii": "\n".join(rows), "resolution": res, "origin": [0.0, 0.0]},
        "world": {"add": [{"cells": hidden}]} if hidden else {},
        "robot": robot, "start": start, "goal": goal, "heading_deg": float(heading),
        "goal_tolerance": max(0.5 * res, 0.15),  # the scenario default, or half a cell
        "sensor": {"beams": int(req.get("beams") or 180),
                   "max_range": float(req.get("max_range") or 4.0),
                   "noise_std": float(req["noise_std"]) if req.get("noise_std") is not None
                   else 0.01},
        "planner": {"name": planner,
                    "margin": float(req["margin"]) if req.get("margin") is not None
                    else min(0.1, 0.25 * res),
                    "replanner": req.get("replanner") or "scratch",
                    "objective": req.get("objective") or "shortest"},
        "controller": {"name": req.get("controller") or "dwa",
                       "params": dict(req.get("controller_params") or {})},
        "sim": {"time_limit": float(req.get("time_limit") or 120.0)},
    }
    text = yaml.safe_dump(doc, sort_keys=False)
    try:
        return parse_scenario(text, "<request>")
    except MapFormatError as e:
        reason = e.reason
        key = reason.split(":", 1)[0]
        msg = reason.split(":", 1)[1].strip() if ":" in reason else reason
        raise FieldError(_field_of(key), msg) from None


@dataclass
class _Session:
    nav: Any
    res: float
    height: int
    width: int
    lock: threading.Lock = field(default_factory=threading.Lock)
    used: float = field(default_factory=time.monotonic)
    events_sent: int = 0
    plan_sent: int = -1


class SimSessions:
    """The live simulator sessions of one app (thread-safe)."""

    def __init__(self, limits: Limits) -> None:
        self.limits = limits
        self._lock = threading.Lock()
        self._sessions: OrderedDict[str, _Session] = OrderedDict()

    def __len__(self) -> int:
        return len(self._sessions)

    # ------------------------------------------------------------------ frames
    @staticmethod
    def _cells(s: _Session, xy: Any) -> list[list[float]]:
        f = s.nav.world.frame
        pts = f.to_cell(np.asarray(xy, dtype=np.float64).reshape(-1, 2))
        return np.round(pts, 3).tolist()

    def _frame(self, s: _Session) -> dict[str, Any]:
        st = s.nav.state
        (x, y), = self._cells(s, [(st.x, st.y)])
        return {"t": round(s.nav.t, 3), "x": x, "y": y, "theta": round(-st.theta, 4),
                "v": round(math.hypot(st.vx, st.vy) if s.nav.scen.robot.holonomic else st.v, 4),
                "omega": round(st.omega, 4)}

    def _report(self, sid: str, s: _Session, frames: list[dict[str, Any]],
                known: list[list[int]], ignored: list[list[int]]) -> dict[str, Any]:
        nav = s.nav
        out: dict[str, Any] = {"session": sid, "frames": frames, "done": nav.done,
                               "reason": nav.reason if nav.done else None}
        if nav.path_version != s.plan_sent:
            out["plan"] = None if nav.path is None else self._cells(s, nav.path)
            s.plan_sent = nav.path_version
        elif nav.path is None:
            out["plan"] = None
        out["plan_version"] = nav.path_version
        scan = nav.scan
        out["scan"] = [] if scan is None else self._cells(s, scan.points())
        out["known_changes"] = known
        out["ignored_changes"] = ignored
        out["events"] = nav.events[s.events_sent:]
        s.events_sent = len(nav.events)
        out.update({"time_s": round(nav.t, 3), "path_length_m": round(nav.length, 4),
                    "replans": max(len(nav.plans) - 1, 0), "collisions": nav.collisions,
                    "steps": nav.steps})
        if nav.done:
            out["result"] = nav.result().to_dict()
        return out

    # ------------------------------------------------------------------ API
    def create(self, req: dict[str, Any]) -> dict[str, Any]:
        """``POST /api/simulate``: a new session, its first frame (nothing stepped yet)."""
        from navlab.sim.navigator import Navigation

        scen = scenario_from_request(req, self.limits)
        seed = int(req.get("seed") or 0)
        try:
            nav = Navigation(scen, seed=seed)
        except NavlabError as e:
            raise FieldError("body", str(e)) from None
        s = _Session(nav, scen.known.resolution, scen.known.height, scen.known.width)
        sid = secrets.token_urlsafe(9)
        with self._lock:
            self._expire()
            while len(self._sessions) >= self.limits.max_sessions:
                victim = next((k for k, v in self._sessions.items() if not v.lock.locked()),
                              None)
                if victim is None:
                    raise FieldError("session", f"all {self.limits.max_sessions} simulator "
                                     "sessions are busy; try again", status=503)
                del self._sessions[victim]
            self._sessions[sid] = s
        out = self._report(sid, s, [self._frame(s)], [], [])
        out.update({"resolution": s.res, "radius": scen.robot.radius,
                    "radius_cells": round(scen.robot.radius / s.res, 4),
                    "dt": scen.sim.dt, "time_limit": scen.sim.time_limit,
                    "controller": scen.controller, "planner": scen.planner.name or "none",
                    "kind": scen.robot.kind, "max_steps": self.limits.max_sim_steps})
        return out

    def _get(self, sid: str) -> _Session:
        with self._lock:
            s = self._sessions.get(sid)
            if s is None:
                raise FieldError("session", f"no simulator session {sid!r} (it ended, was "
                                 "deleted, or was dropped when idle)", status=404)
            self._sessions.move_to_end(sid)
            s.used = time.monotonic()
            return s

    def _expire(self) -> None:
        now = time.monotonic()
        for k in [k for k, v in self._sessions.items()
                  if now - v.used > self.limits.session_idle_s and not v.lock.locked()]:
            del self._sessions[k]

    def step(self, sid: str, req: dict[str, Any]) -> dict[str, Any]:
        """``POST /api/simulate/{id}/step``: apply ``changes``, advance ``steps`` periods."""
        steps = int(req.get("steps") or 1)
        if not 1 <= steps <= self.limits.max_sim_steps:
            raise FieldError("steps", f"{steps}: between 1 and {self.limits.max_sim_steps}")
        s = self._get(sid)
        if not s.lock.acquire(timeout=self.limits.max_time_s):
            raise FieldError("session", "the session is busy with another request", status=409)
        try:
            nav = s.nav
            ignored: list[list[int]] = []
            changes = req.get("changes") or []
            add, clear = [], []
            f = nav.world.frame
            rx, ry = f.to_cell((nav.state.x, nav.state.y)).tolist()
            r_cells = nav.scen.robot.radius / s.res
            for i, ch in enumerate(changes):
                x, y = int(ch["cell"][0]), int(ch["cell"][1])
                if not (0 <= x < s.width and 0 <= y < s.height):
                    raise FieldError(f"changes[{i}].cell",
                                     f"cell {x},{y} is outside the {s.width}x{s.height} grid")
                if ch.get("blocked", True):
                    # a cell under the robot's disc would start it in a collision: skipped
                    if _square_distance(rx, ry, x, y) < r_cells:
                        ignored.append([x, y])
                        continue
                    add.append((x, y))
                else:
                    clear.append((x, y))
            if add:
                nav.world.set_cells(add, True)
            if clear:
                nav.world.set_cells(clear, False)
            frames: list[dict[str, Any]] = []
            known: dict[tuple[int, int], int] = {}
            deadline = time.perf_counter() + self.limits.max_time_s
            for _ in range(steps):
                if nav.done or time.perf_counter() > deadline:
                    break
                before = nav.steps
                nav.step()
                if nav.steps != before:  # (the last call finds the goal without moving)
                    frames.append(self._frame(s))
                for x, y, b in np.asarray(nav.last_changed).reshape(-1, 3).tolist():
                    known[(x, y)] = int(b)
            return self._report(sid, s, frames, [[x, y, b] for (x, y), b in known.items()],
                                ignored)
        finally:
            s.used = time.monotonic()
            s.lock.release()

    def delete(self, sid: str) -> dict[str, Any]:
        """``DELETE /api/simulate/{id}``."""
        with self._lock:
            if self._sessions.pop(sid, None) is None:
                raise FieldError("session", f"no simulator session {sid!r}", status=404)
        return {"session": sid, "deleted": True}
