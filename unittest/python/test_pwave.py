"""Plane P-wave speed in a fully periodic bar (uniaxial strain).

Scene: a 2D bar of 200 x 8 particles (dx = 1 mm, h = 1.5 dx) periodic in x and y, so
every particle column is equivalent and a wave along x is in uniaxial strain; plane
strain and plane stress are both run.  (8 rows, not 4: a periodic length must exceed
twice the bond cutoff, 2 * 2h = 6 dx.)  A 3D bar of 48 x 7 x 7 particles, periodic in
all directions, is the 3D case.  Bonds are created on the lattice (``run 0``), then a
standing wave u_x = a sin(k X), k = 2 pi / lambda, lambda = 100 dx (2D) or 48 dx (3D)
(at least 40 spacings), strain amplitude a k = 1e-5, is imposed with zero velocity.
By translation symmetry this is an exact eigenvector of the discrete periodic system
(longitudinal polarisation), so its amplitude q(t) = sum u_x sin(kX) / sum sin^2(kX)
oscillates as cos(omega t).

Measurement: the zero crossings of q(t) (sampled every 2 steps, linear interpolation,
which is accurate because q has no curvature at a crossing) give the half period
T/2; c = omega / k = lambda / T.

Expectation: c = sqrt((lambda + 2 mu) / rho) computed here from E, nu, rho
(2D plane stress: lambda* = 2 lambda mu / (lambda + 2 mu)), within 1 % (target of the
brief).  The velocity-Verlet frequency error (omega dt)^2/24 ~ 4e-5 is negligible; the
spatial dispersion at lambda >= 40 dx is the method's error being checked.
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
TOL = 0.01


def wave_speed(make_lmp, testrock, dim, plane, n, wavelength_cells):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    opts = f"plane {plane}" if dim == 2 else ""
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO,
                                            periodic=(True, True, True), pair_options=opts))
    c_ref = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim, plane)
    dt = 0.8 * gpdtest.stable_dt(1.5 * DX, c_ref)      # below the stable step (eq. 15)
    lmp.command(f"timestep {dt!r}")
    lmp.command("fix nve all nve")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", dim)
    assert len(X) == np.prod(n)

    lam = wavelength_cells * DX
    k, amp, s = gpdtest.impose_standing_wave(lmp, X, lam)

    period_steps = lam / c_ref / dt
    nsteps = int(1.9 * period_steps)
    every = 2
    times, q = [0.0], [amp]
    lmp.command(f"run {every} post no")
    for i in range(1, nsteps // every + 1):
        if i > 1:
            lmp.command(f"run {every} pre no post no")
        x = gpdtest.atom_array(lmp, "x", dim)
        ux = x[:, 0] - X[:, 0]
        ux -= (n[0] * DX) * np.rint(ux / (n[0] * DX))   # periodic wrap
        times.append(i * every * dt)
        q.append(np.dot(ux, s) / np.dot(s, s))
    times, q = np.array(times), np.array(q)

    crossings, half_period = gpdtest.zero_crossings(times, q)
    assert len(crossings) >= 3, f"only {len(crossings)} zero crossings"
    # the first crossing is at T/4 for q(0) = amp, q'(0) = 0
    assert abs(crossings[0] - 0.5 * half_period) < 0.02 * half_period
    c = lam / (2.0 * half_period)
    # amplitude stays (no damping, linear regime)
    assert np.max(np.abs(q)) < 1.01 * amp
    return c, c_ref


@pytest.mark.parametrize("plane", ["strain", "stress"])
def test_pwave_speed_2d(make_lmp, testrock, plane):
    c, c_ref = wave_speed(make_lmp, testrock, 2, plane, (200, 8), 100)
    err = c / c_ref - 1.0
    print(f"2D plane {plane}: c = {c:.2f} m/s, expected {c_ref:.2f} m/s, error {err:+.3%}")
    assert abs(err) < TOL, f"c_p error {err:+.3%}"


def test_pwave_speed_3d(make_lmp, testrock):
    c, c_ref = wave_speed(make_lmp, testrock, 3, "strain", (48, 7, 7), 48)
    err = c / c_ref - 1.0
    print(f"3D: c = {c:.2f} m/s, expected {c_ref:.2f} m/s, error {err:+.3%}")
    assert abs(err) < TOL, f"c_p error {err:+.3%}"
