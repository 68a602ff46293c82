r"""Artificial potential fields (Khatib 1986) as a controller (``--controller potential``).

The field is :class:`navlab.cspace.potential.PotentialField`, the one implementation
that the potential-field planner uses too: an attractive potential towards the goal
(quadratic within ``d_star``, conic beyond, gain ``zeta``) plus Khatib's repulsive
potential ``0.5 eta (1/rho - 1/rho0)^2`` on the robot's **clearance** ``rho``: the
distance from its rim (centre distance minus radius) to an obstacle, within the
influence distance ``rho0``. The obstacles come from

* ``source: scan`` (the default): the scan's returns
  (:class:`~navlab.cspace.potential.PointObstacles`); with ``combine: sum`` every
  return within ``rho0`` repels, as Khatib sums over obstacles, each weighted by the
  angle its beam covers (``eta`` is per radian of view, so a wall's push does not
  grow with the number of beams); with ``combine: nearest`` only the nearest does;
* ``source: map``: the robot's known map
  (:class:`~navlab.cspace.potential.GridClearance`, the nearest obstacle square;
  rebuilt when the map changes).

Each control period the robot heads along the force ``-grad U`` at its centre, at a
speed proportional to the force's size (full speed from the size of the attraction
half a metre from the goal, ``0.5 zeta``, up), through the shared heading controller and safety
guard (:mod:`navlab.local.reactive`).

**A goal beside an obstacle.** With Khatib's field the repulsion pushes the robot off
a goal within ``rho0`` of an obstacle, and it stalls short of it. The repulsion here is
multiplied by ``min(d_goal / rho0, 1)^goal_power`` (Ge and Cui 2000, default power 2),
so that it fades at the goal, which stays the field's minimum; ``goal_power: 0`` is
Khatib's field.

**Local minima.** Where attraction and repulsion balance, the robot stops making
way: it trembles or circles in place. When its last ``stall_time`` seconds of
positions stay within ``stall_radius`` of their centroid
(:func:`navlab.cspace.potential.stalled`) the controller stops the robot and reports
the place: the event ``local minimum`` (``where``: the point of least potential among
those positions) and ``Command.flag = "stuck"``, which ends the run with the reason
``stuck``. A field that keeps the robot oscillating wider than that ends in the
navigator's own ``stuck`` (no progress) or the time limit.

As the navigator's local layer the goal of the attraction is the visible point of
the global path ``lookahead`` metres ahead.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.cspace.potential import GridClearance, PointObstacles, PotentialField, stalled
from navlab.local.base import Controller, Observation
from navlab.local.reactive import LocalGoal, scan_xy, steer
from navlab.local.registry import register
from navlab.robot.model import Command, RobotSpec, State

__all__ = ["PotentialController", "RimClearance"]

_FULL = 0.5   # metres from the goal where the attraction alone still drives at full speed


class RimClearance:
    """A clearance source measured from the robot's rim: ``rho - radius`` (metres).

    Wraps a :class:`~navlab.cspace.potential.PointObstacles` (metres) or a
    :class:`~navlab.cspace.potential.GridClearance` with its map's frame (cells, ``y``
    down the rows), so that the shared field repels on the robot's clearance.

    Examples
    --------
    >>> src = RimClearance(PointObstacles([(1.0, 0.0)]), 0.25)
    >>> rho, away = src.distance([(0.0, 0.0)])
    >>> rho.tolist(), away.tolist()
    ([0.75], [[-1.0, 0.0]])
    """

    def __init__(self, source: Any, radius: float, frame: Any = None) -> None:
        self.source = source
        self.radius = float(radius)
        self.frame = frame
        if hasattr(source, "within") and frame is None:
            self.within = self._within

    def distance(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Clearance (at least 1 mm) and the unit vector away from the nearest obstacle."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if self.frame is None:
            rho, away = self.source.distance(p)
        else:
            f = self.frame
            rho, away = self.source.distance(f.to_cell(p))
            rho = rho * f.res
            away = away * np.array([1.0, -1.0])    # the cell frame's y runs down
        return np.maximum(rho - self.radius, 1e-3), away

    def _within(self, points: ArrayLike, rho0: float
                ) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        out = []
        for d, a in self.source.within(points, rho0 + self.radius):
            out.append((np.maximum(d - self.radius, 1e-3), a))
        return out


@register
class PotentialController(Controller):
    """Attractive and repulsive potentials on the scan or the known map (see the module notes).

    Set in a scenario as ``controller.params``.

    Parameters
    ----------
    zeta, d_star : float
        Attractive gain and the distance (m) where the quadratic turns conic.
    eta, rho0 : float
        Repulsive gain (per radian of view with ``combine: sum`` on the scan) and
        the influence distance (m, from the rim).
    combine : {"sum", "nearest"}
    source : {"scan", "map"}
    speed : float
        Top speed, m/s (0: the robot's).
    stall_time, stall_radius : float
        The local-minimum test: seconds of positions within metres of their centroid.
    safety_margin : float
        Metres beyond the radius that the safety guard keeps.
    lookahead : float
        Metres along the global path to the attraction's goal, when there is one.
    """

    name: ClassVar[str] = "potential"
    summary: ClassVar[str] = ("potential fields (Khatib 1986) on the scan or the known map; "
                              "stops and reports local minima")
    defaults: ClassVar[dict[str, Any]] = {
        "zeta": 1.0,
        "d_star": 2.0,
        "eta": 0.2,
        "rho0": 1.0,
        "combine": "sum",
        "source": "scan",
        "speed": 0.0,
        "stall_time": 4.0,
        "stall_radius": 0.25,
        "safety_margin": 0.03,
        "lookahead": 1.0,
        "goal_power": 2.0,
    }
    choices: ClassVar[dict[str, tuple[str, ...]]] = {"combine": ("sum", "nearest"),
                                                     "source": ("scan", "map")}

    def __init__(self, robot: RobotSpec, params: Any = None) -> None:
        super().__init__(robot, params)
        p = self.params
        if p["source"] == "map" and p["combine"] == "sum":
            if params is not None and params.get("combine") == "sum":
                raise InvalidOption("controller.params.combine: the known map gives the "
                                    "nearest obstacle only; use combine: nearest with "
                                    "source: map")
            p["combine"] = "nearest"
        if not p["goal_power"] >= 0:
            raise InvalidOption("controller.params.goal_power must be a number >= 0, got "
                                f"{p['goal_power']!r}")
        for k in ("zeta", "d_star", "eta", "rho0", "stall_time", "stall_radius"):
            if p[k] <= 0:
                raise InvalidOption(f"controller.params.{k} must be a number > 0, got {p[k]!r}")

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run."""
        super().reset(goal, state)
        self._local = LocalGoal(self.params["lookahead"],
                                self.robot.radius + self.params["safety_margin"])
        self._history: deque[tuple[float, float]] = deque()
        self._grid: tuple[int, GridClearance] | None = None
        self.stall_at: tuple[float, float] | None = None

    def field(self, obs: Observation, goal: tuple[float, float] | None = None) -> PotentialField:
        """The potential field of this observation (towards ``goal``, or the local goal)."""
        p = self.params
        tgt = goal if goal is not None else self._local.target(obs, self.goal)
        eta = p["eta"]
        if p["source"] == "scan":
            pts = obs.scan.points()
            src: Any = RimClearance(PointObstacles(pts), self.robot.radius)
            a = obs.scan.angles
            if p["combine"] == "sum" and a.size > 1:
                eta = eta * float(a[1] - a[0])    # the angle one beam covers
        else:
            v = obs.known.version
            if self._grid is None or self._grid[0] != v:
                self._grid = (v, GridClearance(obs.known.grid))
            src = RimClearance(self._grid[1], self.robot.radius, obs.known.frame)
        # Ge and Cui's fading repulsion only toward the real goal (a local goal on the
        # path is no place to come to rest)
        gp = p["goal_power"] if math.dist(tgt, self.goal) < 1e-9 else 0.0
        return PotentialField(tgt, src, zeta=p["zeta"], d_star=p["d_star"], eta=eta,
                              rho0=p["rho0"], combine=p["combine"], goal_power=gp)

    def step(self, obs: Observation) -> Command:
        """One control period (see the module notes)."""
        p = self.params
        st = obs.state
        fld = self.field(obs)
        force = fld.force([(st.x, st.y)])[0]
        mag = float(np.hypot(force[0], force[1]))
        if self.record:
            self.last_debug = {"force": force.tolist()}
        window = max(round(p["stall_time"] / obs.dt), 2)
        self._history.append((st.x, st.y))
        while len(self._history) > window:
            self._history.popleft()
        if stalled(list(self._history), p["stall_radius"], window):
            pts = np.array(self._history)
            u = fld.value(pts)
            k = int(np.argmin(u))
            self.stall_at = (float(pts[k, 0]), float(pts[k, 1]))
            where = [round(self.stall_at[0], 4), round(self.stall_at[1], 4)]
            note = (f"local minimum of the potential at ({where[0]:.2f}, {where[1]:.2f}): "
                    f"{p['stall_time']:g} s within {p['stall_radius']:g} m")
            self.emit("local minimum", note, where=where)
            return Command(flag="stuck", note=note)
        ox, oy = scan_xy(obs)
        vmax = p["speed"] if p["speed"] > 0 else self.robot.max_speed
        speed = vmax * min(1.0, mag / (p["zeta"] * _FULL))
        head = math.atan2(force[1], force[0]) if mag > 1e-12 else st.theta
        return steer(self.robot, st, head, speed, obs.dt, ox, oy,
                     self.robot.radius + p["safety_margin"])

    def report(self) -> dict[str, Any]:
        """Where it stalled (a local minimum), if it did."""
        return {"stall_at": list(self.stall_at) if self.stall_at else None,
                "source": self.params["source"], "combine": self.params["combine"]}
