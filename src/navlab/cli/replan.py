"""``navlab replan``: replay a change file through D* Lite or LPA*, beside A* from scratch.

A thin layer over :func:`navlab.planners.incremental.replay.replay` and
:func:`navlab.io.changes.read_changes`. Exit codes: 0 a path exists after the last
step, 1 none does (the JSON is still printed), 2 bad input (a bad change file names
the step and the key or cell: ``changes.json: step 3: blocked[1]: cell 70,2 is
outside the 64x64 map``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import (
    Choice,
    CoordinateCommand,
    check_output,
    view_option,
    with_move_options,
    writing,
)
from navlab.core.errors import EXIT_NO_PATH, EXIT_OK

__all__ = ["replan"]


def _fmt(v: float, digits: int = 3) -> str:
    return "-" if not math.isfinite(v) else f"{v:.{digits}f}"


@click.command(cls=CoordinateCommand, epilog="""\b
Examples (changes.json: [{"position": [2, 6], "blocked": [[10, 10], [11, 10]]}]):
  navlab replan builtin:arena --start 2,6 --goal 36,40 --changes changes.json
  navlab replan builtin:arena -s 2,6 -g 36,40 -c changes.json -a lpastar --gif replan.gif""")
@click.argument("map_file", metavar="MAP", type=click.Path(path_type=Path))
@click.option("--start", "-s", required=True, metavar="X,Y", help="The robot's first cell.")
@click.option("--goal", "-g", required=True, metavar="X,Y", help="Goal cell X,Y.")
@click.option("--changes", "-c", "changes_file", required=True, metavar="FILE",
              type=click.Path(path_type=Path),
              help='JSON list of steps {"position": [x, y], "blocked": [[x, y], ...], '
                   '"freed": [[x, y], ...]}.')
@click.option("--algorithm", "-a", type=Choice(["dstar-lite", "lpastar"]), metavar="NAME",
              default="dstar-lite", show_default=True, help="dstar-lite or lpastar.")
@with_move_options
@click.option("--json", "json_out", is_flag=True, help="Print JSON on stdout.")
@click.option("--gif", type=click.Path(path_type=Path), default=None, metavar="FILE.gif",
              help="Write an animation: one frame per step.")
@view_option()
@click.option("--unknown", type=Choice(["blocked", "free"]), default="blocked",
              show_default=True, help="ROS maps: what unknown cells are.")
def replan(map_file: Path, start: str, goal: str, changes_file: Path, algorithm: str,
           connectivity: int, diagonal_cost: float, corner_cutting: bool, json_out: bool,
           gif: Path | None, view: str, unknown: str) -> int:
    """Re-plan on MAP as the robot moves and cells change (a change file), vs A* from scratch.

    Each step of FILE moves the robot to "position", then blocks and frees cells; the
    re-planner answers, and A* from scratch answers on the changed map for
    comparison. Exit 0 when a path exists after the last step, 1 when none does,
    2 on bad input.
    """
    from navlab.cli._options import load_map_argument as _load
    from navlab.cli._options import map_dict as _map_dict
    from navlab.cli._options import parse_cell
    from navlab.core.problem import MoveModel, Problem
    from navlab.io.changes import read_changes
    from navlab.planners.incremental.replay import replay

    s, g = parse_cell(start, "--start"), parse_cell(goal, "--goal")
    if gif is not None and gif.suffix.lower() != ".gif":
        from navlab.core.errors import InvalidOption

        raise InvalidOption(f"--gif {gif}: use a .gif file name")
    check_output("--gif", gif)
    moves = MoveModel(connectivity, diagonal_cost, corner_cutting)
    grid = _load(map_file, unknown)
    Problem(grid, s, g, moves)  # the endpoints, checked before the file
    steps = read_changes(changes_file, grid, s)
    out = replay(grid, s, g, steps, algorithm, record=gif is not None, moves=moves)
    if gif is not None:
        from navlab.viz.replan import write_replay_gif

        with writing("--gif", gif):
            write_replay_gif(out, gif, grid=grid, view=view)
    if json_out:
        rows = [st.to_dict() for st in out]
        click.echo(json.dumps({
            "map": _map_dict(grid, map_file), "algorithm": algorithm, "start": list(s),
            "goal": list(g), "initial": rows[0], "steps": rows[1:],
            "totals": _totals(out[1:]),
        }))
    else:
        _print_table(out, algorithm, grid, map_file)
        if gif is not None:
            click.echo(f"animation: {gif}")
    return EXIT_OK if out[-1].result.found else EXIT_NO_PATH


def _totals(steps: list[Any]) -> dict[str, Any]:
    t: dict[str, Any] = {
        "replans": len(steps),
        "expanded": sum(int(s.result.expanded) for s in steps),
        "time_ms": sum(s.time_ms for s in steps),
    }
    if steps and all(s.astar is not None for s in steps):
        t["astar_expanded"] = sum(int(s.astar.expanded) for s in steps)
        t["astar_time_ms"] = sum(s.astar.time_ms for s in steps)
    return t


def _print_table(out: list[Any], algorithm: str, grid: Any, map_file: Path) -> None:
    from navlab.bench.tables import print_table

    head = ["step", "robot", "blocked", "freed", "cost", f"{algorithm} expanded",
            "A* expanded", "ms", "A* ms"]
    rows = []
    for st in out:
        r, a = st.result, st.astar
        rows.append([
            str(st.step) if st.step else "plan", f"{st.position[0]},{st.position[1]}",
            str(len(st.blocked)), str(len(st.freed)), _fmt(r.cost) if r.found else "no path",
            str(r.expanded), str(a.expanded) if a is not None else "-",
            _fmt(st.time_ms), _fmt(a.time_ms) if a is not None else "-",
        ])
        if a is not None and (r.found != a.found or (
                r.found and not math.isclose(r.cost, a.cost, rel_tol=1e-9))):
            rows[-1][4] += " (A*: " + (_fmt(a.cost) if a.found else "none") + ")"
    title = f"{grid.name or map_file.name} {grid.width}x{grid.height}: {algorithm} re-planning"
    print_table((head, rows), title=title, echo=click.echo)
    t = _totals(out[1:])
    if t["replans"] and "astar_expanded" in t:
        click.echo(f"re-plans: {t['replans']}; expanded {t['expanded']} vs A* from scratch "
                   f"{t['astar_expanded']}; time {_fmt(t['time_ms'])} ms vs "
                   f"{_fmt(t['astar_time_ms'])} ms")
