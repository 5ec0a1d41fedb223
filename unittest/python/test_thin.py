"""Thin particles (theory §2.4, eqs. 6a-6c): strips one particle wide are bars, plates one
particle thick are membranes.

Scene: a strip of one row of particles (2D, plane strain and plane stress), a rod of one line
of particles (3D) and a plate of one layer (3D, periodic in its plane), dx = 1 mm, h = 1.5 dx,
periodic along x so that every particle is equivalent.  No bond is broken, so each particle's
bonds span fewer directions than the dimension: before eqs. 6a-6c such particles were free
fragments, carried no stress, and a strip had no stiffness at all.  A standing wave u_x =
a sin(k X) (lambda = 100 dx, strain amplitude 1e-5) is an exact eigenvector of the periodic
chain; the zero crossings of its amplitude give the wave speed.

Expectation (independent of the code): the bar and plate wave speeds of elasticity,
sqrt(E' / rho) with E' = E / (1 - nu^2) for a strip in plane strain (its out-of-plane strain is
held) and for a plate (plane stress, in-plane uniaxial strain), E' = E for a strip in plane
stress and for a rod; within 1 % (the P-wave target of the solid).  The law of eqs. 6b-6c is
conservative: velocity Verlet keeps the energy of a harmonic mode to within (omega dt)^2 / 4
of it (its shadow energy), and pe + ke must stay within 1.1 times that bound.

On 1 and 2 ranks (the strip, the plate, and a block with a thin tail whose block particles
have thin ghost partners) the runs agree exactly: the thin flags migrate with their atoms and
reach the ghosts (without their communication the tailed block differs by 0.7 of its motion).
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
N, WAVELENGTH = 200, 100


def strip_input(mat, plane, ytop=4, block=""):
    """2D, periodic in x: one row of N particles at y = 0 (and the atoms of `block`)."""
    return f"""units si
dimension 2
boundary p f p
atom_style atomic
atom_modify map array
lattice sq {DX!r}
region box block 0 {N} -4 {ytop} -0.5 0.5
create_box 1 box
region row block 0 {N} -0.1 0.1 -0.5 0.5
create_atoms 1 region row
{block}mass * {RHO * DX ** 2!r}
pair_style gpd/bond {1.5 * DX!r} plane {plane}
pair_coeff * * {mat} testrock
"""


def thin_input(kind, mat):
    """A periodic strip, rod or plate of N particles along x."""
    if kind.startswith("strip"):
        return strip_input(mat, kind.split("_")[1])
    bnd, ylo, yhi = ("p f f", -4, 4) if kind == "rod" else ("p p f", 0, 8)
    yrow = "-0.1 0.1" if kind == "rod" else f"0 {yhi}"
    return f"""units si
dimension 3
boundary {bnd}
atom_style atomic
atom_modify map array
lattice sc {DX!r}
region box block 0 {N // 2 if kind == 'plate' else N} {ylo} {yhi} -4 4
create_box 1 box
region row block 0 {N // 2 if kind == 'plate' else N} {yrow} -0.1 0.1
create_atoms 1 region row
mass * {RHO * DX ** 3!r}
pair_style gpd/bond {1.5 * DX!r}
pair_coeff * * {mat} testrock
"""


def expected_speed(kind):
    modulus = E_MOD / (1.0 - NU * NU) if kind in ("strip_strain", "plate") else E_MOD
    return math.sqrt(modulus / RHO)


@pytest.mark.parametrize("kind", ["strip_strain", "strip_stress", "rod", "plate"])
def test_thin_body_carries_its_waves(make_lmp, testrock, kind):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    lmp.commands_string(thin_input(kind, mat))
    dim = 2 if kind.startswith("strip") else 3
    c_ref = expected_speed(kind)
    dt = 0.5 * gpdtest.stable_dt(1.5 * DX, c_ref)
    lmp.command(f"timestep {dt!r}")
    lmp.command("fix nve all nve")
    lmp.command("compute kind all gpd/atom fragment thin")
    lmp.command("run 0")
    kinds = gpdtest.compute_array(lmp, "kind", 2)
    assert np.all(kinds[:, 0] == 0.0), "thin particles are not free fragments"
    assert np.all(kinds[:, 1] == 1.0), "every particle of the body is thin"
    X = gpdtest.atom_array(lmp, "x", dim)
    cells = N // 2 if kind == "plate" else N
    lam = WAVELENGTH * DX
    k, amp, s = gpdtest.impose_standing_wave(lmp, X, lam)
    lmp.command("run 0 post no")
    e0 = lmp.get_thermo("pe") + lmp.get_thermo("ke")
    assert e0 > 0.0, "the strain of the wave stores energy"

    nsteps = int(1.9 * lam / c_ref / dt)
    every = 2
    times, q, drift = [0.0], [amp], 0.0
    for i in range(1, nsteps // every + 1):
        lmp.command(f"run {every} pre no post no")
        x = gpdtest.atom_array(lmp, "x", dim)
        ux = x[:, 0] - X[:, 0]
        ux -= (cells * DX) * np.rint(ux / (cells * DX))
        times.append(i * every * dt)
        q.append(np.dot(ux, s) / np.dot(s, s))
        drift = max(drift, abs(lmp.get_thermo("pe") + lmp.get_thermo("ke") - e0))
    times, q = np.array(times), np.array(q)
    crossings, half_period = gpdtest.zero_crossings(times, q)
    assert len(crossings) >= 3, f"only {len(crossings)} zero crossings: the body does not oscillate"
    c = lam / (2.0 * half_period)
    err = c / c_ref - 1.0
    print(f"{kind}: c = {c:.2f} m/s, expected {c_ref:.2f} m/s ({err:+.3%}); energy drift {drift / e0:.2e} of the "
          f"wave's, bound (omega dt)^2 / 4 = {0.25 * (c_ref * k * dt) ** 2:.2e}")
    assert abs(err) < 0.01, f"wave speed error {err:+.3%}"
    omega_dt = c_ref * k * dt
    assert drift <= 1.1 * 0.25 * omega_dt ** 2 * e0, f"energy drift {drift / e0:.2e}, bound {0.25 * omega_dt ** 2:.2e}"


def tailed_block_input(mat):
    """2D, periodic in x: a row of N particles with a block of 6 more rows on its first half,
    so the row is thin (a bar) beyond the block and rock inside it; the two ranks split x in
    the middle, where block particles have thin partners among their ghosts."""
    return strip_input(mat, "strain", ytop=12, block=f"region blk block 0 {N // 2} 0.9 6.1 -0.5 0.5\n"
                                                    "create_atoms 1 region blk\n")


@pytest.mark.parametrize("kind", ["strip_strain", "plate", "tailed_block"])
def test_thin_body_is_the_same_on_two_ranks(tmp_path, testrock, kind):
    """The thin flags migrate with their atoms and reach the ghost atoms: the strip (2D bar),
    the plate (3D membrane) and a block with a thin tail (block particles with thin partners:
    their hourglass terms skip those bonds), with the standing wave plus a drift of 100 m/s
    along x (atoms cross the periodic boundary and migrate between the ranks, which split x),
    300 steps on 1 and 2 ranks: positions and velocities within 1e-10 of the wave's
    displacement and velocity scales (as test_mpi.py; with the same IDs, exactly equal)."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    c_ref = expected_speed("strip_strain" if kind == "tailed_block" else kind)
    dt = 0.5 * gpdtest.stable_dt(1.5 * DX, c_ref)
    k = 2.0 * math.pi / (WAVELENGTH * DX)
    # IDs in spatial order on any number of ranks (create_atoms numbers per rank), so that the
    # bonds are summed in the same order and the runs agree to round-off
    scene = tailed_block_input(mat) if kind == "tailed_block" else thin_input(kind, mat)
    text = gpdtest.plugin_header() + scene + f"""
reset_atoms id sort yes
timestep {dt!r}
fix nve all nve
run 0
variable ux atom {1e-5 / k!r}*sin({k!r}*x)
displace_atoms all move v_ux 0 0 units box
velocity all set 100.0 0 0 units box
write_dump all custom start.dump id x y z modify sort id format float %.17g
run 300
write_dump all custom end.dump id xu yu zu vx vy vz modify sort id format float %.17g
"""
    runs = gpdtest.run_on_ranks(tmp_path, text)
    assert "2 by 1 by 1 MPI processor grid" in runs[2][2], "the 2-rank run did not split x"
    (s1, e1), (s2, e2) = [(gpdtest.read_dump(runs[n][0] / "start.dump"), gpdtest.read_dump(runs[n][0] / "end.dump"))
                          for n in (1, 2)]
    assert np.array_equal(s1, s2)        # the same IDs at the same places
    u = e1[:, 1:4] - s1[:, 1:4]
    u[:, 0] -= 100.0 * 300 * dt
    vel = e1[:, 4:7].copy()
    vel[:, 0] -= 100.0
    assert 100.0 * 300 * dt > DX and np.max(np.abs(u)) > 1e-9    # it migrated and it deformed
    dx_rel = np.max(np.abs(e1[:, 1:4] - e2[:, 1:4])) / np.max(np.abs(u))
    dv_rel = np.max(np.abs(e1[:, 4:7] - e2[:, 4:7])) / np.max(np.abs(vel))
    print(f"{kind} 1 vs 2 ranks: max rel diff positions {dx_rel:.1e}, velocities {dv_rel:.1e}")
    assert dx_rel < 1e-10 and dv_rel < 1e-10
