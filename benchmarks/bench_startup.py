#!/usr/bin/env python3
"""Start-up times of the installed ``navlab`` command, with a fresh and a warm kernel cache.

    python benchmarks/bench_startup.py [--repeat R] [--json FILE] [--navlab PATH]
                                       [--skip demo,warmup,...]

Every figure is the wall time of a subprocess running the installed ``navlab`` (the
median of ``--repeat`` runs, default 3, with the range), as a user meets it:

* **cold**: numba's disk cache empty (``NUMBA_CACHE_DIR`` a new temporary directory
  for each run, set in the subprocess's environment only): every kernel the command
  uses is compiled;
* **warm**: the same cache directory for every run, filled by one untimed run of the
  same command first: the kernels are only loaded.

The commands: ``navlab demo --out TMP`` cold, ``navlab plan`` on a 10x10 map cold and
warm (A*, and RRT to show its ``time_ms``), a usage error (``navlab plan MAP --start
3``), ``navlab --help`` and ``navlab plan --help``, and ``navlab warmup`` cold and warm;
and, as the peer of the warm rows, numba alone starting and loading one cached one-line
kernel (no navlab: the floor under any command that runs a compiled kernel).
For ``plan --json`` runs the planner's own ``time_ms`` and ``setup_ms`` are quoted too
(medians). Each row has its target and whether the median met it. The machine's load
(``os.getloadavg``) before and after, the date, Python's and numba's versions head the
table: the figures are wall times on a shared machine.
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.metadata
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

#: A 10x10 map with a wall to go round (ASCII: ``#`` blocked, ``.`` free).
MAP_10 = "\n".join([
    "..........",
    "..........",
    "....#.....",
    "....#.....",
    "....#.....",
    "....#.....",
    "....#.....",
    "..........",
    "..........",
    "..........",
]) + "\n"


#: numba's floor: import it, load one cached kernel from the disk cache, call it.
NUMBA_FLOOR = """from numba import njit

@njit(cache=True)
def one(x):
    return x + 1

print(one(1))
"""


@dataclass
class Row:
    what: str
    target_s: float | None
    times_s: list[float] = field(default_factory=list)
    exit_codes: list[int] = field(default_factory=list)
    time_ms: list[float] = field(default_factory=list)
    setup_ms: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return statistics.median(self.times_s) if self.times_s else float("nan")

    @property
    def met(self) -> bool | None:
        return None if self.target_s is None or not self.times_s else self.median <= self.target_s


def find_navlab(given: str | None) -> str:
    if given:
        return given
    beside = Path(sys.executable).with_name("navlab")
    if beside.exists():
        return str(beside)
    found = shutil.which("navlab")
    if not found:
        sys.exit("bench_startup: no navlab command found (pip install -e . first, or --navlab)")
    return found


def run(cmd: list[str], cache: str, cwd: str) -> tuple[float, int, str]:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = cache
    env.pop("NUMBA_DISABLE_JIT", None)
    # Python writes its bytecode caches as on a user's machine (some sandboxes set
    # PYTHONDONTWRITEBYTECODE, which makes every start compile navlab's sources).
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    t = time.perf_counter()
    p = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True, check=False)
    return time.perf_counter() - t, p.returncode, p.stdout


def measure(row: Row, cmd: list[str], *, cold: bool, repeat: int, work: Path,
            expect: int = 0) -> None:
    warm_cache = None
    if not cold:  # one untimed run fills the cache the timed runs share
        warm_cache = tempfile.mkdtemp(prefix="cache-", dir=work)
        run(cmd(0) if callable(cmd) else cmd, warm_cache, str(work))
    for i in range(repeat):
        cache = tempfile.mkdtemp(prefix="cache-", dir=work) if cold else warm_cache
        assert cache is not None
        argv = cmd(i + 1) if callable(cmd) else cmd
        secs, code, out = run(argv, cache, str(work))
        row.times_s.append(secs)
        row.exit_codes.append(code)
        if code != expect:
            print(f"  warning: {row.what}: exit {code}, expected {expect}", file=sys.stderr)
        if "--json" in argv and code in (0, 1, 3):
            try:
                d = json.loads(out)
                row.time_ms.append(float(d["time_ms"]))
                row.setup_ms.append(float(d.get("setup_ms", float("nan"))))
            except (ValueError, KeyError, TypeError):
                pass
        print(f"  {row.what}: run {i + 1}: {secs:.3f} s (exit {code})", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median quoted)")
    ap.add_argument("--json", type=Path, default=None, help="save the figures to FILE")
    ap.add_argument("--navlab", default=None, help="the navlab command (default: installed)")
    ap.add_argument("--skip", default="", help="comma-separated rows to skip: demo, warmup, rrt, floor")
    args = ap.parse_args(argv)
    skip = {s.strip() for s in args.skip.split(",") if s.strip()}
    nav = find_navlab(args.navlab)
    load_before = os.getloadavg()
    started = dt.datetime.now(dt.timezone.utc)
    rows: list[Row] = []
    with tempfile.TemporaryDirectory(prefix="navlab-startup-") as tmp:
        work = Path(tmp)
        m10 = work / "room10.txt"
        m10.write_text(MAP_10)
        plan = [nav, "plan", str(m10), "--start", "0,5", "--goal", "9,5", "--json"]
        plan_rrt = [*plan, "-a", "rrt"]
        cases: list[tuple[Row, Any, bool, int]] = [
            (Row("navlab plan 10x10, cold", 8.0), plan, True, 0),
            (Row("navlab plan 10x10, warm", 0.5), plan, False, 0),
            (Row("navlab plan -a rrt 10x10, warm", 0.5), plan_rrt, False, 0),
            (Row("navlab plan MAP --start 3 (usage error)", 0.3),
             [nav, "plan", str(m10), "--start", "3"], False, 2),
            (Row("navlab --help", 0.3), [nav, "--help"], False, 0),
            (Row("navlab plan --help", 0.3), [nav, "plan", "--help"], False, 0),
        ]
        if "rrt" not in skip:
            cases.insert(1, (Row("navlab plan -a rrt 10x10, cold", 8.0), plan_rrt, True, 0))
        if "demo" not in skip:
            cases.insert(0, (Row("navlab demo --out TMP, cold", 30.0),
                             lambda i: [nav, "demo", "--out", str(work / f"demo{i}")], True, 0))
        if "floor" not in skip:
            # the peer of the warm rows: numba's own cost of starting and loading one
            # cached one-line kernel (no navlab), which no navlab command can go under
            floor = work / "numba_floor.py"
            floor.write_text(NUMBA_FLOOR)
            cases.append((Row("numba alone: one cached kernel, warm", None),
                          [sys.executable, str(floor)], False, 0))
        if "warmup" not in skip:
            cases.append((Row("navlab warmup, cold", None), [nav, "warmup"], True, 0))
            cases.append((Row("navlab warmup, warm", None), [nav, "warmup"], False, 0))
        for row, cmd, cold, expect in cases:
            print(f"{row.what} ...", file=sys.stderr)
            measure(row, cmd, cold=cold, repeat=args.repeat, work=work, expect=expect)
            rows.append(row)
    load_after = os.getloadavg()
    meta = {
        "date": started.isoformat(timespec="seconds"),
        "python": platform.python_version(),
        "numba": importlib.metadata.version("numba"),
        "navlab": importlib.metadata.version("navlab"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "load_before": [round(x, 2) for x in load_before],
        "load_after": [round(x, 2) for x in load_after],
        "repeat": args.repeat,
        "command": nav,
    }
    print()
    print(f"navlab start-up, {meta['date']}: Python {meta['python']}, numba {meta['numba']}, "
          f"navlab {meta['navlab']}, {meta['machine']}")
    print(f"load (1, 5, 15 min) before {meta['load_before']}, after {meta['load_after']}; "
          f"median of {args.repeat} runs")
    head = f"{'what':<42} {'median s':>9} {'min-max s':>15} {'target s':>9} {'met':>4}  " \
           f"{'time_ms':>9} {'setup_ms':>9}"
    print(head)
    print("-" * len(head))
    for r in rows:
        rng = f"{min(r.times_s):.2f}-{max(r.times_s):.2f}" if r.times_s else "-"
        tgt = f"{r.target_s:g}" if r.target_s is not None else "-"
        met = "-" if r.met is None else ("yes" if r.met else "no")
        tm = f"{statistics.median(r.time_ms):.3f}" if r.time_ms else "-"
        sm = f"{statistics.median(r.setup_ms):.1f}" if r.setup_ms else "-"
        print(f"{r.what:<42} {r.median:>9.3f} {rng:>15} {tgt:>9} {met:>4}  {tm:>9} {sm:>9}")
    if args.json is not None:
        out = {"meta": meta, "rows": [{**asdict(r), "median_s": r.median, "met": r.met}
                                      for r in rows]}
        args.json.write_text(json.dumps(out, indent=2) + "\n")
        print(f"saved {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
