"""``navlab plan`` and ``compare`` in (x, y, theta): footprints, kinematics, headings.

Thin: parse ``--start X,Y,THETA`` (THETA in degrees, counter-clockwise as the map is
drawn), ``--kinematics``, ``--min-turn-radius``, ``--footprint``; convert metres to
cells with ``--world``; call the (x, y, theta) planners (:mod:`navlab.planners.pose`);
print or write JSON with ``poses`` (cells), ``poses_xy`` (metres, with ``--world``),
``directions``, ``cusps`` and ``min_turn_radius``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import Choice
from navlab.core.errors import InvalidOption

__all__ = ["POSE_DEFAULTS", "pose_options", "pose_requested", "run_pose_compare",
           "run_pose_plan"]

#: the (x, y, theta) options and their defaults (pose mode is on when any differs)
POSE_DEFAULTS: dict[str, Any] = {"kinematics": None, "min_turn_radius": None,
                                 "footprint": None}

KINEMATICS = ("car", "car-forward", "diff")   # navlab.planners.pose._common.KINEMATICS


def pose_options(f: Any) -> Any:
    """Add the (x, y, theta) options to a click command."""
    for opt in reversed([
        click.option("--kinematics", type=Choice(KINEMATICS), default=None, metavar="KIND",
                     help="(x, y, theta) planning: car, car-forward or diff (-a hybrid-astar)."),
        click.option("--min-turn-radius", type=float, default=None, metavar="R",
                     help="Least turning radius, cells (metres with --world)."),
        click.option("--footprint", default=None, metavar="SHAPE",
                     help="disc:R, rect:LENGTH,WIDTH[,X_OFFSET] or polygon:X1,Y1;X2,Y2;..."),
    ]):
        f = opt(f)
    return f


def _parts(text: str) -> list[str]:
    return [p for p in text.replace(" ", "").split(",")]


def pose_requested(values: dict[str, Any], start: str, goal: str) -> bool:
    """Whether (x, y, theta) planning was asked for: a pose option, or a THETA given."""
    return (any(values.get(k, d) != d for k, d in POSE_DEFAULTS.items())
            or len(_parts(start)) == 3 or len(_parts(goal)) == 3)


def parse_pose(text: str, flag: str, *, world: bool) -> tuple[float, float, float | None]:
    """``X,Y`` or ``X,Y,THETA`` (degrees) as numbers; theta in radians or ``None``.

    Examples
    --------
    >>> x, y, th = parse_pose("3,4,90", "--start", world=False)
    >>> x, y, round(th, 6)
    (3.0, 4.0, 1.570796)
    >>> parse_pose("3,4,north", "--goal", world=False)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --goal: expected X,Y,THETA (cells, THETA in degrees), ...
    """
    parts = _parts(text)
    units = "metres" if world else "cells"
    try:
        if len(parts) not in (2, 3):
            raise ValueError
        values = [float(p) for p in parts]
        if not all(math.isfinite(v) for v in values):
            raise ValueError
    except ValueError:
        raise InvalidOption(f"{flag}: expected X,Y,THETA ({units}, THETA in degrees), got "
                            f"{text!r}; e.g. {flag} 3,4,90") from None
    th = math.radians(values[2]) if len(values) == 3 else None
    return values[0], values[1], th


def _planner_names(algorithm: str | None, explicit: bool) -> str:
    from navlab.planners import registry

    if algorithm is None or not explicit:
        return "hybrid-astar"
    spec = registry.get(algorithm)
    if spec.family != "pose" and "steering" not in spec.options:
        pose = ", ".join([s.name for s in registry.specs() if s.family == "pose"]
                         + [s.name for s in registry.specs() if "steering" in s.options])
        raise InvalidOption(f"-a {algorithm} plans for a point or a disc; (x, y, theta) "
                            f"planning (--kinematics, --footprint, --min-turn-radius, a THETA) "
                            f"takes {pose}")
    return algorithm


def _steering(name: str, opts: dict[str, Any]) -> dict[str, Any]:
    """A sampling planner's steering from the kinematics.

    Reeds-Shepp for ``car``, Dubins for ``car-forward`` (``diff`` turns on the spot:
    no such planner yet).
    """
    from navlab.planners import registry

    spec = registry.get(name)
    if "steering" not in spec.options or spec.family == "pose":
        return opts
    kin = opts.pop("kinematics", "car")
    if kin == "diff":
        raise InvalidOption(f"-a {name} steers along Dubins or Reeds-Shepp curves: "
                            "--kinematics car or car-forward (diff: -a hybrid-astar or lattice)")
    opts.setdefault("steering", "reeds-shepp" if kin == "car" else "dubins")
    return opts


def _query(map_file: Path, start: str, goal: str, unknown: str, pose: dict[str, Any],
           world: bool) -> tuple[Any, dict[str, Any], tuple[int, int], tuple[int, int]]:
    """The map, the planner options in cells, and the endpoints' cells."""
    from navlab.cli import _options as cli
    from navlab.geometry.footprint import Footprint

    sx, sy, sth = parse_pose(start, "--start", world=world)
    gx, gy, gth = parse_pose(goal, "--goal", world=world)
    fp = Footprint.parse(pose["footprint"]) if pose.get("footprint") is not None else None
    radius = pose.get("min_turn_radius")
    if radius is not None and not (math.isfinite(radius) and radius >= 0):
        raise InvalidOption(f"--min-turn-radius must be a number >= 0; got {radius:g}")
    grid = cli.load_map_argument(map_file, unknown)
    yaw = 0.0
    if world:
        if grid.resolution is None:
            raise InvalidOption(f"--world: map {map_file} has no resolution (metres per cell), "
                                "so metres mean nothing here; give cells without --world")
        k = 1.0 / grid.resolution
        yaw = float(grid.origin[2])
        (sx, sy), (gx, gy) = grid.world_to_point([(sx, sy), (gx, gy)]).tolist()
        fp = fp.scaled(k) if fp is not None else None
        radius = None if radius is None else radius * k
    opts: dict[str, Any] = {}
    if pose.get("kinematics") is not None:
        opts["kinematics"] = pose["kinematics"]
    if radius is not None:
        opts["min_turn_radius"] = radius
    if fp is not None:
        opts["footprint"] = fp
    if sth is None:        # facing the goal, as drawn (rows grow downwards)
        sth = math.atan2(-(gy - sy), gx - sx) + yaw if (gx, gy) != (sx, sy) else yaw
    opts["start_pose"] = (sx, sy, sth - yaw)
    opts["goal_pose"] = (gx, gy, None if gth is None else gth - yaw)
    return grid, opts, (round(sx), round(sy)), (round(gx), round(gy))


def _pose_dict(r: Any, grid: Any, world: bool) -> dict[str, Any]:
    d = r.to_dict()
    st = r.stats or {}
    if world and grid.resolution is not None:
        res = grid.resolution
        yaw = float(grid.origin[2])
        if r.poses is not None:
            xy = grid.cell_to_world(r.poses[:, :2])
            d["poses_xy"] = [[round(float(x), 9), round(float(y), 9), round(float(t + yaw), 9)]
                             for (x, y), t in zip(xy, r.poses[:, 2], strict=True)]
            d["path_xy"] = [p[:2] for p in d["poses_xy"]]
        d["length_m"] = None if not r.found else float(r.length * res)
        if st.get("min_turn_radius") is not None:
            d["min_turn_radius_m"] = float(st["min_turn_radius"] * res)
    return d


def run_pose_plan(map_file: Path, start: str, goal: str, algorithm: str, explicit: bool,
                  opts: dict[str, Any], budget: Any, json_out: bool, plot: Path | None,
                  unknown: str, pose: dict[str, Any], world: bool, view: str,
                  traj: dict[str, Any] | None = None) -> int:
    """``navlab plan`` in (x, y, theta)."""
    from navlab.cli import _options as cli
    from navlab.cli.trajectory import write_trajectory
    from navlab.planners.api import plan as plan_path

    name = _planner_names(algorithm, explicit)
    if plot is not None:
        cli.check_plot_path(plot)
    grid, popts, s, g = _query(map_file, start, goal, unknown, pose, world)
    popts = _steering(name, popts)
    result = plan_path(grid, s, g, name, budget=budget, record=plot is not None,
                       **{k: v for k, v in opts.items()
                          if k not in ("connectivity", "diagonal_cost", "corner_cutting")},
                       **popts)
    if plot is not None:
        from navlab.viz import plot_result

        with cli.writing("--plot", plot):
            plot_result(grid, result, plot, view=view)
    traj = traj or {}
    duration = write_trajectory(result, grid, traj, kinematics=result.options.get("kinematics"))
    if duration is None and result.found:   # the duration alone, at the default limits
        from navlab.cli.trajectory import trajectory_duration

        duration = trajectory_duration(result, grid, traj,
                                       kinematics=result.options.get("kinematics"))
    if json_out:
        d = _pose_dict(result, grid, world)
        d["map"] = cli.map_dict(grid, map_file)
        d["duration_s"] = duration
        cli.echo(json.dumps(d))
    else:
        cli.print_result(result, grid)
        if result.found:
            st = result.stats or {}
            rmin = st.get("min_turn_radius")
            turn = "straight" if rmin is None else f"{cli.fmt(rmin, 4)} cells" + (
                f" = {cli.fmt(rmin * grid.resolution, 4)} m" if grid.resolution else "")
            cusps = len(result.cusps)
            poses = result.poses
            assert poses is not None
            echo = cli.echo
            echo(f"  poses     {len(poses)} (x, y, theta), {cusps} cusp"
                 f"{'s' if cusps != 1 else ''}, tightest turn {turn}")
            end = poses[-1]
            echo(f"  end       {cli.fmt(end[0])},{cli.fmt(end[1])} facing "
                 f"{math.degrees(end[2]):.4g} deg")
            if duration is not None:
                where = f" ({traj['trajectory']})" if traj.get("trajectory") else \
                    " (at the default limits; --trajectory FILE.csv writes it)"
                echo(f"  duration  {cli.fmt(duration, 3)} s{where}")
        if plot is not None:
            cli.echo(f"picture: {plot}")
    return cli.status_code([result])


def run_pose_compare(map_file: Path, start: str, goal: str, names: list[str] | None,
                     opts: dict[str, Any], budget: Any, json_out: bool, plot: Path | None,
                     unknown: str, pose: dict[str, Any], world: bool, view: str) -> int:
    """``navlab compare`` in (x, y, theta): every (x, y, theta) planner, or those named."""
    from navlab.cli import _options as cli
    from navlab.planners import registry
    from navlab.planners.api import compare as compare_all

    if names is None:
        names = [s.name for s in registry.specs() if s.family == "pose"]
    for n in names:
        _planner_names(n, True)
    if plot is not None:
        cli.check_plot_path(plot)
    grid, popts, s, g = _query(map_file, start, goal, unknown, pose, world)
    results = compare_all(grid, s, g, names, budget=budget, record=plot is not None,
                          **{k: v for k, v in opts.items()
                             if k not in ("connectivity", "diagonal_cost", "corner_cutting")},
                          **popts)
    if plot is not None:
        from navlab.viz import plot_comparison

        with cli.writing("--plot", plot):
            plot_comparison(grid, results, plot, view=view)
    if json_out:
        cli.echo(json.dumps({"map": cli.map_dict(grid, map_file), "start": list(s),
                             "goal": list(g),
                             "results": [_pose_dict(r, grid, world) for r in results],
                             "left_out": []}))
    else:
        from navlab.bench.tables import comparison_table, print_table

        title = f"{grid.name or map_file.name} {grid.width}x{grid.height}: {start} -> {goal}"
        print_table(comparison_table(results), title=title)
        for r in results:
            for note in dict.fromkeys(r.notes):
                cli.echo(f"note ({r.algorithm}): {note}")
        if plot is not None:
            cli.echo(f"picture: {plot}")
    return cli.status_code(results)
