"""Shortest paths of a car-like robot between two poses (x, y, theta), without obstacles.

* :func:`dubins` / :func:`dubins_length`: forward only, at most a given curvature
  (Dubins 1957): the shortest of the six words LSL, RSR, LSR, RSL, RLR, LRL.

Poses are ``(x, y, theta)``, theta in radians; lengths in the poses' units.
"""

from navlab.curves.dubins import WORDS, Curve, dubins, dubins_length

__all__ = ["WORDS", "Curve", "dubins", "dubins_length"]
