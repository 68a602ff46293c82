"""``navlab simulate``: a robot in a world its map does not fully show (:mod:`navlab.sim`).

Registered on the main group in :mod:`navlab.cli.app`. Exit codes: 0 the robot reached
the goal (every trial, with ``--trials``), 1 it did not, 2 bad input (a scenario
file's errors name the file, line and key).
"""

from __future__ import annotations

import json
import math
import statistics
import sys
from pathlib import Path
from typing import Any

import click

from navlab.cli._options import (
    PICTURE_SUFFIXES,
    Command,
    check_output,
    grouped_events,
    view_option,
    writing,
)
from navlab.core.errors import EXIT_NO_PATH, EXIT_OK, InvalidOption

__all__ = ["compare_table", "simulate", "summarize"]

#: The events the text output lists (of the first run).
_SHOWN = ("collision", "no path", "stuck", "unreachable", "hit", "leave", "loop",
          "local minimum")


def _echo(text: str = "") -> None:
    click.echo(text)


def _gap(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f} m"


def _parse_params(items: tuple[str, ...]) -> dict[str, Any]:
    import yaml

    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InvalidOption(f"--param: expected KEY=VALUE, got {item!r}")
        try:
            out[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise InvalidOption(f"--param {key}: cannot read the value {value!r}") from None
    return out


def summarize(runs: list[Any]) -> dict[str, Any]:
    """Success rate and the means and spreads over several runs (the ``summary`` object).

    Examples
    --------
    >>> from types import SimpleNamespace as R
    >>> s = summarize([R(success=True, reason="goal reached", time_s=10.0, path_length_m=5.0,
    ...                  min_clearance_m=0.3, collisions=0, replans=1, compute_ms_median=1.0),
    ...                R(success=False, reason="stuck", time_s=20.0, path_length_m=7.0,
    ...                  min_clearance_m=0.25, collisions=1, replans=3, compute_ms_median=2.0)])
    >>> s["success_rate"], s["time_s_mean"], s["time_s_std"], s["collisions_total"]
    (0.5, 15.0, 7.071068, 1)
    """

    def stats(values: list[float]) -> tuple[float | None, float | None]:
        vals = [v for v in values if math.isfinite(v)]
        if not vals:
            return None, None
        mean = statistics.fmean(vals)
        std = statistics.stdev(vals) if len(vals) > 1 else 0.0
        return round(mean, 6), round(std, 6)

    out: dict[str, Any] = {
        "trials": len(runs),
        "successes": sum(1 for r in runs if r.success),
        "success_rate": round(sum(1 for r in runs if r.success) / len(runs), 6),
    }
    for key in ("time_s", "path_length_m", "min_clearance_m", "replans", "compute_ms_median"):
        mean, std = stats([float(getattr(r, key)) for r in runs])
        out[f"{key}_mean"] = mean
        out[f"{key}_std"] = std
    finite = [r.min_clearance_m for r in runs if math.isfinite(r.min_clearance_m)]
    out["min_clearance_m_min"] = round(min(finite), 6) if finite else None
    out["collisions_total"] = sum(int(r.collisions) for r in runs)
    reasons: dict[str, int] = {}
    for r in runs:
        reasons[r.reason] = reasons.get(r.reason, 0) + 1
    out["reasons"] = reasons
    return out


def _line(r: Any) -> str:
    return (f"seed {r.seed:<5} {r.reason:<17} {r.time_s:7.1f} s {r.path_length_m:7.2f} m  "
            f"clearance {r.min_clearance_m:5.2f} m  collisions {r.collisions}  "
            f"re-plans {r.replans:<3} step {r.compute_ms_median:6.2f} ms "
            f"(max {r.compute_ms_max:.1f})")


@click.command(cls=Command, epilog="""\b
Examples:
  navlab simulate --list
  navlab simulate u-trap --controller dwa --plot u-trap.png
  navlab simulate corridor-box --compare dwa,vfh,bug2 --trials 3""")
@click.argument("scenario", required=False, metavar="SCENARIO")
@click.option("--list", "list_", is_flag=True,
              help="List the built-in scenarios, one a line, the name first.")
@click.option("--controller", "-c", default=None, metavar="NAME",
              help="Local controller (default: the scenario's; see --list-controllers).")
@click.option("--planner", "-p", default=None, metavar="NAME",
              help="Global planner (default: the scenario's), or none.")
@click.option("--replanner", default=None, metavar="NAME",
              help="scratch, dstar-lite or lpastar (default: the scenario's).")
@click.option("--param", "params", multiple=True, metavar="KEY=VALUE",
              help="A controller parameter (repeatable), e.g. --param objective=global.")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the sensor noise (the same seed repeats a run exactly).")
@click.option("--trials", type=click.IntRange(min=1), default=1, show_default=True,
              help="Run seeds SEED, SEED+1, ... and summarise.")
@click.option("--time-limit", type=float, default=None, metavar="S",
              help="Simulated seconds before the run stops (default: the scenario's).")
@click.option("--json", "json_out", is_flag=True, help="Print JSON on stdout.")
@click.option("--plot", type=click.Path(path_type=Path), default=None, metavar="FILE.png",
              help="Picture of the trajectory (every trial's, with --trials).")
@click.option("--gif", type=click.Path(path_type=Path), default=None, metavar="FILE.gif",
              help="Animation of the (first) run.")
@view_option()
@click.option("--trajectory", type=click.Path(path_type=Path), default=None,
              metavar="FILE.csv", help="The (first) run's trajectory as CSV.")
@click.option("--list-controllers", is_flag=True, help="List the local controllers.")
@click.option("--compare", "compare", default=None, metavar="A,B,...",
              help="Run each of these controllers with the same seeds: one table "
              "(exit 0 only when every run reached the goal).")
def simulate(scenario: str | None, list_: bool, controller: str | None, planner: str | None,
             replanner: str | None, params: tuple[str, ...], seed: int, trials: int,
             time_limit: float | None,
             json_out: bool, plot: Path | None, gif: Path | None, view: str,
             trajectory: Path | None, list_controllers: bool, compare: str | None) -> int:
    """Drive a simulated robot through SCENARIO (a built-in name or a YAML file).

    A planner plans on the robot's known map, a local controller drives, the scanner
    updates the map, and the navigator re-plans. Exit 0 when the robot reached the
    goal (in every trial), 1 when it did not, 2 on bad input.
    """
    from navlab.sim.scenario import builtin_names

    if list_:
        from navlab.sim.scenario import car_builtin_names, load_any

        for name in sorted((*builtin_names(), *car_builtin_names())):
            sc = load_any(name)
            first = sc.description.split(". ")[0].rstrip(".")
            _echo(f"{name:<16} {first}.")
        return EXIT_OK
    if list_controllers:
        from navlab.local import registry

        for name in registry.names():
            _echo(f"{name:<14} {registry.get(name).summary}")
        return EXIT_OK
    if scenario is None:
        raise InvalidOption("give a SCENARIO (a built-in name or a file; see --list)")
    for flag, path, suffixes in (("--plot", plot, PICTURE_SUFFIXES),
                                 ("--gif", gif, (".gif",)), ("--trajectory", trajectory,
                                                             (".csv",))):
        if path is not None and path.suffix.lower() not in suffixes:
            raise InvalidOption(f"{flag} {path}: use a {' or '.join(suffixes)} file name")
        check_output(flag, path)
    if time_limit is not None and not (math.isfinite(time_limit) and time_limit > 0):
        raise InvalidOption(f"--time-limit must be a number of seconds > 0, got {time_limit}")
    from navlab.sim.car import CarScenario
    from navlab.sim.scenario import load_any

    loaded = load_any(scenario)
    if isinstance(loaded, CarScenario):
        return _simulate_car(loaded, controller=controller, planner=planner,
                             time_limit=time_limit, json_out=json_out, plot=plot, gif=gif,
                             trajectory=trajectory, others={
                                 "--compare": compare,
                                 "--param": params or None, "--replanner": replanner,
                                 "--trials": None if trials == 1 else trials})
    scen = loaded
    if compare is not None:
        for flag, given in (("--controller", controller), ("--gif", gif),
                            ("--trajectory", trajectory), ("--param", params or None)):
            if given is not None:
                raise InvalidOption(f"{flag} does not go with --compare (each controller "
                                    "runs with its own default parameters)")
        return _compare(scen, compare, planner=planner, replanner=replanner, seed=seed,
                        trials=trials, time_limit=time_limit, json_out=json_out, plot=plot,
                        view=view)
    extra = _parse_params(params)
    if controller is not None:
        from navlab.local import registry

        registry.get(controller)
    if planner is not None and planner not in ("none", "sipp"):  # sipp: not in the registry
        from navlab.planners import registry as planners

        planners.get(planner)
    cparams = None
    if extra:
        base = {} if (controller is not None and controller != scen.controller) else dict(
            scen.controller_params)
        cparams = {**base, **extra}
    scen = scen.with_overrides(controller=controller, planner=planner, time_limit=time_limit,
                               controller_params=cparams, replanner=replanner)
    if scen.planner.replanner != "scratch" and scen.planner.objective == "safest":
        raise InvalidOption("--replanner: the safest objective is re-planned from scratch "
                            "(its bottleneck is found anew on every map)")
    # parameters are checked when the controller is built: do it once before the runs
    from navlab.local import registry as controllers

    controllers.make(scen.controller, scen.robot, scen.controller_params)

    from navlab.sim.navigator import simulate as run_one

    runs = []
    show = sys.stderr.isatty() and not json_out and trials > 1
    for k in range(trials):
        record = gif is not None and k == 0
        run = run_one(scen, seed=seed + k, record=record,
                      scan_every=scen.sim.dt if record else 2.0)
        runs.append(run)
        if show:
            print(f"\rtrial {k + 1}/{trials}", end="", file=sys.stderr, flush=True)
    if show:
        print(file=sys.stderr)
    if plot is not None:
        from navlab.viz.sim import plot_run

        with writing("--plot", plot):
            plot_run(runs if trials > 1 else runs[0], plot, view=view)
    if gif is not None:
        from navlab.viz.sim import animate_run

        with writing("--gif", gif):
            animate_run(runs[0], gif, view=view)
    if trajectory is not None:
        from navlab.io._common import atomic_write

        with writing("--trajectory", trajectory):
            atomic_write({trajectory: runs[0].trajectory_csv().encode()})
    if json_out:
        if trials == 1:
            _echo(json.dumps(runs[0].to_dict()))
        else:
            _echo(json.dumps({"trials": [r.to_dict() for r in runs], "summary": summarize(runs)}))
    else:
        head = (f"{scen.name}: {scen.controller} + {scen.planner.name}" if scen.planner.name
                else f"{scen.name}: {scen.controller} alone")
        robots = f", {len(scen.fleet)} robots" if scen.others else ""
        _echo(head + f" ({len(scen.moving)} moving obstacles{robots}, dt {scen.sim.dt:g} s)")
        for r in runs:
            if r.robots:
                for rb in r.robots:
                    _echo(f"  {rb['name']}: {rb['reason']} after {rb['time_s']:.1f} s, "
                          f"{rb['path_length_m']:.2f} m, {rb['collisions']} collisions, "
                          f"gap to what moves {_gap(rb['min_gap_moving_m'])}")
            else:
                _echo("  " + _line(r))
        if trials > 1:
            sm = summarize(runs)
            _echo(f"  success {sm['successes']}/{sm['trials']}, time {sm['time_s_mean']} s "
                  f"(sd {sm['time_s_std']}), length {sm['path_length_m_mean']} m, collisions "
                  f"{sm['collisions_total']}")
        if runs[0].robots:      # each robot's notable events, under its name
            for rb, fr in zip(runs[0].robots, runs[0].fleet_runs, strict=True):
                for line in grouped_events(fr.events, _SHOWN):
                    _echo(f"  {rb['name']} {line}")
        else:
            for line in grouped_events(runs[0].events, _SHOWN):  # each note once
                _echo(f"  {line}")
        for flag, path in (("picture", plot), ("animation", gif), ("trajectory", trajectory)):
            if path is not None:
                _echo(f"{flag}: {path}")
    return EXIT_OK if all(r.success for r in runs) else EXIT_NO_PATH



def compare_table(rows: list[tuple[str, dict[str, Any]]]) -> list[str]:
    r"""The comparison table's lines: one row per controller from its :func:`summarize`.

    Examples
    --------
    >>> from types import SimpleNamespace as R
    >>> run = R(success=True, reason="goal reached", time_s=10.0, path_length_m=5.0,
    ...         min_clearance_m=0.3, collisions=0, replans=0, compute_ms_median=0.5)
    >>> print("\n".join(compare_table([("bug2", summarize([run]))])))
    controller       success   time s  length m  clearance m  collisions  step ms  reasons
    bug2                 1/1     10.0      5.00        0.300           0    0.500  goal reached 1
    """

    def num(v: float | None, fmt: str) -> str:
        return "-" if v is None else format(v, fmt)

    out = [f"{'controller':<14} {'success':>9} {'time s':>8} {'length m':>9} "
           f"{'clearance m':>12} {'collisions':>11} {'step ms':>8}  reasons"]
    for name, sm in rows:
        reasons = ", ".join(f"{k} {v}" for k, v in sm["reasons"].items())
        out.append(f"{name:<14} {str(sm['successes']) + '/' + str(sm['trials']):>9} "
                   f"{num(sm['time_s_mean'], '.1f'):>8} "
                   f"{num(sm['path_length_m_mean'], '.2f'):>9} "
                   f"{num(sm['min_clearance_m_min'], '.3f'):>12} "
                   f"{sm['collisions_total']:>11} "
                   f"{num(sm['compute_ms_median_mean'], '.3f'):>8}  {reasons}")
    return out


def _compare(scen: Any, names: str, *, planner: str | None, replanner: str | None, seed: int,
             trials: int, time_limit: float | None, json_out: bool, plot: Path | None,
             view: str = "known") -> int:
    """``--compare``: every named controller on the same scenario and seeds."""
    from navlab.local import registry
    from navlab.sim.navigator import simulate as run_one

    wanted = [n.strip() for n in names.split(",") if n.strip()]
    if not wanted:
        raise InvalidOption("--compare: give controller names separated by commas, e.g. "
                            "--compare dwa,vfh,nd")
    if len(set(wanted)) != len(wanted):
        raise InvalidOption(f"--compare: a controller is named twice in {names!r}")
    for n in wanted:
        registry.get(n)
    if planner is not None and planner not in ("none", "sipp"):  # sipp: not in the registry
        from navlab.planners import registry as planners

        planners.get(planner)
    results: list[tuple[str, list[Any]]] = []
    show = sys.stderr.isatty() and not json_out
    total = len(wanted) * trials
    done = 0
    for name in wanted:
        sc = scen.with_overrides(controller=name, planner=planner, time_limit=time_limit,
                                 replanner=replanner)
        if name == scen.controller:
            sc = sc.with_overrides(controller_params=dict(scen.controller_params))
        runs = []
        for k in range(trials):
            runs.append(run_one(sc, seed=seed + k))
            done += 1
            if show:
                print(f"\r{name}: trial {k + 1}/{trials} ({done}/{total})", end=" " * 8,
                      file=sys.stderr, flush=True)
        results.append((name, runs))
    if show:
        print(file=sys.stderr)
    plan_name = results[0][1][0].planner
    if plot is not None:
        from navlab.viz.sim import plot_run

        with writing("--plot", plot):
            plot_run([runs[0] for _, runs in results], plot,
                     title=f"{scen.name}: " + ", ".join(wanted)
                     + (f" + {plan_name}" if plan_name != "none" else " alone")
                     + f" (seed {seed})", view=view)
    rows = [(name, summarize(runs)) for name, runs in results]
    if json_out:
        _echo(json.dumps({
            "scenario": scen.name, "planner": plan_name,
            "seeds": list(range(seed, seed + trials)),
            "controllers": [{"controller": name, "summary": sm,
                             "trials": [r.to_dict() for r in runs]}
                            for (name, sm), (_, runs) in zip(rows, results, strict=True)],
        }))
    else:
        limit = scen.with_overrides(time_limit=time_limit).sim.time_limit
        head = f"{scen.name}: " + ("alone" if plan_name == "none" else f"with {plan_name}")
        _echo(head + f", seeds {seed}..{seed + trials - 1}, dt {scen.sim.dt:g} s, "
              f"time limit {limit:g} s")
        for line in compare_table(rows):
            _echo("  " + line)
        for name, runs in results:
            for line in grouped_events(runs[0].events,
                                       ("unreachable", "local minimum", "collision")):
                _echo(f"  {name} (seed {runs[0].seed}) {line}")
        if plot is not None:
            _echo(f"picture: {plot}")
    # 0 only when every trial of every controller reached the goal (as the help says)
    return EXIT_OK if all(r.success for _, runs in results for r in runs) else EXIT_NO_PATH


def _simulate_car(scen: Any, *, controller: str | None, planner: str | None,
                  time_limit: float | None, json_out: bool, plot: Path | None,
                  gif: Path | None, trajectory: Path | None, others: dict[str, Any]) -> int:
    """``navlab simulate`` of a car's scenario (:mod:`navlab.sim.car`)."""
    from navlab.sim.car import drive_car

    for flag, value in others.items():
        if value is not None:
            raise InvalidOption(f"{flag} does not apply to a car's scenario yet (one run, "
                                "its planner and tracker)")
    if planner is not None and planner != "hybrid-astar":
        raise InvalidOption(f"--planner {planner}: a car plans with hybrid-astar")
    scen = scen.with_overrides(controller=controller, time_limit=time_limit)
    run = drive_car(scen)
    if plot is not None:
        from navlab.viz.car import plot_car_run

        with writing("--plot", plot):
            plot_car_run(scen, run, plot)
    if gif is not None:
        from navlab.viz.car import animate_car_run

        with writing("--gif", gif):
            animate_car_run(scen, run, gif)
    if trajectory is not None:
        from navlab.io._common import atomic_write

        rows = ["t,x,y,theta,v,steer"] + [",".join(f"{v:.6g}" for v in r)
                                           for r in run.trajectory.tolist()]
        with writing("--trajectory", trajectory):
            atomic_write({trajectory: ("\n".join(rows) + "\n").encode()})
    if json_out:
        _echo(json.dumps(run.to_dict()))
    else:
        car = scen.robot
        _echo(f"{scen.name}: car {car.length:g} x {car.width:g} m (turning radius "
              f"{car.min_turn_radius:.2f} m), hybrid-astar + {scen.controller}")
        _echo(f"  {run.reason} after {run.time_s:.1f} s, {run.length_m:.2f} m driven, "
              f"{run.cusps_driven} cusp{'s' if run.cusps_driven != 1 else ''}, "
              f"{run.collisions} collisions, {run.replans} re-plans")
        _echo(f"  final pose {run.position_error_m * 100:.1f} cm and "
              f"{run.heading_error_deg:.1f} deg from the goal's; body's least clearance "
              + ("-" if not math.isfinite(run.min_clearance_m)
                 else f"{run.min_clearance_m * 100:.1f} cm"))
        _echo(f"  planning {', '.join(f'{m:.0f}' for m in run.plan_ms)} ms")
        for e in run.events:
            if e["kind"] in ("collision", "replan"):
                _echo(f"  {e['t']:.2f} s {e['kind']}: {e['note']}")
        if plot is not None:
            _echo(f"picture: {plot}")
        if gif is not None:
            _echo(f"animation: {gif}")
    return EXIT_OK if run.success else EXIT_NO_PATH
