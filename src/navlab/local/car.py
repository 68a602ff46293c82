r"""Path tracking for cars, forward and in reverse: pure pursuit and Stanley.

A car's path from an (x, y, theta) planner is poses with a direction each (+1 forward,
-1 reverse); it splits at the cusps into *segments* driven one way. The tracker drives
one segment at a time: it follows it, slows down to stop at its end (a cusp or the
goal) no harder than ``max_accel``, and once stopped there takes the next.

* ``pure-pursuit`` (Coulter 1992) on the rear axle: the point ``lookahead`` metres
  ahead along the segment is reached on the arc of curvature
  ``kappa = 2 sin(alpha) / l_d`` (``alpha`` its bearing from the heading, ``l_d`` its
  distance); the steering angle is ``atan(L kappa)``. In reverse the same law in the
  frame of the car turned round (heading ``theta + pi``), and the angle's sign
  flipped, as the car backs along the arc.
* ``stanley`` (Thrun et al. 2006, Stanford's DARPA car) on the front axle:
  ``delta = psi + atan(k e / (k_soft + |v|))``, ``psi`` the heading error to the
  path's tangent, ``e`` the cross-track error of the front axle from the path the
  front axle should drive. In reverse the steered wheels trail, which Stanley's law
  does not allow for: it hands reverse segments to pure pursuit.

Both clamp the angle to the car's ``max_steer``; the car's own limits then apply
(:meth:`navlab.robot.car.CarSpec.limits`). Given the poses' times and speeds (a
trajectory, :func:`navlab.path.trajectory.time_parameterize`), the tracker follows it
in time: the speed is the reference's at the time plus ``lag_gain`` times the distance
the car is behind it (never faster than the stop at the segment's end allows).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.robot.car import CarSpec, CarState
from navlab.robot.model import wrap_angle

__all__ = ["CAR_CONTROLLERS", "CarTracker", "segments"]

#: the trackers a car scenario may name (``controller: {name: ...}``)
CAR_CONTROLLERS = ("pure-pursuit", "stanley")


def segments(directions: NDArray[np.int8]) -> list[tuple[int, int, int]]:
    """``(first, last, direction)`` of each run of one direction (indices into the poses).

    Consecutive segments share their cusp pose. ``directions[i]`` is the direction
    driven into pose ``i``.

    Examples
    --------
    >>> segments(np.array([1, 1, 1, -1, -1, 1]))
    [(0, 2, 1), (2, 4, -1), (4, 5, 1)]
    """
    d = np.asarray(directions)
    out = []
    start = 0
    for i in range(1, len(d)):
        if d[i] != d[i - 1] and i - 1 > start:
            out.append((start, i - 1, int(d[i - 1])))
            start = i - 1
    out.append((start, len(d) - 1, int(d[-1]) if len(d) > 1 else 1))
    return out


@dataclass
class CarTracker:
    """Drive a car along ``poses`` (metres, world frame) segment by segment.

    Parameters
    ----------
    car : CarSpec
    poses : ndarray, shape (n, 3)
    directions : ndarray of {+1, -1}, shape (n,)
    name : {"pure-pursuit", "stanley"}
    lookahead : float
        Pure pursuit's lookahead, metres (default: 0.6 times the least turning radius).
    gain : float
        Stanley's cross-track gain ``k`` (1/s).
    end_tolerance : float
        How close to a segment's end (metres) the car must stop before the next.
    """

    car: CarSpec
    poses: NDArray[np.float64]
    directions: NDArray[np.int8]
    name: str = "pure-pursuit"
    lookahead: float = 0.0
    gain: float = 2.0
    end_tolerance: float = 0.04
    #: the time of each pose (a trajectory, :mod:`navlab.path.trajectory`): the speed
    #: then follows the trajectory's, corrected by the car's lag behind its reference
    times: NDArray[np.float64] | None = None
    speeds: NDArray[np.float64] | None = None
    lag_gain: float = 1.0

    def __post_init__(self) -> None:
        if self.name not in CAR_CONTROLLERS:
            raise InvalidOption(f"controller.name must be one of {', '.join(CAR_CONTROLLERS)} "
                                f"for a car, got {self.name!r}")
        self.poses = np.asarray(self.poses, dtype=np.float64)
        self.segs = segments(np.asarray(self.directions))
        self.k = 0                        # the segment driven
        self.i = self.segs[0][0]          # progress: the nearest pose index on it
        if self.lookahead <= 0:
            self.lookahead = max(0.25, 0.6 * self.car.min_turn_radius)
        # arc length along the poses (the reference's progress, for a trajectory)
        self._s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(self.poses[:, :2],
                                                                     axis=0).T))])

    @property
    def done(self) -> bool:
        """Whether the last segment's end was reached."""
        return self.k >= len(self.segs)

    def cross_track(self, state: CarState) -> float:
        """Distance (m) from the rear axle to the nearest pose of the current segment."""
        if self.done:
            return 0.0
        a, b, _d = self.segs[self.k]
        p = self.poses[a:b + 1, :2]
        return float(np.min(np.hypot(p[:, 0] - state.x, p[:, 1] - state.y)))

    def _advance(self, state: CarState) -> tuple[int, int, int]:
        a, b, d = self.segs[self.k]
        p = self.poses
        # progress along the segment: the nearest pose within a short window ahead
        hi = min(b, self.i + 40)
        win = p[self.i:hi + 1, :2]
        j = int(np.argmin(np.hypot(win[:, 0] - state.x, win[:, 1] - state.y)))
        self.i = max(self.i, self.i + j)
        return a, b, d

    def command(self, state: CarState, dt: float, t: float | None = None
                ) -> tuple[float, float]:
        """The speed (signed) and steering angle for the next period (at time ``t``)."""
        car = self.car
        while not self.done:
            _a, b, d = self._advance(state)
            end = self.poses[b]
            to_end = math.hypot(end[0] - state.x, end[1] - state.y)
            # along-track distance left on the segment (the poses are dense)
            seg = self.poses[self.i:b + 1, :2]
            left = float(np.sum(np.hypot(*np.diff(seg, axis=0).T))) if len(seg) > 1 else 0.0
            if self.i >= b - 1:
                left = max(left, to_end) if not (d * ((state.x - end[0]) * math.cos(end[2])
                                                     + (state.y - end[1]) * math.sin(end[2]))
                                                > 0) else 0.0
            # the end is passed (along the end pose's heading, in this segment's direction)
            along = ((state.x - end[0]) * math.cos(end[2]) + (state.y - end[1]) * math.sin(end[2]))
            passed = d * along > 0.0
            if (to_end <= self.end_tolerance or passed) and abs(state.v) < 0.05:
                self.k += 1
                if not self.done:
                    self.i = self.segs[self.k][0]
                continue
            break
        if self.done:
            return 0.0, state.steer
        vmax = car.max_speed if d > 0 else car.max_reverse_speed
        if vmax <= 0:
            raise InvalidOption("the path reverses but robot.max_reverse_speed is 0")
        # stop at the segment's end: v^2 <= 2 a s, and creep the last few centimetres
        v = min(vmax, math.sqrt(2.0 * car.max_accel * max(left - self.end_tolerance / 2, 0.0))
                + 0.02)
        if passed and to_end <= 2 * self.end_tolerance:
            v = 0.0
        if self.times is not None and self.speeds is not None and t is not None:
            # time-indexed: the reference's speed, plus the lag behind where it is
            k = int(np.searchsorted(self.times, t + dt, side="right")) - 1
            k = min(max(k, 0), len(self.times) - 1)
            lag = float(self._s[k] - self._s[self.i])
            v = min(v, max(0.0, abs(float(self.speeds[k])) + self.lag_gain * lag))
        else:
            v = min(v, self._steering_cap(state, b, d))
        steer = self._pursuit(state, b, d) if self.name == "pure-pursuit" \
            else self._stanley(state, b, d)
        return d * v, max(-car.max_steer, min(car.max_steer, steer))

    def _steering_cap(self, state: CarState, b: int, d: int) -> float:
        """A speed at which the steering turns in time to each angle the path ahead needs.

        At its rate, by the time the car gets there: a path of arcs changes curvature at
        once; the wheels cannot.
        """
        car = self.car
        rate = math.radians(car.max_steer_rate_deg)
        p = self.poses
        cap = math.inf
        s = math.hypot(p[self.i, 0] - state.x, p[self.i, 1] - state.y)
        horizon = 2.0 * self.lookahead
        for j in range(self.i, b):
            ds = math.hypot(p[j + 1, 0] - p[j, 0], p[j + 1, 1] - p[j, 1])
            if ds < 1e-9:
                continue
            kappa = wrap_angle(p[j + 1, 2] - p[j, 2]) / ds       # per metre driven
            need = math.atan(d * car.wheelbase * kappa)
            t_need = abs(need - state.steer) / rate
            if t_need > 1e-6:   # a tenth of a metre late is allowed
                cap = min(cap, max(0.05, (s + 0.1) / t_need))
            s += ds
            if s > horizon:
                break
        return cap

    def _target(self, b: int, ld: float, x: float, y: float) -> NDArray[np.float64]:
        p = self.poses
        for j in range(self.i, b + 1):
            if math.hypot(p[j, 0] - x, p[j, 1] - y) >= ld:
                return p[j]
        # past the end: a point beyond it along its heading (the segment's direction)
        end = p[b]
        d = self.segs[self.k][2]
        return np.array([end[0] + d * ld * math.cos(end[2]), end[1] + d * ld * math.sin(end[2]),
                         end[2]])

    def _pursuit(self, state: CarState, b: int, d: int) -> float:
        tx, ty, _ = self._target(b, self.lookahead, state.x, state.y)
        heading = state.theta if d > 0 else state.theta + math.pi
        alpha = wrap_angle(math.atan2(ty - state.y, tx - state.x) - heading)
        ld = max(math.hypot(tx - state.x, ty - state.y), 1e-6)
        kappa = 2.0 * math.sin(alpha) / ld
        return math.atan(self.car.wheelbase * kappa) * (1 if d > 0 else -1)

    def _stanley(self, state: CarState, b: int, d: int) -> float:
        if d < 0:   # the steered wheels trail in reverse, which Stanley's law assumes not
            return self._pursuit(state, b, d)
        car = self.car
        fx = state.x + car.wheelbase * math.cos(state.theta)
        fy = state.y + car.wheelbase * math.sin(state.theta)
        a = self.segs[self.k][0]
        p = self.poses[a:b + 1]
        # the path under the front axle: the rear axle's path shifted by the wheelbase
        jj = int(np.argmin(np.hypot(p[:, 0] + car.wheelbase * np.cos(p[:, 2]) - fx,
                                    p[:, 1] + car.wheelbase * np.sin(p[:, 2]) - fy)))
        px = p[jj, 0] + car.wheelbase * math.cos(p[jj, 2])
        py = p[jj, 1] + car.wheelbase * math.sin(p[jj, 2])
        pth = p[jj, 2]
        # the front axle's path runs at atan(L kappa) to the rear axle's heading: its
        # tangent is the heading Stanley's law steers the wheels to
        j2 = min(jj + 1, len(p) - 1)
        j1 = max(j2 - 1, 0)
        ds = math.hypot(p[j2, 0] - p[j1, 0], p[j2, 1] - p[j1, 1])
        kappa = wrap_angle(p[j2, 2] - p[j1, 2]) / ds if ds > 1e-9 else 0.0
        psi = wrap_angle(pth + math.atan(car.wheelbase * kappa) - state.theta)
        # signed cross-track error: positive when the axle is left of the path
        e = -(fx - px) * math.sin(pth) + (fy - py) * math.cos(pth)
        return psi + math.atan2(-self.gain * e, 0.5 + abs(state.v))
