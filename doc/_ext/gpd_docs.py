"""Sphinx extension of the GPD for LAMMPS pages.

* Equation numbers: a display equation labelled ``gpd-eq-<N>`` is shown, and referenced by
  ``:eq:``, as ``(N)`` -- the number cited in the code comments (``eq. 15``, ``eqs. 28a-c``) is
  the number the reader sees.  Sphinx would otherwise count the labelled equations in order
  (the stable step, label 15, would be shown as (18)).  A label outside the scheme is a warning.
* Citations: at the end of reading, every equation and section citation in the repository's
  sources, tests and pages (see gpd_citations.py) must name an equation this build registered
  or a numbered section of doc/theory.rst; each one that does not is a warning.
* Validation summary: ``.. validation-summary::`` becomes the count of the results (pass,
  miss, part, open, —) in the table named ``validation-at-a-glance``, so the summary cannot
  drift from the table; a result cell with another word is a warning.
* Figures: every ``.png`` named in a page must exist (paths from the repository root, or
  relative to the page for the figure directive), and on the validation page every named
  figure must also be shown (``.. figure::``).

The build runs with -W (tools/build_docs.sh), so each of these warnings fails it.
"""

import os
import pathlib
import re

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.directives.patches import MathDirective
from sphinx.util import logging

import gpd_citations

logger = logging.getLogger(__name__)

DOC = pathlib.Path(__file__).resolve().parents[1]
REPO = DOC.parent
FIGURE_PAGES = {"validation"}          # pages whose named figures must all be shown
_PNG_RE = re.compile(r"(?<![\w./-])((?:\.\./)?[\w./-]+\.png)\b")
_FIGURE_RE = re.compile(r"^\s*\.\. (?:figure|image)::\s*(\S+)", re.M)


class NumberedMath(MathDirective):
    """``.. math::`` whose label gpd-eq-<N> gives the equation number N."""

    def add_target(self, ret):
        node = ret[0]
        super().add_target(ret)
        label = node.get("label")
        if not label:
            return
        number = gpd_citations.number_of(label)
        if number is None:
            logger.warning("equation label %r is outside the numbering scheme gpd-eq-<N>", label,
                           location=node, type="gpd", subtype="equation")
            return
        domain = self.env.domains.math_domain
        domain.equations[label] = (self.env.current_document.docname, number)
        node["number"] = number


RESULTS = ("pass", "miss", "part", "open", "\u2014")
SUMMARY_TABLE = "validation-at-a-glance"


class ValidationSummary(Directive):
    """Placeholder, filled from the table at doctree-read."""

    def run(self):
        para = nodes.paragraph(classes=["gpd-validation-summary"])
        return [para]


def fill_summary(app, doctree):
    placeholders = [p for p in doctree.findall(nodes.paragraph) if "gpd-validation-summary" in p["classes"]]
    if not placeholders:
        return
    tables = [t for t in doctree.findall(nodes.table) if SUMMARY_TABLE in t["ids"]]
    if len(tables) != 1:
        logger.warning("validation-summary: no table named %s", SUMMARY_TABLE, location=placeholders[0],
                       type="gpd", subtype="summary")
        return
    rows = list(tables[0].findall(nodes.row))
    header = [e.astext().strip() for e in rows[0].findall(nodes.entry)]
    col = header.index("result")
    counts = dict.fromkeys(RESULTS, 0)
    for row in rows[1:]:
        cells = [e for e in row.children if isinstance(e, nodes.entry)]
        word = cells[col].astext().strip()
        if word not in counts:
            logger.warning("validation table: result %r is none of %s", word, ", ".join(RESULTS),
                           location=row, type="gpd", subtype="summary")
            continue
        counts[word] += 1
        cells[col]["classes"].append("gpd-result-" + ("none" if word == RESULTS[4] else word))
    n = len(rows) - 1
    text = (f"At a glance: {n} cases; {counts['pass']} pass, {counts['miss']} miss, "
            f"{counts['part']} part, {counts['open']} open (not measured yet), "
            f"{counts[RESULTS[4]]} without a numerical target.")
    for p in placeholders:
        p += nodes.strong(text=text)


def check_citations(app, env):
    known = {n for n in (gpd_citations.number_of(label) for label in env.domains.math_domain.equations)
             if n is not None}
    sections = gpd_citations.section_numbers()
    for rel, line, cited in gpd_citations.unresolved(known, sections, REPO):
        logger.warning("%r names no equation or section of doc/theory.rst", cited,
                       location=f"{rel}:{line}", type="gpd", subtype="citation")


def _resolve(name, page_dir, directive):
    """Repository path of a figure named in a page (None if it does not exist)."""
    candidates = [page_dir / name] if directive else [REPO / name, page_dir / name]
    for c in candidates:
        if c.is_file():
            return pathlib.Path(os.path.normpath(c))
    return None


def check_figures(app, docname, source):
    text = source[0]
    page_dir = pathlib.Path(app.env.doc2path(docname)).parent
    shown = set()
    for m in _FIGURE_RE.finditer(text):
        path = _resolve(m.group(1), page_dir, directive=True)
        if path:
            shown.add(path)
    for m in _PNG_RE.finditer(text):
        if _FIGURE_RE.match(text[text.rfind("\n", 0, m.start()) + 1:m.end()]):
            continue                                  # the directive's own argument
        line = text.count("\n", 0, m.start()) + 1
        path = _resolve(m.group(1), page_dir, directive=False)
        if path is None:
            logger.warning("figure %s does not exist (name it from the repository root)", m.group(1),
                           location=(docname, line), type="gpd", subtype="figure")
        elif docname in FIGURE_PAGES and path not in shown:
            logger.warning("figure %s is named but not shown (add a figure directive)", m.group(1),
                           location=(docname, line), type="gpd", subtype="figure")


def setup(app):
    app.add_directive("math", NumberedMath, override=True)
    app.add_directive("validation-summary", ValidationSummary)
    app.connect("doctree-read", fill_summary)
    app.connect("env-check-consistency", check_citations)
    app.connect("source-read", check_figures)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True,
            "env_version": 1}

