"""fix gpd/damage: flaws, first failure in tension and compression, MPI, restart, errors.

Scenes are granite (potentials/rock.gpd: rho 2650, E 69 GPa, nu 0.26, sigma_c 200 MPa,
m_b 32, s 1, a 0.5, sigma_t 6.9 MPa) on a square (2D) / simple cubic (3D) lattice,
dx = 1 mm, h = 1.5 dx (bonds reach 2h = 3 dx, exclusive), plane strain.

* Flaws (run 0): the number of flaw-cut bonds f_ID[3] equals the number of lattice bond
  pairs whose segment crosses the flaw, counted here from the lattice with an own
  orientation test (endpoints included, parallel never); D_i > 0 exactly for the
  particles with a cut bond and equals the kernel-weighted fraction of cut bonds;
  compute gpd/atom nbond = lattice partners - cut bonds. The same count for 24 random
  1e-6 dx perturbations of the flaw shows that no bond is a touching case within
  round-off, so the count cannot depend on the C++ arithmetic (asserted).
* Uniaxial tension / compression of a 2D bar: the end layers (4 on each side) move apart
  (together) at constant speed (fix setforce NULL 0 NULL on them, x free) and the body
  starts with the matching affine velocity field v_y = rate (y - yc), v_x = -nu' rate
  (x - xc), nu' = nu / (1 - nu) (plane strain, sigma_xx = 0). That motion is an exact
  quasi-static solution (uniform uniaxial stress, no acceleration, no elastic waves), so
  no fix viscous is needed (a drag force would itself put a stress gradient into the
  bar). Tension: first break at sigma_t, in tension (override 1 MPa, and the material's
  6.9 MPa). Compression: first breaks in shear, at the stress predicted for the weakest
  lattice bond direction. Group and every: only bonds inside the group, at multiples of N.
* MPI: a flawed bar in tension with weibull 6 12345 on 1 and 2 ranks.
* Restart: the flawed bar, restarted in the middle of cracking.
* Per-atom D_i stays with its atom between evaluations (every 50, atoms re-sorted).
* Errors: bad keywords and values, a group without bonded atoms, no pair gpd/bond.

Runtime about 12 s.
"""

import math
import re

import numpy as np
import pytest

import gpdtest
from gpdtest import LMP_STYLE_ATOM, LMP_TYPE_VECTOR
from lammps import LMP_STYLE_GLOBAL

DX = 1e-3
H = 1.5 * DX
RHO, E_MOD, NU = 2650.0, 69e9, 0.26          # granite in rock.gpd
SIGMA_C, M_B, S_HB, A_HB, SIGMA_T = 200e6, 32.0, 1.0, 0.5, 6.9e6
REACH2 = 9            # (2h/dx)^2: partners have integer offsets with |d|^2 < 9


def granite_block(dim, n, data_file=None):
    return gpdtest.block_input(dim, n, gpdtest.ROCK_FILE, material="granite", dx=DX, rho=RHO,
                               data_file=data_file)


def time_step(dim=2):
    return 0.8 * gpdtest.stable_dt(H, gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain"))


def counts(lmp, fid="d"):
    return [lmp.extract_fix(fid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) for k in range(3)]


def per_atom_fix(lmp, fid="d"):
    ids, order = gpdtest.sorted_ids(lmp)
    a = np.array(lmp.numpy.extract_fix(fid, LMP_STYLE_ATOM, LMP_TYPE_VECTOR))
    return a[:len(ids)][order].copy()


def cubic_kernel_shape(r):
    """Cubic-spline W(r) up to its normalisation (cancels in D_i)."""
    q = r / H
    return np.where(q < 1.0, 1.0 - 1.5 * q ** 2 + 0.75 * q ** 3,
                    np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))


def lattice_pairs(idx):
    """All pairs i < j of lattice points with |idx_i - idx_j|^2 < 9 (the bonds)."""
    d = idx[None, :, :] - idx[:, None, :]
    r2 = np.sum(d * d, axis=2)
    i, j = np.nonzero(np.triu((r2 < REACH2) & (r2 > 0), 1))
    return i, j


# ---- independent crossing tests (vectorised over bonds) -------------------------------

def cross2(ax, ay, bx, by):
    return ax * by - ay * bx


def crossing_2d(P, Q, A, B):
    """Segments P->Q (arrays of bonds) against A->B: crossing, endpoints included,
    parallel never (orientation tests)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    ab = B - A
    pq = Q - P
    o1 = cross2(ab[0], ab[1], P[:, 0] - A[0], P[:, 1] - A[1])     # P relative to line AB
    o2 = cross2(ab[0], ab[1], Q[:, 0] - A[0], Q[:, 1] - A[1])
    o3 = cross2(pq[:, 0], pq[:, 1], A[0] - P[:, 0], A[1] - P[:, 1])   # A relative to line PQ
    o4 = cross2(pq[:, 0], pq[:, 1], B[0] - P[:, 0], B[1] - P[:, 1])
    parallel = cross2(pq[:, 0], pq[:, 1], ab[0], ab[1]) == 0.0
    return (o1 * o2 <= 0.0) & (o3 * o4 <= 0.0) & ~parallel


def crossing_3d(P, Q, C, U, V):
    """Segments P->Q against the parallelogram C + s U + t V, s, t in [0, 1]."""
    C, U, V = (np.asarray(v, dtype=float) for v in (C, U, V))
    nrm = np.cross(U, V)
    dp = (P - C) @ nrm
    dq = (Q - C) @ nrm
    straddle = (dp * dq <= 0.0) & (dp != dq)
    t = np.where(straddle, dp / np.where(dp != dq, dp - dq, 1.0), 0.0)
    X = P + t[:, None] * (Q - P) - C
    G = np.array([[U @ U, U @ V], [U @ V, V @ V]])
    st = np.linalg.solve(G, np.stack([X @ U, X @ V], axis=0)).T
    inside = (st[:, 0] >= 0) & (st[:, 0] <= 1) & (st[:, 1] >= 0) & (st[:, 1] <= 1)
    return straddle & inside


def robust_hits(hit_fn, geometry, npert=24, delta=1e-6 * DX, seed=1):
    """hit_fn(geometry) for the flaw and for npert random perturbations of all its
    coordinates by +-delta: the same set each time shows that no bond is within round-off
    of the decision boundary (touching or parallel cases), so the C++ count cannot
    differ from this one by round-off."""
    base = hit_fn(geometry)
    rng = np.random.default_rng(seed)
    for _ in range(npert):
        g = [np.asarray(v, dtype=float) + delta * rng.choice([-1.0, 1.0], size=np.shape(v))
             for v in geometry]
        assert np.array_equal(hit_fn(g), base), "flaw within 1e-6 dx of a lattice point/bond"
    return base


# ---- a. flaws ---------------------------------------------------------------------

def flaw_run(make_lmp, dim, n, flaw_args):
    lmp = make_lmp()
    lmp.commands_string(granite_block(dim, n))
    lmp.commands_string(f"""
fix d all gpd/damage flaw {' '.join(repr(v) for v in flaw_args)}
compute nb all gpd/atom nbond
run 0
""")
    X = gpdtest.atom_array(lmp, "x", dim)
    return lmp, X


def check_flaw_scene(lmp, X, dim, hit_fn):
    idx = np.rint(X / DX).astype(np.int64)
    assert np.max(np.abs(idx * DX - X)) < 1e-9 * DX
    i, j = lattice_pairs(idx)
    # reference segments from the lower-ID end (IDs sorted: index order is ID order)
    P = idx[i] * DX
    Q = idx[j] * DX
    hit = hit_fn(P, Q)
    ncut = int(np.sum(hit))
    assert ncut > 0
    c = counts(lmp)
    assert c[0] == 0 and c[1] == 0
    assert c[2] == ncut, f"f_d[3] = {c[2]}, crossing lattice bonds = {ncut}"

    natoms = len(X)
    cut_per_atom = np.bincount(i[hit], minlength=natoms) + np.bincount(j[hit], minlength=natoms)
    partners = np.bincount(i, minlength=natoms) + np.bincount(j, minlength=natoms)
    assert np.array_equal(partners, gpdtest.lattice_partners(X, DX, 3.0))
    nbond = gpdtest.compute_array(lmp, "nb", 1)
    assert np.array_equal(nbond, partners - cut_per_atom)

    D = per_atom_fix(lmp)
    assert np.array_equal(D > 0.0, cut_per_atom > 0), \
        "D_i > 0 must mark exactly the particles with a cut bond"
    r = np.linalg.norm((idx[j] - idx[i]) * DX, axis=1)
    w = cubic_kernel_shape(r)
    wsum = np.bincount(i, w, natoms) + np.bincount(j, w, natoms)
    wcut = np.bincount(i[hit], w[hit], natoms) + np.bincount(j[hit], w[hit], natoms)
    np.testing.assert_allclose(D, wcut / wsum, rtol=1e-12, atol=0.0)
    assert np.all(D <= 1.0)
    return ncut


@pytest.mark.parametrize("flaw", [
    (10.3e-3, 9.5e-3, 19.6e-3, 9.5e-3),        # horizontal, between two rows
    (9.73e-3, 6.41e-3, 20.18e-3, 13.27e-3),    # inclined
])
def test_flaw_cuts_crossing_bonds_2d(make_lmp, flaw):
    lmp, X = flaw_run(make_lmp, 2, (30, 20), flaw)
    geom = [np.array(flaw[:2]), np.array(flaw[2:])]
    ncut = check_flaw_scene(lmp, X, 2, lambda P, Q: robust_hits(lambda g: crossing_2d(P, Q, *g), geom))
    # a second run does not cut them again
    D = per_atom_fix(lmp)
    lmp.command("run 0")
    assert counts(lmp) == [0.0, 0.0, float(ncut)]
    assert np.array_equal(per_atom_fix(lmp), D)
    print(f"2D flaw {flaw}: {ncut} bonds cut")


@pytest.mark.parametrize("rect", [
    ((2.3e-3, 2.6e-3, 4.5e-3), (5.1e-3, 0.0, 0.0), (0.0, 4.2e-3, 0.0)),       # z = 4.5 dx
    ((2.31e-3, 2.63e-3, 2.71e-3), (5.13e-3, 0.07e-3, 1.29e-3), (0.41e-3, 4.23e-3, 0.93e-3)),   # inclined
])
def test_flaw_cuts_crossing_bonds_3d(make_lmp, rect):
    C, U, V = rect
    lmp, X = flaw_run(make_lmp, 3, (12, 10, 9), list(C) + list(U) + list(V))
    geom = [np.array(C), np.array(U), np.array(V)]
    ncut = check_flaw_scene(lmp, X, 3, lambda P, Q: robust_hits(lambda g: crossing_3d(P, Q, *g), geom))
    print(f"3D flaw {rect}: {ncut} bonds cut")


def test_two_flaws_count_each_bond_once(make_lmp):
    """Two crossing flaws: a bond cut by both is counted (and broken) once."""
    f1 = (10.3e-3, 9.5e-3, 19.6e-3, 9.5e-3)
    f2 = (14.63e-3, 5.21e-3, 15.37e-3, 14.13e-3)
    lmp = make_lmp()
    lmp.commands_string(granite_block(2, (30, 20)))
    lmp.commands_string(f"""
fix d all gpd/damage flaw {' '.join(map(repr, f1))} flaw {' '.join(map(repr, f2))}
compute nb all gpd/atom nbond
run 0
""")
    X = gpdtest.atom_array(lmp, "x", 2)

    def both(P, Q):
        h1 = robust_hits(lambda g: crossing_2d(P, Q, *g), [np.array(f1[:2]), np.array(f1[2:])])
        h2 = robust_hits(lambda g: crossing_2d(P, Q, *g), [np.array(f2[:2]), np.array(f2[2:])])
        assert np.any(h1 & h2)
        return h1 | h2

    check_flaw_scene(lmp, X, 2, both)


# ---- uniaxial loading of a 2D bar ----------------------------------------------------

NX, NY = 12, 40


def bar_input(rate, damage_args, n=(NX, NY), data_file=None, extra="", damage_group="all", pre=""):
    """2D bar of n[0] x n[1] particles, 4 end layers gripped, affine start velocity.

    The grips hold the particles closer than 2h = 3 dx to the end faces (no full kernel
    support) and the next layer: the bond force sums (L_i + L_j) over the neighbours, so
    a uniform stress leaves a net force on the first layer with full support whose
    neighbours have a surface-corrected L_j (about 2 % of the face traction of a
    particle); with the grips covering it the affine state is an exact discrete
    equilibrium.

    rate > 0 pulls, < 0 pushes (nominal axial strain rate, 1/s).
    """
    nx, ny = n
    xc, yc = 0.5 * (nx - 1) * DX, 0.5 * (ny - 1) * DX
    nup = NU / (1.0 - NU)
    ylo, yhi = 3.5 * DX, (ny - 4.5) * DX
    return granite_block(2, n, data_file) + f"""
timestep {time_step()!r}
region rlo block INF INF INF {ylo!r} INF INF units box
region rhi block INF INF {yhi!r} INF INF INF units box
region rin block INF INF {8.5 * DX!r} {(ny - 9.5) * DX!r} INF INF units box
group lo region rlo
group hi region rhi
group grips union lo hi
group inner region rin
variable vx atom {-nup * rate!r}*(x-{xc!r})
variable vy atom {rate!r}*(y-{yc!r})
velocity all set v_vx v_vy NULL units box
fix nve all nve
fix grip grips setforce NULL 0.0 NULL
{pre}
fix d {damage_group} gpd/damage {damage_args}
compute s all gpd/atom syy
compute nb all gpd/atom nbond
compute sin inner reduce ave c_s
variable st equal step
variable sy equal c_sin
variable ft equal f_d[1]
variable fs equal f_d[2]
variable ff equal f_d[3]
{extra}
"""


def history(path):
    rows = [list(map(float, line.split())) for line in path.read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    return np.array(rows)


def effective_modulus():
    """Axial modulus of plane strain uniaxial stress: E / (1 - nu^2)."""
    return E_MOD / (1.0 - NU * NU)


@pytest.mark.parametrize("sigma_t,args", [
    (1e6, "sigma_t 1e6"),     # override: a short run
    # the material's sigma_t (6.9 MPa) is above the Hoek-Brown tip s sigma_c / m_b = 6.25 MPa,
    # where the envelope closes: the tip is the tension cut-off
    (S_HB * SIGMA_C / M_B, ""),
])
def test_uniaxial_tension_first_break_at_sigma_t(make_lmp, tmp_path, sigma_t, args):
    nsteps = 560
    rate = sigma_t / effective_modulus() / (500 * time_step())   # sigma_t after ~500 steps
    out = tmp_path / "tension.txt"
    lmp = make_lmp()
    lmp.commands_string(bar_input(rate, args,
                                  extra=f'fix pr all print 1 "${{st}} ${{sy}} ${{ft}} ${{fs}}" '
                                        f'file {out} screen no'))
    lmp.command(f"run {nsteps}")
    h = history(out)
    broken = h[:, 2] + h[:, 3] > 0
    assert broken.any(), "no bond broke"
    k = int(np.argmax(broken))
    step, syy, nt, ns = h[k]
    ratio = syy / sigma_t
    increment = (h[k, 1] - h[k - 1, 1]) / sigma_t
    print(f"tension (sigma_t {sigma_t:.3g}): first break at step {int(step)}: mean interior "
          f"syy = {syy:.6g} Pa = {ratio:.5f} sigma_t (stress increment per step "
          f"{increment:.2e} sigma_t); {int(nt)} bonds in tension, {int(ns)} in shear")
    assert nt > 0 and ns == 0, "bonds must break in tension, not shear"
    assert abs(ratio - 1.0) < 0.01


def test_group_and_every(make_lmp, tmp_path):
    """Only bonds with both ends in the fix group are evaluated, every N steps. Tension as
    above with the fix on the lower half of the bar (rows y <= 19 dx) and every 7: the
    first breaks are the axial bonds (0,1) and (0,2) inside the group, all at once (the
    state is uniform), at the first multiple of 7 at or after the step where the stress
    reaches sigma_t (step 500 with every 1, see above): 12 columns x (19 + 18) = 444 bonds.
    Later breaks (the half without axial bonds no longer deforms affinely at the group
    boundary) stay inside the group: at the end D_i > 0 exactly for the atoms of the
    group."""
    sigma_t = 1e6
    rate = sigma_t / effective_modulus() / (500 * time_step())
    out = tmp_path / "tension.txt"
    lmp = make_lmp()
    lmp.commands_string(bar_input(
        rate, f"sigma_t {sigma_t!r} every 7", damage_group="low",
        pre=f"region rlow block INF INF INF {19.5 * DX!r} INF INF units box\ngroup low region rlow",
        extra=f'fix pr all print 1 "${{st}} ${{sy}} ${{ft}} ${{fs}}" file {out} screen no'))
    lmp.command("run 520")
    h = history(out)
    k = int(np.argmax(h[:, 2] + h[:, 3] > 0))
    kc = int(np.argmax(h[:, 1] >= sigma_t))          # first step at sigma_t
    print(f"group/every: stress reaches sigma_t at step {int(h[kc, 0])}, first break at step "
          f"{int(h[k, 0])} ({int(h[k, 2])} tension, {int(h[k, 3])} shear)")
    assert h[k, 0] == 7 * math.ceil(h[kc, 0] / 7)
    assert h[k, 2] == 444 and h[k, 3] == 0
    X = gpdtest.atom_array(lmp, "x", 2)
    D = per_atom_fix(lmp)
    low = np.rint(X[:, 1] / DX) <= 19
    assert np.all(D[low] > 0) and np.all(D[~low] == 0)


def hb_shear_strength(sn, sc, m, s, a):
    """tau_HB(sn') (compression positive) from Balmer's parametrisation of the critical
    circles of s1' = s3' + sc (m s3'/sc + s)^a, inverted by bisection (own implementation)."""
    def point(s3):
        base = m * s3 / sc + s
        d = sc * base ** a
        k = 1.0 + a * m * base ** (a - 1.0)
        return s3 + d / (1.0 + k), d * math.sqrt(k) / (1.0 + k)
    tip = -s * sc / m
    if sn <= tip:
        return 0.0
    lo, hi = tip, max(sn, 0.0) + sc
    while point(hi)[0] < sn:
        hi = 2.0 * hi + sc
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if point(mid)[0] < sn else (lo, mid)
    return point(0.5 * (lo + hi))[1]


def uniaxial_failure_stress(theta, sc, m, s, a):
    """Axial compression p at which a plane whose normal makes theta with the load axis
    reaches the envelope: sn' = p cos^2, tau = p sin cos."""
    c, si = math.cos(theta), math.sin(theta)
    f = lambda p: p * si * c - hb_shear_strength(p * c * c, sc, m, s, a)   # noqa: E731
    lo, hi = 0.0, sc
    while f(hi) < 0.0:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0.0 else (lo, mid)
    return hi


@pytest.mark.parametrize("cone", ["0", "auto", "auto smooth yes"])
def test_uniaxial_compression_breaks_in_shear_first(make_lmp, tmp_path, cone):
    """Uniaxial compression with sigma_c 5 MPa (granite m_b 32, s 1, a 0.5): the first
    breaks are shear breaks. With 2h = 3 dx the square lattice has bond normals at 0, 26.6,
    45, 63.4 and 90 deg from the load axis; the critical plane of uniaxial compression is at
    76.4 deg for m_b = 32, which no bond represents.
    * cone 0 (strict bond planes): the (2,1) bonds (63.4 deg) go first, at p = 1.561 sigma_c
      (computed here from the envelope);
    * cone auto (13.3 deg here, half the largest gap between bond directions): the bonds
      whose cone holds the critical plane go first, at the principal criterion p = sigma_c;
      the same with smooth yes (the averaged stress of a uniform state is that state)."""
    sigma_c = 5e6
    if cone.startswith("0"):
        p_pred = min(uniaxial_failure_stress(math.atan2(bx, by), sigma_c, M_B, S_HB, A_HB)
                     for bx, by in [(1, 2), (1, 1), (2, 1)])
    else:
        p_pred = sigma_c
    nsteps = 900
    rate = -2.2 * sigma_c / effective_modulus() / (700 * time_step())
    out = tmp_path / "compression.txt"
    lmp = make_lmp()
    lmp.commands_string(bar_input(rate, f"sigma_c {sigma_c!r} cone {cone}",
                                  extra=f'fix pr all print 1 "${{st}} ${{sy}} ${{ft}} ${{fs}}" '
                                        f'file {out} screen no'))
    lmp.command(f"run {nsteps}")
    h = history(out)
    broken = h[:, 2] + h[:, 3] > 0
    assert broken.any(), "no bond broke"
    k = int(np.argmax(broken))
    p_first = -h[k, 1]
    peak = -np.min(h[:, 1])
    kp = int(np.argmin(h[:, 1]))
    print(f"compression (cone {cone}): first break at step {int(h[k, 0])}, mean interior axial "
          f"stress {p_first:.4g} Pa = {p_first / sigma_c:.4f} sigma_c (predicted "
          f"{p_pred / sigma_c:.4f} sigma_c, ratio {p_first / p_pred:.5f}); {int(h[k, 3])} bonds in "
          f"shear, {int(h[k, 2])} in tension; largest axial stress of the run {peak:.4g} Pa = "
          f"{peak / sigma_c:.4f} sigma_c at step {int(h[kp, 0])}; at the end "
          f"{int(h[-1, 3])} shear / {int(h[-1, 2])} tension breaks")
    assert h[k, 3] > 0 and h[k, 2] == 0, "in compression bonds must break in shear first"
    assert abs(p_first / p_pred - 1.0) < 0.01


# ---- d. 1 vs 2 MPI ranks --------------------------------------------------------------

FLAW_BAR = (5.3e-3, 19.5e-3, 14.6e-3, 19.5e-3)      # horizontal, in the middle of a 20 x 40 bar


def test_mpi_same_broken_bonds(tmp_path):
    """1, 2 and 4 ranks: the same broken bonds (4 ranks oversubscribe 2 cores; fine for MPICH).

    There is no per-bond output, so the comparison is: the global counts f_d[1..3], the
    per-atom damage D_i and intact-bond count nbond of every atom (sorted by ID, %.17g),
    and the final positions. D_i = sum_broken W(|X_ij|) / sum_all W(|X_ij|) is a sum
    with fixed weights over the atom's bonds in partner-ID order on any number of ranks,
    so the same broken set gives bitwise the same D_i; together with nbond per atom and
    the same positions (the broken bonds shape the whole trajectory) this pins down the
    broken set up to swapping two equal-length bonds of the same atom in a way that
    leaves every other atom's numbers unchanged and the trajectory identical.
    """
    n = (20, 40)
    data = gpdtest.write_block_data(tmp_path / "bar.data", 2, n, DX)
    sigma_t = 1e6
    rate = sigma_t / effective_modulus() / (400 * time_step())
    flaw = " ".join(map(repr, FLAW_BAR))
    text = gpdtest.plugin_header() + bar_input(
        rate, f"flaw {flaw} sigma_t {sigma_t!r} weibull 6 12345", n=n, data_file=data.name) + """
thermo 100
thermo_style custom step v_ft v_fs v_ff
run 500
print "COUNTS ${ft} ${fs} ${ff}"
write_dump all custom final.dump id x y vx vy f_d c_nb modify sort id format float %.17g
"""
    res = {}
    for np_ in (1, 2, 4):
        wd = tmp_path / f"np{np_}"
        wd.mkdir()
        (wd / "bar.data").write_text(data.read_text())
        (wd / "in.damage").write_text(text)
        r = gpdtest.run_lmp("in.damage", wd, nprocs=np_, timeout=120)
        log = gpdtest.log_text(wd / "log.lammps") if (wd / "log.lammps").exists() else ""
        assert r.returncode == 0, f"np {np_}:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
        assert "ERROR" not in r.stdout + log
        if np_ == 2:
            assert re.search(r"1 by 2 by 1|2 by 1 by 1", log)
        if np_ == 4:
            assert re.search(r"\d by \d by 1 MPI processor grid", log) and "1 by 1 by 1" not in log
        m = re.findall(r"^COUNTS (\S+) (\S+) (\S+)", log, re.M)
        assert m
        res[np_] = ([float(v) for v in m[-1]], gpdtest.read_dump(wd / "final.dump"))
    c1, d1 = res[1]
    assert c1[2] > 0, "the flaw cut no bonds"
    assert c1[0] + c1[1] > 20, "the run did not get past first failure"
    for np_ in (2, 4):
        c2, d2 = res[np_]
        print(f"MPI: counts np1 {c1}, np{np_} {c2}; damaged atoms {int(np.sum(d1[:, 5] > 0))}")
        assert c1 == c2
        assert np.array_equal(d1[:, 0], d2[:, 0])
        assert np.array_equal(d1[:, 5], d2[:, 5]), f"per-atom damage differs on {np_} ranks"
        assert np.array_equal(d1[:, 6], d2[:, 6]), f"per-atom nbond differs on {np_} ranks"
        dxmax = np.max(np.abs(d1[:, 1:3] - d2[:, 1:3]))
        print(f"MPI: max position difference np{np_} {dxmax:.2e} m")
        assert dxmax <= 1e-10 * DX


# ---- e. restart in the middle of cracking --------------------------------------------

@pytest.mark.parametrize("law", ["brittle", "softening G_f 0.5"])
def test_restart_in_the_middle_of_cracking(make_lmp, tmp_path, law):
    """A restart written while the bar cracks continues bitwise as the uninterrupted run; with
    law softening the cohesive state of the broken bonds (length at break, largest opening)
    is in the restart too (G_f 0.5 J/m^2: cohesive bonds are still open at the restart)."""
    n = (20, 40)
    sigma_t = 1e6
    rate = sigma_t / effective_modulus() / (400 * time_step())
    flaw = " ".join(map(repr, FLAW_BAR))
    dargs = f"law {law} flaw {flaw} sigma_t {sigma_t!r} weibull 6 12345"
    restart = tmp_path / "mid.restart"
    n1, n2 = 380, 120

    a = make_lmp()
    a.commands_string(bar_input(rate, dargs, n=n))
    a.command(f"run {n1}")
    ca = counts(a)
    a.command(f"write_restart {restart}")
    a.command(f"run {n2}")
    xa, va, Da, ca2 = gpdtest.atom_array(a, "x", 2), gpdtest.atom_array(a, "v", 2), per_atom_fix(a), counts(a)

    b = make_lmp()
    b.command(f"read_restart {restart}")
    b.commands_string(f"""
fix nve all nve
fix grip grips setforce NULL 0.0 NULL
fix d all gpd/damage {dargs}
run {n2}
""")
    xb, vb, Db, cb2 = gpdtest.atom_array(b, "x", 2), gpdtest.atom_array(b, "v", 2), per_atom_fix(b), counts(b)
    print(f"restart: counts at write {ca}, at end {ca2} (continued) / {cb2} (restarted)")
    assert ca[0] + ca[1] > 0, "no cracking before the restart"
    assert ca2[0] + ca2[1] > ca[0] + ca[1], "no cracking after the restart"
    assert ca2 == cb2
    assert np.array_equal(Da, Db)
    assert np.array_equal(xa, xb)
    assert np.array_equal(va, vb)


# ---- per-atom damage between evaluations ----------------------------------------------

def test_damage_follows_atoms_between_evaluations(make_lmp, tmp_path):
    """With 'every 50' the per-atom D_i must stay attached to its atom at the steps in
    between, while atoms are re-sorted in memory (a drifting periodic strip, sort at every
    reneighboring). The dump at every step must be accepted and show every atom's own D_i."""
    n = (30, 10)
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(2, n, gpdtest.ROCK_FILE, material="granite", dx=DX,
                                            rho=RHO, periodic=(True, False, False)))
    dump = tmp_path / "d.dump"
    text = f"""
timestep {time_step()!r}
atom_modify sort 1 0.0
neigh_modify every 1 delay 0 check no
velocity all set 1000.0 0.0 NULL units box
fix nve all nve
fix d all gpd/damage every 50 flaw 0.0103 0.0045 0.0196 0.0045
run 0
dump 1 all custom 1 {dump} id f_d
dump_modify 1 sort id format float %.17g
run 40
"""
    lmp.commands_string(text)    # D_i is valid on every step: the dump must be accepted
    snaps = dump.read_text().split("ITEM: TIMESTEP")[1:]
    ref = None
    for s in snaps:
        lines = s.splitlines()
        k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
        vals = np.array([[float(w) for w in line.split()] for line in lines[k + 1:]])
        if ref is None:
            ref = vals
            assert np.sum(vals[:, 1] > 0) > 0
        assert np.array_equal(vals, ref), f"D_i moved to other atoms at step {lines[1]}"


# ---- f. errors --------------------------------------------------------------------

expect_error = gpdtest.expect_error


def small(dim=2, ntypes=1, mats="granite"):
    lat = "sq" if dim == 2 else "sc"
    box = "0 4 0 4 -0.5 0.5" if dim == 2 else "0 4 0 4 0 4"
    return f"""units si
dimension {dim}
boundary s s {'p' if dim == 2 else 's'}
atom_style atomic
atom_modify map array
lattice {lat} {DX}
region box block {box}
create_box {ntypes} box
create_atoms 1 box
mass * 2.65e-3
"""


def gpd_pair(mats="granite"):
    return f"pair_style gpd/bond {H!r}\npair_coeff * * {gpdtest.ROCK_FILE} {mats}\n"


def test_error_group_without_bonded_atoms(make_lmp):
    text = small(ntypes=2) + gpd_pair("granite NULL") + """
region corner block INF 1.5 INF 1.5 INF INF
set region corner type 2
group dead type 2
fix d dead gpd/damage
run 0
"""
    expect_error(make_lmp, text, r"fix gpd/damage: group dead has no atoms of a type with a material")


@pytest.mark.parametrize("value", ["0", "-3"])
def test_error_every_not_positive(make_lmp, value):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage every {value}\n",
                 r"every must be > 0")


@pytest.mark.parametrize("value", ["0", "-5"])
def test_error_m_b_not_positive(make_lmp, value):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage m_b {value}\nrun 0\n",
                 r"m_b of type 1 must be > 0")


@pytest.mark.parametrize("value", ["0", "-100e6"])
def test_error_sigma_c_not_positive(make_lmp, value):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage sigma_c {value}\nrun 0\n",
                 r"sigma_c of type 1 must be > 0")


@pytest.mark.parametrize("value", ["1.5", "-0.1", "-2"])
def test_error_s_outside_unit_interval(make_lmp, value):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage s {value}\nrun 0\n",
                 r"s of type 1 must lie in \(0, 1\]")


@pytest.mark.parametrize("value", ["0.7", "0.45", "-1"])
def test_error_a_outside_range_without_force_a(make_lmp, value):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage a {value}\nrun 0\n",
                 r"a of type 1 must lie in \[0\.5, 0\.65\].*force_a yes")


def test_force_a_accepts_a_outside_range(make_lmp):
    lmp = make_lmp()
    lmp.commands_string(small() + gpd_pair() + "fix d all gpd/damage a 0.7 force_a yes\nrun 0\n")
    assert counts(lmp) == [0.0, 0.0, 0.0]


def test_error_zero_length_flaw_2d(make_lmp):
    expect_error(make_lmp, small() + gpd_pair() + "fix d all gpd/damage flaw 0.002 0.0015 0.002 0.0015\n",
                 r"flaw from .* has zero length")


def test_error_zero_area_flaw_3d(make_lmp):
    expect_error(make_lmp, small(3) + gpd_pair() +
                 "fix d all gpd/damage flaw 0.002 0.002 0.0015 0.001 0 0 0.002 0 0\n",
                 r"flaw rectangle has zero area")


def test_error_flaw_needs_values(make_lmp):
    expect_error(make_lmp, small() + gpd_pair() + "fix d all gpd/damage flaw 0.001 0.002\n",
                 r"keyword flaw needs x1 y1 x2 y2")


def test_error_without_pair_gpd_bond(make_lmp):
    text = small() + "pair_style zero 0.003\npair_coeff * *\nfix d all gpd/damage\nrun 0\n"
    expect_error(make_lmp, text, r"fix gpd/damage requires pair_style gpd/bond")


def test_error_unknown_keyword(make_lmp):
    expect_error(make_lmp, small() + gpd_pair() + "fix d all gpd/damage tougness 3\n",
                 r"fix gpd/damage: unknown keyword 'tougness'; known: every, law")


def test_error_unknown_law(make_lmp):
    expect_error(make_lmp, small() + gpd_pair() + "fix d all gpd/damage law ductile\n",
                 r"unknown law 'ductile'; available: brittle, softening")


def test_error_softening_without_fracture_energy(make_lmp, tmp_path):
    mat = tmp_path / "nogf.gpd"
    gpdtest.write_material(mat, name="nogf")   # no G_f column
    text = small() + f"pair_style gpd/bond {H!r}\npair_coeff * * {mat} nogf\n" + \
        "fix d all gpd/damage law softening\nrun 0\n"
    expect_error(make_lmp, text, r"law softening needs the fracture energy G_f of type 1 \(material nogf")


def test_error_fracture_energy_not_positive(make_lmp):
    expect_error(make_lmp, small() + gpd_pair() + "fix d all gpd/damage law softening G_f 0\n",
                 r"G_f must be > 0")


@pytest.mark.parametrize("args,pattern", [
    ("cone 95", r"cone must be auto or an angle in \[0, 90\] degrees \(got 95\)"),
    ("cone -1", r"cone must be auto or an angle in \[0, 90\] degrees"),
    ("smooth maybe", r"Expected boolean parameter"),
    ("contact maybe", r"Expected boolean parameter"),
    ("type 3 sigma_c 1e6", r"Numeric index 3 is out of bounds"),
    ("weibull 0 12", r"Weibull modulus must be > 0"),
    ("weibull 6 0", r"Weibull seed must be a positive integer"),
    ("sigma_t 0", r"sigma_t must be > 0"),
])
def test_error_bad_values(make_lmp, args, pattern):
    expect_error(make_lmp, small() + gpd_pair() + f"fix d all gpd/damage {args}\n", pattern)


def test_strength_overrides_per_type(tmp_path):
    """'type T' makes the strength keywords after it apply to type T only: with
    'sigma_t 5e6 type 2 sigma_t 9e6' only type 2 has a cut-off above the Hoek-Brown tip
    (granite 6.25 MPa), which the fix reports and replaces by the tip."""
    text = gpdtest.plugin_header() + small(ntypes=2) + gpd_pair("granite granite") + """
region upper block INF INF 2.5e-3 INF INF INF units box
set region upper type 2
fix d all gpd/damage sigma_t 5e6 type 2 sigma_t 9e6
run 0
"""
    (tmp_path / "in.types").write_text(text)
    res = gpdtest.run_lmp("in.types", tmp_path)
    assert res.returncode == 0, res.stdout[-2000:]
    log = (tmp_path / "log.lammps").read_text()
    assert re.search(r"type 2: sigma_t 9e\+06 is above the Hoek-Brown tip", log)
    assert not re.search(r"type 1: sigma_t .* is above the Hoek-Brown tip", log)
