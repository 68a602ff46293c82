"""The global DWA's navigation function after a scan's changes: repaired against rebuilt.

    python benchmarks/bench_navfn.py [--repeat N] [--json FILE]

Issue 26 asks that the global DWA's navigation function be updated incrementally when
the known map changes (rebuilt from scratch it took 6-10 ms). The scene: a known map of
``S x S`` cells (0.1 m, 4 % random obstacles and a wall), a robot of radius 0.2 m, its
goal in a corner. Each trial, a scan's worth of change: a cluster of 3-15 cells marked
(or cleared) near a random place, as a person or a box seen would leave. Timed:

* ``repaired``: :meth:`NavigationFunction.update` after the change (the obstacles grown
  again only round the changed cells, then the wavefront);
* ``rebuilt``: a fresh :class:`NavigationFunction` on the same map (the obstacles grown
  over the whole map, then the wavefront): what every change cost before.

Both give the same field (checked each trial). Medians over ``--repeat`` trials, each
size; the kernels are loaded before the clock runs. The machine's load is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np

from navlab.core.grid import GridMap
from navlab.local.navfn import NavigationFunction
from navlab.perception.known_map import KnownMap


def scene(size: int, seed: int) -> KnownMap:
    rng = np.random.default_rng(seed)
    occ = rng.random((size, size)) < 0.04
    occ[size // 2, : size * 2 // 3] = True
    occ[:8, :8] = occ[-8:, -8:] = False
    return KnownMap(GridMap.from_occupancy(occ, resolution=0.1))


def change(known: KnownMap, rng: np.random.Generator) -> None:
    h, w = known.observed.shape
    j, i = int(rng.integers(3, h - 3)), int(rng.integers(3, w - 3))
    n = int(rng.integers(3, 16))
    dj, di = rng.integers(-2, 3, n), rng.integers(-2, 3, n)
    known.observed[j + dj, i + di] = not bool(rng.integers(0, 3) == 0 and known.observed.any())
    known.version += 1
    known._grid = None


def run(size: int, repeat: int) -> dict[str, float]:
    known = scene(size, size)
    goal = (0.1 * size - 0.45, 0.45)
    nf = NavigationFunction(goal, 0.2)
    nf.update(known)
    NavigationFunction(goal, 0.2).update(known)   # every kernel loaded
    rng = np.random.default_rng(1)
    rep, reb = [], []
    for _ in range(repeat):
        change(known, rng)
        t0 = time.perf_counter()
        a = nf.update(known)
        t1 = time.perf_counter()
        b = NavigationFunction(goal, 0.2).update(known)
        t2 = time.perf_counter()
        fin = np.isfinite(b)
        assert (np.isfinite(a) == fin).all() and np.allclose(a[fin], b[fin], atol=1e-12)
        rep.append(1e3 * (t1 - t0))
        reb.append(1e3 * (t2 - t1))
    assert nf.wave_repairs > 0
    return {"size": size, "repaired_ms": statistics.median(rep),
            "rebuilt_ms": statistics.median(reb), "repairs": nf.repairs,
            "rebuilds": nf.rebuilds}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    print(f"started, {platform.machine()}, {os.cpu_count()} cores, load average "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    rows = [run(size, args.repeat) for size in (100, 200, 400)]
    print("| map (cells) | repaired (ms) | rebuilt (ms) | rebuilt / repaired | "
          "repairs / rebuilds |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['size']} x {r['size']} | {r['repaired_ms']:.3f} | {r['rebuilt_ms']:.3f} | "
              f"{r['rebuilt_ms'] / r['repaired_ms']:.1f} | {r['repairs']} / {r['rebuilds']} |")
    print(f"finished, load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}; "
          f"medians of {args.repeat} changes")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
