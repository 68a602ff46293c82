r"""The local layer's interface: what a controller sees and what it answers.

As in Navigation2 (``nav2_core/controller.hpp``), the global planner and the
controller meet only at the path. A controller is a small object:

* built with the robot's limits and its own parameters;
* :meth:`Controller.reset` with the goal (and the start state) before a run;
* :meth:`Controller.step` once per control period with an :class:`Observation` (time,
  state, the scan, the bumper, the robot's known map, the goal, the global path when
  there is one) and returns a :class:`~navlab.robot.model.Command`.

The navigator owns the loop, the world owns the truth, and neither knows which
controller it drives. A controller may set ``Command.flag`` to tell the navigator
something (``"blocked"``: re-plan; ``"stuck"``; ``"unreachable"``), and
:meth:`Controller.emit` events for the run's record (a Bug's hit and leave points, a
potential field's local minimum): the navigator logs them with the time of the step.

:class:`PathCursor` is the one way a controller (or the navigator) follows a path:
the closest point, the progress along it and a lookahead point.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.core.suggest import did_you_mean
from navlab.local import _path
from navlab.perception.known_map import KnownMap
from navlab.perception.prediction import Moving
from navlab.robot.model import Command, RobotSpec, State
from navlab.robot.scan import Scan

__all__ = ["Controller", "Observation", "PathCursor", "check_params"]


class Observation(NamedTuple):
    """Everything a controller may use at one control instant.

    Attributes
    ----------
    t : float
        Seconds since the start.
    state : State
        Pose and velocity (the robot's own odometry: exact here).
    scan : Scan
        The range scan taken now.
    contact : bool
        The bumper.
    known : KnownMap
        The robot's map, updated with this scan.
    goal : (float, float)
        Metres.
    path : ndarray of float64, shape (n, 2), or None
        The global plan in metres (start to goal), ``None`` without a planner.
    path_version : int
        Counts the plans; a controller resets its path state when it changes.
    dt : float
        The control period, seconds.
    moving : Moving
        The moving obstacles as predicted now
        (:class:`~navlab.perception.prediction.Moving`: centres, velocities, radii
        growing with the time ahead); empty when the navigator predicts nothing. The
        known map does not hold them: a controller that ignores ``moving`` sees only
        their scan returns.
    """

    t: float
    state: State
    scan: Scan
    contact: bool
    known: KnownMap
    goal: tuple[float, float]
    path: NDArray[np.float64] | None
    path_version: int
    dt: float
    moving: Moving = Moving.empty()


def check_params(name: str, given: Mapping[str, Any] | None,
                 defaults: Mapping[str, Any],
                 choices: Mapping[str, tuple[str, ...]] | None = None) -> dict[str, Any]:
    """Merge ``given`` over ``defaults``, checking names and types (errors name the key).

    A default's type fixes the value's: a float takes any number, an int an integer,
    a bool a bool, a string one of ``choices[key]``.

    Examples
    --------
    >>> check_params("dwa", {"horizon": 2}, {"horizon": 3.0, "v_samples": 20})
    {'horizon': 2.0, 'v_samples': 20}
    >>> check_params("dwa", {"horizn": 2}, {"horizon": 3.0})
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: controller.params.horizn: dwa has no such parameter; ...
    """
    out = dict(defaults)
    choices = choices or {}
    for key, value in (given or {}).items():
        where = f"controller.params.{key}"
        if key not in defaults:
            hint = did_you_mean(key, defaults)
            raise InvalidOption(f"{where}: {name} has no such parameter; it takes "
                                f"{', '.join(sorted(defaults))}"
                                + (f"; {hint}" if hint else ""))
        d = defaults[key]
        if isinstance(d, bool):
            if not isinstance(value, bool):
                raise InvalidOption(f"{where} must be true or false, got {value!r}")
        elif isinstance(d, int):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InvalidOption(f"{where} must be an integer >= 1, got {value!r}")
        elif isinstance(d, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value) and value >= 0):
                raise InvalidOption(f"{where} must be a number >= 0, got {value!r}")
            value = float(value)
        elif isinstance(d, str):
            allowed = choices.get(key, ())
            if value not in allowed:
                raise InvalidOption(f"{where} must be one of {', '.join(allowed)}, got {value!r}")
        out[key] = value
    return out


class Controller:
    """Base class of the local controllers (see the module notes).

    Subclasses set :attr:`name`, :attr:`summary`, :attr:`defaults` (parameters and
    their defaults, whose types are checked) and :attr:`choices` (allowed values of
    string parameters), and implement :meth:`step`.
    """

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    defaults: ClassVar[dict[str, Any]] = {}
    choices: ClassVar[dict[str, tuple[str, ...]]] = {}
    #: whether it needs a global path (it then follows the straight line to the goal
    #: when run without a planner)
    follows_path: ClassVar[bool] = False
    #: whether it has its own termination rule (the Bugs): run without a planner, the
    #: navigator then counts it stuck only when it stops moving, not when it makes no
    #: progress towards the goal
    judges_progress: ClassVar[bool] = False
    #: whether it checks its commands against the predicted moving obstacles itself
    #: (DWA, VO, ORCA); the others are guarded by :meth:`act`
    plans_in_time: ClassVar[bool] = False
    #: the guard's look-ahead (:func:`navlab.local.yielding.yield_command`): seconds
    #: the command is held, seconds standing after the stop, metres of margin
    yield_hold: ClassVar[float] = 1.0
    yield_buffer: ClassVar[float] = 1.0
    yield_margin: ClassVar[float] = 0.05

    def __init__(self, robot: RobotSpec, params: Mapping[str, Any] | None = None) -> None:
        self.robot = robot
        self.params = check_params(self.name, params, self.defaults, self.choices)
        self.goal: tuple[float, float] = (0.0, 0.0)
        #: what the last step computed, for pictures (set when ``record`` is on)
        self.record = False
        self.last_debug: dict[str, Any] | None = None
        self._events: list[dict[str, Any]] = []
        self._yields = 0
        self._yielding = False

    def reset(self, goal: tuple[float, float], state: State) -> None:
        """Start a run towards ``goal`` (metres) from ``state``."""
        self.goal = (float(goal[0]), float(goal[1]))
        self._events = []
        self._yields = 0
        self._yielding = False

    def cost_to_go(self, x: float, y: float) -> float | None:
        """Metres still to go from ``(x, y)`` by the controller's own measure, if it has one.

        ``None`` (the default): it has none, and the navigator measures progress along
        the global path, or (without one) as the straight distance to the goal. The
        global DWA answers its navigation function's value: going round a wall away
        from the goal is progress.
        """
        return None

    def emit(self, kind: str, note: str = "", **extra: Any) -> None:
        """Record an event of this step for the run (``kind``, a note, JSON-able extras)."""
        self._events.append({"kind": kind, "note": note, **extra})

    def pop_events(self) -> list[dict[str, Any]]:
        """The events emitted since the last call (the navigator calls it after each step).

        Examples
        --------
        >>> from navlab.local.dwa.planner import DWA
        >>> c = DWA(RobotSpec())
        >>> c.emit("hit", "an obstacle", where=[1.0, 2.0])
        >>> c.pop_events(), c.pop_events()
        ([{'kind': 'hit', 'note': 'an obstacle', 'where': [1.0, 2.0]}], [])
        """
        out, self._events = self._events, []
        return out

    def step(self, obs: Observation) -> Command:  # pragma: no cover - abstract
        """The command for the next control period."""
        raise NotImplementedError

    def act(self, obs: Observation) -> Command:
        """:meth:`step`, guarded against the moving obstacles unless it plans in time.

        A controller that does not plan in time (:attr:`plans_in_time`) has its command
        replaced by braking when holding it would meet a predicted moving obstacle that
        braking now avoids (:func:`navlab.local.yielding.yield_command`); each time it
        starts to yield it emits a ``yield`` event, and :meth:`run_report` counts the
        periods it yielded.
        """
        cmd = self.step(obs)
        if self.plans_in_time or not len(obs.moving):
            self._yielding = False
            return cmd
        from navlab.local.yielding import yield_command

        out = yield_command(self.robot, obs.state, cmd, obs.moving, obs.dt,
                            hold=self.yield_hold, margin=self.yield_margin,
                            buffer=self.yield_buffer)
        if out.yielded:
            self._yields += 1
            if not self._yielding:
                self.emit("yield", f"to a moving obstacle, {out.meet_s:.1f} s away" if
                          math.isfinite(out.meet_s) else "to a moving obstacle")
        self._yielding = out.yielded
        return out.command

    def report(self) -> dict[str, Any]:
        """Controller-specific facts for the run's report (hit points, stalls, ...)."""
        return {}

    def run_report(self) -> dict[str, Any]:
        """:meth:`report`, and the periods the guard of :meth:`act` yielded (if not 0)."""
        out = dict(self.report())
        if self._yields:
            out["yield_periods"] = self._yields
        return out


class PathCursor:
    """Progress along a polyline path: closest point, remaining length, lookahead.

    The progress never moves backwards by more than ``window`` metres, so a path that
    passes near itself is followed in order.

    Examples
    --------
    >>> c = PathCursor(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]))
    >>> round(c.update((1.0, 0.2)), 9)    # 0.2 m off the path, 1 m along it
    0.2
    >>> c.lookahead(1.5).tolist(), c.remaining
    ([2.0, 0.5], 3.0)
    """

    def __init__(self, path: NDArray[np.float64], window: float = 1.0) -> None:
        p = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        if len(p) == 0:
            raise InvalidOption("a path needs at least one point")
        if len(p) == 1:
            p = np.vstack([p, p])
        self.points = np.ascontiguousarray(p)
        seg = np.hypot(*np.diff(p, axis=0).T)
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.total = float(self.cum[-1])
        self.s = 0.0
        self.window = float(window)

    def update(self, xy: tuple[float, float]) -> float:
        """Move the progress to the closest point to ``xy``; returns the distance to it."""
        s, dist = _path.project(self.points, self.cum, self.s, self.window, float(xy[0]),
                                float(xy[1]))
        self.s = max(self.s, s)
        return dist

    def point_at(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` (clamped to the path)."""
        return np.array(_path.point_at(self.points, self.cum, float(s)))

    def lookahead(self, distance: float) -> NDArray[np.float64]:
        """The point ``distance`` metres ahead of the progress (the goal at the end)."""
        return self.point_at(self.s + distance)

    def visible_target(self, xy: tuple[float, float], ahead: float, known: KnownMap,
                       radius: float = 0.0, step: float = 0.2) -> NDArray[np.float64]:
        """The farthest path point ahead that the robot can drive to in a straight line.

        At most ``ahead`` metres beyond the progress, reachable on the known map as is
        every point before it (sampled every ``step`` metres); at least the progress
        point.

        "Reach" means that a disc of ``radius`` metres sliding from ``xy`` to the point
        overlaps no obstacle (exactly: :mod:`navlab.geometry.sweep`). A heading target
        behind a corner, or one that the robot could only reach by brushing past the
        corner, would pull it into the wall; this one is always in the clear.
        """
        from navlab.geometry.sweep import TOL

        f = known.frame
        return np.array(_path.farthest_clear(
            np.ascontiguousarray(known.grid.occupancy), self.points, self.cum, self.s,
            min(self.s + ahead, self.total), step, float(xy[0]), float(xy[1]), f.ox, f.oy,
            f.res, radius, TOL))

    @property
    def remaining(self) -> float:
        """Path length from the progress to the end, metres."""
        return self.total - self.s
