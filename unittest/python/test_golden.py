"""Golden results of whole runs (unittest/golden, see golden.py): a refactoring must reproduce
every per-atom and global quantity of every case on 1 and 2 ranks.

The tolerance is round-off (1e-10 of each column's largest magnitude): the references are
written by the same build on the same kind of machine, so an unchanged summation order gives
them bitwise (``python unittest/python/golden.py`` prints the differences).  A deliberate
change of the physics regenerates the references (``golden.py --write``) and says so.
"""

import pytest

import golden

TOLERANCE = 1e-10


@pytest.mark.parametrize("nprocs", golden.RANKS)
@pytest.mark.parametrize("case", golden.CASES)
def test_golden(case, nprocs, tmp_path):
    result = golden.run_case(case, nprocs, tmp_path)
    diff = golden.differences(golden.load_reference(case, nprocs), result)
    bad = {k: v for k, v in diff.items() if not v <= TOLERANCE}
    assert not bad, f"{case} on {nprocs} rank(s) differs from its golden result: {bad}"
