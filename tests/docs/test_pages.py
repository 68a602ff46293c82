"""The documentation's pages hold what the code does.

* the examples on the pages (``>>>`` blocks in docs/*.rst) run as doctests;
* the JSON tables (docs/json.rst) are rendered from the schemas in navlab/schemas, and
  list every field of every schema (tests/cli/test_json_schemas.py checks the
  commands' output against the schemas);
* every command of ``navlab`` is on the command-line page (sphinx-click documents them
  all through ``:nested: full``) and its exit codes on the exit-codes page.
"""

from __future__ import annotations

import doctest
import importlib.util
import re
from pathlib import Path

import pytest

from navlab.cli.app import app

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGES = sorted(DOCS.glob("*.rst"))


@pytest.mark.parametrize("page", PAGES, ids=[p.stem for p in PAGES])
def test_page_examples_run(page, capsys):
    res = doctest.testfile(str(page), module_relative=False, verbose=False, report=True,
                           optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = capsys.readouterr().out
    assert res.failed == 0, out


def _schema_ext():
    """docs/_ext/navlab_json_schema.py, the extension that renders the JSON page's tables."""
    pytest.importorskip("docutils")
    spec = importlib.util.spec_from_file_location(
        "navlab_json_schema", DOCS / "_ext" / "navlab_json_schema.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def schema_tables() -> dict[str, list[str]]:
    """The JSON page's ``navlab-json-schema`` tables: their ``:name:`` and targets."""
    text = (DOCS / "json.rst").read_text()
    found = re.findall(r"^\.\. navlab-json-schema:: (.+)\n   :name: (json-[a-z-]+)$", text, re.M)
    assert len(found) == text.count(".. navlab-json-schema::"), "a table without :name:"
    return {name: targets.split() for targets, name in found}


def test_the_json_page_lists_every_field_of_every_schema():
    """Each property of each schema is a row of a table rendered from it: none is left out."""
    ext = _schema_ext()
    tables = schema_tables()
    listed = set()
    for targets in [*tables.values(), ["warmup"]]:  # warmup: written out, checked below
        listed |= ext.covered(targets)
    missing = sorted(ext.all_properties() - listed)
    assert not missing, f"properties on no table of docs/json.rst: {missing}"


def test_the_json_page_keeps_its_anchors():
    text = (DOCS / "json.rst").read_text()
    names = set(re.findall(r"^   :name: (json-[a-z-]+)$", text, re.M))
    assert names >= {"json-plan", "json-plan-continuous", "json-plan-robot", "json-compare",
                     "json-planners", "json-examples", "json-bench", "json-replan",
                     "json-replan-step", "json-policy", "json-simulate", "json-warmup",
                     "json-explain", "json-explain-step"}
    assert set(schema_tables()) | {"json-warmup"} == names


def test_the_written_out_warmup_table_is_what_its_schema_renders():
    """``navlab warmup``'s table is in the page's source (tests/cli/test_warmup.py reads it)."""
    text = (DOCS / "json.rst").read_text()
    start = text.index(".. list-table::\n   :name: json-warmup\n")
    end = text.index("\n\n", text.index("   * - ``", start)) + 1
    assert text[start:end] == _schema_ext().list_table(["warmup"], "json-warmup"), (
        "docs/json.rst's warmup table differs from warmup.schema.json: paste the output of "
        "python docs/_ext/navlab_json_schema.py warmup")


def test_the_tables_render_types_and_nested_fields():
    ext = _schema_ext()
    rows = {r.field: r for r in ext.rows(["replan"])}
    assert rows["start"].type == "cell" and rows["map"].type == "map"
    assert rows["totals.astar_expanded"].type == "integer, optional"
    assert rows["steps"].type == "array of replan step"
    rows = {r.field: r for r in ext.rows(["compare"])}
    assert rows["left_out[].reason"].type == "string"
    (cell,) = ext.rows(["common#/$defs/cell"])
    assert cell.field == "cell" and cell.type == "[integer, integer]"
    assert ext.rst_text("`a_b` c_d *e*") == r"``a_b`` c\_d \*e\*"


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
