#!/usr/bin/env python3
"""A/B two revisions of navlab on one benchmark script, in alternating processes.

    python benchmarks/ab.py REV_A REV_B [--runs N] [--warmup W] [--keep]
                            -- SCRIPT [ARGS ...]

Each revision (a commit, a branch, or ``.`` for the working tree as it is) is checked
out in a worktree of its own (``git worktree add --detach``, removed afterwards unless
``--keep``), and ``SCRIPT ARGS`` runs ``N`` times against each, the two sides taking
turns (A B, B A, A B, ...: each pair of runs is one moment of the machine), with
``PYTHONPATH`` pointing at that worktree's ``src``. ``--warmup`` runs per side come
first and are discarded (numba compiles and caches each worktree's kernels there, in
that worktree's own ``__pycache__``, so one side's cache never serves the other's code).

``SCRIPT`` is the current checkout's file on both sides (the same measurement of two
codes; it runs in each worktree's root) and prints one JSON object on its last line
of output: metric names to numbers, lower is better (times). The report gives,
per metric, each side's median, the ratio of the medians (B/A) and the median and
range of the per-pair ratios: on a shared machine whose speed moves minute to minute,
the pair ratios are the figure to quote.

Example (the one-query call and the batch on 64room_005, this checkout against the
commit before)::

    python benchmarks/ab.py HEAD~1 . --runs 6 -- benchmarks/ab_planner.py 64room_005
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


def git(*args: str, cwd: Path | None = None) -> str:
    return subprocess.run(["git", *args], cwd=cwd or ROOT, check=True, capture_output=True,
                          text=True).stdout.strip()


def checkout(rev: str, into: Path) -> Path:
    """A directory holding revision ``rev`` (``.``: the working tree itself)."""
    if rev == ".":
        return ROOT
    git("worktree", "add", "--detach", "--quiet", str(into), rev)
    return into


def describe(tree: Path) -> str:
    """The commit a tree is at, and whether its sources differ from it."""
    head = git("rev-parse", "--short", "HEAD", cwd=tree)
    return head + (" + changes" if git("status", "--porcelain", "src", cwd=tree) else "")


def run_once(tree: Path, script: list[str], python: str) -> dict[str, float]:
    """One run of the script against ``tree``'s sources: its last line's metrics."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    proc = subprocess.run([python, *script], cwd=tree, env=env,
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"ab: {' '.join(script)} failed on {tree} (exit {proc.returncode}):"
                         f"\n{proc.stderr.strip()[-2000:]}")
    lines = proc.stdout.strip().splitlines()
    try:
        metrics = json.loads(lines[-1]) if lines else None
    except json.JSONDecodeError:
        metrics = None
    if not isinstance(metrics, dict) or not all(
            isinstance(v, (int, float)) for v in metrics.values()):
        last = lines[-1] if lines else "(no output)"
        raise SystemExit(f"ab: the last line of {script[0]}'s output is not a JSON object of "
                         f"numbers: {last!r}")
    return {k: float(v) for k, v in metrics.items()}


def summarise(pairs: list[tuple[dict[str, float], dict[str, float]]]) -> list[dict[str, Any]]:
    """Per metric: medians of A and B, their ratio, and the per-pair ratios' median/range."""
    rows = []
    for name in pairs[0][0]:
        a = [p[0][name] for p in pairs if name in p[1]]
        b = [p[1][name] for p in pairs if name in p[1]]
        ratios = [y / x for x, y in zip(a, b, strict=True) if x > 0]
        rows.append({
            "metric": name, "a": statistics.median(a), "b": statistics.median(b),
            "ratio": statistics.median(b) / statistics.median(a) if statistics.median(a)
            else float("nan"),
            "pair_median": statistics.median(ratios) if ratios else float("nan"),
            "pair_min": min(ratios, default=float("nan")),
            "pair_max": max(ratios, default=float("nan")),
            "runs": len(a),
        })
    return rows


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if "--" not in argv:
        print("usage: ab.py REV_A REV_B [--runs N] [--warmup W] [--keep] -- SCRIPT [ARGS]",
              file=sys.stderr)
        return 2
    cut = argv.index("--")
    ap = argparse.ArgumentParser(prog="ab.py")
    ap.add_argument("rev_a")
    ap.add_argument("rev_b")
    ap.add_argument("--runs", type=int, default=5, help="measured runs per side (5)")
    ap.add_argument("--warmup", type=int, default=1, help="discarded runs per side first (1)")
    ap.add_argument("--keep", action="store_true", help="keep the worktrees")
    ap.add_argument("--python", default=sys.executable, help="interpreter to run SCRIPT with")
    args = ap.parse_args(argv[:cut])
    script = argv[cut + 1:]
    if not script:
        ap.error("no SCRIPT after --")
    if not Path(script[0]).is_file():
        ap.error(f"no such script: {script[0]}")
    script[0] = str(Path(script[0]).resolve())
    if args.runs < 1 or args.warmup < 0:
        ap.error("--runs must be at least 1 and --warmup at least 0")
    base = Path(tempfile.mkdtemp(prefix="navlab-ab-"))
    trees: list[Path] = []
    try:
        for side, rev in (("a", args.rev_a), ("b", args.rev_b)):
            try:
                trees.append(checkout(rev, base / side))
            except subprocess.CalledProcessError as exc:
                print(f"ab: cannot check out {rev!r}: {exc.stderr.strip()}", file=sys.stderr)
                return 2
        names = [f"{side}={rev} ({describe(t)})" for side, rev, t in
                 (("A", args.rev_a, trees[0]), ("B", args.rev_b, trees[1]))]
        print(f"ab: {names[0]} vs {names[1]}: {' '.join(script)}", flush=True)
        for i in range(args.warmup):
            for t in trees:
                run_once(t, script, args.python)
            print(f"  warm-up {i + 1}/{args.warmup} done", flush=True)
        pairs = []
        for i in range(args.runs):
            order = (0, 1) if i % 2 == 0 else (1, 0)
            got: dict[int, dict[str, float]] = {}
            for k in order:
                got[k] = run_once(trees[k], script, args.python)
            pairs.append((got[0], got[1]))
            first = next(iter(got[0]))
            print(f"  run {i + 1}/{args.runs}: {first} A {got[0][first]:.4g} "
                  f"B {got[1].get(first, float('nan')):.4g}", flush=True)
    finally:
        if not args.keep:
            for t in trees:
                if t != ROOT:
                    subprocess.run(["git", "worktree", "remove", "--force", str(t)], cwd=ROOT,
                                   capture_output=True)
            shutil.rmtree(base, ignore_errors=True)
            subprocess.run(["git", "worktree", "prune"], cwd=ROOT, capture_output=True)
    print(f"\n{'metric':<24}{'A median':>12}{'B median':>12}{'B/A':>8}"
          f"{'pairs B/A: median':>20}{'range':>16}")
    for r in summarise(pairs):
        print(f"{r['metric']:<24}{r['a']:12.4g}{r['b']:12.4g}{r['ratio']:8.3f}"
              f"{r['pair_median']:20.3f}   {r['pair_min']:.3f}-{r['pair_max']:.3f}")
    print(f"\n({args.runs} runs per side, alternating; lower is better; B/A < 1: B faster)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
