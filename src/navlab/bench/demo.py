"""``navlab demo``: the main job on built-in data.

1. The comparison study's two 10x10 scenarios, each under the study's own cost model
   (8 neighbours, every move 1, diagonal squeezes allowed) and under MovingAI's
   (octile, no corner cutting): every registered planner, with the study's reported
   figures beside ours and, where they differ, the reason, worked out from the map.
2. MovingAI's arena map: every planner on scenario lines across the buckets, and A*
   on every line against the published optimal lengths.
3. The robot scenario ``arena`` (a 3 m room, not MovingAI's map): the shortest and the
   safest path of a round robot, raw and post-processed, with lengths and clearances.
4. Moves that slip (MovingAI's arena, slip 0.2, a collision cost): A*'s path replayed
   open loop, A* re-planned every step, and the MDP's optimal policy, executed in the
   same seeded stochastic world (``mdp-arena.png``).

Every number printed is computed in this run; nothing is copied from the study except
the figures shown in its "study" column.
"""

from __future__ import annotations

import glob
import math
import os
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from navlab.bench.tables import format_table
from navlab.core.grid import GridMap
from navlab.core.problem import MoveModel, Problem
from navlab.core.result import PlanResult
from navlab.io.builtin import (
    MOVINGAI_MODEL,
    STUDY_MODEL,
    StudyScenario,
    movingai_arena,
    study_scenarios,
)
from navlab.path.validate import check_path
from navlab.planners import registry
from navlab.planners.api import compare

__all__ = ["DemoReport", "explain_study", "robot_arena_section", "run_demo",
           "uncertainty_section"]

Echo = Callable[[str], None]


@dataclass
class DemoReport:
    """What the demo computed: text sections and the files it wrote."""

    sections: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    arena_matches: tuple[int, int] = (0, 0)


def _model_kwargs(m: MoveModel) -> dict[str, Any]:
    return {
        "connectivity": m.connectivity,
        "diagonal_cost": m.diagonal_cost,
        "corner_cutting": m.corner_cutting,
    }


def ascii_map(grid: GridMap, start: tuple[int, int], goal: tuple[int, int]) -> str:
    """The map as text: ``#`` blocked, ``.`` free, ``S`` start, ``G`` goal."""
    rows = [["#" if b else "." for b in row] for row in grid.occupancy.tolist()]
    rows[start[1]][start[0]] = "S"
    rows[goal[1]][goal[0]] = "G"
    return "\n".join("    " + " ".join(r) for r in rows)


def _grid_planners(problem: Problem | None = None) -> list[str]:
    """The grid graph searches (the study compares those), that can solve ``problem``."""
    return [s.name for s in registry.specs()
            if s.family == "graph" and (problem is None or s.supports(problem))]


def _skipped(problem: Problem) -> list[str]:
    """One line per grid planner that cannot solve this kind of problem."""
    return [f"{spec.name} not run: it {spec.requires(problem)}"
            for spec in registry.specs() if spec.family == "graph"
            and not spec.supports(problem)]


def _table(results: list[PlanResult], reported: dict[str, int] | None) -> str:
    head = ["planner", "found", "cost", "moves", "expanded", "generated", "frontier",
            "time ms", "optimal"]
    if reported is not None:
        head.append("study")
    rows = []
    for r in results:
        row = [
            r.algorithm,
            "yes" if r.found else "no",
            f"{r.cost:.3f}" if r.found else "-",
            str(r.steps) if r.found else "-",
            str(r.expanded),
            str(r.generated),
            str(r.max_frontier),
            f"{r.time_ms:.3f}",
            "yes" if r.optimal else "no",
        ]
        if reported is not None:
            row.append(str(reported.get(r.algorithm, "")))
        rows.append(row)
    return format_table(head, rows)


def explain_study(sc: StudyScenario, results: list[PlanResult], model: MoveModel) -> list[str]:
    """Reasons, worked out from the map, for each study figure that differs from ours."""
    by_name = {r.algorithm: r for r in results}
    optimum = min((r.cost for r in results if r.found and r.optimal), default=math.inf)
    lines: list[str] = []
    if not math.isfinite(optimum):
        squeezes = {a: check_path(sc.grid, p, STUDY_MODEL).squeezes
                    for a, p in sc.reported_paths.items()}
        lines.append(
            "no path exists under this model: every planner exhausted the reachable region. "
            "The study's paths need diagonal moves between two blocked cells ("
            + ", ".join(f"{a}: {n}" for a, n in squeezes.items())
            + "), which this model forbids."
        )
        return lines
    if model != STUDY_MODEL:
        best = next(r for r in results if r.found and r.optimal and r.cost == optimum)
        lines.append(
            f"the optimum under this model costs {optimum:.4f} over {best.steps} moves; the "
            "study's figures count moves under its own model, so they are not comparable here."
        )
        for alg, reported_path in sc.reported_paths.items():
            chk = check_path(sc.grid, reported_path, model)
            if chk.valid:
                lines.append(f"the study's {alg} path ({chk.steps} moves) is valid here and "
                             f"costs {chk.cost:.4f}.")
            else:
                lines.append(f"the study's {alg} path ({chk.steps} moves) is not a path under "
                             f"this model: {chk.corner_cuts} of its diagonal moves cut a "
                             f"corner ({chk.squeezes} pass between two blocked cells).")
        return lines
    for alg, reported in sc.reported_steps.items():
        ours = by_name.get(alg)
        if ours is None or not ours.found:
            continue
        listed = sc.reported_paths.get(alg)
        listed_txt = ""
        if listed is not None:
            chk = check_path(sc.grid, listed, model)
            state = "valid" if chk.valid else "invalid (" + "; ".join(chk.problems) + ")"
            listed_txt = f"; the path in its text has {chk.steps} moves and is {state}"
        if ours.steps == reported:
            lines.append(f"{alg}: {ours.steps} moves, as the study reports{listed_txt}.")
            continue
        if ours.optimal:
            lines.append(
                f"{alg}: the study reports {reported} moves, but under this model the optimum "
                f"is {optimum:g} (every optimal planner here agrees, and the tests check "
                f"them against scipy's Dijkstra): {reported} cannot come from a correct "
                f"{alg}{listed_txt}."
            )
        else:
            lines.append(
                f"{alg}: the study reports {reported} moves, navlab's {alg} takes {ours.steps}. "
                f"{alg} guarantees no optimum, and which of several cells with equal "
                f"heuristic it takes first (tie-breaking, neighbour order) changes its path"
                f"{listed_txt}."
            )
    if sc.note:
        lines.append(f"the study itself is inconsistent here: {sc.note}.")
    return lines


#: JPS's kernels in a process of their own, called as the demo calls them (``compare``
#: with and without the recorded search of the pictures): the one-call entry, the
#: search it shares with the recorded one, and the jump table.
_JPS_WARM = """if True:
    import numpy as np
    from navlab import GridMap, compare
    occ = np.zeros((6, 8), dtype=bool)
    occ[1:5, 4] = True
    g = GridMap.from_occupancy(occ)
    for record in (True, False):
        compare(g, (0, 2), (7, 2), ["jps"], record=record)
"""


def _compile_jps_aside() -> subprocess.Popen[bytes] | None:
    """On a cold kernel cache, compile JPS's kernels in a second process; else ``None``.

    JPS's are the demo's largest kernels (about half of a first demo's compilation, one
    core busy for 12 s); the demo compiles the other planners' meanwhile on the other
    core, and waits for this process only where it first runs JPS, which then loads
    them from numba's disk cache. A failed or slow process costs nothing but the wait:
    the demo compiles what it does not find.
    """
    from navlab.core.jit import cache_dir

    root = cache_dir()
    if root is None:
        return None
    cached = all(glob.glob(os.path.join(root, "**", f"_jps.{name}-*.nbi"), recursive=True)
                 for name in ("jps_plan", "jps_search"))
    if cached:
        return None
    try:
        return subprocess.Popen([sys.executable, "-c", _JPS_WARM], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:
        return None


def _warm_later_sections() -> None:
    """The kernels of the demo's robot and slip sections (C-space, objectives, MDP)."""
    from navlab.mdp.execute import warm_up as warm_mdp
    from navlab.planners.warmup import warm_family

    warm_family("robot")
    warm_mdp()


def _join(proc: subprocess.Popen[bytes] | None,
          meanwhile: Callable[[], object] | None = None) -> None:
    """Wait for ``proc``; while it runs, do ``meanwhile`` (work needed later anyway)."""
    if proc is None:
        return
    if meanwhile is not None and proc.poll() is None:
        meanwhile()
    try:
        proc.wait(timeout=300)
    except subprocess.TimeoutExpired:
        proc.kill()


def run_demo(out: Path, echo: Echo = print) -> DemoReport:
    """Run the demo, print its tables, and write pictures and ``report.md`` into ``out``."""
    aside = _compile_jps_aside()
    try:
        return _run_demo(Path(out), echo, aside)
    finally:
        if aside is not None and aside.poll() is None:  # the demo failed before it waited
            aside.kill()
            aside.wait()


def _run_demo(out: Path, echo: Echo, aside: subprocess.Popen[bytes] | None) -> DemoReport:
    from navlab.io._common import atomic_write
    from navlab.viz import plot_comparison

    out.mkdir(parents=True, exist_ok=True)
    report = DemoReport()
    names = _grid_planners()

    def say(text: str = "") -> None:
        echo(text)
        report.sections.append(text)

    say(f"navlab demo: the {len(names)} grid planners of the registry ({', '.join(names)}); "
        "'navlab compare' runs the any-angle, sampling, roadmap and field planners too")
    say()
    models = [
        ("the study's model", "study", STUDY_MODEL),
        ("MovingAI's model", "movingai", MOVINGAI_MODEL),
    ]
    for sc in study_scenarios():
        say(f"== {sc.name}: 10x10, start {sc.start}, goal {sc.goal} "
            "(navlab cells: x = column, y = row from the top)")
        say(ascii_map(sc.grid, sc.start, sc.goal))
        for label, slug, model in models:
            grid_names = _grid_planners(Problem(sc.grid, sc.start, sc.goal, model))
            # the other planners first, then JPS once its kernels are compiled aside
            first = [n for n in grid_names if n != "jps"]
            got = {r.algorithm: r for r in compare(sc.grid, sc.start, sc.goal, first,
                                                   record=True, **_model_kwargs(model))}
            if "jps" in grid_names:
                _join(aside, _warm_later_sections if aside is not None else None)
                aside = None
                got.update((r.algorithm, r) for r in compare(
                    sc.grid, sc.start, sc.goal, ["jps"], record=True, **_model_kwargs(model)))
            results = [got[n] for n in grid_names]
            say()
            say(f"-- under {label}: {model.describe()}")
            say(_table(results, sc.reported_steps if slug == "study" else None))
            for line in _skipped(Problem(sc.grid, sc.start, sc.goal, model)):
                say(f"   ({line})")
            for line in explain_study(sc, results, model):
                say(f"   * {line}")
            png = out / f"{sc.name}-{slug}-model.png"
            plot_comparison(sc.grid, results, png, suptitle=f"{sc.name}, {model.describe()}")
            report.files.append(png)
        say()

    _join(aside)  # (when the study's models left JPS out)
    grid, scen = movingai_arena()
    say(f"== MovingAI arena.map ({grid.width}x{grid.height}), {len(scen)} published problems")
    picks = [s for s in scen if s.bucket in (3, 6, 9, 12)]
    picks = [next(s for s in picks if s.bucket == b) for b in (3, 6, 9, 12)]
    head = ["line", "planner", "optimal (published)", "cost", "moves", "expanded", "time ms",
            "matches"]
    rows = []
    for s in picks:
        for r in compare(grid, s.start, s.goal, names):
            match = abs(r.cost - s.optimal) <= 1e-4 * max(1.0, s.optimal)
            rows.append([str(s.line), r.algorithm, f"{s.optimal:.4f}", f"{r.cost:.4f}",
                         str(r.steps), str(r.expanded), f"{r.time_ms:.3f}",
                         "yes" if match else ("no" if r.optimal else "-")])
    say(format_table(head, rows))
    ok = 0
    for s in scen:
        r = compare(grid, s.start, s.goal, ["astar"])[0]
        ok += abs(r.cost - s.optimal) <= 1e-4 * max(1.0, s.optimal)
    report.arena_matches = (ok, len(scen))
    say(f"A* (octile, no corner cutting) matches the published optimum on {ok} of "
        f"{len(scen)} arena problems.")
    longest = picks[-1]
    results = compare(grid, longest.start, longest.goal, names, record=True)
    png = out / "movingai-arena.png"
    plot_comparison(grid, results, png, suptitle=f"arena.map line {longest.line}: "
                    f"{longest.start} -> {longest.goal}, published optimum {longest.optimal:.4f}")
    report.files.append(png)
    say()
    robot_arena_section(out, say, report)
    say()
    uncertainty_section(out, say, report)
    md = out / "report.md"
    text = "# navlab demo\n\n```\n" + "\n".join(report.sections) + "\n```\n"
    atomic_write({md: text.encode()})
    report.files.append(md)
    say("wrote: " + ", ".join(str(p) for p in report.files))
    return report


def robot_arena_section(out: Path, say: Echo, report: DemoReport) -> None:
    """The robot scenario ``arena``: shortest and safest paths in metres, side by side.

    Plans each objective for the round robot, post-processes the shortest and the
    safest path (line-of-sight shortcut, smoothing, 0.25 m waypoint spacing), prints
    lengths and clearances, and draws both in ``robot-arena.png``.
    """
    from navlab.cspace import CSpace
    from navlab.geometry import polyline_box_distance
    from navlab.io.builtin import arena_room
    from navlab.path import postprocess
    from navlab.planners.objectives import OBJECTIVES, plan_in_space
    from navlab.viz.robot import plot_robot_plans

    sc = arena_room()
    space = CSpace(sc.grid, sc.radius)
    say(f"== Robot scenario \"{sc.name}\": {sc.description}; start "
        f"({sc.start_xy[0]:g}, {sc.start_xy[1]:g}) m, goal ({sc.goal_xy[0]:g}, "
        f"{sc.goal_xy[1]:g}) m")
    say("   clearance = distance from the robot's centre to the nearest obstacle edge "
        "(walls included); 'block' = to the central block")
    plans = {o: plan_in_space(space, sc.start_xy, sc.goal_xy, objective=o, world=True)
             for o in OBJECTIVES}
    block = sc.obstacles_xy[0]

    def m3(v: float | None) -> str:
        return "-" if v is None else f"{v:.3f}"

    head = ["objective", "path", "waypoints", "length m", "min clearance m",
            "mean clearance m", "from block m", "max turn deg", "expanded"]
    rows = []
    processed = {}
    for name, p in plans.items():
        m = p.metrics
        assert m is not None
        rows.append([name, "planned", str(m.waypoints), m3(m.length_m), m3(m.min_clearance_m),
                     m3(m.mean_clearance_m), m3(polyline_box_distance(p.path_xy, block)),
                     f"{m.max_turn_deg:.0f}", str(p.result.expanded)])
        if name in ("shortest", "safest"):
            pp = postprocess(p.result.path, space, shortcut_path=True, smooth=True,
                             min_spacing_m=0.25, grid=p.planning_grid)
            processed[name] = pp
            pm = pp.metrics
            assert pm is not None and pp.points_xy is not None
            rows.append([name, "post-processed", str(pm.waypoints), m3(pm.length_m),
                         m3(pm.min_clearance_m), m3(pm.mean_clearance_m),
                         m3(polyline_box_distance(pp.points_xy, block)),
                         f"{pm.max_turn_deg:.0f}", ""])
    say(format_table(head, rows))
    safest, shortest = plans["safest"], plans["shortest"]
    assert safest.metrics is not None and shortest.metrics is not None
    assert safest.metrics.length_m is not None and shortest.metrics.length_m is not None
    res = sc.grid.resolution or 1.0
    where = []
    for role, cell in (("start", safest.result.start), ("goal", safest.result.goal)):
        if math.isclose(space.clearance_cells[cell[1], cell[0]] * res, safest.bottleneck_m or 0):
            where.append(role)
    set_by = f", set by the {' and the '.join(where)}" if where else ""
    say(f"   * shortest inflates the obstacles by the radius and minimises length; balanced "
        f"adds {plans['balanced'].safety_weight:g} x the ROS-style safety cost "
        f"(inflation_radius {plans['balanced'].inflation_radius:g} m, cost_scaling_factor "
        f"{plans['balanced'].cost_scaling_factor:g}/m); safest first keeps the widest "
        f"clearance any path can ({m3(safest.bottleneck_m)} m here{set_by}), then adds "
        f"{safest.safety_weight:g} x the safety cost.")
    say(f"   * the safest path keeps {polyline_box_distance(safest.path_xy, block):.3f} m from "
        f"the block, the shortest {polyline_box_distance(shortest.path_xy, block):.3f} m; "
        f"the safest is {safest.metrics.length_m - shortest.metrics.length_m:.3f} m longer "
        f"as planned.")
    say("   * post-processing: the fewest waypoints with line of sight in C-space (never "
        "costlier under the objective's cost layer), gradient smoothing that never leaves "
        "free C-space, then waypoints at least 0.25 m apart where line of sight allows.")
    png = out / "robot-arena.png"
    titles = []
    for name in ("shortest", "safest"):
        pm, xy = processed[name].metrics, processed[name].points_xy
        assert pm is not None and xy is not None
        titles.append(f"{name}: {m3(pm.length_m)} m, {pm.waypoints} waypoints\n"
                      f"clearance min {m3(pm.min_clearance_m)} m, mean "
                      f"{m3(pm.mean_clearance_m)} m; {m3(polyline_box_distance(xy, block))} m "
                      "from the block")
    plot_robot_plans(
        [shortest, safest], png, processed=[processed["shortest"], processed["safest"]],
        titles=titles,
        suptitle=f"Robot scenario \"{sc.name}\": 3 m room, 0.5 m block, robot radius "
        f"{sc.radius:g} m (dashed: planned cells; dots: post-processed waypoints)",
    )
    report.files.append(png)
    say("")


#: The uncertainty section's query: along row 19 of arena.map, past two pillars' corners.
UNCERTAINTY_QUERY = ((2, 19), (46, 19))


def uncertainty_section(out: Path, say: Echo, report: DemoReport, *, episodes: int = 2000,
                        seed: int = 0) -> None:
    """Planning under uncertainty on MovingAI's arena: the plan vs the policy, executed.

    Moves slip with probability 0.2 (0.8 / 0.1 / 0.1) and a bump costs 5. Value
    iteration gives the expected cost-to-go and the policy; then A*'s shortest path
    (replayed open loop), the shortest-path policy (A* re-planned every step) and the
    MDP's policy each run ``episodes`` seeded episodes in the same world.
    """
    from navlab.mdp import compare_execution
    from navlab.viz.mdp import plot_execution

    grid, _ = movingai_arena()
    start, goal = UNCERTAINTY_QUERY
    cmp = compare_execution(grid, start, goal, slip=0.2, collision_cost=5.0,
                            episodes=episodes, seed=seed)
    vi = cmp.optimal
    say(f"== Moves that slip: arena.map {start} -> {goal}, slip 0.2 (0.8 aimed, 0.1 each "
        "side), a bump costs 5")
    say(f"value iteration: {vi.iterations} sweeps to a Bellman residual of "
        f"{vi.residual:.2g} ({vi.time_ms:.0f} ms); A*'s path costs {cmp.astar.cost:.3f} "
        f"without slips; the policy's expected cost is {vi.expected_cost(start):.3f}")
    head = ["strategy", "arrived", "mean cost", "mean cost (arrived)", "bumps", "steps"]
    rows = [[s.name, f"{s.success_rate:.3f}", f"{s.mean_cost:.3f}",
             "-" if not math.isfinite(s.mean_cost_success) else f"{s.mean_cost_success:.3f}",
             f"{s.mean_bumps:.3f}", f"{s.mean_steps:.1f}"] for s in cmp.stats]
    say(f"{episodes} seeded episodes each (the same random draws for every strategy):")
    say(format_table(head, rows))
    say("   astar-open-loop replays A*'s moves whatever happens; astar-closed-loop re-plans "
        "from wherever the robot is; mdp-policy knows that moves slip and keeps its distance "
        "from the pillars' corners.")
    png = out / "mdp-arena.png"
    plot_execution(cmp, png)
    report.files.append(png)
