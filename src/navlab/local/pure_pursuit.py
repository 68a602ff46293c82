r"""Pure pursuit with a PID on heading (``--controller pure-pursuit``): path tracking.

The simplest "send motion commands" layer: follow the global path (or, without a
planner, the straight line to the goal) by steering towards a *lookahead point*
``lookahead`` metres ahead along it.

* Steering: a PID on the heading error ``alpha`` to the lookahead point,
  ``omega = kp alpha + ki integral(alpha) + kd d(alpha)/dt``. Pure pursuit's own law,
  ``omega = 2 v sin(alpha) / L``, is the proportional part for small ``alpha``:
  ``kp = 0`` (the default) means ``kp = 2 v / L`` at the cruise speed.
* Speed: the cruise speed times ``cos(alpha)`` (it turns on the spot when the
  target is more than ``rotate_deg`` off), no faster than the robot can stop at
  the goal from, nor than its turn-rate limit allows on the curve.
* Safety: if the scan shows an obstacle on the commanded curve closer than the
  robot needs to stop (plus ``safety_margin``), it brakes along its curve and flags
  ``"blocked"``, and the navigator re-plans. It never steers around anything itself.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from navlab.local.base import Controller, Observation, PathCursor
from navlab.local.dwa._kernels import evaluate
from navlab.local.dwa.window import brake
from navlab.local.registry import register
from navlab.robot.model import Command, State, wrap_angle

__all__ = ["PurePursuit"]


@register
class PurePursuit(Controller):
    """Pure pursuit with a heading PID and an obstacle stop (see the module notes)."""

    name: ClassVar[str] = "pure-pursuit"
    summary: ClassVar[str] = "pure pursuit on the global path, PID on heading, stops for obstacles"
    follows_path: ClassVar[bool] = True
    defaults: ClassVar[dict[str, Any]] = {
        "lookahead": 0.6,
        "speed": 0.0,
        "kp": 0.0,
        "ki": 0.0,
        "kd": 0.05,
        "rotate_deg": 60.0,
        "safety_margin": 0.05,
    }

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        self._cursor: PathCursor | None = None
        self._version = -1
        self._integral = 0.0
        self._last_alpha: float | None = None
        self._start = (state.x, state.y)
        self.stops = 0

    def _path(self, obs: Observation) -> PathCursor:
        if obs.path is not None and len(obs.path):
            if obs.path_version != self._version or self._cursor is None:
                self._cursor = PathCursor(obs.path)
                self._version = obs.path_version
        elif self._cursor is None:
            self._cursor = PathCursor(np.array([self._start, self.goal]))
        return self._cursor

    def _clear_distance(self, obs: Observation, cmd: Command) -> float:
        """Distance along the commanded curve to the first scanned obstacle."""
        st = obs.state
        pts = obs.scan.points()
        row = (np.array([[cmd.vx, cmd.vy, cmd.omega]]) if self.robot.holonomic
               else np.array([[cmd.v, cmd.omega, 0.0]]))
        ev = evaluate(row, self.robot.holonomic, st.x, st.y, st.theta, 1.0,
                      np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1]),
                      self.robot.radius + self.params["safety_margin"], obs.scan.max_range,
                      self.goal[0], self.goal[1])
        return float(ev[0, 0])

    def step(self, obs: Observation) -> Command:
        """One control period."""
        p = self.params
        st = obs.state
        robot = self.robot
        cur = self._path(obs)
        cur.update((st.x, st.y))
        tx, ty = cur.lookahead(p["lookahead"]).tolist()
        cruise = p["speed"] if p["speed"] > 0 else robot.max_speed
        dist_goal = math.hypot(self.goal[0] - st.x, self.goal[1] - st.y)
        cruise = min(cruise, math.sqrt(2.0 * robot.max_accel * max(dist_goal, 0.0)))
        if robot.holonomic:
            d = math.hypot(tx - st.x, ty - st.y)
            sp = min(cruise, d / max(obs.dt, 1e-9))
            vx, vy = ((tx - st.x) / d * sp, (ty - st.y) / d * sp) if d > 1e-9 else (0.0, 0.0)
            cmd = Command(v=sp, vx=vx, vy=vy)
        else:
            alpha = wrap_angle(math.atan2(ty - st.y, tx - st.x) - st.theta)
            kp = p["kp"] if p["kp"] > 0 else (
                2.0 * max(cruise, 0.2 * robot.max_speed) / p["lookahead"])
            self._integral += alpha * obs.dt
            last = self._last_alpha
            deriv = 0.0 if last is None else wrap_angle(alpha - last) / obs.dt
            self._last_alpha = alpha
            omega = kp * alpha + p["ki"] * self._integral + p["kd"] * deriv
            omega = max(-robot.max_omega, min(robot.max_omega, omega))
            if abs(alpha) > math.radians(p["rotate_deg"]):
                v = 0.0
            else:
                v = cruise * math.cos(alpha)
                if abs(omega) > 1e-9:  # keep the curve within the turn-rate limit
                    curv = abs(omega) / max(v, 1e-9)
                    v = min(v, robot.max_omega / curv)
            cmd = Command(v=v, omega=omega)
        # stop for what the scan shows on the way
        speed = math.hypot(cmd.vx, cmd.vy) if robot.holonomic else abs(cmd.v)
        if speed > 0:
            need = speed * obs.dt + robot.stopping_distance(speed, 0.0 if robot.holonomic
                                                            else cmd.omega)
            if self._clear_distance(obs, cmd) < need + p["safety_margin"]:
                self.stops += 1
                if robot.holonomic:
                    s = math.hypot(st.vx, st.vy)
                    k = max(0.0, 1.0 - robot.max_accel * obs.dt / s) if s > 0 else 0.0
                    return Command(v=s * k, vx=st.vx * k, vy=st.vy * k, flag="blocked",
                                   note="obstacle on the path")
                v, w = brake(robot, st, obs.dt)
                return Command(v=v, omega=w, flag="blocked", note="obstacle on the path")
        return cmd

    def report(self) -> dict[str, Any]:
        """How many control steps it stopped for an obstacle."""
        return {"obstacle_stops": self.stops}
