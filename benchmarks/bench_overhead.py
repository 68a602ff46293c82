#!/usr/bin/env python3
"""The fixed cost of one ``navlab.plan`` call, and what it does to ratios on small maps.

On a map as small as MovingAI's den312d (65x81) an A* query takes tens of
microseconds, and a part of that is the same for every planner: checking the query,
the compiled calls, the result object. This script measures that part (a query
between two neighbouring cells of an empty 8x8 map, one expansion), then times A*
and JPS on 20 far-apart den312d queries (the benchmark's), and prints the JPS/A* ratio
per call and with the fixed cost taken off both.

It then prints the fixed cost per call of the bound planner and the batch call
(issue 15): ``Planner(grid, alg).plan(s, g)`` and ``plan_many(grid, [s], [g], alg)`` /
``Planner.plan_many`` with one query, where ``g`` is the cell next to ``s`` on the
benchmark map (two expansions), beside ``navlab.plan`` on the same query, and the
compiled driver's own time for it (``time_ms``).

    python benchmarks/bench_overhead.py [--map PATH.map] [--repeat N]

Every time is the median over queries of the best of ``--repeat`` runs; the
fixed costs are medians of 7 rounds of 2,000 calls.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from maps import far_queries  # noqa: E402

import navlab  # noqa: E402

DEN312D = HERE.parent.parent / "shared" / "data" / "movingai" / "den312d.map"


def best_of(fn, repeat: int) -> float:
    """Seconds: the fastest of ``repeat`` calls."""
    fn()
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--map", type=Path, default=DEN312D)
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    if not args.map.is_file():
        print(f"{args.map}: not found (pass --map PATH.map)", file=sys.stderr)
        return 2
    tiny = navlab.GridMap.from_occupancy(np.zeros((8, 8), bool))
    grid = navlab.load_map(args.map)
    queries = far_queries(grid.occupancy, 20, seed=11)
    print(f"navlab {navlab.__version__}; {args.map.name} {grid.width}x{grid.height}, "
          f"{len(queries)} queries, best of {args.repeat} runs each (us)")
    fixed, per_query = {}, {}
    for alg in ("astar", "jps"):
        fixed[alg] = best_of(lambda a=alg: navlab.plan(tiny, (0, 0), (1, 0), a), args.repeat)
        per_query[alg] = float(np.median([
            best_of(lambda s=s, g=g, a=alg: navlab.plan(grid, s, g, a), args.repeat)
            for s, g in queries]))
        print(f"  {alg:6s} fixed cost per call {fixed[alg] * 1e6:6.1f}   "
              f"median query {per_query[alg] * 1e6:7.1f}   "
              f"search alone {(per_query[alg] - fixed[alg]) * 1e6:7.1f}")
    per_call = per_query["astar"] / per_query["jps"]
    search = (per_query["astar"] - fixed["astar"]) / max(per_query["jps"] - fixed["jps"], 1e-9)
    print(f"A* / JPS per call: {per_call:.2f}; with the fixed cost taken off both: {search:.2f}")
    fixed_costs(grid)
    return 0


def per_call_us(fn, calls: int = 2000, rounds: int = 7) -> float:
    """Microseconds per call: the median of ``rounds`` means over ``calls`` calls."""
    fn()
    means = []
    for _ in range(rounds):
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        means.append((time.perf_counter() - t) / calls * 1e6)
    return statistics.median(means)


def fixed_costs(grid: navlab.GridMap) -> None:
    """The fixed cost per call of Planner.plan and plan_many on a trivial query."""
    occ = grid.occupancy
    ys, xs = np.nonzero(~occ[:, :-1] & ~occ[:, 1:])
    s = (int(xs[len(xs) // 2]), int(ys[len(ys) // 2]))
    g = (s[0] + 1, s[1])
    one_s, one_g = np.array([s]), np.array([g])
    print(f"\nfixed cost per call on {grid.width}x{grid.height}, query {s} -> {g} (neighbours), "
          "us per call (median of 7 rounds of 2,000 calls):")
    print(f"  {'alg':6s} {'navlab.plan':>12s} {'Planner.plan':>13s} {'kernel':>8s} "
          f"{'plan_many(1)':>13s} {'Planner.plan_many(1)':>21s}")
    for alg in ("jps", "astar"):
        p = navlab.Planner(grid, alg)
        r = p.plan(s, g)
        kern = statistics.median(p.plan(s, g).time_ms for _ in range(200)) * 1e3
        print(f"  {alg:6s} {per_call_us(lambda a=alg: navlab.plan(grid, s, g, a)):12.2f} "
              f"{per_call_us(lambda p=p: p.plan(s, g)):13.2f} {kern:8.2f} "
              f"{per_call_us(lambda a=alg: navlab.plan_many(grid, one_s, one_g, a)):13.2f} "
              f"{per_call_us(lambda p=p: p.plan_many(one_s, one_g)):21.2f}"
              + ("" if r.found and r.expanded == 2 else "  (not the trivial query)"))


if __name__ == "__main__":
    sys.exit(main())
