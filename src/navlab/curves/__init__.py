"""Shortest paths of a car-like robot between two poses (x, y, theta), without obstacles.

* :func:`dubins` / :func:`dubins_length`: forward only, at most a given curvature
  (Dubins 1957): the shortest of the six words LSL, RSR, LSR, RSL, RLR, LRL.
* :func:`reeds_shepp` / :func:`reeds_shepp_length`: forward and in reverse (Reeds and
  Shepp 1990): the shortest of the 48 words of the five families.

Poses are ``(x, y, theta)``, theta in radians; lengths in the poses' units.
"""

from navlab.curves.dubins import WORDS, Curve, dubins, dubins_length, dubins_lengths
from navlab.curves.reeds_shepp import reeds_shepp, reeds_shepp_length, reeds_shepp_lengths

__all__ = ["WORDS", "Curve", "dubins", "dubins_length", "dubins_lengths", "reeds_shepp",
           "reeds_shepp_length", "reeds_shepp_lengths"]
