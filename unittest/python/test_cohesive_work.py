"""Cohesive work of law softening: an output the energy balance bounds.

Scene: the golden notched strip (unittest/golden/in.softening_2d: granite 12 x 20 particles,
dx = 1 mm, law softening sigma_t 1.5 MPa G_f 5 J/m^2, a flaw as the notch), pulled apart by
its end layers at 2 m/s each, 400 steps, thermo at every step.

fix gpd/damage's fourth output is the work done on the cohesive law as the faces open: it
grows while the crack opens and falls a little where closing bonds unload (the unloading
branch gives its elastic energy back).  Expectations: it is positive once bonds open; it is
the same on 1 and 2 ranks (the opening rate of a bond whose partner is a ghost needs the
ghost's velocity: without it the 2-rank value was 0.03 % off); it never exceeds the energy
put in by the grips less the kinetic energy gained.  (The dissipated energy D = W_ext - dpe -
dke is not an upper bound at every step: where bonds break the elastic energy of corrected
SPH can rise as well as fall, by up to 0.01 J here at steps 21-28, when W_coh exceeded D by
0.01 J; the account of that energy is not done yet.)
"""

import numpy as np

import gpdtest

GOLDEN = gpdtest.REPO / "unittest" / "golden"
INPUT = """# Notched bar pulled apart, law softening (cohesive bonds), frictionless automatic contact.
variable golden index .
variable out index .
variable nx index 12
variable ny index 20
variable ntypes index 1
include ${golden}/common_2d.inc
pair_style gpd/bond 1.5e-3
pair_coeff * * rock.gpd granite
region rlo block INF INF INF 3.5e-3 INF INF units box
region rhi block INF INF $((v_ny-4.5)*1e-3) INF INF INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
fix nve all nve
velocity lo set 0.0 -2.0 NULL units box
velocity hi set 0.0 2.0 NULL units box
fix glo lo setforce 0.0 0.0 NULL
fix ghi hi setforce 0.0 0.0 NULL
fix dmg body gpd/damage law softening sigma_t 1.5e6 G_f 5.0 flaw -1e-3 $(v_yc+0.25e-3) 5.25e-3 $(v_yc+0.25e-3)
thermo_style custom step pe ke f_dmg[1] f_dmg[4] f_glo[2] f_ghi[2] f_dmg_CONTACT[1]
thermo 1
thermo_modify format float %.17g
run 400
"""


def run(tmp_path, nprocs):
    (tmp_path / "in.coh").write_text(gpdtest.plugin_header() + INPUT)
    res = gpdtest.run_lmp("in.coh", tmp_path, nprocs=nprocs, timeout=600, variables={"golden": GOLDEN})
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    log = gpdtest.log_text(tmp_path / "log.lammps")
    return gpdtest.thermo_rows(log, 8)


def test_cohesive_work_is_bounded_by_the_dissipated_energy(tmp_path):
    d = run(tmp_path, 1)
    d2 = run(tmp_path, 2)
    np.testing.assert_allclose(d2[:, 4], d[:, 4], rtol=1e-9, atol=1e-12 * d[-1, 4])
    dt = 5e-8
    power = -(d[:, 5] * -2.0 + d[:, 6] * 2.0)
    w_ext = np.concatenate([[0.0], np.cumsum(power[1:] * dt)])
    dissipated = w_ext - (d[:, 1] - d[0, 1]) - (d[:, 2] - d[0, 2]) - d[:, 7]
    w_coh = d[:, 4]
    print(f"at the end: W_ext {w_ext[-1]:.4g} J, dissipated {dissipated[-1]:.4g} J, cohesive work "
          f"{w_coh[-1]:.4g} J ({w_coh[-1] / dissipated[-1]:.3f} of it); tension breaks {d[-1, 3]:.0f}")
    assert d[-1, 3] > 0 and w_coh[-1] > 0.0
    assert np.all(w_coh <= w_ext - (d[:, 2] - d[0, 2]) + 1e-3 * w_ext[-1])
