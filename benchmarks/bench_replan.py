#!/usr/bin/env python3
"""Re-planning and planning under uncertainty: D* Lite vs A* from scratch, vs a peer; VI vs scipy.

Run it with ``bash benchmarks/run_replan.sh`` (which also sets up the peer's own
environment, benchmarks/.venv-pmp1, with python-motion-planning 1.1.1) or directly
with ``python benchmarks/bench_replan.py [--quick] [--peer-python PATH]``.

1. **D* Lite vs A* from scratch** on 1024x1024 maps (seeded random 20% and
   rooms-and-doors, from benchmarks/maps.py), two far-apart queries each. The robot
   walks along its path and the map changes; every re-plan is answered by navlab's
   D* Lite and by A* from scratch behind the same interface
   (``make_replanner("astar")``: the compiled A* kernel on the same mutable arrays,
   so no map is rebuilt), their costs compared, and every fifth one checked against
   ``navlab.plan`` on a fresh GridMap of the changed map.

   * *local*: the robot advances 10 cells; a few cells ahead of it (4 to 8 cells on
     its path) become an obstacle of up to 3 cells across the path; now and then a
     cell blocked earlier is freed.
   * *far*: the robot advances 10 cells; a 12x12 block appears on the path two thirds
     of the way to the goal (the previous one is removed).

   Time per re-plan is the wall time of ``move_to`` + ``update`` + ``replan`` for
   each; ``expanded`` is the re-plan's own expansions.
2. **The same local scenario through python-motion-planning 1.1.1's D* Lite** (pure
   Python) on a 128x128 random map it can hold, run in its own environment by
   ``peer_pmp1.py``; navlab's D* Lite runs the same steps here.
3. **Value iteration** on the 1024x1024 random map, slip 0.2, goal at the centre, to
   a Bellman residual of 1e-6; then the final policy's values by scipy's sparse
   direct solve (SuperLU) of ``(I - P) v = c``, and the largest difference.

Prints tables with medians and ratios measured in this run, and writes JSON to
``--out`` (default benchmarks/results/).
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from maps import far_queries, random_map, rooms_map  # noqa: E402

import navlab  # noqa: E402
from navlab import GridMap, plan  # noqa: E402
from navlab.planners.incremental import make_replanner  # noqa: E402


def warm() -> None:
    grid = GridMap.from_occupancy(np.zeros((4, 4), bool))
    for name in ("dstar-lite", "lpastar", "astar"):
        rp = make_replanner(name, grid, (0, 0), (3, 3))
        rp.replan()
        rp.update([(1, 1)], blocked=True)
        rp.move_to((0, 1))
        rp.replan()
    from navlab.mdp import GridMDP, value_iteration

    value_iteration(GridMDP(grid, (3, 3), slip=0.2))
    plan(grid, (0, 0), (3, 3))


def _ahead_wall(path: np.ndarray, k: int, occ_now: np.ndarray, keep: set) -> list:
    """Up to 3 cells across the path at index k (the cell and its two side neighbours)."""
    h, w = occ_now.shape
    x, y = (int(v) for v in path[k])
    dx, dy = (int(v) for v in path[min(k + 1, len(path) - 1)] - path[k])
    side = (-dy, dx) if (dx, dy) != (0, 0) else (1, 0)
    cells = []
    for s in (0, 1, -1):
        c = (x + s * side[0], y + s * side[1])
        if 0 <= c[0] < w and 0 <= c[1] < h and not occ_now[c[1], c[0]] and c not in keep:
            cells.append(c)
    return cells


def make_steps(grid: GridMap, start, goal, kind: str, count: int, seed: int):
    """The change sequence, decided from D* Lite's own paths (recorded, replayed on all)."""
    rng = np.random.default_rng(seed)
    rp = make_replanner("dstar-lite", grid, start, goal)
    path = rp.replan().path
    steps = []
    blocked_hist: list = []
    last_block: list = []
    for _ in range(count):
        if not rp.found or len(path) < 30:
            break
        pos = tuple(int(v) for v in path[10])
        occ = rp.occupancy
        keep = {pos, tuple(goal)}
        if kind == "local":
            k = 10 + int(rng.integers(4, 9))
            blocked = _ahead_wall(path, k, occ, keep)
            freed = []
            near = [c for c in blocked_hist
                    if max(abs(c[0] - pos[0]), abs(c[1] - pos[1])) <= 20 and c not in keep]
            if near and rng.random() < 0.5:
                freed = [near[int(rng.integers(len(near)))]]
                blocked_hist.remove(freed[0])
            blocked_hist += blocked
        else:
            k = 10 + 2 * (len(path) - 10) // 3
            cx, cy = (int(v) for v in path[k])
            h, w = occ.shape
            square = [(x, y) for y in range(max(cy - 6, 0), min(cy + 6, h))
                      for x in range(max(cx - 6, 0), min(cx + 6, w))]
            blocked = [c for c in square if not occ[c[1], c[0]] and c not in keep]
            freed = [c for c in last_block if c not in set(blocked)]
            last_block = blocked
        steps.append({"position": list(pos), "blocked": [list(c) for c in blocked],
                      "freed": [list(c) for c in freed]})
        rp.move_to(pos)
        if blocked:
            rp.update(blocked, blocked=True)
        if freed:
            rp.update(freed, blocked=False)
        path = rp.replan().path
    return steps


def run_steps(grid: GridMap, start, goal, steps, names, check_every: int = 5):
    """Every re-planner through the same steps, interleaved step by step."""
    rps = {n: make_replanner(n, grid, start, goal) for n in names}
    rows = {n: [] for n in names}
    first = {}
    for n, rp in rps.items():
        t = time.perf_counter()
        r = rp.replan()
        first[n] = {"time_ms": (time.perf_counter() - t) * 1e3, "expanded": r.expanded,
                    "cost": r.cost}
    mismatches = []
    for i, st in enumerate(steps):
        costs = {}
        for n, rp in rps.items():
            t = time.perf_counter()
            rp.move_to(st["position"])
            if st["blocked"]:
                rp.update(st["blocked"], blocked=True)
            if st["freed"]:
                rp.update(st["freed"], blocked=False)
            r = rp.replan()
            ms = (time.perf_counter() - t) * 1e3
            rows[n].append({"time_ms": ms, "expanded": r.expanded, "cost": r.cost})
            costs[n] = r.cost
        ref = None
        if i % check_every == 0:
            any_rp = next(iter(rps.values()))
            now = any_rp.grid()
            ref = plan(now, tuple(st["position"]), tuple(goal)).cost
            costs["navlab.plan"] = ref
        vals = list(costs.values())
        if not all(math.isclose(v, vals[0], rel_tol=1e-9) for v in vals):
            mismatches.append((i, costs))
    return first, rows, mismatches


def med(xs):
    return float(np.median(xs)) if len(xs) else math.nan


def summarize(rows_a, rows_b):
    ta = [r["time_ms"] for r in rows_a]
    tb = [r["time_ms"] for r in rows_b]
    ea = [r["expanded"] for r in rows_a]
    eb = [r["expanded"] for r in rows_b]
    return {
        "replans": len(ta),
        "median_ms": med(ta), "median_ms_ref": med(tb),
        "time_ratio": med(tb) / med(ta) if med(ta) > 0 else math.inf,
        "mean_ms": float(np.mean(ta)), "mean_ms_ref": float(np.mean(tb)),
        "median_expanded": med(ea), "median_expanded_ref": med(eb),
        "expanded_total": int(sum(ea)), "expanded_total_ref": int(sum(eb)),
        "expanded_ratio": (sum(eb) / sum(ea)) if sum(ea) else math.inf,
    }


def fmt(v, d=2):
    if isinstance(v, float):
        if math.isinf(v):
            return "inf"
        return f"{v:.{d}f}"
    return str(v)


def table(head, rows):
    from navlab.bench.tables import format_table

    print(format_table(head, [[fmt(c) for c in r] for r in rows]))


def part_dstar(args, out):
    side = 256 if args.quick else 1024
    maps = {f"random {side}, 20%": random_map(side, 0.2, 1), f"rooms {side}": rooms_map(side)}
    count = {"local": 8 if args.quick else args.replans, "far": 4 if args.quick else args.far}
    print(f"== D* Lite vs A* from scratch, per re-plan ({side}x{side}; medians)")
    res = []
    firsts = []
    for mname, occ in maps.items():
        grid = GridMap.from_occupancy(occ)
        for qi, (s, g) in enumerate(far_queries(occ, 2, seed=7)):
            for kind in ("local", "far"):
                steps = make_steps(grid, s, g, kind, count[kind], seed=qi)
                first, rows, bad = run_steps(grid, s, g, steps, ["dstar-lite", "astar"])
                if kind == "local":
                    firsts.append([mname, f"{s}->{g}", first["dstar-lite"]["time_ms"],
                                   first["astar"]["time_ms"], first["dstar-lite"]["expanded"],
                                   first["astar"]["expanded"]])
                sm = summarize(rows["dstar-lite"], rows["astar"])
                sm.update(map=mname, query=[list(s), list(g)], kind=kind, mismatches=len(bad),
                          cells_changed=int(np.mean([len(x["blocked"]) + len(x["freed"])
                                                     for x in steps])) if steps else 0)
                res.append(sm)
                for b in bad:
                    print("  MISMATCH", mname, kind, b)
    head = ["map", "changes", "re-plans", "cells/step", "D* Lite ms", "A* ms", "A*/D* time",
            "D* Lite exp", "A* exp", "A*/D* exp (total)", "mismatches"]
    rows = [[r["map"], r["kind"], r["replans"], r["cells_changed"], r["median_ms"],
             r["median_ms_ref"], r["time_ratio"], r["median_expanded"], r["median_expanded_ref"],
             r["expanded_ratio"], r["mismatches"]] for r in res]
    table(head, rows)
    for kind in ("local", "far"):
        sel = [r for r in res if r["kind"] == kind]
        t = [r["time_ratio"] for r in sel]
        e = [r["expanded_ratio"] for r in sel]
        print(f"  {kind}: A*/D* Lite time per re-plan {min(t):.1f}-{max(t):.1f}x, expansions "
              f"{min(e):.1f}-{max(e):.1f}x (over {len(sel)} query sequences)")
    print("  first plan (D* Lite's full search vs A*), ms and expansions:")
    table(["map", "query", "D* Lite ms", "A* ms", "D* Lite exp", "A* exp"], firsts)
    out["dstar_vs_astar"] = res
    out["first_plan"] = firsts


def part_peer(args, out):
    side = 64 if args.quick else args.peer_side
    occ = random_map(side, 0.2, 3)
    occ[0, 0] = occ[-1, -1] = False
    grid = GridMap.from_occupancy(occ)
    s, g = (0, 0), (side - 1, side - 1)
    steps = make_steps(grid, s, g, "local", 6 if args.quick else args.peer_replans, seed=5)
    print(f"\n== python-motion-planning 1.1.1 D* Lite vs navlab D* Lite "
          f"({side}x{side} random 20%, {len(steps)} local re-plans)")
    py = args.peer_python or str(HERE / ".venv-pmp1" / "bin" / "python")
    if not Path(py).exists():
        print(f"  skipped: {py} not found (bash benchmarks/run_replan.sh sets it up)")
        return
    first, rows, bad = run_steps(grid, s, g, steps, ["dstar-lite"], check_every=1)
    with tempfile.TemporaryDirectory() as tmp:
        qf, rf = Path(tmp) / "q.json", Path(tmp) / "r.json"
        qf.write_text(json.dumps({"occupancy": occ.astype(int).tolist(), "start": list(s),
                                  "goal": list(g), "steps": steps}))
        subprocess.run([py, str(HERE / "peer_pmp1.py"), str(qf), str(rf)], check=True)
        peer = json.loads(rf.read_text())
    ours = rows["dstar-lite"]
    theirs = peer["steps"]
    cost_bad = [i for i, (a, b) in enumerate(zip(ours, theirs, strict=True))
                if b["path_cells"] == 0 or not math.isclose(a["cost"], b["cost"], rel_tol=1e-9)]
    failed = [i for i in cost_bad if theirs[i]["path_cells"] == 0]
    sm = summarize(ours, theirs)
    table(["", "navlab D* Lite", "pmp 1.1.1 D* Lite", "pmp / navlab"], [
        ["first plan ms", first["dstar-lite"]["time_ms"], peer["initial"]["time_ms"],
         peer["initial"]["time_ms"] / first["dstar-lite"]["time_ms"]],
        ["first plan expanded", first["dstar-lite"]["expanded"], peer["initial"]["expanded"],
         peer["initial"]["expanded"] / max(first["dstar-lite"]["expanded"], 1)],
        ["median re-plan ms", sm["median_ms"], sm["median_ms_ref"], sm["time_ratio"]],
        ["re-plan expanded (total)", sm["expanded_total"], sm["expanded_total_ref"],
         sm["expanded_ratio"]],
    ])
    print(f"  costs: {len(ours) - len(cost_bad)} of {len(ours)} re-plans equal "
          f"(first plan: navlab {first['dstar-lite']['cost']:.4f}, pmp "
          f"{peer['initial']['cost']:.4f})"
          + ("; differ at " + ", ".join(
              f"step {i + 1} (navlab {ours[i]['cost']:.4f}, pmp "
              + ("no path returned" if i in failed else f"{theirs[i]['cost']:.4f}") + ")"
              for i in cost_bad[:5]) if cost_bad else ""))
    print("  (navlab's cost is checked against navlab.plan on a fresh map at every step; pmp's "
          "extractPath\n   gives up after 1000 steps and returns an empty path)")
    if bad:
        print("  navlab MISMATCH against navlab.plan:", bad[:3])
    out["peer"] = {"side": side, "summary": sm, "first": first["dstar-lite"],
                   "peer_first": peer["initial"], "cost_mismatches": len(cost_bad),
                   "peer_no_path": [i + 1 for i in failed],
                   "cost_differences": [[i + 1, ours[i]["cost"], theirs[i]["cost"]]
                                        for i in cost_bad]}


def part_vi(args, out):
    import scipy.sparse.linalg

    from navlab.mdp import GridMDP, policy_system, value_iteration

    side = 256 if args.quick else 1024
    occ = random_map(side, 0.2, 1)
    goal = (side // 2, side // 2)
    occ[goal[1], goal[0]] = False
    grid = GridMap.from_occupancy(occ)
    mdp = GridMDP(grid, goal, slip=0.2)
    t = time.perf_counter()
    vi = value_iteration(mdp, tolerance=1e-6)
    vi_s = time.perf_counter() - t
    t = time.perf_counter()
    A, b, flat = policy_system(mdp, vi.policy)
    build_s = time.perf_counter() - t
    t = time.perf_counter()
    v = scipy.sparse.linalg.spsolve(A.tocsc(), b)
    solve_s = time.perf_counter() - t
    vv = vi.values.ravel()[flat]
    diff = float(np.max(np.abs(vv - v)))
    print(f"\n== Value iteration, {side}x{side} random 20%, slip 0.2, goal {goal}, "
          f"{flat.size} cells with an action")
    table(["", "seconds", "notes"], [
        ["value iteration (navlab)", vi_s, f"{vi.iterations} sweeps, Bellman residual "
         f"{vi.residual:.2g}, converged {vi.converged}"],
        ["final policy: build (I - P)", build_s, f"{A.nnz} non-zeros"],
        ["final policy: scipy spsolve", solve_s, f"max |V_vi - V_policy| = {diff:.2g}"],
    ])
    print(f"  value iteration / spsolve of one policy: {vi_s / solve_s:.1f}x; "
          f"largest value {float(np.max(v)):.1f}")
    out["value_iteration"] = {"side": side, "seconds": vi_s, "sweeps": vi.iterations,
                              "residual": vi.residual, "scipy_build_s": build_s,
                              "scipy_solve_s": solve_s, "max_abs_diff": diff}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="small maps, few re-plans")
    ap.add_argument("--replans", type=int, default=30, help="local re-plans per query")
    ap.add_argument("--far", type=int, default=8, help="far re-plans per query")
    ap.add_argument("--peer-python", default=None,
                    help="python of the environment with python-motion-planning 1.1.1")
    ap.add_argument("--peer-side", type=int, default=128)
    ap.add_argument("--peer-replans", type=int, default=20)
    ap.add_argument("--skip", default="", help="comma-separated parts to skip: dstar,peer,vi")
    ap.add_argument("--out", type=Path, default=HERE / "results")
    args = ap.parse_args()
    skip = {s for s in args.skip.split(",") if s}
    warm()
    out = {"date": datetime.date.today().isoformat(), "navlab": navlab.__version__,
           "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python "
                      f"{platform.python_version()}", "quick": args.quick}
    print(f"navlab {navlab.__version__} on {out['machine']}")
    if "dstar" not in skip:
        part_dstar(args, out)
    if "peer" not in skip:
        part_peer(args, out)
    if "vi" not in skip:
        part_vi(args, out)
    args.out.mkdir(parents=True, exist_ok=True)
    tag = ("-quick" if args.quick else "") + ("-without-" + "-".join(sorted(skip)) if skip else "")
    f = args.out / f"replan-{out['date']}{tag}.json"
    f.write_text(json.dumps(out, indent=1))
    print(f"\nwrote {f}")


if __name__ == "__main__":
    main()
