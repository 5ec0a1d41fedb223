# Sphinx configuration of the GPD for LAMMPS pages.  Build: bash tools/build_docs.sh
# (HTML in build/docs/html; offline; zero warnings required: -W).
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "_ext"))

project = "GPD for LAMMPS"
author = "GPD for LAMMPS developers"
copyright = "GPD for LAMMPS developers, GPL-2.0"

root_doc = "index"
exclude_patterns = ["_build"]
templates_path = []

extensions = [
    "sphinx.ext.mathjax",     # the browser loads MathJax; the build itself fetches nothing
    "lammps_lexer",           # _ext/lammps_lexer.py: ``.. code-block:: LAMMPS``
    "gpd_docs",               # _ext/gpd_docs.py: equation numbers as cited, citation and figure checks
]

# equations: a label gpd-eq-<N> is shown as (N) (gpd_docs.py); no section-based numbering
numfig = False
math_eqref_format = "({number})"

highlight_language = "none"
pygments_style = "sphinx"

html_theme = "alabaster"
html_theme_options = {
    "description": "General Particle Dynamics for rock fracture with kinetic friction, a LAMMPS plugin",
    "page_width": "1180px",
    "sidebar_width": "230px",
    "fixed_sidebar": True,
}
html_title = "GPD for LAMMPS"
html_static_path = ["_static"]
html_css_files = ["gpd.css"]      # tables: smaller type, wrapped commands
html_show_sourcelink = False
html_last_updated_fmt = None
