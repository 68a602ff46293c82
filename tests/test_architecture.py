"""The package's shape: layers that point down, no import circles (issue 24).

``lint-imports`` (import-linter, configured in pyproject.toml) checks the layers in CI;
these tests check the same graph from grimp directly, so that ``pytest`` alone catches
a back-arrow or a circle, and they check the checker against a graph with a known
fault.
"""

from __future__ import annotations

from pathlib import Path

import grimp
import networkx as nx
import pytest
import tomllib

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def graph():
    return grimp.build_graph("navlab")


def _digraph(g) -> nx.DiGraph:
    d = nx.DiGraph()
    for m in g.modules:
        d.add_node(m)
        for i in g.find_modules_directly_imported_by(m):
            if i == "navlab" or i.startswith("navlab."):
                d.add_edge(m, i)
    return d


def circles(d: nx.DiGraph) -> list[list[str]]:
    return [sorted(c) for c in nx.strongly_connected_components(d) if len(c) > 1]


def test_no_module_imports_a_module_that_imports_it_back(graph):
    found = circles(_digraph(graph))
    assert not found, f"import circles: {found}"


def test_the_circle_finder_finds_a_circle():
    d = nx.DiGraph([("navlab.a", "navlab.b"), ("navlab.b", "navlab.c"), ("navlab.c", "navlab.a")])
    assert circles(d) == [["navlab.a", "navlab.b", "navlab.c"]]


def test_only_the_entry_points_import_the_top_level_package(graph):
    """``navlab/__init__.py`` is the public API: the library stands below it."""
    users = {m for m in graph.find_modules_that_directly_import("navlab")
             if m != "navlab.__main__"}
    assert not users, f"modules importing the public API: {sorted(users)}"


def _layers() -> list[list[str]]:
    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    (layers,) = [c["layers"] for c in conf["contracts"] if c["type"] == "layers"]
    return [[f"navlab.{p.strip()}" for p in row.split("|")] for row in layers]


def back_arrows(d: nx.DiGraph, layers: list[list[str]]) -> list[tuple[str, str]]:
    """Imports from a layer into one above it, or between siblings."""
    rank = {pkg: (i, j) for i, row in enumerate(layers) for j, pkg in enumerate(row)}

    def where(m: str):
        parts = m.split(".")
        return rank.get(".".join(parts[:2])) if len(parts) > 1 else None

    bad = []
    for a, b in d.edges:
        ra, rb = where(a), where(b)
        if ra is None or rb is None or ra == rb:
            continue
        if rb[0] < ra[0] or (rb[0] == ra[0] and rb[1] != ra[1]):  # row 0 is the top
            bad.append((a, b))
    return sorted(bad)


def test_every_layer_imports_only_layers_below_it(graph):
    assert not back_arrows(_digraph(graph), _layers())


def test_every_subpackage_has_its_layer(graph):
    listed = {pkg for row in _layers() for pkg in row}
    top = {".".join(m.split(".")[:2]) for m in graph.modules if m.count(".") >= 1}
    assert top - listed <= {"navlab.__main__", "navlab.data"}, sorted(top - listed)


def test_the_layer_check_finds_a_back_arrow():
    layers = [["navlab.sim"], ["navlab.local"], ["navlab.io", "navlab.geometry"]]
    d = nx.DiGraph([("navlab.local.base", "navlab.sim.robot"),    # up: a fault
                    ("navlab.sim.world", "navlab.local.base"),    # down: fine
                    ("navlab.io.ascii", "navlab.geometry.ray")])  # between siblings
    assert back_arrows(d, layers) == [("navlab.io.ascii", "navlab.geometry.ray"),
                                      ("navlab.local.base", "navlab.sim.robot")]


def test_import_linter_keeps_the_contract():
    """The same contract through import-linter itself (what CI's ``lint-imports`` runs)."""
    from importlinter import cli

    code = cli.lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True)
    assert code == 0
