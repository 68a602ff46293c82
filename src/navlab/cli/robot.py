"""The robot options of ``navlab plan``: radius, objective, metres, post-processing, export.

A thin layer over :func:`navlab.cspace.plan_robot`, :func:`navlab.path.postprocess`
and :func:`navlab.path.write_waypoints`. ``navlab plan`` switches to this path as soon
as one of these options is given; without them it is unchanged.

Exit codes are those of ``plan``: 0 found, 1 no path (the reason is also one line on
stderr, for example ``navlab: no path: the start 5,56 (world 0.25, 0.25 m) is inside
an inflated obstacle: ...``), 2 bad input, 3 budget.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import Choice, coordinate_advice
from navlab.core.errors import InvalidOption

__all__ = ["ROBOT_DEFAULTS", "parse_point", "robot_options", "robot_requested", "run_robot_plan"]

#: The robot options and their defaults (robot mode is on when any differs).
ROBOT_DEFAULTS: dict[str, Any] = {
    "world": False,
    "radius": None,
    "objective": None,
    "safety_weight": None,
    "inflation_radius": None,
    "cost_scaling_factor": None,
    "edge_wall": False,
    "simplify": False,
    "rdp": None,
    "smooth": False,
    "min_spacing": None,
    "export": None,
    "frame_id": None,
}


#: the objectives of :data:`navlab.planners.objectives.OBJECTIVES`, named here so that the
#: command line does not import scipy.ndimage (via navlab.cspace) before it needs it;
#: a test checks that the two agree, and plan_robot rejects any other name
OBJECTIVE_NAMES = ("shortest", "balanced", "safest")


def robot_options(f: Any) -> Any:
    """Add the robot options to a click command."""
    for opt in reversed([
        click.option("--world", is_flag=True,
                     help="--start/--goal in metres (X,Y, e.g. 0.25,2.5); results too."),
        click.option("--radius", type=float, default=None, metavar="R",
                     help="Robot radius in metres: obstacles are inflated by it."),
        click.option("--objective", type=Choice(OBJECTIVE_NAMES), default=None, metavar="NAME",
                     help="shortest (default), balanced or safest (clearance first)."),
        click.option("--safety-weight", type=float, default=None, metavar="K",
                     help="Weight of the safety cost (balanced: 2, safest: 20)."),
        click.option("--inflation-radius", type=float, default=None, metavar="M",
                     help="ROS inflation_radius, metres (default 0.55, or 2 x radius)."),
        click.option("--cost-scaling-factor", type=float, default=None, metavar="F",
                     help="ROS cost_scaling_factor, 1/m (default 10)."),
        click.option("--edge-wall", is_flag=True,
                     help="The map edge counts as a wall (clearance, inflation)."),
        click.option("--simplify", is_flag=True,
                     help="Fewest waypoints with line of sight in C-space."),
        click.option("--rdp", type=float, default=None, metavar="TOL",
                     help="Ramer-Douglas-Peucker simplification, tolerance in metres."),
        click.option("--smooth", is_flag=True,
                     help="Gradient smoothing that never leaves free C-space."),
        click.option("--min-spacing", type=float, default=None, metavar="M",
                     help="Drop waypoints closer than M metres (line of sight allowing)."),
        click.option("--export", type=click.Path(path_type=Path), default=None,
                     metavar="FILE", help="Write the waypoints: .csv, .json or .yaml (ROS Path)."),
        click.option("--frame-id", default=None, metavar="NAME",
                     help="Frame named in the exported file (default 'map')."),
    ]):
        f = opt(f)
    return f


def robot_requested(values: dict[str, Any]) -> bool:
    """Whether any robot option was given."""
    return any(values.get(k, d) != d for k, d in ROBOT_DEFAULTS.items())


def parse_point(text: str, flag: str) -> tuple[float, float]:
    """Parse ``"X,Y"`` metres; a one-line error names the flag and the value.

    Examples
    --------
    >>> parse_point("0.25, 2.5", "--start")
    (0.25, 2.5)
    >>> parse_point("0.25", "--goal")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --goal: expected X,Y in metres (two numbers), got '0.25'; ...
    """
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError
    except ValueError:
        advice = coordinate_advice(text, flag, metres=True)
        raise InvalidOption(f"{flag}: expected X,Y in metres (two numbers), got {text!r}; "
                            f"{advice}") from None
    return (x, y)


def _no_resolution(flag: str, map_file: Path) -> InvalidOption:
    return InvalidOption(
        f"{flag}: map {map_file} has no resolution (metres per cell), so metres mean nothing "
        "here; use a map that has one (ROS .yaml, .npz) or cells without {flag}"
        .replace("{flag}", flag)
    )


def _m(v: float | None, digits: int = 3) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def run_robot_plan(
    map_file: Path,
    start: str,
    goal: str,
    algorithm: str,
    opts: dict[str, Any],
    budget: Any,
    json_out: bool,
    plot: Path | None,
    unknown: str,
    robot: dict[str, Any],
    *,
    view: str = "known",
    trajectory: dict[str, Any] | None = None,
) -> int:
    """``navlab plan`` with robot options: plan, post-process, export, print."""
    from navlab.cli import _options as cli
    from navlab.cli.trajectory import write_trajectory
    from navlab.core.problem import MoveModel
    from navlab.cspace import CSpace
    from navlab.path import postprocess, write_waypoints
    from navlab.path.export import FORMATS
    from navlab.planners.objectives import plan_in_space, touches_corners

    world = bool(robot.get("world"))
    if world:
        s: Any = parse_point(start, "--start")
        g: Any = parse_point(goal, "--goal")
    else:
        s = cli.parse_cell(start, "--start", world_flag=True)
        g = cli.parse_cell(goal, "--goal", world_flag=True)
    if plot is not None:
        cli.check_plot_path(plot)
    export = robot.get("export")
    if export is not None and export.suffix.lower() not in FORMATS:
        raise InvalidOption(f"--export {export}: use a .csv, .json or .yaml file name")
    cli.check_output("--export", export)
    grid = cli.load_map_argument(map_file, unknown)
    radius = robot.get("radius")
    needs_metres = [
        ("--world", world), ("--radius", radius not in (None, 0.0)),
        ("--rdp", robot.get("rdp") is not None),
        ("--min-spacing", robot.get("min_spacing") is not None),
        ("--export", export is not None),
        ("--objective", robot.get("objective") in ("balanced", "safest")),
    ]
    if grid.resolution is None:
        for flag, used in needs_metres:
            if used:
                raise _no_resolution(flag, map_file)
    space = CSpace(grid, 0.0 if radius is None else radius,
                   edge_is_wall=bool(robot.get("edge_wall")))
    kw: dict[str, Any] = {}
    if robot.get("cost_scaling_factor") is not None:
        kw["cost_scaling_factor"] = robot["cost_scaling_factor"]
    plan = plan_in_space(
        space, s, g, objective=robot.get("objective") or "shortest",
        safety_weight=robot.get("safety_weight"),
        inflation_radius=robot.get("inflation_radius"), world=world, algorithm=algorithm,
        budget=budget, **kw, **opts,
    )
    corners = touches_corners(MoveModel(
        connectivity=opts.get("connectivity", 8),
        diagonal_cost=opts.get("diagonal_cost", math.sqrt(2.0)),
        corner_cutting=opts.get("corner_cutting", False),
    ))
    processed = None
    steps_asked = (robot.get("simplify") or robot.get("smooth") or robot.get("rdp") is not None
                   or robot.get("min_spacing") is not None)
    if plan.found and steps_asked:
        processed = postprocess(
            plan.result.path, space, shortcut_path=bool(robot.get("simplify")),
            rdp_tolerance_m=robot.get("rdp"), smooth=bool(robot.get("smooth")),
            min_spacing_m=robot.get("min_spacing"), corners=corners, grid=plan.planning_grid,
        )
    waypoints_xy = (processed.points_xy if processed is not None else
                    (plan.path_xy if grid.resolution is not None else None))
    frame = robot.get("frame_id") or "map"
    if export is not None and plan.found and waypoints_xy is not None:
        with cli.writing("--export", export):
            write_waypoints(export, waypoints_xy, frame_id=frame)
    if plot is not None:
        from navlab.viz.robot import plot_robot_plans

        with cli.writing("--plot", plot):
            plot_robot_plans([plan], plot, processed=[processed] if processed else None,
                             view=view)
    traj = trajectory or {}
    duration = write_trajectory(plan.result, grid, traj, points=None if processed is None
                                else grid.world_to_point(processed.points_xy))
    if json_out:
        d = plan.to_dict()
        d["map"] = cli.map_dict(grid, map_file)
        if traj.get("trajectory") is not None:
            d["duration_s"] = duration
        if processed is not None:
            d["postprocess"] = processed.to_dict()
        d["waypoints_xy"] = None if waypoints_xy is None else [
            [round(float(x), 9), round(float(y), 9)] for x, y in waypoints_xy]
        d["export"] = str(export) if export is not None and plan.found else None
        cli.echo(json.dumps(d))
    else:
        # the reason of no path goes to stderr below: not a second time as a note
        cli.print_result(plan.result, grid,
                         skip_notes=() if plan.reason is None else (plan.reason,))
        _print_robot(plan, processed, waypoints_xy)
        if export is not None and plan.found:
            cli.echo(f"  exported  {export} ({frame} frame)")
        if duration is not None:
            cli.echo(f"  duration  {cli.fmt(duration, 3)} s ({traj['trajectory']})")
        if plot is not None:
            cli.echo(f"picture: {plot}")
    if plan.reason is not None:
        print(f"navlab: {plan.reason}", file=sys.stderr)
    return cli.status_code([plan.result])


def _print_robot(plan: Any, processed: Any, waypoints_xy: Any) -> None:
    from navlab.cli._options import echo as _echo

    sp = plan.space
    extra = ""
    if plan.objective != "shortest":
        extra = (f", safety weight {plan.safety_weight:g}, inflation radius "
                 f"{plan.inflation_radius:g} m, cost scaling {plan.cost_scaling_factor:g}/m")
    _echo(f"  objective {plan.objective}: robot radius {sp.radius:g} m{extra}"
          + (", map edge is a wall" if sp.edge_is_wall else ""))
    for role, cell, xy in (("start", plan.result.start, plan.start_xy),
                           ("goal", plan.result.goal, plan.goal_xy)):
        if xy is not None and sp.grid.resolution is not None:
            cx, cy = sp.grid.cell_to_world(cell).tolist()
            _echo(f"  {role:<9} {xy[0]:g},{xy[1]:g} m -> cell {cell[0]},{cell[1]} "
                  f"(centre {cx:.3f},{cy:.3f} m)")
    m = plan.metrics
    if m is not None:
        _echo(f"  length    {_m(m.length_m)} m")
        line = f"  clearance min {_m(m.min_clearance_m)} m, mean {_m(m.mean_clearance_m)} m"
        if plan.bottleneck_m is not None:
            line += f" (the widest any path keeps: {_m(plan.bottleneck_m)} m)"
        _echo(line)
    if processed is not None:
        from navlab.bench.tables import format_table

        head = ["step", "waypoints", "length m", "min clear m", "mean clear m",
                "max turn deg", "max curv 1/m", "min spacing m"]
        rows = []

        def row(name: str, x: Any) -> list[str]:
            return [name, str(x.waypoints), _m(x.length_m), _m(x.min_clearance_m),
                    _m(x.mean_clearance_m), f"{x.max_turn_deg:.1f}",
                    _m(x.max_curvature_per_m, 2), _m(x.min_segment_m)]

        if processed.steps:
            rows.append(row("planned", processed.steps[0].before))
        for st in processed.steps:
            rows.append(row(st.name, st.after))
        _echo("  post-processing (each step keeps the path in free C-space):")
        for ln in format_table(head, rows).splitlines():
            _echo("    " + ln)
    if waypoints_xy is not None and len(waypoints_xy):
        pts = " ".join(f"{x:.3f},{y:.3f}" for x, y in waypoints_xy)
        _echo(f"  waypoints (m) {pts}")
