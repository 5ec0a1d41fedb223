"""Equation and section citations of the GPD for LAMMPS repository, and the numbers that
doc/theory.rst gives them.  Shared by the Sphinx extension (gpd_docs.py, at build time,
against the labels the build registered) and by unittest/python/test_docs.py (against the
built pages and the sources).

The scheme (doc/theory.rst, introduction):

* a display equation labelled ``gpd-eq-<N>`` (``:label: gpd-eq-28a``) is shown as ``(N)``
  and referenced as ``(N)``: the number is the label's suffix, not a running count;
* code comments, tests and pages cite it as ``eq. N`` (also ``eq. (N)``, ``eqs. N-M``,
  ``eqs. 28a-c``, ``eqs. 28a-28c``, ``eqs. N, M and K``); a number without a letter also
  cites its lettered parts, so ``eq. 28`` stands for 28a-28c when there is no 28;
* sections are cited as ``§N`` or ``§N.M`` (``theory §2.1``, ``§3.3-3.4``), the number at the
  start of the section title in doc/theory.rst.
"""

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[2]
THEORY = REPO / "doc" / "theory.rst"

LABEL_RE = re.compile(r"^gpd-eq-(\d+[a-z]?)$")

# files whose comments and text may cite the theory (relative to the repository root)
CITING = {
    "src": ("*.cpp", "*.h"),
    "unittest": ("*.cpp", "*.h", "*.py"),
    "doc": ("*.rst",),
    "examples": ("in.*", "*.py"),
    "bench": ("*.py", "*.md"),
    "python": ("*.py",),
    "tools": ("*.sh", "*.py"),
}
CITING_FILES = ("README.md",)
# files that describe the citation syntax itself (their examples are not citations)
NOT_CITING = {"doc/_ext/gpd_citations.py", "doc/_ext/gpd_docs.py", "unittest/python/test_docs.py"}

_NUM = r"\(?\d+[a-z]?\)?"
_ITEM = rf"{_NUM}(?:\s*[-\u2013]+\s*(?:{_NUM}|[a-z]\b))?"
CITE_RE = re.compile(rf"\b[Ee]qs?\.\s*({_ITEM}(?:\s*(?:,|and|&)\s*{_ITEM})*)")
SECTION_CITE_RE = re.compile(r"§\s*(\d+(?:\.\d+)?)(?:\s*[-\u2013]\s*(\d+(?:\.\d+)?))?")
_TITLE_RE = re.compile(r"^(\d+(?:\.\d+)?)\s\s+\S.*\n([=\-^~\"'`#*+<>]{3,})\s*$", re.M)


def number_of(label):
    """The number a label renders as ('28a' for gpd-eq-28a), or None outside the scheme."""
    m = LABEL_RE.match(label or "")
    return m.group(1) if m else None


def source_labels(path=THEORY):
    """Equation numbers of the ``:label:`` lines of an .rst file: {number: line}."""
    out = {}
    for k, line in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        m = re.match(r"\s*:label:\s*(\S+)", line)
        if m:
            out[number_of(m.group(1)) or m.group(1)] = k
    return out


def section_numbers(path=THEORY):
    """Section numbers at the start of the titles of doc/theory.rst ('2', '2.1', ...)."""
    return {m.group(1) for m in _TITLE_RE.finditer(pathlib.Path(path).read_text())}


def _split(num):
    m = re.fullmatch(r"\(?(\d+)([a-z]?)\)?", num.strip())
    return int(m.group(1)), m.group(2)


def expand(item):
    """The equation numbers one cited item stands for: '4-6' -> 4 5 6, '28a-c' -> 28a 28b 28c."""
    parts = [p for p in re.split(r"\s*[-\u2013]+\s*", item.strip()) if p]
    if len(parts) == 1:
        n, a = _split(parts[0])
        return [f"{n}{a}"]
    n1, a1 = _split(parts[0])
    if re.fullmatch(r"[a-z]", parts[1]):          # 28a-c
        n2, a2 = n1, parts[1]
    else:
        n2, a2 = _split(parts[1])
    if a1 and a2 and n1 == n2:                     # 28a-28c
        return [f"{n1}{chr(c)}" for c in range(ord(a1), ord(a2) + 1)]
    if not a1 and not a2:                          # 4-6
        return [str(n) for n in range(n1, n2 + 1)]
    return [f"{n1}{a1}", f"{n2}{a2}"]              # mixed (10-10c): the two ends


def citations(text):
    """(line, cited text, [numbers]) of every equation citation in a text."""
    out = []
    for m in CITE_RE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        nums = []
        for item in re.split(r"\s*(?:,|and|&)\s*", m.group(1)):
            if item:
                nums += expand(item)
        out.append((line, m.group(0), nums))
    return out


def section_citations(text):
    """(line, cited text, [section numbers]) of every section citation (§N, §N.M-N.K)."""
    out = []
    for m in SECTION_CITE_RE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        out.append((line, m.group(0), [s for s in m.groups() if s]))
    return out


def citing_files(repo=REPO):
    """The repository files that may cite the theory, sorted."""
    files = set()
    for top, patterns in CITING.items():
        for pattern in patterns:
            files.update(p for p in (repo / top).rglob(pattern) if p.is_file())
    files.update(repo / f for f in CITING_FILES if (repo / f).is_file())
    return sorted(f for f in files if f.relative_to(repo).as_posix() not in NOT_CITING)


def resolves(number, known):
    """A cited number resolves if it is a label, or (without a letter) has lettered labels."""
    if number in known:
        return True
    return number.isdigit() and any(re.fullmatch(rf"{number}[a-z]", k) for k in known)


def unresolved(known_equations, known_sections, repo=REPO):
    """Citations in the repository that name no equation or section: [(file, line, text)]."""
    bad = []
    for path in citing_files(repo):
        text = path.read_text(errors="replace")
        rel = path.relative_to(repo).as_posix()
        for line, cited, nums in citations(text):
            if not all(resolves(n, known_equations) for n in nums):
                bad.append((rel, line, cited))
        for line, cited, secs in section_citations(text):
            if not all(s in known_sections for s in secs):
                bad.append((rel, line, cited))
    return bad
