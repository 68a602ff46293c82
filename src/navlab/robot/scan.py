"""A range scan: what a laser scanner returns, in the robot's terms (metres, radians).

The simulator's scanner (:class:`navlab.sim.sensor.RangeScanner`) produces it; the
controllers (:mod:`navlab.local`) and the robot's map (:mod:`navlab.perception`) read
it. A real robot's driver would fill the same fields from a ROS ``LaserScan``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["Scan"]


class Scan(NamedTuple):
    """One range scan.

    Attributes
    ----------
    origin : (float, float)
        Where it was taken, metres.
    heading : float
        The robot's heading then, radians.
    angles : ndarray of float64, shape (n,)
        Beam directions relative to the heading, radians.
    ranges : ndarray of float64, shape (n,)
        Metres; ``inf`` where nothing was hit within the range.
    max_range : float
    """

    origin: tuple[float, float]
    heading: float
    angles: NDArray[np.float64]
    ranges: NDArray[np.float64]
    max_range: float

    @property
    def hits(self) -> NDArray[np.bool_]:
        """Which beams returned."""
        return np.isfinite(self.ranges)

    def points(self) -> NDArray[np.float64]:
        """The returns as world points ``(k, 2)``, metres."""
        h = self.hits
        a = self.heading + self.angles[h]
        r = self.ranges[h]
        return np.stack([self.origin[0] + r * np.cos(a), self.origin[1] + r * np.sin(a)], axis=1)
