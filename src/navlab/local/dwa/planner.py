r"""The Dynamic Window Approach as a controller (``--controller dwa``).

Each control period:

1. **Obstacles**: with ``use_map`` (the default), the corners of the faces of the
   known map's obstacles near the robot that border free space, kept at a clearance
   grown so that the faces themselves are kept off (``point_radius``); the known map
   has this step's scan in it already (a return marks the cell it hit, whose near
   face lies between the robot and the return), and it keeps what the scan cannot
   see now (behind a corner, outside the field of view). Without ``use_map``, the
   scan's returns alone, as Fox et al. had them. A scan point is hit when the robot's
   centre comes within robot radius + ``safety_margin`` of it, a face when it comes
   that near the face.
2. **Window** (:mod:`navlab.local.dwa.window`): ``v_samples x w_samples`` velocities of
   ``V_s ∩ V_d`` and the braking command.
3. **Curves** (:mod:`navlab.local.dwa._kernels`, compiled): per candidate the
   distance along its curve to the first obstacle, the pose after ``horizon`` seconds
   (or at the contact), the closest approach to the goal.
4. **Admissible** velocities ``V_a``: those after which the robot can stop before
   that obstacle (:func:`navlab.local.dwa.window.admissible`).
5. **Objective** (:mod:`navlab.local.dwa.critics`), over the admissible ones:
   ``classic`` (Fox et al.): heading to the target, clearance, velocity, and reaching
   the goal; ``global`` (Brock and Khatib): velocity, the navigation function's
   direction and descent, and reaching the goal. The heading target is the point of
   the global path ``lookahead`` metres beyond where the fastest candidate would be
   at the horizon (or the goal): a nearer target would be overshot by the fast
   candidates, and the heading term would then favour crawling; and the farthest
   such point that the robot can drive to in a straight line, keeping its clearance
   radius, on its known map, since a target behind (or just past) a corner pulls it
   into the wall. If no
   sampled velocity is admissible the robot brakes.
6. **Moving obstacles** (``obs.moving``, discs predicted at constant velocity with a
   radius growing with the time ahead): each candidate's held curve is checked
   against them in space-time (:func:`~navlab.local.dwa._kernels.moving_curves`). A
   candidate stays admissible when, held for a period and braked, it meets no disc
   grown as predicted until it stops, nor, standing after the stop until the
   horizon, the disc on its line with the radius it had grown to at the stop
   (passive safety, and no standing in a non-reactive person's way). The moving
   critic (``moving_clearance``, both objectives) scores the held curve extended by
   standing at its end for ever against the discs on their lines
   (``moving_growth_time``, ``moving_stand``): its least gap, negative as deep as its
   end stands in a person's way, or the time to its first contact (the sooner, the
   worse), so that curves that get out of a person's way rank above slowing down in
   it. When nothing is admissible the robot takes the way out that meets no person
   on their line, or meets one latest
   (:func:`~navlab.local.dwa._kernels.select_window`).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from navlab.local.base import Controller, Observation, PathCursor
from navlab.local.dwa import critics
from navlab.local.dwa._kernels import (
    corner_radius,
    evaluate,
    evaluate_scored,
    face_points_m,
    moving_curves,
    moving_margins,
    prepare_movers,
    score_window,
    select_window,
)
from navlab.local.dwa.window import candidates
from navlab.local.navfn import NavigationFunction
from navlab.local.registry import register
from navlab.robot.model import Command, State

__all__ = ["DWA"]

_NO_MOVERS = np.zeros((0, 8))
_EMPTY = np.zeros(0)
#: ``select_window``'s status codes, by name.
_STATUS = ("static", "yielded", "escape", "none")


@register
class DWA(Controller):
    """The Dynamic Window Approach (see the module notes for the steps).

    Set in a scenario as ``controller.params``.

    Parameters
    ----------
    objective : {"classic", "global"}
    v_samples, w_samples : int
        Window resolution (default 20 x 40).
    horizon : float
        Seconds the candidate velocities are held for the prediction (default 3).
    heading, clearance, velocity : float
        Classic weights (alpha, beta, gamma).
    vel, nf, dnf, goal : float
        Global weights (alpha, beta, gamma, delta).
    clearance_cap : float
        Metres at which the clearance term saturates.
    safety_margin : float
        Metres added to the robot's radius for every obstacle.
    lookahead : float
        Metres along the global path beyond the horizon's reach to the heading target.
    goal_tolerance : float
        Metres: a curve that passes this close to the goal scores the ``goal`` term.
    use_map : bool
        Obstacles from the known map (with the scan in it), else the scan's returns.
    moving_margin : float
        Metres added to the robot's clearance radius (radius + ``safety_margin``) for
        the moving obstacles (whose predictions are less sure than a wall).
    moving_clearance : float
        Weight of the moving-clearance critic, in both objectives: the shortfall of
        the candidate's space-time margin to the moving obstacles, the least gap
        (capped at ``clearance_cap``) of its held curve extended by standing at its
        end, or, when the held curve meets one at ``t``, the negative margin
        ``-clearance_cap (1 - t / horizon)`` (the sooner, the worse).
    moving_growth_time : float
        Seconds: the critic's discs grow as the prediction says for this long and
        keep that radius after (0: the discs on their predicted lines, as they are).
        The admissibility check does not use it: a candidate is admissible when,
        held for a period and braked, it meets no disc grown as predicted until the
        stop, nor, standing after the stop until the horizon, the disc with the
        radius it had grown to at the stop (passive safety, and no standing in a
        person's way).
    moving_stand : float
        Seconds of growth of the discs that the critic's extension (the robot standing
        at the held curve's end for ever) is measured against.
    contact_tolerance : float
        Seconds: the times of contact with moving obstacles are exact to this (never
        later than the true contact).
    stall_time : float
        Seconds (``classic`` only; 0: never). Fox et al.'s objective has a local
        minimum beside an obstacle's corner: every curve toward the target gives up
        more clearance than it gains in speed, and standing still (whose curve meets
        nothing) scores best. After standing this long by its own choice, with no
        moving obstacle in the window, the robot takes the best admissible curve that
        moves, until it has gone 0.3 m (a ``stall`` event says so).
    """

    name: ClassVar[str] = "dwa"
    plans_in_time: ClassVar[bool] = True
    summary: ClassVar[str] = ("Dynamic Window Approach (Fox et al. 1997; global: Brock & "
                              "Khatib 1999)")
    defaults: ClassVar[dict[str, Any]] = {
        "objective": "classic",
        "v_samples": 20,
        "w_samples": 40,
        "horizon": 3.0,
        "heading": 1.0,
        "clearance": 0.5,
        "velocity": 0.3,
        "vel": 0.3,
        "nf": 0.6,
        "dnf": 1.0,
        "goal": 1.0,
        "clearance_cap": 1.5,
        "safety_margin": 0.03,
        "lookahead": 1.0,
        "goal_tolerance": 0.1,
        "use_map": True,
        "moving_margin": 0.05,
        "moving_clearance": 1.5,
        "contact_tolerance": 1e-6,
        "moving_growth_time": 0.0,
        "moving_stand": 0.0,
        "stall_time": 1.0,
    }
    choices: ClassVar[dict[str, tuple[str, ...]]] = {"objective": ("classic", "global")}

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        self._cursor: PathCursor | None = None
        self._path_version = -1
        self._nf = (NavigationFunction(self.goal, self.robot.radius)
                    if self.params["objective"] == "global" else None)
        self.steps = 0
        self.braked = 0
        self.moving_steps = 0       # steps with a moving obstacle that could matter
        self.yielded = 0            # ... where the choice differs from the static DWA's
        self.escaped = 0            # ... where nothing was admissible but an escape
        self._moving_ids: set[int] = set()
        self._last_movers = 0
        self._last_status = 0
        names = (("heading", "clearance", "velocity", "goal")
                 if self.params["objective"] == "classic" else ("vel", "nf", "dnf", "goal"))
        self._names = names
        self._weights = np.array([float(self.params[k]) for k in names])
        self._known: Any = None                    # the last step's known map
        self._stalled = 0.0                        # seconds standing by its own choice
        self._unstall_from: tuple[float, float] | None = None
        self.unstalls = 0

    # ------------------------------------------------------------------ pieces
    def obstacles(self, obs: Observation) -> tuple[np.ndarray, np.ndarray]:
        """Obstacle points ``x, y`` (m) for this step (see the module notes)."""
        if not self.params["use_map"]:
            pts = obs.scan.points()
            return np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1])
        f = obs.known.frame
        ci, cj = f.cell_of(obs.state.x, obs.state.y)
        half = math.ceil((self.reach() + self.point_radius(obs)) / f.res) + 1
        xs, ys = face_points_m(np.ascontiguousarray(obs.known.grid.occupancy), ci, cj, half,
                               f.ox, f.oy, f.res)
        return xs, ys

    def movers(self, obs: Observation, s_max: float | None = None) -> np.ndarray:
        """The moving obstacles that can matter this step (rows of ``prepare_movers``).

        ``obs.moving`` carried to ``obs.t``, their radii plus the robot's clearance
        radius and ``moving_margin``; those that no motion at up to ``s_max`` (default
        the robot's top speed) can bring within ``clearance_cap`` within the horizon
        are left out. Empty ``(0, 8)`` when none.
        """
        m = obs.moving
        if len(m) == 0:
            return _NO_MOVERS
        p = self.params
        st = obs.state
        return prepare_movers(
            st.x, st.y, np.ascontiguousarray(m.xy, dtype=np.float64),
            np.ascontiguousarray(m.v, dtype=np.float64),
            np.ascontiguousarray(m.radius, dtype=np.float64),
            np.ascontiguousarray(m.growth, dtype=np.float64), float(obs.t - m.t),
            self.clearance_radius + p["moving_margin"],
            self.robot.max_speed if s_max is None else s_max, p["horizon"],
            p["clearance_cap"])

    @property
    def clearance_radius(self) -> float:
        """How close (m) the robot's centre may come to an obstacle (radius + margin)."""
        return self.robot.radius + self.params["safety_margin"]

    def point_radius(self, obs: Observation) -> float:
        """How close (m) the centre may come to this step's obstacle points.

        With ``use_map`` the points are the corners of the known map's open faces, and
        the clearance is grown to :func:`~navlab.local.dwa._kernels.corner_radius` so
        that keeping it from the corners keeps :attr:`clearance_radius` from the faces
        themselves; the scan's returns (without ``use_map``) are points as they are.
        """
        if self.params["use_map"]:
            return corner_radius(self.clearance_radius, obs.known.frame.res)
        return self.clearance_radius

    def reach(self) -> float:
        """How far along a curve obstacles matter (metres)."""
        p = self.params
        return max(p["clearance_cap"], self.robot.max_speed * p["horizon"])

    def target(self, obs: Observation) -> tuple[float, float]:
        """The heading target: the lookahead point on the global path, else the goal."""
        if obs.path is None or len(obs.path) == 0:
            return self.goal
        if obs.path_version != self._path_version or self._cursor is None:
            self._cursor = PathCursor(obs.path)
            self._path_version = obs.path_version
        xy = (obs.state.x, obs.state.y)
        self._cursor.update(xy)
        t = self._cursor.visible_target(xy, self.params["lookahead"], obs.known,
                                        self.clearance_radius)
        return float(t[0]), float(t[1])

    def evaluate(self, obs: Observation) -> dict[str, Any]:
        """Sample, predict and score the window (every intermediate array, for tests).

        Returns the ``candidates`` (rows ``(v, omega, 0)``, or ``(vx, vy, 0)``), each
        one's ``dist`` along its curve, ``end`` pose at the horizon, ``admissible``
        mask (static and moving obstacles), ``static_admissible`` (the static ones
        alone), ``terms`` (the objective's four critics by name, and ``moving``),
        ``score`` and the index ``best`` that :meth:`step` commands (``-1``: nothing
        admissible, it brakes). For the moving obstacles: ``moving_contact`` (the held
        curve's first contact, ``inf``: none within the horizon), ``moving_gap`` (its
        least space-time gap, capped), ``brake_contact`` (the first contact while held
        for a period and braked, ``inf``: none before the stop), ``escape`` (the
        escape times, ``nan`` unless nothing was admissible), ``status`` (0 the static
        DWA's choice, 1 yielded, 2 escape, 3 nothing admissible) and ``movers`` (the
        rows of :meth:`movers`).
        """
        cands, ev, sc, mvr, best, status, mv = self._window(obs, full=True)
        return {"candidates": cands, "dist": ev[:, 0], "end": ev[:, 1:4],
                "admissible": sc[:, 0] > 0.5, "speed": ev[:, 5],
                "static_admissible": sc[:, 7] > -np.inf,
                "terms": {**{k: sc[:, 1 + i] for i, k in enumerate(self._names)},
                          "moving": sc[:, 6]},
                "score": sc[:, 5], "best": best, "status": status,
                "moving_contact": mvr[:, 0], "moving_gap": mvr[:, 1],
                "brake_contact": mvr[:, 2], "escape": mvr[:, 3], "movers": mv}

    def _window(self, obs: Observation, full: bool = False) -> tuple[
            np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int, np.ndarray]:
        """Candidates, curves, scores, moving results, the best, its status, the movers.

        ``ev`` as :func:`evaluate`, ``sc`` as :func:`score_window` (made final by
        :func:`select_window`), ``mvr`` the moving obstacles' four columns. ``full``
        checks every candidate's braking against the movers, not just the best ones.
        """
        p = self.params
        st = obs.state
        robot = self.robot
        cands = candidates(robot, st, obs.dt, p["v_samples"], p["w_samples"])
        ox, oy = self.obstacles(obs)
        gx, gy = self.goal
        gdist = math.hypot(gx - st.x, gy - st.y)
        want = critics.preferred_speed(robot.max_speed, gdist, robot.max_accel)
        nf_scale = robot.max_speed * p["horizon"]
        s_max = float(np.max(np.hypot(cands[:, 0], cands[:, 1]) if robot.holonomic
                             else np.abs(cands[:, 0])))
        mv = self.movers(obs, s_max)
        tol = p["contact_tolerance"]
        if p["objective"] == "classic":
            tx, ty = self.target(obs)
            if not robot.holonomic and obs.path is not None:
                # a carrot on the global path beside or behind: slow down and turn onto
                # it (alone, heading for a far goal round an obstacle, it keeps going)
                want = min(want, critics.turning_speed(st.x, st.y, st.theta, tx, ty,
                                                       robot.max_omega))
            ev, sc, mvr, best, status = evaluate_scored(
                cands, robot.holonomic, st.x, st.y, st.theta, p["horizon"], ox, oy,
                self.point_radius(obs), p["clearance_cap"], gx, gy, p["goal_tolerance"], obs.dt,
                robot.max_speed, robot.max_accel, robot.max_alpha, tx, ty, want, self._weights,
                nf_scale, mv, p["moving_clearance"], tol, full, p["moving_growth_time"],
                float(p["moving_stand"]))
            return cands, ev, sc, mvr, int(best), int(status), mv
        ev = evaluate(cands, robot.holonomic, st.x, st.y, st.theta, p["horizon"], ox, oy,
                      self.point_radius(obs), p["clearance_cap"], gx, gy, p["goal_tolerance"])
        assert self._nf is not None
        ends = np.vstack([ev[:, 1:3], [(st.x, st.y)]])
        nf_all, descent_all = self._nf.at(obs.known, ends)
        nf_end, descent = nf_all[:-1], descent_all[:-1]
        nf0 = float(nf_all[-1])
        mvr = np.empty((len(cands), 4))
        mvr[:, :2] = moving_curves(cands, robot.holonomic, st.x, st.y, st.theta, p["horizon"],
                                   mv, p["clearance_cap"], tol, p["moving_growth_time"],
                                   float(p["moving_stand"]))
        gaps = moving_margins(mvr, p["horizon"], p["clearance_cap"]) if len(mv) else _EMPTY
        sc = score_window(cands, ev, robot.holonomic, st.x, st.y, st.theta, obs.dt,
                          robot.max_speed, robot.max_accel, robot.max_alpha, 1, gx, gy,
                          want, p["clearance_cap"], p["goal_tolerance"], self._weights, nf_end,
                          descent, nf0, nf_scale, gaps, p["moving_clearance"])
        best, status = select_window(cands, ev, sc, mvr, robot.holonomic, st.x, st.y,
                                     st.theta, obs.dt, p["horizon"], robot.max_accel,
                                     robot.max_alpha, mv, tol, full)
        return cands, ev, sc, mvr, int(best), int(status), mv

    # -------------------------------------------------------------------- step
    def step(self, obs: Observation) -> Command:
        """One control period (see the module notes)."""
        cands, ev, sc, mvr, k, status, mv = self._window(obs, full=self.record)
        self._known = obs.known
        self.steps += 1
        self._last_movers = len(mv)
        self._last_status = status
        if len(mv):
            self.moving_steps += 1
            self._moving_ids.update(int(i) for i in obs.moving.ids[mv[:, 7].astype(np.int64)])
            self.yielded += status == 1
            self.escaped += status == 2
        if k < 0:
            k = len(cands) - 1  # nothing admissible: brake
            self.braked += 1
        elif self.params["objective"] == "classic" and self.params["stall_time"] > 0:
            k = self._unstall(obs, cands, sc, k, len(mv))
        if self.record:
            self.last_debug = {"candidates": cands, "admissible": sc[:, 0] > 0.5,
                               "chosen": k, "horizon": self.params["horizon"],
                               "dist": ev[:, 0], "moving_considered": len(mv),
                               "moving_contact": mvr[:, 0], "moving_gap": mvr[:, 1],
                               "brake_contact": mvr[:, 2],
                               "moving_status": _STATUS[status]}
        c = cands[k]
        if self.robot.holonomic:
            st = obs.state
            sp = math.hypot(c[0], c[1])
            om = 0.0
            if sp > 1e-9:  # face the direction of motion (where the scanner should look)
                err = math.atan2(c[1], c[0]) - st.theta
                err = (err + math.pi) % (2 * math.pi) - math.pi
                om = max(-self.robot.max_omega, min(self.robot.max_omega, 2.0 * err))
            return Command(v=sp, omega=om, vx=float(c[0]), vy=float(c[1]))
        return Command(v=float(c[0]), omega=float(c[1]))

    def cost_to_go(self, x: float, y: float) -> float | None:
        """The navigation function's value at ``(x, y)`` (``global`` only; else ``None``)."""
        if self._nf is None or self._known is None:
            return None
        v = float(self._nf.values(self._known, [(x, y)])[0])
        return v if math.isfinite(v) else None

    def _unstall(self, obs: Observation, cands: np.ndarray, sc: np.ndarray, k: int,
                 movers: int) -> int:
        """The candidate to command instead of ``k`` when the robot stalls (``stall_time``)."""
        st = obs.state
        c = cands[k]
        if self.robot.holonomic:
            standing = math.hypot(c[0], c[1]) < 1e-9
            moving_now = math.hypot(st.vx, st.vy) > 1e-3
            goes = np.hypot(cands[:, 0], cands[:, 1]) > 1e-9
        else:
            standing = abs(c[0]) < 1e-9 and abs(c[1]) < 0.05
            moving_now = abs(st.v) > 1e-3
            goes = np.abs(cands[:, 0]) > 1e-9
        if movers:
            self._stalled, self._unstall_from = 0.0, None
            return k
        if self._unstall_from is not None:
            if math.hypot(st.x - self._unstall_from[0], st.y - self._unstall_from[1]) >= 0.3:
                self._unstall_from = None
        elif standing and not moving_now:
            self._stalled += obs.dt
            if self._stalled >= self.params["stall_time"] - 1e-9:
                self._unstall_from = (st.x, st.y)
                self._stalled = 0.0
                self.unstalls += 1
                self.emit("stall", f"stood {self.params['stall_time']:g} s beside an "
                          "obstacle with the way ahead free; taking the best curve that moves")
        else:
            self._stalled = 0.0
        if self._unstall_from is None or not standing:
            return k
        ok = np.flatnonzero((sc[:, 0] > 0.5) & goes)
        if not len(ok):
            return k
        return int(ok[np.argmax(sc[ok, 5])])

    def report(self) -> dict[str, Any]:
        """How often nothing was admissible (the robot braked), the moving obstacles, the NF.

        ``moving_obstacles_considered``: how many distinct moving obstacles (by id)
        could matter at some step; ``steps_with_moving``: at how many steps one could;
        ``steps_yielding``: at how many the command differed from the static DWA's on
        the same observation (it slowed, stopped or swerved for a mover);
        ``steps_escaping``: at how many no candidate was admissible in time and it took
        the longest escape.
        """
        out: dict[str, Any] = {"steps_braking": self.braked,
                               "moving_obstacles_considered": len(self._moving_ids),
                               "steps_with_moving": self.moving_steps,
                               "steps_yielding": self.yielded,
                               "steps_escaping": self.escaped}
        if self.params["objective"] == "classic":
            out["stalls_broken"] = self.unstalls
        if self._nf is not None:
            out["navigation_function_rebuilds"] = self._nf.rebuilds
            out["navigation_function_repairs"] = self._nf.repairs
        return out
