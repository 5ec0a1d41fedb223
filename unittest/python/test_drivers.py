"""The three ways of driving LAMMPS load the installed plugin with no ``plugin load``.

Scene: a 2D block of 10 x 8 particles of the shipped material ``granite`` named by
the bare file name ``rock.gpd`` (run in an empty directory with LAMMPS_POTENTIALS
unset, so the file must come from the installed package's potentials/ directory),
``run 0``.  For each driver
  * ``lmp -in in.x`` (subprocess),
  * ``mpirun -np 2 lmp -in in.x`` (subprocess; the log must show 2 ranks),
  * ``python -c "from lammps import lammps; lammps(...).file('in.x')"`` (a fresh
    interpreter, so nothing of the test process leaks into it; bare ``lammps()``,
    no MPI preloading by hand),
the run must succeed without any ERROR, the log must report the bonds created, and
their number must equal the count of lattice pairs closer than 2h computed here
with numpy (via compute gpd/atom nbond, summed).

These tests check the installed package: they are skipped when GPD_PLUGIN is set.
"""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import gpdtest

pytestmark = pytest.mark.skipif(
    gpdtest.GPD_PLUGIN is not None,
    reason="GPD_PLUGIN is set: driver tests check the installed package's auto-loading "
           "(no 'plugin load' line); unset GPD_PLUGIN to run them")

N = (10, 8)
DX = 1e-3


def expected_bonds():
    X = np.array([[i * DX, j * DX] for j in range(N[1]) for i in range(N[0])])
    return int(gpdtest.lattice_partners(X, DX, 2 * 1.5).sum()) // 2


def write_input(wd):
    text = gpdtest.block_input(2, N, "rock.gpd", material="granite", dx=DX, rho=2650.0)
    text += """compute nb all gpd/atom nbond
compute nbs all reduce sum c_nb
variable nb equal c_nbs/2
thermo_style custom step pe c_nbs
run 0
print "GPD_BONDS_TOTAL ${nb}"
"""
    assert "plugin" not in text
    (wd / "in.x").write_text(text)
    assert not (wd / "rock.gpd").exists()


def check_output(text, log):
    assert "ERROR" not in text and "ERROR" not in log, text[-2000:]
    nb = expected_bonds()
    assert f"pair gpd/bond: created {nb} virtual bonds" in log, log[-2000:]
    assert f"GPD_BONDS_TOTAL {nb}" in log


@pytest.mark.parametrize("nprocs", [1, 2])
def test_lmp_executable(tmp_path, nprocs):
    write_input(tmp_path)
    res = gpdtest.run_lmp("in.x", tmp_path, nprocs=nprocs)
    log = gpdtest.log_text(tmp_path / "log.lammps") if (tmp_path / "log.lammps").exists() else ""
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    check_output(res.stdout + res.stderr, log)
    if nprocs == 2:
        assert "2 by 1 by 1 MPI processor grid" in log


def test_python_module(tmp_path):
    write_input(tmp_path)
    script = textwrap.dedent("""
        from lammps import lammps
        lmp = lammps(cmdargs=["-log", "log.lammps", "-screen", "none"])
        lmp.file("in.x")
        print("BONDS", lmp.extract_variable("nb"))
        lmp.close()
        """)
    res = subprocess.run([sys.executable, "-c", script], cwd=str(tmp_path), capture_output=True,
                         text=True, env=gpdtest.subprocess_env(), timeout=gpdtest.scaled_timeout(120))
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    log = gpdtest.log_text(tmp_path / "log.lammps")
    check_output(res.stdout + res.stderr, log)
    assert f"BONDS {float(expected_bonds())}" in res.stdout
