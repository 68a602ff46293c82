"""``navlab policy``: value iteration on the slipping-move MDP of a map.

A thin layer over :mod:`navlab.mdp`. Exit codes: 0 done (with ``--start``: the goal is
reachable from it), 1 the goal cannot be reached from ``--start``, 2 bad input, 3 value
iteration stopped at ``--max-iterations`` before the tolerance.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import click

from navlab.cli._options import (
    Choice,
    CoordinateCommand,
    check_output,
    view_option,
    with_move_options,
    writing,
)
from navlab.core.errors import EXIT_BUDGET, EXIT_NO_PATH, EXIT_OK, InvalidOption

__all__ = ["policy"]


@click.command(cls=CoordinateCommand, epilog="""\b
Examples:
  navlab policy builtin:arena --goal 36,40 --start 2,6 --plot policy.png
  navlab policy builtin:study-2 --goal 9,1 --start 0,7 --slip 0.3 --episodes 200""")
@click.argument("map_file", metavar="MAP", type=click.Path(path_type=Path))
@click.option("--goal", "-g", required=True, metavar="X,Y", help="Goal cell X,Y.")
@click.option("--slip", type=float, default=0.2, show_default=True,
              help="Probability of slipping to a neighbouring direction.")
@click.option("--collision-cost", type=float, default=0.0, show_default=True,
              help="Added when a slipped (or aimed) move bumps.")
@click.option("--start", "-s", default=None, metavar="X,Y",
              help="Report this cell's expected cost and most likely path.")
@click.option("--tolerance", type=float, default=1e-6, show_default=True,
              help="Bellman residual to reach.")
@click.option("--max-iterations", type=int, default=100_000, show_default=True,
              help="Bound on the sweeps (exit 3 when reached first).")
@click.option("--episodes", type=int, default=0, show_default=True,
              help="With --start: run A* and the policy this many times (Monte Carlo).")
@click.option("--seed", type=int, default=0, show_default=True, help="Monte Carlo seed.")
@with_move_options
@click.option("--json", "json_out", is_flag=True, help="Print JSON on stdout.")
@click.option("--plot", type=click.Path(path_type=Path), default=None, metavar="FILE.png",
              help="Write values, policy arrows (and executions with --episodes).")
@click.option("--values", "values_file", type=click.Path(path_type=Path), default=None,
              metavar="FILE.npy", help="Write every cell's value, float64 [y, x].")
@view_option()
@click.option("--unknown", type=Choice(["blocked", "free"]), default="blocked",
              show_default=True, help="ROS maps: what unknown cells are.")
def policy(map_file: Path, goal: str, slip: float, collision_cost: float, start: str | None,
           tolerance: float, max_iterations: int, episodes: int, seed: int, connectivity: int,
           diagonal_cost: float, corner_cutting: bool, json_out: bool, plot: Path | None,
           values_file: Path | None, view: str, unknown: str) -> int:
    """Expected cost-to-go and the optimal policy on MAP when moves slip (value iteration).

    A move reaches the aimed neighbour with probability 1 - SLIP, each neighbouring
    direction with SLIP/2; a forbidden slip bumps in place (plus --collision-cost).
    Exit 0 done, 1 the goal is unreachable from --start, 2 bad input, 3 not converged.
    """
    from navlab.cli._options import check_plot_path as _check_plot_path
    from navlab.cli._options import load_map_argument as _load
    from navlab.cli._options import map_dict as _map_dict
    from navlab.cli._options import parse_cell
    from navlab.core.problem import MoveModel, Problem
    from navlab.mdp import GridMDP, compare_execution, most_likely_path, value_iteration

    g = parse_cell(goal, "--goal")
    s = parse_cell(start, "--start") if start is not None else None
    if plot is not None:
        _check_plot_path(plot)
    if values_file is not None and values_file.suffix.lower() != ".npy":
        raise InvalidOption(f"--values {values_file}: use a .npy file name")
    check_output("--values", values_file)
    if episodes < 0:
        raise InvalidOption(f"--episodes must be >= 0, got {episodes}")
    if episodes and s is None:
        raise InvalidOption("--episodes needs --start")
    if max_iterations < 1:
        raise InvalidOption(f"--max-iterations must be >= 1, got {max_iterations}")
    moves = MoveModel(connectivity, diagonal_cost, corner_cutting)
    grid = _load(map_file, unknown)
    if s is not None:
        Problem(grid, s, g, moves)  # the start, checked like a planner's
    mdp = GridMDP(grid, g, slip=slip, collision_cost=collision_cost, moves=moves)
    vi = value_iteration(mdp, tolerance=tolerance, max_iterations=max_iterations)
    out = vi.to_dict()
    out["map"] = _map_dict(grid, map_file)
    likely = None
    reachable = True
    if s is not None:
        value = vi.expected_cost(s)
        reachable = math.isfinite(value)
        likely = most_likely_path(mdp, vi.policy, s)
        out.update(start=list(s), expected_cost=value if reachable else None,
                   path=likely.tolist() if reachable else [])
    cmp = None
    if episodes and s is not None and reachable:
        cmp = compare_execution(grid, s, g, slip=slip, collision_cost=collision_cost,
                                moves=moves, episodes=episodes, seed=seed, optimal=vi)
        out["monte_carlo"] = cmp.to_dict()
    if values_file is not None:
        import numpy as np

        from navlab.io._common import atomic_write

        buf = io.BytesIO()
        np.save(buf, vi.values)
        with writing("--values", values_file):
            atomic_write({values_file: buf.getvalue()})
    if plot is not None:
        with writing("--plot", plot):
            if cmp is not None:
                from navlab.viz.mdp import plot_execution

                plot_execution(cmp, plot, view=view)
            else:
                from navlab.viz.mdp import plot_policy

                plot_policy(vi, plot, start=s, likely=likely, view=view)
    if json_out:
        click.echo(json.dumps(out))
    else:
        _print(out, cmp)
        for f, what in ((plot, "picture"), (values_file, "values")):
            if f is not None:
                click.echo(f"{what}: {f}")
    if not vi.converged:
        click.echo(f"navlab: value iteration stopped after {vi.iterations} sweeps with "
                   f"residual {vi.residual:.3g} > tolerance {tolerance:g}", err=True)
        return EXIT_BUDGET
    return EXIT_OK if reachable else EXIT_NO_PATH


def _print(d: dict, cmp: object) -> None:
    res = d["residual"]
    click.echo(f"value iteration: {d['iterations']} sweeps, residual "
               f"{res if res is None else f'{res:.3g}'} (tolerance {d['tolerance']:g}), "
               f"{d['time_ms']:.1f} ms, {d['reachable_cells']} cells reach the goal")
    click.echo(f"  goal {d['goal'][0]},{d['goal'][1]}, slip {d['slip']:g}, "
               f"collision cost {d['collision_cost']:g}")
    if "start" in d:
        ec = d["expected_cost"]
        click.echo(f"  start {d['start'][0]},{d['start'][1]}: expected cost "
                   + (f"{ec:.4f}" if ec is not None else "- (the goal is unreachable)"))
        if d["path"]:
            click.echo("  most likely path " + " ".join(f"{x},{y}" for x, y in d["path"]))
    if cmp is not None:
        from navlab.bench.tables import format_table

        mc = d["monte_carlo"]
        rows = [[s["name"], f"{s['success_rate']:.3f}",
                 "-" if s["mean_cost"] is None else f"{s['mean_cost']:.3f}",
                 "-" if s["mean_cost_success"] is None else f"{s['mean_cost_success']:.3f}",
                 f"{s['mean_bumps']:.3f}", f"{s['mean_steps']:.1f}"]
                for s in mc["strategies"]]
        click.echo(f"Monte Carlo, {mc['strategies'][0]['episodes']} episodes each:")
        click.echo(format_table(["strategy", "success", "mean cost", "mean cost (arrived)",
                                 "bumps", "steps"], rows))
