r"""People who react: moving discs that walk their waypoints and avoid the robot.

A :class:`~navlab.sim.world.MovingDisc` follows a fixed schedule, whatever the robot
does. A :class:`ReactiveDisc` walks toward its waypoints at its preferred speed and
reacts, every control period, to the robot(s), to the other moving discs and to the
walls, with one of two behaviours:

``social-force``
    Helbing and Molnar's social force model (Phys. Rev. E 51, 1995): the acceleration
    is a drive toward the preferred velocity, ``(v0 e - v) / tau``, plus a repulsion
    ``A exp((r_ij - d_ij) / B) n_ij`` from each other agent (weighted by
    ``lambda + (1 - lambda) (1 + cos phi) / 2``, less for what is behind) and
    ``A_w exp((r_i - d_iw) / B_w) n_iw`` from the nearest wall; the speed is capped
    at 1.3 ``v0`` (Helbing and Molnar's maximal speed).
``orca``
    Optimal reciprocal collision avoidance (van den Berg, Guy, Lin and Manocha 2011),
    the same half-planes and linear program as the ``orca`` controller
    (:mod:`navlab.local.velocity`): it takes half the avoidance against other people
    who react (it expects them to take the other half), all of it against the robot
    (which it cannot count on), against discs that follow a schedule and against the
    nearest wall point; the speed is capped at ``v0``.

All of them decide at the start of each period, from the state at that instant, and
hold their velocity over it (a piece of constant velocity, as the simulator's contact
test expects); the world steps them (:meth:`~navlab.sim.world.World.step_reactive`).
Nothing is random: a run stays a pure function of its scenario and seed. A disc keeps
its history, so that :meth:`ReactiveDisc.position` answers any time of the run so far
(pictures, the oracle's truth); beyond the last period it extrapolates the velocity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption

__all__ = ["BEHAVIOURS", "DEFAULTS", "MODES", "ReactiveDisc", "RobotDisc", "TracedDisc"]

#: what a moving disc does at its last waypoint: round again, back, or stay
MODES = ("loop", "bounce", "stop")

#: the behaviours a moving disc may have instead of a schedule
BEHAVIOURS = ("social-force", "orca")

#: each behaviour's parameters and their defaults (``behaviour_params`` overrides them)
DEFAULTS: dict[str, dict[str, float]] = {
    "social-force": {"tau": 0.5, "A": 2.1, "B": 0.3, "lambda": 0.35, "A_wall": 5.0,
                     "B_wall": 0.1, "reach": 3.0},
    "orca": {"time_horizon": 3.0, "reach": 4.0, "wall_horizon": 1.0},
}

#: a waypoint counts as reached within this distance, metres
ARRIVE = 0.25

#: ``(x, y, vx, vy, radius, reciprocal)``: what a reactive disc sees of another agent
Agent = tuple[float, float, float, float, float, bool]


class TracedDisc:
    """A disc whose motion is decided period by period and kept: pieces of constant velocity.

    :meth:`position` answers any time of the run so far (beyond the last piece it
    extrapolates the velocity); :meth:`pieces` gives the motion over an interval, as
    the simulator's contact test expects.
    """

    radius: float

    def _start(self, x: float, y: float) -> None:
        self._t = [0.0]                       # piece k holds from _t[k]
        self._xv = [(float(x), float(y), 0.0, 0.0)]   # its start and velocity

    def _piece(self, t: float) -> int:
        k = int(np.searchsorted(self._t, t, side="right")) - 1
        return min(max(k, 0), len(self._t) - 1)

    def position(self, t: float) -> NDArray[np.float64]:
        """Centre at ``t`` (s), metres: its history, extrapolated past the last period."""
        k = self._piece(t)
        x, y, vx, vy = self._xv[k]
        dt = t - self._t[k]
        return np.array([x + vx * dt, y + vy * dt])

    def velocity_at(self, t: float) -> tuple[float, float]:
        """Velocity just after ``t``, m/s."""
        return self._xv[self._piece(t)][2], self._xv[self._piece(t)][3]

    def pieces(self, t0: float, t1: float) -> list[tuple[float, float, float, float, float,
                                                          float]]:
        """The motion over ``[t0, t1]`` as linear pieces ``(ta, tb, qx, qy, ux, uy)``."""
        out = []
        k = self._piece(t0)
        t = t0
        while t < t1 - 1e-12:
            tb = self._t[k + 1] if k + 1 < len(self._t) else t1
            tb = min(max(tb, t), t1)
            q = self.position(t)
            _, _, vx, vy = self._xv[k]
            if tb > t:
                out.append((t, tb, float(q[0]), float(q[1]), vx, vy))
            t = tb
            k += 1
            if k >= len(self._t):
                if t < t1 - 1e-12:
                    q = self.position(t)
                    out.append((t, t1, float(q[0]), float(q[1]), vx, vy))
                break
        return out

    def _hold(self, t: float, p: Any, v: Any) -> None:
        """From ``t`` on: at ``p`` with velocity ``v`` (at ``t`` again: replaces the last)."""
        if t > self._t[-1] + 1e-12:
            self._t.append(float(t))
            self._xv.append((float(p[0]), float(p[1]), float(v[0]), float(v[1])))
        else:
            self._xv[-1] = (float(p[0]), float(p[1]), float(v[0]), float(v[1]))
            self._t[-1] = float(t)


class RobotDisc(TracedDisc):
    """Another robot, as a robot's world holds it: a disc that moves as that robot drives.

    Its own navigator decides each period; the fleet (:class:`~navlab.sim.navigator.Fleet`) tells
    the disc the period's motion (the chord of the arc driven, at most a few
    centimetres off it), so that the other robots' scans and contact tests see it.

    Examples
    --------
    >>> d = RobotDisc(0.2, (1.0, 1.0), name="robot-2")
    >>> d.drive(0.0, 0.1, (1.0, 1.0), (1.05, 1.0))
    >>> d.position(0.1).round(3).tolist(), [round(v, 3) for v in d.velocity_at(0.05)]
    ([1.05, 1.0], [0.5, 0.0])
    """

    velocity = None       # no constant velocity (as a waypoint disc)
    speed = 0.0

    def __init__(self, radius: float, start: Sequence[float], *, name: str = "robot") -> None:
        self.radius = float(radius)
        self.name = name
        self._start(start[0], start[1])

    @property
    def max_speed(self) -> float:
        """The fastest it has gone so far, m/s."""
        return max(math.hypot(vx, vy) for _x, _y, vx, vy in self._xv)

    def drive(self, t: float, dt: float, p0: Sequence[float], p1: Sequence[float]) -> None:
        """Over ``[t, t + dt]`` it goes from ``p0`` to ``p1`` (metres) at constant velocity."""
        self._hold(t, p0, ((p1[0] - p0[0]) / dt, (p1[1] - p0[1]) / dt))

    def __repr__(self) -> str:
        return f"RobotDisc({self.name!r}, {self.radius} m)"


class ReactiveDisc(TracedDisc):
    """A person who walks waypoints and reacts to the robot (see the module notes).

    Parameters
    ----------
    radius : float
        Metres.
    waypoints : sequence of (x, y)
        Metres: where it starts, then where it walks, in order.
    speed : float
        Its preferred speed, m/s.
    mode : {"loop", "bounce", "stop"}
        At the last waypoint: on to the first again, back the way it came, or stay.
    behaviour : {"social-force", "orca"}
    start_time : float
        Seconds it stands at the first waypoint before walking.
    params : mapping, optional
        The behaviour's parameters (:data:`DEFAULTS`).

    Examples
    --------
    Alone in an open room it walks straight to its goal, at its preferred speed once it
    has got going (the drive relaxes the velocity in ``tau`` = 0.5 s):

    >>> d = ReactiveDisc(0.25, ((0.0, 0.0), (4.0, 0.0)), 0.5, mode="stop")
    >>> for k in range(120):
    ...     d.step(0.1 * k, 0.1, [], None)
    >>> [round(float(c), 2) for c in d.velocity_at(3.0)], float(d.position(3.0)[1])
    ([0.5, 0.0], 0.0)
    >>> bool(4.0 - 0.25 <= d.position(12.0)[0] <= 4.0)
    True
    """

    velocity = None     # no constant velocity: a route (as MovingDisc's waypoint discs)

    def __init__(self, radius: float, waypoints: Sequence[Sequence[float]], speed: float, *,
                 mode: str = "loop", behaviour: str = "social-force", start_time: float = 0.0,
                 params: dict[str, float] | None = None) -> None:
        if behaviour not in BEHAVIOURS:
            raise InvalidOption(f"behaviour must be one of {', '.join(BEHAVIOURS)}, "
                                f"got {behaviour!r}")
        if mode not in MODES:
            raise InvalidOption(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        pts = tuple((float(p[0]), float(p[1])) for p in waypoints)
        if len(pts) < 2 or not speed > 0:
            raise InvalidOption("a reactive disc needs two or more waypoints and a speed > 0")
        unknown = set(params or {}) - set(DEFAULTS[behaviour])
        if unknown:
            raise InvalidOption(f"unknown {behaviour} parameter {sorted(unknown)[0]!r}; "
                                f"known: {', '.join(sorted(DEFAULTS[behaviour]))}")
        self.radius = float(radius)
        self.waypoints = pts
        self.speed = float(speed)
        self.mode = mode
        self.behaviour = behaviour
        self.start_time = float(start_time)
        self.params = {**DEFAULTS[behaviour], **(params or {})}
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Back at the first waypoint at t = 0, standing, its history forgotten."""
        x, y = self.waypoints[0]
        self._start(x, y)
        self._target = 1
        self._step = 1                        # +1 forward, -1 back (bounce)
        self._done = False

    def fresh(self) -> ReactiveDisc:
        """A copy at the start (each run walks its own)."""
        return ReactiveDisc(self.radius, self.waypoints, self.speed, mode=self.mode,
                            behaviour=self.behaviour, start_time=self.start_time,
                            params={k: v for k, v in self.params.items()
                                    if DEFAULTS[self.behaviour][k] != v})

    @property
    def max_speed(self) -> float:
        """The fastest it goes, m/s (the social force's cap is 1.3 times the preferred)."""
        return self.speed * (1.3 if self.behaviour == "social-force" else 1.0)

    # ------------------------------------------------------------------ decide
    def _goal(self, p: NDArray[np.float64]) -> NDArray[np.float64] | None:
        """The waypoint it walks to (moved on when reached); ``None``: it has arrived."""
        n = len(self.waypoints)
        for _ in range(n + 1):
            if self._done:
                return None
            g = np.asarray(self.waypoints[self._target], dtype=np.float64)
            if math.hypot(*(g - p)) > ARRIVE:
                return g
            if self.mode == "loop":
                self._target = (self._target + 1) % n
            elif self.mode == "bounce":
                if not 0 <= self._target + self._step < n:
                    self._step = -self._step
                self._target += self._step
            elif self._target + 1 < n:
                self._target += 1
            else:
                self._done = True
        return None

    def step(self, t: float, dt: float, agents: Sequence[Agent],
             wall: tuple[float, float, float] | None) -> None:
        """Decide the velocity for ``[t, t + dt]`` and add it to the history.

        ``agents``: the others, ``(x, y, vx, vy, radius, reciprocal)`` (``reciprocal``:
        whether they avoid too, for ORCA's share); ``wall``: the nearest wall point and
        its distance from the centre ``(wx, wy, d)``, or ``None`` if beyond reach.
        """
        p = self.position(t)
        v = np.asarray(self.velocity_at(t), dtype=np.float64)
        goal = None if t < self.start_time else self._goal(p)
        if goal is None:
            pref = np.zeros(2)
        else:
            e = goal - p
            d = float(np.hypot(*e))
            # slow down on the last metre of a route that stops there
            v0 = self.speed * (min(1.0, d) if (self.mode == "stop"
                                               and self._target == len(self.waypoints) - 1)
                               else 1.0)
            pref = e / max(d, 1e-9) * v0
        if self.behaviour == "social-force":
            new = self._social_force(p, v, pref, agents, wall, dt)
        else:
            new = self._orca(p, v, pref, agents, wall, dt)
        # never into a wall: drop the part of the velocity toward it at contact
        if wall is not None:
            wx, wy, dw = wall
            n = np.array([p[0] - wx, p[1] - wy]) / max(dw, 1e-9)      # away from the wall
            toward = -float(new @ n)
            if toward > 0 and dw - toward * dt < self.radius:
                new = new + n * (toward - max(dw - self.radius, 0.0) / dt)
        self._hold(t, p, new)           # the period's piece: from where it is at t

    def _social_force(self, p: NDArray[np.float64], v: NDArray[np.float64],
                      pref: NDArray[np.float64], agents: Sequence[Agent],
                      wall: tuple[float, float, float] | None, dt: float) -> NDArray[np.float64]:
        q = self.params
        f = (pref - v) / q["tau"]
        speed = float(np.hypot(*v))
        heading = v / speed if speed > 1e-9 else (pref / max(float(np.hypot(*pref)), 1e-9))
        for x, y, _vx, _vy, r, _rec in agents:
            d_vec = p - np.array([x, y])
            d = float(np.hypot(*d_vec))
            if d > q["reach"] or d < 1e-9:
                continue
            n = d_vec / d
            cos_phi = float(-n @ heading)           # the other ahead: cos phi = 1
            w = q["lambda"] + (1.0 - q["lambda"]) * (1.0 + cos_phi) / 2.0
            f = f + q["A"] * math.exp((self.radius + r - d) / q["B"]) * w * n
        if wall is not None:
            wx, wy, dw = wall
            if dw > 1e-9:
                n = (p - np.array([wx, wy])) / dw
                f = f + q["A_wall"] * math.exp((self.radius - dw) / q["B_wall"]) * n
        new = v + f * dt
        s = float(np.hypot(*new))
        cap = 1.3 * self.speed
        return new * (cap / s) if s > cap else new

    def _orca(self, p: NDArray[np.float64], v: NDArray[np.float64], pref: NDArray[np.float64],
              agents: Sequence[Agent], wall: tuple[float, float, float] | None,
              dt: float) -> NDArray[np.float64]:
        from navlab.local.velocity.geometry import orca_lines
        from navlab.local.velocity.lp import solve

        q = self.params
        rows = [(x - p[0], y - p[1], vx, vy, r + self.radius, q["time_horizon"],
                 0.5 if rec else 1.0)
                for x, y, vx, vy, r, rec in agents
                if math.hypot(x - p[0], y - p[1]) <= q["reach"]]
        if wall is not None:
            wx, wy, _dw = wall
            rows.append((wx - p[0], wy - p[1], 0.0, 0.0, self.radius, q["wall_horizon"], 1.0))
        if not rows:
            return pref
        a = np.asarray(rows, dtype=np.float64)
        lines = orca_lines((float(v[0]), float(v[1])), np.ascontiguousarray(a[:, :2]),
                           np.ascontiguousarray(a[:, 2:4]), np.ascontiguousarray(a[:, 4]),
                           np.zeros(len(a)), np.ascontiguousarray(a[:, 5]),
                           np.ascontiguousarray(a[:, 6]), dt)
        res: Any = solve(lines, self.speed, (float(pref[0]), float(pref[1])))
        return np.asarray(res.v, dtype=np.float64)

    def __repr__(self) -> str:
        return (f"ReactiveDisc({self.radius}, {len(self.waypoints)} waypoints, "
                f"{self.speed} m/s, {self.behaviour})")
