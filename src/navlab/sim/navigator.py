r"""The two-layer navigator: a global plan on the known map, a local controller, re-planning.

One run (:func:`simulate`, or :class:`Navigation` a period at a time) is a pure function
of its scenario and seed:

1. **Sense**: the range scan (and bumper) at the robot's pose; the scan is written
   into the robot's known map (:class:`~navlab.perception.known_map.KnownMap`).
2. **Plan** (when the scenario has a planner): on the known map with its obstacles
   grown by the robot's radius plus ``planner.margin`` (:mod:`navlab.cspace`), with
   any registered planner and objective, from the robot's cell (or the nearest free
   one) to the goal's; the path's waypoints are thinned to those with line of sight
   (:func:`navlab.path.simplify.shortcut`). It re-plans when a changed map blocks the
   path still ahead, when the controller reports ``blocked``, and when the robot makes
   no progress for ``sim.stuck_time``.
3. **Control**: the controller gets an :class:`~navlab.local.base.Observation` and
   answers a velocity; the robot takes the nearest one its limits allow.
4. **Move**: the exact arc or line for one period, checked for collisions along the
   whole motion (:meth:`~navlab.sim.world.World.first_contact`).

It stops when the goal is within ``goal_tolerance`` (``goal reached``), at a collision
(``collision``, unless ``sim.on_collision: continue``), at ``sim.time_limit``
(``time limit``), when no path exists for two seconds on end (``no path``; but when
there would be one without what the robot tracks, something that moves or a track
standing in the way, it waits instead, with a ``wait`` event: for as long as it takes
when the blocker moves, up to 20 s when it stands), when the
robot makes no progress (``stuck``: three times with a planner, which re-plans in
between; without a planner, a controller that judges its own progress, as the Bugs
do when they go round an obstacle away from the goal, is stuck only when it stops
moving; but no progress while a predicted moving obstacle was within 1 m of the robot's
disc most of the time is waiting for people, a ``wait`` event, not stuck) or when the
controller says the goal cannot be reached (``goal unreachable``).

A scenario with ``robots:`` runs them all in one world, each with a stack of its own,
in lockstep (:class:`Fleet`).
"""

from __future__ import annotations

import contextlib
import math
import statistics
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.local.base import Controller, Observation, PathCursor
from navlab.perception.known_map import KnownMap
from navlab.perception.pipeline import Perception
from navlab.perception.prediction import Moving
from navlab.planners.timing import Stopwatch, one_time
from navlab.robot.model import Command, State, apply_limits, integrate, motion
from navlab.robot.scan import Scan
from navlab.sim.agents import RobotDisc
from navlab.sim.scenario import REPLANNERS, Scenario
from navlab.sim.world import World

__all__ = ["REASONS", "REPLANNERS", "Fleet", "GlobalPlanner", "Navigation", "PlanRecord",
           "SimRun", "robot_summary", "simulate"]

#: Why a run stopped.
REASONS = ("goal reached", "collision", "time limit", "no path", "stuck", "goal unreachable")
# REPLANNERS (how the navigator re-plans) is defined with the scenario's fields in
# navlab.sim.scenario, which validates the ``planner.replanner`` field.

_NO_PATH_PATIENCE = 2.0   # seconds without any path before the run gives up
_NO_PATH_RETRY = 0.5      # seconds between attempts while there is none
_WAIT_STANDING = 20.0     # seconds to wait for a tracked thing standing in the way to go
_REPLAN_PAUSE = 1.0       # seconds between re-plans asked for by the controller
_MAX_STUCK = 3            # stuck events (each followed by a re-plan) before giving up
_CROWDED = 1.0            # metres: a predicted mover this near makes no progress waiting


def _num(v: float) -> float | None:
    """A JSON number: rounded to 6 places, ``None`` for an infinity or NaN."""
    return round(float(v), 6) if math.isfinite(v) else None


@dataclass(frozen=True)
class PlanRecord:
    """One global plan of a run.

    ``time_ms`` is the planner's own work (the known map's tables included: they are
    built again whenever the map changes); ``setup_ms`` the one-time work the plan paid
    for (kernels compiled or loaded, the family's warm-up: :mod:`navlab.planners.timing`).
    """

    t: float
    reason: str
    found: bool
    path_xy: NDArray[np.float64]
    time_ms: float
    expanded: int
    note: str = ""
    setup_ms: float = 0.0


class GlobalPlanner:
    """The global layer: plans on the robot's known map, in C-space.

    Parameters
    ----------
    name : str
        A registered planner.
    options : mapping
        Its options (and the move model's).
    objective : str
        ``shortest``, ``balanced`` or ``safest`` (:func:`navlab.cspace.plan_in_space`).
    radius : float
        Metres: the robot's radius plus the planning margin.
    """

    def __init__(self, name: str, options: dict[str, Any], objective: str,
                 radius: float, replanner: str = "scratch") -> None:
        if replanner not in REPLANNERS:
            raise InvalidOption(f"replanner must be one of {', '.join(REPLANNERS)}, "
                                f"got {replanner!r}")
        if replanner != "scratch" and objective == "safest":
            raise InvalidOption(
                "the safest objective finds its bottleneck anew on every map; re-plan it "
                "from scratch (replanner scratch), or use shortest or balanced")
        self.name = name
        self.options = dict(options)
        self.objective = objective
        self.radius = float(radius)
        self.replanner = replanner
        self._space: Any = None
        self._version = -1
        self._rp: Any = None
        self._rp_goal: tuple[int, int] | None = None
        #: the one-time work (ms) of the last :meth:`plan`, kept out of its time
        self.last_setup_ms = 0.0
        #: ``sipp``: the moving discs' known trajectories and the time of the next plan
        self.moving: tuple[Any, ...] = ()
        self.now = 0.0

    def space(self, known: KnownMap) -> Any:
        """The C-space of the known map as it is now (rebuilt when it changed)."""
        if self._space is None or self._version != known.version:
            from navlab.cspace import CSpace

            # the simulated world ends at the map edge (a wall): so does the C-space
            self._space = CSpace(known.grid, self.radius, edge_is_wall=True)
            self._version = known.version
        return self._space

    def _free_cell_near(self, space: Any, cell: tuple[int, int], xy: tuple[float, float],
                        frame: Any, within: float) -> tuple[int, int] | None:
        free = space.free
        h, w = free.shape
        if 0 <= cell[0] < w and 0 <= cell[1] < h and free[cell[1], cell[0]]:
            return cell
        k = math.ceil(within / frame.res)
        i0, i1 = max(cell[0] - k, 0), min(cell[0] + k, w - 1)
        j0, j1 = max(cell[1] - k, 0), min(cell[1] + k, h - 1)
        if i1 < i0 or j1 < j0:
            return None
        js, is_ = np.nonzero(free[j0:j1 + 1, i0:i1 + 1])
        if len(is_) == 0:
            return None
        pts = frame.to_world(np.column_stack([is_ + i0, js + j0]).astype(np.float64))
        best = int(np.argmin(np.hypot(pts[:, 0] - xy[0], pts[:, 1] - xy[1])))
        return int(is_[best] + i0), int(js[best] + j0)

    def plan(self, known: KnownMap, start_xy: tuple[float, float],
             goal_xy: tuple[float, float]) -> tuple[bool, NDArray[np.float64], float, int, str]:
        """``(found, path_xy, time_ms, expanded, note)`` from ``start_xy`` to ``goal_xy``.

        ``time_ms`` is the planner's own work, the tables of the known map as it is now
        (its search graph) included: the map changes, so they are built again for
        every plan. The one-time work it paid for (kernels compiled or loaded, the
        planner family's warm-up) is :attr:`last_setup_ms`.
        """
        from navlab.path.simplify import shortcut
        from navlab.planners.objectives import plan_in_space

        self.last_setup_ms = 0.0
        f = known.frame
        space = self.space(known)
        s = self._free_cell_near(space, f.cell_of(*start_xy), start_xy, f, 2 * self.radius + f.res)
        if s is None:
            return False, np.zeros((0, 2)), 0.0, 0, "the robot is boxed in on its known map"
        g = f.cell_of(*goal_xy)
        if not (0 <= g[0] < f.width and 0 <= g[1] < f.height) or not space.free[g[1], g[0]]:
            return (False, np.zeros((0, 2)), 0.0, 0,
                    "the goal is inside an obstacle (grown by the robot's radius) of the known map")
        t0 = Stopwatch()
        if self.name == "sipp":
            return self._sipp(space, s, g, t0)
        if self.replanner != "scratch":
            result = self._incremental(space, s, g)
            ms = t0.elapsed_ms(tables=True)
            self.last_setup_ms = t0.kernel_ms()
            if not result.found:
                note = result.notes[-1] if result.notes else "no path on the known map"
                return False, np.zeros((0, 2)), ms, int(result.expanded), note
            cells = result.path.astype(np.float64)
            expanded = int(result.expanded)
        else:
            rp = plan_in_space(space, s, g, objective=self.objective, algorithm=self.name,
                               **self.options)
            ms = t0.elapsed_ms(tables=True)
            self.last_setup_ms = t0.kernel_ms()
            if not rp.found:
                return (False, np.zeros((0, 2)), ms, int(rp.result.expanded),
                        rp.reason or "no path")
            cells = rp.result.path.astype(np.float64)
            expanded = int(rp.result.expanded)
        with contextlib.suppress(InvalidOption):  # a planner that cuts corners: keep its cells
            cells = shortcut(cells, space.inflated)
        return True, f.to_world(cells), ms, expanded, ""

    def _sipp(self, space: Any, start: tuple[int, int], goal: tuple[int, int], t0: Stopwatch
              ) -> tuple[bool, NDArray[np.float64], float, int, str]:
        """SIPP on the C-space among the known discs, from now (cells, no shortcut)."""
        from navlab.core.errors import StartInvalid
        from navlab.planners.temporal.sipp import sipp

        opts = {k: v for k, v in self.options.items()
                if k in ("speed", "connectivity", "horizon", "dt", "wait", "intervals",
                         "heuristic", "max_expansions")}
        if "horizon" in opts:  # seconds from now
            opts["horizon"] = self.now + float(opts["horizon"])
        grid = space.inflated
        c = grid.cell_to_world(start)
        # a disc that reaches the robot now is the controller's to avoid: plan without it
        near = [math.dist(m.position(self.now), c) < m.radius + self.radius + grid.resolution
                for m in self.moving]
        moving = [m for m, n in zip(self.moving, near, strict=True) if not n]
        note = "sipp: a moving disc is at the robot; planned without it" if any(near) else ""
        try:
            r = sipp(grid, start, goal, moving, robot_radius=self.radius, start_time=self.now,
                     **opts)
        except StartInvalid as e:
            return False, np.zeros((0, 2)), t0.elapsed_ms(tables=True), 0, str(e)
        ms = t0.elapsed_ms(tables=True)
        self.last_setup_ms = t0.kernel_ms()
        if not r.found:
            return False, np.zeros((0, 2)), ms, r.expansions, r.notes[0] if r.notes else "no path"
        pxy = np.asarray(r.path_xy, dtype=np.float64).reshape(-1, 2)
        return True, pxy, ms, r.expansions, note

    def _incremental(self, space: Any, start: tuple[int, int], goal: tuple[int, int]) -> Any:
        """One answer of the run's incremental re-planner on the C-space as it is now."""
        from navlab.core.problem import SQRT2
        from navlab.planners.incremental import make_replanner

        grid = (space.inflated if self.objective == "shortest" else space.safety_grid(
            self.options.get("safety_weight", 2.0)))
        moves = {"connectivity": self.options.get("connectivity", 8),
                 "diagonal_cost": self.options.get("diagonal_cost", SQRT2),
                 "corner_cutting": self.options.get("corner_cutting", False)}
        if self._rp is None or self._rp_goal != goal:
            self._rp = make_replanner(self.replanner, grid, start, goal, **moves)
            self._rp_goal = goal
        else:
            self._rp.set_map(grid)
            self._rp.move_to(start)
        return self._rp.replan()

    def blocked(self, known: KnownMap, cursor: PathCursor, skip: float) -> bool:
        """Whether the path still ahead (beyond ``skip`` metres) hits the known C-space."""
        from navlab.geometry import first_collision

        space = self.space(known)
        s0 = min(cursor.s + skip, cursor.total)
        ahead = [cursor.point_at(s0)] + [
            p for p, c in zip(cursor.points, cursor.cum, strict=True) if c > s0]
        if len(ahead) < 2:
            return False
        return first_collision(space.inflated, known.frame.to_cell(np.array(ahead))) >= 0


@dataclass
class SimRun:
    """Everything a run produced: the report's numbers and the record for pictures.

    The JSON fields are :meth:`to_dict`'s. ``compute_ms`` (each controller step) and
    the plans' ``time_ms`` are the work's own time; the one-time work of the run
    (numba compiling or loading kernels, the controller's warm-up step, the planner
    family's warm-up) is ``setup_ms`` (``plan_setup_ms`` of it the global plans',
    ``control_setup_ms`` the controller steps'), and ``compiled`` says whether the run
    compiled or loaded kernels.
    """

    scenario: str
    controller: str
    planner: str
    replanner: str
    seed: int
    success: bool
    reason: str
    collisions: int
    time_s: float
    path_length_m: float
    min_clearance_m: float
    replans: int
    steps: int
    moving_obstacles: int
    compute_ms: list[float]
    radius: float
    goal: tuple[float, float]
    trajectory: NDArray[np.float64]
    plans: list[PlanRecord] = field(default_factory=list)
    scans: list[tuple[float, Scan]] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)
    known_changes: list[tuple[float, NDArray[np.int64]]] = field(default_factory=list)
    known_final: Any = None
    debug: list[dict[str, Any] | None] = field(default_factory=list)
    controller_report: dict[str, Any] = field(default_factory=dict)
    world: World | None = None
    holonomic: bool = False
    setup_ms: float = 0.0
    control_setup_ms: float = 0.0
    compiled: bool = False
    min_gap_moving_m: float = math.inf
    tracks: dict[str, Any] = field(default_factory=dict)
    #: a fleet's (``robots:``): every robot's summary (:func:`robot_summary`), and runs
    robots: list[dict[str, Any]] = field(default_factory=list)
    fleet_runs: list[SimRun] = field(default_factory=list)
    #: with ``record``: each period's scan and predicted moving obstacles ``(t, ...)``
    frame_scans: list[tuple[float, Scan]] = field(default_factory=list)
    predicted: list[tuple[float, Moving]] = field(default_factory=list)
    #: with ``record``: the observed layer's occupancy probability (0-255, 128 never
    #: seen) about every 0.5 s, on maps of at most 400,000 cells
    probability_record: list[tuple[float, NDArray[np.uint8]]] = field(default_factory=list)
    #: the observed layer's occupancy probability at the end (0-255, 128 never seen)
    probability_final: NDArray[np.uint8] | None = None

    #: columns of :attr:`trajectory`
    COLUMNS = ("t", "x", "y", "theta", "v", "omega", "vx", "vy", "clearance")

    @property
    def compute_ms_median(self) -> float:
        """Median controller step time, ms."""
        return float(statistics.median(self.compute_ms)) if self.compute_ms else 0.0

    @property
    def compute_ms_max(self) -> float:
        """Largest controller step time, ms."""
        return float(max(self.compute_ms)) if self.compute_ms else 0.0

    def to_dict(self) -> dict[str, Any]:
        """The JSON report of the run (see the README for every field)."""
        num = _num
        final = self.trajectory[-1]
        plan_ms = sum(p.time_ms for p in self.plans)
        return {
            "scenario": self.scenario,
            "controller": self.controller,
            "planner": self.planner,
            "replanner": self.replanner,
            "seed": self.seed,
            "success": self.success,
            "reason": self.reason,
            "collisions": self.collisions,
            "time_s": num(self.time_s),
            "path_length_m": num(self.path_length_m),
            "min_clearance_m": num(self.min_clearance_m),
            "min_gap_m": num(self.min_clearance_m - self.radius),
            "min_gap_moving_m": num(self.min_gap_moving_m),
            "replans": self.replans,
            "steps": self.steps,
            "moving_obstacles": self.moving_obstacles,
            "compute_ms_median": round(self.compute_ms_median, 4),
            "compute_ms_max": round(self.compute_ms_max, 4),
            "plan_ms_total": round(plan_ms, 3),
            "setup_ms": round(self.setup_ms, 3),
            "plan_setup_ms": round(sum(p.setup_ms for p in self.plans), 3),
            "control_setup_ms": round(self.control_setup_ms, 3),
            "compiled": self.compiled,
            "final_pose": [num(final[1]), num(final[2]), num(final[3])],
            "goal_distance_m": num(math.hypot(final[1] - self.goal[0], final[2] - self.goal[1])),
            "events": self.events,
            "controller_report": self.controller_report,
            "tracks": self.tracks,
            **({"robots": self.robots} if self.robots else {}),
        }

    def trajectory_csv(self) -> str:
        """The trajectory as CSV text (one row per control instant, metres and seconds)."""
        lines = [",".join(self.COLUMNS)]
        for row in self.trajectory:
            lines.append(",".join("" if not math.isfinite(v) else f"{v:.9g}" for v in row))
        return "\n".join(lines) + "\n"


class _TrackScore:
    """The moving-obstacle predictions against the truth, step by step.

    Each step the predicted discs are matched to the true moving discs (an optimal
    assignment on the distance between centres, a pair farther apart than the true
    radius plus 0.5 m is no match). Counted: the errors of the matched positions and
    velocities, an **identity switch** each time a true disc is matched to another id
    than the one it had last, and the **false tracks**: the ids never matched to any
    true disc (a phantom that moves).
    """

    GATE = 0.5

    def __init__(self, world: World) -> None:
        self.world = world
        self.last: dict[int, int] = {}       # true index -> last id matched
        self.switches = 0
        self.matched: set[int] = set()
        self.ids: set[int] = set()
        self.sq_pos: list[float] = []
        self.sq_vel: list[float] = []
        self.most = 0

    def update(self, t: float, moving: Moving) -> None:
        n = len(moving)
        if n == 0:
            return
        self.most = max(self.most, n)
        self.ids.update(int(i) for i in moving.ids)
        if not self.world.moving:
            return
        from scipy.optimize import linear_sum_assignment

        xy, v, rad = self.world.moving_truth(t)
        d = np.hypot(moving.xy[:, None, 0] - xy[None, :, 0], moving.xy[:, None, 1] - xy[None, :, 1])
        ok = d <= rad[None, :] + self.GATE
        rows, cols = linear_sum_assignment(np.where(ok, d, 1e9))
        for i, k in zip(rows.tolist(), cols.tolist(), strict=True):
            if not ok[i, k]:
                continue
            tid = int(moving.ids[i])
            self.matched.add(tid)
            if k in self.last and self.last[k] != tid:
                self.switches += 1
            self.last[k] = tid
            self.sq_pos.append(float(d[i, k]) ** 2)
            self.sq_vel.append(float(np.sum((moving.v[i] - v[k]) ** 2)))

    def report(self, prediction: str, final: Moving, tracker: Any) -> dict[str, Any]:
        def rms(a: list[float]) -> float | None:
            return round(math.sqrt(sum(a) / len(a)), 6) if a else None

        out: dict[str, Any] = {
            "prediction": prediction,
            "final": len(final),
            "most": self.most,
            "ids": len(self.ids),
            "id_switches": self.switches,
            "false_tracks": len(self.ids - self.matched) if self.world.moving else len(self.ids),
            "position_rms_m": rms(self.sq_pos),
            "velocity_rms_m_s": rms(self.sq_vel),
        }
        if tracker is not None:
            st = tracker.stats
            out.update(births=st["births"], confirmed_ever=st["tracks_confirmed"],
                       confirmed_final=st["confirmed"])
        return out


def _make_controller(scen: Scenario) -> Controller:
    from navlab.local import registry

    return registry.make(scen.controller, scen.robot, scen.controller_params)


class Navigation:
    """One run, one control period at a time; :func:`simulate` steps it to the end.

    Between two :meth:`step` calls the caller may change the truth
    (``nav.world.set_cells(cells, True)``: an obstacle put down in front of the robot;
    the known map is not told, the robot has to sense it), which is how the playground
    drives a robot on a page. A run stepped to the end is the same as
    :func:`simulate`'s with the same scenario and seed.

    Parameters are :func:`simulate`'s. The attributes a caller reads while it runs:
    ``t``, ``state`` (:class:`~navlab.robot.model.State`), ``path`` (the global plan,
    metres, or ``None``), ``path_version``, ``scan`` (the latest
    :class:`~navlab.sim.sensor.Scan`), ``known`` (:class:`KnownMap`), ``last_changed``
    (the known-map cells the latest step changed, rows ``(x, y, blocked)``), ``done``
    and ``reason``.

    Examples
    --------
    >>> from navlab.sim import load_scenario
    >>> nav = Navigation(load_scenario("corridor-box"), seed=1)
    >>> while not nav.step():
    ...     pass
    >>> nav.reason, nav.result().collisions
    ('goal reached', 0)
    """

    def __init__(self, scen: Scenario, *, seed: int = 0, record: bool = False,
                 scan_every: float = 2.0,
                 progress: Callable[[float, float], None] | None = None,
                 world: World | None = None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise InvalidOption(f"seed must be an integer, got {seed!r}")
        if scen.others and world is None:
            raise InvalidOption(f"scenario {scen.name!r} has {len(scen.fleet)} robots: run it "
                                "with simulate() or Fleet, which give each its world")
        watch = Stopwatch()
        self.scen = scen
        self.seed = int(seed)
        self.record = record
        self.scan_every = scan_every
        self.progress = progress
        self.rng = np.random.default_rng(int(seed))
        # a fleet (Fleet, below) gives each robot its view of one shared world, and
        # steps the people who react once for all the robots
        self.world = world = scen.world() if world is None else world
        self.steps_people = True
        self._motion: tuple[Any, ...] | None = None
        self.known = KnownMap(scen.known, clear_static=scen.clear_static,
                              depth=3.0 * scen.sensor.noise_std + 1e-6)
        pe = scen.perception
        self.perception = Perception(self.known, prediction=pe.prediction, world=world,
                                     tracker=pe.tracker, min_speed=pe.min_speed,
                                     horizon=pe.horizon, max_growth=pe.max_growth,
                                     stand_time=pe.stand_time,
                                     noise_std=scen.sensor.noise_std)
        self.moving = Moving.empty()
        self.track_score = _TrackScore(world)
        self.ctrl = ctrl = _make_controller(scen)
        ctrl.record = record
        self.state = state = State(scen.start[0], scen.start[1], scen.heading)
        # one untimed step first (on a scan of its own noise), so that the compiled kernels
        # are loaded or built before the clock runs; then a clean start. It is one-time
        # work: the run's setup_ms, not its compute_ms.
        with one_time(kernels=True):
            ctrl.reset(scen.goal, state)
            warm = scen.sensor.scan(world, state.x, state.y, state.theta, 0.0,
                                    np.random.default_rng(0))
            # a moving disc far away, so that the controller's moving-obstacle code is
            # loaded too; and the tracker's first update (SciPy's modules) on a copy
            far = Moving(0.0, np.array([0]), np.array([[1e6, 1e6]]), np.array([[0.1, 0.0]]),
                         np.array([0.3]), np.array([0.01]))
            ctrl.act(Observation(0.0, state, warm, False, KnownMap(scen.known), scen.goal,
                                 None, 0, scen.sim.dt, far))
            if pe.prediction == "tracked":
                Perception(KnownMap(scen.known), tracker=pe.tracker).update(warm, 0.0)
            ctrl.reset(scen.goal, state)
            ctrl.pop_events()
        self.gp = (GlobalPlanner(scen.planner.name, dict(scen.planner.options),
                                 scen.planner.objective, scen.robot.radius + scen.planner.margin,
                                 scen.planner.replanner)
                   if scen.planner.name is not None else None)
        if self.gp is not None and self.gp.name == "sipp":  # the known trajectories (oracle)
            from navlab.sim.world import MovingDisc

            self.gp.moving = tuple(m for m in world.moving if isinstance(m, MovingDisc))
            self.gp.options.setdefault("speed", scen.robot.max_speed)
        self.goal = scen.goal
        self.reach = scen.sensor.max_range
        self.t = 0.0
        self.steps = 0
        self.collisions = 0
        self.in_contact = False
        self.length = 0.0
        self.min_clear = math.inf
        self.min_gap_moving = math.inf
        self.compute: list[float] = []
        self.traj: list[tuple[float, ...]] = []
        self.plans: list[PlanRecord] = []
        self.scans: list[tuple[float, Scan]] = []
        self.events: list[dict[str, Any]] = []
        self.changes: list[tuple[float, NDArray[np.int64]]] = []
        self.debug: list[dict[str, Any] | None] = []
        self.frame_scans: list[tuple[float, Scan]] = []
        self.predicted: list[tuple[float, Moving]] = []
        self.probability_record: list[tuple[float, NDArray[np.uint8]]] = []
        self._next_probability = 0.0
        self.path: NDArray[np.float64] | None = None
        self.path_version = 0
        self.cursor: PathCursor | None = None
        self.scan: Scan | None = None
        self.last_changed: NDArray[np.int64] = np.zeros((0, 3), np.int64)
        self.done = False
        self.reason = "time limit"
        self._no_path_since: float | None = None
        self._waiting_for: str | None = None
        self._last_ctrl_replan = -math.inf
        self._want_replan: str | None = "initial" if self.gp is not None else None
        self._stuck_events = 0
        self._best_progress = math.inf
        self._best_at = 0.0
        self._last_metric = math.inf
        self._window_steps = 0      # periods since the last progress ...
        self._crowded_steps = 0     # ... with a moving obstacle within _CROWDED
        self._next_scan_keep = 0.0
        self._retry_at = 0.0
        #: one-time work so far, ms (kernels compiled or loaded, the warm-up step): all,
        #: and the controller steps' share; whether kernels were compiled or loaded
        self.setup_ms = watch.kernel_ms()
        self.control_setup_ms = 0.0
        self.compiled = watch.compiled()

    # ------------------------------------------------------------------ helpers
    def _clearance_now(self) -> float:
        return self.world.clearance(self.state.x, self.state.y, self.t, self.reach)

    def _progress_metric(self) -> float:
        st, cursor = self.state, self.cursor
        if cursor is None and self.ctrl.judges_progress:
            return -self.length  # the controller has its own termination: it must keep moving
        if cursor is not None:
            cursor.update((st.x, st.y))
            return cursor.remaining + math.hypot(*(cursor.point_at(cursor.s) - (st.x, st.y)))
        own = self.ctrl.cost_to_go(st.x, st.y)   # the global DWA's navigation function
        if own is not None:
            return own
        return math.hypot(self.goal[0] - st.x, self.goal[1] - st.y)

    def _log(self, kind: str, note: str = "", **extra: Any) -> None:
        self.events.append({"t": round(self.t, 6), "kind": kind, "note": note, **extra})

    def _sample(self, moving: bool = True) -> None:
        c = self._clearance_now()
        self.min_clear = min(self.min_clear, c)
        if self.world.moving:
            xy, rad = self.world.moving_state(self.t)
            gap = np.hypot(xy[:, 0] - self.state.x, xy[:, 1] - self.state.y) - rad
            self.min_gap_moving = min(self.min_gap_moving,
                                      float(gap.min()) - self.scen.robot.radius)
        st = self.state
        if moving:
            self.traj.append((self.t, st.x, st.y, st.theta, st.v, st.omega, st.vx, st.vy, c))
        else:
            self.traj.append((self.t, st.x, st.y, st.theta, 0.0, 0.0, 0.0, 0.0, c))

    # ------------------------------------------------------------------ one period
    def step(self) -> bool:
        """Advance one control period (sense, plan, control, move); ``True`` once done."""
        if not self.decide():
            self.move()
        return self.done

    def decide(self) -> bool:
        """The period's first half: sense, plan and control; ``True`` once done.

        The command is held for :meth:`move`. A fleet calls this for every robot, steps
        the people, then calls :meth:`move` for every robot.
        """
        return self._run(self._decide)

    def move(self) -> bool:
        """The period's second half: the robot moves on its command; ``True`` once done.

        The people who react decide their period first, from where everyone is now
        (unless a fleet steps them, once for all its robots).
        """
        if self._motion is None or self.done:
            return self.done
        if self.steps_people:
            self.world.step_reactive(*self.motion_now())
        return self._run(self._move)

    def motion_now(self) -> tuple[float, float, list[tuple[float, float, float, float, float]]]:
        """``(t, dt, [(x, y, vx, vy, radius)])``: the robot as it moves this period."""
        t, dt, state, _applied, heading, speed, _turn = self._require_motion()
        r = self.scen.robot.radius
        return t, dt, [(state.x, state.y, speed * math.cos(heading), speed * math.sin(heading),
                        r)]

    def _require_motion(self) -> tuple[Any, ...]:
        if self._motion is None:
            raise RuntimeError("decide() first")
        return self._motion

    def _run(self, part: Callable[[], str | None]) -> bool:
        if not self.done:
            watch = Stopwatch()  # per step: a caller may step the run from any thread
            try:
                reason = part()
            finally:
                self.setup_ms += watch.kernel_ms()
                self.compiled = self.compiled or watch.compiled()
            if reason is not None:
                self.reason, self.done = reason, True
                self._motion = None
        return self.done

    def _decide(self) -> str | None:
        scen, world, known, ctrl, gp = self.scen, self.world, self.known, self.ctrl, self.gp
        robot, goal, dt = scen.robot, self.goal, scen.sim.dt
        self._sample()
        state = self.state
        if math.hypot(goal[0] - state.x, goal[1] - state.y) <= scen.goal_tolerance:
            return "goal reached"
        if self.t >= scen.sim.time_limit - 1e-9:
            return "time limit"
        t = self.t
        # ---- sense
        scan = scen.sensor.scan(world, state.x, state.y, state.theta, t, self.rng)
        self.scan = scan
        self.moving, changed = self.perception.update(scan, t)
        self.track_score.update(t, self.moving)
        self.last_changed = changed
        if self.record:
            if len(changed):
                self.changes.append((t, changed))
            self.frame_scans.append((t, scan))
            self.predicted.append((t, self.moving))
            if t >= self._next_probability and known.logodds.size <= 400_000:
                self.probability_record.append(
                    (t, np.round(255.0 * known.probability).astype(np.uint8)))
                self._next_probability = t + 0.5
        contact = False
        if scen.bumper is not None:
            contact, _ = scen.bumper.sense(world, state.x, state.y, robot.radius, t)
            if contact:
                f = known.frame
                ang = np.linspace(-math.pi, math.pi, 16, endpoint=False)
                rim = robot.radius + scen.bumper.skin
                cells = [f.cell_of(state.x + rim * math.cos(a), state.y + rim * math.sin(a))
                         for a in ang]
                hit = [cl for cl in cells if 0 <= cl[0] < f.width and 0 <= cl[1] < f.height
                       and world.true.occupancy[cl[1], cl[0]]]
                if hit:
                    known.mark_cells(hit)
        keep_scan = t >= self._next_scan_keep
        # ---- plan
        if gp is not None:
            if self.path is None and self._want_replan is None and t >= self._retry_at:
                self._want_replan = "no path"
            if (self._want_replan is None and len(changed) and self.cursor is not None
                    and gp.blocked(known, self.cursor, robot.radius)):
                self._want_replan = "path blocked"
            if self._want_replan is not None:
                why = self._want_replan
                gp.now = t  # sipp plans from now
                found, pxy, ms, expanded, note = gp.plan(known, (state.x, state.y), goal)
                self.plans.append(PlanRecord(t, why, found, pxy, ms, expanded, note,
                                             gp.last_setup_ms))
                if why != "initial":
                    self._log("replan", why, found=found)
                keep_scan = True
                self._want_replan = None
                if found:
                    self._waiting_for = None
                    self.path, self.path_version = pxy, self.path_version + 1
                    self.cursor = PathCursor(pxy)
                    self._no_path_since = None
                    self._best_progress, self._best_at = self._progress_metric(), t
                else:
                    self.path, self.cursor = None, None
                    if self._no_path_since is None:
                        self._no_path_since = t
                        self._log("no path", note)
                    if t - self._no_path_since >= _NO_PATH_PATIENCE:
                        # waiting is a plan: "no path" only when the map has none
                        # without the things that may move (the tracks, the oracle's)
                        blocker = self._way_blocked_by(state, goal)
                        waited = t - self._no_path_since
                        if blocker is None or (blocker == "standing"
                                               and waited >= _WAIT_STANDING):
                            return "no path"
                        if self._waiting_for != blocker:
                            self._waiting_for = blocker
                            self._log("wait", "the way is blocked by something "
                                      + ("that moves" if blocker == "moving" else
                                         "tracked standing there (it may go)")
                                      + "; waiting for it")
                    self._retry_at = t + _NO_PATH_RETRY
        if keep_scan:
            self.scans.append((t, scan))
            self._next_scan_keep = t + self.scan_every
        # ---- control
        if gp is not None and self.path is None:
            cmd = Command()  # nothing to follow: stop and wait for a path
            if self.record:
                self.debug.append(None)
        else:
            obs = Observation(t, state, scan, contact, known, goal, self.path,
                              self.path_version, dt, self.moving)
            t0 = Stopwatch()  # the step's own work: a kernel's first load is left out
            cmd = ctrl.act(obs)
            self.compute.append(t0.elapsed_ms(tables=True))
            self.control_setup_ms += t0.kernel_ms()
            if self.record:
                self.debug.append(ctrl.last_debug)
            for ev in ctrl.pop_events():
                ev = dict(ev)
                self._log(str(ev.pop("kind")), str(ev.pop("note", "")), **ev)
            if cmd.flag == "unreachable":
                self._log("unreachable", cmd.note)
                return "goal unreachable"
            if (cmd.flag == "blocked" and gp is not None
                    and t - self._last_ctrl_replan >= _REPLAN_PAUSE):
                self._want_replan = "controller: " + (cmd.note or "blocked")
                self._last_ctrl_replan = t
            if cmd.flag == "stuck":
                self._log("stuck", cmd.note)
                return "stuck"
        applied = apply_limits(robot, state, cmd, dt)
        heading, speed, turn = motion(robot, state, applied)
        self._motion = (t, dt, state, applied, heading, speed, turn)
        return None

    def _move(self) -> str | None:
        scen, world, gp, robot = self.scen, self.world, self.gp, self.scen.robot
        t, dt, state, applied, heading, speed, turn = self._require_motion()
        self._motion = None
        # ---- move (the people who react have decided their period from where all are)
        hit_at = world.first_contact(state.x, state.y, heading, speed, turn, dt, robot.radius, t)
        if hit_at is not None:
            if not self.in_contact:
                self.collisions += 1
                self._log("collision", f"with a {hit_at.kind} obstacle",
                          where=list(hit_at.where), robot_speed_m_s=round(abs(speed), 6))
            self.in_contact = True
            new = integrate(robot, state, applied, hit_at.t)
            self.length += speed * hit_at.t
            self.state = State(new.x, new.y, new.theta)
            if scen.sim.on_collision == "stop":
                self.t += hit_at.t
                self.steps += 1
                self._sample(moving=False)
                return "collision"
        else:
            self.in_contact = False
            self.state = integrate(robot, state, applied, dt)
            self.length += speed * dt
        self.t = round(t + dt, 9)
        self.steps += 1
        if self.progress is not None:
            self.progress(self.t, scen.sim.time_limit)
        # ---- progress
        m = self._progress_metric()
        if m > self._last_metric + 1.5 * robot.max_speed * dt + 1e-9:
            # farther than the robot can have gone: the measure changed under it (the
            # global DWA's navigation function on a map that now shows a wall)
            self._best_progress, self._best_at = m, self.t
            self._window_steps = self._crowded_steps = 0
        self._last_metric = m
        self._window_steps += 1
        if len(self.moving):
            xy, rad = self.moving.at(0.0)
            near = np.hypot(xy[:, 0] - state.x, xy[:, 1] - state.y) - rad
            self._crowded_steps += bool(near.min() - robot.radius < _CROWDED)
        if m < self._best_progress - scen.sim.stuck_distance:
            self._best_progress, self._best_at = m, self.t
            self._window_steps = self._crowded_steps = 0
            if self._waiting_for == "crowd":
                self._waiting_for = None
        elif self.t - self._best_at >= scen.sim.stuck_time and (
                2 * self._crowded_steps >= self._window_steps):
            # hemmed in by people who move: waiting is a plan, not being stuck
            if self._waiting_for != "crowd":
                self._waiting_for = "crowd"
                self._log("wait", f"less than {scen.sim.stuck_distance:g} m of progress in "
                          f"{scen.sim.stuck_time:g} s, with people who move within "
                          f"{_CROWDED:g} m most of the time; waiting for them")
            self._best_progress, self._best_at = m, self.t
            self._window_steps = self._crowded_steps = 0
        elif self.t - self._best_at >= scen.sim.stuck_time:
            self._stuck_events += 1
            self._log("stuck", f"less than {scen.sim.stuck_distance:g} m of progress in "
                      f"{scen.sim.stuck_time:g} s")
            if gp is None or self._stuck_events >= _MAX_STUCK:
                self._sample()
                return "stuck"
            self._want_replan = "stuck"
            self._best_progress, self._best_at = m, self.t
            self._window_steps = self._crowded_steps = 0
        return None

    def _way_blocked_by(self, state: State, goal: tuple[float, float]) -> str | None:
        """Whether a path would exist without what may move: ``moving``, ``standing``, None.

        The known map with the cells under every predicted moving disc and every
        confirmed track's disc (grown by a cell) cleared; A* on it grown by the robot's
        radius. ``moving`` if it finds a path and a moving obstacle is predicted,
        ``standing`` if only standing tracks were cleared, ``None`` if it finds none
        (the static map has no way) or nothing was cleared.
        """
        import copy

        from navlab.cspace import CSpace
        from navlab.planners.api import plan

        known = self.known
        xy: list[tuple[float, float]] = []
        rad: list[float] = []
        moving = self.moving
        for k in range(len(moving)):
            xy.append((float(moving.xy[k, 0]), float(moving.xy[k, 1])))
            rad.append(float(moving.radius[k]))
        n_moving = len(xy)
        tracker = self.perception.tracker
        if tracker is not None:
            predicted = set(moving.ids.tolist())
            for tr in tracker.tracks:
                if tr.confirmed and int(tr.id) not in predicted:
                    xy.append((tr.x, tr.y))
                    rad.append(tr.radius)
        if not xy:
            return None
        k2 = copy.deepcopy(known)
        res = known.frame.res
        if not len(k2.clear_discs(xy, np.asarray(rad) + res)):
            return None
        space = CSpace(k2.grid, self.scen.robot.radius, edge_is_wall=True)
        f = known.frame
        s, g = f.cell_of(state.x, state.y), f.cell_of(*goal)
        occ = space.inflated.occupancy
        h, w = occ.shape
        if not (0 <= s[0] < w and 0 <= s[1] < h and 0 <= g[0] < w and 0 <= g[1] < h):
            return None
        if occ[s[1], s[0]] or occ[g[1], g[0]]:
            return None
        if not plan(space.inflated, s, g, "astar").found:
            return None
        return "moving" if n_moving else "standing"

    def result(self) -> SimRun:
        """The run so far (complete once :attr:`done`)."""
        scen = self.scen
        return SimRun(
            scenario=scen.name, controller=scen.controller,
            planner=scen.planner.name or "none",
            replanner=scen.planner.replanner if scen.planner.name else "none", seed=self.seed,
            success=self.done and self.reason == "goal reached", reason=self.reason,
            collisions=self.collisions, time_s=self.t, path_length_m=self.length,
            min_clearance_m=self.min_clear, replans=max(len(self.plans) - 1, 0),
            steps=self.steps, moving_obstacles=len(self.world.moving),
            compute_ms=self.compute, radius=scen.robot.radius, goal=self.goal,
            trajectory=np.array(self.traj, dtype=np.float64).reshape(-1, len(SimRun.COLUMNS)),
            plans=self.plans, scans=self.scans, events=self.events,
            known_changes=self.changes, known_final=self.known.grid, debug=self.debug,
            controller_report=self.ctrl.run_report(), world=self.world,
            holonomic=scen.robot.holonomic, setup_ms=self.setup_ms,
            control_setup_ms=self.control_setup_ms, compiled=self.compiled,
            min_gap_moving_m=self.min_gap_moving,
            frame_scans=self.frame_scans, predicted=self.predicted,
            probability_record=self.probability_record,
            probability_final=np.round(255.0 * self.known.probability).astype(np.uint8),
            tracks=self.track_score.report(scen.perception.prediction, self.moving,
                                           self.perception.tracker))


class Fleet:
    """The robots of one scenario (``robots:``), each with a navigation stack of its own.

    Each runs its own :class:`Navigation`: its own scan, known map, tracker, global
    planner and controller. It sees the other robots only as its scan does, as moving
    discs (:class:`~navlab.sim.agents.RobotDisc`), never what they plan; the people who
    react (:mod:`navlab.sim.agents`) see every robot. Each period, in lockstep:

    1. every robot still driving senses, plans and chooses its command at ``t``, from
       the world as it is at ``t`` (:meth:`Navigation.decide`): no robot sees another's
       decision of this period;
    2. each robot's disc is given the period's motion (the chord of the arc it will
       drive; a robot that has stopped stands);
    3. the people who react decide their period, from where everyone is at ``t``;
    4. every robot moves, its contact test against the walls, the people and the other
       robots' discs over the whole period (two robots that meet both count the
       contact).

    A robot that has stopped (at its goal, after a collision, stuck) stays where it is,
    an obstacle for the others. Robot ``k`` (from 0) draws its range noise from
    ``numpy.random.default_rng([seed, k])`` (the first robot from ``default_rng(seed)``,
    as when alone): a run is a pure function of its scenario and seed.

    Parameters
    ----------
    scen : Scenario
        With ``others`` (``robots:`` in the file); one robot alone runs as with
        :class:`Navigation`.
    seed, record, scan_every
        As for :func:`simulate` (every robot's).
    progress : callable, optional
        ``progress(t, time_limit)`` after every period.

    Examples
    --------
    >>> from navlab.sim.scenario import load_scenario
    >>> run = Fleet(load_scenario("swap"), seed=0).run()
    >>> [(r["name"], r["reason"], r["collisions"]) for r in run.robots]
    [('robot-1', 'goal reached', 0), ('robot-2', 'goal reached', 0)]
    """

    def __init__(self, scen: Scenario, *, seed: int = 0, record: bool = False,
                 scan_every: float = 2.0,
                 progress: Callable[[float, float], None] | None = None) -> None:
        self.scen = scen
        self.scenarios = scen.fleet
        # one set of people for every robot's world (they react to all of them)
        self.people_world = scen.world()
        people = self.people_world.moving
        self.discs = [RobotDisc(s.robot.radius, s.start, name=s.robot_name)
                      for s in self.scenarios]
        self.navs: list[Navigation] = []
        for k, s in enumerate(self.scenarios):
            w = World(s.known, add=s.add, remove=s.remove)
            w.moving = people + tuple(d for j, d in enumerate(self.discs) if j != k)
            nav = Navigation(s, seed=seed, record=record, scan_every=scan_every, world=w)
            if k:
                nav.rng = np.random.default_rng([int(seed), k])
            nav.steps_people = False
            self.navs.append(nav)
        self.progress = progress
        self.t = 0.0

    @property
    def done(self) -> bool:
        """Whether every robot has stopped."""
        return all(n.done for n in self.navs)

    def step(self) -> bool:
        """One period for every robot still driving; ``True`` once all have stopped."""
        live = [n for n in self.navs if not n.done]
        if not live:
            return True
        for n in live:
            n.decide()
        moving = [n for n in live if n._motion is not None]
        if not moving:
            return self.done
        t, dt = moving[0]._motion[0], moving[0]._motion[1]   # type: ignore[index]
        robots = []
        for n, disc in zip(self.navs, self.discs, strict=True):
            r = n.scen.robot.radius
            if n._motion is not None:
                _t, _dt, state, applied, _h, _s, _w = n._motion
                end = integrate(n.scen.robot, state, applied, dt)
                disc.drive(t, dt, (state.x, state.y), (end.x, end.y))
                robots.append((state.x, state.y, (end.x - state.x) / dt,
                               (end.y - state.y) / dt, r))
            else:
                st = n.state
                disc.drive(t, dt, (st.x, st.y), (st.x, st.y))
                robots.append((st.x, st.y, 0.0, 0.0, r))
        self.people_world.step_reactive(t, dt, robots)
        for n in moving:
            n.move()
        self.t = round(t + dt, 9)
        if self.progress is not None:
            self.progress(self.t, self.scen.sim.time_limit)
        return self.done

    def run(self) -> SimRun:
        """Step until every robot has stopped; the first robot's run, with ``robots``."""
        while not self.step():
            pass
        return self.result()

    def result(self) -> SimRun:
        """The first robot's :class:`SimRun`, with every robot's summary in ``robots``.

        Its ``success`` is true only when every robot reached its goal.
        """
        runs = [n.result() for n in self.navs]
        first = runs[0]
        return replace(first, robots=[robot_summary(s, r) for s, r in
                                      zip(self.scenarios, runs, strict=True)],
                       fleet_runs=runs, success=all(r.success for r in runs))


def robot_summary(scen: Scenario, run: SimRun) -> dict[str, Any]:
    """One robot's line of a fleet's report (the JSON's ``robots`` entries)."""
    num = _num
    final = run.trajectory[-1]
    return {"name": scen.robot_name, "controller": run.controller,
            "start": [num(scen.start[0]), num(scen.start[1])],
            "goal": [num(scen.goal[0]), num(scen.goal[1])],
            "success": run.success, "reason": run.reason, "collisions": run.collisions,
            "time_s": num(run.time_s), "path_length_m": num(run.path_length_m),
            "min_gap_m": num(run.min_clearance_m - run.radius),
            "min_gap_moving_m": num(run.min_gap_moving_m),
            "final_pose": [num(final[1]), num(final[2]), num(final[3])]}


def simulate(scen: Scenario, *, seed: int = 0, record: bool = False, scan_every: float = 2.0,
             progress: Callable[[float, float], None] | None = None) -> SimRun:
    """Run one scenario (see the module notes).

    Parameters
    ----------
    scen : Scenario
        From :func:`navlab.sim.load_scenario` (with the command line's overrides).
    seed : int
        Seeds the range noise (``numpy.random.default_rng(seed)``); nothing else is random.
    record : bool
        Keep what the pictures need: the controller's internals per step (the DWA's
        candidate curves) and the known map's changes.
    scan_every : float
        Keep one scan every this many seconds (and at every re-plan) for the pictures.
    progress : callable, optional
        ``progress(t, time_limit)`` after every step.

    Returns
    -------
    SimRun
    """
    if scen.others:
        return Fleet(scen, seed=seed, record=record, scan_every=scan_every,
                     progress=progress).run()
    nav = Navigation(scen, seed=seed, record=record, scan_every=scan_every, progress=progress)
    while not nav.step():
        pass
    return nav.result()
