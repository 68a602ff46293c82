"""Paths: checks, metrics, simplification, smoothing, export, time parameterisation.

* :func:`check_path` validates a path of cells against a map and a move model.
* :func:`path_metrics` measures length, clearance, turning and curvature.
* :func:`shortcut`, :func:`rdp`, :func:`thin` drop waypoints; :func:`smooth` smooths;
  all keep the path collision-free on the map they are given.
* :func:`postprocess` runs those steps in order, each measured before and after.
* :func:`write_waypoints` exports CSV, JSON or a ROS ``nav_msgs/Path`` YAML.
* :func:`time_parameterize` turns a path into a :class:`Trajectory` (times, speeds,
  turn rates) under the robot's :class:`Limits`: speed, acceleration, turn rate and
  lateral acceleration, stopping at cusps and for turns on the spot.
"""

from navlab.path.export import (
    format_csv,
    format_json,
    format_ros_path,
    headings,
    waypoints_xy,
    write_waypoints,
)
from navlab.path.metrics import PathMetrics, curvature, path_length, path_metrics, turning_angles
from navlab.path.postprocess import ProcessedPath, ProcessStep, postprocess
from navlab.path.simplify import collapse_collinear, rdp, shortcut, thin
from navlab.path.smooth import densify, smooth
from navlab.path.trajectory import Limits, Trajectory, time_parameterize
from navlab.path.validate import PathCheck, check_path

__all__ = [
    "Limits",
    "PathCheck",
    "PathMetrics",
    "ProcessStep",
    "ProcessedPath",
    "Trajectory",
    "check_path",
    "collapse_collinear",
    "curvature",
    "densify",
    "format_csv",
    "format_json",
    "format_ros_path",
    "headings",
    "path_length",
    "path_metrics",
    "postprocess",
    "rdp",
    "shortcut",
    "smooth",
    "thin",
    "time_parameterize",
    "turning_angles",
    "waypoints_xy",
    "write_waypoints",
]
