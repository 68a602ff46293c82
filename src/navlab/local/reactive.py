r"""What the reactive controllers share: the scan as points, free distances, a safe drive.

The reactive controllers (Bug1, Bug2, VFH+, the Nearness Diagram, potential fields)
each decide a *direction* to move in; this module turns a direction into a velocity
command that the robot can follow without hitting what its scan shows:

* :func:`free_distance`: how far a disc of a given radius slides along a straight
  ray before it touches a scan point (exact: the DWA's compiled curve kernel,
  :func:`navlab.local.dwa._kernels.evaluate`);
* :func:`steer`: a heading controller (turn rate proportional to the heading error,
  turning on the spot when the error is large; a holonomic robot moves along the
  direction itself), then :func:`guard`;
* :func:`guard`: the largest speed at or below the wanted one, within one period's
  acceleration, after which the robot can still stop on its curve before the
  nearest scan point (the admissibility of Fox et al., as the DWA asks it); if none
  is, the robot brakes along its current curve, which the previous step found
  admissible.

:class:`LocalGoal` is how these controllers work as the navigator's local layer:
without a global path they head for the goal; with one, for the farthest point of
the path ahead that the robot can drive to in a straight line on its known map
(:meth:`~navlab.local.base.PathCursor.visible_target`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navlab.local.base import Observation, PathCursor
from navlab.local.dwa._kernels import evaluate
from navlab.local.dwa.window import brake
from navlab.robot.model import Command, RobotSpec, State, wrap_angle

__all__ = ["LocalGoal", "free_distance", "guard", "scan_xy", "steer"]

_EMPTY = np.zeros(0)


def scan_xy(obs: Observation) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The scan's returns as contiguous world ``x`` and ``y`` arrays (metres)."""
    p = obs.scan.points()
    return np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1])


def free_distance(ox: NDArray[np.float64], oy: NDArray[np.float64], x: float, y: float,
                  direction: float, radius: float, cap: float) -> float:
    """How far (m) a disc of ``radius`` at ``(x, y)`` slides along ``direction`` (rad).

    Until it touches one of the points ``(ox, oy)``; ``cap`` when nothing is within
    ``cap`` metres. A point the disc already overlaps stops it at once if the motion
    closes in on it, and is ignored otherwise (the robot may always back off).

    Examples
    --------
    >>> pts = np.array([2.0]), np.array([0.0])
    >>> free_distance(*pts, 0.0, 0.0, 0.0, 0.5, 10.0)
    1.5
    >>> free_distance(*pts, 0.0, 0.0, math.pi, 0.5, 10.0)
    10.0
    """
    row = np.array([[math.cos(direction), math.sin(direction), 0.0]])
    d = float(evaluate(row, True, x, y, 0.0, cap, ox, oy, radius, cap, x, y)[0, 0])
    return min(d, cap)


def guard(robot: RobotSpec, st: State, v: float, omega: float, dt: float,
          ox: NDArray[np.float64], oy: NDArray[np.float64], clearance: float,
          vx: float = 0.0, vy: float = 0.0) -> Command:
    """The wanted velocity, slowed until the robot can stop before the scanned obstacles.

    A differential drive keeps the turn rate ``omega`` (clamped to what one period
    reaches) and takes the largest speed of six between the wanted one and the
    slowest reachable one that is admissible; a holonomic robot scales its wanted
    velocity ``(vx, vy)`` down the same way. Admissible: hold it for ``dt``, then
    brake at the limits along the same curve, and stay ``clearance`` metres (centre
    to point) from every point. If no speed is admissible the robot brakes along
    its current curve.
    """
    a_dt = robot.max_accel * dt
    if robot.holonomic:
        want = np.array([vx, vy])
        cur = np.array([st.vx, st.vy])
        rows = []
        for k in (1.0, 0.8, 0.6, 0.4, 0.2, 0.0):
            d = want * k - cur
            n = float(np.hypot(*d))
            w = cur + (d * (a_dt / n) if n > a_dt else d)
            s = float(np.hypot(*w))
            if s > robot.max_speed:
                w = w * (robot.max_speed / s)
            rows.append((w[0], w[1], 0.0))
        cands = np.array(rows)
        ev = evaluate(cands, True, st.x, st.y, st.theta, 1.0, ox, oy, clearance,
                      robot.max_speed * dt + robot.max_speed ** 2 / robot.max_accel + 0.2,
                      st.x, st.y)
        for c, row in zip(cands, ev, strict=True):
            sp = math.hypot(c[0], c[1])
            if sp == 0.0 or sp * dt + robot.stopping_distance(sp, 0.0) <= row[0]:
                return Command(v=sp, omega=omega, vx=float(c[0]), vy=float(c[1]))
        s = math.hypot(st.vx, st.vy)
        k = max(0.0, 1.0 - a_dt / s) if s > 0 else 0.0
        return Command(v=s * k, omega=omega, vx=st.vx * k, vy=st.vy * k)
    w_lo = max(-robot.max_omega, st.omega - robot.max_alpha * dt)
    w_hi = min(robot.max_omega, st.omega + robot.max_alpha * dt)
    w = min(max(omega, w_lo), w_hi)
    v_lo = max(robot.min_speed, st.v - a_dt)
    v_hi = min(robot.max_speed, st.v + a_dt)
    v_top = min(max(v, v_lo), v_hi)
    v_bot = max(v_lo, min(0.0, v_top))
    vs = np.linspace(v_top, v_bot, 6)
    cands = np.column_stack([vs, np.full(6, w), np.zeros(6)])
    ev = evaluate(cands, False, st.x, st.y, st.theta, 1.0, ox, oy, clearance,
                  robot.max_speed * dt + robot.max_speed ** 2 / robot.max_accel + 0.2,
                  st.x, st.y)
    for k in range(6):
        sp = abs(vs[k])
        if sp == 0.0 or sp * dt + robot.stopping_distance(sp, w) <= ev[k, 0]:
            return Command(v=float(vs[k]), omega=float(w))
    bv, bw = brake(robot, st, dt)
    return Command(v=bv, omega=bw)


def steer(robot: RobotSpec, st: State, heading: float, speed: float, dt: float,
          ox: NDArray[np.float64], oy: NDArray[np.float64], clearance: float, *,
          gain: float = 2.5, turn_on_spot_deg: float = 50.0) -> Command:
    """A safe command to move along ``heading`` (world, rad) at up to ``speed`` m/s.

    Differential drive: ``omega = gain * error`` (within the limit), speed
    ``speed * cos(error)``, none while the error exceeds ``turn_on_spot_deg``.
    Holonomic: the velocity along ``heading``, turning to face it. Then
    :func:`guard`.
    """
    err = wrap_angle(heading - st.theta)
    omega = max(-robot.max_omega, min(robot.max_omega, gain * err))
    if robot.holonomic:
        s = max(speed, 0.0)
        return guard(robot, st, s, omega, dt, ox, oy, clearance,
                     s * math.cos(heading), s * math.sin(heading))
    v = 0.0 if abs(err) > math.radians(turn_on_spot_deg) else max(speed, 0.0) * math.cos(err)
    return guard(robot, st, v, omega, dt, ox, oy, clearance)


class LocalGoal:
    """Where a reactive controller heads: the goal, or a point of the global path.

    Parameters
    ----------
    lookahead : float
        Metres along the global path (when there is one) beyond the robot's progress.
    clearance : float
        The radius (m) kept from the known map's obstacles on the straight line to
        the target.
    """

    def __init__(self, lookahead: float, clearance: float) -> None:
        self.lookahead = float(lookahead)
        self.clearance = float(clearance)
        self.cursor: PathCursor | None = None
        self.version = -1

    def reset(self) -> None:
        """Forget the path."""
        self.cursor = None
        self.version = -1

    def changed(self, obs: Observation) -> bool:
        """Whether the global path is new since the last call of :meth:`target`."""
        return obs.path is not None and obs.path_version != self.version

    def target(self, obs: Observation, goal: tuple[float, float]) -> tuple[float, float]:
        """The point to head for now (metres)."""
        if obs.path is None or len(obs.path) == 0:
            return goal
        if obs.path_version != self.version or self.cursor is None:
            self.cursor = PathCursor(obs.path)
            self.version = obs.path_version
        xy = (obs.state.x, obs.state.y)
        self.cursor.update(xy)
        t = self.cursor.visible_target(xy, self.lookahead, obs.known, self.clearance)
        return float(t[0]), float(t[1])

    def ahead(self, distance: float) -> tuple[float, float] | None:
        """The path point ``distance`` metres beyond the progress (``None`` without a path)."""
        if self.cursor is None:
            return None
        p = self.cursor.lookahead(distance)
        return float(p[0]), float(p[1])
