"""1 MPI rank vs 2 ranks: the same trajectory.

Scenes (subprocess runs of the same input with ``lmp -in`` and ``mpirun -np 2 lmp -in``):
* 2D: a strip of 30 x 10 particles, periodic in x (the body is continuous across the
  periodic boundary), shrink-wrapped in y, dx = 1 mm, h = 1.5 dx.  Initial velocity:
  a uniform drift of 100 m/s along x (atoms cross the periodic boundary and migrate
  between the two ranks, whose sub-domains split x) plus a vibration
  v_y = 0.5 sin(2 pi x / Lx) m/s.  300 steps of fix nve at 0.8 times the stable step of doc/theory.rst eq. 15.
* 2D again with ``viscosity 1.0 hourglass 2`` (ghost velocities).
* 3D: a 10 x 6 x 6 bar, periodic in x, same kind of motion (plus v_z), 300 steps.
* 2D again with a closed frictional flaw in the first rank's half only, 600 steps: its
  particles carry their face normals to the second rank, which had none (the bond store
  makes a per-bond column's storage on a rank at its first write or arrival).

The atoms are read from a data file with IDs in lattice order: create_atoms numbers
atoms per rank, which would change the partner order of the bond sums.

Atoms are re-sorted in memory at every reneighboring (atom_modify sort 10), so the
bond store is copied around locally as well as migrated.

The final unwrapped positions (xu yu zu) and velocities are written with write_dump,
sorted by ID with format %.17g, and compared.  The scale for positions is the largest
elastic displacement |x - X0 - v_drift t| of the serial run (the deformation the
solver computes; relative to the box size the test would be ~1e3 times laxer), for
velocities the largest |v - v_drift|.  Target: 1e-10 relative.  Bonds are summed in
partner-ID order on any number of ranks, so the expected difference is round-off or
exactly zero.
"""

import re

import numpy as np

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
DRIFT = 100.0
TOL = 1e-10


def scene_input(dim, n, nsteps, material_file, data_file, pair_options="", fixes=""):
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain")
    hg = float(re.search(r"hourglass (\S+)", pair_options).group(1)) if "hourglass" in pair_options else 1.0
    dt = 0.8 * gpdtest.stable_dt(1.5 * DX, cp, hg)      # below the stable step (eq. 15)
    lx = n[0] * DX
    text = gpdtest.plugin_header()
    text += gpdtest.block_input(dim, n, material_file, dx=DX, rho=RHO,
                                periodic=(True, False, False), data_file=data_file,
                                pair_options=pair_options)
    if "viscosity" in pair_options:
        text += "comm_modify vel yes\n"
    text += f"""
timestep {dt!r}
atom_modify sort 10 0.0
variable vy atom 0.5*sin(2.0*PI*x/{lx!r})
variable vz atom 0.3*cos(2.0*PI*x/{lx!r})
velocity all set {DRIFT} v_vy {'v_vz' if dim == 3 else 'NULL'} units box
{fixes}fix nve all nve
thermo 50
run 0
write_dump all custom start.dump id xu yu zu vx vy vz modify sort id format float %.17g
run {nsteps}
write_dump all custom end.dump id xu yu zu vx vy vz modify sort id format float %.17g
"""
    return text, dt


def run_both(tmp_path, testrock, dim, n, nsteps, pair_options="", fixes="", logs=None):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    data = gpdtest.write_block_data(tmp_path / "block.data", dim, n, DX, (True, False, False))
    text, dt = scene_input(dim, n, nsteps, mat, data, pair_options, fixes)
    out = {}
    for np_, (wd, res, log) in gpdtest.run_on_ranks(tmp_path, text).items():
        assert "ERROR" not in res.stdout + log
        if np_ == 2:
            assert "2 by 1 by 1 MPI processor grid" in log, \
                "the 2-rank run did not use two sub-domains along x"
        assert "virtual bonds" in log
        out[np_] = (gpdtest.read_dump(wd / "start.dump"), gpdtest.read_dump(wd / "end.dump"))
        if logs is not None:
            logs[np_] = log
    (s1, e1), (s2, e2) = out[1], out[2]
    assert np.array_equal(s1[:, 0], e1[:, 0]) and np.array_equal(e1[:, 0], e2[:, 0])
    assert np.array_equal(s1, s2)        # same IDs at the same places
    assert len(e1) == np.prod(n)
    t = nsteps * dt
    u = e1[:, 1:4] - s1[:, 1:4]
    u[:, 0] -= DRIFT * t
    vel = e1[:, 4:7].copy()
    vel[:, 0] -= DRIFT
    # the run really moved the atoms across the periodic boundary and deformed the body
    assert DRIFT * t > DX      # every sub-domain boundary is crossed by a full layer
    assert np.sum(e1[:, 1] > n[0] * DX) >= np.prod(n) // n[0]   # a layer crossed x = Lx
    assert np.max(np.abs(u)) > 1e-8                            # and the body deformed
    dx_rel = np.max(np.abs(e1[:, 1:4] - e2[:, 1:4])) / np.max(np.abs(u))
    dv_rel = np.max(np.abs(e1[:, 4:7] - e2[:, 4:7])) / np.max(np.abs(vel))
    return dx_rel, dv_rel


def test_mpi_2d(tmp_path, testrock):
    dx_rel, dv_rel = run_both(tmp_path, testrock, 2, (30, 10), 300)
    print(f"2D 1 vs 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < TOL and dv_rel < TOL


def test_mpi_3d(tmp_path, testrock):
    dx_rel, dv_rel = run_both(tmp_path, testrock, 3, (10, 6, 6), 300)
    print(f"3D 1 vs 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < TOL and dv_rel < TOL


def test_mpi_2d_viscosity(tmp_path, testrock):
    """Same 2D scene with artificial viscosity (needs ghost velocities, comm_modify vel
    yes): the velocities of ghost partners must be exchanged correctly."""
    dx_rel, dv_rel = run_both(tmp_path, testrock, 2, (30, 10), 300, "viscosity 1.0 hourglass 2")
    print(f"2D viscosity 1 vs 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < TOL and dv_rel < TOL


def test_mpi_2d_flaw_faces_reach_a_rank_without_any(tmp_path, testrock):
    """A closed flaw with Coulomb friction on its faces in the left sub-domain only (every bond
    it cuts has both ends below x = 14 dx; the ranks split x at 15 dx): no face normal exists
    on the second rank, whose bond store has then made no storage for them (per-bond columns
    are made at their first write).  The drift carries the flaw's particles across to it
    within the run; they must bring their face normals (600 steps, 1 vs 2 ranks; with the
    normals lost on arrival the faces touch along the line of centres instead and the runs
    differ)."""
    fixes = ("fix dmg all gpd/damage flaw 5.25e-3 3.1e-3 11.0e-3 6.9e-3\n"
             "fix fric all gpd/friction mu_k 0.5 mu_s 0.6\n"
             "thermo_style custom step pe ke f_dmg[1] f_dmg[2] f_dmg[3] f_fric[1]\n")
    logs = {}
    dx_rel, dv_rel = run_both(tmp_path, testrock, 2, (30, 10), 600, fixes=fixes, logs=logs)
    print(f"2D flaw faces 1 vs 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    rows = [line.split() for line in logs[1][logs[1].rfind("Step"):].splitlines()[1:] if re.match(r"\s*\d+\s", line)]
    tension, shear, flaw, work = (float(w) for w in rows[-1][3:7])
    assert flaw > 0 and tension == 0 and shear == 0    # the flaw's pairs and no other broken bond
    assert work > 0.0                                   # its faces slid with friction
    assert dx_rel < TOL and dv_rel < TOL
