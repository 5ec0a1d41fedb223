"""fix gpd/damage screen yes (whole particles skipped) against screen no (each bond tested).

The particle screen may only skip bonds that cannot fail, so the two must give bitwise the
same run.  Every scene here is loaded until bonds break (a few hundred of them, in tension
and in shear), so the bounds are tested where they matter: next to particles that fail.

* 2D bar with a flaw (granite, dx = 1 mm, h = 1.5 dx), pulled by an initial velocity ramp:
  law brittle and softening, uniform and Weibull strengths (the 2D bound is the gauge).
* 3D block with a flaw, pulled or pushed by a velocity ramp: brittle and softening, uniform
  and Weibull, and one with two materials (granite below, marble above: bonds between
  types are never screened, so their particles are never skipped whole).  In 3D the bound
  replaces the eigenvalues by p +- sqrt(2/3) |dev sigma|.
* 2 MPI ranks: a strip periodic in x that drifts across the sub-domain boundary (the
  per-atom bounds migrate with the atoms, and are re-sorted in memory) while it is pulled
  apart across the drift.

Compared after the run: positions, velocities, D_i, intact-bond counts and the counts of
bonds broken in tension, in shear and by flaws.  Runtime about 20 s.
"""

import math

import numpy as np
import pytest

import gpdtest
from gpdtest import LMP_STYLE_ATOM, LMP_TYPE_VECTOR
from lammps import LMP_STYLE_GLOBAL

DX = 1e-3
H = 1.5 * DX
RHO, E_MOD, NU = 2650.0, 69e9, 0.26          # granite in rock.gpd
RHO_GYPSUM = 1600.0


def time_step(dim):
    return 0.8 * gpdtest.stable_dt(H, gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain"))


def ramp_speed(sigma, dim, overload):
    """End speed of a velocity ramp whose ends, stopped, would carry `overload` times sigma
    (sigma = rho c_p v)."""
    return overload * sigma / (RHO * gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, "strain"))


def bar_2d(n, types):
    """The head of a 2D input: an n[0] x n[1] granite-density bar on a square lattice."""
    return gpdtest.plugin_header() + f"""units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
lattice sq {DX!r}
region box block 0 {n[0] - 1} 0 {n[1] - 1} -0.5 0.5
create_box {types} box
create_atoms 1 box
mass * {RHO * DX ** 2!r}
"""


def scene_2d(dargs, two_materials=False):
    """A 40 x 12 bar pulled along x.  Two materials: granite below, gypsum above, with their
    own strengths; the strain along the interface is shared, so granite next to it carries
    11 times gypsum's stress, and the bonds across it (judged by gypsum's strength, the
    weaker) break first, before any bond within a type."""
    n = (40, 12)
    if two_materials:
        v = ramp_speed(6.9e6, 2, 2.0)
        damage = f"fix d all gpd/damage {dargs}"
        types, mats = 2, "granite gypsum"
    else:
        v = ramp_speed(1e6, 2, 2.0)
        damage = f"fix d all gpd/damage sigma_t 1e6 flaw 0.0185 0.0035 0.0215 0.0075 {dargs}"
        types, mats = 1, "granite"
    text = bar_2d(n, types)
    if two_materials:
        text += (f"region upper block INF INF {5.5 * DX!r} INF INF INF units box\nset region upper type 2\n"
                 f"mass 2 {RHO_GYPSUM * DX ** 2!r}\n")
    return text + f"""pair_style gpd/bond {H!r}
pair_coeff * * {gpdtest.ROCK_FILE} {mats}
timestep {time_step(2)!r}
velocity all ramp vx {-v!r} {v!r} x 0.0 {(n[0] - 1) * DX!r} units box
fix nve all nve
{damage}
"""


def scene_3d(dargs, nsteps, push=False, two_materials=False):
    n = (7, 7, 14)
    lz = (n[2] - 1) * DX
    # pushed: sigma_c and m_b lowered so that bonds fail in shear within the run
    strength = "sigma_c 20e6 m_b 4" if push else "sigma_t 1e6"
    v = ramp_speed(20e6, 3, 0.6) if push else ramp_speed(1e6, 3, 1.5)
    if push:
        v = -v
    types = "2" if two_materials else "1"
    mats = "granite marble" if two_materials else "granite"
    text = gpdtest.plugin_header() + f"""units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
lattice sc {DX!r}
region box block 0 {n[0] - 1} 0 {n[1] - 1} 0 {n[2] - 1}
create_box {types} box
create_atoms 1 box
mass * {RHO * DX ** 3!r}
"""
    if two_materials:
        text += f"region upper block INF INF INF INF {0.5 * lz!r} INF units box\nset region upper type 2\n"
    text += f"""pair_style gpd/bond {H!r}
pair_coeff * * {gpdtest.ROCK_FILE} {mats}
timestep {time_step(3)!r}
velocity all ramp vz {-v!r} {v!r} z 0.0 {lz!r} units box
fix nve all nve
fix d all gpd/damage {strength} flaw 0.0015 0.0015 0.0065 0.004 0 0 0 0.004 0 {dargs}
"""
    return text


def state(lmp, dim):
    ids, order = gpdtest.sorted_ids(lmp)
    damage = np.array(lmp.numpy.extract_fix("d", LMP_STYLE_ATOM, LMP_TYPE_VECTOR))[:len(ids)][order]
    counts = [lmp.extract_fix("d", LMP_STYLE_GLOBAL, 1, k) for k in range(3)]
    nbond = gpdtest.compute_array(lmp, "nb", 1)
    return dict(x=gpdtest.atom_array(lmp, "x", dim), v=gpdtest.atom_array(lmp, "v", dim), damage=damage.copy(),
                nbond=nbond, counts=counts)


def run_both(make_lmp, text, dim, nsteps):
    out = {}
    for screen in ("yes", "no"):
        lmp = make_lmp()
        lmp.commands_string(text.replace("gpd/damage ", f"gpd/damage screen {screen} ", 1))
        lmp.command("compute nb all gpd/atom nbond")
        lmp.command(f"run {nsteps}")
        out[screen] = state(lmp, dim)
    return out["yes"], out["no"]


def assert_same(a, b, min_breaks):
    broken = a["counts"][0] + a["counts"][1]
    assert broken >= min_breaks, f"only {broken} bonds broke: the scene does not test the screen"
    assert a["counts"] == b["counts"]
    for key in ("x", "v", "damage", "nbond"):
        assert np.array_equal(a[key], b[key]), f"{key} differs between screen yes and screen no"


@pytest.mark.parametrize("dargs,two", [("law brittle", False), ("law brittle weibull 6 12345", False),
                                       ("law softening G_f 0.5", False),
                                       ("law softening G_f 0.5 weibull 4 777", False),
                                       ("law brittle", True)])
def test_screen_2d_bar_same_as_each_bond(make_lmp, dargs, two):
    nsteps = 300
    a, b = run_both(make_lmp, scene_2d(dargs, two), 2, nsteps)
    print(f"2D {dargs}{' two materials' if two else ''}: broken (tension, shear, flaw) {a['counts']}")
    assert two or a["counts"][2] > 0
    assert_same(a, b, min_breaks=50)


@pytest.mark.parametrize("dargs,push,two", [
    ("law brittle", False, False),
    ("law brittle weibull 6 12345", False, False),
    ("law softening G_f 0.5 weibull 6 12345", False, False),
    ("law brittle", True, False),
    ("law brittle weibull 8 99", False, True),
])
def test_screen_3d_block_same_as_each_bond(make_lmp, dargs, push, two):
    nsteps = 240
    a, b = run_both(make_lmp, scene_3d(dargs, nsteps, push, two), 3, nsteps)
    print(f"3D {dargs} {'push' if push else 'pull'}{' two materials' if two else ''}: "
          f"broken (tension, shear, flaw) {a['counts']}")
    assert a["counts"][2] > 0
    if push:
        assert a["counts"][1] > 0, "no bond broke in shear"
    assert_same(a, b, min_breaks=50)


def scene_2d_slow(dargs):
    """The 40 x 12 bar pulled quasi-statically: its end columns move apart at constant speed,
    so the stress crosses the strength by a small step at every step (the elastic wave
    crosses the bar about 40 times before the first break). The steps before the breaks, and
    between them, are those the quick whole-rank test (nothing near failure anywhere) may
    skip: a test 5 % too generous delays breaks and fails here (checked; 0.2 % does not, as
    the bonds' plane criterion sits a little inside the gauge bound the test uses)."""
    n = (40, 12)
    length = (n[0] - 1) * DX
    rate = 1e6 / E_MOD / 250e-6        # sigma_t = 1 MPa reached after about 250 us
    v = 0.5 * rate * length
    text = bar_2d(n, 1) + f"""pair_style gpd/bond {H!r}
pair_coeff * * {gpdtest.ROCK_FILE} granite
timestep {time_step(2)!r}
region rlo block INF {2.5 * DX!r} INF INF INF INF units box
region rhi block {length - 2.5 * DX!r} INF INF INF INF INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
velocity all ramp vx {-v!r} {v!r} x 0.0 {length!r} units box
fix nve all nve
fix d all gpd/damage sigma_t 1e6 {dargs}
fix hold ends setforce 0.0 0.0 0.0
"""
    return text


@pytest.mark.parametrize("dargs", ["law brittle", "law brittle weibull 6 12345", "law softening G_f 0.5",
                                   "law brittle smooth yes"])
def test_screen_2d_slow_pull_same_as_each_bond(make_lmp, dargs):
    nsteps = 6000
    a, b = run_both(make_lmp, scene_2d_slow(dargs), 2, nsteps)
    print(f"2D slow pull {dargs}: broken (tension, shear, flaw) {a['counts']}")
    assert_same(a, b, min_breaks=20)


def test_error_screen_value(make_lmp):
    gpdtest.expect_error(make_lmp, gpdtest.block_input(2, (6, 6), gpdtest.ROCK_FILE, material="granite")
                         + "fix d all gpd/damage screen maybe\n", r"screen must be yes or no \(got 'maybe'\)")


# ---- 2 MPI ranks: bounds that migrate -------------------------------------------------

DRIFT = 100.0


def test_screen_two_ranks_drifting_strip(tmp_path):
    """A strip periodic in x drifts at 100 m/s across the boundary of the two sub-domains
    (split along x) while it is pulled apart in y; atoms are re-sorted every 10 steps.
    screen yes and no on 2 ranks agree bitwise, and with screen yes on 1 rank in the
    damage, the intact-bond counts and the broken counts."""
    n = (30, 16)
    nsteps = 400
    data = gpdtest.write_block_data(tmp_path / "strip.data", 2, n, DX, (True, False, False))
    ly = (n[1] - 1) * DX
    v = ramp_speed(1e6, 2, 2.0)
    text = gpdtest.plugin_header() + gpdtest.block_input(
        2, n, gpdtest.ROCK_FILE, material="granite", dx=DX, rho=RHO, periodic=(True, False, False),
        data_file=data.name) + f"""
timestep {time_step(2)!r}
atom_modify sort 10 0.0
velocity all ramp vy {-v!r} {v!r} y 0.0 {ly!r} units box
velocity all set {DRIFT} NULL NULL sum yes units box
fix nve all nve
fix d all gpd/damage screen ${{screen}} sigma_t 1e6 weibull 5 4242 flaw 0.012 0.0075 0.018 0.0075
compute nb all gpd/atom nbond
variable ft equal f_d[1]
variable fs equal f_d[2]
variable ff equal f_d[3]
run {nsteps}
print "COUNTS ${{ft}} ${{fs}} ${{ff}}"
write_dump all custom final.dump id xu y vx vy f_d c_nb modify sort id format float %.17g
"""
    res = {}
    for np_, screen in ((2, "yes"), (2, "no"), (1, "yes")):
        wd = tmp_path / f"np{np_}_{screen}"
        wd.mkdir()
        (wd / data.name).write_text(data.read_text())
        (wd / "in.strip").write_text(text)
        r = gpdtest.run_lmp("in.strip", wd, nprocs=np_, timeout=180, variables={"screen": screen})
        log = gpdtest.log_text(wd / "log.lammps") if (wd / "log.lammps").exists() else ""
        assert r.returncode == 0, f"np {np_} screen {screen}:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
        assert "ERROR" not in r.stdout + log
        if np_ == 2:
            assert "2 by 1 by 1 MPI processor grid" in log
        counts = [float(w) for w in [l for l in log.splitlines() if l.startswith("COUNTS")][-1].split()[1:]]
        res[(np_, screen)] = (counts, gpdtest.read_dump(wd / "final.dump"))
    (c2y, d2y), (c2n, d2n), (c1y, d1y) = res[(2, "yes")], res[(2, "no")], res[(1, "yes")]
    print(f"strip: broken (tension, shear, flaw) {c2y}; drift {DRIFT * nsteps * time_step(2) / DX:.1f} dx")
    assert DRIFT * nsteps * time_step(2) > 2 * DX        # layers crossed the sub-domain boundary
    assert c2y[0] + c2y[1] >= 50 and c2y[2] > 0
    assert c2y == c2n
    assert np.array_equal(d2y, d2n), "screen yes and no differ on 2 ranks"
    assert c1y == c2y
    assert np.array_equal(d1y[:, 5:7], d2y[:, 5:7]), "damage or intact-bond counts differ between 1 and 2 ranks"


@pytest.mark.parametrize("dim,extra", [(2, "plane strain"), (2, "plane stress law neohookean"), (3, ""),
                                       (3, "law neohookean")])
def test_stresses_read_from_the_pair_are_the_law_s(make_lmp, dim, extra):
    """fix gpd/damage reads the Cauchy stresses the pair kept from its own evaluation of the law
    (pass 2); compute gpd/atom gives them too. Without the fix the compute evaluates the law
    itself from F: the two must be the same bits, on a block twisted and stretched well into
    the non-linear range (strain 1 %: the strength is raised so that nothing breaks)."""
    n = (9, 7) if dim == 2 else (6, 5, 4)
    lattice = "sq" if dim == 2 else "sc"
    zr = "-0.5 0.5" if dim == 2 else f"0 {n[2] - 1}"
    results = []
    for with_fix in (False, True):
        lmp = make_lmp()
        lmp.commands_string(gpdtest.plugin_header() + f"""units si
dimension {dim}
boundary s s {'p' if dim == 2 else 's'}
atom_style atomic
atom_modify map array
lattice {lattice} {DX!r}
region box block 0 {n[0] - 1} 0 {n[1] - 1} {zr}
create_box 1 box
create_atoms 1 box
mass * {RHO * DX ** dim!r}
pair_style gpd/bond {H!r} {extra}
pair_coeff * * {gpdtest.ROCK_FILE} granite
timestep {0.5 * time_step(dim)!r}
fix nve all nve
{'fix d all gpd/damage sigma_c 1e12 sigma_t 1e11' if with_fix else ''}
compute s all gpd/atom sxx syy szz sxy sxz syz
run 0 post no
variable ux atom 0.01*x+0.004*y
variable uy atom -0.006*x+0.003*y
displace_atoms all move v_ux v_uy 0 units box
run 5 post no
""")
        ids, order = gpdtest.sorted_ids(lmp)
        results.append(np.array(lmp.numpy.extract_compute("s", LMP_STYLE_ATOM, 2))[:len(ids)][order].copy())
    assert np.abs(results[0]).max() > 1e8      # non-linear range: 1 % strain of granite
    assert np.array_equal(results[0], results[1]), "the pair's stresses differ from the law's"
