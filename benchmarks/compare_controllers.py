"""Every local controller on every built-in scenario: the README's comparison tables.

    python benchmarks/compare_controllers.py [--trials 3] [--planner none] [--json FILE]

For each built-in scenario, what ``navlab simulate SCENARIO --compare ... --trials K``
does (the same seeds 0..K-1 for every controller): prints one Markdown table, a row
per scenario, a column per controller, each cell ``successes/K mean-path-length`` (m)
or the commonest reason when none arrived, with the collisions if any.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from typing import Any


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=3)
    ap.add_argument("--planner", default="none",
                    help="global planner, or none (the controllers alone)")
    ap.add_argument("--controllers", default="dwa,vfh,nd,potential,bug1,bug2")
    ap.add_argument("--scenarios", default=None, help="comma-separated (default: all)")
    ap.add_argument("--json", dest="json_out", default=None, metavar="FILE")
    args = ap.parse_args(argv)

    from navlab.cli.simulate import summarize
    from navlab.sim import builtin_names, load_scenario
    from navlab.sim.navigator import simulate

    names = args.controllers.split(",")
    scenarios = args.scenarios.split(",") if args.scenarios else builtin_names()
    rows: dict[str, dict[str, Any]] = {}
    for sname in scenarios:
        base = load_scenario(sname)
        rows[sname] = {}
        for c in names:
            sc = base.with_overrides(controller=c, planner=args.planner)
            if c == base.controller:
                sc = sc.with_overrides(controller_params=dict(base.controller_params))
            runs = []
            for seed in range(args.trials):
                runs.append(simulate(sc, seed=seed))
                print(f"\r{sname}: {c} {seed + 1}/{args.trials}", end=" " * 10,
                      file=sys.stderr, flush=True)
            sm = summarize(runs)
            sm["reason_common"] = Counter(r.reason for r in runs).most_common(1)[0][0]
            rows[sname][c] = sm
    print(file=sys.stderr)
    print("| scenario | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for sname, per in rows.items():
        cells = []
        for c in names:
            sm = per[c]
            k = sm["successes"]
            if k:
                ok = [v for v in [sm["path_length_m_mean"]] if v is not None]
                cell = f"{k}/{sm['trials']} {ok[0]:.2f}" if ok else f"{k}/{sm['trials']}"
            else:
                cell = f"0/{sm['trials']} {sm['reason_common'].replace('goal ', '')}"
            if sm["collisions_total"]:
                cell += f" ({sm['collisions_total']} coll.)"
            cells.append(cell)
        print(f"| `{sname}` | " + " | ".join(cells) + " |")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump({"planner": args.planner, "trials": args.trials, "rows": rows}, fh,
                      indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
