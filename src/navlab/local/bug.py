r"""Bug1 and Bug2 (Lumelsky and Stepanov 1987) on a disc robot with a range scanner.

Both alternate two behaviours:

* **motion to the goal**: turn towards the goal and drive straight at it, slowing so
  as to stop ``follow_distance`` metres (rim to obstacle) short of whatever the scan
  shows on the way. When the robot has stopped there (the disc of radius
  ``radius + follow_distance`` slid towards the goal would touch a return within
  2 cm), that is a **hit point** ``H``;
* **boundary following**: keep the obstacle on the ``follow`` side (``left`` or
  ``right``) at ``follow_distance``: the direction of motion is the tangent at the
  nearest return (perpendicular to the line from it), turned towards or away from
  it in proportion to the distance error. So the robot's centre traces the boundary
  of the obstacle grown by ``radius + follow_distance``: the obstacle of the
  C-space of a disc that much larger, which is what a point robot in the papers
  traces.

They differ in where the robot leaves the boundary (a **leave point** ``L``):

* **Bug1** circles the whole obstacle back to ``H`` (its closest approach to ``H``
  within ``2 tolerance`` metres on the same stretch of boundary, after having gone
  further away), remembering the point of the
  boundary closest to the goal and how far along it lies; then it goes back there
  the shorter way round (reversing its ``follow`` side if that is the way) and
  leaves. If at that point the goal's direction is blocked (the disc cannot slide
  ``leave_clear`` metres towards the goal), the goal cannot be reached: every point
  of the obstacle's boundary was a candidate, and this best one leads straight back
  into it.
* **Bug2** leaves where it meets the **m-line** (the segment from the start to the
  goal) at a point closer to the goal than ``H`` (by more than 5 cm) from which it
  can move towards the goal. If it comes back to ``H`` without such a point, the
  goal cannot be reached.

"Goal unreachable" ends the run (``Command.flag = "unreachable"``) instead of a
loop. Every hit, leave and closed loop is an event of the run (``hit``, ``leave``,
``loop``: ``where`` in metres) and is listed in :meth:`report`.

Path-length bounds (the papers', for a point on the boundary of each obstacle
``i`` met, of perimeter ``p_i``; here the perimeter of the obstacle grown by the
distance the centre keeps): Bug1 at most ``D + 1.5 sum p_i``, Bug2 at most
``D + sum n_i p_i / 2`` with ``n_i`` the m-line's crossings of obstacle ``i``
(``D``: the start-goal distance). ``tests/local/test_bug.py`` checks both on random
polygonal worlds.

As the navigator's local layer (with a global path) the goal of motion to the
goal is the visible point of the path ``lookahead`` metres ahead; at a hit the
target is frozen at the path point ``subgoal`` metres ahead, and the m-line runs
from ``H`` to it. A new plan ends the boundary following, and "unreachable" becomes
``blocked`` (the navigator re-plans).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from navlab.local.base import Controller, Observation
from navlab.local.reactive import LocalGoal, free_distance, scan_xy, steer
from navlab.local.registry import register
from navlab.robot.model import Command, State

__all__ = ["Bug1", "Bug2", "BugBase"]

_HIT_EPS = 0.02      # metres of slide left when the robot counts as stopped at an obstacle
_PROGRESS = 0.05     # metres closer to the goal than H that a Bug2 leave point must be
_SMOOTH = 0.1        # metres: returns this much beyond the nearest one shape the normal
_TRACK = 0.3         # metres from the last boundary point where the next one is looked for


class BugBase(Controller):
    """What Bug1 and Bug2 share: the two behaviours and the bookkeeping."""

    judges_progress: ClassVar[bool] = True

    defaults: ClassVar[dict[str, Any]] = {
        "follow": "left",
        "follow_distance": 0.15,
        "speed": 0.0,
        "follow_speed": 0.45,
        "distance_gain": 3.0,
        "safety_margin": 0.03,
        "tolerance": 0.12,
        "leave_clear": 0.1,
        "lookahead": 1.0,
        "subgoal": 1.5,
    }
    choices: ClassVar[dict[str, tuple[str, ...]]] = {"follow": ("left", "right")}

    # ------------------------------------------------------------------ state
    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        self._local = LocalGoal(self.params["lookahead"], self.clearance)
        self.mode = "goal"
        self.side = 1.0 if self.params["follow"] == "left" else -1.0
        self.start = (state.x, state.y)
        self.hits: list[dict[str, Any]] = []
        self.leaves: list[dict[str, Any]] = []
        self.loops: list[dict[str, Any]] = []
        self.boundary_m = 0.0
        self.outcome = ""
        self._target = self.goal
        self._mline = (self.start, self.goal)
        self._new_boundary(state)

    def _new_boundary(self, state: State) -> None:
        self.hit_at = (state.x, state.y)
        self.s = 0.0          # metres along the boundary since H
        self.away = False     # has it gone more than 2 x tolerance from H
        self._dist: dict[str, float] = {}
        self._anchor: tuple[float, float] | None = None       # the boundary point followed
        self._hit_anchor: tuple[float, float] | None = None   # ... when it was at H
        self._prev = (state.x, state.y)

    @property
    def d_follow(self) -> float:
        """Centre-to-boundary distance kept while following (m)."""
        return self.robot.radius + self.params["follow_distance"]

    @property
    def clearance(self) -> float:
        """Centre-to-point distance the safety guard keeps (m)."""
        return self.robot.radius + self.params["safety_margin"]

    # --------------------------------------------------------------- behaviours
    def _to_goal(self, obs: Observation, ox: np.ndarray, oy: np.ndarray,
                 tgt: tuple[float, float]) -> tuple[Command | None, float]:
        """Motion to ``tgt``: the command, or ``None`` at a hit; and the free distance."""
        st = obs.state
        p = self.params
        dist = math.hypot(tgt[0] - st.x, tgt[1] - st.y)
        g = math.atan2(tgt[1] - st.y, tgt[0] - st.x)
        # alone, an obstacle is hit at the follow distance; following a global path
        # (planned with its own clearance), only when the robot itself would touch it
        reach = self.d_follow if obs.path is None else self.clearance
        cap = dist + reach + 1.0
        free = free_distance(ox, oy, st.x, st.y, g, reach, cap)
        if free < dist and free <= _HIT_EPS:
            return None, free
        cruise = p["speed"] if p["speed"] > 0 else self.robot.max_speed
        room = free - _HIT_EPS if free < dist else dist
        speed = min(cruise, math.sqrt(max(self.robot.max_accel * max(room, 0.0), 0.0)))
        if free < dist:
            speed = min(speed, max(room, 0.0) / obs.dt)
        return steer(self.robot, st, g, speed, obs.dt, ox, oy, self.clearance), free

    def _follow(self, obs: Observation, ox: np.ndarray, oy: np.ndarray) -> Command:
        """One step of boundary following on the ``side``."""
        st = obs.state
        p = self.params
        if len(ox) == 0:  # nothing in range: curl towards the side the boundary was on
            return steer(self.robot, st, st.theta + self.side * math.pi / 3,
                         p["follow_speed"], obs.dt, ox, oy, self.clearance)
        # track the obstacle being followed: the returns near the last boundary point
        # (which slides along it, and round a concave corner onto the next wall), so
        # that a neighbouring obstacle does not take over
        bx, by = ox, oy
        if self._anchor is not None:
            ax, ay = self._anchor
            keep = (ox - ax) ** 2 + (oy - ay) ** 2 <= _TRACK ** 2
            if keep.any():
                bx, by = ox[keep], oy[keep]
        dx = st.x - bx
        dy = st.y - by
        d2 = dx * dx + dy * dy
        kmin = int(np.argmin(d2))
        self._anchor = (float(bx[kmin]), float(by[kmin]))
        if self._hit_anchor is None:
            self._hit_anchor = self._anchor
        dmin = math.sqrt(float(d2[kmin]))
        # the boundary's normal: the directions from the returns within 10 cm of the
        # nearest one, nearer ones weighing more (at a concave corner, the bisector)
        d = np.sqrt(d2)
        near = d < dmin + _SMOOTH
        w = (dmin + _SMOOTH - d[near]) / _SMOOTH / np.maximum(d[near], 1e-9)
        nx, ny = float(np.sum(w * dx[near])), float(np.sum(w * dy[near]))
        norm = math.hypot(nx, ny)
        if norm < 1e-9:
            nx, ny = math.cos(st.theta + math.pi), math.sin(st.theta + math.pi)
        else:
            nx, ny = nx / norm, ny / norm
        # tangent with the obstacle on the side: n turned by +90 (left) or -90 (right)
        tx, ty = -self.side * ny, self.side * nx
        c = max(-1.5, min(1.5, p["distance_gain"] * (dmin - self.d_follow)))
        hx, hy = tx - c * nx, ty - c * ny
        # no faster than the robot can turn round a corner at the follow distance
        speed = min(p["follow_speed"], 0.8 * self.robot.max_omega * self.d_follow)
        return steer(self.robot, st, math.atan2(hy, hx), speed, obs.dt, ox, oy,
                     self.clearance, gain=4.0, turn_on_spot_deg=40.0)

    def _can_leave(self, obs: Observation, ox: np.ndarray, oy: np.ndarray,
                   tgt: tuple[float, float]) -> bool:
        st = obs.state
        dist = math.hypot(tgt[0] - st.x, tgt[1] - st.y)
        g = math.atan2(tgt[1] - st.y, tgt[0] - st.x)
        need = min(self.params["leave_clear"], dist)
        free = free_distance(ox, oy, st.x, st.y, g, self.d_follow - 0.02, need + 0.05)
        return free >= need

    # --------------------------------------------------------------- events
    def _hit(self, obs: Observation) -> None:
        st = obs.state
        self.mode = "follow"
        self._new_boundary(st)
        if self._local.cursor is not None:
            ahead = self._local.ahead(self.params["subgoal"])
            self._target = ahead if ahead is not None else self.goal
            self._mline = ((st.x, st.y), self._target)
        else:
            self._target = self.goal
        where = [round(st.x, 4), round(st.y, 4)]
        self.hits.append({"t": round(obs.t, 6), "where": where})
        self.emit("hit", f"{self.name} hit an obstacle at ({st.x:.2f}, {st.y:.2f})",
                  where=where)
        self._on_hit(obs)

    def _leave(self, obs: Observation) -> None:
        st = obs.state
        self.mode = "goal"
        where = [round(st.x, 4), round(st.y, 4)]
        self.leaves.append({"t": round(obs.t, 6), "where": where,
                            "boundary_m": round(self.s, 4)})
        self.emit("leave", f"{self.name} left the boundary at ({st.x:.2f}, {st.y:.2f}) "
                  f"after {self.s:.2f} m along it", where=where, boundary_m=round(self.s, 4))
        self.side = 1.0 if self.params["follow"] == "left" else -1.0

    def _unreachable(self, obs: Observation, why: str) -> Command:
        st = obs.state
        self.outcome = why
        if obs.path is not None:  # the planner decides: re-plan on what the scans taught
            self.mode = "goal"
            self.side = 1.0 if self.params["follow"] == "left" else -1.0
            return Command(flag="blocked", note=why)
        self.mode = "done"
        return Command(flag="unreachable", note=f"{why} (at ({st.x:.2f}, {st.y:.2f}))")

    def _on_hit(self, obs: Observation) -> None:  # pragma: no cover - overridden
        pass

    def _while_following(self, obs: Observation, ox: np.ndarray,
                         oy: np.ndarray) -> Command | None:  # pragma: no cover - overridden
        return None

    # --------------------------------------------------------------- step
    def step(self, obs: Observation) -> Command:
        """One control period (see the module notes)."""
        st = obs.state
        ox, oy = scan_xy(obs)
        if self.mode == "done":
            return Command(flag="unreachable", note=self.outcome)
        if self.mode != "goal" and self._local.changed(obs):
            self.mode = "goal"   # a new global plan: follow it
            self.side = 1.0 if self.params["follow"] == "left" else -1.0
        if self.mode == "goal":
            tgt = self._local.target(obs, self.goal)
            cmd, _ = self._to_goal(obs, ox, oy, tgt)
            if cmd is not None:
                return cmd
            self._hit(obs)
        # following: bookkeeping, then the leave rule
        inc = math.hypot(st.x - self._prev[0], st.y - self._prev[1])
        self.s += inc
        self.boundary_m += inc
        self._prev = (st.x, st.y)
        tol = self.params["tolerance"]
        dh = math.hypot(st.x - self.hit_at[0], st.y - self.hit_at[1])
        if dh > 2.0 * tol:
            self.away = True
        out = self._while_following(obs, ox, oy)
        if out is not None:
            return out
        if self.mode == "goal":   # it left: head for the goal at once
            cmd, _ = self._to_goal(obs, ox, oy, self._local.target(obs, self.goal))
            return cmd if cmd is not None else self._follow(obs, ox, oy)
        return self._follow(obs, ox, oy)

    def passing(self, key: str, d: float, anchor: tuple[float, float] | None) -> bool:
        """Whether the robot has just passed a point ``d`` metres away (``key`` names it).

        Passed: it follows the same stretch of boundary as it did there (its boundary
        point within ``tolerance`` of ``anchor``, the one it followed then; not the
        facing wall of a corridor), and it came within ``tolerance`` of the point, or
        within twice that and is now moving away from it (the closest approach of
        this pass: boundary following retraces its curve only to within centimetres).
        """
        tol = self.params["tolerance"]
        prev = self._dist.get(key, math.inf)
        self._dist[key] = d
        if anchor is not None and self._anchor is not None and math.hypot(
                self._anchor[0] - anchor[0], self._anchor[1] - anchor[1]) > tol:
            return False
        return d <= tol or (prev <= 2.0 * tol and d > prev)

    def closed_loop(self, obs: Observation) -> bool:
        """Whether the robot is back at ``H`` after going round."""
        st = obs.state
        tol = self.params["tolerance"]
        d = math.hypot(st.x - self.hit_at[0], st.y - self.hit_at[1])
        if not (self.away and self.s > 4.0 * tol):
            return False
        return self.passing("hit", d, self._hit_anchor)

    def report(self) -> dict[str, Any]:
        """Hit and leave points, loops, metres along boundaries, and the outcome."""
        return {"hits": self.hits, "leaves": self.leaves, "loops": self.loops,
                "boundary_m": round(self.boundary_m, 4),
                "follow": self.params["follow"], "outcome": self.outcome or None}


@register
class Bug1(BugBase):
    """Bug1: circle the obstacle, leave at its point closest to the goal."""

    name: ClassVar[str] = "bug1"
    summary: ClassVar[str] = ("Bug1 (Lumelsky & Stepanov 1987): circle each obstacle, leave "
                              "at its point closest to the goal")

    def _on_hit(self, obs: Observation) -> None:
        st = obs.state
        self.phase = "circle"
        self.best = (st.x, st.y)
        self.best_s = 0.0
        self.best_d = math.hypot(self._target[0] - st.x, self._target[1] - st.y)
        self.best_anchor: tuple[float, float] | None = None
        self.return_s = 0.0
        self.perimeter = 0.0

    def _while_following(self, obs: Observation, ox: np.ndarray,
                         oy: np.ndarray) -> Command | None:
        st = obs.state
        if self.phase == "circle":
            d = math.hypot(self._target[0] - st.x, self._target[1] - st.y)
            if d < self.best_d:
                self.best, self.best_s, self.best_d = (st.x, st.y), self.s, d
                self.best_anchor = self._anchor
            if self.closed_loop(obs):
                self.perimeter = self.s
                where = [round(self.best[0], 4), round(self.best[1], 4)]
                back = self.best_s > self.perimeter / 2
                self.loops.append({"t": round(obs.t, 6), "perimeter_m": round(self.s, 4),
                                   "closest": where, "closest_s": round(self.best_s, 4),
                                   "way": "back" if back else "on"})
                self.emit("loop", f"bug1 went round the obstacle ({self.s:.2f} m); its point "
                          f"closest to the goal is ({self.best[0]:.2f}, {self.best[1]:.2f}), "
                          f"{min(self.best_s, self.perimeter - self.best_s):.2f} m "
                          + ("back" if back else "on"),
                          where=where, perimeter_m=round(self.s, 4))
                self.phase = "return"
                if back:
                    self.side = -self.side
                self.s_return_start = self.s
                self.return_s = 0.0
            return None
        # return to the closest point
        self.return_s = self.s - self.s_return_start
        near = self.passing("closest", math.hypot(st.x - self.best[0], st.y - self.best[1]),
                            self.best_anchor)
        if near or self.return_s > self.perimeter + 1.0:
            if self._can_leave(obs, ox, oy, self._target):
                self.s = self.s_return_start + self.return_s
                self._leave(obs)
                return None
            return self._unreachable(
                obs, "goal unreachable: the boundary's point closest to the goal leads back "
                "into the obstacle")
        return None


@register
class Bug2(BugBase):
    """Bug2: leave where the m-line is met closer to the goal."""

    name: ClassVar[str] = "bug2"
    summary: ClassVar[str] = ("Bug2 (Lumelsky & Stepanov 1987): follow the boundary until the "
                              "start-goal line is met closer to the goal")

    def _on_hit(self, obs: Observation) -> None:
        st = obs.state
        self.hit_d = math.hypot(self._target[0] - st.x, self._target[1] - st.y)
        self._last: tuple[float, float] | None = None
        self._side_prev = self._mline_side(st.x, st.y)

    def _mline_side(self, x: float, y: float) -> float:
        (sx, sy), (gx, gy) = self._mline
        return (gx - sx) * (y - sy) - (gy - sy) * (x - sx)

    def _mline_point(self, ax: float, ay: float, bx: float,
                     by: float) -> tuple[float, float] | None:
        """Where the step from a to b meets the m-line segment (or comes within 2 cm of it)."""
        (sx, sy), (gx, gy) = self._mline
        ux, uy = gx - sx, gy - sy
        length = math.hypot(ux, uy)
        if length < 1e-9:
            return None
        fa = self._mline_side(ax, ay) / length
        fb = self._mline_side(bx, by) / length
        if fa * fb < 0.0:
            t = fa / (fa - fb)
            cx, cy = ax + t * (bx - ax), ay + t * (by - ay)
        elif abs(fb) <= 0.02:
            cx, cy = bx, by
        else:
            return None
        u = ((cx - sx) * ux + (cy - sy) * uy) / (length * length)
        return (cx, cy) if -1e-9 <= u <= 1.0 + 1e-9 else None

    def _while_following(self, obs: Observation, ox: np.ndarray,
                         oy: np.ndarray) -> Command | None:
        st = obs.state
        prev = self._last if self._last is not None else self.hit_at
        self._last = (st.x, st.y)
        c = self._mline_point(prev[0], prev[1], st.x, st.y)
        if c is not None:
            d = math.hypot(self._target[0] - c[0], self._target[1] - c[1])
            if d < self.hit_d - _PROGRESS and self._can_leave(obs, ox, oy, self._target):
                self._last = None
                self._leave(obs)
                return None
        if self.closed_loop(obs):
            self._last = None
            return self._unreachable(
                obs, "goal unreachable: back at the hit point without meeting the m-line "
                "closer to the goal")
        return None

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        self._last = None
        super().reset(goal, state)
