"""Large compression: the neo-Hookean law stays stable to 50 % strain, St Venant-Kirchhoff
collapses and the run stops with an ERROR that names the cause (loud failure).

Scene: a block that fills a periodic box, 16 x 8 particles (2D plane strain) or 12 x 7 x 7
(3D), dx = 1 mm, h = 1.5 dx, E = 50 GPa, nu = 0.25, rho = 2500 kg/m^3.  ``fix deform x scale
0.5 remap x`` shortens the box, and with it the block, uniformly to half its length over
4000 steps of 0.5 times the stable time step (eq. 15): uniaxial strain, F = diag(a, 1, 1)
with the stretch a from 1 to 0.5 (nominal strain 50 %).  White-noise velocities of
0.01 m/s at the start excite every mode of the lattice, so an unstable state shows itself.

Expectation (compressible neo-Hookean, doc/theory.rst eq. 10d, uniaxial strain):
    sigma_xx = mu (a - 1/a) + lambda ln a / a,  sigma_yy = sigma_zz = lambda ln a / a,
    W = mu/2 (a^2 - 1 - 2 ln a) + lambda/2 (ln a)^2   per reference volume.
With ``law neohookean`` the mean Cauchy sigma_xx (compute gpd/atom) must grow in magnitude at
every sample and match sigma_xx(a) within 1 % down to a = 0.5, sigma_yy within 1 % of
|sigma_xx|; pe must stay within 1 % of W V, and ke below 1e-3 of pe (no collapse, energy
bounded).  (The stress and pe are those of the last force evaluation, one box step before
the box length read afterwards.)  With the default ``law svk`` (P11 = (lambda + 2 mu) a (a^2 - 1)/2 peaks at
a = 1/sqrt(3), 42 % strain) the lattice collapses before 50 % and the run must stop with a
pair gpd/bond ERROR that names the cause and the remedy ('law neohookean').  Each case runs
in a few seconds.
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
NSTEPS, NSAMPLE = 4000, 20
TOL = 0.01


def scene(make_lmp, testrock, dim, law, tmp_path):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    n = (16, 8) if dim == 2 else (12, 7, 7)
    lmp = make_lmp(log=tmp_path / f"log.{law}.{dim}d")
    lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO, periodic=(True, True, True),
                                            pair_options=f"law {law}"))
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, dim)
    lmp.command(f"timestep {0.5 * gpdtest.stable_dt(1.5 * DX, cp)!r}")
    lmp.command("fix nve all nve")
    lmp.command("compute s all gpd/atom sxx syy")
    lmp.command("thermo_style custom step pe ke lx")
    lmp.command("run 0")
    ids, order = gpdtest.sorted_ids(lmp)
    rng = np.random.default_rng(3)
    vel = 0.01 * rng.standard_normal((len(ids), dim))
    vel -= vel.mean(axis=0)
    lmp.numpy.extract_atom("v")[order, :dim] = vel
    lmp.command("fix squeeze all deform 1 x scale 0.5 remap x")
    return lmp, len(ids)


def analytic(a):
    lam, mu = gpdtest.lame(E_MOD, NU)
    sxx = mu * (a - 1.0 / a) + lam * math.log(a) / a
    syy = lam * math.log(a) / a
    w = 0.5 * mu * (a * a - 1.0 - 2.0 * math.log(a)) + 0.5 * lam * math.log(a) ** 2
    return sxx, syy, w


@pytest.mark.parametrize("dim", [2, 3])
def test_neohookean_stable_to_half_length(make_lmp, testrock, tmp_path, dim):
    lmp, natoms = scene(make_lmp, testrock, dim, "neohookean", tmp_path)
    vol = natoms * DX ** dim          # reference volume (2D: per metre of thickness)
    lx0 = lmp.get_thermo("lx")
    prev, worst = 0.0, 0.0
    chunk = NSTEPS // NSAMPLE
    for k in range(NSAMPLE):
        lmp.command(f"run {chunk} start 0 stop {NSTEPS} pre {'yes' if k == 0 else 'no'} post no")
        a = lmp.get_thermo("lx") / lx0
        # the stress and pe are those of the last force evaluation, one box step before
        a_force = a + 0.5 / NSTEPS
        s = gpdtest.compute_array(lmp, "s", 2)
        sxx, syy = s[:, 0].mean(), s[:, 1].mean()
        ref_xx, ref_yy, w = analytic(a_force)
        pe, ke = lmp.get_thermo("pe"), lmp.get_thermo("ke")
        err = abs(sxx / ref_xx - 1.0)
        worst = max(worst, err)
        assert sxx < prev, f"stress not monotone at a = {a:.3f}: {sxx:.4g} after {prev:.4g}"
        prev = sxx
        assert err < TOL, f"a = {a:.3f}: sigma_xx {sxx:.5g} vs {ref_xx:.5g}"
        assert abs(syy - ref_yy) < TOL * abs(ref_xx), f"a = {a:.3f}: sigma_yy {syy:.5g} vs {ref_yy:.5g}"
        assert abs(pe / (w * vol) - 1.0) < TOL, f"a = {a:.3f}: pe {pe:.5g} vs W V {w * vol:.5g}"
        assert ke < 1e-3 * pe, f"a = {a:.3f}: ke {ke:.3g} vs pe {pe:.3g}"
    assert abs(a - 0.5) < 1e-9
    print(f"neohookean {dim}D to a = {a:.3f}: sigma_xx {sxx / 1e9:.3f} GPa (analytic {ref_xx / 1e9:.3f}), "
          f"worst error {100 * worst:.3g} %, pe / W V - 1 = {pe / (w * vol) - 1:.2e}, ke/pe {ke / pe:.1e}")


@pytest.mark.parametrize("dim", [2, 3])
def test_svk_collapse_stops_with_error(make_lmp, testrock, tmp_path, dim):
    lmp, _ = scene(make_lmp, testrock, dim, "svk", tmp_path)
    lx0 = lmp.get_thermo("lx")
    chunk = NSTEPS // NSAMPLE
    a = 1.0
    with pytest.raises(Exception) as info:
        for k in range(NSAMPLE):
            lmp.command(f"run {chunk} start 0 stop {NSTEPS} pre {'yes' if k == 0 else 'no'} post no")
            a = lmp.get_thermo("lx") / lx0
    msg = str(info.value)
    print(f"svk {dim}D: last sample a = {a:.3f}; {msg[:200]}")
    assert "ERROR" in msg and "pair gpd/bond" in msg, msg
    assert "law neohookean" in msg, msg
    assert a < 1.0 / math.sqrt(3.0) + 0.05           # only past the SVK stress peak
