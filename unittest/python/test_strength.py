"""Strength of granite specimens from fix gpd/damage against the Hoek-Brown criterion the
material file gives (sigma_c 200 MPa, m_b 32, s 1, a 0.5; tension cut-off at the tip
s sigma_c / m_b = 6.25 MPa). Small versions of the validation runs of bench/strength,
run from the examples' own inputs (examples/compression, examples/brazilian):

* uniaxial compression, plane strain, 20 x 40 mm at dx 1 mm: peak within 5 % of sigma_c,
  and the specimen loses its strength after the peak (brittle failure);
* biaxial compression at sigma_3 = 0.1 sigma_c: peak sigma_1 within 7 % of the Hoek-Brown
  value sigma_3 + sigma_c sqrt(m_b sigma_3 / sigma_c + s);
* Brazilian disc, D = 40 mm at dx 1 mm: 2P/(pi D t) within 10 % of sigma_t, and the first
  damage close to the loaded diameter, away from the loading arcs.

Runtime about 20 s.
"""

import math

import numpy as np
import pytest

import gpdtest

SIGMA_C, M_B, S_HB = 200e6, 32.0, 1.0
SIGMA_T = S_HB * SIGMA_C / M_B
EXAMPLES = gpdtest.REPO / "examples"


def run_example(case, tmp_path, **variables):
    variables.setdefault("tag", "run")
    res = gpdtest.run_lmp(EXAMPLES / case / f"in.{case}", tmp_path, variables=variables, timeout=600)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    return np.loadtxt(tmp_path / f"{variables['tag']}.txt")


def hb_sigma1(s3):
    return s3 + SIGMA_C * math.sqrt(M_B * s3 / SIGMA_C + S_HB)


def test_uniaxial_compression_peak(tmp_path):
    h = run_example("compression", tmp_path, dx=1e-3, strain_end=0.0032)
    k = int(np.argmax(h[:, 2]))
    peak = h[k, 2]
    print(f"UCS 2D dx 1 mm: peak {peak / 1e6:.2f} MPa = {peak / SIGMA_C:.4f} sigma_c at strain "
          f"{h[k, 1]:.5f}; final stress {h[-1, 2] / 1e6:.1f} MPa; breaks {h[-1, 3]:.0f} tension, "
          f"{h[-1, 4]:.0f} shear")
    assert abs(peak / SIGMA_C - 1.0) < 0.05
    assert h[-1, 2] < 0.3 * peak, "the specimen must lose its strength after the peak"
    assert h[k, 1] < h[-1, 1] - 2e-4, "the peak must not be the end of the run"


def test_biaxial_compression_peak(tmp_path):
    s3 = 0.1 * SIGMA_C
    s1 = hb_sigma1(s3)
    h = run_example("compression", tmp_path, dx=1e-3, conf=s3, strain_end=1.25 * s1 / 69e9)
    peak = h[:, 2].max()
    print(f"biaxial 2D dx 1 mm, sigma_3 {s3 / 1e6:g} MPa: peak {peak / 1e6:.1f} MPa, Hoek-Brown "
          f"{s1 / 1e6:.1f} MPa, ratio {peak / s1:.4f}")
    assert abs(peak / s1 - 1.0) < 0.07


def test_brazilian_disc(tmp_path):
    h = run_example("brazilian", tmp_path, dx=1e-3, nsteps=9000, nramp=2000, dumpevery=100)
    peak = h[:, 2].max()
    from lammps_gpd.dump import read_dump
    snaps = read_dump(tmp_path / "run.dump")
    c0 = snaps[0][2]
    xc, yc = c0["x"].mean(), c0["y"].mean()
    R = 0.02
    first = None
    for step, _, c in snaps:
        d = c["damage"] > 0
        if d.any():
            first = (step, np.hypot(c["x"][d] - xc, c["y"][d] - yc) / R, np.abs(c["x"][d] - xc) / R)
            break
    assert first is not None, "the disc did not crack"
    step, r, ax = first
    print(f"Brazilian D 40 mm dx 1 mm: peak 2P/(pi D t) {peak / 1e6:.3f} MPa = {peak / SIGMA_T:.4f} "
          f"sigma_t; first damage at step {step}: {len(r)} particles, r/R {r.min():.2f}..{r.max():.2f}, "
          f"|x|/R <= {ax.max():.3f}")
    assert abs(peak / SIGMA_T - 1.0) < 0.10
    assert r.min() < 0.2, "damage must start near the centre"
    assert ax.max() < 0.2, "along the loaded diameter"
    assert r.max() < 0.9, "not under the loading arcs"


def notched_bar_dissipation(wd, dx, nsteps):
    """examples/notched_bar (2D) at spacing dx, on two ranks: the energy dissipated per unit
    crack area (work of the grips minus the energy left, mean over the last quarter of the
    run), the final and the peak grip force."""
    tag = "nb"
    res = gpdtest.run_lmp(EXAMPLES / "notched_bar" / "in.notched_bar", wd, nprocs=2, timeout=1200,
                          variables=dict(dx=dx, nsteps=nsteps, tag=tag))
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    h = np.loadtxt(wd / f"{tag}.txt")
    t = h[:, 0] * 3e-5 * dx
    work = np.concatenate([[0.0], np.cumsum(0.5 * (h[1:, 1] + h[:-1, 1]) * np.diff(t))])
    g = (work - (h[:, 2] - h[0, 2])) / 0.01    # ligament 10 mm, per m of thickness
    return g[int(0.75 * len(g)):].mean(), h[-1, 5], -h[:, 5].min()


@pytest.mark.slow
def test_softening_dissipates_the_fracture_energy(tmp_path):
    """law softening: a notched granite bar (examples/notched_bar, 20 x 40 mm, ligament 10 mm)
    pulled into two pieces dissipates G_f = 30.4 J/m^2 per unit crack area within 10 % at
    dx = 0.5 mm and 0.25 mm (work of the grips minus the energy left, mean over the last
    quarter of the run, after separation). Two ranks each. About 4 minutes."""
    G_F = 30.4
    out = {}
    for dx in (5e-4, 2.5e-4):
        wd = tmp_path / f"dx{dx:g}"
        wd.mkdir()
        out[dx], f_end, f_peak = notched_bar_dissipation(wd, dx, int(round(24000 * 5e-4 / dx)))
        print(f"notched bar dx {dx * 1e3:g} mm: dissipated {out[dx]:.2f} J/m^2 = {out[dx] / G_F:.4f} G_f; "
              f"final grip force {f_end:.0f} N (peak {f_peak:.0f} N)")
    for dx, g in out.items():
        assert abs(g / G_F - 1.0) < 0.10, f"dx {dx}: {g:.2f} J/m^2"


def test_softening_coarse_bar_dissipates_the_fracture_energy(tmp_path):
    """The same bar at dx = 1 mm (ten particles across the ligament): the energy the breaks
    release is part of each bond's share of G_f (theory eq. 24e), and bonds that a crack opens
    without loading them break (eq. 22f), so the bar in two pieces has dissipated G_f within
    5 % (before: the release on top of G_f, and bonds across the crack left intact and
    stressless; 1.10 G_f at this spacing against 0.95 at 0.5 mm). About 10 s."""
    G_F = 30.4
    g, f_end, f_peak = notched_bar_dissipation(tmp_path, 1e-3, 12000)
    print(f"notched bar dx 1 mm: dissipated {g:.2f} J/m^2 = {g / G_F:.4f} G_f; final grip force {f_end:.0f} N "
          f"(peak {f_peak:.0f} N)")
    assert abs(f_end) < 0.05 * f_peak, "the bar must be in two pieces"
    assert abs(g / G_F - 1.0) < 0.05


def test_softening_same_on_one_and_two_ranks(tmp_path):
    """The cohesive forces (area weights communicated to ghosts) do not depend on the
    decomposition: the notched bar at dx 1 mm, 3000 steps into cracking, gives the same
    energy and grip force on 1 and 2 ranks."""
    rows = {}
    for np_ in (1, 2):
        wd = tmp_path / f"np{np_}"
        wd.mkdir()
        res = gpdtest.run_lmp(EXAMPLES / "notched_bar" / "in.notched_bar", wd, nprocs=np_, timeout=600,
                              variables=dict(dx=1e-3, nsteps=3000, tag="nb"))
        assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
        rows[np_] = np.loadtxt(wd / "nb.txt")
    a, b = rows[1], rows[2]
    print(f"softening 1 vs 2 ranks: max rel. difference of pe+ke {np.max(np.abs(a[:, 2] - b[:, 2]) / np.abs(a[:, 2]).max()):.1e}, "
          f"grip force {np.max(np.abs(a[:, 5] - b[:, 5])) / np.abs(a[:, 5]).max():.1e}")
    assert a.shape == b.shape
    assert np.allclose(a[:, 2], b[:, 2], rtol=1e-9, atol=1e-12 * np.abs(a[:, 2]).max())
    assert np.allclose(a[:, 5], b[:, 5], rtol=1e-9, atol=1e-9 * np.abs(a[:, 5]).max())
