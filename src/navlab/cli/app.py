"""The ``navlab`` command: one sub-command per verb, each a thin layer over the library.

Exit codes: 0 success (a path was found), 1 no path exists, 2 bad input (a one-line
message on stderr names the file, line or value at fault), 3 the search stopped at
its budget, 130 interrupted. See :mod:`navlab.core.errors`.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import (
    Choice,
    Command,
    CoordinateCommand,
    check_output,
    check_plot_path,
    echo,
    fmt,
    grouped_notes,
    load_map_argument,
    map_dict,
    move_options,
    parse_cell,
    print_result,
    status_code,
    view_option,
    writing,
)
from navlab.cli.bench import bench, report
from navlab.cli.examples import examples
from navlab.cli.explain import explain
from navlab.cli.policy import policy
from navlab.cli.pose import POSE_DEFAULTS, pose_options, pose_requested
from navlab.cli.replan import replan
from navlab.cli.robot import robot_options, robot_requested, run_robot_plan
from navlab.cli.serve import serve
from navlab.cli.simulate import simulate
from navlab.cli.trajectory import (
    TRAJECTORY_DEFAULTS,
    check_trajectory_flags,
    trajectory_options,
    write_trajectory,
)
from navlab.cli.warmup import warmup
from navlab.core.errors import (
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    InvalidOption,
    NavlabError,
)

CONTEXT = {"help_option_names": ["-h", "--help"], "max_content_width": 100}


@click.group(context_settings=CONTEXT, epilog="""\b
Examples:
  navlab plan builtin:arena --start 2,6 --goal 36,40
  navlab compare builtin:study-2 --start 0,7 --goal 9,1
  navlab simulate u-trap --controller dwa""")
@click.version_option(package_name="navlab", prog_name="navlab")
def app() -> None:
    """Plan, compare and simulate mobile-robot paths on grid maps.

    MAP is a map file (MovingAI .map, ROS .yaml, .npz, ...) or a built-in map:
    builtin:arena, builtin:study-1, builtin:study-2. 'navlab COMMAND -h' shows a
    command's options.

    Exit codes: 0 success (a path was found), 1 no path exists, 2 bad input,
    3 the search stopped at its budget, 4 bench: an optimal planner missed a
    published optimum, 5 bench: a worker pool or cluster failed, 130 interrupted.
    """


app.add_command(bench)  # navlab bench / navlab report: src/navlab/cli/bench.py
app.add_command(report)
app.add_command(simulate)  # navlab simulate: src/navlab/cli/simulate.py
app.add_command(replan)  # navlab replan: src/navlab/cli/replan.py
app.add_command(policy)  # navlab policy: src/navlab/cli/policy.py
app.add_command(serve)  # navlab serve: src/navlab/cli/serve.py (the playground)
app.add_command(explain)  # navlab explain: src/navlab/cli/explain.py (a search step by step)
app.add_command(examples)  # navlab examples: src/navlab/cli/examples.py (the shipped files)
app.add_command(warmup)  # navlab warmup: src/navlab/cli/warmup.py (every kernel once)


# ---------------------------------------------------------------- shared options
def map_argument(f: Any) -> Any:
    """The MAP argument."""
    return click.argument(
        "map_file", metavar="MAP", type=click.Path(path_type=Path)
    )(f)


def query_options(f: Any) -> Any:
    """--start and --goal."""
    f = click.option("--goal", "-g", required=True, metavar="X,Y",
                     help="Goal cell: column,row from the top-left, e.g. 36,40.")(f)
    return click.option("--start", "-s", required=True, metavar="X,Y",
                        help="Start cell: column,row from the top-left, e.g. 2,6.")(f)


#: the tie-breaking rules of A* (``--tie-break``)
TIE_BREAKS = ("auto", "lifo", "depth", "none")


def search_options(f: Any) -> Any:
    """The cost model, heuristic, budget and output options shared by plan and compare."""
    for opt in reversed([
        click.option("--heuristic", metavar="NAME", default=None,
                     help="zero, manhattan, chebyshev, octile, euclidean or auto."),
        click.option("--weight", type=float, default=None,
                     help="A* heuristic weight w >= 1 (w > 1: weighted A*)."),
        click.option("--tie-break", type=Choice(TIE_BREAKS), default=None, metavar="RULE",
                     help="A*, equal f: lifo (newest first), depth, none or auto."),
        *move_options(),
        click.option("--json", "json_out", is_flag=True,
                     help="Print JSON on stdout instead of text."),
        click.option("--plot", type=click.Path(path_type=Path), default=None,
                     metavar="FILE.png", help="Write a picture of the search."),
        view_option(),
        click.option("--max-expansions", type=int, default=None, metavar="N",
                     help="Stop after N expansions (exit 3)."),
        click.option("--time-limit", type=float, default=None, metavar="S",
                     help="Stop after S seconds (exit 3)."),
        click.option("--unknown", type=Choice(["blocked", "free"]), default="blocked",
                     show_default=True, help="ROS maps: what unknown cells are."),
        click.option("--seed", type=int, default=None, metavar="N",
                     help="Seed of the sampling planners (default 0)."),
        click.option("--iterations", type=int, default=None, metavar="N",
                     help="Sampling planners: samples to draw at most."),
        click.option("--option", "-o", "planner_opts", multiple=True, metavar="KEY=VALUE",
                     help="Another planner option, e.g. -o k=15 (see 'navlab planners')."),
    ]):
        f = opt(f)
    return f


def check_algorithms(names: list[str]) -> None:
    """Unknown planner names are an error before any planner's kernels are loaded."""
    from navlab.planners import registry

    known = set(registry.known_names())
    for n in names:
        if n not in known:
            registry.get(n)  # raises UnknownAlgorithm, with "did you mean"


def check_heuristic(heuristic: str | None) -> None:
    """An unknown ``--heuristic`` is an error before the map is read."""
    if heuristic is not None and heuristic != "auto":
        from navlab.planners.graph.heuristics import heuristic_code

        heuristic_code(heuristic)


def _search_options(
    heuristic: str | None,
    weight: float | None,
    connectivity: int,
    diagonal_cost: float,
    corner_cutting: bool,
    seed: int | None = None,
    iterations: int | None = None,
    planner_opts: tuple[str, ...] = (),
) -> dict[str, Any]:
    opts: dict[str, Any] = {
        "connectivity": connectivity,
        "diagonal_cost": diagonal_cost,
        "corner_cutting": corner_cutting,
    }
    if heuristic is not None:
        opts["heuristic"] = heuristic
    if weight is not None:
        opts["weight"] = weight
    for text in planner_opts:
        key, value = parse_option(text)
        opts[key] = value
    if seed is not None:
        opts["seed"] = seed
    if iterations is not None:
        opts["iterations"] = iterations
    return opts


def parse_option(text: str) -> tuple[str, Any]:
    """Parse ``-o KEY=VALUE``: the value as an int, a float, true/false, none or text.

    Examples
    --------
    >>> parse_option("k=15"), parse_option("step=2.5"), parse_option("connection=knn")
    (('k', 15), ('step', 2.5), ('connection', 'knn'))
    >>> parse_option("k")
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: --option: expected KEY=VALUE, got 'k'
    """
    key, sep, raw = text.partition("=")
    key = key.strip().replace("-", "_")
    raw = raw.strip()
    if not sep or not key or not raw:
        raise InvalidOption(f"--option: expected KEY=VALUE, got {text!r}")
    if key in ("connectivity", "diagonal_cost", "corner_cutting", "heuristic", "weight",
               "tie_break", "seed", "iterations"):
        raise InvalidOption(f"--option {text}: use the --{key.replace('_', '-')} flag")
    value: Any
    low = raw.lower()
    if low in ("true", "false"):
        value = low == "true"
    elif low in ("none", "null"):
        value = None
    else:
        try:
            value = int(raw)
        except ValueError:
            try:
                value = float(raw)
            except ValueError:
                value = raw
    return key, value


def _budget(max_expansions: int | None, time_limit: float | None) -> Any:
    from navlab.core.budget import Budget

    if max_expansions is None and time_limit is None:
        return None
    return Budget(max_expansions=max_expansions, time_limit=time_limit)


# --------------------------------------------------------------------- commands
#: ``navlab plan -a sipp``'s own options and their defaults
SIPP_DEFAULTS: dict[str, Any] = {"moving": None, "speed": None, "horizon": None, "dt": None}


def sipp_options(f: Any) -> Any:
    """--moving, --speed, --horizon and --dt: planning in time (``-a sipp``).

    Hidden from ``--help``, which must fit a screen: the ``--algorithm`` line names
    ``--moving``, and docs/commands/plan.rst and docs/planners.rst describe them all.
    """
    for opt in reversed([
        click.option("--moving", type=click.Path(path_type=Path), default=None,
                     metavar="FILE.yaml", hidden=True,
                     help="-a sipp: the moving discs, in a scenario's world.moving syntax "
                          "(a list, moving: LIST, or a scenario file). Without it sipp "
                          "plans as if nothing moved."),
        click.option("--speed", type=float, default=None, metavar="M/S", hidden=True,
                     help="-a sipp: the robot's speed along every move (default 0.5)."),
        click.option("--horizon", type=float, default=None, metavar="S", hidden=True,
                     help="-a sipp: arrive by S seconds (default 2 x the static "
                          "path's time + 30)."),
        click.option("--dt", type=float, default=None, metavar="S", hidden=True,
                     help="-a sipp: sampling step of discs without linear pieces "
                          "(default 0.1)."),
    ]):
        f = opt(f)
    return f


@app.command(cls=CoordinateCommand, epilog="""\b
Examples:
  navlab plan builtin:arena --start 2,6 --goal 36,40 -a jps --plot path.png
  navlab plan builtin:arena --world -s 0.25,0.25 -g 2.75,2.75 --radius 0.15 --simplify""")
@map_argument
@query_options
@click.option("--algorithm", "-a", default="astar", show_default=True, metavar="NAME",
              help="Planner (see 'navlab planners'), or sipp: --moving.")
@search_options
@robot_options
@pose_options
@trajectory_options
@sipp_options
def plan(map_file: Path, start: str, goal: str, algorithm: str, heuristic: str | None,
         tie_break: str | None, weight: float | None, connectivity: int,
         diagonal_cost: float, corner_cutting: bool,
         json_out: bool, plot: Path | None, view: str, max_expansions: int | None,
         time_limit: float | None, unknown: str, seed: int | None, iterations: int | None,
         planner_opts: tuple[str, ...], **robot: Any) -> int:
    """Plan one path on MAP and print it. Robot options (--world, --radius, ...) plan in metres."""
    temporal = {k: robot.pop(k) for k in SIPP_DEFAULTS}
    pose = {k: robot.pop(k) for k in POSE_DEFAULTS}
    traj = {k: robot.pop(k) for k in TRAJECTORY_DEFAULTS}
    check_trajectory_flags(traj)
    if algorithm == "sipp" and traj["trajectory"] is not None:
        raise InvalidOption("--trajectory does not apply to -a sipp (its path has its own "
                            "times: --json gives them)")
    if algorithm != "sipp" and (pose_requested(pose, start, goal) or _is_pose(algorithm)):
        return _plan_pose(map_file, start, goal, algorithm, pose, robot, temporal, traj,
                          json_out=json_out, plot=plot, view=view, unknown=unknown,
                          max_expansions=max_expansions, time_limit=time_limit,
                          planner_opts=planner_opts, moves=(heuristic, weight, tie_break,
                                                            connectivity, diagonal_cost,
                                                            corner_cutting, seed, iterations))
    if algorithm == "sipp":
        return _plan_sipp(map_file, start, goal, temporal, robot, json_out=json_out, plot=plot,
                          view=view, unknown=unknown, connectivity=connectivity,
                          max_expansions=max_expansions, ignored={
                              "--heuristic": heuristic, "--weight": weight,
                              "--tie-break": tie_break, "--time-limit": time_limit,
                              "--seed": seed, "--iterations": iterations,
                              "--option": planner_opts or None,
                              "--diagonal-cost": None if abs(diagonal_cost - 2 ** 0.5) < 1e-12
                              else diagonal_cost,
                              "--corner-cutting": corner_cutting or None})
    for flag, value in temporal.items():
        if value is not None:
            raise InvalidOption(f"--{flag} plans in time: it goes with -a sipp")
    check_algorithms([algorithm])
    check_heuristic(heuristic)
    opts = _search_options(heuristic, weight, connectivity, diagonal_cost, corner_cutting,
                           seed, iterations, planner_opts)
    if tie_break is not None:
        opts["tie_break"] = tie_break
    budget = _budget(max_expansions, time_limit)
    if robot_requested(robot):
        return run_robot_plan(map_file, start, goal, algorithm, opts, budget, json_out, plot,
                              unknown, robot, view=view, trajectory=traj)
    s = parse_cell(start, "--start", world_flag=True)
    g = parse_cell(goal, "--goal", world_flag=True)
    if plot is not None:
        check_plot_path(plot)
    grid = load_map_argument(map_file, unknown)
    from navlab.planners.api import plan as plan_path

    result = plan_path(grid, s, g, algorithm, budget=budget, record=plot is not None, **opts)
    if plot is not None:
        from navlab.viz import plot_result

        with writing("--plot", plot):
            plot_result(grid, result, plot, view=view)
    duration = write_trajectory(result, grid, traj)
    if json_out:
        d = result.to_dict()
        d["map"] = map_dict(grid, map_file)
        if traj["trajectory"] is not None:
            d["duration_s"] = duration
        echo(json.dumps(d))
    else:
        print_result(result, grid)
        if duration is not None:
            echo(f"  duration  {fmt(duration, 3)} s ({traj['trajectory']})")
        if plot is not None:
            echo(f"picture: {plot}")
    return status_code([result])


def _is_pose(algorithm: str) -> bool:
    """Whether ``algorithm`` is an (x, y, theta) planner (without importing any planner)."""
    return algorithm in POSE_PLANNERS


#: the (x, y, theta) planners (family "pose"); a test checks it against the registry
POSE_PLANNERS = ("hybrid-astar", "lattice")


def _plan_pose(map_file: Path, start: str, goal: str, algorithm: str, pose: dict[str, Any],
               robot: dict[str, Any], temporal: dict[str, Any], traj: dict[str, Any], *,
               json_out: bool,
               plot: Path | None, view: str, unknown: str, max_expansions: int | None,
               time_limit: float | None, planner_opts: tuple[str, ...],
               moves: tuple[Any, ...]) -> int:
    """``navlab plan`` in (x, y, theta): the flags checked here, the work in cli/pose.py."""
    from navlab.cli.pose import run_pose_plan
    from navlab.cli.robot import ROBOT_DEFAULTS

    for key, default in ROBOT_DEFAULTS.items():
        if key != "world" and robot.get(key, default) != default:
            flag = "--" + key.replace("_", "-")
            hint = " (a round robot is --footprint disc:R)" if key == "radius" else ""
            raise InvalidOption(f"{flag} does not apply to (x, y, theta) planning{hint}")
    for flag, value in temporal.items():
        if value is not None:
            raise InvalidOption(f"--{flag} plans in time: it goes with -a sipp")
    heuristic, weight, tie_break, connectivity, diagonal_cost, corner_cutting, seed, \
        iterations = moves
    explicit = (click.get_current_context().get_parameter_source("algorithm")
                is not click.core.ParameterSource.DEFAULT)
    if explicit:
        check_algorithms([algorithm])
    from navlab.planners import registry as planners

    sampled = explicit and "steering" in planners.get(algorithm).options
    for flag, value in (("--heuristic", heuristic), ("--weight", weight),
                        ("--tie-break", tie_break), ("--seed", None if sampled else seed),
                        ("--iterations", None if sampled else iterations),
                        ("--connectivity", None if connectivity == 8 else connectivity),
                        ("--diagonal-cost", None if abs(diagonal_cost - 2 ** 0.5) < 1e-12
                         else diagonal_cost),
                        ("--corner-cutting", corner_cutting or None)):
        if value is not None:
            raise InvalidOption(f"{flag} does not apply to (x, y, theta) planning (its "
                                "moves are the kinematics' arcs)")
    opts = _search_options(None, None, 8, 2 ** 0.5, False, seed if sampled else None,
                           iterations if sampled else None, planner_opts)
    return run_pose_plan(map_file, start, goal, algorithm, explicit, opts,
                         _budget(max_expansions, time_limit), json_out, plot, unknown, pose,
                         bool(robot.get("world")), view, traj)


def _plan_sipp(map_file: Path, start: str, goal: str, temporal: dict[str, Any],
               robot: dict[str, Any], *, json_out: bool, plot: Path | None, view: str,
               unknown: str, connectivity: int, max_expansions: int | None,
               ignored: dict[str, Any]) -> int:
    """``navlab plan -a sipp``: SIPP among the discs of ``--moving`` (none without it)."""
    from navlab.cli.robot import ROBOT_DEFAULTS, parse_point

    for flag, value in ignored.items():
        if value is not None:
            raise InvalidOption(f"{flag} does not apply to -a sipp (it searches safe "
                                "intervals, shortest time, no corner cutting)")
    for key, default in ROBOT_DEFAULTS.items():
        if key not in ("world", "radius") and robot.get(key, default) != default:
            raise InvalidOption(f"--{key.replace('_', '-')} does not apply to -a sipp "
                                "(of the robot options it takes --world and --radius)")
    world = bool(robot.get("world"))
    if world:
        sxy, gxy = parse_point(start, "--start"), parse_point(goal, "--goal")
    else:
        s = parse_cell(start, "--start", world_flag=True)
        g = parse_cell(goal, "--goal", world_flag=True)
    if plot is not None:
        check_plot_path(plot)
    moving: tuple[Any, ...] = ()
    if temporal["moving"] is not None:
        from navlab.sim.scenario import load_moving

        moving = load_moving(temporal["moving"])
    grid = load_map_argument(map_file, unknown)
    radius = robot.get("radius") or 0.0
    if grid.resolution is None and (world or radius):
        raise InvalidOption(f"{'--world' if world else '--radius'} needs a map with a "
                            f"resolution (metres per cell); {map_file} has none")
    if world:
        s = tuple(int(v) for v in grid.world_to_cell(sxy))  # type: ignore[assignment]
        g = tuple(int(v) for v in grid.world_to_cell(gxy))  # type: ignore[assignment]
    planning = grid
    if radius:
        from navlab.cspace import CSpace

        planning = CSpace(grid, radius).inflated
    from navlab.planners.temporal.sipp import sipp

    kw = {k: v for k, v in (("speed", temporal["speed"]), ("horizon", temporal["horizon"]),
                            ("dt", temporal["dt"])) if v is not None}
    sr = sipp(planning, s, g, moving, robot_radius=radius, connectivity=connectivity,
              max_expansions=max_expansions, **kw)
    result = sr.to_plan_result()
    if not moving:
        result = _with_note(result, "no --moving file: planned as if nothing moved")
    if plot is not None:
        from navlab.viz import plot_result

        with writing("--plot", plot):
            plot_result(planning, result, plot, view=view)
    if json_out:
        d = result.to_dict()
        d["map"] = map_dict(grid, map_file)
        echo(json.dumps(d))
    else:
        echo(f"sipp: {sr.status}")
        what = (f"{len(moving)} moving disc{'s' if len(moving) != 1 else ''}, {sr.method} safe "
                f"intervals" + (f" (dt {sr.dt:g} s)" if sr.method == "sampled" else ""))
        echo(f"  moving    {what}, horizon {sr.horizon:.4g} s")
        if sr.found:
            waits = (f", {sr.waits} wait{'s' if sr.waits != 1 else ''}, "
                     f"{sr.wait_time_s:.4g} s in all" if sr.waits else ", no wait")
            echo(f"  arrival   {sr.arrival_time_s:.4g} s (the earliest, at {sr.speed:g} m/s"
                 f"{waits})")
            echo(f"  length    {fmt(result.length, 6)} cells"
                 + (f" = {fmt(sr.length_m, 4)} m" if grid.resolution is not None else ""))
            echo(f"  steps     {result.steps}")
        echo(f"  expanded  {sr.expansions} (cell, safe interval) states")
        echo(f"  time      {fmt(sr.time_ms, 3)} ms (safe intervals {fmt(sr.intervals_ms, 3)} ms)")
        if sr.setup_ms > 0:
            echo(f"  setup     {fmt(sr.setup_ms, 1)} ms (once per process, not in time)")
        for note in result.notes:
            echo(f"  note: {note}")
        if sr.found:
            echo("  path      " + " ".join(
                f"{x},{y}@{t:.4g}" + (f"-{d:.4g}" if d > t + 1e-9 else "")
                for (x, y), t, d in zip(sr.path, sr.times, sr.departures, strict=True)))
        if plot is not None:
            echo(f"picture: {plot}")
    return status_code([result])


def _with_note(result: Any, note: str) -> Any:
    from dataclasses import replace

    return replace(result, notes=(*result.notes, note))


@app.command(cls=CoordinateCommand, epilog="""\b
Examples:
  navlab compare builtin:arena --start 2,6 --goal 36,40
  navlab compare builtin:study-2 -s 0,7 -g 9,1 --algorithms astar,jps,rrt --plot cmp.png""")
@map_argument
@query_options
@click.option("--algorithms", default=None, metavar="A,B,...",
              help="Comma-separated planner names (default: every registered planner).")
@search_options
@click.option("--world", is_flag=True, help="(x, y, theta) planning: --start/--goal in metres.")
@pose_options
def compare(map_file: Path, start: str, goal: str, algorithms: str | None,
            heuristic: str | None, tie_break: str | None, weight: float | None, connectivity: int,
            diagonal_cost: float, corner_cutting: bool, json_out: bool, plot: Path | None,
            view: str, max_expansions: int | None, time_limit: float | None, unknown: str,
            seed: int | None, iterations: int | None, planner_opts: tuple[str, ...],
            world: bool, **pose: Any) -> int:
    """Run several planners on one problem: a table, and a picture with --plot.

    The picture has one panel per planner: the expanded cells, the tree or roadmap,
    the path. Exit 0 when some planner found a path, 1 when none did, 2 on bad input.
    """
    names = None
    if algorithms is not None:
        names = [a.strip() for a in algorithms.split(",") if a.strip()]
        check_algorithms(names)
    if world or pose_requested(pose, start, goal):
        from navlab.cli.pose import run_pose_compare

        for flag, value in (("--heuristic", heuristic), ("--weight", weight),
                            ("--tie-break", tie_break), ("--seed", seed),
                            ("--iterations", iterations)):
            if value is not None:
                raise InvalidOption(f"{flag} does not apply to (x, y, theta) planning")
        opts = _search_options(None, None, 8, 2 ** 0.5, False, None, None, planner_opts)
        return run_pose_compare(map_file, start, goal, names, opts,
                                _budget(max_expansions, time_limit), json_out, plot, unknown,
                                pose, world, view)
    s, g = parse_cell(start, "--start"), parse_cell(goal, "--goal")
    check_heuristic(heuristic)
    opts = _search_options(heuristic, weight, connectivity, diagonal_cost, corner_cutting,
                           seed, iterations, planner_opts)
    if tie_break is not None:
        opts["tie_break"] = tie_break
    if plot is not None:
        check_plot_path(plot)
    grid = load_map_argument(map_file, unknown)
    from navlab.planners.api import compare as compare_all
    from navlab.planners.api import left_out

    results = compare_all(
        grid, s, g, names, budget=_budget(max_expansions, time_limit),
        record=plot is not None, **opts,
    )
    skipped = left_out(grid, s, g, names, **opts)
    if plot is not None:
        from navlab.viz import plot_comparison

        with writing("--plot", plot):
            plot_comparison(grid, results, plot, view=view)
    if json_out:
        echo(json.dumps({
            "map": map_dict(grid, map_file),
            "start": list(s),
            "goal": list(g),
            "results": [r.to_dict() for r in results],
            "left_out": [{"algorithm": a, "reason": why} for a, why in skipped],
        }))
    else:
        from navlab.bench.tables import comparison_table, print_table

        title = f"{grid.name or map_file.name} {grid.width}x{grid.height}: {s} -> {g}"
        print_table(comparison_table(results), title=title)
        # each note once: the same remark about several planners is one line
        for who, note in grouped_notes((r.algorithm, n) for r in results for n in r.notes):
            echo(f"note ({', '.join(who)}): {note}")
        for a, why in skipped:
            echo(f"left out: {a}: {why}")
        if plot is not None:
            echo(f"picture: {plot}")
    return status_code(results)


@app.command(cls=Command, epilog="""\b
Examples:
  navlab planners
  navlab planners --json""")
@click.option("--json", "json_out", is_flag=True, help="Print JSON on stdout.")
def planners(json_out: bool) -> int:
    """List the registered planners and what each declares."""
    from navlab.planners import registry

    rows: list[dict[str, Any]] = [
        {
            "name": s.name,
            "family": s.family,
            "complete": s.complete,
            "optimal": s.optimality,
            "options": dict(s.options),
            "summary": s.summary,
            "continuous": s.continuous,
            "anytime": s.anytime,
            "seeded": s.seeded,
        }
        for s in registry.specs()
    ]
    if json_out:
        echo(json.dumps(rows))
        return EXIT_OK
    for r in rows:
        opts = ", ".join(f"{k}={v}" for k, v in r["options"].items()) or "-"
        kinds = [k for k in ("continuous", "anytime", "seeded") if r[k]]
        echo(f"{r['name']:<19} {r['summary']}")
        echo(f"{'':<19} family: {r['family']}{'; ' + ', '.join(kinds) if kinds else ''}; "
              f"optimal: {r['optimal']}; complete: {r['complete']}; options: {opts}")
    return EXIT_OK


@app.command(cls=Command, epilog="""\b
Examples:
  navlab demo
  navlab demo --out /tmp/navlab-demo""")
@click.option("--out", "-o", type=click.Path(path_type=Path), default=Path("navlab-demo"),
              show_default=True, help="Folder for the pictures and the report.")
def demo(out: Path) -> int:
    """The main job on built-in data.

    The comparison study's two scenarios under the study's and MovingAI's cost
    models, and MovingAI's arena against its published optima.
    """
    from navlab.bench.demo import run_demo

    check_output("--out", out, folder=True)
    with writing("--out", None):
        run_demo(out, echo=echo)
    return EXIT_OK


# ------------------------------------------------------------------------ entry
def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns (and, as a script, exits with) the exit code."""
    try:
        rv = app.main(args=argv, prog_name="navlab", standalone_mode=False)
    except click.exceptions.Exit as e:
        return int(e.exit_code)
    except click.exceptions.Abort:
        print("navlab: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except click.ClickException as e:
        ctx = getattr(e, "ctx", None)
        where = ctx.command_path if ctx is not None else "navlab"
        print(f"{where}: error: {e.format_message()} (see '{where} --help')", file=sys.stderr)
        return EXIT_BAD_INPUT
    except NavlabError as e:
        print(f"navlab: error: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print("navlab: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK
    return int(rv) if isinstance(rv, int) else EXIT_OK


def run() -> None:  # pragma: no cover - console-script shim
    """Entry point for ``python -m navlab``."""
    sys.exit(main())
