"""Sphinx configuration of navlab's documentation site.

Build (from the repository root, after ``pip install -e '.[docs]'``)::

    sphinx-build -W -b html docs docs/_build/html

``-W`` turns every warning into an error (CI builds it that way). The tutorials in
``docs/tutorials`` are sphinx-gallery scripts: they run during the build, on small
data, and their pictures go into the pages (``docs/auto_tutorials``, generated).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import navlab  # noqa: E402
import navlab_sg  # noqa: E402, F401  (docs/_ext: keeps A* and D* in the gallery cards)

project = "navlab"
author = "navlab contributors"
copyright = "2026, navlab contributors"
release = navlab.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_click",
    "sphinx_gallery.gen_gallery",
    "navlab_offline",  # docs/_ext: no math from a CDN, nothing loaded from another host
    "navlab_json_schema",  # docs/_ext: json.rst's field tables, from navlab/schemas
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "tutorials/README.rst",
                    "auto_tutorials/*.ipynb", "auto_tutorials/*.py",
                    "auto_tutorials/*.zip", "auto_tutorials/*.codeobj.json"]
root_doc = "index"

# ---------------------------------------------------------------- API reference
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc's Parameters sections say the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

# ---------------------------------------------------------------- tutorials
sphinx_gallery_conf = {
    "examples_dirs": ["tutorials"],
    "gallery_dirs": ["auto_tutorials"],
    "filename_pattern": r".*\.py$",  # run every script (they are all small)
    "image_scrapers": ("navlab_sg", "matplotlib"),  # navlab_sg: navlab's own Figures
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    "plot_gallery": os.environ.get("NAVLAB_DOCS_GALLERY", "True"),
    "abort_on_example_error": True,
    # the execution-times page loads its table script from a CDN: the site is offline
    "write_computation_times": False,
}

# ---------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"navlab {release}"
html_theme_options = {
    "navigation_depth": 2,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_static_path = ["_static"]
html_css_files = ["navlab.css"]  # output blocks wrap (docs/_static/navlab.css)
html_show_sourcelink = False
