#!/usr/bin/env python3
"""Speed, round two: navlab's A* and JPS per query, one call at a time and in batches.

    python benchmarks/bench_batch.py [--maps NAME ...] [--every K] [--limit N] [--repeat R]
                                     [--json FILE]

On the MovingAI maps of issue 15 (all scenario lines of each file, or the first
``--limit``), every query is answered four ways, in rounds (each round measures every
figure once, each a pass over the queries of a quarter-second at least; at least
``--repeat`` rounds, and 1.5 s per map; the median of the rounds is quoted):

* ``navlab.plan(grid, s, g, alg)``, the one-call API (Python time around the call);
* ``Planner(grid, alg).plan(s, g)``, a planner bound to the map (Python time around
  the call);
* ``plan_many(grid, starts, goals, alg)`` with one worker: the batch's wall time per
  query, and the mean of the per-query search times that the compiled driver measures
  (``time_ms``, the "kernel" column);
* on the larger maps, ``plan_many`` with 2 workers against 1.

Warthog (ShortestPathLab's C++, the issue's reference) cannot be installed here from a
package registry: its mean times per query are the issue's own figures, measured on
this machine type (CMake Release), printed beside navlab's with the ratios. navlab's
A* in the same run is the in-run yardstick. Every cost is checked against MovingAI's
published optimal length.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

import navlab
from navlab import Planner, plan, plan_many
from navlab.planners.api import plan_unbound

DATA = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "movingai"

#: Issue 15's Warthog figures (mean ms per query): A*, best JPS variant (name, ms).
WARTHOG = {
    "orz900d": (7.26, "jps2+", 0.127),
    "64room_005": (7.93, "jps2+", 0.0051),
    "den312d": (0.064, "jps2+", 0.0024),
    "brc000d": (0.649, "jps2+", 0.0278),
    "maze512-1-9": (7.60, "jps+", 2.12),
    "random512-40-5": (8.22, "jps2", 3.17),
    "Berlin_0_256": (0.675, "jps2+", 0.0079),
}
#: Issue 15's navlab figures on the same lines (mean ms per query): the A* call, and
#: the JPS call. Today's navlab A* through the planner's own function (plan_unbound, the
#: code those calls ran) against its A* figure is the machine's speed factor against
#: the day the Warthog figures were taken.
ISSUE_NAVLAB = {
    "orz900d": (3.90, 0.202), "64room_005": (4.12, 0.0379), "den312d": (0.069, 0.0298),
    "brc000d": (0.415, 0.0584), "maze512-1-9": (3.81, 1.89),
    "random512-40-5": (4.35, 2.54), "Berlin_0_256": (0.479, 0.0370),
}
#: Targets: JPS via plan_many <= 1.5x Warthog's best JPS, via Planner.plan <= 3x;
#: A* at least 1.5x faster than Warthog's A*.
BATCH_X, CALL_X, ASTAR_X = 1.5, 3.0, 1.5


#: A round measures every figure of a map once (A* and JPS, each through navlab.plan,
#: Planner.plan and plan_many), each pass repeated until it has taken this long; rounds
#: repeat (at least --repeat times) until the map has taken MIN_SECONDS. The figures of
#: one round are minutes apart at most, so the machine factor (navlab's A* call against
#: the issue's day) is taken per round and the scaled ratios are medians over rounds.
PASS_SECONDS = 0.25
MIN_SECONDS = 1.5


def per_call(fn, queries) -> float:
    """Mean ms per call over passes through ``queries`` lasting PASS_SECONDS at least."""
    calls = 0
    spent = 0.0
    while calls == 0 or spent < PASS_SECONDS:
        t0 = time.perf_counter()
        for s, g in queries:
            fn(s, g)
        spent += time.perf_counter() - t0
        calls += len(queries)
    return spent * 1e3 / calls


def batch(grid, S, G, alg, workers: int = 1):
    """plan_many's wall ms per query and mean kernel ms, passes of PASS_SECONDS at least."""
    walls: list[float] = []
    kernels: list[float] = []
    res = None
    spent = 0.0
    while not walls or spent < PASS_SECONDS:
        res = plan_many(grid, S, G, alg, workers=workers)
        spent += res.wall_ms / 1e3
        walls.append(res.wall_ms / len(S))
        kernels.append(float(res.time_ms.mean()))
    return statistics.fmean(walls), statistics.fmean(kernels), res


def rounds(measure, repeat: int) -> list[dict[str, float]]:
    """``measure()`` (one round's figures) at least ``repeat`` times and MIN_SECONDS."""
    out = []
    t0 = time.perf_counter()
    while len(out) < repeat or time.perf_counter() - t0 < MIN_SECONDS:
        out.append(measure())
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="*", default=list(WARTHOG))
    ap.add_argument("--limit", type=int, default=None,
                    help="first N scenario lines (the Warthog figures are over all lines: "
                         "ratios then compare different query sets)")
    ap.add_argument("--every", type=int, default=1,
                    help="every K-th scenario line (a uniform sample: its mean estimates "
                         "the all-lines mean that the Warthog figures are)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if not DATA.is_dir():
        print(f"no MovingAI data at {DATA} (the repo's ../shared)", file=sys.stderr)
        return 2
    print(f"navlab {navlab.__version__}, {os.cpu_count()} cores; times are mean ms per query,"
          f" median of at least {args.repeat} rounds")
    print("Warthog is not installable here from a package registry: its columns are "
          "issue 15's figures (same machine type), not measured in this run.")
    if args.limit:
        print(f"--limit {args.limit}: only the first lines (the short queries) of each "
              "file; the Warthog figures are over all lines, so the ratios are NOT "
              "comparable.")
    print()
    hdr = (f"{'map':<16}{'n':>6} | {'A* plan':>8} {'A* batch':>9} {'W A*':>7} {'W/A*':>6} | "
           f"{'JPS plan':>9} {'Planner':>8} {'batch':>8} {'kernel':>8} | {'W JPS':>7} "
           f"{'call/W':>7} {'batch/W':>8}")
    print(hdr)
    print("-" * len(hdr))
    rows = {}
    ok_all = True
    for name in args.maps:
        grid = navlab.load_map(DATA / f"{name}.map")
        scen = navlab.read_scenarios(DATA / f"{name}.map.scen")[: args.limit][:: args.every]
        S = np.array([s.start for s in scen], dtype=np.int64)
        G = np.array([s.goal for s in scen], dtype=np.int64)
        opt = np.array([s.optimal for s in scen])
        q = [(tuple(map(int, a)), tuple(map(int, b))) for a, b in zip(S, G, strict=True)]
        row: dict[str, float] = {"queries": len(q)}
        planners = {}
        for alg in ("astar", "jps"):
            plan(grid, *q[0], alg)  # compile / load, build the map's tables
            p = planners[alg] = Planner(grid, alg)
            p.plan(*q[0])  # answered the planner's own way; sets up the compiled entry
            p.plan(*q[0])  # loads the compiled one-query entry (outside the timing)
            plan_many(grid, S[:2], G[:2], alg)
        results = {}

        def one_round(grid=grid, q=q, S=S, G=G, planners=planners, results=results):
            # the yardstick: A* through the planner's own function per query, the code
            # that the issue's "navlab A* call" timed (navlab.plan now answers through a
            # bound planner, tens of microseconds cheaper per call on the small maps)
            fig = {"astar_unbound_ms": per_call(partial(plan_unbound, grid, algorithm="astar"),
                                                q)}
            for alg in ("astar", "jps"):
                fig[f"{alg}_plan_ms"] = per_call(partial(plan, grid, algorithm=alg), q)
                fig[f"{alg}_planner_ms"] = per_call(planners[alg].plan, q)
                fig[f"{alg}_batch_ms"], fig[f"{alg}_kernel_ms"], results[alg] = batch(
                    grid, S, G, alg)
            return fig

        per_round = rounds(one_round, args.repeat)
        for key in per_round[0]:
            row[key] = statistics.median(r[key] for r in per_round)
        row["rounds"] = len(per_round)
        for alg in ("astar", "jps"):
            res = results[alg]
            optimal = bool(res.found.all() and np.allclose(res.cost, opt, rtol=0, atol=1e-6))
            row[f"{alg}_optimal"] = optimal
            ok_all &= optimal
        if name in ISSUE_NAVLAB and not args.limit:
            # the machine factor of each round, and that round's scaled ratios
            wa_, _, wj_ = WARTHOG[name]
            ks = [r["astar_unbound_ms"] / ISSUE_NAVLAB[name][0] for r in per_round]
            row["machine_factors"] = ks
            row["scaled_call_w"] = [r["jps_planner_ms"] / (wj_ * k)
                                    for r, k in zip(per_round, ks, strict=True)]
            row["scaled_batch_w"] = [r["jps_batch_ms"] / (wj_ * k)
                                     for r, k in zip(per_round, ks, strict=True)]
            row["scaled_astar_w"] = [wa_ * k / r["astar_batch_ms"]
                                     for r, k in zip(per_round, ks, strict=True)]
        wa, wname, wj = WARTHOG.get(name, (float("nan"), "?", float("nan")))
        row.update(warthog_astar_ms=wa, warthog_jps=wname, warthog_jps_ms=wj)
        print(f"{name:<16}{len(q):>6} | {row['astar_plan_ms']:8.4f} {row['astar_batch_ms']:9.4f}"
              f" {wa:7.3f} {wa / row['astar_batch_ms']:5.1f}x | {row['jps_plan_ms']:9.4f} "
              f"{row['jps_planner_ms']:8.4f} {row['jps_batch_ms']:8.4f} "
              f"{row['jps_kernel_ms']:8.4f} | {wj:7.4f} {row['jps_planner_ms'] / wj:6.2f}x "
              f"{row['jps_batch_ms'] / wj:7.2f}x"
              + ("" if row["astar_optimal"] and row["jps_optimal"] else "  COST MISMATCH"))
        rows[name] = row
    print("\nW/A*: Warthog's A* time over navlab's batched A* (target >= "
          f"{ASTAR_X}x); call/W, batch/W: navlab JPS through Planner.plan and plan_many "
          f"over Warthog's best JPS (targets <= {CALL_X}x, <= {BATCH_X}x).")
    for name, r in rows.items():
        met = [r["warthog_astar_ms"] / r["astar_batch_ms"] >= ASTAR_X,
               r["jps_planner_ms"] / r["warthog_jps_ms"] <= CALL_X,
               r["jps_batch_ms"] / r["warthog_jps_ms"] <= BATCH_X]
        print(f"  {name:<16} A* {'met' if met[0] else 'NOT met':8} JPS call "
              f"{'met' if met[1] else 'NOT met':8} JPS batch {'met' if met[2] else 'NOT met'}")

    # the machine today against the day of the issue's figures: navlab's own A* call
    print("\nThe machine against the day of issue 15's figures (navlab A* per call through"
          " the planner's own function, plan_unbound, this run / the issue's), taken per "
          "round, and each round's ratios with Warthog's times scaled by it (median over "
          "rounds, and their range):")
    for name, r in rows.items():
        if "machine_factors" not in r:
            continue
        ks = r["machine_factors"]
        r["machine_factor"] = statistics.median(ks)

        def fmt(vals):
            return f"{statistics.median(vals):5.2f}x ({min(vals):.2f}-{max(vals):.2f})"
        print(f"  {name:<16} factor {statistics.median(ks):4.2f} ({min(ks):.2f}-{max(ks):.2f},"
              f" {len(ks)} rounds)  JPS call/W {fmt(r['scaled_call_w'])}  batch/W "
              f"{fmt(r['scaled_batch_w'])}  A* W/batch {fmt(r['scaled_astar_w'])}")
        met = [statistics.median(r["scaled_astar_w"]) >= ASTAR_X,
               statistics.median(r["scaled_call_w"]) <= CALL_X,
               statistics.median(r["scaled_batch_w"]) <= BATCH_X]
        print(f"  {'':<16} scaled: A* {'met' if met[0] else 'NOT met':8} JPS call "
              f"{'met' if met[1] else 'NOT met':8} JPS batch {'met' if met[2] else 'NOT met'}")

    # threads: 1 vs 2 workers on the maps with the longest queries
    print("\nplan_many workers (A*, wall ms per query, median of repeats):")
    par = {}
    for name in [m for m in ("orz900d", "random512-40-5", "maze512-1-9") if m in args.maps]:
        grid = navlab.load_map(DATA / f"{name}.map")
        scen = navlab.read_scenarios(DATA / f"{name}.map.scen")[:: max(args.every, 1)]
        S = np.array([s.start for s in scen], dtype=np.int64)
        G = np.array([s.goal for s in scen], dtype=np.int64)
        pairs = rounds(lambda grid=grid, S=S, G=G: {
            "w1": batch(grid, S, G, "astar", 1)[0], "w2": batch(grid, S, G, "astar", 2)[0]},
            args.repeat)
        w1 = statistics.median(r["w1"] for r in pairs)
        w2 = statistics.median(r["w2"] for r in pairs)
        par[name] = {"workers1_ms": w1, "workers2_ms": w2, "speedup": w1 / w2}
        print(f"  {name:<16} 1 worker {w1:.4f}  2 workers {w2:.4f}  speed-up {w1 / w2:.2f}x "
              f"(target >= 1.7x on 2 free cores)")
    if "Berlin_0_256" in rows:
        qps = 1e3 / rows["Berlin_0_256"]["astar_batch_ms"]
        print(f"\nBerlin_0_256 A* queries per second, serial batch: {qps:,.0f} "
              f"(target >= 20,000)")
    if args.json:
        Path(args.json).write_text(json.dumps({"maps": rows, "workers": par}, indent=1))
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
