"""``navlab warmup``: every kernel family once, one line each, ``--json`` {family: seconds}."""

from __future__ import annotations

import json

import numpy as np

from navlab.bench.warmup import FAMILIES, warm_all
from navlab.cli.app import main
from navlab.core.grid import GridMap
from navlab.planners.api import plan
from navlab.planners.timing import warmed
from navlab.planners.warmup import FAMILIES as PLANNER_FAMILIES


def test_warmup_json_names_every_family_with_its_seconds(capsys):
    code = main(["warmup", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    d = json.loads(out)
    assert list(d) == list(FAMILIES)
    assert all(isinstance(v, float) and v >= 0 for v in d.values())


def test_warmup_prints_one_line_per_family_and_exits_0(capsys):
    code = main(["warmup"])
    out, _ = capsys.readouterr()
    assert code == 0
    lines = out.splitlines()
    for family in FAMILIES:
        (line,) = [ln for ln in lines if ln.split()[:1] == [family]]
        assert line.rstrip().endswith(" s")
    assert any(ln.split()[:1] == ["total"] for ln in lines)


def test_after_warm_all_every_planner_answers_without_one_time_work():
    warm_all()
    assert {"best_first", "jps", "rrt", "prm", "theta-star", "engine-heap"} <= set(warmed())
    g = GridMap.from_occupancy(np.zeros((6, 8), bool))
    plan(g, (0, 0), (7, 5))  # the map's tables (its search graph) on a first query
    for alg in ("astar", "dijkstra", "jps", "rrt", "prm", "theta-star", "voronoi",
                "potential-field", "lpastar", "dstar-lite"):
        r = plan(g, (0, 0), (7, 5), alg)
        assert r.compiled is False, alg


def test_the_planner_families_come_first_in_order():
    assert FAMILIES[: len(PLANNER_FAMILIES)] == PLANNER_FAMILIES


def test_the_json_page_names_every_family():
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "json.rst").read_text()
    block = text[text.index(":name: json-warmup\n"):].split("\n\n", 3)[1]
    assert re.findall(r"^   \* - ``([a-z-]+)``", block, re.M) == list(FAMILIES)
