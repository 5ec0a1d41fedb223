"""Energy: the force is the exact gradient of the pair energy, and pe + ke is conserved.

1. Free vibration (no viscosity).  Scene: a free 2D plane-strain strip of 40 x 10
   particles, dx = 1 mm, h = 1.5 dx, E = 50 GPa, nu = 0.25.  Bonds are made at rest,
   then the velocity field of the fundamental longitudinal mode,
   v_x = v0 sin(pi/2 (x - xc)/(Lx/2)), v0 = 0.5 m/s (zero momentum, strains ~1e-4),
   starts a free vibration.  fix nve, 10^4 steps (~50 periods) at the default-safety
   stable step dt = 0.3 h / (c_p sqrt(1 + c_hg/4)) (doc/theory.rst eq. 15, c_hg = 1,
   computed here) and at safety 0.2; pe + ke is sampled every 10 steps.
   Expectation: velocity Verlet on a conservative force keeps pe + ke constant up to a
   bounded fluctuation of relative size ~(omega dt)^2/4 for the excited mode (~2e-4
   at the default step for this strip; the error grows as 1/N^2 for smaller blocks),
   with no secular drift: max |E(t) - E(0)| < 1e-3 * (peak pe), target of the brief;
   the error ratio between the two steps must be the O(dt^2) value 2.25 (+-20 %), and
   the last quarter of the run no worse than the first.  Linear momentum: internal
   bond forces are pairwise antisymmetric, so |sum f| is round-off relative to
   sum |f| (< 1e-12) and the total momentum stays at its initial zero
   (|P| < 1e-10 sum m|v|).

2. Exact gradient.  Small 2D/3D blocks with a random displacement field (1e-3 dx),
   both kernels, hourglass 0 / 1 / 3, plane strain and stress.  Central finite
   differences of pe with step 1e-6 dx must reproduce -f: the truncation error is
   ~(step)^2 and the round-off ~1e-16 pe / step, i.e. < 1e-8 of max |f| (measured
   ~5e-10); target 1e-6.  Also across an interface of two materials (different E,
   density and particle volume), where the forces must still sum to zero.

3. Viscosity dissipates energy and conserves momentum.

4. Stability: white-noise velocities at the default stable step stay bounded for
   both kernels and hourglass 0, 1, 4.  Ten times that step (3 times the limit of
   stability, eq. 15 with C = 1) is refused at the setup of the run with an ERROR that
   gives the factor and the step to use (above 2 times the limit every white-noise run
   blew up).  A step inside the warned band that still blows up (1.2 times the limit with
   hourglass 4) must stop during the run with an ERROR that names the atom and says to
   reduce the timestep, not go on with NaN or a shattered body.
"""

import math
import re

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3


def free_vibration(make_lmp, testrock, safety, n=(40, 10), every=10, nsteps=10000):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(2, n, mat, dx=DX, rho=RHO))
    h = 1.5 * DX
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, 2, "strain")
    dt = gpdtest.stable_dt(h, cp, 1.0, safety)     # doc/theory.rst eq. 15, hourglass 1
    lmp.command(f"timestep {dt!r}")
    lmp.command("fix nve all nve")
    lmp.command("thermo_style custom step pe ke etotal")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", 2)
    xc = X[:, 0].mean()
    half = 0.5 * np.ptp(X[:, 0])
    v0 = 0.5
    ids, order = gpdtest.sorted_ids(lmp)
    vel = np.zeros((len(X), 2))
    vel[:, 0] = v0 * np.sin(0.5 * math.pi * (X[:, 0] - xc) / half)
    lmp.numpy.extract_atom("v")[order, :2] = vel
    m = RHO * DX ** 2
    e0 = 0.5 * m * np.sum(vel ** 2)      # pe = 0 in the reference state

    energy, pe_hist = [], []
    lmp.command(f"run {every} post no")
    for i in range(nsteps // every):
        if i:
            lmp.command(f"run {every} pre no post no")
        pe, ke = lmp.get_thermo("pe"), lmp.get_thermo("ke")
        energy.append(pe + ke)
        pe_hist.append(pe)
    assert lmp.get_thermo("step") == nsteps
    peak_pe = max(pe_hist)
    assert peak_pe > 0.5 * e0         # the block really vibrates
    dev = np.abs(np.array(energy) - e0) / peak_pe
    quarter = len(dev) // 4

    f = gpdtest.atom_array(lmp, "f", 2)
    vv = gpdtest.atom_array(lmp, "v", 2)
    fsum = np.abs(f.sum(axis=0)).max() / np.abs(f).sum()
    psum = np.abs((m * vv).sum(axis=0)).max() / (m * np.abs(vv).sum())
    # Verlet estimate for the fundamental longitudinal mode of the free strip
    # (length 40 dx, plane-strain bar speed sqrt(E / ((1 - nu^2) rho))): (omega dt)^2 / 4
    omega = math.pi * math.sqrt(E_MOD / ((1 - NU ** 2) * RHO)) / (n[0] * DX)
    return dict(dev=dev.max(), first=dev[:quarter].max(), last=dev[-quarter:].max(),
                fsum=fsum, psum=psum, verlet=(omega * dt) ** 2 / 4)


def test_free_vibration_energy_and_momentum(make_lmp, testrock):
    """Default safety 0.3 and 0.2: bounded O(dt^2) fluctuation below 1e-3 of peak pe."""
    res = {c: free_vibration(make_lmp, testrock, c) for c in (0.3, 0.2)}
    for c, r in res.items():
        print(f"safety {c}: max |dE|/peak pe = {r['dev']:.2e} (Verlet estimate "
              f"{r['verlet']:.1e}; first/last quarter {r['first']:.2e}/{r['last']:.2e}), "
              f"|sum f|/sum|f| = {r['fsum']:.1e}, |P|/sum m|v| = {r['psum']:.1e}")
        assert r["dev"] < 1e-3, f"energy error {r['dev']:.3e} of peak pe at safety {c}"
        # no secular drift: the last quarter of the run is no worse than the first
        assert r["last"] < 1.2 * r["first"]
        assert r["fsum"] < 1e-12
        assert r["psum"] < 1e-10
    # the error is the integrator's O(dt^2): ratio (0.3/0.2)^2 = 2.25
    ratio = res[0.3]["dev"] / res[0.2]["dev"]
    assert 1.8 < ratio < 2.7, f"energy error ratio {ratio:.2f}, expected ~2.25 for O(dt^2)"


def fd_check(make_lmp, testrock, dim, n, pair_options, seed, two_materials=False):
    lmp = make_lmp()
    if two_materials:
        mat = testrock(rho=RHO, E=E_MOD, nu=NU,
                       extra_lines=["softrock 1600 6e9 0.3 30e6 8 1 0.5"])
        text = gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO, pair_options=pair_options,
                                   ntypes=2).replace("testrock testrock", "testrock softrock")
        lmp.commands_string(text)
        lmp.command(f"mass 2 {1.5 * 1600 * DX ** dim!r}")
        lmp.command(f"region right block {n[0] // 2} INF INF INF INF INF")
        lmp.command("set region right type 2")
    else:
        mat = testrock(rho=RHO, E=E_MOD, nu=NU)
        lmp.commands_string(gpdtest.block_input(dim, n, mat, dx=DX, rho=RHO,
                                                pair_options=pair_options))
    lmp.command("thermo_style custom step pe")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", dim)
    rng = np.random.default_rng(seed)
    x = X + 1e-3 * DX * rng.standard_normal(X.shape)
    gpdtest.set_positions(lmp, x)
    lmp.command("run 0")
    f = gpdtest.atom_array(lmp, "f", dim)
    fscale = np.abs(f).max()
    assert fscale > 0.0
    step = 1e-6 * DX
    worst = 0.0
    for i in rng.choice(len(X), size=6, replace=False):
        for d in range(dim):
            e = []
            for s in (+1, -1):
                xp = x.copy()
                xp[i, d] += s * step
                gpdtest.set_positions(lmp, xp)
                lmp.command("run 0")
                e.append(lmp.get_thermo("pe"))
            fd = -(e[0] - e[1]) / (2 * step)
            worst = max(worst, abs(fd - f[i, d]) / fscale)
    # internal forces sum to zero (pairwise antisymmetric bond forces)
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum()
    return worst


@pytest.mark.parametrize("pair_options", ["kernel cubic hourglass 0",
                                          "kernel cubic hourglass 1",
                                          "kernel wendland hourglass 3 plane stress"])
def test_force_is_energy_gradient_2d(make_lmp, testrock, pair_options):
    worst = fd_check(make_lmp, testrock, 2, (8, 6), pair_options, 1)
    print(f"2D {pair_options}: max |f + dpe/dx| / max|f| = {worst:.1e}")
    assert worst < 1e-6


@pytest.mark.parametrize("pair_options", ["kernel cubic hourglass 1", "kernel wendland hourglass 0"])
def test_force_is_energy_gradient_3d(make_lmp, testrock, pair_options):
    worst = fd_check(make_lmp, testrock, 3, (4, 4, 4), pair_options, 2)
    print(f"3D {pair_options}: max |f + dpe/dx| / max|f| = {worst:.1e}")
    assert worst < 1e-6


@pytest.mark.parametrize("dim,n", [(2, (8, 6)), (3, (4, 4, 4))])
def test_force_is_energy_gradient_two_materials(make_lmp, testrock, dim, n):
    """Interface between materials of different E, density and particle volume: the
    bond terms (hourglass stiffness with the harmonic-mean modulus, V_i V_j factors)
    must still be the exact gradient of pe and sum to zero."""
    worst = fd_check(make_lmp, testrock, dim, n, "hourglass 1", 4, two_materials=True)
    print(f"{dim}D two materials: max |f + dpe/dx| / max|f| = {worst:.1e}")
    assert worst < 1e-6


def test_viscosity_dissipates_and_conserves_momentum(make_lmp, testrock):
    """viscosity 1.0 (comm_modify vel yes): the free strip of the vibration test loses
    energy (E(end) < 0.9 E(0)) and never gains more than the Verlet fluctuation
    (1e-3 of E(0)); linear momentum stays zero (|P| < 1e-10 sum m|v|) because the
    viscous bond force is central and antisymmetric."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    text = gpdtest.block_input(2, (40, 10), mat, dx=DX, rho=RHO, pair_options="viscosity 1.0")
    lmp.commands_string("comm_modify vel yes\n" + text)
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, 2, "strain")
    lmp.command(f"timestep {gpdtest.stable_dt(1.5 * DX, cp)!r}")
    lmp.command("fix nve all nve")
    lmp.command("run 0")
    X = gpdtest.atom_array(lmp, "x", 2)
    xc, half = X[:, 0].mean(), 0.5 * np.ptp(X[:, 0])
    ids, order = gpdtest.sorted_ids(lmp)
    vel = np.zeros((len(X), 2))
    vel[:, 0] = 0.5 * np.sin(0.5 * math.pi * (X[:, 0] - xc) / half)
    lmp.numpy.extract_atom("v")[order, :2] = vel
    m = RHO * DX ** 2
    e0 = 0.5 * m * np.sum(vel ** 2)
    energy = []
    lmp.command("run 20 post no")
    for i in range(100):
        if i:
            lmp.command("run 20 pre no post no")
        energy.append(lmp.get_thermo("pe") + lmp.get_thermo("ke"))
    energy = np.array(energy)
    vv = gpdtest.atom_array(lmp, "v", 2)
    psum = np.abs((m * vv).sum(axis=0)).max() / (m * np.abs(vv).sum())
    print(f"viscosity 1.0: E(end)/E(0) = {energy[-1] / e0:.3f}, |P|/sum m|v| = {psum:.1e}")
    assert energy[-1] < 0.9 * e0
    assert energy.max() < e0 * (1 + 1e-3)
    assert psum < 1e-10


def white_noise_run(make_lmp, testrock, kernel, hg, factor, nsteps):
    """2D periodic 16 x 16 block, random velocities (0.01 m/s, zero mean), dt = factor
    times the stable step of eq. 15; returns (E_end / E_0, exception or None)."""
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    lmp = make_lmp()
    lmp.commands_string(gpdtest.block_input(2, (16, 16), mat, dx=DX, rho=RHO,
                                            periodic=(True, True, True),
                                            pair_options=f"kernel {kernel} hourglass {hg}"))
    cp = gpdtest.p_wave_speed(RHO, E_MOD, NU, 2)
    lmp.command(f"timestep {factor * gpdtest.stable_dt(1.5 * DX, cp, hg, 1.0)!r}")
    lmp.command("fix nve all nve")
    lmp.command("thermo_style custom step pe ke")
    lmp.command("run 0")
    ids, order = gpdtest.sorted_ids(lmp)
    rng = np.random.default_rng(7)
    vel = 0.01 * rng.standard_normal((len(ids), 2))
    vel -= vel.mean(axis=0)
    lmp.numpy.extract_atom("v")[order, :2] = vel
    e0 = 0.5 * RHO * DX ** 2 * np.sum(vel ** 2)
    try:
        lmp.command(f"run {nsteps}")
    except Exception as exc:        # noqa: BLE001  (LAMMPS raises plain Exception)
        return math.inf, exc
    return (lmp.get_thermo("pe") + lmp.get_thermo("ke")) / e0, None


@pytest.mark.parametrize("kernel", ["cubic", "wendland"])
@pytest.mark.parametrize("hg", [0.0, 1.0, 4.0])
def test_default_step_is_stable_for_white_noise(make_lmp, testrock, kernel, hg):
    """White noise excites every mode, up to the highest frequency.  At the default
    safety C = 0.3 of the stable step (eq. 15) 2000 steps must stay bounded: energy
    within 10 % of the start (the Verlet fluctuation of the highest modes; measured
    1.00-1.03, while a run beyond the stability limit grows without bound)."""
    ratio, exc = white_noise_run(make_lmp, testrock, kernel, hg, 0.3, 2000)
    print(f"white noise, {kernel}, hourglass {hg}: E_end/E_0 = {ratio:.4f}")
    assert exc is None, str(exc)
    assert abs(ratio - 1.0) < 0.1


def test_far_too_large_step_is_refused_at_setup(make_lmp, testrock):
    """Ten times the default step (3 x the limit of stability): ERROR at the setup of the
    run, with the factor and the stable step to use (doc/pair_gpd_bond.rst, stability checks)."""
    with pytest.raises(Exception) as info:
        white_noise_run(make_lmp, testrock, "cubic", 1.0, 3.0, 3000)
    msg = str(info.value)
    assert "ERROR" in msg and "is 3 times the limit of stability" in msg, msg
    assert "set 'timestep' to at most the stable time step" in msg, msg


def test_blow_up_is_reported(make_lmp, testrock):
    """1.2 times the limit with hourglass 4 (only a WARNING at setup) blows up within a few
    dozen steps: the run must stop with an ERROR that names the atom and tells to reduce the
    timestep, not go on with NaN."""
    ratio, exc = white_noise_run(make_lmp, testrock, "cubic", 4.0, 1.2, 3000)
    assert exc is not None, f"no error; E_end/E_0 = {ratio}"
    msg = str(exc)
    assert "ERROR" in msg and "reduce the timestep" in msg and "has blown up" in msg, msg
    assert re.search(r"atom \d+ (moved|is inverted|has a non-finite)", msg), msg
