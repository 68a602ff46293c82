"""``navlab plan --trajectory FILE.csv``: the path in time under the robot's limits.

Thin: the limits from the flags (defaults below), the path's poses (or points) in
metres when the map has a resolution, else in cells (speeds then in cells per
second), :func:`navlab.path.trajectory.time_parameterize`, the CSV (``t, x, y, theta,
v, omega``) written atomically, and ``duration_s`` for the JSON.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click
import numpy as np

__all__ = ["TRAJECTORY_DEFAULTS", "check_trajectory_flags", "trajectory_duration",
           "trajectory_options", "write_trajectory"]

#: the limits' flags and their defaults (per second, in metres or, without a
#: resolution, in cells): a small indoor robot
TRAJECTORY_DEFAULTS: dict[str, Any] = {"trajectory": None, "max_speed": None,
                                       "max_accel": None, "max_turn_rate": None,
                                       "max_lateral_accel": None}


def trajectory_options(f: Any) -> Any:
    """Add ``--trajectory`` and its (hidden) limits to a click command."""
    for opt in reversed([
        click.option("--trajectory", type=click.Path(path_type=Path), default=None,
                     metavar="FILE.csv",
                     help="Write t,x,y,theta,v,omega in time (limits: --max-speed ...)."),
        click.option("--max-speed", type=float, default=None, metavar="V", hidden=True,
                     help="--trajectory: speed bound, m/s (cells/s without a resolution); "
                          "default 0.5."),
        click.option("--max-accel", type=float, default=None, metavar="A", hidden=True,
                     help="--trajectory: acceleration bound, m/s^2; default 0.5."),
        click.option("--max-turn-rate", type=float, default=None, metavar="W", hidden=True,
                     help="--trajectory: turn-rate bound, rad/s; default 1.5."),
        click.option("--max-lateral-accel", type=float, default=None, metavar="A",
                     hidden=True,
                     help="--trajectory: lateral acceleration bound (cars), m/s^2; "
                          "default 1.0 for car kinematics, none otherwise."),
    ]):
        f = opt(f)
    return f


def _limits(values: dict[str, Any], car: bool) -> Any:
    from navlab.core.errors import InvalidOption
    from navlab.path.trajectory import Limits

    names = {"max_speed": ("v_max", 0.5), "max_accel": ("a_max", 0.5),
             "max_turn_rate": ("omega_max", 1.5),
             "max_lateral_accel": ("a_lat_max", 1.0 if car else math.inf)}
    kw = {}
    for flag, (field, default) in names.items():
        v = values.get(flag)
        if v is not None and not (math.isfinite(v) and v > 0):
            raise InvalidOption(f"--{flag.replace('_', '-')} must be a number > 0; got {v:g}")
        kw[field] = default if v is None else v
    return Limits(**kw)


def check_trajectory_flags(values: dict[str, Any]) -> None:
    """The limits' flags need ``--trajectory``; its file must be a ``.csv``."""
    from navlab.cli._options import check_output
    from navlab.core.errors import InvalidOption

    path = values.get("trajectory")
    if path is None:
        for flag in ("max_speed", "max_accel", "max_turn_rate", "max_lateral_accel"):
            if values.get(flag) is not None:
                raise InvalidOption(f"--{flag.replace('_', '-')} goes with --trajectory FILE.csv")
        return
    if Path(path).suffix.lower() != ".csv":
        raise InvalidOption(f"--trajectory {path}: use a .csv file name")
    check_output("--trajectory", path)


def write_trajectory(result: Any, grid: Any, values: dict[str, Any], *,
                     kinematics: str | None = None, points: Any = None) -> float | None:
    """Time-parameterise ``result``'s path, write ``--trajectory``; the duration (s).

    ``points`` (cells) replaces the result's path (a post-processed one). ``None`` when
    no path was found or no file was asked for.
    """
    from navlab.cli._options import writing

    path = values.get("trajectory")
    if path is None or not result.found:
        return None
    traj = _trajectory(result, grid, values, kinematics, points)
    with writing("--trajectory", path):
        traj.to_csv(path)
    return float(traj.duration_s)


def trajectory_duration(result: Any, grid: Any, values: dict[str, Any], *,
                        kinematics: str | None = None) -> float | None:
    """The duration (s) of ``result``'s trajectory at the limits, written nowhere."""
    if not result.found:
        return None
    return float(_trajectory(result, grid, values, kinematics, None).duration_s)


def _trajectory(result: Any, grid: Any, values: dict[str, Any], kinematics: str | None,
                points: Any) -> Any:
    from navlab.path.trajectory import time_parameterize

    car = (kinematics or "").startswith("car")
    limits = _limits(values, car)
    metres = grid.resolution is not None
    dirs = None
    if points is not None:
        pts = np.asarray(points, dtype=np.float64)
    elif result.poses is not None:
        pts = np.array(result.poses, dtype=np.float64)
        dirs = result.directions
    else:
        pts = np.asarray(result.path, dtype=np.float64)
    if metres:
        xy = grid.cell_to_world(pts[:, :2])
        out = np.column_stack([xy, pts[:, 2] + float(grid.origin[2])]) if pts.shape[1] == 3 \
            else xy
    else:   # cells with y up for the motion equations, and back
        out = pts.copy()
        out[:, 1] = -out[:, 1]
    traj = time_parameterize(out, limits, directions=dirs)
    if not metres:
        from dataclasses import replace

        traj = replace(traj, y=-traj.y)
    return traj
