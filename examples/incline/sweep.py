"""Sweep the slope angle and mu_k of examples/incline against the rigid block.

    .venv/bin/python examples/incline/sweep.py [--jobs 2]   # 30 runs of in.incline, ~1.3 min on 2 cores

Everything goes to examples/incline/run/ (git ignores it): the runs in run/sweep/, the table
run/sweep.txt and the figure run/incline.png (the committed incline.png next to this file and
doc/figures/incline.png are the references; copy the new figure there by hand to update them).

For each mu_k (mu_s = mu_k + 0.1) the displacement after 2 ms at angles from 10 to 40 deg,
without velocity weakening against x = g (sin - mu_k cos) t^2 / 2 for tan(theta) > mu_s and 0
otherwise, and with weakening (v_c = 2 mm/s) against the rigid block integrated with the same
law mu(v) = mu_k + (mu_s - mu_k) exp(-v / v_c).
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
RUN = HERE / "run"
BIN = pathlib.Path(sys.executable).parent
G = 9.81
MU_K = (0.2, 0.3, 0.4)
THETA = (10.0, 20.0, 25.0, 30.0, 40.0)
VC = (0.0, 0.002)
BLOCK = 0.011    # block length (m), for the drift


def run(theta, mu_k, vc, outdir):
    tag = f"th{theta:g}_mu{mu_k:g}_vc{vc:g}"
    cmd = [str(BIN / "lmp"), "-in", str(HERE / "in.incline"), "-log", f"log.{tag}", "-screen", "none",
           "-var", "theta", str(theta), "-var", "mu_k", str(mu_k), "-var", "mu_s", str(mu_k + 0.1),
           "-var", "vc", str(vc), "-var", "tag", tag]
    subprocess.run(cmd, cwd=outdir, check=True)
    return np.loadtxt(outdir / f"{tag}.txt")


def rigid_block(theta, mu_k, mu_s, vc, t_end, steps=20000):
    """Displacement of a rigid block released at rest on the slope at t_end."""
    th = math.radians(theta)
    if math.tan(th) <= mu_s:
        return 0.0
    if vc <= 0.0:
        return 0.5 * G * (math.sin(th) - mu_k * math.cos(th)) * t_end**2
    dt, x, v = t_end / steps, 0.0, 0.0
    for _ in range(steps):    # midpoint rule for v' = g (sin - mu(v) cos)
        acc = lambda u: G * (math.sin(th) - (mu_k + (mu_s - mu_k) * math.exp(-u / vc)) * math.cos(th))
        vm = v + 0.5 * dt * acc(v)
        x += dt * vm
        v += dt * acc(vm)
    return x


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    outdir = RUN / "sweep"
    outdir.mkdir(parents=True, exist_ok=True)
    cases = [(t, m, vc) for vc in VC for m in MU_K for t in THETA]
    with ThreadPoolExecutor(args.jobs) as pool:
        runs = list(pool.map(lambda c: run(*c, outdir), cases))

    lines = ["# theta(deg) mu_k mu_s v_c(m/s) x_gpd(m) x_rigid(m) error"]
    results = []
    for (theta, mu_k, vc), h in zip(cases, runs):
        t_end, x = h[-1, 0], h[-1, 1]
        rigid = rigid_block(theta, mu_k, mu_k + 0.1, vc, t_end)
        results.append((theta, mu_k, vc, x, rigid))
        err = f"{x / rigid - 1:+.3%}" if rigid > 0 else f"at rest: drift {abs(x) / BLOCK:.1e} of the block"
        lines.append(f"{theta:g} {mu_k:g} {mu_k + 0.1:g} {vc:g} {x:.6e} {rigid:.6e} {err}")
    (RUN / "sweep.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    fine = np.linspace(5.0, 42.0, 150)
    t_end = runs[0][-1, 0]
    for ax, vc in zip(axes, VC):
        for color, mu_k in zip(("tab:blue", "tab:orange", "tab:green"), MU_K):
            ref = [rigid_block(t, mu_k, mu_k + 0.1, vc, t_end, steps=2000) * 1e6 for t in fine]
            ax.plot(fine, ref, "-", color=color, lw=1, label=rf"$\mu_k$ {mu_k:g}, $\mu_s$ {mu_k + 0.1:g}")
            pts = [(t, x) for t, m, v, x, _ in results if m == mu_k and v == vc]
            ax.plot([p[0] for p in pts], [p[1] * 1e6 for p in pts], "o", color=color, mfc="none")
        ax.set_xlabel(r"slope angle $\theta$ (deg)")
        ax.set_title("no velocity weakening" if vc <= 0 else f"weakening $v_c$ = {vc * 1e3:g} mm/s", fontsize=9)
    axes[0].set_ylabel(f"displacement after {t_end * 1e3:g} ms (µm)")
    axes[0].legend(fontsize=8, title="lines: rigid block; circles: GPD", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(RUN / "incline.png", dpi=130)
    print("wrote", RUN / "incline.png")


if __name__ == "__main__":
    main()
