"""Energy dissipated per unit crack area by the softening law of fix gpd/damage, against the
input G_f (granite: 30.4 J/m^2, sigma_t = the tip 6.25 MPa), at particle spacings a factor 2
apart, and where the bonds break (doc/validation.rst, "fracture energy").

    .venv/bin/python bench/fracture_energy/run.py [--dim 2|3] [--spacings 1e-3 5e-4]

2D: examples/notched_bar/in.notched_bar, a 20 x 40 mm plane-strain bar with two edge notches
leaving a 10 mm ligament, pulled apart until it is in two pieces. 3D: in.notched_bar_3d, a
10 x 20 x 5 mm prism with two edge notches through its depth leaving a 5 mm ligament (area
5 x 5 mm^2). The dissipated energy is the work of the grips minus the energy left (pe + ke),
over the ligament area, the mean over the last quarter of the run (after separation; the
spread is reported). Localisation, from the intact-bond counts of the particles: the share
of broken bond ends (each broken bond counted at both of its particles) on particles within
2h = 3 dx of the ligament plane, at the end and at the snapshot before the peak force, and
the number of broken bond ends on particles farther than 3h = 4.5 dx from it before the peak.
Targets: G / G_f within 10 % at both spacings; >= 90 % of the broken bonds within 2h; none
beyond 3h before the peak. Runs in examples/notched_bar/run/ (git ignores it); writes
results.md and results.json here and doc/figures/fracture_energy.png (2D).
"""

import argparse
import json
import pathlib
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
LMP = pathlib.Path(sys.executable).parent / "lmp"
EX = REPO / "examples" / "notched_bar" / "run"     # the run folder of the example
sys.path.insert(0, str(REPO / "python"))
from lammps_gpd.dump import read_dump  # noqa: E402

G_F = 30.4
SCENES = {
    # input, ligament area (m^2), height (m), steps at dx = 1 mm
    2: dict(input="../in.notched_bar", area=0.01 * 1.0, height=0.04, steps_1mm=12000),
    3: dict(input="../in.notched_bar_3d", area=0.005 * 0.005, height=0.02, steps_1mm=20000),
}


def dissipated(h, dt, area):
    t = h[:, 0] * dt
    work = np.concatenate([[0.0], np.cumsum(0.5 * (h[1:, 1] + h[:-1, 1]) * np.diff(t))])
    return (work - (h[:, 2] - h[0, 2])) / area


def localisation(dump, dx, height, peak_step):
    """Shares of broken bond ends near the ligament plane (see the module docstring)."""
    snaps = read_dump(dump)
    first = snaps[0][2]
    ny = round(height / dx)
    yc = (ny - 1) * dx / 2

    def measure(c):
        broken = first["nbond"] - c["nbond"]
        dist = np.abs(first["y"] - yc)
        total = broken.sum()
        near = broken[dist <= 3.0 * dx].sum()
        far = broken[dist > 4.5 * dx].sum()
        return float(total), float(near / total) if total else 1.0, float(far)

    before = [c for step, _, c in snaps if step <= peak_step][-1]
    tot_pk, near_pk, far_pk = measure(before)
    tot, near, far = measure(snaps[-1][2])
    return dict(broken_ends=tot, near_share=near, far_ends=far, broken_ends_peak=tot_pk,
                near_share_peak=near_pk, far_ends_peak=far_pk)


def run(dim, dx, nprocs):
    sc = SCENES[dim]
    tag = f"nb{dim}d_dx{dx * 1e3:g}"
    nsteps = int(round(sc["steps_1mm"] * 1e-3 / dx))
    EX.mkdir(parents=True, exist_ok=True)
    cmd = [str(LMP), "-in", sc["input"], "-log", f"log.{tag}", "-screen", "none", "-var", "tag", tag,
           "-var", "dx", str(dx), "-var", "nsteps", str(nsteps), "-var", "dumpevery", str(max(nsteps // 60, 1))]
    if nprocs > 1:
        cmd = [str(LMP.parent / "mpirun"), "-np", str(nprocs)] + cmd
    t0 = time.time()
    subprocess.run(cmd, cwd=EX, check=True)
    h = np.loadtxt(EX / f"{tag}.txt")
    g = dissipated(h, 3e-5 * dx, sc["area"])
    tail = g[int(0.75 * len(g)):]
    peak = int(np.argmax(-h[:, 5]))
    out = dict(dim=dim, dx=dx, G=float(tail.mean()), G_min=float(tail.min()), G_max=float(tail.max()),
               ratio=float(tail.mean() / G_F), peak_force=float(-h[peak, 5]), peak_step=int(h[peak, 0]),
               final_force=float(-h[-1, 5]), wall=time.time() - t0)
    out.update(localisation(EX / f"{tag}.dump", dx, sc["height"], h[peak, 0]))
    (EX / f"{tag}.dump").unlink()
    return out


def plot(results):
    """doc/figures/fracture_energy.png: dissipated energy per crack area and grip force."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(5.5, 5.5), sharex=True)
    for r in results:
        tag = f"nb{r['dim']}d_dx{r['dx'] * 1e3:g}"
        h = np.loadtxt(EX / f"{tag}.txt")
        t = h[:, 0] * 3e-5 * r["dx"] * 1e6
        label = f"{r['dim']}D, dx {r['dx'] * 1e3:g} mm"
        ax1.plot(t, dissipated(h, 3e-5 * r["dx"], SCENES[r["dim"]]["area"]), label=label)
        force = -h[:, 5]
        ax2.plot(t, force / np.abs(force).max(), label=label)    # a start-up value of the other sign may be the max
    ax1.axhline(G_F, color="k", ls=":", lw=1, label="G_f (input)")
    ax1.set_ylabel("W_ext - (pe + ke), J/m^2")
    ax1.set_ylim(0, 1.5 * G_F)
    ax1.legend(fontsize=8)
    ax2.set_ylabel("grip force / peak")
    ax2.set_xlabel("time (us)")
    fig.tight_layout()
    fig.savefig(REPO / "doc" / "figures" / "fracture_energy.png", dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dim", type=int, nargs="*", default=[2, 3])
    ap.add_argument("--spacings", nargs="*", type=float, default=[1e-3, 5e-4])
    args = ap.parse_args()
    t0 = time.time()
    jobs = [(d, dx) for d in args.dim for dx in args.spacings]
    # the fine 3D prism on both cores, the rest two at a time
    serial = [j for j in jobs if j[0] == 3 and j[1] < 1e-3]
    parallel = [j for j in jobs if j not in serial]
    with ThreadPoolExecutor(2) as ex:
        res = list(ex.map(lambda j: run(j[0], j[1], 1), parallel))
    res += [run(d, dx, 2) for d, dx in serial]
    res.sort(key=lambda r: (r["dim"], -r["dx"]))
    plot(res)
    (HERE / "results.json").write_text(json.dumps(res, indent=1))
    lines = ["# Fracture energy of the softening law (bench/fracture_energy/run.py)", "",
             f"Double-edge notched granite bar (2D, 20 x 40 mm, ligament 10 mm) and prism (3D, 10 x 20 x 5 mm, "
             f"ligament 5 x 5 mm^2), input G_f = {G_F} J/m^2; {time.time() - t0:.0f} s wall on 2 cores.", "",
             "| dim | dx (mm) | G (J/m^2) | G / G_f | range, last quarter | broken within 2h (end) | "
             "within 2h (before peak) | ends beyond 3h before peak | verdict |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in res:
        ok = abs(r["ratio"] - 1.0) <= 0.10 and r["near_share"] >= 0.90 and r["far_ends_peak"] == 0
        lines.append(f"| {r['dim']} | {r['dx'] * 1e3:g} | {r['G']:.2f} | {r['ratio']:.3f} | {r['G_min']:.2f} - "
                     f"{r['G_max']:.2f} | {100 * r['near_share']:.1f} % | {100 * r['near_share_peak']:.1f} % | "
                     f"{r['far_ends_peak']:.0f} | {'pass' if ok else 'miss'} |")
    lines += ["", "![](../../doc/figures/fracture_energy.png)"]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
