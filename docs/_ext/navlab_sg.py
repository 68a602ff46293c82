"""A sphinx-gallery image scraper for the figures navlab's own functions return.

navlab draws on :class:`matplotlib.figure.Figure` objects made directly (no pyplot
state), which sphinx-gallery's matplotlib scraper does not see. This scraper saves
every such figure that a tutorial block leaves in a variable of the script, once.
"""

from __future__ import annotations

from typing import Any


def _scraper(block: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]) -> str:
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen: set[int] = block_vars.setdefault("navlab_seen_figures", set())
    # pyplot's figures are the matplotlib scraper's (which runs after this one and
    # closes them): never save them here, in this block or a later one
    seen.update(id(plt.figure(n)) for n in plt.get_fignums())
    names = []
    for value in list(block_vars["example_globals"].values()):
        figs = value if isinstance(value, (list, tuple)) else [value]
        for fig in figs:
            if not isinstance(fig, Figure) or id(fig) in seen:
                continue
            seen.add(id(fig))
            path = next(block_vars["image_path_iterator"])
            fig.savefig(path, dpi=fig.dpi)
            names.append(path)
    return figure_rst(names, gallery_conf["src_dir"])


def _get_sg_image_scraper() -> Any:
    return _scraper


def _keep_planner_stars() -> None:
    """Keep ``A*`` and ``D*`` in the gallery's card titles and tooltips.

    sphinx-gallery strips reST markup from a tutorial's title and first paragraph for
    its cards with a naive rule that removes any pair of asterisks, so "D* Lite vs A*
    from scratch" became "D Lite vs A from scratch". In reST an asterisk right after a
    letter or digit cannot open emphasis (and these never close one), so such
    asterisks are protected from that rule.
    """
    import re

    from sphinx_gallery import gen_rst

    original = gen_rst._sanitize_rst
    if getattr(original, "_navlab", False):
        return

    def sanitize(string: str) -> str:
        protected = re.sub(r"\b(A|D|Theta|IDA)\*", "\\1\x00", string)
        return str(original(protected)).replace("\x00", "*")

    sanitize._navlab = True  # type: ignore[attr-defined]
    gen_rst._sanitize_rst = sanitize


_keep_planner_stars()
