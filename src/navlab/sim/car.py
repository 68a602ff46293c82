r"""Cars in the simulator: plan in (x, y, theta), track forward and in reverse, never touch.

A scenario whose ``robot`` has ``kind: car`` (:class:`navlab.robot.car.CarSpec`) is a
:class:`CarScenario`; :func:`drive_car` runs it:

1. **Plan**: Hybrid A* (:mod:`navlab.planners.pose.hybrid_astar`) on the known map from
   the start pose to the goal pose (``goal_heading_deg``), the car's footprint grown by
   ``planner.margin`` and its turning radius by ``turn_margin`` (slack for the tracker),
   in cells; the poses back in metres.
2. **Track**: :class:`navlab.local.car.CarTracker` (``controller.name``: ``pure-pursuit``
   or ``stanley``) segment by segment, stopping at each cusp; the car's speed and
   steering limits apply (:meth:`~navlab.robot.car.CarSpec.limits`) and it moves on the
   kinematic bicycle's exact arc.
3. **Collide**: each period's arc is sampled so that no point of the body moves more
   than a centimetre between samples, and each sample's rectangle is tested against the
   true world's squares (overlap of positive area,
   :func:`navlab.geometry.footprint.poses_collide`) and against the moving discs at
   that instant (their centre nearer than their radius to the rectangle).
4. **Re-plan** from where the car is when it strays more than ``replan_error`` metres
   from its segment; the run ends at the goal (within ``goal_tolerance`` metres and
   ``heading_tolerance_deg``, stopped), at a collision, at the time limit, or when no
   path is found.

What a car does not have yet (the round robots' navigator does): the range sensor and
a known map that learns, people who react, moving-obstacle prediction.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.local.car import CAR_CONTROLLERS, CarTracker
from navlab.robot.car import CarSpec, CarState
from navlab.sim.world import MovingDisc, Shape, World

__all__ = ["CarRun", "CarScenario", "drive_car"]


@dataclass(frozen=True)
class CarScenario:
    """A car's scenario: the map and world, the car, its poses, its planner and tracker."""

    name: str
    description: str
    source: str
    known: GridMap
    add: tuple[Shape, ...]
    remove: tuple[Shape, ...]
    moving: tuple[MovingDisc, ...]
    robot: CarSpec
    start: tuple[float, float]
    heading: float
    goal: tuple[float, float]
    goal_heading: float
    goal_tolerance: float = 0.1
    heading_tolerance: float = math.radians(10.0)
    controller: str = "pure-pursuit"
    margin: float = 0.05
    turn_margin: float = 0.1
    planner_options: dict[str, Any] = field(default_factory=dict)
    dt: float = 0.05
    time_limit: float = 60.0
    replan_error: float = 0.3
    plan_time_limit: float = 10.0
    #: ``path`` (the tracker sets its own speed) or ``trajectory`` (it follows the
    #: plan timed under the car's limits: :mod:`navlab.path.trajectory`)
    follow: str = "path"

    def world(self) -> World:
        """The world this scenario describes."""
        return World(self.known, add=self.add, remove=self.remove, moving=self.moving)

    def with_overrides(self, *, controller: str | None = None,
                       time_limit: float | None = None) -> CarScenario:
        """A copy with the command line's choices."""
        s = self
        if controller is not None:
            if controller not in CAR_CONTROLLERS:
                raise InvalidOption(f"--controller for a car must be one of "
                                    f"{', '.join(CAR_CONTROLLERS)}, got {controller!r}")
            s = replace(s, controller=controller)
        if time_limit is not None:
            s = replace(s, time_limit=float(time_limit))
        return s


@dataclass
class CarRun:
    """One car's run: the outcome, the path driven, the plans, the events."""

    scenario: str
    controller: str
    success: bool
    reason: str
    time_s: float
    collisions: int
    length_m: float
    cusps_driven: int
    replans: int
    plan_ms: list[float]
    final_pose: tuple[float, float, float]
    position_error_m: float
    heading_error_deg: float
    min_clearance_m: float
    events: list[dict[str, Any]]
    trajectory: NDArray[np.float64]      # t, x, y, theta, v, steer
    poses: NDArray[np.float64] | None     # the last plan, metres
    directions: NDArray[np.int8] | None
    footprint: str
    min_turn_radius_m: float
    follow: str = "path"
    trajectory_s: list[float] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "scenario": self.scenario, "robot": "car", "controller": self.controller,
            "success": self.success, "reason": self.reason, "time_s": round(self.time_s, 6),
            "collisions": self.collisions, "length_m": round(self.length_m, 6),
            "cusps_driven": self.cusps_driven, "replans": self.replans,
            "plan_ms": [round(v, 3) for v in self.plan_ms],
            "final_pose": [round(v, 6) for v in self.final_pose],
            "position_error_m": round(self.position_error_m, 6),
            "heading_error_deg": round(self.heading_error_deg, 4),
            "min_clearance_m": None if not math.isfinite(self.min_clearance_m)
            else round(self.min_clearance_m, 6),
            "footprint": self.footprint, "min_turn_radius_m": round(self.min_turn_radius_m, 6),
            "events": self.events,
            "poses_xy": None if self.poses is None else np.round(self.poses, 6).tolist(),
            "directions": None if self.directions is None else self.directions.tolist(),
            "follow": self.follow,
            "trajectory_s": [round(v, 6) for v in self.trajectory_s],
        }


def _plan(scen: CarScenario, world: World, state: CarState) -> tuple[Any, float]:
    """Hybrid A* from the car's pose to the goal pose on the known map.

    The footprint grown by the margin, or not grown where the car is too near something
    for that (it may have drifted there: the plan starts from where it is).
    """
    from navlab.core.errors import StartInvalid

    try:
        return _plan_with(scen, world, state, scen.margin)
    except StartInvalid:
        if scen.margin == 0:
            raise
        return _plan_with(scen, world, state, 0.0)


def _plan_with(scen: CarScenario, world: World, state: CarState,
               margin: float) -> tuple[Any, float]:
    from navlab.core.problem import Problem
    from navlab.planners.pose.hybrid_astar import hybrid_astar

    f = world.frame
    k = 1.0 / f.res
    car = scen.robot
    grown = car.grown(margin)
    sx, sy = f.to_cell((state.x, state.y)).tolist()
    gx, gy = f.to_cell(scen.goal).tolist()
    prob = Problem(scen.known, (round(sx), round(sy)), (round(gx), round(gy)))
    opts = {"kinematics": "car" if car.max_reverse_speed > 0 else "car-forward",
            **scen.planner_options}
    t0 = time.perf_counter()
    from navlab.core.budget import Budget

    r = hybrid_astar(prob, min_turn_radius=car.min_turn_radius * (1 + scen.turn_margin) * k,
                     footprint=grown.scaled(k), start_pose=(sx, sy, state.theta),
                     goal_pose=(gx, gy, scen.goal_heading),
                     budget=Budget(time_limit=scen.plan_time_limit), **opts)
    ms = (time.perf_counter() - t0) * 1e3
    return r, ms


def _contact(world: World, fp_cells: Any, car: CarSpec, a: CarState, v: float, steer: float,
             dt: float, t: float) -> float | None:
    """The first time in ``[0, dt]`` (sampled) the body overlaps anything true, or None."""
    from navlab.geometry.footprint import poses_collide

    f = world.frame
    rho = car.footprint.circumscribed_radius
    w = v * math.tan(steer) / car.wheelbase
    travel = abs(v) * dt + rho * abs(w) * dt
    n = max(1, math.ceil(travel / 0.01))
    ts = np.arange(1, n + 1) * (dt / n)
    states = [car.step(a, v, steer, float(s)) for s in ts]
    xy = f.to_cell(np.array([(s.x, s.y) for s in states]))
    poses = np.column_stack([xy, [s.theta for s in states]])
    hit = poses_collide(world.true.occupancy, np.zeros(world.true.shape), fp_cells, poses,
                        closed=False)
    first = int(np.argmax(hit)) if hit.any() else n
    if world.moving:
        body = car.footprint
        for i in range(min(first, n)):
            c, r = world.moving_state(t + float(ts[i]))
            outline = body.outline((states[i].x, states[i].y, states[i].theta), y_down=False)
            if _polygon_disc_hit(outline, c, r):
                first = i
                break
    return float(ts[first]) if first < n else None


def _polygon_disc_hit(poly: NDArray[np.float64], centres: NDArray[np.float64],
                      radii: NDArray[np.float64]) -> bool:
    """Whether any disc overlaps the convex polygon (its centre inside, or nearer than r)."""
    a = poly
    b = np.roll(poly, -1, axis=0)
    for (cx, cy), r in zip(centres, radii, strict=True):
        ex, ey = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        t = np.clip(((cx - a[:, 0]) * ex + (cy - a[:, 1]) * ey) / (ex * ex + ey * ey), 0, 1)
        d = np.hypot(a[:, 0] + t * ex - cx, a[:, 1] + t * ey - cy).min()
        cross = ex * (cy - a[:, 1]) - ey * (cx - a[:, 0])
        inside = bool(np.all(cross >= 0) or np.all(cross <= 0))
        if inside or d < r:
            return True
    return False


def _clearance(world: World, car: CarSpec, s: CarState) -> float:
    """Distance (m) from the body to the nearest true obstacle square (sampled outline)."""
    outline = car.footprint.outline((s.x, s.y, s.theta), y_down=False)
    pts = np.concatenate([np.linspace(outline[i], outline[(i + 1) % len(outline)], 12,
                                      endpoint=False) for i in range(len(outline))])
    return min(world.clearance(float(x), float(y), 0.0, 2.0) for x, y in pts[::3]) \
        if len(pts) else math.inf


def drive_car(scen: CarScenario, *, progress: Any = None) -> CarRun:
    """Run a car scenario (see the module notes)."""
    car = scen.robot
    world = scen.world()
    fp_cells = car.footprint.scaled(1.0 / world.frame.res)
    f = world.frame
    state = CarState(scen.start[0], scen.start[1], scen.heading)
    events: list[dict[str, Any]] = []
    traj = [(0.0, state.x, state.y, state.theta, 0.0, 0.0)]
    plan_ms: list[float] = []
    t = 0.0
    collisions = 0
    length = 0.0
    min_clear = math.inf
    replans = 0
    reason = ""
    tracker: CarTracker | None = None
    poses_m: NDArray[np.float64] | None = None
    dirs: NDArray[np.int8] | None = None
    cusps_driven = 0
    last_dir = 0.0
    trajectory_s: list[float] = []

    def plan(why: str) -> bool:
        nonlocal tracker, poses_m, dirs, replans
        r, ms = _plan(scen, world, state)
        plan_ms.append(ms)
        if why != "initial":
            replans += 1
            events.append({"t": round(t, 6), "kind": "replan", "note": why, "found": r.found})
        if not r.found:
            return False
        xy = f.to_world(r.poses[:, :2])
        poses_m = np.column_stack([xy, r.poses[:, 2]])
        dirs = np.asarray(r.directions, dtype=np.int8)
        if scen.follow == "trajectory":
            from navlab.path.trajectory import Limits, time_parameterize

            lim = Limits(v_max=min(car.max_speed, car.max_reverse_speed or car.max_speed),
                         a_max=car.max_accel, omega_max=1.0, a_lat_max=0.5)
            traj = time_parameterize(poses_m, lim, directions=dirs)
            sign = np.sign(traj.v)
            nz = np.flatnonzero(sign)
            nxt = np.minimum(np.searchsorted(nz, np.arange(len(sign))), len(nz) - 1)
            tdirs = sign[nz[nxt]].astype(np.int8) if len(nz) else np.ones(len(sign), np.int8)
            tracker = CarTracker(car, np.column_stack([traj.x, traj.y, traj.theta]), tdirs,
                                 scen.controller, times=traj.t + t, speeds=traj.v)
            trajectory_s.append(float(traj.duration_s))
        else:
            tracker = CarTracker(car, poses_m, dirs, scen.controller)
        return True

    if not plan("initial"):
        reason = "no path"
    steps = 0
    while not reason:
        pos_err = math.hypot(scen.goal[0] - state.x, scen.goal[1] - state.y)
        head_err = abs((state.theta - scen.goal_heading + math.pi) % (2 * math.pi) - math.pi)
        if (pos_err <= scen.goal_tolerance and head_err <= scen.heading_tolerance
                and abs(state.v) < 0.05):
            reason = "goal reached"
            break
        if t >= scen.time_limit - 1e-9:
            reason = "time limit"
            break
        assert tracker is not None
        # the path's end, but not within the tolerances: plan the rest again
        if tracker.done and not plan("the path ended off the goal pose"):
            reason = "no path"
            break
        if (tracker.cross_track(state) > scen.replan_error and abs(state.v) < 0.05
                and not plan(f"more than {scen.replan_error:g} m off the path")):
            reason = "no path"
            break
        v_cmd, steer_cmd = tracker.command(state, scen.dt, t)
        v, steer = car.limits(state, v_cmd, steer_cmd, scen.dt)
        hit = _contact(world, fp_cells, car, state, v, steer, scen.dt, t)
        if hit is not None:
            collisions += 1
            new = car.step(state, v, steer, hit)
            events.append({"t": round(t + hit, 6), "kind": "collision",
                           "note": "the body touched an obstacle",
                           "where": [round(new.x, 4), round(new.y, 4)],
                           "speed_m_s": round(abs(v), 6)})
            length += abs(v) * hit
            state = CarState(new.x, new.y, new.theta, 0.0, steer)
            t += hit
            traj.append((t, state.x, state.y, state.theta, 0.0, steer))
            reason = "collision"
            break
        if v != 0.0:
            d = 1.0 if v > 0 else -1.0
            if last_dir and d != last_dir:
                cusps_driven += 1
            last_dir = d
        state = car.step(state, v, steer, scen.dt)
        length += abs(v) * scen.dt
        t = round(t + scen.dt, 9)
        steps += 1
        traj.append((t, state.x, state.y, state.theta, state.v, state.steer))
        if steps % 5 == 0:
            min_clear = min(min_clear, _clearance(world, car, state))
        if progress is not None:
            progress(t, scen.time_limit)
    pos_err = math.hypot(scen.goal[0] - state.x, scen.goal[1] - state.y)
    head_err = abs((state.theta - scen.goal_heading + math.pi) % (2 * math.pi) - math.pi)
    return CarRun(
        scenario=scen.name, controller=scen.controller, success=reason == "goal reached",
        reason=reason, time_s=t, collisions=collisions, length_m=length,
        cusps_driven=cusps_driven, replans=replans, plan_ms=plan_ms,
        final_pose=(state.x, state.y, state.theta), position_error_m=pos_err,
        heading_error_deg=math.degrees(head_err), min_clearance_m=min_clear, events=events,
        trajectory=np.array(traj), poses=poses_m, directions=dirs,
        footprint=car.footprint.spec, min_turn_radius_m=car.min_turn_radius,
        follow=scen.follow, trajectory_s=trajectory_s)
