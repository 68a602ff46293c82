"""Local controllers: the fast layer that turns a goal (and a global path) into velocities.

Each controller takes an :class:`~navlab.local.base.Observation` (pose, velocity,
scan, bumper, known map, goal, path) and returns a
:class:`~navlab.robot.model.Command`; :mod:`navlab.local.registry` lists them.
"""

from navlab.local.base import Controller, Observation, PathCursor
from navlab.local.registry import get, make, names

__all__ = ["Controller", "Observation", "PathCursor", "get", "make", "names"]
