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
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
N, WAVELENGTH = 200, 100


def thin_input(kind, mat):
    """A periodic strip, rod or plate of N particles along x."""
    if kind.startswith("strip"):
        plane = kind.split("_")[1]
        return f"""units si
dimension 2
boundary p f p
atom_style atomic
atom_modify map array
lattice sq {DX!r}
region box block 0 {N} -4 4 -0.5 0.5
create_box 1 box
region row block 0 {N} -0.1 0.1 -0.5 0.5
create_atoms 1 region row
mass * {RHO * DX ** 2!r}
pair_style gpd/bond {1.5 * DX!r} plane {plane}
pair_coeff * * {mat} testrock
"""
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
