r"""Sensors: a 2D range scanner (a laser scan) and a contact sensor (a bumper).

The scanner sits at the robot's centre. Each beam is cast exactly on the *true* grid
(the traversal of :mod:`navlab.geometry.raycast`, proper crossings: a beam returns
where it enters a blocked square, and a beam that only grazes a corner point, a line
being infinitely thin, passes; so every return lies on the face of the square it
entered) and against the moving discs (ray-circle intersection), at the instant of
the scan. Gaussian range noise
from the run's seeded generator is added to every return; a beam with no obstacle
within ``max_range`` returns ``inf`` (ROS: a range above ``range_max``), and a beam
whose obstacle is nearer than ``min_range`` returns ``nan``: no reading (ROS: a range
below ``range_min``, which consumers discard; a TurtleBot3's LDS sees nothing nearer
than 0.12 m). Such a beam tells nothing, neither an obstacle nor free space.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.geometry.raycast import EPS, _first_hits
from navlab.geometry.sweep import ray_disc_distance
from navlab.robot.scan import Scan
from navlab.sim.world import World

__all__ = ["Bumper", "RangeScanner"]


def _number(value: Any, name: str, *, lo: float, strict: bool, hi: float = math.inf) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if strict else value >= lo) and value <= hi
    if not ok:
        rel = ">" if strict else ">="
        rng = f"{rel} {lo:g}" + (f" and <= {hi:g}" if math.isfinite(hi) else "")
        raise InvalidOption(f"{name} must be a number {rng}, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class RangeScanner:
    """A planar laser scanner.

    Parameters
    ----------
    beams : int
        Number of beams (evenly spread over the field of view).
    fov : float
        Field of view, radians, ``(0, 2 pi]``; centred on the heading.
    max_range : float
        Metres.
    noise_std : float
        Standard deviation of the Gaussian range noise, metres (0: exact).
    min_range : float
        Metres, below ``max_range``: a return nearer than this (after the noise) is no
        reading, ``nan`` (default 0: every return is read).

    Examples
    --------
    >>> s = RangeScanner(beams=4)
    >>> s.angles().round(4).tolist()
    [-3.1416, -1.5708, 0.0, 1.5708]
    """

    beams: int = 360
    fov: float = 2.0 * math.pi
    max_range: float = 4.0
    noise_std: float = 0.0
    min_range: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.beams, bool) or not isinstance(self.beams, int) or self.beams < 1:
            raise InvalidOption(f"sensor.beams must be an integer >= 1, got {self.beams!r}")
        _number(self.fov, "sensor.fov", lo=0.0, strict=True, hi=2.0 * math.pi + 1e-9)
        _number(self.max_range, "sensor.max_range", lo=0.0, strict=True)
        _number(self.noise_std, "sensor.noise_std", lo=0.0, strict=False)
        _number(self.min_range, "sensor.min_range", lo=0.0, strict=False)
        if not self.min_range < self.max_range:
            raise InvalidOption(f"sensor.min_range must be below sensor.max_range "
                                f"({self.max_range:g} m), got {self.min_range!r}")

    def angles(self) -> NDArray[np.float64]:
        """Beam directions relative to the heading, radians."""
        if self.fov >= 2.0 * math.pi - 1e-9:
            return -math.pi + 2.0 * math.pi * np.arange(self.beams) / self.beams
        if self.beams == 1:
            return np.zeros(1)
        return np.linspace(-self.fov / 2, self.fov / 2, self.beams)

    def true_ranges(self, world: World, x: float, y: float, theta: float,
                    t: float) -> NDArray[np.float64]:
        """Exact ranges (m) of every beam, without noise; ``inf`` beyond ``max_range``."""
        f = world.frame
        a = theta + self.angles()
        c = f.to_cell((x, y))
        r_cells = self.max_range / f.res
        # the cell frame's y runs down the rows: a world angle a is -a there
        seg = np.empty((a.size, 4))
        seg[:, 0] = c[0]
        seg[:, 1] = c[1]
        seg[:, 2] = c[0] + r_cells * np.cos(-a)
        seg[:, 3] = c[1] + r_cells * np.sin(-a)
        tt = _first_hits(world._blocked, seg, False, world.edge_is_wall, EPS)
        ranges = np.where(tt >= 0, tt * self.max_range, np.inf)
        if world.moving:
            centres, radii = world.moving_state(t)
            ranges = np.minimum(ranges, ray_disc_distance((x, y), a, centres, radii))
        ranges[ranges > self.max_range] = np.inf
        ranges[ranges < self.min_range] = np.nan
        return ranges

    def scan(self, world: World, x: float, y: float, theta: float, t: float,
             rng: np.random.Generator) -> Scan:
        """One scan at pose ``(x, y, theta)`` and time ``t``, with noise from ``rng``.

        Noisy returns are clipped to ``[0, max_range]``; one that the noise brings below
        ``min_range`` is no reading (``nan``).
        """
        r = self.true_ranges(world, x, y, theta, t)
        if self.noise_std > 0:
            noise = rng.normal(0.0, self.noise_std, size=r.shape)
            hit = np.isfinite(r)
            r[hit] = np.clip(r[hit] + noise[hit], 0.0, self.max_range)
            r[hit & (r < self.min_range)] = np.nan
        return Scan((float(x), float(y)), float(theta), self.angles(), r, self.max_range,
                    self.min_range)

    def to_dict(self) -> dict[str, Any]:
        """The fields, with the field of view in degrees as the scenario file writes it."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["fov_deg"] = math.degrees(d.pop("fov"))
        return d


@dataclass(frozen=True)
class Bumper:
    """A contact sensor around the robot's rim.

    It reports contact when a true obstacle (a square, the map edge or a moving disc)
    is within ``skin`` metres of the robot's edge, and the direction to it.

    Parameters
    ----------
    skin : float
        Metres.
    """

    skin: float = 0.01

    def __post_init__(self) -> None:
        _number(self.skin, "sensor.bumper_skin", lo=0.0, strict=True)

    def sense(self, world: World, x: float, y: float, radius: float,
              t: float) -> tuple[bool, float]:
        """``(contact, gap)``: whether something is within the skin, and the gap (m)."""
        gap = world.clearance(x, y, t, radius + self.skin) - radius
        return bool(gap <= self.skin), float(gap)
