r"""Velocity obstacles (Fiorini and Shiller 1998) as a controller (``--controller vo``).

Each control period (the shared steps in :mod:`navlab.local.velocity.common`):

1. the preferred velocity ``v_pref`` towards the goal or the global path's
   lookahead point, at the cruise speed;
2. the neighbours: the moving discs of ``Observation.moving`` (their radius grown
   with the time ahead), the static obstacles near the robot as points at rest;
3. the *reachable* velocities, sampled (``speeds`` rings of ``directions``
   velocities, plus ``v_pref`` brought within reach and, if reachable, the stop):

   * holonomic: the disc of velocities within one period's acceleration of the
     present one (``|v - v_now| <= max_accel dt``), inside the speed limit (the
     *reachable velocities* of Fiorini and Shiller);
   * differential drive: every direction (the robot turns to it, step 4 of the
     shared notes) at speeds up to ``min(max_speed, v_now + max_accel dt)``;

4. the *reachable avoidance velocities*: those outside every truncated velocity
   obstacle (:mod:`navlab.local.velocity.geometry`: no contact within the
   horizon, ``time_horizon`` for a moving disc, ``time_horizon_static`` for a
   static point). The one nearest ``v_pref`` is chosen; when none is free, the one of
   least penalty ``penalty / f + |v - v_pref|``, ``f`` the least time to collision as a
   fraction of its horizon (the penalty of van den Berg, Lin and Manocha's RVO
   (2008), with the time normalised by the horizon so that static and moving
   obstacles compare);
5. the command that follows it within the robot's limits, and the safety guard.

Parameters (``controller.params``), besides the shared ones: ``directions`` (int,
velocities per ring), ``speeds`` (int, rings), ``penalty`` (m/s: the speed
difference worth a collision at the horizon).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from navlab.local.base import Observation
from navlab.local.registry import register
from navlab.local.velocity.common import COMMON_DEFAULTS, Neighbours, VelocityController
from navlab.robot.model import State

__all__ = ["VelocityObstacles", "reachable_velocities"]


def reachable_velocities(robot: Any, st: State, dt: float, pref: tuple[float, float],
                         directions: int, speeds: int, cruise: float) -> NDArray[np.float64]:
    """The candidate velocities (world, m/s) of one period (see the module notes, step 3).

    Rows ``(vx, vy)``; the first is ``v_pref`` brought within reach.

    Examples
    --------
    >>> from navlab.robot.model import RobotSpec
    >>> r = RobotSpec(kind="holonomic", max_speed=1.0, max_accel=1.0)
    >>> c = reachable_velocities(r, State(0, 0, 0), 0.1, (1.0, 0.0), 8, 2, 1.0)
    >>> c[0].tolist(), bool(np.all(np.hypot(*c.T) <= 0.1 + 1e-12)), len(c)
    ([0.1, 0.0], True, 18)
    """
    a_dt = robot.max_accel * dt
    top = min(cruise, robot.max_speed)
    ang = 2.0 * math.pi * np.arange(directions) / directions
    frac = np.arange(1, speeds + 1) / speeds
    px, py = float(pref[0]), float(pref[1])
    if robot.holonomic:
        cx, cy = st.vx, st.vy
        rad = (frac[:, None] * a_dt).repeat(directions, 1).ravel()
        a = np.tile(ang, speeds)
        pts = np.column_stack([cx + rad * np.cos(a), cy + rad * np.sin(a)])
        # v_pref brought within reach: towards it from the present velocity
        dx, dy = px - cx, py - cy
        d = math.hypot(dx, dy)
        first = (cx + dx * min(1.0, a_dt / d), cy + dy * min(1.0, a_dt / d)) if d > 0 else (cx, cy)
        extra = [first, (cx, cy)]
        if 0.0 < math.hypot(cx, cy) <= a_dt:
            extra.append((0.0, 0.0))
        pts = np.vstack([np.array(extra), pts])
        s = np.hypot(pts[:, 0], pts[:, 1])
        over = s > top
        pts[over] *= (top / s[over])[:, None]
        return pts
    hi = max(min(top, max(st.v, 0.0) + a_dt), 0.0)
    a = np.tile(st.theta + ang, speeds)
    rad = (frac[:, None] * hi).repeat(directions, 1).ravel()
    pts = np.column_stack([rad * np.cos(a), rad * np.sin(a)])
    sp = math.hypot(px, py)
    k = min(1.0, hi / sp) if sp > 0 else 0.0
    return np.vstack([np.array([(px * k, py * k), (0.0, 0.0)]), pts])


@register
class VelocityObstacles(VelocityController):
    """Velocity obstacles (see the module notes for the steps and the parameters)."""

    name: ClassVar[str] = "vo"
    summary: ClassVar[str] = ("velocity obstacles (Fiorini & Shiller 1998): the free "
                              "reachable velocity nearest the preferred one")
    defaults: ClassVar[dict[str, Any]] = {**COMMON_DEFAULTS, "directions": 32, "speeds": 5,
                                          "penalty": 1.0}

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        #: periods in which every reachable velocity lay inside a velocity obstacle
        self.steps_all_blocked = 0

    def choose(self, obs: Observation, pref: tuple[float, float],
               nb: Neighbours) -> tuple[tuple[float, float], dict[str, Any]]:
        """The free reachable velocity nearest ``pref``, or the least penalised one."""
        p = self.params
        cand = reachable_velocities(self.robot, obs.state, obs.dt, pref, p["directions"],
                                    p["speeds"], self.cruise)
        f = nb.times(cand)
        gap = np.hypot(cand[:, 0] - pref[0], cand[:, 1] - pref[1])
        free = f >= 1.0
        if free.any():
            k = int(np.argmin(np.where(free, gap, np.inf)))
        else:
            self.steps_all_blocked += 1
            k = int(np.argmin(p["penalty"] / np.maximum(f, 1e-9) + gap))
        avoiding = bool(nb.times(np.array([pref]))[0] < 1.0)
        info = {"avoiding": avoiding, "free": bool(free.any()),
                "time_fraction": float(min(f[k], 1e9))}
        return (float(cand[k, 0]), float(cand[k, 1])), info

    def report(self) -> dict[str, Any]:
        """The shared counts and the periods without a free velocity."""
        return {**super().report(), "steps_all_blocked": self.steps_all_blocked}
