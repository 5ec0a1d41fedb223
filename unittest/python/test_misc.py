"""Smaller checks of the interface, each against an expectation computed here.

* Stable time step: the log line reports dt_stable = C h / (c_p sqrt(1 + c_hg/4)
  + |v|max) (doc/theory.rst eq. 15) with c_p = sqrt((lambda + 2 mu)/rho) of the
  material (plane strain / stress / 3D), the hourglass coefficient c_hg (default 1)
  and the safety C (default 0.3); a timestep above it gives the WARNING, one below
  does not.
* Bond creation: every particle's intact bond count (compute gpd/atom nbond) equals
  the number of lattice neighbours closer than 2h counted here with numpy (minimum
  image in periodic directions); the log's total is half the sum.  Bonds are made
  once, at the first run: moving two blocks into contact creates none.
* ``pair_coeff 1 2 none``: no bonds across the two types (counts = same-type
  neighbours); with a NULL type, those particles have no bonds, F = I, zero stress
  and zero force, and their neighbours do not bond to them.
* Free fragments: a lone particle and a straight chain (bonds that do not span the
  plane) are flagged ``fragment`` = 1 with F = I and zero stress; block particles 0.
"""

import re

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
H = 1.5 * DX


def stable_line(log):
    m = re.findall(r"c_p = ([0-9.eE+-]+), \|v\|max = ([0-9.eE+-]+), stable time step "
                   r"([0-9.eE+-]+) \(safety ([0-9.]+)\)", log)
    assert m, "no stable time step line in the log"
    return [float(v) for v in m[-1]]


@pytest.mark.parametrize("dim,plane,safety,vel,hg", [
    (2, "strain", None, 0.0, None), (2, "stress", 0.5, 0.0, None), (3, "strain", None, 0.0, None),
    (2, "strain", 0.2, 250.0, None), (3, "strain", None, 0.0, 0.0), (2, "strain", 0.4, 50.0, 4.0)])
def test_stable_time_step_reported(make_lmp, testrock, tmp_path, dim, plane, safety, vel, hg):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    log = tmp_path / "log.lammps"
    lmp = make_lmp(log=log)
    opts = (f"plane {plane} " if dim == 2 else "") + (f"safety {safety} " if safety else "")
    opts += f"hourglass {hg}" if hg is not None else ""
    n = (6, 5) if dim == 2 else (4, 4, 4)
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO, pair_options=opts))
    if vel:
        lmp.command(f"velocity all set {vel} 0 0 units box")
    lmp.command("timestep 1e-9")
    lmp.command("run 0")
    cp, vmax, dt_stable, c = stable_line(gpdtest.log_text(log))
    cp_ref = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, plane)
    c_ref = safety or 0.3
    assert c == c_ref
    assert abs(cp / cp_ref - 1) < 1e-5           # printed with 6 digits
    assert abs(vmax - vel) <= 1e-5 * max(vel, 1e-30)
    dt_ref = gpdtest.stable_dt(H, cp_ref, 1.0 if hg is None else hg, c_ref, vel)
    assert abs(dt_stable / dt_ref - 1) < 1e-5, f"{dt_stable} vs {dt_ref}"


@pytest.mark.parametrize("factor,warn", [(1.2, True), (0.9, False)])
def test_timestep_warning(make_lmp, testrock, tmp_path, factor, warn):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    log = tmp_path / "log.lammps"
    lmp = make_lmp(log=log)
    lmp.commands_string(gpdtest.block_input(2, (6, 5), mat, dx=DX, rho=RHO))
    dt = factor * gpdtest.stable_dt(H, gpdtest.p_wave_speed(RHO, E_MOD, NU, 2))
    lmp.command(f"timestep {dt!r}")
    lmp.command("fix nve all nve")
    lmp.command("run 2")
    text = gpdtest.log_text(log)
    found = re.search(r"WARNING: pair gpd/bond: timestep \S+ exceeds the stable time step \S+; "
                      r"reduce it", text)
    assert bool(found) == warn, text[-1500:]


@pytest.mark.parametrize("dim,n,periodic", [
    (2, (9, 7), (False, False, False)), (2, (9, 7), (True, True, False)),
    (3, (5, 4, 5), (False, False, False)), (3, (7, 5, 7), (True, False, True))])
def test_bond_counts(make_lmp, testrock, tmp_path, dim, n, periodic):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    log = tmp_path / "log.lammps"
    lmp = make_lmp(log=log)
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO, periodic=periodic))
    lmp.command("compute g all gpd/atom nbond")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", dim)
    box = [n[d] if periodic[d] else None for d in range(dim)]
    expected = gpdtest.lattice_partners(X, DX, 2 * H / DX, box)
    nbond = gpdtest.compute_array(lmp, "g", 1)
    assert np.array_equal(nbond, expected)
    m = re.search(r"created (\d+) virtual bonds", gpdtest.log_text(log))
    assert m and int(m.group(1)) == expected.sum() // 2


def test_bonds_made_only_at_first_run(make_lmp, testrock, tmp_path):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    log = tmp_path / "log.lammps"
    lmp = make_lmp(log=log)
    lmp.commands_string(gpdtest.block_input(2, (12, 5), mat, dx=DX, rho=RHO))
    # split the block in two halves 5 mm apart
    lmp.command("region right block 6 INF INF INF INF INF")
    lmp.command("group right region right")
    lmp.command("displace_atoms right move 0.005 0 0 units box")
    lmp.command("compute g all gpd/atom nbond")
    lmp.command("run 0")
    before = gpdtest.compute_array(lmp, "g", 1)
    # close the gap: the halves touch at the lattice spacing, no new bonds
    lmp.command("displace_atoms right move -0.005 0 0 units box")
    lmp.command("run 0")
    after = gpdtest.compute_array(lmp, "g", 1)
    assert np.array_equal(before, after)
    X = gpdtest.atom_array(lmp, "x", 2)
    assert np.all(after <= gpdtest.lattice_partners(X, DX, 2 * H / DX))
    assert np.any(after < gpdtest.lattice_partners(X, DX, 2 * H / DX))
    assert gpdtest.log_text(log).count("virtual bonds") == 1


def two_type_block(make_lmp, testrock, second, extra=""):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    text = gpdtest.block_input(2, (12, 6), mat, dx=DX, rho=RHO, ntypes=2)
    text = text.replace(f"pair_coeff * * {mat} testrock testrock",
                        f"pair_coeff * * {mat} testrock {second}")
    lmp.commands_string(text + extra)
    lmp.command("region right block 6 INF INF INF INF INF")
    lmp.command("set region right type 2")
    lmp.command("compute g all gpd/atom nbond fxx fxy fyx fyy sxx syy sxy fragment")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", 2)
    types = gpdtest.atom_array(lmp, "type")
    return lmp, X, types


def same_type_counts(X, types):
    counts = np.zeros(len(X), dtype=int)
    for t in (1, 2):
        sel = types == t
        counts[sel] = gpdtest.lattice_partners(X[sel], DX, 2 * H / DX)
    return counts


def test_pair_coeff_none_between_types(make_lmp, testrock):
    lmp, X, types = two_type_block(make_lmp, testrock, "testrock", "pair_coeff 1 2 none\n")
    nbond = gpdtest.compute_array(lmp, "g", 9)[:, 0]
    assert set(types) == {1, 2}
    assert np.array_equal(nbond, same_type_counts(X, types))


def test_pair_coeff_types_bonded_by_default(make_lmp, testrock):
    lmp, X, types = two_type_block(make_lmp, testrock, "testrock")
    nbond = gpdtest.compute_array(lmp, "g", 9)[:, 0]
    assert np.array_equal(nbond, gpdtest.lattice_partners(X, DX, 2 * H / DX))


def test_null_type_is_not_a_gpd_particle(make_lmp, testrock):
    lmp, X, types = two_type_block(make_lmp, testrock, "NULL")
    # deform everything (non-affine) and look at forces and per-atom state
    rng = np.random.default_rng(3)
    gpdtest.set_positions(lmp, X + 1e-3 * DX * rng.standard_normal(X.shape))
    lmp.command("run 0")
    out = gpdtest.compute_array(lmp, "g", 9)
    f = gpdtest.atom_array(lmp, "f", 2)
    null = types == 2
    assert np.all(out[null, 0] == 0)
    assert np.array_equal(out[~null, 0], gpdtest.lattice_partners(X[~null], DX, 2 * H / DX))
    assert np.all(out[null, 1:5] == [1, 0, 0, 1])
    assert np.all(out[null, 5:8] == 0)
    assert np.all(f[null] == 0)
    assert np.abs(f[~null]).max() > 0


def test_fragments(make_lmp, testrock):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    text = gpdtest.block_input(2, (6, 6), mat, dx=DX, rho=RHO)
    # a box large enough for the extra particles; the block fills lattice 0..5
    text = text.replace("region box block 0 5 0 5 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box",
                        "region box block 0 40 0 25 -0.5 0.5\ncreate_box 1 box\n"
                        "region blk block 0 5 0 5 -0.5 0.5\ncreate_atoms 1 region blk")
    assert "region blk" in text
    lmp.commands_string(text)
    # a lone particle and a straight chain of 5, far from the block
    lmp.command("create_atoms 1 single 0.02 0.02 0 units box")
    for k in range(5):
        lmp.command(f"create_atoms 1 single {0.03 + k * DX!r} 0.0 0 units box")
    lmp.command("compute g all gpd/atom fragment nbond fxx fyy sxx syy")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", 2)
    out = gpdtest.compute_array(lmp, "g", 6)
    block = (X[:, 0] < 0.01) & (X[:, 1] < 0.01)
    lone = np.isclose(X[:, 0], 0.02)
    chain = X[:, 0] >= 0.03 - 1e-9
    assert block.sum() == 36 and lone.sum() == 1 and chain.sum() == 5
    assert np.all(out[block, 0] == 0)
    # a particle without bonds is a free fragment; an unbroken chain is a bar (a thin
    # particle, theory eqs. 6a-6c): it carries stress, and at rest F = I and no stress
    assert out[lone, 0][0] == 1 and out[lone, 1][0] == 0
    assert np.all(out[chain, 0] == 0) and np.all(out[chain, 1] >= 1)
    assert np.all(out[lone | chain, 2:4] == 1) and np.all(out[lone | chain, 4:6] == 0)


@pytest.mark.parametrize("dim,n,stretch", [
    (2, (10, 10), (1.001, 0.998, 1.0)), (3, (7, 7, 7), (1.001, 0.998, 1.0005))])
def test_pressure_tensor_is_minus_cauchy_stress(make_lmp, testrock, dim, n, stretch):
    """Pair virial: a fully periodic block, bonds made on the lattice, then the box and
    atoms are stretched affinely (change_box ... remap).  For a homogeneous state the
    virial pressure tensor must be -sigma (Cauchy, current volume; in 2D per unit
    thickness over the box area), sigma = SVK stress of A = diag(stretch) computed
    here: relative 1e-9 of max |sigma| (round-off of the bond sums)."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO,
                                            periodic=(True, True, True)))
    lmp.command("thermo_style custom step pe pxx pyy pzz pxy pxz pyz")
    lmp.command("run 0")
    scale = " ".join(f"{'xyz'[d]} scale {stretch[d]!r}" for d in range(dim))
    lmp.command(f"change_box all {scale} remap")
    lmp.command("run 0")
    sigma = gpdtest.svk_cauchy(np.diag(stretch), E_MOD, NU)
    keys = ["pxx", "pyy", "pxy"] if dim == 2 else ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]
    ref = {"pxx": -sigma[0, 0], "pyy": -sigma[1, 1], "pzz": -sigma[2, 2],
           "pxy": -sigma[0, 1], "pxz": -sigma[0, 2], "pyz": -sigma[1, 2]}
    scale_s = np.abs(sigma).max()
    for k in keys:
        got = lmp.get_thermo(k)
        assert abs(got - ref[k]) < 1e-9 * scale_s, f"{k}: {got} vs {ref[k]}"


def test_per_atom_masses(make_lmp, testrock):
    """atom_style sphere: per-atom masses (random +-30 %) give the reference volumes
    V = m / rho (column vol), and the patch test stays exact (the correction makes F
    exact for any positive volume weights): max |F - A| < 1e-10."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    text = gpdtest.block_input(2, (10, 8), mat, dx=DX, rho=RHO)
    text = text.replace("atom_style atomic", "atom_style sphere")
    text = text.replace(f"mass * {RHO * DX ** 2!r}\n", "")
    assert "mass *" not in text
    lmp.commands_string(text)
    ids, order = gpdtest.sorted_ids(lmp)
    rng = np.random.default_rng(5)
    masses = RHO * DX ** 2 * (1.0 + 0.3 * rng.uniform(-1, 1, len(ids)))
    lmp.numpy.extract_atom("rmass")[order] = masses
    lmp.command("compute g all gpd/atom vol fxx fxy fyx fyy")
    lmp.command("run 0")
    out = gpdtest.compute_array(lmp, "g", 5)
    assert np.allclose(out[:, 0], masses / RHO, rtol=1e-14, atol=0.0)
    X = gpdtest.atom_array(lmp, "x", 2)
    A = np.array([[1.02, 0.01], [-0.03, 0.99]])
    gpdtest.set_positions(lmp, X @ A.T)
    lmp.command("run 0")
    F = gpdtest.compute_array(lmp, "g", 5)[:, 1:].reshape(-1, 2, 2)
    assert np.abs(F - A).max() < 1e-10


def slab_state(make_lmp, testrock, t, seed=11):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    text = gpdtest.block_input(2, (8, 6), mat, dx=DX, rho=RHO,
                               pair_options=f"thickness {t!r} hourglass 2")
    text = text.replace(f"mass * {RHO * DX ** 2!r}", f"mass * {RHO * DX ** 2 * t!r}")
    assert f"mass * {RHO * DX ** 2 * t!r}" in text
    lmp.commands_string(text)
    lmp.command("compute g all gpd/atom vol sxx syy szz sxy")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", 2)
    rng = np.random.default_rng(seed)
    gpdtest.set_positions(lmp, X + 1e-3 * DX * rng.standard_normal(X.shape))
    lmp.command("run 0")
    return (gpdtest.atom_array(lmp, "f", 2), lmp.get_thermo("pe"),
            gpdtest.compute_array(lmp, "g", 5))


def test_2d_thickness_scales_forces_and_energy(make_lmp, testrock):
    """2D slab of thickness t with masses rho dx^2 t (doc: masses are those of the
    particles' shares of the slab): the same non-affine deformation as with t = 1 gives
    forces and energy scaled by t (hourglass part included), the same stresses (Pa),
    hence the same accelerations; vol = m / rho = dx^2 t.  Relative 1e-12."""
    t = 0.01
    f1, pe1, c1 = slab_state(make_lmp, testrock, 1.0)
    ft, pet, ct = slab_state(make_lmp, testrock, t)
    assert np.abs(ft / t - f1).max() < 1e-12 * np.abs(f1).max()
    assert abs(pet / t - pe1) < 1e-12 * pe1
    assert np.abs(ct[:, 1:] - c1[:, 1:]).max() < 1e-12 * np.abs(c1[:, 1:]).max()
    assert np.allclose(ct[:, 0], DX ** 2 * t, rtol=1e-14, atol=0.0)
    assert np.allclose(c1[:, 0], DX ** 2, rtol=1e-14, atol=0.0)
