"""The documentation's pages hold what the code does.

* the examples on the pages (``>>>`` blocks in docs/*.rst) run as doctests;
* the JSON tables (docs/json.rst) name exactly the fields each command prints;
* every command of ``navlab`` is on the command-line page (sphinx-click documents them
  all through ``:nested: full``) and its exit codes on the exit-codes page.
"""

from __future__ import annotations

import doctest
import json
import re
from pathlib import Path

import pytest

from navlab.cli.app import app
from navlab.io.builtin import data_path
from tests.cli.test_cli import ARENA, run

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGES = sorted(DOCS.glob("*.rst"))


@pytest.mark.parametrize("page", PAGES, ids=[p.stem for p in PAGES])
def test_page_examples_run(page, capsys):
    res = doctest.testfile(str(page), module_relative=False, verbose=False, report=True,
                           optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = capsys.readouterr().out
    assert res.failed == 0, out


def documented(name: str) -> set[str]:
    """The field names of the list-table ``:name: json-NAME`` in docs/json.rst."""
    text = (DOCS / "json.rst").read_text()
    start = text.index(f":name: json-{name}\n")
    block = text[start:].split("\n\n", 3)  # the options, the header row, the rows
    rows = block[1] if block[1].lstrip().startswith("* - field") else block[2]
    return set(re.findall(r"^   \* - ``([a-z_]+)``", rows, re.M)) - {"field"}


def _json(capsys, *args):
    code, out, err = run(capsys, *args)
    assert code in (0, 1), err
    return json.loads(out)


def test_json_tables_name_the_fields_printed(capsys, tmp_path):
    q = ("--start", "2,6", "--goal", "36,40")
    plan = _json(capsys, "plan", ARENA, *q, "--json")
    assert documented("plan") == set(plan)
    extra = set()
    for alg in (("-a", "rrt-star", "--iterations", "300"), ("-a", "prm"),
                ("-a", "potential-field")):
        extra |= set(_json(capsys, "plan", ARENA, *q, *alg, "--json"))
    assert documented("plan-continuous") == extra - set(plan)
    robot = _json(capsys, "plan", "builtin:arena", "--world", "-s", "0.25,0.25", "-g",
                  "2.75,2.75", "--radius", "0.15", "--simplify", "--json")
    assert documented("plan-robot") == set(robot) - set(plan)
    cmp = _json(capsys, "compare", ARENA, *q, "--algorithms", "astar,bfs", "--json")
    assert documented("compare") == set(cmp)
    planners = _json(capsys, "planners", "--json")
    assert documented("planners") == set().union(*map(set, planners))
    code, out, err = run(capsys, "bench", data_path("arena.map.scen"), "-a", "astar",
                         "--limit", "1", "--json")
    assert code == 0, err
    assert documented("bench") == set(json.loads(out.splitlines()[0]))
    ch = tmp_path / "changes.json"
    ch.write_text('[{"position": [1, 10], "blocked": [[8, 10]]}]')
    rp = _json(capsys, "replan", ARENA, "-s", "1,10", "-g", "40,40", "-c", ch, "--json")
    assert documented("replan") == set(rp)
    assert documented("replan-step") == set(rp["initial"]) == set(rp["steps"][0])
    pol = _json(capsys, "policy", ARENA, *q, "--json")
    assert documented("policy") == set(pol)
    sim = _json(capsys, "simulate", "corridor-box", "--json")
    assert documented("simulate") == set(sim)
    ex = _json(capsys, "explain", "builtin:study-2", "-s", "0,7", "-g", "9,1", "--json")
    assert documented("explain") == set(ex)
    assert documented("explain-step") == set(ex["steps"][0])


def test_every_command_has_its_exit_codes_and_flags_documented():
    cli = (DOCS / "cli.rst").read_text()
    assert ".. click:: navlab.cli.app:app" in cli and ":nested: full" in cli
    codes = (DOCS / "exit-codes.rst").read_text()
    for code in ("0", "1", "2", "3", "4", "5", "130"):
        assert f"   * - {code}\n" in codes
    json_page = (DOCS / "json.rst").read_text()
    for name, cmd in app.commands.items():
        takes_json = any(o.name == "json_out" for o in cmd.params)
        if takes_json:
            assert f"``navlab {name}``" in json_page, f"{name}: JSON not documented"


def test_examples_json_is_documented(capsys):
    rows = _json(capsys, "examples", "--json")
    assert rows and all(documented("examples") == set(r) for r in rows)
