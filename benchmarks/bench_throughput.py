#!/usr/bin/env python3
"""Benchmark throughput (queries per second): serial, and 1 and 2 local workers.

Runs the same MovingAI scenario file through ``navlab.bench.run_bench`` with each
executor: serial (in this process), a local process pool of 1 and 2 processes, and a
Dask ``LocalCluster`` of 1 and 2 worker processes (when dask is installed). Every
executor is started and warmed up (maps loaded, numba kernels loaded) before timing,
then timed ``--repeat`` times on a fresh in-memory store; the median is printed, with
the ratio of 2 workers to 1.

    python benchmarks/bench_throughput.py                          # Berlin_0_256, astar+dijkstra
    python benchmarks/bench_throughput.py --scen PATH.scen --algorithms astar --repeat 5

Not part of the unit-test run. On a machine shared with other work the numbers move;
the medians and the 2-vs-1 ratio are what to read.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from navlab.bench import (
    DaskExecutor,
    ProcessExecutor,
    ResultStore,
    SerialExecutor,
    load_suite,
    run_bench,
)
from navlab.bench.suites import Suite

HERE = Path(__file__).resolve().parent
DEFAULT_SCEN = HERE.parent.parent / "shared" / "data" / "movingai" / "Berlin_0_256.map.scen"


def default_scen() -> Path:
    if DEFAULT_SCEN.is_file():
        return DEFAULT_SCEN
    from navlab.io.builtin import data_path

    return Path(data_path("arena.map.scen"))


def measure(suite: Suite, warm: Suite, algorithms: list[str], executor, repeat: int,
            chunk: int) -> list[float]:
    with ResultStore(":memory:") as st:
        run_bench(warm, algorithms, st, executor=executor, chunk=chunk)  # warm-up
    rates = []
    for _ in range(repeat):
        with ResultStore(":memory:") as st:
            t0 = time.perf_counter()
            out = run_bench(suite, algorithms, st, executor=executor, chunk=chunk)
            rates.append(out.computed / (time.perf_counter() - t0))
    return rates


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scen", type=Path, default=None, help="MovingAI .scen file")
    ap.add_argument("--algorithms", default="astar,dijkstra")
    ap.add_argument("--limit", type=int, default=None, help="first K lines only")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--chunk", type=int, default=64, help="lines per batch")
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask executors")
    args = ap.parse_args(argv)
    scen = args.scen or default_scen()
    algorithms = [a.strip() for a in args.algorithms.split(",") if a.strip()]
    suite = load_suite([scen], limit=args.limit)
    warm = load_suite([scen], limit=min(8, len(suite)))
    n = len(suite) * len(algorithms)
    print(f"{scen.name}: {len(suite)} lines x {len(algorithms)} planners = {n} queries; "
          f"median of {args.repeat} runs")

    configs: list[tuple[str, int, object]] = [("serial", 0, SerialExecutor)]
    configs += [("processes", k, lambda k=k: ProcessExecutor(k)) for k in (1, 2)]
    if not args.no_dask:
        try:
            import distributed  # noqa: F401
        except ImportError:
            print("dask.distributed not installed: skipping the Dask executors "
                  "(pip install 'navlab[dask]')")
        else:
            configs += [("dask", k, lambda k=k: DaskExecutor(workers=k)) for k in (1, 2)]

    medians: dict[tuple[str, int], float] = {}
    print(f"{'executor':<12} {'workers':>7} {'median q/s':>11} {'min':>9} {'max':>9}")
    for kind, k, make in configs:
        ex = make()  # type: ignore[operator]
        try:
            rates = measure(suite, warm, algorithms, ex, args.repeat, args.chunk)
        finally:
            ex.close()
        med = statistics.median(rates)
        medians[(kind, k)] = med
        print(f"{kind:<12} {k or '-':>7} {med:>11.1f} {min(rates):>9.1f} {max(rates):>9.1f}",
              flush=True)
    for kind in ("processes", "dask"):
        if (kind, 1) in medians and (kind, 2) in medians:
            print(f"{kind}: 2 workers / 1 worker = {medians[(kind, 2)] / medians[(kind, 1)]:.2f}x"
                  f"; 1 worker / serial = {medians[(kind, 1)] / medians[('serial', 0)]:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
