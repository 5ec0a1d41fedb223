"""Crack and flaw faces as a Coulomb interface (fix gpd/friction, theory §4.4), and the flaw
geometry of fix gpd/damage, on small scenes (a few seconds each); the sweeps are
bench/joint_slip/run.py and bench/direct_shear/run.py (doc/validation.rst).

* A plane-strain specimen cut through by a closed joint under a confinement of 20 MPa slides
  at the single-plane-of-weakness condition (Jaeger) with friction, and at once without.
* Direct shear of a block cut by a plane at 30 deg to its lattice carries tau = mu sigma_n and
  dissipates mu sigma_n per unit area and slip; the frictional work of a face sliding at
  0, 30 and 45 deg to the lattice under a known load is mu N s.
* A joint normal to the load transmits it without opening.
* Flaws: a particle on a flaw keeps its bonds on the side of the flaw's normal; end points too
  far away are refused; a flaw that cuts nothing is warned about.
"""

import math

import numpy as np
import pytest

import gpdtest

REPO = gpdtest.REPO
JOINT = REPO / "bench" / "joint_slip" / "in.joint_slip"
SHEAR = REPO / "bench" / "direct_shear" / "in.direct_shear"
FLAG = REPO / "examples" / "frictional_flaw" / "in.frictional_flaw"


def jaeger(s3, mu, beta_deg):
    b = math.radians(beta_deg)
    return s3 + 2.0 * mu * s3 / ((1.0 - mu / math.tan(b)) * math.sin(2.0 * b))


def run(tmp_path, inp, tag, **var):
    res = gpdtest.run_lmp(inp, tmp_path, variables=dict(tag=tag, **var), timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    return np.loadtxt(tmp_path / f"{tag}.txt")


@pytest.mark.parametrize("mu", [0.0, 0.5])
def test_confined_joint_slides_at_the_single_plane_of_weakness_condition(tmp_path, mu):
    """beta = 60 deg (joint normal to the loading axis), sigma_3 = 20 MPa, dx 1 mm, strain rate
    20/s: the axial stress while the joint slides (mean over the last third of the run) against
    Jaeger's sigma_1 = sigma_3 + 2 mu sigma_3 / ((1 - mu cot beta) sin 2 beta): sigma_1 within
    10 % with mu = 0.5 (the issue's target; sigma_1 - sigma_3 is printed too), and
    (sigma_1 - sigma_3) / sigma_3 <= 0.1 with mu = 0."""
    h = run(tmp_path, JOINT, "joint", beta=60.0, mu=mu, strain_end=0.0025)
    s = h[:, 2]
    sliding = s[2 * len(s) // 3:].mean()
    s3 = 20e6
    theory = jaeger(s3, mu, 60.0)
    print(f"joint mu {mu}: sliding at {sliding / 1e6:.2f} MPa, Jaeger {theory / 1e6:.2f} MPa: sigma_1 ratio "
          f"{sliding / theory:.3f}, (s1-s3) ratio {(sliding - s3) / (theory - s3) if mu > 0 else float('nan'):.3f}, "
          f"(s1-s3)/s3 {(sliding - s3) / s3:.3f}")
    if mu > 0:
        assert abs(sliding / theory - 1.0) < 0.10
    else:
        assert abs((sliding - s3) / s3) <= 0.10


def test_steep_joint_slides_with_its_sliver_tips(tmp_path):
    """beta = 80 deg, mu = 0.5, the bench's 20 x 122 mm specimen (the joint leaves through the
    sides): the sliver between the joint and a side is one particle wide over 5 mm at each end.
    Those particles are thin (bars, theory eqs. 6a-6c): before they were free fragments that the
    friction dragged with the other block, the joint's ends carried a traction ratio of 0.21
    and the joint slid at 0.899 of Jaeger's sigma_1.  sigma_1 (mean over the last third of the
    run) within 10 % of Jaeger."""
    h = run(tmp_path, JOINT, "steep", beta=80.0, mu=0.5, height=0.122, strain_end=0.0021665,
            joff=0.00025)
    s = h[:, 2]
    sliding = s[2 * len(s) // 3:].mean()
    theory = jaeger(20e6, 0.5, 80.0)
    print(f"joint at 80 deg, mu 0.5: sliding at {sliding / 1e6:.2f} MPa, Jaeger {theory / 1e6:.2f} MPa: "
          f"sigma_1 ratio {sliding / theory:.3f}")
    assert abs(sliding / theory - 1.0) < 0.10


def test_direct_shear_carries_mu_sigma_n_at_an_angle_to_the_lattice(tmp_path):
    """theta = 30 deg between the lattice and the plane, mu = 0.5, sigma_n = 10 MPa raised over
    3000 steps: tau / sigma_n over the steady slide (slip >= 0.3 of the total) within 3 % of mu,
    and the frictional work over that part within 2 % of mu integral(sigma_n L ds)."""
    h = run(tmp_path, SHEAR, "shear", theta=30.0, mu=0.5, vs=1.0, slide=4e-4, shift=0.25, ramp=3000,
            settle=6000)
    slip, sn, tau, work = h[:, 1], h[:, 2], h[:, 3], h[:, 4]
    steady = slip >= 0.3 * slip[-1]
    ratio = -tau[steady].mean() / sn[steady].mean()
    L = 0.03
    integral = np.trapezoid(sn[steady] * L, slip[steady])
    w = (work[steady][-1] - work[steady][0]) / (0.5 * integral)
    print(f"direct shear 30 deg: tau/sigma_n = {ratio:.4f} (mu 0.5), work ratio {w:.4f}")
    assert abs(ratio / 0.5 - 1.0) < 0.03
    assert abs(w - 1.0) < 0.02


@pytest.mark.parametrize("theta", [0.0, 30.0, 45.0])
def test_sliding_face_dissipates_mu_n_per_unit_slip(tmp_path, theta):
    """The frictional work of fix gpd/friction against an independent expectation: a 16 x 12 mm
    block cut by a plane at theta to its lattice, the upper half pressed by a known load
    N = sigma_n L (10 MPa x 16 mm) and driven at 0.5 m/s; over the steady slide the work is
    mu N s, s the displacement of the driven grip (on average the slip of the plane: the elastic
    shear of the halves is constant while tau is), within 0.5 %.  The tally of earlier versions
    took each pair's slide from its own balance of two forces and found 0.978-0.984 here; the
    work while the load is raised (no shear) is below 1e-4 of it."""
    h = run(tmp_path, SHEAR, "slide", theta=theta, mu=0.5, vs=0.5, slide=2e-4, shift=0.25, ramp=3000,
            settle=6000, L=0.016, Hh=0.006, grip=3)
    slip, tau, work = h[:, 1], -h[:, 3], h[:, 4]
    steady = slip >= 0.3 * slip[-1]
    i0 = int(np.argmax(steady))
    n_load = 10e6 * 0.016
    ratio = (work[-1] - work[i0]) / (0.5 * n_load * (slip[-1] - slip[i0]))
    print(f"sliding face, theta {theta:g}: W / (mu N s) = {ratio:.5f}, tau/sigma_n "
          f"{tau[steady].mean() / 10e6:.5f}, work before shearing {work[0]:.2e} J")
    assert abs(ratio - 1.0) < 0.005
    assert abs(work[0]) < 1e-4 * work[-1]


def test_joint_normal_to_the_load_transmits_it_without_opening(tmp_path):
    """A closed frictionless joint right across a plane-strain bar, normal to the axis of
    compression (the flagship input with beta 90 and a joint longer than the bar, dx 1 mm,
    law softening): the two rows beside the joint move towards each other as the bulk strains
    (with the plain reduced mass in the contact the joint opened by 2 um), and no bond breaks."""
    h = run(tmp_path, FLAG, "j90", beta=90.0, mu=0.0, length=0.03, dx=1e-3, strain_end=6e-4, dumpevery=1000,
            drop=0.0)
    assert h[-1, 3] + h[-1, 4] == 0, "no bond breaks below 0.3 sigma_c"
    from lammps_gpd.dump import read_dump
    snaps = read_dump(tmp_path / "j90.dump")
    c0, c1 = snaps[0][2], snaps[-1][2]
    y0 = c0["y"] * 1e3
    below, above = np.abs(y0 - 19.0) < 0.3, np.abs(y0 - 20.0) < 0.3
    closing = (c1["y"][above].mean() - c1["y"][below].mean()) - (c0["y"][above].mean() - c0["y"][below].mean())
    affine = -6e-4 * 1e-3    # the bulk strain over the 1 mm between the rows
    print(f"joint normal to the load: the rows beside it approach by {-closing * 1e6:.3f} um "
          f"(bulk strain over 1 mm: {-affine * 1e6:.3f} um)")
    assert closing < 0.0
    assert closing < 0.3 * affine


@pytest.mark.parametrize("platen", ["bonded", "frictional"])
def test_flagship_stress_is_the_load_the_specimen_carries(tmp_path, platen):
    """The flagship input (dx 1 mm, elastic range, strain 4e-4 at 20 /s) with its bonded
    loading layers and with frictional platens (``-var platen frictional``, the stress from
    the platens' contact reactions): the reported axial stress is the force every full-width
    row of the specimen carries, the mean of -sigma_yy (compute gpd/atom) over a row, in the
    rows 4-8 mm inside either end of the specimen, away from the flaw and from the rows next to
    the platens (equilibrium of the quasi-static specimen; measured: within 0.4 % bonded,
    1.4 % frictional, against 2 % allowed for the dynamics of the loading at 20 /s)."""
    h = run(tmp_path, FLAG, "load", dx=1e-3, strain_end=4e-4, drop=0.0, dumpevery=660, platen=platen)
    from lammps_gpd.dump import read_dump
    snaps = read_dump(tmp_path / "load.dump")
    step, _, cols = snaps[-1]
    y0 = snaps[0][2]["y"] * 1e3
    reported = h[h[:, 0] == step][0, 2] / 1e6
    rows = [-cols["syy_MPa"][np.abs(y0 - y) < 0.1].mean() for y in (8, 9, 10, 11, 12, 27, 28, 29, 30, 31)]
    print(f"{platen}: reported {reported:.3f} MPa at step {step}; row means "
          + " ".join(f"{r:.2f}" for r in rows))
    assert reported > 20.0
    for r in rows:
        assert abs(r / reported - 1.0) < 0.02


def test_flagship_refuses_an_unknown_platen(tmp_path):
    """-var platen takes bonded or frictional; anything else stops before the box is made."""
    res = gpdtest.run_lmp(FLAG, tmp_path, variables=dict(platen="glued"), timeout=120)
    assert res.returncode != 0
    assert "ERROR: platen is bonded or frictional" in res.stdout + res.stderr
    assert "Created" not in res.stdout


def lattice_block(text_after):
    return gpdtest.plugin_header() + """units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
lattice sq 1e-3
region box block 0 12 0 12 -0.5 0.5
create_box 1 box
region cells block 0 11.5 0 11.5 -0.5 0.5
create_atoms 1 region cells
mass 1 2.65e-3
pair_style gpd/bond 1.5e-3
""" + f"pair_coeff * * {gpdtest.ROCK_FILE} granite\n" + text_after


def test_a_particle_on_a_flaw_keeps_its_bonds_on_the_side_of_the_normal(make_lmp):
    """A horizontal flaw through the row y = 5 mm (from x = 2.3 to 8.7 mm, left to right, so
    its normal points up): the particles of that row keep their bonds upwards and lose those
    that go down; an independent count of the cut lattice bonds with that rule."""
    lmp = make_lmp()
    lmp.commands_string(lattice_block("""
fix d all gpd/damage flaw 2.3e-3 5e-3 8.7e-3 5e-3
compute nb all gpd/atom nbond
run 0
"""))
    X = gpdtest.atom_array(lmp, "x", 2)
    idx = np.rint(X / 1e-3).astype(int)
    n = len(idx)
    cut = 0
    cut_of = np.zeros(n, int)
    for a in range(n):
        for b in range(a + 1, n):
            d = idx[b] - idx[a]
            if d @ d >= 9:
                continue
            ya, yb = idx[a, 1], idx[b, 1]
            # side rule: y >= 5 counts as above; a bond crosses where one end is below
            lo, hi = (a, b) if ya < yb else (b, a)
            if not (idx[lo, 1] < 5 <= idx[hi, 1]):
                continue
            # crossing point of the segment with y = 5 (the end on the row crosses there)
            t = (5 - idx[lo, 1]) / (idx[hi, 1] - idx[lo, 1])
            xcross = idx[lo, 0] + t * (idx[hi, 0] - idx[lo, 0])
            if 2.3 <= xcross <= 8.7:
                cut += 1
                cut_of[a] += 1
                cut_of[b] += 1
    counts = [lmp.extract_fix("d", 0, 1, k) for k in range(3)]
    assert counts[2] == cut, f"flaw cut {counts[2]} bonds, expected {cut}"
    nbond = gpdtest.compute_array(lmp, "nb", 1)
    full = gpdtest.lattice_partners(X, 1e-3, 3.0)
    assert np.array_equal(full - nbond, cut_of)
    on_row = (idx[:, 1] == 5) & (idx[:, 0] >= 3) & (idx[:, 0] <= 8)
    # a particle on the flaw keeps every bond to the upper side and to its own row
    assert np.all(nbond[on_row] > 0) and np.all(cut_of[on_row] > 0)
    print(f"flaw through a row: {cut} bonds cut; the particles on it keep {nbond[on_row].min()}-{nbond[on_row].max()} bonds")


def test_flaw_end_points_too_far_away_are_refused(make_lmp):
    gpdtest.expect_error(make_lmp, lattice_block("fix d all gpd/damage flaw -1e13 5.5e-3 1e13 5.5e-3\nrun 0\n"),
                         r"flaw 1 has end points so far from the origin")


def test_flaw_that_cuts_nothing_is_warned_about(tmp_path):
    (tmp_path / "in.far").write_text(lattice_block("fix d all gpd/damage flaw 0.1 0.1 0.2 0.1\nrun 0\n"))
    res = gpdtest.run_lmp("in.far", tmp_path)
    assert res.returncode == 0, res.stdout[-2000:]
    assert "WARNING: fix gpd/damage: flaw 1 cuts no bond" in res.stdout
