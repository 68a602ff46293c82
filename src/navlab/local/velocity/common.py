r"""What the velocity-obstacle controllers share: neighbours, preference, kinematics, safety.

:class:`VelocityController` runs one control period in five steps; ``vo`` and
``orca`` differ only in the third (:meth:`VelocityController.choose`):

1. **Preferred velocity** ``v_pref``: towards the target at the cruise speed
   (``speed``, or the robot's largest), no faster than the robot can stop at the
   goal from (``sqrt(2 a d)``, ``d`` the distance to the goal). The target is the goal,
   or with a global path the farthest point of it within ``lookahead`` metres that
   the robot can drive to in a straight line on its known map
   (:class:`~navlab.local.reactive.LocalGoal`).
2. **Neighbours** (:func:`neighbours`), each a disc ``(p, v_j, R, g, tau)``
   relative to the robot (:mod:`~navlab.local.velocity.geometry`):

   * the moving obstacles of ``Observation.moving``, carried to the observation's
     time: ``R`` = their radius + the robot's + ``safety_margin``, growing at their
     ``growth`` times ``min(1, growth_time / time_horizon)`` (the growth of the first
     ``growth_time`` seconds, default 1, spread over the horizon), horizon
     ``time_horizon``; those that cannot come within reach in
     that time, even at the robot's top speed, are left out;
   * the static obstacles within ``max speed * time_horizon_static + R`` of the
     robot: with ``static: map`` the nearest point of each blocked cell of the known
     map on the boundary of its obstacle (a cell off the map counts as blocked: the
     map's edge is a wall), with ``static: scan`` the scan's returns; points of
     radius 0 (``R`` = the robot's radius + ``safety_margin``), at rest, horizon
     ``time_horizon_static``. Points within a cell and a half (plus 5 cm) of a
     moving obstacle are its own returns (the known map marks them too) and are
     left to its disc. The short static horizon keeps far walls from blocking
     every velocity: a wall matters only when the robot could reach it within it.

3. **The velocity** ``v*`` (holonomic, world frame): ``vo`` or ``orca``.
4. **The command**: a holonomic robot takes ``v*`` within one period's
   acceleration (the nearest reachable velocity on the way to it, as
   :func:`~navlab.robot.model.apply_limits` does) and turns to face it. A
   differential drive cannot take an arbitrary ``v*``; it follows it as the
   differential-drive variants of ORCA do (Snape et al. 2010; Alonso-Mora et al.
   2010): with ``e`` the heading error to ``v*``::

       v = |v*| cos(e)  (0 when |e| >= 90 degrees),   omega = turn_gain * e,

   both clipped to the robot's limits and to the dynamic window (one period's
   acceleration). The robot then drives along its heading, not along ``v*``: the
   speed is lowered (six speeds from ``v`` to the window's least) to the largest whose
   straight motion along the period's chord direction ``theta + omega dt / 2`` lies
   outside every velocity obstacle, or, when none does, the one whose collision
   comes latest.
5. **Safety guard** (``guard``, default on): :func:`navlab.local.reactive.guard`
   against the scan's returns other than the moving obstacles' own: the speed is
   lowered, or the robot brakes along its curve, so that it can always stop before
   what its scan shows. The velocity obstacles assume constant velocities; the guard
   is what keeps a robot whose acceleration cannot follow them off the walls.

Parameters common to both (``controller.params``): ``time_horizon`` (s, moving
obstacles), ``time_horizon_static`` (s), ``safety_margin`` (m), ``speed`` (m/s, 0: the
robot's), ``lookahead`` (m), ``static`` (``map`` or ``scan``), ``turn_gain`` (1/s),
``guard``.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.local.base import Controller, Observation
from navlab.local.reactive import LocalGoal, guard
from navlab.local.velocity.geometry import clear_of, times_to_collision
from navlab.perception.known_map import KnownMap
from navlab.perception.prediction import Moving
from navlab.robot.model import Command, RobotSpec, State, wrap_angle

__all__ = ["COMMON_DEFAULTS", "Neighbours", "VelocityController", "follow", "map_points",
           "neighbours", "preferred_velocity"]

#: The parameters both controllers take, with their defaults.
COMMON_DEFAULTS: dict[str, Any] = {
    "time_horizon": 3.0,
    "time_horizon_static": 1.0,
    "growth_time": 1.0,
    "safety_margin": 0.05,
    "speed": 0.0,
    "lookahead": 1.0,
    "static": "map",
    "turn_gain": 2.5,
    "guard": True,
}
COMMON_CHOICES: dict[str, tuple[str, ...]] = {"static": ("map", "scan")}


class Neighbours(NamedTuple):
    """The discs a velocity is checked against, relative to the robot.

    The static ones come first (``ORCA`` keeps their half-planes hard).

    Attributes
    ----------
    rel : ndarray, shape (n, 2)
        Centres minus the robot's centre, metres.
    vel : ndarray, shape (n, 2)
        Velocities, m/s (0 for the static ones).
    radius : ndarray, shape (n,)
        Combined radii (the obstacle's, the robot's and the margin), metres.
    growth : ndarray, shape (n,)
        m/s: the radius ``t`` seconds ahead is ``radius + growth t``.
    horizon : ndarray, shape (n,)
        Time horizons, seconds.
    n_static : int
        How many of the first rows are static points.
    """

    rel: NDArray[np.float64]
    vel: NDArray[np.float64]
    radius: NDArray[np.float64]
    growth: NDArray[np.float64]
    horizon: NDArray[np.float64]
    n_static: int

    def __len__(self) -> int:
        return int(self.rel.shape[0])

    @property
    def n_moving(self) -> int:
        """How many moving discs."""
        return len(self) - self.n_static

    def times(self, cand: NDArray[np.float64]) -> NDArray[np.float64]:
        """Each candidate velocity's least time to collision / horizon (``>= 1``: free)."""
        c = np.ascontiguousarray(np.asarray(cand, np.float64).reshape(-1, 2))
        if len(self) == 0:
            return np.full(len(c), math.inf)
        return np.asarray(times_to_collision(c, self.rel, self.vel, self.radius, self.growth,
                                             self.horizon))


def map_points(known: KnownMap, x: float, y: float, reach: float) -> NDArray[np.float64]:
    """The nearest point to ``(x, y)`` of each boundary cell of the known map within ``reach``.

    A boundary cell is a blocked cell with a free 4-neighbour (a disc coming from free
    space meets the obstacles there first); cells off the map count as blocked.

    Parameters
    ----------
    known : KnownMap
    x, y : float
        Metres.
    reach : float
        Metres.

    Returns
    -------
    ndarray of float64, shape (k, 2)
        World points, metres.

    Examples
    --------
    >>> from navlab.core.grid import GridMap
    >>> occ = np.zeros((10, 10), bool); occ[4, 7] = True      # the cell x 0.7-0.8, y 0.5-0.6
    >>> km = KnownMap(GridMap.from_occupancy(occ, resolution=0.1))
    >>> map_points(km, 0.5, 0.55, 0.4).round(6).tolist()
    [[0.7, 0.55]]
    """
    f = known.frame
    res, h, w = f.res, f.height, f.width
    # columns i and rows j (row 0 at the top) of the window, one cell of padding
    i0 = math.floor((x - reach - f.ox) / res) - 1
    i1 = math.floor((x + reach - f.ox) / res) + 1
    jb = math.floor((y - reach - f.oy) / res) - 1      # bottom row, counted from below
    jt = math.floor((y + reach - f.oy) / res) + 1
    i0, i1 = max(i0, -2), min(i1, w + 1)
    jb, jt = max(jb, -2), min(jt, h + 1)
    if i0 > i1 or jb > jt:
        return np.zeros((0, 2))
    # the window, rows from below (b = 0 .. jt - jb), off-map cells blocked
    win = np.ones((jt - jb + 1, i1 - i0 + 1), dtype=bool)
    ci0, ci1 = max(i0, 0), min(i1, w - 1)
    cb0, cb1 = max(jb, 0), min(jt, h - 1)
    if ci0 <= ci1 and cb0 <= cb1:
        r0, r1 = h - 1 - cb1, h - 1 - cb0          # top-down rows of the map
        block = known.static[r0:r1 + 1, ci0:ci1 + 1] | known.observed[r0:r1 + 1, ci0:ci1 + 1]
        win[cb0 - jb:cb1 - jb + 1, ci0 - i0:ci1 - i0 + 1] = block[::-1]
    inner = win[1:-1, 1:-1]
    boundary = inner & ~(win[:-2, 1:-1] & win[2:, 1:-1] & win[1:-1, :-2] & win[1:-1, 2:])
    bb, ii = np.nonzero(boundary)
    if len(bb) == 0:
        return np.zeros((0, 2))
    cx0 = f.ox + (ii + i0 + 1) * res
    cy0 = f.oy + (bb + jb + 1) * res
    px = np.clip(x, cx0, cx0 + res)
    py = np.clip(y, cy0, cy0 + res)
    keep = np.hypot(px - x, py - y) <= reach
    return np.column_stack([px[keep], py[keep]])


def _moving_now(moving: Moving, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Centres and radii of the moving obstacles at ``t`` (their prediction carried on)."""
    return moving.at(max(float(t) - moving.t, 0.0))


def _not_moving(points: NDArray[np.float64], xy: NDArray[np.float64], rad: NDArray[np.float64],
                slack: float) -> NDArray[np.float64]:
    """The points farther than ``rad + slack`` from every moving centre."""
    if len(points) == 0 or len(xy) == 0:
        return points
    return points[clear_of(np.ascontiguousarray(points, np.float64),
                           np.ascontiguousarray(xy, np.float64),
                           np.ascontiguousarray(rad, np.float64), float(slack))]


def neighbours(obs: Observation, robot: RobotSpec, params: dict[str, Any]) -> Neighbours:
    """The moving and static discs near the robot (see the module notes, step 2)."""
    st = obs.state
    margin = params["safety_margin"]
    r_self = robot.radius + margin
    vmax = params["speed"] or robot.max_speed
    tau, tau_s = params["time_horizon"], params["time_horizon_static"]
    mv = obs.moving
    if len(mv):
        xy, rad = _moving_now(mv, obs.t)
        rel_m = xy - (st.x, st.y)
        vel_m = np.asarray(mv.v, np.float64).reshape(-1, 2)
        big = rad + r_self
        speed = np.hypot(vel_m[:, 0], vel_m[:, 1])
        near = (np.hypot(rel_m[:, 0], rel_m[:, 1]) - big - mv.growth * tau
                <= (vmax + speed) * tau)
        rel_m, vel_m, big, g_m = rel_m[near], vel_m[near], big[near], mv.growth[near]
        # the prediction's growth, spread over the horizon as if it stopped after
        # growth_time seconds: at the full growth for the whole horizon (0.3 m/s from a
        # tracked person, 0.9 m in 3 s) a person fills a 2 m corridor and every forward
        # velocity is blocked
        g_m = g_m * min(1.0, params["growth_time"] / tau)
    else:
        xy, rad = np.zeros((0, 2)), np.zeros(0)
        rel_m, vel_m, big, g_m = np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), np.zeros(0)
    reach = vmax * tau_s + r_self
    res = obs.known.frame.res
    if params["static"] == "map":
        pts = map_points(obs.known, st.x, st.y, reach)
    else:
        pts = obs.scan.points()
        pts = pts[np.hypot(pts[:, 0] - st.x, pts[:, 1] - st.y) <= reach]
    pts = _not_moving(pts, xy, rad, 1.5 * res + 0.05)
    k = len(pts)
    return Neighbours(
        rel=np.ascontiguousarray(np.vstack([pts - (st.x, st.y), rel_m])),
        vel=np.ascontiguousarray(np.vstack([np.zeros((k, 2)), vel_m])),
        radius=np.concatenate([np.full(k, r_self), big]),
        growth=np.ascontiguousarray(np.concatenate([np.zeros(k), g_m]), np.float64),
        horizon=np.concatenate([np.full(k, tau_s), np.full(len(big), tau)]),
        n_static=k)


def preferred_velocity(st: State, target: tuple[float, float], goal: tuple[float, float],
                       speed: float, max_accel: float) -> tuple[float, float]:
    """Towards ``target`` at ``speed``, no faster than a stop at ``goal`` allows (m/s).

    Examples
    --------
    >>> preferred_velocity(State(0, 0, 0), (3.0, 4.0), (30.0, 40.0), 0.5, 1.0)
    (0.3, 0.4)
    >>> preferred_velocity(State(0, 0, 0), (0.02, 0.0), (0.02, 0.0), 0.5, 1.0)
    (0.2, 0.0)
    """
    dx, dy = target[0] - st.x, target[1] - st.y
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return 0.0, 0.0
    s = min(speed, math.sqrt(2.0 * max_accel * math.hypot(goal[0] - st.x, goal[1] - st.y)))
    return dx / d * s, dy / d * s


def follow(robot: RobotSpec, st: State, v: tuple[float, float], dt: float, turn_gain: float,
           face: tuple[float, float] | None = None) -> Command:
    """The command that follows the holonomic velocity ``v`` within the robot's limits.

    Holonomic: the nearest velocity to ``v`` within the speed limit and one period's
    acceleration, turning to face it. Differential drive: ``|v| cos(e)`` (0 beyond
    90 degrees) and ``turn_gain e``, ``e`` the heading error, clipped to the limits
    and the dynamic window. ``face`` is the direction to turn to when ``v`` is 0
    (none: do not turn).

    Examples
    --------
    >>> r = RobotSpec(max_speed=1.0, max_accel=1.0, max_omega=1.0, max_alpha=10.0)
    >>> c = follow(r, State(0, 0, 0, v=0.5), (0.0, 1.0), 0.1, 2.0)   # 90 degrees off
    >>> round(c.v, 9), round(c.omega, 9)
    (0.4, 1.0)
    """
    speed = math.hypot(v[0], v[1])
    if speed > 1e-9:
        err = wrap_angle(math.atan2(v[1], v[0]) - st.theta)
    elif face is not None and math.hypot(face[0], face[1]) > 1e-9:
        err = wrap_angle(math.atan2(face[1], face[0]) - st.theta)
    else:
        err = 0.0
    w_lo = max(-robot.max_omega, st.omega - robot.max_alpha * dt)
    w_hi = min(robot.max_omega, st.omega + robot.max_alpha * dt)
    omega = min(max(turn_gain * err, -robot.max_omega, w_lo), robot.max_omega, w_hi)
    a_dt = robot.max_accel * dt
    if robot.holonomic:
        vx, vy = v
        if speed > robot.max_speed:
            vx, vy = vx * robot.max_speed / speed, vy * robot.max_speed / speed
        dx, dy = vx - st.vx, vy - st.vy
        dv = math.hypot(dx, dy)
        if dv > a_dt:
            vx, vy = st.vx + dx * a_dt / dv, st.vy + dy * a_dt / dv
        return Command(v=math.hypot(vx, vy), omega=omega, vx=vx, vy=vy)
    fwd = speed * math.cos(err) if abs(err) < 0.5 * math.pi else 0.0
    lo = max(robot.min_speed, st.v - a_dt)
    hi = min(robot.max_speed, st.v + a_dt)
    return Command(v=min(max(fwd, lo), max(hi, lo)), omega=omega)


class VelocityController(Controller):
    """The shared control period of ``vo`` and ``orca`` (see the module notes).

    Subclasses implement :meth:`choose` and add their parameters to
    :data:`COMMON_DEFAULTS`.
    """

    defaults: ClassVar[dict[str, Any]] = dict(COMMON_DEFAULTS)
    choices: ClassVar[dict[str, tuple[str, ...]]] = dict(COMMON_CHOICES)
    #: it checks its commands against the predicted moving obstacles itself
    plans_in_time: ClassVar[bool] = True

    def __init__(self, robot: RobotSpec, params: dict[str, Any] | None = None) -> None:
        super().__init__(robot, params)
        for key in ("time_horizon", "time_horizon_static"):
            if self.params[key] <= 0:
                raise InvalidOption(f"controller.params.{key} must be a number > 0, "
                                    f"got {self.params[key]!r}")
        if not self.params["growth_time"] >= 0:
            raise InvalidOption("controller.params.growth_time must be a number >= 0, "
                                f"got {self.params['growth_time']!r}")
        self.reset((0.0, 0.0), State(0.0, 0.0, 0.0))

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        p = self.params
        self._local = LocalGoal(p["lookahead"], self.robot.radius + p["safety_margin"])
        #: periods with a moving obstacle near enough to matter, in which the preferred
        #: velocity was not safe, and in which the guard lowered the speed
        self.steps_near_moving = 0
        self.steps_avoiding = 0
        self.steps_guarded = 0

    @property
    def cruise(self) -> float:
        """The cruise speed, m/s."""
        return float(self.params["speed"] or self.robot.max_speed)

    def choose(self, obs: Observation, pref: tuple[float, float],
               nb: Neighbours) -> tuple[tuple[float, float], dict[str, Any]]:  # pragma: no cover
        """The holonomic velocity for this period and what to record of the choice."""
        raise NotImplementedError

    def step(self, obs: Observation) -> Command:
        """One control period."""
        p = self.params
        robot, st, dt = self.robot, obs.state, obs.dt
        target = self._local.target(obs, self.goal)
        pref = preferred_velocity(st, target, self.goal, self.cruise, robot.max_accel)
        nb = neighbours(obs, robot, p)
        if nb.n_moving:
            self.steps_near_moving += 1
        v, info = self.choose(obs, pref, nb)
        if info.get("avoiding"):
            self.steps_avoiding += 1
        cmd = follow(robot, st, v, dt, p["turn_gain"], face=pref)
        if not robot.holonomic and len(nb):
            cmd = self._slow_down(st, cmd, dt, nb)
        if p["guard"]:
            pts = obs.scan.points()
            mv = obs.moving
            if len(mv) and len(pts):
                xy, rad = _moving_now(mv, obs.t)
                pts = _not_moving(pts, xy, rad, 0.1)
            ox, oy = np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1])
            clearance = robot.radius + 0.5 * p["safety_margin"]
            safe = guard(robot, st, cmd.v, cmd.omega, dt, ox, oy, clearance, cmd.vx, cmd.vy)
            before = math.hypot(cmd.vx, cmd.vy) if robot.holonomic else abs(cmd.v)
            after = math.hypot(safe.vx, safe.vy) if robot.holonomic else abs(safe.v)
            if after < before - 1e-9:
                self.steps_guarded += 1
            cmd = safe
        if self.record:
            self.last_debug = {"velocity": {"preferred": pref, "chosen": v,
                                            "neighbours": len(nb), "moving": nb.n_moving,
                                            **info}}
        return cmd

    def _slow_down(self, st: State, cmd: Command, dt: float, nb: Neighbours) -> Command:
        """A differential drive's speed lowered until its straight motion is free (step 4)."""
        robot = self.robot
        lo = max(robot.min_speed, st.v - robot.max_accel * dt)
        if cmd.v <= lo:
            return cmd
        speeds = np.linspace(cmd.v, lo, 6)
        ang = st.theta + 0.5 * cmd.omega * dt
        cand = np.column_stack([speeds * math.cos(ang), speeds * math.sin(ang)])
        f = nb.times(cand)
        free = np.flatnonzero(f >= 1.0)
        k = int(free[0]) if len(free) else int(np.argmax(f))
        return Command(v=float(speeds[k]), omega=cmd.omega)

    def report(self) -> dict[str, Any]:
        """The periods near moving obstacles, spent avoiding, and slowed by the guard."""
        return {"steps_near_moving": self.steps_near_moving,
                "steps_avoiding": self.steps_avoiding,
                "steps_guarded": self.steps_guarded}
