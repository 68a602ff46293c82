"""Geometry on the grid: exact segment traversal, line of sight, collision checks, rays.

One mechanism (:mod:`navlab.geometry.raycast`) answers "which cells does this segment
touch?"; path simplification, smoothing, any-angle and sampling planners and the
simulated range sensor all use it. :mod:`navlab.geometry.footprint` holds the robot
shapes (disc, rectangle, polygon) and their exact test against the grid's squares.
"""

from navlab.geometry.collision import (
    first_collision,
    path_free,
    points_free,
    polyline_box_distance,
    sample_polyline,
    segment_free,
    segments_free,
)
from navlab.geometry.footprint import Footprint, poses_collide
from navlab.geometry.raycast import Traversal, cast_rays, first_blocked, traverse

__all__ = [
    "Footprint",
    "Traversal",
    "cast_rays",
    "first_blocked",
    "first_collision",
    "path_free",
    "points_free",
    "polyline_box_distance",
    "poses_collide",
    "sample_polyline",
    "segment_free",
    "segments_free",
    "traverse",
]
