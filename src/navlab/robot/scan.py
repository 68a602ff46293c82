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
        Metres; ``inf`` where nothing was hit within the range, ``nan`` where the beam
        gave no reading (an obstacle nearer than ``min_range``): such a beam says
        nothing about obstacles or free space.
    max_range : float
    min_range : float
        Metres (0: every return is read).
    """

    origin: tuple[float, float]
    heading: float
    angles: NDArray[np.float64]
    ranges: NDArray[np.float64]
    max_range: float
    min_range: float = 0.0

    @property
    def valid(self) -> NDArray[np.bool_]:
        """Which beams gave a reading (a return, or nothing within ``max_range``)."""
        return ~np.isnan(self.ranges)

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
