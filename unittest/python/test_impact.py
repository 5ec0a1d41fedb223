"""Contacts create no energy: a bonded granite disc striking a bonded granite plate.

Scene (plane strain, dx = 1 mm, h = 1.5 dx): a disc of radius 5 mm (type 1) falls on a free
plate 30 x 6 mm (type 2, not bonded to the disc) at 50, 500 and 2000 m/s, with fix
gpd/damage (granite, brittle) on both and fix gpd/friction mu_k 0.5 on the crack faces and
between the two bodies (surface normals).  Time step dtf x 0.3 x 1.5 dx / 6000 m/s, below
the stable step for dtf < 0.94.  Thermo output at every step.

Expectations (DESIGN: contacts are ideal plastic, they only dissipate):
- the energy account pe + ke - W_c + E_rel (W_c: the work of the contact forces on the
  particles, fix gpd/friction output 4, eq. 27b; E_rel: the energy released by broken bonds,
  fix gpd/damage output 5, eq. 24d) never rises by more than 1 % of the initial kinetic
  energy over any 10 steps: the tallies are right and the integration holds;
- the contact work W_c itself never rises by more than 1 % of it over any 10 steps: the
  contacts add no energy (before the bounds of eqs. 25a on broken bonds along their line of
  centres and 30d on face pairs, 25 Dec, up to 2.85 % in the sweep of bench/impact_energy);
- the total momentum is unchanged (every contact force acts on both particles);
- breaks release elastic energy: the energy that the breaks of one step put into the particles
  (a fall of E_rel) is never more than 1 % of ke0 (a free fragment that regained a stress from
  partners that had moved freely put 6.2 % in at dt factor 0.8; decisions, "A free fragment
  stays one"); known miss at 50 m/s, dt factor 0.8 (a strict xfail, SPIKE_MISSES).
(The test sampled every tenth step before and saw none of the misses.)
"""

import numpy as np
import pytest

import gpdtest

INPUT = """variable v index 50
variable dx index 1e-3
units si
dimension 2
boundary m m p
atom_style atomic
atom_modify map array
lattice sq ${dx}
region box block -20 20 -8 20 -0.5 0.5
create_box 2 box
region plate block -15 15 -6 -0.5 -0.5 0.5
region disc cylinder z 0 6 5 INF INF
create_atoms 2 region plate
create_atoms 1 region disc
mass * $(2650.0*v_dx*v_dx)
pair_style gpd/bond $(1.5*v_dx)
pair_coeff * * @ROCK@ granite granite
pair_coeff 1 2 none
group disc type 1
group plate type 2
velocity disc set 0 -${v} NULL units box
fix nve all nve
fix dmg all gpd/damage
fix fric all gpd/friction mu_k 0.5 bodies 1 2
variable dt equal ${dtf}*0.3*1.5*v_dx/6000
timestep ${dt}
variable E equal pe+ke-f_fric[4]+f_dmg[5]
variable py equal mass(all)*vcm(all,y)
thermo_style custom step pe ke f_fric[4] v_E v_py f_dmg[5] f_dmg[1] f_dmg[2]
thermo_modify format float %.17g
thermo 1
run ${steps}
"""


def energy_rows(log):
    return gpdtest.thermo_rows(log, 9)


# (50, 0.55): two fragments' broken bonds, still compressed when both sides lost their stress,
# threw the particles apart while their recovery was not bounded (2.85 % of ke0; 0.04 % now)
CASES = [(50, 0.45), (50, 0.51), (50, 0.55), (50, 0.68), (50, 0.8), (50, 0.85), (500, 0.85), (2000, 0.85)]
# known misses of test_breaks_put_no_energy_in (strict: a fix must remove them from here)
SPIKE_MISSES = {(50, 0.8): "2.97 %"}
_runs = {}


def impact(tmp_path_factory, v, dtf):
    """Thermo rows of one impact, run once per (v, dtf) for both tests."""
    if (v, dtf) not in _runs:
        path = tmp_path_factory.mktemp(f"impact_{v}_{dtf}")
        (path / "in.impact").write_text(gpdtest.plugin_header() + INPUT.replace("@ROCK@", str(gpdtest.ROCK_FILE)))
        res = gpdtest.run_lmp("in.impact", path, timeout=600,
                              variables={"v": v, "dtf": dtf, "steps": int(1800 * 0.85 / dtf)})
        assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
        _runs[(v, dtf)] = energy_rows(gpdtest.log_text(path / "log.lammps"))
    return _runs[(v, dtf)]


def largest_rise(y, ke0):
    return np.max(y[10:] - y[:-10]) / ke0


def break_spike(d):
    """The largest energy the breaks of one step put into the particles (a fall of E_rel), / ke0."""
    return max(0.0, -float(np.min(np.diff(d[:, 6])))) / d[0, 2]


@pytest.mark.parametrize("v,dtf", CASES)
def test_energy_account_closes(tmp_path_factory, v, dtf):
    d = impact(tmp_path_factory, v, dtf)
    ke0, contact_work, energy, py = d[0, 2], d[:, 3], d[:, 4], d[:, 5]
    breaks = d[-1, 7] + d[-1, 8]
    print(f"v {v} m/s, dtf {dtf}: over any 10 steps the account rises at most "
          f"{100 * largest_rise(energy, ke0):.3f} % of ke0; contact work {contact_work[-1] / ke0:.3f} ke0, "
          f"released {d[-1, 6] / ke0:.3f} ke0; {breaks:.0f} bonds broken; momentum change "
          f"{np.max(np.abs(py - py[0])) / abs(py[0]):.1e}")
    assert breaks > 100                      # the disc fractures: the test is about cracks too
    assert np.max(np.abs(py - py[0])) <= 1e-12 * abs(py[0])
    assert largest_rise(energy, ke0) <= 0.01


@pytest.mark.parametrize("v,dtf", CASES)
def test_contacts_add_no_energy(tmp_path_factory, v, dtf):
    d = impact(tmp_path_factory, v, dtf)
    ke0, contact_work = d[0, 2], d[:, 3]
    print(f"v {v} m/s, dtf {dtf}: over any 10 steps the contact work rises at most "
          f"{100 * largest_rise(contact_work, ke0):.3f} % of ke0; in all {contact_work[-1] / ke0:.3f} ke0")
    assert contact_work[-1] < 0.0            # over the impact the contacts take energy out
    assert largest_rise(contact_work, ke0) <= 0.01


@pytest.mark.parametrize("v,dtf", [
    pytest.param(v, dtf, marks=pytest.mark.xfail(
        strict=True, reason=f"known miss ({SPIKE_MISSES[(v, dtf)]} of ke0): a disc particle left with 5 of its 24 "
                            "bonds, whose strain estimate the break moved by 9.8 times its strain (0.016 J to 8 J at "
                            "once; decisions, 'Face contacts that do no positive work on their particles')"))
    if (v, dtf) in SPIKE_MISSES else (v, dtf)
    for v, dtf in CASES])
def test_breaks_put_no_energy_in(tmp_path_factory, v, dtf):
    spike = break_spike(impact(tmp_path_factory, v, dtf))
    print(f"v {v} m/s, dtf {dtf}: breaks put at most {100 * spike:.3f} % of ke0 into the particles in one step")
    assert spike <= 0.01
