"""Closed frictional flaw under uniaxial compression (plane strain granite, 20 x 40 mm,
dx 0.5 mm, flaw 8 mm): crack initiation stress and wing-crack angle for friction
coefficients mu = 0, 0.3, 0.6 and flaw angles beta = 30, 45, 60 deg to the loading axis,
against the frictional closed-crack (Griffith-McClintock-Walsh) prediction: sliding on the
flaw starts when the effective shear stress tau - mu sigma_n reaches a critical value, so

    sigma_init(beta, mu) = tau_c / (sin beta (cos beta - mu sin beta)),

with tau_c fitted once (least squares over the cases where the flaw can slide).

    .venv/bin/python bench/closed_flaw/run.py [--jobs 2]

Runs examples/frictional_flaw/in.frictional_flaw in examples/frictional_flaw/run/ (git ignores
it; the committed log.frictional_flaw there is the flagship's reference); writes results.json,
results.md and doc/figures/closed_flaw_initiation.png.
"""

import argparse
import json
import math
import pathlib
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
LMP = pathlib.Path(sys.executable).parent / "lmp"
FIG = REPO / "doc" / "figures"
EX = REPO / "examples" / "frictional_flaw" / "run"     # the run folder of the example
sys.path.insert(0, str(REPO / "python"))
from lammps_gpd.dump import read_dump  # noqa: E402

SIGMA_C = 200e6
DX = 5e-4
LENGTH = 8e-3
MUS = (0.0, 0.3, 0.6)
BETAS = (30.0, 45.0, 60.0)


def run_case(beta, mu):
    tag = f"cf_b{beta:g}_mu{mu:g}"
    EX.mkdir(parents=True, exist_ok=True)
    cmd = [str(LMP), "-in", "../in.frictional_flaw", "-log", f"log.{tag}", "-screen", "none",
           "-var", "tag", tag, "-var", "beta", str(beta), "-var", "mu", str(mu),
           "-var", "strain_end", "0.0030", "-var", "dumpevery", "100"]
    subprocess.run(cmd, cwd=EX, check=True)
    h = np.loadtxt(EX / f"{tag}.txt")
    broken = h[:, 3] + h[:, 4] > 0
    first = float(h[int(np.argmax(broken)), 2]) if broken.any() else float("nan")
    step, angle = wing_initiation(EX / f"{tag}.dump", beta)
    init = float(np.interp(step, h[:, 0], h[:, 2])) if step is not None else float("nan")
    out = dict(beta=beta, mu=mu, init=init, init_step=step, first_break=first, peak=float(h[:, 2].max()),
               wing_angle=angle, curve=h[::5, 1:3].tolist())
    (EX / f"{tag}.dump").unlink()
    return out


def wing_initiation(dump, beta, r_lo=1.5e-3, r_hi=4e-3):
    """Crack initiation: the first snapshot in which new damage (D above its value after the
    flaw was cut) reaches r_lo = 3 dx from a flaw tip, ahead of the tip or to its side (not
    back along the flaw). Wing angle: in the first snapshot in which new damage reaches r_hi
    = 8 dx from a tip, the direction of the line through the tip that fits the newly damaged
    particles between 2 dx and r_hi (principal axis of their positions relative to the tip,
    weighted by the damage increment), against the flaw plane, averaged over the tips that
    have such a crack. Returns (initiation step, angle in degrees)."""
    snaps = read_dump(dump)
    c0 = snaps[0][2]
    d0 = c0["damage"]
    xc = 0.5 * (c0["x"].min() + c0["x"].max()) + 0.25 * DX
    yc = 0.5 * (c0["y"].min() + c0["y"].max()) + 0.25 * DX
    b = math.radians(beta)
    u = np.array([math.sin(b), math.cos(b)])          # along the flaw
    tips = [np.array([xc, yc]) + sgn * 0.5 * LENGTH * u for sgn in (+1, -1)]

    def new_damage(c, sgn, r_min, r_max):
        p = np.c_[c["x"], c["y"]] - tips[0 if sgn > 0 else 1]
        r = np.hypot(p[:, 0], p[:, 1])
        inc = c["damage"] - d0
        sel = (inc > 1e-12) & (r > r_min) & (r < r_max) & (p @ (sgn * u) > -0.5 * r_lo)
        return p[sel], inc[sel]

    init_step = None
    for step, _, c in snaps:
        if init_step is None and any(len(new_damage(c, sgn, r_lo, r_hi)[0]) for sgn in (+1, -1)):
            init_step = int(step)
        if init_step is None:
            continue
        angles = []
        for sgn in (+1, -1):
            if not len(new_damage(c, sgn, r_hi - DX, r_hi + DX)[0]):
                continue
            p, w = new_damage(c, sgn, 2 * DX, r_hi)
            m = (w[:, None, None] * p[:, :, None] * p[:, None, :]).sum(axis=0)
            d = np.linalg.eigh(m)[1][:, -1]
            angles.append(math.degrees(math.acos(np.clip(abs(d @ u), 0.0, 1.0))))
        if angles:
            return init_step, float(np.mean(angles))
    return init_step, float("nan")


def gmw(beta, mu):
    b = math.radians(beta)
    f = math.sin(b) * (math.cos(b) - mu * math.sin(b))
    return f


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    cases = [(b, m) for m in MUS for b in BETAS]
    with ThreadPoolExecutor(args.jobs) as ex:
        res = list(ex.map(lambda bm: run_case(*bm), cases))
    # fit tau_c over the slipping cases: sigma_init * f = tau_c
    pts = [(r, gmw(r["beta"], r["mu"])) for r in res if gmw(r["beta"], r["mu"]) > 0.05 and r["init"] == r["init"]]
    # least squares of init = tau_c / f over the cases where the flaw can slide
    tau_c = float(np.sum([r["init"] / f for r, f in pts]) / np.sum([1.0 / (f * f) for _, f in pts])) if pts else float("nan")
    for r in res:
        f = gmw(r["beta"], r["mu"])
        r["gmw"] = tau_c / f if f > 0 else float("inf")
    (HERE / "results.json").write_text(json.dumps(dict(tau_c=tau_c, cases=res), indent=1))
    report(res, tau_c)


def report(res, tau_c):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIG.mkdir(parents=True, exist_ok=True)
    lines = ["# Closed frictional flaw: crack initiation against Griffith-McClintock-Walsh", "",
             f"Granite, 20 x 40 mm, dx 0.5 mm, flaw 8 mm, strain rate 20/s; tau_c fitted = {tau_c / 1e6:.2f} MPa.", "",
             "Initiation: the applied stress when new damage first reaches 3 dx (1.5 mm) from a flaw tip;",
             "first break: the applied stress at the first broken bond (at a tip, resolution dependent);",
             "wing angle: the line through a tip fitted to the new damage 2-8 dx from it, when it first",
             "reaches 8 dx, against the flaw plane (both tips averaged).", "",
             "| beta (deg) | mu | initiation (MPa) | GMW (MPa) | ratio | first break (MPa) | peak (MPa) | wing angle to flaw (deg) |",
             "|---|---|---|---|---|---|---|---|"]
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for k, mu in enumerate(MUS):
        rs = [r for r in res if r["mu"] == mu]
        ax.plot([r["beta"] for r in rs], [r["init"] / 1e6 for r in rs], "o", color=f"C{k}", label=f"GPD, mu {mu:g}")
        bb = np.linspace(20, 70, 101)
        f = np.array([gmw(b, mu) for b in bb])
        ok = f > 0.02
        ax.plot(bb[ok], tau_c / f[ok] / 1e6, "-", color=f"C{k}", lw=1)
        for r in rs:
            ratio = r["init"] / r["gmw"] if math.isfinite(r["gmw"]) else float("nan")
            lines.append(f"| {r['beta']:g} | {mu:g} | {r['init'] / 1e6:.1f} | "
                         f"{r['gmw'] / 1e6 if math.isfinite(r['gmw']) else float('inf'):.1f} | {ratio:.3f} | "
                         f"{r['first_break'] / 1e6:.1f} | {r['peak'] / 1e6:.1f} | {r['wing_angle']:.0f} |")
    ax.plot([], [], "k-", lw=1, label="GMW, tau_c fitted")
    ax.set_ylim(0, 1.1 * SIGMA_C / 1e6)
    ax.set_xlabel("flaw angle to the loading axis (deg)")
    ax.set_ylabel("crack initiation stress (MPa)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIG / "closed_flaw_initiation.png", dpi=130)
    lines += ["", "![](../../doc/figures/closed_flaw_initiation.png)", ""]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
