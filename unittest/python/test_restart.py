"""Restart: continuing after write_restart == read_restart and continuing.

The non-default pair settings (kernel, plane mode, hourglass, viscosity, safety) of
one 2D case must come back from the restart file too.

Scenes: the 2D strip of test_mpi (30 x 10 particles, periodic in x, drift 100 m/s
along x plus a transverse vibration, so atoms and their bonds cross the periodic
boundary and reneighboring happens; atoms are re-sorted in memory at every
reneighboring, atom_modify sort 10) and a 3D 10 x 6 x 6 bar of the same kind.
Run A: ``run N`` (bonds created at step 0), ``write_restart``, ``run M``.
Run B, a fresh LAMMPS instance: ``read_restart`` (pair style, materials, the bond
store fix GPD_BONDS with every particle's bonds and reference vectors all come from
the file: no pair_style/pair_coeff line), ``fix nve``, ``run M``.

Expectation: the same unwrapped positions and velocities at step N + M, relative
1e-10 (positions relative to the largest elastic displacement |x - X0 - v_drift t|,
velocities to the largest |v - v_drift|), i.e. nothing about the bonds is lost or
reordered by the restart; the restart stores binary doubles, so the expected
difference is zero.  Also run B must see the bonds at the restart (no bonds are
created anew: the log has no 'created ... virtual bonds' line).
"""

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
DRIFT = 100.0
N_STEPS, M_STEPS = 150, 150


def state(lmp, dim):
    out = gpdtest.compute_array(lmp, "uw", 3)[:, :dim]
    return out, gpdtest.atom_array(lmp, "v", dim)


@pytest.mark.parametrize("dim,n,options", [
    (2, (30, 10), ""),
    (2, (30, 10), "kernel wendland plane stress hourglass 2.5 viscosity 0.5 safety 0.5"),
    (3, (10, 6, 6), "")])
def test_restart_continuation(make_lmp, testrock, tmp_path, dim, n, options):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain")
    hg = 2.5 if "hourglass 2.5" in options else 1.0
    dt = 0.8 * gpdtest.stable_dt(1.5 * DX, cp, hg)
    lx = n[0] * DX
    restart = tmp_path / "state.restart"

    a = make_lmp()
    if "viscosity" in options:
        a.command("comm_modify vel yes")
    a.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO,
                                          periodic=(True, False, False), pair_options=options))
    a.commands_string(f"""
timestep {dt!r}
atom_modify sort 10 0.0
variable vy atom 0.5*sin(2.0*PI*x/{lx!r})
variable vz atom 0.3*cos(2.0*PI*x/{lx!r})
velocity all set {DRIFT} v_vy {'v_vz' if dim == 3 else 'NULL'} units box
fix nve all nve
compute uw all property/atom xu yu zu
run 0
""")
    x0, _ = state(a, dim)
    a.command(f"run {N_STEPS}")
    a.command(f"write_restart {restart}")
    a.command(f"run {M_STEPS}")
    xa, va = state(a, dim)

    log_b = tmp_path / "b.log"
    b = make_lmp(log=log_b)
    b.command(f"read_restart {restart}")
    if "viscosity" in options:
        b.command("comm_modify vel yes")
    b.command("fix nve all nve")
    b.command("compute uw all property/atom xu yu zu")
    b.command(f"run {M_STEPS}")
    xb, vb = state(b, dim)
    assert b.get_thermo("step") == a.get_thermo("step") == N_STEPS + M_STEPS
    log_text = gpdtest.log_text(log_b)
    assert "virtual bonds" not in log_text   # bonds came from the file
    if "wendland" in options:
        assert "kernel wendland" in log_text and "(safety 0.5)" in log_text

    t = (N_STEPS + M_STEPS) * dt
    u = xa - x0
    u[:, 0] -= DRIFT * t
    vel = va.copy()
    vel[:, 0] -= DRIFT
    assert np.sum(xa[:, 0] > lx) >= len(xa) // n[0]   # a layer crossed x = Lx
    assert np.max(np.abs(u)) > 1e-8
    dx_rel = np.max(np.abs(xa - xb)) / np.max(np.abs(u))
    dv_rel = np.max(np.abs(va - vb)) / np.max(np.abs(vel))
    print(f"{dim}D restart: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < 1e-10 and dv_rel < 1e-10


def test_restart_written_on_1_rank_read_on_2(tmp_path, testrock):
    """The serial restart, read by 2 ranks (atoms and their bonds distributed anew),
    continues like the serial run: same final state to 1e-10 (same scales as above)."""
    dim, n = 2, (30, 10)
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    data = gpdtest.write_block_data(tmp_path / "block.data", dim, n, DX, (True, False, False))
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain")
    dt = 0.8 * gpdtest.stable_dt(1.5 * DX, cp)
    lx = n[0] * DX
    dump = "write_dump all custom {} id xu yu vx vy modify sort id format float %.17g"
    a_in = gpdtest.plugin_header() + gpdtest.block_input(
        dim, n, mat, dx=DX, rho=RHO, periodic=(True, False, False), data_file=data) + f"""
timestep {dt!r}
atom_modify sort 10 0.0
variable vy atom 0.5*sin(2.0*PI*x/{lx!r})
velocity all set {DRIFT} v_vy NULL units box
fix nve all nve
run 0
{dump.format('start.dump')}
run {N_STEPS}
write_restart state.restart
run {M_STEPS}
{dump.format('a.dump')}
"""
    b_in = gpdtest.plugin_header() + f"""read_restart state.restart
fix nve all nve
run {M_STEPS}
{dump.format('b.dump')}
"""
    (tmp_path / "a.in").write_text(a_in)
    (tmp_path / "b.in").write_text(b_in)
    ra = gpdtest.run_lmp("a.in", tmp_path, nprocs=1)
    assert ra.returncode == 0, ra.stdout[-2000:] + ra.stderr[-2000:]
    rb = gpdtest.run_lmp("b.in", tmp_path, nprocs=2)
    assert rb.returncode == 0, rb.stdout[-2000:] + rb.stderr[-2000:]
    logb = gpdtest.log_text(tmp_path / "log.lammps")
    assert "2 by 1 by 1 MPI processor grid" in logb
    assert "virtual bonds" not in logb

    s = gpdtest.read_dump(tmp_path / "start.dump")
    ea = gpdtest.read_dump(tmp_path / "a.dump")
    eb = gpdtest.read_dump(tmp_path / "b.dump")
    assert np.array_equal(ea[:, 0], eb[:, 0]) and len(ea) == np.prod(n)
    t = (N_STEPS + M_STEPS) * dt
    u = ea[:, 1:3] - s[:, 1:3]
    u[:, 0] -= DRIFT * t
    vel = ea[:, 3:5].copy()
    vel[:, 0] -= DRIFT
    dx_rel = np.max(np.abs(ea[:, 1:3] - eb[:, 1:3])) / np.max(np.abs(u))
    dv_rel = np.max(np.abs(ea[:, 3:5] - eb[:, 3:5])) / np.max(np.abs(vel))
    print(f"restart 1 -> 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < 1e-10 and dv_rel < 1e-10


@pytest.mark.parametrize("law", ["svk", "neohookean"])
def test_elastic_law_is_restored(make_lmp, testrock, tmp_path, law):
    """The pair's law keyword goes into the restart file: after read_restart (no pair_style
    line) the setup reports the same law and the stress is that law's."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(2, (6, 6), mat, dx=DX, rho=RHO, pair_options=f"law {law}"))
    lmp.commands_string(f"timestep 1e-9\nrun 0\nwrite_restart {tmp_path / 'law.restart'}\n")
    log = tmp_path / "log.read"
    other = make_lmp(log=log)
    other.commands_string(gpdtest.plugin_header() + f"read_restart {tmp_path / 'law.restart'}\n"
                          "compute s all gpd/atom sxx\nrun 0\n")
    other.numpy.extract_atom("x")[:other.extract_global("nlocal"), 0] *= 0.7    # F = diag(0.7, 1)
    other.command("run 0")
    assert f"kernel cubic, law {law}," in gpdtest.log_text(log)
    sxx = gpdtest.compute_array(other, "s", 1)
    lam, mu = gpdtest.lame(E_MOD, NU)
    a = 0.7
    ref = (mu * (a - 1 / a) + lam * np.log(a) / a if law == "neohookean"
           else a * (lam + 2 * mu) * 0.5 * (a * a - 1))
    assert np.allclose(sxx, ref, rtol=1e-9), (sxx[:3], ref)
