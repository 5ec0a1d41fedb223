"""Figure of the flagship example: stress-strain curve and the crack pattern at 90 % of the
peak load and at the end, coloured by damage (reads frictional_flaw.txt and frictional_flaw.dump)."""

import pathlib
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "python"))
from lammps_gpd.dump import read_dump  # noqa: E402

SIGMA_C = 200e6
h = np.loadtxt(HERE / "frictional_flaw.txt")
snaps = read_dump(HERE / "frictional_flaw.dump")
k = int(np.argmax(h[:, 2]))
peak_step = h[k, 0]
# the wing cracks: the last snapshot before the load first reaches 90 % of the peak; and the end
step90 = h[int(np.argmax(h[:, 2] >= 0.9 * h[k, 2])), 0]
before = max((s for s in snaps if s[0] <= step90), key=lambda s: s[0])

fig, axes = plt.subplots(1, 3, figsize=(10, 4.2), gridspec_kw={"width_ratios": [1.4, 1, 1]})
ax = axes[0]
ax.plot(h[:, 1] * 1e3, h[:, 2] / 1e6, "C0-")
ax.plot(h[k, 1] * 1e3, h[k, 2] / 1e6, "C3o")
ax.axhline(SIGMA_C / 1e6, color="k", ls=":", lw=1)
ax.text(0.05, SIGMA_C / 1e6 * 1.01, "sigma_c (intact)", fontsize=7)
ax.set_xlabel("axial strain (1e-3)")
ax.set_ylabel("axial stress (MPa)")
ax.set_title(f"peak {h[k, 2] / 1e6:.1f} MPa = {h[k, 2] / SIGMA_C:.2f} sigma_c", fontsize=9)
for ax, (step, _, c), name in ((axes[1], before, "90 % of the peak"), (axes[2], snaps[-1], "end")):
    sc = ax.scatter(c["x"] * 1e3, c["y"] * 1e3, c=c["f_dmg"], s=1.5, marker="s", linewidths=0,
                    cmap="inferno_r", vmin=0, vmax=0.6)
    ax.set_aspect("equal")
    ax.set_title(f"damage, step {int(step)} ({name})", fontsize=9)
    ax.set_xlabel("x (mm)")
fig.colorbar(sc, ax=axes[2], label="D")
fig.tight_layout()
fig.savefig(HERE / "frictional_flaw.png", dpi=130)
print(f"[plot] frictional_flaw.png: peak {h[k, 2] / 1e6:.2f} MPa at strain {h[k, 1]:.5f}; "
      f"{h[-1, 3]:.0f} tension / {h[-1, 4]:.0f} shear breaks; frictional work {h[-1, 5]:.4g} J")
