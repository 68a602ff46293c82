"""Waypoints for a robot: CSV, JSON and a ROS ``nav_msgs/Path``-shaped YAML.

Waypoints are world points in metres (``xy``; convert cells with
:func:`waypoints_xy`). Each pose gets a heading: the yaw (radians, counter-clockwise
from the world ``x`` axis) of the segment leaving it, the last pose keeping the
heading it arrives with. Orientation in the ROS file is the quaternion of that yaw
about ``z``.

Formats, by suffix:

``.csv``
    a header ``x,y,yaw`` then one line per waypoint (metres, radians).
``.json``
    ``{"frame_id": ..., "units": "m", "waypoints": [{"x", "y", "yaw"}, ...]}``.
``.yaml`` / ``.yml``
    what ``ros2 topic echo`` prints for a ``nav_msgs/msg/Path``: ``header`` (``stamp``
    with ``sec`` and ``nanosec``, ``frame_id``) and ``poses``, each a
    ``geometry_msgs/PoseStamped`` with ``pose.position`` and ``pose.orientation``.

Every file is written atomically (a temporary file beside it, then a rename), so a
failed write leaves the old file as it was.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

from navlab.core.errors import InvalidOption
from navlab.core.grid import GridMap
from navlab.cspace.clearance import require_resolution
from navlab.geometry.collision import as_points

__all__ = [
    "FORMATS",
    "format_csv",
    "format_json",
    "format_ros_path",
    "headings",
    "waypoints_xy",
    "write_waypoints",
]

#: Suffix -> format name.
FORMATS = {".csv": "csv", ".json": "json", ".yaml": "yaml", ".yml": "yaml"}
_DIGITS = 6


def waypoints_xy(grid: GridMap, points_cell: ArrayLike) -> NDArray[np.float64]:
    """World points (metres) of a path in continuous cell coordinates.

    Examples
    --------
    >>> g = GridMap.from_occupancy(np.zeros((4, 4), bool), resolution=0.5)
    >>> waypoints_xy(g, [(0, 3), (1.5, 3)]).tolist()
    [[0.25, 0.25], [1.0, 0.25]]
    """
    require_resolution(grid, "a waypoint in metres")
    p = as_points(points_cell)
    return grid.cell_to_world(p) if len(p) else np.zeros((0, 2))


def headings(points_xy: ArrayLike) -> NDArray[np.float64]:
    """Yaw (radians) at each waypoint: the direction of the segment leaving it.

    Repeated points take the heading of the next distinct move; the last point keeps
    the heading it arrives with; a single point (or no motion) has yaw 0.

    Examples
    --------
    >>> np.degrees(headings([(0, 0), (1, 0), (1, 1), (1, 1)])).tolist()
    [0.0, 90.0, 90.0, 90.0]
    """
    p = as_points(points_xy, "waypoints")
    n = len(p)
    yaw = np.zeros(n)
    if n < 2:
        return yaw
    d = np.diff(p, axis=0)
    moving = np.any(d != 0, axis=1)
    if not moving.any():
        return yaw
    seg = np.arctan2(d[:, 1], d[:, 0])
    # each point: the next moving segment at or after it; past the last, the last one
    idx = np.flatnonzero(moving)
    nxt = np.searchsorted(idx, np.arange(n), side="left")
    nxt = np.minimum(nxt, len(idx) - 1)
    return seg[idx[nxt]]


def _rows(points_xy: ArrayLike) -> list[tuple[float, float, float]]:
    p = as_points(points_xy, "waypoints")
    if len(p) == 0:
        raise InvalidOption("no waypoints to export (the path is empty)")
    yaw = headings(p)
    return [(round(float(x), _DIGITS), round(float(y), _DIGITS), round(float(a), _DIGITS))
            for (x, y), a in zip(p, yaw, strict=True)]


def format_csv(points_xy: ArrayLike) -> str:
    """Waypoints as CSV text with a ``x,y,yaw`` header.

    Examples
    --------
    >>> print(format_csv([(0, 0), (0, 1.5)]), end="")
    x,y,yaw
    0.0,0.0,1.570796
    0.0,1.5,1.570796
    """
    lines = ["x,y,yaw"] + [f"{x!r},{y!r},{a!r}" for x, y, a in _rows(points_xy)]
    return "\n".join(lines) + "\n"


def format_json(points_xy: ArrayLike, *, frame_id: str = "map") -> str:
    """Waypoints as a JSON document.

    Examples
    --------
    >>> format_json([(1, 2)])
    '{"frame_id": "map", "units": "m", "waypoints": [{"x": 1.0, "y": 2.0, "yaw": 0.0}]}'
    """
    doc = {"frame_id": str(frame_id), "units": "m",
           "waypoints": [{"x": x, "y": y, "yaw": a} for x, y, a in _rows(points_xy)]}
    return json.dumps(doc)


def format_ros_path(
    points_xy: ArrayLike, *, frame_id: str = "map", stamp: tuple[int, int] = (0, 0)
) -> str:
    """Waypoints as a ``nav_msgs/Path`` in YAML (as ``ros2 topic echo`` prints it).

    Examples
    --------
    >>> doc = yaml.safe_load(format_ros_path([(1, 2), (1, 3)], frame_id="odom"))
    >>> doc["header"]["frame_id"], doc["poses"][1]["pose"]["position"]
    ('odom', {'x': 1.0, 'y': 3.0, 'z': 0.0})
    >>> doc["poses"][0]["pose"]["orientation"]
    {'x': 0.0, 'y': 0.0, 'z': 0.707107, 'w': 0.707107}
    """
    sec, nanosec = (int(v) for v in stamp)
    def header() -> dict[str, Any]:
        return {"stamp": {"sec": sec, "nanosec": nanosec}, "frame_id": str(frame_id)}

    poses: list[dict[str, Any]] = []
    for x, y, a in _rows(points_xy):
        poses.append({
            "header": header(),
            "pose": {
                "position": {"x": x, "y": y, "z": 0.0},
                "orientation": {"x": 0.0, "y": 0.0, "z": round(math.sin(a / 2), _DIGITS),
                                "w": round(math.cos(a / 2), _DIGITS)},
            },
        })
    doc = {"header": header(), "poses": poses}
    return str(yaml.safe_dump(doc, sort_keys=False, default_flow_style=False))


def write_waypoints(
    path: str | os.PathLike[str],
    points_xy: ArrayLike,
    *,
    frame_id: str = "map",
    fmt: str | None = None,
) -> Path:
    """Write waypoints (metres) to a file, atomically; the format from the suffix.

    Parameters
    ----------
    path : str or PathLike
        ``.csv``, ``.json``, ``.yaml`` or ``.yml`` (or give ``fmt``).
    points_xy : array_like, shape (n, 2)
        World points, metres.
    frame_id : str, default "map"
        The frame named in the JSON and ROS files.
    fmt : {"csv", "json", "yaml"}, optional
        Overrides the suffix.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InvalidOption
        An unknown suffix or an empty path.
    MapFormatError
        The file cannot be written (naming it).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = write_waypoints(Path(d) / "w.csv", [(0, 0), (1, 0)])
    ...     f.read_text().splitlines()[1]
    '0.0,0.0,0.0'
    """
    from navlab.io._common import atomic_write

    target = Path(path)
    kind = fmt if fmt is not None else FORMATS.get(target.suffix.lower())
    if kind not in ("csv", "json", "yaml"):
        raise InvalidOption(
            f"cannot export waypoints to {target}: use a .csv, .json or .yaml file name"
        )
    if kind == "csv":
        text = format_csv(points_xy)
    elif kind == "json":
        text = format_json(points_xy, frame_id=frame_id) + "\n"
    else:
        text = format_ros_path(points_xy, frame_id=frame_id)
    atomic_write({target: text.encode()})
    return target
