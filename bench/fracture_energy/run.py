"""Energy dissipated per unit crack area by the softening law of fix gpd/damage, against the
input G_f (granite: 30.4 J/m^2, sigma_t = the tip 6.25 MPa), at particle spacings a factor 2
apart (doc/validation.rst, "fracture energy").

    .venv/bin/python bench/fracture_energy/run.py [--spacings 5e-4 2.5e-4]

Runs examples/notched_bar/in.notched_bar: a 20 x 40 mm bar with a notch to mid-width, pulled
apart quasi-statically until it is in two pieces. The dissipated energy is the work of the
grips minus the energy left in the bar (pe + ke), over the ligament area (10 mm x 1 m), taken
as the mean over the last quarter of the run (after separation; the spread is reported).
Runs in examples/notched_bar/run/ (git ignores it; the committed log.nb_dx0.5 next to the input
is the reference). Writes results.md and results.json here and doc/figures/fracture_energy.png.
"""

import argparse
import json
import pathlib
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
LMP = pathlib.Path(sys.executable).parent / "lmp"
EX = REPO / "examples" / "notched_bar" / "run"     # the run folder of the example
G_F = 30.4
LIGAMENT = 0.01 * 1.0     # m^2: half the 20 mm width, 1 m thickness


def dissipated(h, dt):
    t = h[:, 0] * dt
    work = np.concatenate([[0.0], np.cumsum(0.5 * (h[1:, 1] + h[:-1, 1]) * np.diff(t))])
    return (work - (h[:, 2] - h[0, 2])) / LIGAMENT


def run(dx):
    tag = f"nb_dx{dx * 1e3:g}"
    nsteps = int(round(24000 * 5e-4 / dx))
    EX.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(LMP), "-in", "../in.notched_bar", "-log", f"log.{tag}", "-screen", "none", "-var", "tag", tag,
                    "-var", "dx", str(dx), "-var", "nsteps", str(nsteps)], cwd=EX, check=True)
    h = np.loadtxt(EX / f"{tag}.txt")
    g = dissipated(h, 3e-5 * dx)
    tail = g[int(0.75 * len(g)):]
    return dict(dx=dx, G=float(tail.mean()), G_min=float(tail.min()), G_max=float(tail.max()),
                ratio=float(tail.mean() / G_F), peak_force=float(-h[:, 5].min()))


def plot(spacings):
    """doc/figures/fracture_energy.png: dissipated energy per crack area and grip force."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(5.5, 5.5), sharex=True)
    for dx in spacings:
        h = np.loadtxt(EX / f"nb_dx{dx * 1e3:g}.txt")
        t = h[:, 0] * 3e-5 * dx * 1e6
        ax1.plot(t, dissipated(h, 3e-5 * dx), label=f"dx {dx * 1e3:g} mm")
        ax2.plot(t, -h[:, 5] / 1e3, label=f"dx {dx * 1e3:g} mm")
    ax1.axhline(G_F, color="k", ls=":", lw=1, label="G_f (input)")
    ax1.set_ylabel("W_ext - (pe + ke), J/m^2")
    ax1.set_ylim(0, 1.5 * G_F)
    ax1.legend(fontsize=8)
    ax2.set_ylabel("grip force (kN)")
    ax2.set_xlabel("time (us)")
    fig.tight_layout()
    fig.savefig(REPO / "doc" / "figures" / "fracture_energy.png", dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacings", nargs="*", type=float, default=[5e-4, 2.5e-4])
    ap.add_argument("--plot-only", action="store_true", help="redraw the figure from the last runs")
    args = ap.parse_args()
    if args.plot_only:
        plot(args.spacings)
        return
    with ThreadPoolExecutor(2) as ex:
        res = list(ex.map(run, args.spacings))
    plot(args.spacings)
    (HERE / "results.json").write_text(json.dumps(res, indent=1))
    lines = ["# Fracture energy of the softening law (bench/fracture_energy/run.py)", "",
             f"Notched granite bar 20 x 40 mm, ligament 10 mm, input G_f = {G_F} J/m^2.", "",
             "| dx (mm) | dissipated G (J/m^2) | G / G_f | range over the last quarter | peak grip force (N) |",
             "|---|---|---|---|---|"]
    for r in res:
        lines.append(f"| {r['dx'] * 1e3:g} | {r['G']:.2f} | {r['ratio']:.4f} | {r['G_min']:.2f} - {r['G_max']:.2f} | "
                     f"{r['peak_force']:.0f} |")
    lines += ["", "![](../../doc/figures/fracture_energy.png)"]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
