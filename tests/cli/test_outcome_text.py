"""The text report says what the planner guarantees and what the result is (issue 16)."""

from __future__ import annotations

import json

import pytest

from tests.cli.test_cli import ARENA, run


@pytest.fixture
def walled(tmp_path):
    p = tmp_path / "walled.map"
    p.write_text("type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n")
    return p


def _lines(out: str) -> dict[str, str]:
    d = {}
    for ln in out.splitlines():
        key, _, rest = ln.strip().partition(" ")
        d.setdefault(key, rest.strip())
    return d


def test_budget_zero_is_no_answer_not_optimal(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", "--max-expansions", "0")
    assert code == 3
    assert "guaranteed" not in out
    d = _lines(out)
    assert d["guarantee"].startswith("a least-cost path under these options, when it finishes")
    assert d["result"].startswith("no answer: the search stopped at its expansion limit after "
                                  "0 expansions")
    assert "whether a path exists is not known" in d["result"]


def test_budget_in_robot_mode(capsys):
    code, out, _ = run(capsys, "plan", "builtin:arena", "--world", "-s", "0.25,0.25", "-g",
                       "2.75,2.75", "--radius", "0.15", "--max-expansions", "0")
    assert code == 3
    assert _lines(out)["result"].startswith("no answer")


def test_found_optimal_names_its_cost(capsys):
    code, out, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40")
    assert code == 0
    _, js, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", "--json")
    cost = json.loads(js)["cost"]
    assert _lines(out)["result"] == f"a least-cost path (cost {cost:.6f})"


def test_no_guarantee(capsys):
    _, out, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", "-a", "greedy")
    d = _lines(out)
    assert d["guarantee"] == "none on the cost (greedy: never optimal)"
    assert d["result"] == "a path, not proven least-cost"
    _, out, _ = run(capsys, "plan", ARENA, "-s", "2,6", "-g", "36,40", "--weight", "2")
    assert _lines(out)["guarantee"] == ("none on the cost under these options (astar: optimal "
                                        "with an admissible heuristic and weight 1)")


def test_no_path_is_a_proof(capsys, walled):
    code, out, _ = run(capsys, "plan", walled, "-s", "0,1", "-g", "4,1")
    assert code == 1
    assert _lines(out)["result"].startswith("no path exists")


def test_compare_optimal_column_is_about_the_path(capsys):
    from navlab.bench.tables import comparison_table

    _, out, _ = run(capsys, "compare", ARENA, "-s", "2,6", "-g", "36,40", "--algorithms",
                    "astar,dijkstra,greedy", "--max-expansions", "0")
    rows = [ln.split() for ln in out.splitlines() if ln.startswith(("astar", "dijkstra"))]
    assert rows and all(r[-1] == "-" for r in rows)
    from navlab.io import load_map
    from navlab.planners.api import compare

    res = compare(load_map(ARENA), (2, 6), (36, 40), ["astar", "greedy"])
    _, table = comparison_table(res)
    assert [r[-1] for r in table] == ["yes", "no"]
