"""Sweep the slope angle and mu_k of examples/incline against the rigid block.

    python sweep.py [--np 1]     # 15 runs of in.incline, ~1 min on 2 cores; writes incline.png, sweep.txt

For each mu_k (mu_s = mu_k + 0.1) the displacement after 2 ms at angles from 10 to 45 deg,
against x = g (sin - mu_k cos) t^2 / 2 for tan(theta) > mu_s and 0 otherwise.
"""

import argparse
import math
import os
import pathlib
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
BIN = pathlib.Path(sys.executable).parent
MU_K = (0.2, 0.3, 0.4)
THETA = (10.0, 20.0, 25.0, 30.0, 40.0)


def run(theta, mu_k, outdir):
    tag = f"th{theta:g}_mu{mu_k:g}"
    cmd = [str(BIN / "lmp"), "-in", str(HERE / "in.incline"), "-log", f"log.{tag}", "-screen", "none",
           "-var", "theta", str(theta), "-var", "mu_k", str(mu_k), "-var", "mu_s", str(mu_k + 0.1),
           "-var", "tag", tag]
    subprocess.run(cmd, cwd=outdir, check=True)
    h = np.loadtxt(outdir / f"{tag}.txt")
    return theta, mu_k, h


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    outdir = HERE / "sweep"
    outdir.mkdir(exist_ok=True)
    with ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda p: run(*p, outdir), [(t, m) for m in MU_K for t in THETA]))

    lines = ["# theta(deg) mu_k mu_s x_gpd(m) x_rigid(m) error"]
    for theta, mu_k, h in results:
        x, rigid = h[-1, 1], h[-1, 2]
        err = f"{x / rigid - 1:+.3%}" if rigid > 0 else f"at rest: |x| = {abs(x):.2e} m = {abs(x) / 0.011:.1e} of the block"
        lines.append(f"{theta:g} {mu_k:g} {mu_k + 0.1:g} {x:.6e} {rigid:.6e} {err}")
    (HERE / "sweep.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    fine = np.linspace(5.0, 45.0, 400)
    t_end = results[0][2][-1, 0]
    for color, mu_k in zip(("tab:blue", "tab:orange", "tab:green"), MU_K):
        th = np.radians(fine)
        a = 9.81 * (np.sin(th) - mu_k * np.cos(th)) * (np.tan(th) > mu_k + 0.1)
        ax.plot(fine, 0.5 * a * t_end**2 * 1e6, "-", color=color, lw=1,
                label=rf"rigid block, $\mu_k$ {mu_k:g}, $\mu_s$ {mu_k + 0.1:g}")
        pts = [(t, h[-1, 1]) for t, m, h in results if m == mu_k]
        ax.plot([p[0] for p in pts], [p[1] * 1e6 for p in pts], "o", color=color, mfc="none")
    ax.set_xlabel(r"slope angle $\theta$ (deg)")
    ax.set_ylabel(f"displacement after {t_end * 1e3:g} ms (µm)")
    ax.legend(fontsize=8, title="lines: rigid block; circles: GPD", title_fontsize=8)
    for theta, mu_k, h in results:
        if mu_k == 0.3 and theta in (30.0, 40.0):
            bx.plot(h[:, 0] * 1e3, h[:, 1] * 1e6, "k-", lw=1)
            bx.plot(h[::10, 0] * 1e3, h[::10, 2] * 1e6, "r.", ms=4)
            bx.annotate(rf"$\theta$ {theta:g}", (h[-1, 0] * 1e3, h[-1, 1] * 1e6), fontsize=8,
                        ha="right", va="bottom")
    bx.set_xlabel("time (ms)")
    bx.set_ylabel("displacement (µm)")
    bx.set_title(r"$\mu_k$ 0.3: GPD (line) and rigid block (dots)", fontsize=9)
    fig.tight_layout()
    fig.savefig(HERE / "incline.png", dpi=130)
    print("wrote", HERE / "incline.png")


if __name__ == "__main__":
    main()
