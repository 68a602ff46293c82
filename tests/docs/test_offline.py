"""The docs site's own checks (docs/_ext/navlab_offline.py): offline, no dead links."""

from __future__ import annotations

import importlib.util
from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _ext():
    spec = importlib.util.spec_from_file_location("navlab_offline", DOCS / "_ext" / "navlab_offline.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_dead_links_are_found_and_live_ones_pass(tmp_path):
    ext = _ext()
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.html").write_text(
        '<h1 id="top">A</h1><a href="sub/b.html#here">ok</a> <a href="#top">ok</a>'
        '<a href="https://movingai.com/benchmarks/">ok</a> <a href="mailto:x@y.z">ok</a>'
        '<a href="tcp://host:8786">ok: not a page</a>'
        '<a href="missing.html">dead</a> <a href="sub/b.html#nowhere">dead</a>'
        '<a href="http://HOST:PORT/">placeholder</a>')
    (tmp_path / "sub" / "b.html").write_text('<p id="here">B</p><a href="../a.html">ok</a>')
    bad = ext.dead_links(tmp_path)
    assert bad == ["a.html: missing.html (no such page)",
                   "a.html: sub/b.html#nowhere (no such anchor)",
                   "a.html: http://HOST:PORT/ (no such host)"]


def test_remote_loads_are_recognised():
    ext = _ext()
    assert ext._REMOTE.search('<link rel="stylesheet" href="https://cdn.x.org/a.css">')
    assert ext._REMOTE.search('<script src="//cdn.x.org/mathjax.js"></script>')
    assert not ext._REMOTE.search('<script src="_static/a.js"></script>')
    assert not ext._REMOTE.search('<a href="https://movingai.com/">a link is not a load</a>')


def test_no_docstring_or_page_needs_mathjax():
    # a :math: role or a math directive makes Sphinx load MathJax from a CDN; the build
    # then fails its offline check, minutes into CI: this finds it at once
    root = Path(__file__).resolve().parents[2]
    files = [*sorted((root / "src" / "navlab").rglob("*.py")),
             *sorted(p for p in (root / "docs").rglob("*.rst")
                     if "_build" not in p.parts and "generated" not in p.parts),
             *sorted((root / "docs" / "tutorials").glob("*.py"))]
    found = [f"{p.relative_to(root)}:{n}" for p in files
             for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
             if ":math:`" in line or line.lstrip().startswith(".. math::")]
    assert found == [], found
