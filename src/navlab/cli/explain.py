"""``navlab explain``: a search step by step, as the textbooks write it.

A thin layer over :func:`navlab.explain.explain` (the trace of navlab's own kernels)
and :mod:`navlab.viz.explain` (a picture per step). Exit codes: 0 a path was found
(or the trace stopped at ``--steps`` before the search ended), 1 no path exists,
2 bad input (a map of more than :data:`navlab.explain.MAX_TRACE_CELLS` cells without
``--steps``, an algorithm it cannot trace, a bad cell).
"""

from __future__ import annotations

import json
from pathlib import Path

import click

from navlab.cli._options import (
    Choice,
    CoordinateCommand,
    check_output,
    load_map_argument,
    map_dict,
    parse_cell,
    with_move_options,
    writing,
)
from navlab.core.errors import EXIT_NO_PATH, EXIT_OK, InvalidOption

__all__ = ["explain"]


@click.command(cls=CoordinateCommand, epilog="""\b
Examples:
  navlab explain builtin:study-2 --start 0,7 --goal 9,1
  navlab explain builtin:study-2 -s 0,7 -g 9,1 -a dijkstra --gif search.gif
  navlab explain builtin:arena -s 2,6 -g 36,40 --steps 5""")
@click.argument("map_file", metavar="MAP", type=click.Path(path_type=Path))
@click.option("--start", "-s", required=True, metavar="X,Y",
              help="Start cell: column,row from the top-left, e.g. 0,7.")
@click.option("--goal", "-g", required=True, metavar="X,Y",
              help="Goal cell: column,row from the top-left, e.g. 9,1.")
@click.option("--algorithm", "-a", default="astar", show_default=True, metavar="NAME",
              type=Choice(["bfs", "dfs", "dijkstra", "greedy", "astar", "jps"]),
              help="bfs, dfs, dijkstra, greedy, astar or jps.")
@click.option("--heuristic", metavar="NAME", default="auto", show_default=True,
              help="A*, greedy: zero, manhattan, chebyshev, octile, euclidean or auto.")
@click.option("--weight", type=float, default=1.0, show_default=True,
              help="A* heuristic weight w >= 1 (w > 1: weighted A*).")
@click.option("--tie-break", type=Choice(["auto", "lifo", "depth", "none"]), metavar="RULE",
              default="auto", show_default=True,
              help="A*, equal f: lifo (newest first), depth, none or auto.")
@with_move_options
@click.option("--steps", "max_steps", type=click.IntRange(min=1), default=None, metavar="K",
              help="Trace the first K expansions only (maps over 1024 cells need it).")
@click.option("--json", "json_out", is_flag=True, help="Print the trace as JSON on stdout.")
@click.option("--gif", type=click.Path(path_type=Path), default=None, metavar="FILE.gif",
              help="Write an animation: one frame per step.")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), default=None,
              metavar="DIR", help="Write one picture per step (step-000.png, ...) into DIR.")
@click.option("--list", "max_list", type=click.IntRange(min=0), default=12,
              show_default=True, metavar="N",
              help="Text: list at most N OPEN and CLOSED entries per step (0: all).")
@click.option("--unknown", type=Choice(["blocked", "free"]), default="blocked",
              show_default=True, help="ROS maps: what unknown cells are.")
def explain(map_file: Path, start: str, goal: str, algorithm: str, heuristic: str,
            weight: float, tie_break: str, connectivity: int, diagonal_cost: float,
            corner_cutting: bool, max_steps: int | None, json_out: bool, gif: Path | None,
            out_dir: Path | None, max_list: int, unknown: str) -> int:
    """Trace a search on MAP step by step, as the textbooks write it.

    Each step: the node taken from OPEN (g, h, f), the neighbours generated or
    updated, OPEN and CLOSED; the path and cost are those of 'navlab plan'. Exit 0
    when a path was found (or --steps stopped first), 1 when none exists, 2 on bad input.
    """
    from navlab.core.problem import MoveModel
    from navlab.explain import explain as trace_search
    from navlab.explain import format_trace

    s, g = parse_cell(start, "--start"), parse_cell(goal, "--goal")
    if gif is not None and gif.suffix.lower() != ".gif":
        raise InvalidOption(f"--gif {gif}: use a .gif file name")
    check_output("--gif", gif)
    check_output("--out", out_dir, folder=True)
    if heuristic != "auto":
        from navlab.planners.graph.heuristics import heuristic_code

        heuristic_code(heuristic)  # an unknown name, before the map is read
    grid = load_map_argument(map_file, unknown)
    moves = MoveModel(connectivity, diagonal_cost, corner_cutting)
    trace = trace_search(grid, s, g, algorithm, heuristic=heuristic, weight=weight,
                         tie_break=tie_break, moves=moves, max_steps=max_steps)
    written = []
    if gif is not None or out_dir is not None:
        from navlab.viz.explain import write_pictures

        flag = "--out" if gif is None else "--gif" if out_dir is None else "--out/--gif"
        with writing(flag, None):
            write_pictures(trace, out=out_dir, gif=gif)
        if out_dir is not None:
            written.append(f"pictures: {out_dir}/step-000.png .. "
                           f"step-{len(trace.steps):03d}.png")
        if gif is not None:
            written.append(f"animation: {gif}")
    if json_out:
        d = trace.to_dict()
        d["map"] = map_dict(grid, map_file)
        click.echo(json.dumps(d))
    else:
        format_trace(trace, echo=click.echo, max_list=max_list)
        for line in written:
            click.echo(line)
    if trace.result.found or not trace.complete:
        return EXIT_OK
    return EXIT_NO_PATH
