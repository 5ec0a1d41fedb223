"""Figure of the flagship example: the stress-strain curve, and the crack pattern at 90 % of the
peak load and at the end, coloured by damage.

    python ../plot.py [RUN_DIR]     # in the run folder (default: the current directory)

Reads frictional_flaw.txt (its "# flaw x1 y1 x2 y2" line and the columns step, strain,
axial stress in Pa, breaks, frictional work) and frictional_flaw.dump (id x y damage ...), and
writes frictional_flaw.png next to them.  Each particle is drawn as the dx x dx square it
stands for, at its current position, so the maps show the specimen as it is (no marker grid);
the flaw is the cyan line.
"""

import pathlib
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "python"))
from lammps_gpd.dump import read_dump  # noqa: E402

SIGMA_C = 200e6          # granite, potentials/rock.gpd
TAG = "frictional_flaw"


def read_flaw(path):
    """(x1, y1, x2, y2, dx) in m from the '# flaw ...' line of the .txt file."""
    with open(path) as fh:
        for line in fh:
            if line.startswith("# flaw"):
                w = line.split()
                return [float(v) for v in w[2:6]], float(w[w.index("dx") + 1])
    raise ValueError(f"no '# flaw' line in {path}")


def damage_map(ax, cols, dx, flaw, norm, cmap):
    """Particles as dx x dx squares coloured by damage, in mm; the flaw as a line."""
    x, y = cols["x"] * 1e3, cols["y"] * 1e3
    a = 0.5 * dx * 1e3
    squares = np.stack([np.stack([x - a, y - a], 1), np.stack([x + a, y - a], 1),
                        np.stack([x + a, y + a], 1), np.stack([x - a, y + a], 1)], axis=1)
    order = np.argsort(cols["damage"])            # damaged particles on top
    pc = PolyCollection(squares[order], array=cols["damage"][order], cmap=cmap, norm=norm,
                        edgecolors="face", linewidths=0.1, antialiaseds=False)
    ax.add_collection(pc)
    ax.plot([flaw[0] * 1e3, flaw[2] * 1e3], [flaw[1] * 1e3, flaw[3] * 1e3], "-", color="tab:cyan",
            lw=1.6, solid_capstyle="butt", label="flaw")
    ax.set_xlim(x.min() - 2 * a, x.max() + 2 * a)
    ax.set_ylim(y.min() - 2 * a, y.max() + 2 * a)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return pc


def main(run_dir="."):
    run_dir = pathlib.Path(run_dir)
    h = np.loadtxt(run_dir / f"{TAG}.txt")
    flaw, dx = read_flaw(run_dir / f"{TAG}.txt")
    snaps = read_dump(run_dir / f"{TAG}.dump")
    k = int(np.argmax(h[:, 2]))
    # the wing cracks: the last snapshot before the load first reaches 90 % of the peak; and the end
    step90 = h[int(np.argmax(h[:, 2] >= 0.9 * h[k, 2])), 0]
    before = max((s for s in snaps if s[0] <= step90), key=lambda s: s[0])
    maps = [(before, "before 90 % of the peak"), (snaps[-1], "end of the run")]
    dmax = max(float(s[2]["damage"].max()) for s, _ in maps)
    norm = matplotlib.colors.Normalize(0.0, max(1.0, dmax))      # D is 0..1: the whole range
    cmap = matplotlib.colormaps["inferno_r"]

    fig, axes = plt.subplots(1, 3, figsize=(11, 4.8), gridspec_kw={"width_ratios": [1.5, 1, 1]},
                             layout="constrained")
    ax = axes[0]
    strain, stress = h[:, 1] * 1e3, h[:, 2] / 1e6
    ax.plot(strain, stress, "C0-", lw=1.2, label="GPD")
    ax.plot(strain[k], stress[k], "C3o", label=f"peak {stress[k]:.1f} MPa")
    for (step, _, _), mark, name in ((before, "s", "middle map"), (snaps[-1], "D", "right map")):
        j = int(np.argmin(np.abs(h[:, 0] - step)))
        ax.plot(strain[j], stress[j], mark, color="k", ms=5, mfc="none", label=name)
    ax.axhline(SIGMA_C / 1e6, color="k", ls=":", lw=1, label="sigma_c, intact granite")
    ax.set_xlabel("axial strain (1e-3)")
    ax.set_ylabel("axial stress (MPa, compression +)")
    ax.set_ylim(0, 1.08 * SIGMA_C / 1e6)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"peak {stress[k]:.1f} MPa = {h[k, 2] / SIGMA_C:.2f} sigma_c", fontsize=9)
    for ax, ((step, _, cols), name) in zip(axes[1:], maps):
        pc = damage_map(ax, cols, dx, flaw, norm, cmap)
        j = int(np.argmin(np.abs(h[:, 0] - step)))
        ax.set_title(f"damage, step {int(step)}, {stress[j]:.0f} MPa\n({name})", fontsize=9)
    axes[1].legend(fontsize=7, loc="upper right")
    fig.colorbar(pc, ax=list(axes[1:]), label=f"damage D (max {dmax:.2f})", shrink=0.9)
    out = run_dir / f"{TAG}.png"
    fig.savefig(out, dpi=150)
    print(f"[plot] {out}: peak {h[k, 2] / 1e6:.2f} MPa at strain {h[k, 1]:.5f}; "
          f"{h[-1, 3]:.0f} tension / {h[-1, 4]:.0f} shear breaks; frictional work {h[-1, 5]:.4g} J; "
          f"damage up to {dmax:.2f}")


if __name__ == "__main__":
    main(*sys.argv[1:])
