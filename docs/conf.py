"""Sphinx configuration of gearmon's documentation (built offline: no intersphinx, no network).

Sphinx with numpydoc (the docstrings are numpydoc), autosummary (the API reference from each
module's ``__all__``), and MyST-NB (the guides in Markdown and the notebooks rendered with the
outputs of one execution: ``_ext/notebooks.py``). Warnings are errors (``make docs`` and the test
suite pass ``-W``).
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import gearmon  # noqa: E402

project = "gearmon"
author = "gearmon developers"
copyright = "2026, gearmon developers"
release = gearmon.__version__
version = release

extensions = [
    "gearmon_docs",  # first: writes the API pages and executes the notebooks at config-inited
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_nb",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints"]
templates_path = ["_templates"]

# autodoc / autosummary / numpydoc
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # the numpydoc sections carry the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
nitpicky = True  # a cross-reference that does not resolve is a warning (-W: an error)
# no intersphinx (offline): references to other projects' objects cannot resolve
nitpick_ignore_regex = [
    (
        r"py:.*",
        r"(numpy|scipy|pandas|sklearn|matplotlib|pyarrow|numba|skops|distributed|joblib)\..*",
    ),
    (r"py:.*", r"(tempfile|dataclasses|os|argparse|pathlib|tomllib|json|warnings)\..*"),
]

# MyST-NB: render the executed copies in notebooks/ as they are
nb_execution_mode = "off"
nb_merge_streams = True
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3

# no network at build time: no intersphinx
intersphinx_mapping = {}

html_theme = "pydata_sphinx_theme"
html_title = f"gearmon {release}"
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "navbar_align": "left",
}
html_static_path = []
html_show_sourcelink = False
