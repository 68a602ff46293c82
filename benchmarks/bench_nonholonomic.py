#!/usr/bin/env python3
"""(x, y, theta) planning for a car: navlab's Hybrid A* against OMPL in the same run.

    bash benchmarks/run.sh nonholonomic [--budgets 0.5,2] [--seeds 3] [--maps a,b]
    python benchmarks/bench_nonholonomic.py ...      # with ompl installed (pip install ompl)

The problems, with a car 1 m x 0.5 m (its pose point the rear axle, 0.2 m of it behind)
turning no tighter than 1 m:

* ``parallel-parking``: an 8 x 4 m street at 0.05 m per cell, a 1.6 m slot between two
  parked cars against the kerb; from the lane into the slot.
* ``garage``: a 0.9 m wide garage; the car backs into it.
* ``narrow-turn``: an L-shaped corridor 1.2 m wide; round the corner.
* two MovingAI maps (``brc000d``, ``Berlin_0_256``) read as 0.25 m per cell (the car
  4 x 2 cells, radius 4 cells), ``--queries`` scenario lines each (default 1) from the
  middle buckets whose ends are joined with room for the car's circumscribed disc,
  with headings drawn from a seeded generator among those the car fits.

Planners: navlab's ``hybrid-astar`` (``car``: forward and reverse, and ``car-forward``)
and OMPL's ``RRTstar`` and ``BITstar`` in ``ReedsSheppStateSpace`` (against ``car``) and
``DubinsStateSpace`` (against ``car-forward``), at equal time budgets. Both libraries
test exactly the same things: OMPL's state validity checker is navlab's exact footprint
test (:func:`navlab.geometry.footprint.poses_collide`) and its motion validator
navlab's motion check (the Reeds-Shepp or Dubins curve sampled so that no point of the
footprint moves more than half a cell, each sample tested grown by a quarter cell), so
neither can pass a motion the other would refuse. OMPL runs through its Python
bindings, with these checks as Python callbacks, as a user of ``pip install ompl``
would run it. Lengths are in cells along the curves; OMPL's is its path's length in
its state space (the sum of the curve lengths).

Printed per problem: each planner's success rate over seeds, median length and median
time (navlab: its own time to the answer; OMPL: its budget, an anytime planner), and
the targets of the issue: Hybrid A* at least as short as OMPL's best and in less time
on every problem. PythonRobotics' Hybrid A* is not on PyPI and has no published
timings to quote. Writes ``benchmarks/results/nonholonomic-DATE.json``.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import navlab
from navlab import GridMap
from navlab.core.problem import Problem
from navlab.geometry.footprint import Footprint, poses_collide
from navlab.planners.pose._common import motion_poses
from navlab.planners.pose.hybrid_astar import hybrid_astar

HERE = Path(__file__).resolve().parent
DATA = HERE.parent.parent / "shared" / "data" / "movingai"
RES = 0.05
#: the car in metres: 1 x 0.5, the pose point (rear axle) 0.2 m from the back
CAR_M = Footprint.rect(1.0, 0.5, 0.3)
RADIUS_M = 1.0
STEP = 0.5      # the motion check: no footprint point moves more than this (cells)


def room(w_m: float, h_m: float, boxes: list[tuple[float, float, float, float]],
         name: str) -> GridMap:
    """A room with a wall round it and boxes (metres, origin at the bottom left)."""
    h, w = round(h_m / RES), round(w_m / RES)
    occ = np.zeros((h, w), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    for x0, y0, x1, y1 in boxes:
        occ[h - round(y1 / RES):h - round(y0 / RES), round(x0 / RES):round(x1 / RES)] = True
    return GridMap(occ, resolution=RES, name=name)


def cell_pose(grid: GridMap, x: float, y: float, deg: float) -> tuple[float, float, float]:
    px, py = grid.world_to_point((x, y)).tolist()
    return px, py, math.radians(deg)


def built_in_problems() -> list[dict]:
    out = []
    street = room(8.0, 4.0, [(0.0, 0.0, 8.0, 0.5), (0.5, 0.5, 2.0, 1.0),
                             (3.6, 0.5, 5.1, 1.0)], "parallel-parking")
    out.append({"name": "parallel-parking", "grid": street,
                "start": cell_pose(street, 1.0, 2.2, 0), "goal": cell_pose(street, 2.4, 0.78, 0)})
    garage = room(6.0, 5.0, [(2.5, 3.2, 2.55, 5.0), (3.45, 3.2, 3.5, 5.0)], "garage")
    out.append({"name": "garage", "grid": garage,
                "start": cell_pose(garage, 1.0, 1.2, 0), "goal": cell_pose(garage, 3.0, 4.55, -90)})
    turn = room(6.0, 6.0, [(0.0, 1.7, 4.3, 6.0), (5.5, 0.0, 6.0, 6.0)], "narrow-turn")
    out.append({"name": "narrow-turn", "grid": turn,
                "start": cell_pose(turn, 0.8, 1.0, 0), "goal": cell_pose(turn, 4.9, 4.6, 90)})
    for p in out:
        p.update(footprint=CAR_M.scaled(1 / RES), radius=RADIUS_M / RES)
    return out


def movingai_problems(names: list[str], queries: int, seed: int) -> list[dict]:
    from navlab.io import load_map, read_scenarios

    out = []
    rng = np.random.default_rng(seed)
    fp = CAR_M.scaled(4.0)                 # 0.25 m per cell: the car 4 x 2 cells
    for name in names:
        path = DATA / f"{name}.map"
        if not path.exists():
            print(f"{path} not found: skipped (the shared MovingAI data)", file=sys.stderr)
            continue
        grid = load_map(path)
        scen = read_scenarios(DATA / f"{name}.map.scen")
        occ = grid.occupancy
        # lines whose ends are joined through room for the car (the longest ones cross the
        # whole map through doors a car of this size cannot pass), from the middle buckets
        from scipy import ndimage

        from navlab.cspace.clearance import clearance_cells

        # where the car can turn round on the spot's worth of room: its circumscribed disc
        wide = clearance_cells(grid, edge_is_wall=True) > fp.circumscribed_radius + 0.5
        labels, _ = ndimage.label(wide, structure=np.ones((3, 3)))
        top = max(s.bucket for s in scen)
        picked = 0
        for s in sorted(scen, key=lambda s: abs(s.bucket - top // 2)):
            a, c = labels[s.start[1], s.start[0]], labels[s.goal[1], s.goal[0]]
            if a == 0 or a != c:
                continue
            poses = []
            for cell in (s.start, s.goal):
                ok = [th for th in rng.uniform(-math.pi, math.pi, 24)
                      if not poses_collide(occ, np.zeros(occ.shape), fp,
                                           [(cell[0], cell[1], th)])[0]]
                if ok:
                    poses.append((float(cell[0]), float(cell[1]), float(ok[0])))
            if len(poses) == 2:
                out.append({"name": f"{name}#{s.line}", "grid": grid, "start": poses[0],
                            "goal": poses[1], "footprint": fp, "radius": 4.0})
                picked += 1
            if picked == queries:
                break
    return out


# ------------------------------------------------------------------ navlab
def navlab_run(p: dict, kinematics: str, budget: float) -> dict:
    grid = p["grid"]
    s, g = p["start"], p["goal"]
    prob = Problem(grid, (round(s[0]), round(s[1])), (round(g[0]), round(g[1])))
    r = hybrid_astar(prob, kinematics=kinematics, min_turn_radius=p["radius"],
                     footprint=p["footprint"], start_pose=s, goal_pose=g,
                     budget=navlab.Budget(time_limit=budget))
    return {"found": r.found, "length": r.stats["arc_length"] if r.found else None,
            "time_ms": r.time_ms, "setup_ms": r.setup_ms, "expanded": r.expanded,
            "cusps": len(r.cusps) if r.found else None}


def navlab_sampling_run(p: dict, kinematics: str, planner: str, budget: float,
                        seed: int) -> dict:
    """navlab's sampling planner ``planner`` (``rrt-star``, ...) in (x, y, theta) for ``budget`` s.

    Steering ``reeds-shepp`` for ``car``, ``dubins`` for ``car-forward``; the same footprint
    test and motion check (``check_step`` 0.5, samples grown by a quarter cell) as OMPL's
    callbacks below. Lengths along the curves (``arc_length``).
    """
    from navlab.planners import registry

    grid = p["grid"]
    s, g = p["start"], p["goal"]
    prob = Problem(grid, (round(s[0]), round(s[1])), (round(g[0]), round(g[1])))
    r = registry.get(planner).func(
        prob, steering="reeds-shepp" if kinematics == "car" else "dubins",
        min_turn_radius=p["radius"], footprint=p["footprint"], start_pose=s, goal_pose=g,
        check_step=STEP, seed=seed, budget=navlab.Budget(time_limit=budget))
    return {"found": r.found, "length": r.stats["arc_length"] if r.found else None,
            "time_ms": r.time_ms, "first_ms": r.stats.get("time_to_first_ms"),
            "iterations": r.stats.get("iterations"), "tree_nodes": r.stats.get("tree_nodes"),
            "collision_checks": r.stats["collision_checks"]}


# ------------------------------------------------------------------ OMPL
def ompl_run(ob, og, ou, p: dict, space_name: str, planner: str, budget: float,
             seed: int) -> dict:
    from navlab.curves import dubins, reeds_shepp

    ou.RNG.setSeed(seed + 1)
    grid, fp, radius = p["grid"], p["footprint"], p["radius"]
    occ = np.ascontiguousarray(grid.occupancy)
    from navlab.cspace.clearance import clearance_cells

    clear = clearance_cells(grid, edge_is_wall=True)
    h, w = occ.shape
    space = getattr(ob, space_name)(radius)
    b = ob.RealVectorBounds(2)
    b.setLow(0, -0.5)
    b.setHigh(0, w - 0.5)
    b.setLow(1, -(h - 0.5))
    b.setHigh(1, 0.5)
    space.setBounds(b)
    si = ob.SpaceInformation(space)
    curve = reeds_shepp if space_name.startswith("Reeds") else dubins
    counts = [0, 0]

    def valid(state) -> bool:
        counts[0] += 1
        return not poses_collide(occ, clear, fp, [(state.getX(), -state.getY(),
                                                   state.getYaw())])[0]

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest) -> bool:
            counts[1] += 1
            a = (s1.getX(), s1.getY(), s1.getYaw())
            c = curve(a, (s2.getX(), s2.getY(), s2.getYaw()), radius)
            motions = [(0.0 if k == "S" else (1.0 if k == "L" else -1.0) / radius, s)
                       for k, s in c.segments if s]
            up = motion_poses(a, motions, STEP, fp.circumscribed_radius)
            if len(up) == 0:
                return True
            cells = up.copy()
            cells[:, 1] = -cells[:, 1]
            return not poses_collide(occ, clear, fp, cells, pad=STEP / 2,
                                     first_only=True).any()

    si.setStateValidityChecker(valid)
    mv = Motion(si)
    si.setMotionValidator(mv)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    for st, q in ((s, p["start"]), (g, p["goal"])):
        st.setX(q[0])
        st.setY(-q[1])
        st.setYaw(q[2])
    pdef.setStartAndGoalStates(s, g, 1e-9)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    pl = getattr(og, planner)(si)
    pl.setProblemDefinition(pdef)
    pl.setup()
    t0 = time.perf_counter()
    pl.solve(budget)
    elapsed = (time.perf_counter() - t0) * 1e3
    found = pdef.hasExactSolution()
    return {"found": bool(found),
            "length": float(pdef.getSolutionPath().length()) if found else None,
            "time_ms": elapsed, "state_checks": counts[0], "motion_checks": counts[1]}


def med(values: list[float]) -> float | None:
    v = [x for x in values if x is not None]
    return statistics.median(v) if v else None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--budgets", default="0.5,2", help="seconds, comma-separated")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--maps", default="brc000d,Berlin_0_256")
    ap.add_argument("--queries", type=int, default=1, help="per MovingAI map")
    ap.add_argument("--no-ompl", action="store_true")
    ap.add_argument("--out", default=str(HERE / "results"))
    args = ap.parse_args()
    budgets = [float(b) for b in args.budgets.split(",")]
    ompl = None
    if not args.no_ompl:
        try:
            from ompl import base as ob
            from ompl import geometric as og
            from ompl import util as ou

            ou.setLogLevel(ou.LOG_NONE)
            ompl = (ob, og, ou)
        except ImportError:
            print("ompl is not installed: bash benchmarks/run.sh nonholonomic installs it "
                  "(or pass --no-ompl)", file=sys.stderr)
            return 2
    problems = built_in_problems() + movingai_problems(
        [m for m in args.maps.split(",") if m], args.queries, seed=7)
    # warm up: compile (or load) the kernels before anything is timed
    warm = built_in_problems()[0]
    navlab_run(warm, "car", 5.0)
    for kin in ("car", "car-forward"):
        navlab_sampling_run(warm, kin, "rrt-star", 0.1, 0)
    load = os.getloadavg()[0]
    print(f"navlab {navlab.__version__}, {platform.python_version()}, load {load:.2f} "
          f"on {os.cpu_count()} cores; budgets {budgets} s; {args.seeds} seeds for OMPL")
    rows = []
    pairs = [("car", "ReedsSheppStateSpace"), ("car-forward", "DubinsStateSpace")]
    for p in problems:
        for kin, space in pairs:
            nav = navlab_run(p, kin, max(budgets))
            row = {"problem": p["name"], "kinematics": kin, "space": space,
                   "navlab": nav, "ompl": {}, "navlab_sampling": {}}
            for budget in budgets:
                row["navlab_sampling"][f"rrt-star@{budget:g}"] = [
                    navlab_sampling_run(p, kin, "rrt-star", budget, k)
                    for k in range(args.seeds)]
            if ompl is not None:
                for planner in ("RRTstar", "BITstar"):
                    for budget in budgets:
                        runs = [ompl_run(*ompl, p, space, planner, budget, k)
                                for k in range(args.seeds)]
                        row["ompl"][f"{planner}@{budget:g}"] = runs
            rows.append(row)
            print_row(row)
            for name, runs in row["navlab_sampling"].items():
                ok = sum(r["found"] for r in runs)
                print(f"  {'navlab ' + name:18} {ok:>5}/{len(runs)} "
                      f"{fmt(med([r['length'] for r in runs])):>8} "
                      f"{fmt(med([r['time_ms'] for r in runs])):>9}")
    targets = summarize(rows, budgets)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"nonholonomic-{dt.date.today().isoformat()}.json"
    path.write_text(json.dumps({"load": load, "budgets": budgets, "rows": rows,
                                "targets": targets}, indent=1))
    print(f"\nwritten {path}")
    return 0


def fmt(v: float | None, d: int = 1) -> str:
    return "-" if v is None else f"{v:.{d}f}"


def print_row(row: dict) -> None:
    nav = row["navlab"]
    print(f"\n{row['problem']}  {row['kinematics']} / {row['space']}")
    print(f"  {'planner':18} {'solved':>7} {'length':>8} {'time ms':>9}")
    print(f"  {'hybrid-astar':18} {int(nav['found']):>5}/1 {fmt(nav['length']):>8} "
          f"{fmt(nav['time_ms']):>9}")
    for name, runs in row["ompl"].items():
        ok = sum(r["found"] for r in runs)
        print(f"  {'ompl ' + name:18} {ok:>5}/{len(runs)} "
              f"{fmt(med([r['length'] for r in runs])):>8} "
              f"{fmt(med([r['time_ms'] for r in runs])):>9}")


def summarize(rows: list[dict], budgets: list[float]) -> dict:
    print("\ntargets: Hybrid A* at least as short as OMPL's best at any budget, in less time "
          "than OMPL's least budget that found a path")
    out = {}
    for row in rows:
        nav = row["navlab"]
        best = [r["length"] for runs in row["ompl"].values() for r in runs if r["found"]]
        ref = min(best) if best else None
        # OMPL's time: the least budget at which it found a path (an anytime planner uses
        # all of it), the largest if it never did
        found_at = [float(name.split("@")[1]) for name, runs in row["ompl"].items()
                    if any(r["found"] for r in runs)]
        their_s = min(found_at) if found_at else max(budgets)
        shorter = nav["found"] and (ref is None or nav["length"] <= ref + 1e-6)
        faster = nav["found"] and nav["time_ms"] < 1e3 * their_s
        key = f"{row['problem']}|{row['kinematics']}"
        out[key] = {"shorter_or_equal": bool(shorter), "faster": bool(faster),
                    "navlab_length": nav["length"], "ompl_best_length": ref,
                    "navlab_time_ms": nav["time_ms"]}
        ratio = "-" if ref is None or not nav["found"] else f"{nav['length'] / ref:.3f}"
        verdict = ("n/a (neither solved)" if ref is None and not nav["found"]
                   else "met" if shorter and faster else "NOT met")
        out[key]["verdict"] = verdict
        print(f"  {key:34} length ratio navlab/OMPL-best {ratio:>6}  {verdict}")
    print("\ntargets: navlab RRT* within 5% of OMPL's RRT* at equal time (median length over "
          "seeds at each budget, and solved at least as often)")
    for row in rows:
        key = f"{row['problem']}|{row['kinematics']}"
        per: dict[str, dict] = {}
        met = True
        for budget in budgets:
            b = f"{budget:g}"
            ours = row.get("navlab_sampling", {}).get(f"rrt-star@{b}", [])
            theirs = row["ompl"].get(f"RRTstar@{b}", [])
            n_ok, o_ok = sum(r["found"] for r in ours), sum(r["found"] for r in theirs)
            n_len = med([r["length"] for r in ours])
            o_len = med([r["length"] for r in theirs])
            ok = n_ok >= o_ok and (o_len is None or (n_len is not None
                                                     and n_len <= 1.05 * o_len))
            met = met and ok
            per[b] = {"navlab_solved": n_ok, "ompl_solved": o_ok, "navlab_length": n_len,
                      "ompl_length": o_len, "met": ok,
                      "ratio": None if n_len is None or o_len is None else n_len / o_len}
        # neither solved at any budget: nothing to compare (null, "n/a")
        compared = any(v["navlab_solved"] or v["ompl_solved"] for v in per.values())
        if key in out:
            out[key]["rrt_star_within_5pct"] = met if compared else None
            out[key]["rrt_star"] = per
        cells = "  ".join(f"@{b}s {v['navlab_solved']}/{v['ompl_solved']} "
                          f"{'-' if v['ratio'] is None else format(v['ratio'], '.3f')}"
                          for b, v in per.items())
        verdict = "n/a (neither solved)" if not compared else "met" if met else "NOT met"
        print(f"  {key:34} solved navlab/OMPL, length ratio: {cells}  {verdict}")
    return out


if __name__ == "__main__":
    sys.exit(main())
