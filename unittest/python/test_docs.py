"""What a user reads: the equation numbers cited in the repository, the docs build, and the
README's minimal input.

* Every equation and section cited in src/, unittest/, doc/, examples/, bench/, python/ and
  tools/ ("eq. 15", "eqs. 28a-c", "(eq. 22e)", "theory §2.1", ...) exists in doc/theory.rst
  (fast, no Sphinx); this guards code comments against renumbering and the docs against
  stale citations.
* tools/build_docs.sh builds doc/ with zero warnings (-W; it also makes the same citation
  check against the labels the build registered, and checks the figures the pages name), and
  the built theory page shows every equation with the number of its label, which is the
  number the code cites (gpd-eq-28a -> "(28a)").  About 15 s.
* The README's minimal input runs and prints a stress behind the wave front within 1 % of
  rho c_p v.
"""

import html
import os
import re
import subprocess
import sys

import pytest

import gpdtest

REPO = gpdtest.REPO
sys.path.insert(0, str(REPO / "doc" / "_ext"))
import gpd_citations  # noqa: E402


def test_labels_follow_the_numbering_scheme():
    labels = []
    for rst in sorted((REPO / "doc").glob("*.rst")):
        for k, line in enumerate(rst.read_text().splitlines(), 1):
            m = re.match(r"\s*:label:\s*(\S+)", line)
            if m:
                labels.append((rst.name, k, m.group(1)))
    assert labels, "no labelled equations found"
    bad = [f"{f}:{k}: {lab}" for f, k, lab in labels if gpd_citations.number_of(lab) is None]
    assert not bad, "labels outside the gpd-eq-<N> scheme:\n" + "\n".join(bad)
    numbers = [gpd_citations.number_of(lab) for _, _, lab in labels]
    dup = sorted({n for n in numbers if numbers.count(n) > 1})
    assert not dup, f"equation numbers used twice: {dup}"


def test_cited_equations_and_sections_exist():
    known = set(gpd_citations.source_labels())
    sections = gpd_citations.section_numbers()
    files = gpd_citations.citing_files()
    assert any(f.suffix == ".cpp" for f in files) and any(f.name == "theory.rst" for f in files)
    count = sum(len(gpd_citations.citations(f.read_text(errors="replace"))) for f in files)
    print(f"{count} equation citations in {len(files)} files; {len(known)} labels, "
          f"{len(sections)} numbered sections")
    assert count > 50
    bad = gpd_citations.unresolved(known, sections)
    assert not bad, "citations of equations or sections that doc/theory.rst does not have:\n" + \
        "\n".join(f"{f}:{k}: {t}" for f, k, t in bad)


@pytest.mark.parametrize("text, numbers", [
    ("(eq. 15)", ["15"]), ("eq. (11)", ["11"]), ("eqs. 28a-c", ["28a", "28b", "28c"]),
    ("eqs. 24a-24c)", ["24a", "24b", "24c"]), ("eqs. 4-6", ["4", "5", "6"]),
    ("eqs. 12 and 13", ["12", "13"]), ("eq. 22e", ["22e"]),
])
def test_citation_syntax(text, numbers):
    (found,) = gpd_citations.citations(text)
    assert found[2] == numbers


def test_a_number_without_letter_cites_its_group():
    assert gpd_citations.resolves("28", {"28a", "28b"}) and not gpd_citations.resolves("30", {"28a"})
    assert gpd_citations.citations("if [ $rc -eq 0 ]") == []


def test_docs_build_without_warnings_and_numbers_as_cited(tmp_path):
    if os.environ.get("GPD_REQUIRE_DOCS") != "1":      # tools/run_tests.sh sets it: no skipping in CI
        pytest.importorskip("sphinx")
    out = tmp_path / "html"
    res = subprocess.run(["bash", str(REPO / "tools" / "build_docs.sh"), str(out)], capture_output=True,
                         text=True, timeout=gpdtest.scaled_timeout(300), env=gpdtest.subprocess_env())
    assert res.returncode == 0, "docs build failed or warned:\n" + res.stdout[-4000:] + res.stderr[-4000:]
    page = (out / "theory.html").read_text()
    shown = dict(re.findall(r'id="equation-(gpd-eq-[0-9a-z]+)">\s*<span class="eqno">\(([^)<]+)\)', page))
    labels = gpd_citations.source_labels()
    assert len(shown) == len(labels), (sorted(shown), sorted(labels))
    wrong = {lab: num for lab, num in shown.items() if gpd_citations.number_of(lab) != num}
    assert not wrong, f"equations shown with another number than their label: {wrong}"
    refs = re.findall(r'href="#equation-(gpd-eq-[0-9a-z]+)">\(([^)<]+)\)', page)
    assert refs and all(gpd_citations.number_of(lab) == num for lab, num in refs)
    bad = gpd_citations.unresolved(set(shown.values()), gpd_citations.section_numbers())
    assert not bad, bad
    val = html.unescape((out / "validation.html").read_text())
    assert "At a glance:" in val
    for img in re.findall(r'<img[^>]+src="([^"]+)"', val):
        assert (out / img).is_file(), img
    print(f"docs: {len(shown)} equations shown as cited, {len(refs)} references on the theory page")


def readme_minimal_input():
    text = (REPO / "README.md").read_text()
    part = text[text.index("A minimal input"):]
    return re.search(r"```\n(.*?)```", part, re.S).group(1)


def test_readme_minimal_input_prints_rho_cp_v(tmp_path):
    (tmp_path / "in.bar").write_text(gpdtest.plugin_header() + readme_minimal_input())
    res = gpdtest.run_lmp("in.bar", tmp_path, timeout=120)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    m = re.search(r"stress behind the front: ([0-9.]+) MPa; rho c_p v = ([0-9.]+) MPa", res.stdout)
    assert m, res.stdout[-2000:]
    got, want = float(m.group(1)), float(m.group(2))
    print(f"README bar: {got} MPa against rho c_p v = {want} MPa ({got / want - 1:+.2%})")
    cp = gpdtest.p_wave_speed(2650.0, 69e9, 0.26)
    assert abs(want - 2650.0 * cp * 1.0 / 1e6) < 0.01
    assert abs(got / want - 1.0) < 0.01


def test_example_outputs_go_to_ignored_run_folders():
    """The commands of the README write into examples/<case>/run/, which git ignores."""
    ignore = (REPO / ".gitignore").read_text().splitlines()
    assert "/examples/*/run/" in ignore
    flagship = (REPO / "tools" / "run_flagship.sh").read_text()
    assert '/run"' in flagship and "../$INPUT" in flagship
    for case in sorted(p.parent.name for p in (REPO / "examples").glob("*/in.*")):
        text = (REPO / "examples" / case / f"in.{case}").read_text()
        assert "thermo_modify" in text and "colname" in text, f"{case}: thermo columns not named"
        assert re.search(r'^print\s+"""', text, re.M), f"{case}: no thermo legend"


def test_readme_states_timings_with_the_machine():
    text = (REPO / "README.md").read_text()
    opening = text[:text.index("## What it is")]
    assert "tools/run_flagship.sh" in opening and "tools/run_tests.sh" in opening
    assert "2-core" in opening and "GPD_TIMEOUT_FACTOR" in opening
    assert not re.search(r"[A-Z]+_(FRESH|LATER)|\bFLAGSHIP\b|\bTESTS\b|\bDOCS\b", opening), "timing placeholder"


def test_scripts_run_examples_in_their_run_folders():
    """The benches and the incline sweep run the examples in examples/<case>/run/, not next to
    the committed reference logs."""
    for script in ["bench/strength/run.py", "bench/closed_flaw/run.py", "bench/fracture_energy/run.py",
                   "examples/incline/sweep.py"]:
        text = (REPO / script).read_text()
        assert '"run"' in text, f"{script} does not run in examples/<case>/run/"

