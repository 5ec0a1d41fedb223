"""Strength validation of fix gpd/damage (doc/validation.rst, "Strength"): uniaxial and
biaxial (plane strain) compression, 3D uniaxial and triaxial compression, Brazilian disc,
and flawed specimens, all with granite from potentials/rock.gpd (sigma_c 200 MPa, m_b 32,
s 1, a 0.5, tension cut-off at the tip s sigma_c / m_b = 6.25 MPa).

    .venv/bin/python bench/strength/run.py [--only NAME ...] [--jobs 2]

Runs the examples' inputs (examples/compression, examples/triaxial, examples/brazilian) with
the bundled lmp in each example's run folder (examples/<case>/run/, which git ignores; the
committed logs next to the inputs are the references), writes results.json and results.md
here and the figures in doc/figures.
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
sys.path.insert(0, str(REPO / "python"))

SIGMA_C, M_B, S, A = 200e6, 32.0, 1.0, 0.5
E, NU = 69e9, 0.26


def hb_sigma1(s3):
    return s3 + SIGMA_C * (M_B * s3 / SIGMA_C + S) ** A


def rundir(example):
    """The run folder of an example (examples/<case>/run/)."""
    d = REPO / "examples" / example / "run"
    d.mkdir(parents=True, exist_ok=True)
    return d


def run(example, tag, **var):
    cwd = rundir(example)
    cmd = [str(LMP), "-in", f"../in.{example}", "-log", f"log.{tag}", "-screen", "none", "-var", "tag", tag]
    for k, v in var.items():
        cmd += ["-var", k, str(v)]
    subprocess.run(cmd, cwd=cwd, check=True)
    h = np.loadtxt(cwd / f"{tag}.txt")
    return h


def peak(h, col=2):
    k = int(np.argmax(h[:, col]))
    return float(h[k, col]), float(h[k, 1])


CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


@case
def ucs_2d():
    """Uniaxial compression, plane strain, 20 x 40 mm: three spacings, two rates."""
    jobs = [("ucs_dx1.0_r20", dict(dx=1e-3, rate=20.0)),
            ("ucs_dx0.5_r20", dict(dx=5e-4, rate=20.0)),
            ("ucs_dx0.5_r10", dict(dx=5e-4, rate=10.0)),
            ("ucs_dx0.25_r20", dict(dx=2.5e-4, rate=20.0))]
    out = {}
    with ThreadPoolExecutor(ARGS.jobs) as ex:
        futs = {tag: ex.submit(run, "compression", tag, strain_end=0.0034, **v) for tag, v in jobs}
        for tag, v in jobs:
            h = futs[tag].result()
            p, e = peak(h)
            out[tag] = dict(dx=v["dx"], rate=v["rate"], peak=p, strain_at_peak=e, ratio=p / SIGMA_C,
                            curve=h[:, 1:3].tolist())
    return out


def confined_series(example, prefix, strain_factor, **var):
    """Peaks at sigma_3 = 0, 0.05, 0.1, 0.2 sigma_c against the Hoek-Brown sigma_1."""
    jobs = [(f"{prefix}_{f:g}", f * SIGMA_C, hb_sigma1(f * SIGMA_C)) for f in (0.0, 0.05, 0.1, 0.2)]
    out = {}
    with ThreadPoolExecutor(ARGS.jobs) as ex:
        futs = {tag: ex.submit(run, example, tag, conf=s3, strain_end=strain_factor * s1 / E, **var)
                for tag, s3, s1 in jobs}
        for tag, s3, s1 in jobs:
            h = futs[tag].result()
            p, _ = peak(h)
            out[tag] = dict(sigma3=s3, peak=p, hb=s1, ratio=p / s1, curve=h[:, 1:3].tolist())
    return out


@case
def biaxial_2d():
    """Plane strain compression with side pressure sigma_3 = 0, 0.05, 0.1, 0.2 sigma_c."""
    return confined_series("compression", "biax", 1.25, dx=5e-4, rate=20.0)


@case
def triaxial_3d():
    """3D compression of a 10 x 10 x 20 mm prism (dx 1 mm) at sigma_3 = 0, 0.05, 0.1, 0.2 sigma_c."""
    return confined_series("triaxial", "tri", 1.2)


@case
def brazilian():
    """Brazilian disc, D = 40 mm, loading arcs of 2 x 8 degrees, at two spacings."""
    out = {}
    jobs = [("braz_dx1.0", dict(dx=1e-3, nsteps=9000, nramp=2000, dumpevery=100)),
            ("braz_dx0.5", dict(dx=5e-4, nsteps=17000, nramp=4000, dumpevery=100))]
    with ThreadPoolExecutor(ARGS.jobs) as ex:
        futs = {tag: ex.submit(run, "brazilian", tag, **v) for tag, v in jobs}
        for tag, v in jobs:
            h = futs[tag].result()
            p, _ = peak(h)
            out[tag] = dict(dx=v["dx"], peak=p, ratio_sigma_t=p / (S * SIGMA_C / M_B),
                            hb_centre=SIGMA_C * (math.sqrt(M_B ** 2 + 64 * S) - M_B) / 32,
                            first=first_damage(rundir("brazilian") / f"{tag}.dump", v["dx"]),
                            curve=h[:, 1:3].tolist())
            out[tag]["ratio_hb"] = p / out[tag]["hb_centre"]
            plot_damage(rundir("brazilian") / f"{tag}.dump", FIG / f"{tag}.png",
                        f"Brazilian disc, dx {v['dx'] * 1e3:g} mm: damage after the peak", frame=-1)
    return out


def first_damage(dump, dx):
    """Where damage starts in a Brazilian disc: the first snapshot with damage."""
    sys.path.insert(0, str(REPO / "python"))
    from lammps_gpd.dump import read_dump
    snaps = read_dump(dump)
    c0 = snaps[0][2]
    xc, yc = c0["x"].mean(), c0["y"].mean()
    R = 0.5 * (c0["x"].max() - c0["x"].min() + dx)
    for step, _, c in snaps:
        d = c["damage"] > 0
        if d.any():
            r = np.hypot(c["x"][d] - xc, c["y"][d] - yc) / R
            return dict(step=int(step), n=int(d.sum()), r_min=float(r.min()), r_mean=float(r.mean()),
                        r_max=float(r.max()), x_max=float(np.abs(c["x"][d] - xc).max() / R))
    return None


@case
def flawed_2d():
    """Uniaxial compression of specimens with one and with two stepped flaws (dx 0.5 mm); the
    flaw faces and cracks carry frictionless contact (fix gpd/friction mu_k 0)."""
    # 20 x 40 mm; flaws 6 mm long at 45 degrees to the load axis
    L, ang = 6e-3, math.radians(45.0)
    dxf, dyf = 0.5 * L * math.sin(ang), 0.5 * L * math.cos(ang)

    def seg(cx, cy):
        return f"flaw {cx - dxf:.6g} {cy - dyf:.6g} {cx + dxf:.6g} {cy + dyf:.6g}"

    # two stepped flaws: the same orientation, centres 8 mm apart along the load axis
    jobs = [("flaw_one", seg(0.01, 0.02)),
            ("flaw_two", seg(0.01, 0.016) + " " + seg(0.01, 0.024))]
    out = {}
    with ThreadPoolExecutor(ARGS.jobs) as ex:
        futs = {tag: ex.submit(run, "compression", tag, dx=5e-4, rate=20.0, strain_end=0.0024, flaws=f,
                               mu=0.0, dargs="smooth yes", dumpevery=250) for tag, f in jobs}
        for tag, f in jobs:
            h = futs[tag].result()
            p, e = peak(h)
            out[tag] = dict(flaws=f, peak=p, ratio=p / SIGMA_C, curve=h[:, 1:3].tolist())
            # the last snapshot before the peak: wing cracks (and coalescence) before the collapse
            kpk = int(np.argmax(h[:, 2]))
            snaps = __import__("lammps_gpd.dump", fromlist=["read_dump"]).read_dump(
                rundir("compression") / f"{tag}.dump")
            frame = max(k for k, sn in enumerate(snaps) if sn[0] <= h[kpk, 0])
            plot_damage(rundir("compression") / f"{tag}.dump", FIG / f"{tag}.png",
                        f"{'one flaw' if tag == 'flaw_one' else 'two stepped flaws'}: damage at step "
                        f"{int(snaps[frame][0])}, before the peak", frame=frame, flaws=f)
            out[tag]["plotted_step"] = int(snaps[frame][0])
    return out


def plot_damage(dump, png, title, frame=-1, flaws=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from lammps_gpd.dump import read_dump
    step, _, c = read_dump(dump)[frame]
    FIG.mkdir(parents=True, exist_ok=True)
    w = c["x"].max() - c["x"].min()
    h = c["y"].max() - c["y"].min()
    fig, ax = plt.subplots(figsize=(4.4 * max(w / h, 0.5) + 1.6, 4.4))
    sc = ax.scatter(c["x"] * 1e3, c["y"] * 1e3, c=c["damage"], s=2.0, cmap="inferno_r", vmin=0.0, vmax=0.6,
                    marker="s", linewidths=0)
    if flaws:
        v = [float(t) for t in flaws.replace("flaw", " ").split()]
        for k in range(0, len(v), 4):
            ax.plot([v[k] * 1e3, v[k + 2] * 1e3], [v[k + 1] * 1e3, v[k + 3] * 1e3], "c-", lw=1.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(title, fontsize=8)
    fig.colorbar(sc, ax=ax, label="damage D")
    fig.tight_layout()
    fig.savefig(png, dpi=140)
    plt.close(fig)


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--jobs", type=int, default=2)
    ARGS = ap.parse_args()
    res_file = HERE / "results.json"
    results = json.loads(res_file.read_text()) if res_file.exists() else {}
    for name, fn in CASES.items():
        if ARGS.only and name not in ARGS.only:
            continue
        print(f"[strength] {name} ...", flush=True)
        results[name] = fn()
        res_file.write_text(json.dumps(results, indent=1))
    write_report(results)


def save_figure(fig, ax, name, xlabel, ylabel, fontsize=8):
    import matplotlib.pyplot as plt
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=fontsize)
    fig.tight_layout()
    fig.savefig(FIG / name, dpi=130)
    plt.close(fig)


def plot_curves(plt, runs):
    """Axes with the stress-strain curve of each run (label -> result with a 'curve')."""
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for label, r in runs.items():
        c = np.array(r["curve"])
        ax.plot(c[:, 0] * 1e3, c[:, 1] / 1e6, label=label)
    return ax


def write_report(results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIG.mkdir(parents=True, exist_ok=True)
    lines = ["# Strength validation (bench/strength/run.py)", "",
             "Granite, potentials/rock.gpd: sigma_c 200 MPa, m_b 32, s 1, a 0.5; h = 1.5 dx; brittle law,",
             "cone auto. Peaks are the largest axial stress at the moving ends.", ""]
    if "ucs_2d" in results:
        lines += ["## Uniaxial compression, plane strain, 20 x 40 mm", "",
                  "| run | dx (mm) | strain rate (1/s) | peak (MPa) | peak / sigma_c |", "|---|---|---|---|---|"]
        ucs = results["ucs_2d"]
        lines += [f"| {tag} | {r['dx'] * 1e3:g} | {r['rate']:g} | {r['peak'] / 1e6:.2f} | {r['ratio']:.4f} |"
                  for tag, r in ucs.items()]
        ax = plot_curves(plt, {f"dx {r['dx'] * 1e3:g} mm, {r['rate']:g}/s": r for r in ucs.values()})
        ax.axhline(SIGMA_C / 1e6, color="k", ls=":", lw=1, label="sigma_c")
        save_figure(ax.figure, ax, "ucs_2d.png", "axial strain (1e-3)", "axial stress (MPa)", fontsize=7)
        lines += ["", "![](../../doc/figures/ucs_2d.png)", ""]
    if "biaxial_2d" in results:
        lines += ["## Biaxial compression, plane strain (dx 0.5 mm, 20/s)", "",
                  "| sigma_3 (MPa) | peak sigma_1 (MPa) | Hoek-Brown (MPa) | ratio |", "|---|---|---|---|"]
        fig, ax = plt.subplots(figsize=(5, 3.5))
        s3 = np.linspace(0, 0.22 * SIGMA_C, 100)
        ax.plot(s3 / 1e6, hb_sigma1(s3) / 1e6, "k-", label="Hoek-Brown")
        for tag, r in results["biaxial_2d"].items():
            lines.append(f"| {r['sigma3'] / 1e6:g} | {r['peak'] / 1e6:.1f} | {r['hb'] / 1e6:.1f} | {r['ratio']:.4f} |")
            ax.plot(r["sigma3"] / 1e6, r["peak"] / 1e6, "o", color="C0")
        for tag, r in results.get("triaxial_3d", {}).items():
            ax.plot(r["sigma3"] / 1e6, r["peak"] / 1e6, "s", color="C1")
        ax.plot([], [], "o", color="C0", label="GPD 2D biaxial")
        if "triaxial_3d" in results:
            ax.plot([], [], "s", color="C1", label="GPD 3D triaxial")
        save_figure(fig, ax, "hoek_brown_peaks.png", "sigma_3 (MPa)", "peak sigma_1 (MPa)")
        lines += ["", "![](../../doc/figures/hoek_brown_peaks.png)", ""]
    if "triaxial_3d" in results:
        lines += ["## Uniaxial and triaxial compression, 3D (10 x 10 x 20 mm, dx 1 mm, 20/s)", "",
                  "| sigma_3 (MPa) | peak sigma_1 (MPa) | Hoek-Brown (MPa) | ratio |", "|---|---|---|---|"]
        for tag, r in results["triaxial_3d"].items():
            lines.append(f"| {r['sigma3'] / 1e6:g} | {r['peak'] / 1e6:.1f} | {r['hb'] / 1e6:.1f} | {r['ratio']:.4f} |")
        lines.append("")
    if "brazilian" in results:
        lines += ["## Brazilian disc, D = 40 mm, arcs 2 x 8 deg", "",
                  "Tension cut-off sigma_t = s sigma_c / m_b = 6.25 MPa (granite's 6.9 MPa is above the tip);",
                  "Hoek-Brown at the disc centre (sigma_1' = 3 sigma, sigma_3' = -sigma): 6.16 MPa.", "",
                  "| run | peak 2P/(pi D t) (MPa) | / sigma_t | / HB centre | first damage: r/R min, mean, max; max abs(x)/R |",
                  "|---|---|---|---|---|"]
        for tag, r in results["brazilian"].items():
            f = r["first"] or {}
            lines.append(f"| {tag} | {r['peak'] / 1e6:.3f} | {r['ratio_sigma_t']:.4f} | {r['ratio_hb']:.4f} | "
                         f"{f.get('r_min', float('nan')):.2f}, {f.get('r_mean', float('nan')):.2f}, "
                         f"{f.get('r_max', float('nan')):.2f}; {f.get('x_max', float('nan')):.3f} |")
        lines.append("")
        lines += ["![](../../doc/figures/braz_dx0.5.png)", ""]
    if "flawed_2d" in results:
        lines += ["## Flawed specimens (plane strain, dx 0.5 mm, 6 mm flaws at 45 deg, frictionless contact)", "",
                  "| run | peak (MPa) | peak / sigma_c |", "|---|---|---|"]
        lines += [f"| {tag} | {r['peak'] / 1e6:.1f} | {r['ratio']:.3f} |" for tag, r in results["flawed_2d"].items()]
        ax = plot_curves(plt, results["flawed_2d"])
        save_figure(ax.figure, ax, "flawed_stress_strain.png", "axial strain (1e-3)", "axial stress (MPa)")
        lines += ["", "![](../../doc/figures/flaw_one.png) ![](../../doc/figures/flaw_two.png)",
                  "![](../../doc/figures/flawed_stress_strain.png)", ""]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
