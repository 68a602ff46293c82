"""Keep the documentation site readable without a network (issue 25, item 7).

The site is often read where there is no network (a lab machine, a robot's laptop),
so it loads nothing from another host. Sphinx's math needs MathJax from a CDN: the
pages write their few formulas in Unicode instead (``√2``, ``h ≤ h*``), and this
extension makes a page with a ``:math:`` role or a ``math`` directive a warning
(an error under ``-W``). After the build it also checks every HTML page for a
script, style sheet or font loaded from another host, and every link: a link within
the site must reach a page that exists (and its ``#anchor``), and a link to another
host must name a real one (not a placeholder such as ``http://HOST:PORT/``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.util import logging

logger = logging.getLogger(__name__)

# a tag that makes the browser fetch: <script src=...>, <link href=...> (style sheets,
# fonts), <img src=...>; anchors (<a href>) are links a reader follows, not loads
_REMOTE = re.compile(
    r"<(?:script|img|iframe)\b[^>]*\bsrc=\"(?:https?:)?//[^\"]+\""
    r"|<link\b[^>]*\bhref=\"(?:https?:)?//[^\"]+\"", re.I)


def _no_math(app: Any, doctree: nodes.document, docname: str) -> None:
    for node in doctree.findall(lambda n: n.tagname in ("math", "math_block")):
        logger.warning("math needs MathJax from the network; write it in Unicode "
                       "(for example √2) so the site works offline", location=node)


def _no_remote_loads(app: Any, exc: Exception | None) -> None:
    if exc is not None or app.builder.format != "html":
        return
    for page in sorted(Path(app.outdir).rglob("*.html")):
        m = _REMOTE.search(page.read_text(errors="replace"))
        if m:
            logger.warning(f"{page.relative_to(app.outdir)}: loads from another host: "
                           f"{m.group(0)[:120]}")


_HREF = re.compile(r"<a\b[^>]*\bhref=\"([^\"]+)\"", re.I)
_ID = re.compile(r"\bid=\"([^\"]+)\"")


def dead_links(outdir: Path) -> list[str]:
    """Links in the built HTML under ``outdir`` that lead nowhere, one line each."""
    pages = sorted(outdir.rglob("*.html"))
    ids: dict[Path, set[str]] = {}

    def anchors(page: Path) -> set[str]:
        if page not in ids:
            ids[page] = set(_ID.findall(page.read_text(errors="replace")))
        return ids[page]

    bad = []
    for page in pages:
        for href in _HREF.findall(page.read_text(errors="replace")):
            where = f"{page.relative_to(outdir)}: {href}"
            m = re.match(r"^(?:https?:)?//([^/:?#]*)", href)
            if m:
                host = m.group(1).lower()
                if "." not in host and host != "localhost":  # a placeholder: HOST, host
                    bad.append(f"{where} (no such host)")
                continue
            if re.match(r"^[a-z][a-z0-9+.-]*:", href, re.I):  # mailto:, tcp://, ...
                continue
            path, _, anchor = href.partition("#")
            target = page if not path else (page.parent / path.split("?")[0]).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                bad.append(f"{where} (no such page)")
            elif anchor and target.suffix == ".html" and anchor not in anchors(target):
                bad.append(f"{where} (no such anchor)")
    return bad


def _no_dead_links(app: Any, exc: Exception | None) -> None:
    if exc is not None or app.builder.format != "html":
        return
    for line in dead_links(Path(app.outdir)):
        logger.warning(f"dead link: {line}")


def setup(app: Any) -> dict[str, Any]:
    """Register the checks with Sphinx."""
    app.connect("doctree-resolved", _no_math)
    app.connect("build-finished", _no_remote_loads)
    app.connect("build-finished", _no_dead_links)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
