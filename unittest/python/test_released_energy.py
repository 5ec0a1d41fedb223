"""Energy released by broken bonds: fix gpd/damage output 5 closes the energy account.

Scene (plane strain, dx = 1 mm, h = 1.5 dx, granite, brittle law): a free plate of 40 x 12
particles with the stretching velocity field v_x = v (x - x_c) / (L / 2), v = 1 m/s, no
contact (``contact no``: the faces only open), 1000 steps of 50 ns.  The tension wave breaks
about a thousand bonds.  Nothing acts on the plate from outside and nothing else dissipates, so
pe + ke + E_released is conserved up to the error of velocity Verlet, where E_released
(theory eq. 24d) is the elastic energy each application of breaks took out of pe, measured
at the same positions.  Expectations: the account closes to 5 % of the released energy over
the whole run, while pe + ke alone loses half the initial kinetic energy (the check that the
test can fail); the released energy is positive; 1 and 2 ranks give the same value to
round-off (the particles whose energy a break changes include ghosts' partners).
"""

import numpy as np

import gpdtest

INPUT = """variable v index 1
variable dx index 1e-3
units si
dimension 2
boundary f f p
atom_style atomic
atom_modify map array
lattice sq ${dx}
region box block 0 40 0 12 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass * $(2650.0*v_dx*v_dx)
pair_style gpd/bond $(1.5*v_dx)
pair_coeff * * @ROCK@ granite
variable vx atom ${v}*(x-20*v_dx)/(20*v_dx)
velocity all set v_vx 0 NULL units box
fix nve all nve
fix dmg all gpd/damage contact no
timestep 5e-8
thermo_style custom step pe ke f_dmg[5] f_dmg[1] f_dmg[2]
thermo_modify format float %.17g
thermo 1
run 1000
"""


def run(tmp_path, nprocs):
    (tmp_path / "in.released").write_text(gpdtest.plugin_header() + INPUT.replace("@ROCK@", str(gpdtest.ROCK_FILE)))
    res = gpdtest.run_lmp("in.released", tmp_path, nprocs=nprocs, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    log = gpdtest.log_text(tmp_path / "log.lammps")
    return gpdtest.thermo_rows(log, 6)


def test_released_energy_closes_the_account(tmp_path):
    d = run(tmp_path, 1)
    pe, ke, released = d[:, 1], d[:, 2], d[:, 3]
    ke0 = ke[0]
    account = pe + ke + released
    drift = np.max(np.abs(account - account[0]))
    without = np.max(np.abs(pe + ke - (pe[0] + ke[0])))
    breaks = d[-1, 4] + d[-1, 5]
    print(f"{breaks:.0f} bonds broken; released {released[-1]:.5g} J ({released[-1] / ke0:.3f} ke0); "
          f"pe + ke + released drifts by {drift:.3g} J ({drift / released[-1]:.4f} of the released energy), "
          f"pe + ke alone by {without:.3g} J ({without / ke0:.3f} ke0)")
    assert breaks > 500
    assert released[-1] > 0.2 * ke0
    assert drift <= 0.05 * released[-1]
    assert without >= 10 * drift    # the released energy is what closes the account

    d2 = run(tmp_path, 2)
    np.testing.assert_allclose(d2[:, 3], released, rtol=1e-9, atol=1e-12 * released[-1])
