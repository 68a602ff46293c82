r"""Robots: a holonomic disc and a differential-drive (unicycle) disc, with their limits.

Units are SI in the world frame (metres, seconds, radians; ``x`` right, ``y`` up,
heading counter-clockwise from ``+x``), as in ROS.

The control model is the one the Dynamic Window Approach assumes (Fox, Burgard and
Thrun 1997): at each control instant the controller commands a velocity; the robot
takes the admissible velocity nearest to it (within the limits, and within one
period's acceleration of the current velocity), holds it for the period, and moves
along the exact solution of its kinematics for that constant velocity:

* **differential drive** (unicycle) ``x' = v cos(theta)``, ``y' = v sin(theta)``,
  ``theta' = omega``: a circular arc of radius ``v / omega`` (a line when
  ``omega = 0``), integrated in closed form, never by Euler steps;
* **holonomic** (omnidirectional): the commanded velocity ``(vx, vy)`` is in the
  world frame and the centre moves in a straight line; ``omega`` turns the heading
  (where a range sensor looks) independently.

Both robots are discs of ``radius`` metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, NamedTuple

from navlab.core.errors import InvalidOption

__all__ = ["KINDS", "Command", "RobotSpec", "State", "apply_limits", "integrate", "motion"]

#: Robot kinds.
KINDS = ("diff-drive", "holonomic")


class State(NamedTuple):
    """Pose and velocity of a robot at one instant.

    Attributes
    ----------
    x, y : float
        Centre, metres (world frame).
    theta : float
        Heading, radians, in ``(-pi, pi]``.
    v : float
        Differential drive: forward speed, m/s (negative = reversing). Holonomic: the
        speed ``hypot(vx, vy)``.
    omega : float
        Turn rate, rad/s.
    vx, vy : float
        Velocity of the centre in the world frame, m/s (both kinds).
    """

    x: float
    y: float
    theta: float
    v: float = 0.0
    omega: float = 0.0
    vx: float = 0.0
    vy: float = 0.0


class Command(NamedTuple):
    """A velocity command (a ROS ``Twist``, with the frame fixed per robot kind).

    Attributes
    ----------
    v : float
        Differential drive: forward speed, m/s.
    omega : float
        Turn rate, rad/s (both kinds).
    vx, vy : float
        Holonomic: velocity in the world frame, m/s.
    flag : str or None
        What a controller wants the navigator to know, besides the command:
        ``"blocked"`` (an obstacle is on the way: re-plan), ``"stuck"``,
        ``"unreachable"`` (the goal cannot be reached), ``"goal"`` (the controller
        considers the goal reached).
    note : str
        Words for the report when ``flag`` is set (where, why).
    """

    v: float = 0.0
    omega: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    flag: str | None = None
    note: str = ""


def wrap_angle(a: float) -> float:
    """An angle in ``(-pi, pi]``.

    Examples
    --------
    >>> round(wrap_angle(3 * math.pi / 2), 6)
    -1.570796
    """
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


@dataclass(frozen=True)
class RobotSpec:
    """A round robot and its limits.

    Parameters
    ----------
    kind : {"diff-drive", "holonomic"}
    radius : float
        Metres.
    max_speed : float
        Largest forward speed (diff-drive) or speed ``|(vx, vy)|`` (holonomic), m/s.
    min_speed : float
        Diff-drive: smallest forward speed, m/s (negative allows reversing; default 0).
    max_omega : float
        Largest ``|omega|``, rad/s.
    max_accel : float
        Largest change of speed per second, m/s^2 (speeding up and braking alike;
        holonomic: of the velocity vector's length of change).
    max_alpha : float
        Largest change of ``omega`` per second, rad/s^2.

    Examples
    --------
    >>> RobotSpec(radius=0.2).stopping_distance(0.5, 0.0)
    0.125
    >>> RobotSpec(max_speed=-1)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: robot.max_speed must be a number > 0, got -1
    """

    kind: str = "diff-drive"
    radius: float = 0.15
    max_speed: float = 0.5
    min_speed: float = 0.0
    max_omega: float = 1.5
    max_accel: float = 1.0
    max_alpha: float = 3.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidOption(f"robot.kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        for f in fields(self):
            if f.name in ("kind", "min_speed"):
                continue
            _positive(getattr(self, f.name), f"robot.{f.name}")
        ms = self.min_speed
        if isinstance(ms, bool) or not isinstance(ms, (int, float)) or not math.isfinite(ms):
            raise InvalidOption(f"robot.min_speed must be a number, got {ms!r}")
        if ms > self.max_speed:
            raise InvalidOption(
                f"robot.min_speed {ms} must not exceed robot.max_speed {self.max_speed}")

    @property
    def holonomic(self) -> bool:
        """Whether the robot moves in any direction (else it is a unicycle)."""
        return self.kind == "holonomic"

    def stopping_distance(self, v: float, omega: float) -> float:
        """Distance (m) to stop from ``(v, omega)`` braking at the limits along the same curve.

        Speed and turn rate fall to zero together (so the curvature, and the path, stay
        the same) in ``t_s = max(|v| / max_accel, |omega| / max_alpha)``; the robot
        covers ``|v| t_s / 2``.
        """
        ts = max(abs(v) / self.max_accel, abs(omega) / self.max_alpha)
        return 0.5 * abs(v) * ts

    def to_dict(self) -> dict[str, Any]:
        """The fields, as the scenario file writes them."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _positive(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            math.isfinite(value) and value > 0):
        raise InvalidOption(f"{name} must be a number > 0, got {value!r}")
    return float(value)


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def apply_limits(spec: RobotSpec, state: State, cmd: Command, dt: float) -> Command:
    """The velocity the robot actually takes for the next period.

    Within the velocity limits and within one period's acceleration of the current
    velocity (the dynamic window); the nearest such velocity to the command.

    Examples
    --------
    >>> spec = RobotSpec(max_speed=1.0, max_accel=0.5)
    >>> apply_limits(spec, State(0, 0, 0), Command(v=1.0), 0.1).v    # 0.5 m/s^2 x 0.1 s
    0.05
    """
    om = _clamp(cmd.omega, max(-spec.max_omega, state.omega - spec.max_alpha * dt),
                min(spec.max_omega, state.omega + spec.max_alpha * dt))
    if not spec.holonomic:
        v = _clamp(cmd.v, max(spec.min_speed, state.v - spec.max_accel * dt),
                   min(spec.max_speed, state.v + spec.max_accel * dt))
        return Command(v=v, omega=om)
    # holonomic: speed limit, then the change of velocity limited in length
    vx, vy = cmd.vx, cmd.vy
    s = math.hypot(vx, vy)
    if s > spec.max_speed:
        vx, vy = vx * spec.max_speed / s, vy * spec.max_speed / s
    dx, dy = vx - state.vx, vy - state.vy
    dv = math.hypot(dx, dy)
    cap = spec.max_accel * dt
    if dv > cap:
        vx, vy = state.vx + dx * cap / dv, state.vy + dy * cap / dv
    return Command(v=math.hypot(vx, vy), omega=om, vx=vx, vy=vy)


def motion(spec: RobotSpec, state: State, cmd: Command) -> tuple[float, float, float]:
    """The centre's path for a held command as ``(heading, speed, turn rate)`` (world frame).

    For :mod:`navlab.geometry.sweep`: the centre moves from ``(state.x, state.y)``
    along an arc (``turn rate != 0``) or a line in direction ``heading`` at
    ``speed`` m/s.
    """
    if spec.holonomic:
        return math.atan2(cmd.vy, cmd.vx), math.hypot(cmd.vx, cmd.vy), 0.0
    return state.theta, cmd.v, cmd.omega


def integrate(spec: RobotSpec, state: State, cmd: Command, t: float) -> State:
    """The state after holding ``cmd`` (already within the limits) for ``t`` seconds.

    Exact: the unicycle's closed-form arc (``omega != 0``) or line; the holonomic
    robot's straight line.

    Examples
    --------
    A quarter turn at 1 m/s and 1 rad/s from the origin facing ``+x`` ends at
    ``(1, 1)`` facing ``+y``:

    >>> s = integrate(RobotSpec(max_speed=2), State(0, 0, 0), Command(v=1, omega=1), math.pi / 2)
    >>> [round(a, 9) for a in s[:3]]
    [1.0, 1.0, 1.570796327]
    """
    th0 = state.theta
    th = wrap_angle(th0 + cmd.omega * t)
    if spec.holonomic:
        return State(state.x + cmd.vx * t, state.y + cmd.vy * t, th,
                     math.hypot(cmd.vx, cmd.vy), cmd.omega, cmd.vx, cmd.vy)
    v, w = cmd.v, cmd.omega
    # The arc's chord, written without the cancellation of (v / w) (sin(th0 + w t) -
    # sin(th0)) at small w: the chord is v t sinc(w t / 2) long, at th0 + w t / 2.
    half = 0.5 * w * t
    chord = v * t * (math.sin(half) / half if half != 0.0 else 1.0)
    x = state.x + chord * math.cos(th0 + half)
    y = state.y + chord * math.sin(th0 + half)
    return State(x, y, th, v, w, v * math.cos(th), v * math.sin(th))
