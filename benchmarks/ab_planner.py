#!/usr/bin/env python3
"""navlab's one-query call and batch on one MovingAI map: times per query, as JSON.

    python benchmarks/ab_planner.py MAP [--algorithm jps] [--every K] [--repeat R]

The measurement that ``benchmarks/ab.py`` runs against two revisions: every ``K``-th
scenario line of ``MAP`` (issue 15's maps, from ``shared/data/movingai``), answered
by ``Planner(grid, algorithm).plan`` one call at a time and by ``plan_many`` with and
without paths, each ``R`` times; the medians of the repeats' means per query, in
microseconds, on the last line as one JSON object (``planner_us``, ``kernel_us``:
the driver's own per-query time in those calls, ``batch_us``, ``batch_paths_us``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import navlab
from navlab import Planner, plan_many

DATA = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "movingai"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("map", help="a map of shared/data/movingai, e.g. 64room_005")
    ap.add_argument("--algorithm", default="jps")
    ap.add_argument("--every", type=int, default=1, help="every K-th scenario line (1)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--data", type=Path, default=DATA)
    args = ap.parse_args()
    path = args.data / f"{args.map}.map"
    if not path.exists():
        print(f"ab_planner: no map {path}", file=sys.stderr)
        return 2
    grid = navlab.load_map(path)
    scen = navlab.read_scenarios(args.data / f"{args.map}.map.scen")[:: args.every]
    q = [(tuple(map(int, s.start)), tuple(map(int, s.goal))) for s in scen]
    S = np.array([s.start for s in scen], dtype=np.int64)
    G = np.array([s.goal for s in scen], dtype=np.int64)
    p = Planner(grid, args.algorithm)
    p.plan(*q[0])  # the planner's own way first; then the compiled entry
    p.plan(*q[0])
    plan_many(grid, S[:2], G[:2], args.algorithm, paths=True)
    clock = time.perf_counter
    planner, kernel, batch, batch_paths = [], [], [], []
    for _ in range(args.repeat):
        t0 = clock()
        k = 0.0
        for s, g in q:
            k += p.plan(s, g).time_ms
        planner.append((clock() - t0) / len(q) * 1e6)
        kernel.append(k / len(q) * 1e3)
        for keep, out in ((False, batch), (True, batch_paths)):
            t0 = clock()
            plan_many(grid, S, G, args.algorithm, paths=keep)
            out.append((clock() - t0) / len(q) * 1e6)
    print(f"{args.map} {args.algorithm}, {len(q)} queries, median of {args.repeat} (us/query)")
    print(json.dumps({"planner_us": statistics.median(planner),
                      "kernel_us": statistics.median(kernel),
                      "batch_us": statistics.median(batch),
                      "batch_paths_us": statistics.median(batch_paths)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
