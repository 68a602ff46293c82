"""A car-like robot: the kinematic bicycle, with a rectangular footprint.

The pose is the middle of the rear axle, ``(x, y, theta)`` in the world frame (metres,
``y`` up, heading counter-clockwise from ``+x``). With speed ``v`` (negative in
reverse) and steering angle ``delta``, the kinematic bicycle (Rajamani 2012, ch. 2),
``x' = v cos(theta)``, ``y' = v sin(theta)``, ``theta' = v tan(delta) / L``, drives an
arc of radius ``L / tan(delta)`` (``L`` the wheelbase); held for a period
it is integrated in closed form (the unicycle's arc with ``omega = v tan(delta) / L``,
:func:`navlab.robot.model.integrate`). The least turning radius is
``L / tan(max_steer)``. Speed changes at most ``max_accel`` per second and the
steering angle at most ``max_steer_rate`` per second.

Examples
--------
>>> car = CarSpec()
>>> round(car.min_turn_radius, 4), car.footprint.spec
(0.9283, 'rect:1,0.5,0.3')
>>> s = car.step(CarState(0.0, 0.0, 0.0, v=0.5), v=0.5, steer=0.0, dt=2.0)
>>> round(s.x, 9), s.y
(1.0, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, NamedTuple

from navlab.core.errors import InvalidOption
from navlab.geometry.footprint import Footprint
from navlab.robot.model import wrap_angle

__all__ = ["CarSpec", "CarState"]


class CarState(NamedTuple):
    """Pose of the rear axle's middle, speed (negative: reverse) and steering angle."""

    x: float
    y: float
    theta: float
    v: float = 0.0
    steer: float = 0.0


@dataclass(frozen=True)
class CarSpec:
    """A car: its size, its steering and its limits (metres, seconds, degrees).

    Parameters
    ----------
    length, width : float
        The body, metres.
    rear_overhang : float
        From the back of the body to the rear axle (the pose point), metres.
    wheelbase : float
        From the rear axle to the front axle, metres.
    max_steer_deg : float
        The largest steering angle, degrees (< 90).
    max_speed : float
        Forward, m/s.
    max_reverse_speed : float
        In reverse, m/s (0: never reverses).
    max_accel : float
        m/s^2, speeding up and braking alike.
    max_steer_rate_deg : float
        Degrees per second.
    """

    length: float = 1.0
    width: float = 0.5
    rear_overhang: float = 0.2
    wheelbase: float = 0.65
    max_steer_deg: float = 35.0
    max_speed: float = 0.5
    max_reverse_speed: float = 0.3
    max_accel: float = 0.5
    max_steer_rate_deg: float = 60.0

    kind = "car"

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise InvalidOption(f"robot.{f.name} must be a number, got {v!r}")
            zero_ok = f.name in ("rear_overhang", "max_reverse_speed")
            if not (v >= 0 if zero_ok else v > 0):
                raise InvalidOption(f"robot.{f.name} must be a number "
                                    f"{'>= 0' if zero_ok else '> 0'}, got {v!r}")
        if self.max_steer_deg >= 89.0:
            raise InvalidOption(f"robot.max_steer_deg must be below 89, got {self.max_steer_deg!r}")
        if self.rear_overhang >= self.length:
            raise InvalidOption(f"robot.rear_overhang {self.rear_overhang:g} must be shorter "
                                f"than robot.length {self.length:g}")

    @property
    def holonomic(self) -> bool:
        """A car never moves sideways."""
        return False

    @property
    def min_turn_radius(self) -> float:
        """The least turning radius of the rear axle's middle, metres."""
        return self.wheelbase / math.tan(math.radians(self.max_steer_deg))

    @property
    def footprint(self) -> Footprint:
        """The body as a rectangle about the rear axle (``x`` forward, metres)."""
        return self.grown(0.0)

    def grown(self, margin: float) -> Footprint:
        """The body grown by ``margin`` metres on every side (the planner's slack)."""
        return Footprint.rect(self.length + 2.0 * margin, self.width + 2.0 * margin,
                              self.length / 2.0 - self.rear_overhang)

    @property
    def radius(self) -> float:
        """The circumscribed radius about the pose point (what people keep away from)."""
        return self.footprint.circumscribed_radius

    @property
    def max_steer(self) -> float:
        """Radians."""
        return math.radians(self.max_steer_deg)

    def limits(self, state: CarState, v: float, steer: float, dt: float) -> tuple[float, float]:
        """The speed and steering angle the car takes for the next ``dt`` seconds."""
        lo, hi = -self.max_reverse_speed, self.max_speed
        dv = self.max_accel * dt
        v = min(max(v, lo, state.v - dv), hi, state.v + dv)
        ds = math.radians(self.max_steer_rate_deg) * dt
        steer = min(max(steer, -self.max_steer, state.steer - ds), self.max_steer,
                    state.steer + ds)
        return v, steer

    def step(self, state: CarState, v: float, steer: float, dt: float) -> CarState:
        """Hold ``v`` and ``steer`` (within the limits) for ``dt`` seconds: the exact arc."""
        w = v * math.tan(steer) / self.wheelbase
        th0 = state.theta
        half = 0.5 * w * dt
        chord = v * dt * (math.sin(half) / half if half != 0.0 else 1.0)
        return CarState(state.x + chord * math.cos(th0 + half),
                        state.y + chord * math.sin(th0 + half),
                        wrap_angle(th0 + w * dt), v, steer)

    def to_dict(self) -> dict[str, Any]:
        """The fields, as the scenario file writes them (with ``kind: car``)."""
        return {"kind": "car", **{f.name: getattr(self, f.name) for f in fields(self)}}
