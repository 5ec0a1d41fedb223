"""Closed frictional flaw under uniaxial compression (plane strain granite, 20 x 40 mm,
dx 0.5 mm, flaw 8 mm): crack initiation stress and wing-crack angle for friction
coefficients mu = 0, 0.3, 0.6 and flaw angles beta = 30, 45, 60 deg to the loading axis,
against the frictional closed-crack (Griffith-McClintock-Walsh) prediction: sliding on the
flaw starts when the effective shear stress tau - mu sigma_n reaches a critical value, so

    sigma_init(beta, mu) = tau_c / (sin beta (cos beta - mu sin beta)),

with tau_c fitted once (least squares over the cases where the flaw can slide).

    .venv/bin/python bench/closed_flaw/run.py [--jobs 2]
    .venv/bin/python bench/closed_flaw/run.py --mus 0 --dx 2.5e-4 --law softening --strain-end 0.0012 \
        --dumpevery 25 --tag dx0.25_softening       # the spacing study (doc/validation.rst)

(--tag: results_<tag>.json / .md and no figure; the initiation distances are physical, 1.5 and
4 mm from a tip, so that spacings can be compared; the peak column means nothing when
--strain-end stops the run before it.)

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
DX = 5e-4             # default spacing (--dx)
LENGTH = 8e-3
E_PLANE = 69.0e9 / (1.0 - 0.26 ** 2)    # granite E / (1 - nu^2) of the material file
G_F = 30.4                              # its fracture energy (J/m^2); --gf replaces it
K_IC = math.sqrt(E_PLANE * G_F)         # 1.5 MPa m^0.5
MUS = (0.0, 0.3, 0.6)
BETAS = (30.0, 45.0, 60.0)


def run_case(beta, mu, dx=DX, law="brittle", strain_end=0.0030, dumpevery=100, gf=None):
    tag = f"cf_b{beta:g}_mu{mu:g}_dx{dx:g}_{law}" + (f"_gf{gf:g}" if gf else "")
    EX.mkdir(parents=True, exist_ok=True)
    cmd = [str(LMP), "-in", "../in.frictional_flaw", "-log", f"log.{tag}", "-screen", "none",
           "-var", "tag", tag, "-var", "beta", str(beta), "-var", "mu", str(mu), "-var", "dx", str(dx),
           "-var", "strain_end", str(strain_end), "-var", "dumpevery", str(max(1, int(round(dumpevery * DX / dx))))]
    if law != "brittle":
        cmd += ["-var", "dargs", f"law {law}" + (f" G_f {gf:g}" if gf else "")]
    subprocess.run(cmd, cwd=EX, check=True)
    h = np.loadtxt(EX / f"{tag}.txt")
    broken = h[:, 3] + h[:, 4] > 0
    first = float(h[int(np.argmax(broken)), 2]) if broken.any() else float("nan")
    step, angle = wing_initiation(EX / f"{tag}.dump", beta, dx)
    init = float(np.interp(step, h[:, 0], h[:, 2])) if step is not None else float("nan")
    out = dict(beta=beta, mu=mu, init=init, init_step=step, first_break=first, peak=float(h[:, 2].max()),
               wing_angle=angle, curve=h[::5, 1:3].tolist())
    (EX / f"{tag}.dump").unlink()
    return out


def wing_initiation(dump, beta, dx=DX, r_lo=1.5e-3, r_hi=4e-3):
    """Crack initiation: the first snapshot in which new damage (D above its value after the
    flaw was cut) reaches r_lo = 1.5 mm (3 dx at the default spacing) from a flaw tip, ahead
    of the tip or to its side (not back along the flaw). Wing angle: in the first snapshot in
    which new damage reaches r_hi = 4 mm (8 dx) from a tip, the direction of the line through
    the tip that fits the newly damaged particles between 1 mm (2 dx) and r_hi (principal
    axis of their positions relative to the tip,
    weighted by the damage increment), against the flaw plane, averaged over the tips that
    have such a crack. Returns (initiation step, angle in degrees)."""
    snaps = read_dump(dump)
    c0 = snaps[0][2]
    d0 = c0["damage"]
    xc = 0.5 * (c0["x"].min() + c0["x"].max()) + 0.25 * dx
    yc = 0.5 * (c0["y"].min() + c0["y"].max()) + 0.25 * dx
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
    ap.add_argument("--dx", type=float, default=DX, help="particle spacing (m), default 5e-4")
    ap.add_argument("--law", choices=("brittle", "softening"), default="brittle", help="fix gpd/damage law")
    ap.add_argument("--mus", type=float, nargs="+", default=list(MUS))
    ap.add_argument("--betas", type=float, nargs="+", default=list(BETAS))
    ap.add_argument("--strain-end", type=float, default=0.0030, help="the runs stop here at the latest")
    ap.add_argument("--dumpevery", type=int, default=100,
                    help="snapshot interval in steps of the default spacing (scaled with dx: the same strain); "
                         "100 = 3e-5 strain, about 2.2 MPa of applied stress, the resolution of the initiation")
    ap.add_argument("--gf", type=float, default=None,
                    help="with --law softening: fracture energy G_f (J/m^2) instead of the material file's 30.4")
    ap.add_argument("--tag", default="", help="write results_<tag>.json/.md, no figure (a study beside the bench)")
    args = ap.parse_args()
    if args.gf is not None and (args.law != "softening" or not args.gf > 0.0):
        ap.error("--gf needs --law softening and a fracture energy > 0 (J/m^2)")
    if not args.dx > 0.0 or args.dumpevery < 1:
        ap.error("--dx must be > 0 (m) and --dumpevery >= 1")
    cases = [(b, m) for m in args.mus for b in args.betas]
    with ThreadPoolExecutor(args.jobs) as ex:
        res = list(ex.map(lambda bm: run_case(*bm, dx=args.dx, law=args.law, strain_end=args.strain_end,
                                                  dumpevery=args.dumpevery, gf=args.gf), cases))
    # fit tau_c over the slipping cases: sigma_init * f = tau_c
    pts = [(r, gmw(r["beta"], r["mu"])) for r in res if gmw(r["beta"], r["mu"]) > 0.05 and r["init"] == r["init"]]
    # least squares of init = tau_c / f over the cases where the flaw can slide
    tau_c = float(np.sum([r["init"] / f for r, f in pts]) / np.sum([1.0 / (f * f) for _, f in pts])) if pts else float("nan")
    for r in res:
        f = gmw(r["beta"], r["mu"])
        r["gmw"] = tau_c / f if f > 0 else float("inf")
    suffix = f"_{args.tag}" if args.tag else ""
    (HERE / f"results{suffix}.json").write_text(
        json.dumps(dict(tau_c=tau_c, dx=args.dx, law=args.law, G_f=args.gf or G_F, cases=res), indent=1))
    report(res, tau_c, args.dx, args.law, suffix, args.gf or G_F)


def lefm_mu0(beta, gf=G_F):
    """The LEFM estimate for a frictionless closed flaw (validation.rst): the stress at which the
    kinked wing's equivalent mode-I factor (2 / sqrt 3) K_II reaches K_IC = sqrt(E' G_f)."""
    k_ic = math.sqrt(E_PLANE * gf)
    return math.sqrt(3.0) * k_ic / (math.sqrt(math.pi * 0.5 * LENGTH) * math.sin(math.radians(2.0 * beta)))


def report(res, tau_c, dx=DX, law="brittle", suffix="", gf=G_F):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIG.mkdir(parents=True, exist_ok=True)
    lines = ["# Closed frictional flaw: crack initiation against Griffith-McClintock-Walsh", "",
             f"Granite, 20 x 40 mm, dx {dx * 1e3:g} mm, law {law}, G_f {gf:g} J/m^2, flaw 8 mm, strain rate 20/s; "
             f"tau_c fitted = {tau_c / 1e6:.2f} MPa.", "",
             "Initiation: the applied stress when new damage first reaches 1.5 mm (3 dx at dx 0.5 mm) from a flaw tip;",
             "first break: the applied stress at the first broken bond (at a tip, resolution dependent);",
             "wing angle: the line through a tip fitted to the new damage 1-4 mm (2-8 dx) from it, when it",
             "first reaches 4 mm, against the flaw plane (both tips averaged); LEFM: the mu = 0 estimate",
             f"sqrt(3) K_IC / (sqrt(pi a) sin 2 beta), K_IC = sqrt(E' G_f) = {math.sqrt(E_PLANE * gf) / 1e6:.3f} MPa m^0.5, a 4 mm.", "",
             "| beta (deg) | mu | initiation (MPa) | GMW (MPa) | ratio | LEFM (MPa) | ratio | first break (MPa) | peak (MPa) | wing angle to flaw (deg) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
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
            lefm = f"{lefm_mu0(r['beta'], gf) / 1e6:.2f} | {r['init'] / lefm_mu0(r['beta'], gf):.3f}" if mu == 0 else "- | -"
            lines.append(f"| {r['beta']:g} | {mu:g} | {r['init'] / 1e6:.1f} | "
                         f"{r['gmw'] / 1e6 if math.isfinite(r['gmw']) else float('inf'):.1f} | {ratio:.3f} | {lefm} | "
                         f"{r['first_break'] / 1e6:.1f} | {r['peak'] / 1e6:.1f} | {r['wing_angle']:.0f} |")
    ax.plot([], [], "k-", lw=1, label="GMW, tau_c fitted")
    ax.set_ylim(0, 1.1 * SIGMA_C / 1e6)
    ax.set_xlabel("flaw angle to the loading axis (deg)")
    ax.set_ylabel("crack initiation stress (MPa)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    if not suffix:
        fig.savefig(FIG / "closed_flaw_initiation.png", dpi=130)
        lines += ["", "![](../../doc/figures/closed_flaw_initiation.png)", ""]
    plt.close(fig)
    (HERE / f"results{suffix}.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
