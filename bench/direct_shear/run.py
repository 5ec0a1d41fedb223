"""Direct shear of a granite block cut by a plane, against Coulomb friction.

bench/direct_shear/in.direct_shear: a 30 x 16 mm plane-strain block (dx 1 mm) cut by the
plane y = 0, its square lattice turned by `theta` to the plane; the lower half is held, the
upper half pressed onto it by sigma_n = 10 MPa and sheared along the plane at vs.  A Coulomb
interface (fix gpd/friction mu_k = mu) carries tau = mu sigma_n while it slides, whatever the
angle of the lattice, and dissipates mu sigma_n per unit area and unit slip.

    .venv/bin/python bench/direct_shear/run.py                 # theta 0/30/45 x mu 0/0.3/0.5/0.7 + rate check
    .venv/bin/python bench/direct_shear/run.py --vs 0.25 --cases 30:0.5     # a check (not the sweep)
    .venv/bin/python bench/direct_shear/run.py --report-only   # results.md + figure from results.json

Run parameters: vs = 1 m/s, slide = 0.5 mm (the input's defaults are 0.2 m/s and 1 mm,
250000 steps); with dt = 2e-5 dx / (1 m/s) that is 25000 steps of sliding.  Before it the
normal load rises linearly over 6000 steps (`ramp`, two periods of the upper half's
vertical oscillation) and is held for 3000 more (`settle` 9000 in all): applied at once (the
input's default, ramp 0, settle 3000) it rings between 1 and 16 MPa with a period of about
3000 steps that decays over some 10^5 steps, and at vs 0.5-1 m/s the shear stress measured at
the lower grip then oscillates with it (tau/sigma_n 0.33 instead of 0.5 at theta 30, vs 0.5).
Quasi-static check (part of the sweep): theta 0/30/45 with mu 0.5, and theta 30/45 with
mu 0.7, again at vs / 2 (the same slide): tau/sigma_n must change by less than 0.5 %.
Lattice offset check (part of the sweep): at theta 0 and 45 deg a row of particles lies
exactly on the plane y = 0 (fix gpd/damage puts a particle on a flaw on the side of its
normal); theta 0 and 45 with mu 0.5 are run again with the lattice origin moved by
(0.25, 0.25) spacings (`shift 0.25`), where no particle is on the plane.

Definitions (slip s = displacement of the upper grip along x since the start of shearing):
  * tau/sigma_n = mean shear stress / mean normal stress (both from the force on the held
    lower grip, per unit length of the plane) over the steady part, s >= 0.3 slide;
  * W ratio = W_fric / (mu integral N ds_p) over the same steady part, W_fric the increase of
    the frictional work of fix gpd/friction over it; the reference is taken at the plane and
    independently of the fix: s_p is the slip across the plane (mean x of the particles
    within 1.5 spacings above it minus that of those below), N the normal force on it from the
    upper half's momentum balance, N = M dV/dt - P (M, V its mass and vertical velocity, P the
    applied load), both every 20 steps, the integral as sum of N over each interval times its
    slip.  While the plane slides steadily this is the grips' sigma_n L times the grip's
    displacement (also reported, "W ratio at the grips"); where the interface oscillates
    (mu 0.7 at theta 30 and 45) the normal force on the plane and its slip rate swing
    together (slip rate 1 +- 0.5 m/s) and the grips' product misses 2 % of the dissipation.
    mu = 0: W_fric / (integral N ds_p) itself (should be 0).  Also reported: the ratio over
    the whole shearing run (from s = 0: it includes the elastic shear of the halves before
    the plane slides).
Targets (the issue): tau/sigma_n = mu within 3 %, W_fric = mu integral(sigma_n ds) within 2 %;
mu = 0: |tau|/sigma_n <= 0.01 (shear stress ~ 0).  Writes results.json, results.md and
doc/figures/direct_shear.png; the runtime (wall, and CPU summed) is printed.
"""

import argparse
import json
import math
import os
import pathlib
import sys
import time
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
BIN = pathlib.Path(sys.executable).parent
LMP = BIN / "lmp"
WORK = HERE / "work"
FIG = REPO / "doc" / "figures"
PLUGIN = BIN.parent / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages" / "lammps_gpd" / "gpdplugin.so"


def plugin_id():
    """sha1 (10 hex digits) and mtime of the installed plugin: it may be rebuilt during a sweep."""
    import hashlib
    try:
        return (hashlib.sha1(PLUGIN.read_bytes()).hexdigest()[:10] + " "
                + time.strftime("%H:%M:%S", time.gmtime(PLUGIN.stat().st_mtime)))
    except OSError:
        return "unknown"


def wait_plugin_stable(quiet=30.0):
    """Wait until the plugin file has not changed for `quiet` seconds (a rebuild is installing it)."""
    for _ in range(60):
        try:
            age = time.time() - PLUGIN.stat().st_mtime
        except OSError:
            age = 0.0
        if age >= quiet:
            return
        time.sleep(quiet - age + 1.0)


def launch(cmd, cwd, tag, attempts=3):
    """Run cmd; on failure (e.g. the plugin .so replaced under the run) keep the log as
    log.<tag>.fail<k>, wait for a stable plugin and retry.  Returns (ok, rusage, plugin id at the start of the last attempt)."""
    for attempt in range(1, attempts + 1):
        wait_plugin_stable()
        plug = plugin_id()
        p = subprocess.Popen(cmd, cwd=cwd, env=dict(os.environ, OMP_NUM_THREADS="1"))
        _, status, ru = os.wait4(p.pid, 0)
        if os.waitstatus_to_exitcode(status) == 0:
            return True, ru, plug
        log = pathlib.Path(cwd) / f"log.{tag}"
        if log.exists():
            log.rename(pathlib.Path(cwd) / f"log.{tag}.fail{attempt}")
        print(f"  {tag}: failed (attempt {attempt})", flush=True)
    return False, ru, plug


def git_head():
    try:
        return subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
    except OSError:
        return "unknown"

VS, SLIDE, SHIFT = 1.0, 0.5e-3, 0.0
RAMP, SETTLE = 6000, 9000         # steps at dx 1 mm (scaled by 1 mm / dx)
SN, L = 10e6, 0.03
THETAS = (0.0, 30.0, 45.0)
MUS = (0.0, 0.3, 0.5, 0.7)
TOL_TAU, TOL_W, TOL_0 = 0.03, 0.02, 0.01
WINDOW = 0.3                      # steady part: s >= WINDOW * slide


def run_case(theta, mu, vs=VS, slide=SLIDE, shift=SHIFT, dx=1e-3):
    tag = f"ds_t{theta:g}_mu{mu:g}_vs{vs:g}_sl{slide * 1e3:g}_sh{shift:g}_dx{dx * 1e3:g}"
    cmd = [str(LMP), "-in", str(HERE / "in.direct_shear"), "-log", f"log.{tag}", "-screen", "none", "-nocite"]
    scale = 1e-3 / dx
    for k, v in dict(tag=tag, theta=theta, mu=mu, vs=vs, slide=slide, shift=shift, dx=dx,
                     ramp=round(RAMP * scale), settle=round(SETTLE * scale)).items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    t0 = time.time()
    ok, ru, plug = launch(cmd, WORK, tag)
    if not ok:
        return dict(failed=tag)
    h = np.loadtxt(WORK / f"{tag}.txt")
    r = dict(theta=theta, mu=mu, vs=vs, slide=slide, shift=shift, dx=dx, tag=tag,
             wall_s=time.time() - t0, cpu_s=ru.ru_utime + ru.ru_stime, plugin=sorted({plug, plugin_id()}))
    r.update(measure(h, mu, slide, dt=2e-5 * dx))
    judge(r)
    print(f"  {tag}: tau/sn {r['tau_sn']:.5f} W ratio {fmt(r['w_ratio'], 5)} {r['verdict']}  "
          f"wall {r['wall_s']:.0f} s cpu {r['cpu_s']:.0f} s", flush=True)
    return r


def measure(h, mu, slide, dt):
    # the input's shear column is -f_hold[1]/L, negative when the friction resists the upper
    # half's motion (+x): tau = -shear is positive against the sliding
    s, sn, tau, w = h[:, 1], h[:, 2], -h[:, 3], h[:, 4]
    st = s >= WINDOW * slide
    tau_sn = float(tau[st].mean() / sn[st].mean())
    ratio_series = tau[st] / sn[st]
    i0 = int(np.argmax(st))
    # the reference at the plane: over each output interval the mean normal force on the plane
    # from the upper half's momentum balance, N = M dV/dt - P (V its vertical velocity, P the
    # applied load, negative downwards), times the slip across the plane in that interval
    s_if, vy, p_app, m_top = h[:, 5], h[:, 6], h[:, 7], h[0, 8]
    t = h[:, 0] * dt
    n_if = m_top * np.diff(vy) / np.diff(t) - 0.5 * (p_app[1:] + p_app[:-1])
    def integral_if(i):
        return float(np.sum(n_if[i:] * np.diff(s_if[i:])))
    def integral_grip(i):    # the grips' sigma_n L on the upper grip's displacement (as before)
        return float(np.sum(0.5 * (sn[i:][1:] + sn[i:][:-1]) * np.diff(s[i:]))) * L
    dw, dw_w = float(w[-1] - w[0]), float(w[-1] - w[i0])
    integ, integ_w, integ_g = integral_if(0), integral_if(i0), integral_grip(i0)
    m = mu if mu > 0 else 1.0
    return dict(tau_sn=tau_sn, tau_sn_std=float(ratio_series.std()), tau_sn_min=float(ratio_series.min()),
                tau_sn_max=float(ratio_series.max()), sn_mean=float(sn[st].mean()), slip_end=float(s[-1]),
                sn_if_mean=float(n_if[i0:].mean() / L), slip_if=float(s_if[-1] - s_if[i0]),
                slip_grip=float(s[-1] - s[i0]),
                w_fric=dw_w, int_sn_ds=integ_w, w_ratio=dw_w / (m * integ_w),
                int_sn_ds_grip=integ_g, w_ratio_grip=dw_w / (m * integ_g),
                w_fric_total=dw, int_sn_ds_total=integ, w_ratio_total=dw / (m * integ),
                curve=[[float(f"{v:.5g}") for v in row]
                       for row in np.c_[s, tau / np.where(sn != 0, sn, np.nan)][:: max(1, len(s) // 400)]])


def judge(r):
    if r["mu"] == 0.0:
        r["tau_err"] = abs(r["tau_sn"])
        ok = r["tau_err"] <= TOL_0
    else:
        r["tau_err"] = r["tau_sn"] / r["mu"] - 1.0
        r["w_err"] = r["w_ratio"] - 1.0
        ok = abs(r["tau_err"]) <= TOL_TAU and abs(r["w_err"]) <= TOL_W
    r["verdict"] = "pass" if ok else "miss"


def fmt(x, d=4):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vs", type=float, default=VS)
    ap.add_argument("--slide", type=float, default=SLIDE)
    ap.add_argument("--shift", type=float, default=SHIFT)
    ap.add_argument("--dx", type=float, default=1e-3)
    ap.add_argument("--cases", nargs="*", help="theta:mu pairs (a check)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    f = HERE / "results.json"
    res = json.loads(f.read_text()) if f.exists() else {}
    if not args.report_only:
        WORK.mkdir(exist_ok=True)
        t0 = time.time()
        if args.cases:
            jobs = [dict(theta=float(c.split(":")[0]), mu=float(c.split(":")[1]), vs=args.vs, slide=args.slide,
                         shift=args.shift, dx=args.dx) for c in args.cases]
        else:
            jobs = [dict(theta=t, mu=m) for t in THETAS for m in MUS]
            jobs += [dict(theta=t, mu=0.5, vs=0.5 * VS) for t in THETAS]           # quasi-static check
            jobs += [dict(theta=t, mu=0.7, vs=0.5 * VS) for t in (30.0, 45.0)]
            jobs += [dict(theta=t, mu=0.5, shift=0.25) for t in (0.0, 45.0)]       # no particle on the plane
        with ThreadPoolExecutor(args.jobs) as ex:
            out = list(ex.map(lambda j: run_case(**j), jobs))
        wall = time.time() - t0
        failed = [r["failed"] for r in out if "failed" in r]
        out = [r for r in out if "failed" not in r]
        if failed:
            print("FAILED runs (not in the results):", " ".join(failed))
        cpu = sum(r["cpu_s"] for r in out)
        print(f"runtime: {wall:.0f} s wall with {args.jobs} runs at once on {os.cpu_count()} cores, "
              f"{cpu:.0f} s CPU summed over {len(out)} runs (load average {os.getloadavg()[0]:.1f})")
        meta = dict(failed=failed, git=git_head(), plugins=sorted({p for r in out for p in r["plugin"]}), wall_s=wall, cpu_s=cpu, load=os.getloadavg()[0],
                    date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()))
        res = json.loads(f.read_text()) if f.exists() else {}     # again: another invocation may have written
        if args.cases:
            res.setdefault("checks", []).append(dict(meta, cases=out))
        else:
            res["sweep"] = dict(meta, vs=VS, slide=SLIDE, shift=SHIFT,
                                cases=[r for r in out if r["vs"] == VS and r["shift"] == SHIFT],
                                quasi_static=[r for r in out if r["vs"] != VS],
                                shift0=[r for r in out if r["shift"] != SHIFT])
        f.write_text(json.dumps(res, indent=1))
    report(res)


def report(res):
    sw = res.get("sweep")
    lines = ["# Direct shear of a block cut by a plane: tau / sigma_n and frictional work", "",
             "Generated by `bench/direct_shear/run.py` (definitions and targets in its docstring).", ""]
    if sw:
        lines += [f"Run {sw['date']}, {sw['wall_s']:.0f} s wall ({sw['cpu_s']:.0f} s CPU summed, load average "
                  f"{sw['load']:.1f} on 2 cores; git {sw.get('git', '?')}, plugin {', '.join(sw.get('plugins', []))}); sigma_n = 10 MPa, vs = {sw['vs']:g} m/s, slide = "
                  f"{sw['slide'] * 1e3:g} mm, lattice origin shift {sw['shift']:g} dx, dx 1 mm.", "",
                  "| theta (deg) | mu | tau/sigma_n | (tau/sigma_n)/mu - 1 | min / max of tau/sigma_n (steady part) | "
                  "W_fric (J) | mu int(N ds_p) at the plane (J) | W ratio | W ratio at the grips | W ratio whole run | verdict |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(sw["cases"], key=lambda r: (r["mu"], r["theta"])):
            mi = r["mu"] * r["int_sn_ds"]
            lines.append(f"| {r['theta']:g} | {r['mu']:g} | {r['tau_sn']:.5f} | "
                         f"{(fmt(r['tau_err'] * 100, 2) + ' %') if r['mu'] > 0 else 'n/a'} | "
                         f"{r['tau_sn_min']:.4f} / {r['tau_sn_max']:.4f} | {r['w_fric']:.3f} | {mi:.3f} | "
                         f"{fmt(r['w_ratio'], 5)} | {fmt(r.get('w_ratio_grip'), 5)} | {fmt(r['w_ratio_total'], 5)} | "
                         f"{r['verdict']} |")
        fin = [r for r in sw["cases"] if r["mu"] > 0]
        z = [r for r in sw["cases"] if r["mu"] == 0]
        wt = max(fin, key=lambda r: abs(r["tau_err"]))
        ww = max(fin, key=lambda r: abs(r["w_err"]))
        lines += ["", f"* worst tau/sigma_n: theta {wt['theta']:g}, mu {wt['mu']:g}: {wt['tau_err'] * 100:+.2f} %",
                  f"* worst W ratio: theta {ww['theta']:g}, mu {ww['mu']:g}: {ww['w_err'] * 100:+.2f} %"]
        if z:
            w0 = max(z, key=lambda r: abs(r["tau_sn"]))
            lines.append(f"* mu = 0: largest |tau|/sigma_n = {abs(w0['tau_sn']):.2e} (theta {w0['theta']:g}); "
                         f"W_fric = {max(abs(r['w_fric']) for r in z):.2e} J")
        n = sum(r["verdict"] == "pass" for r in sw["cases"])
        lines += [f"* {n} of {len(sw['cases'])} cases pass", ""]
        base = {(r["theta"], r["mu"]): r for r in sw["cases"]}
        if sw.get("quasi_static"):
            lines += ["Quasi-static check (vs halved, same slide):", "",
                      "| theta | mu | tau/sigma_n at vs | at vs/2 | change | W ratio at vs | at vs/2 |",
                      "|---|---|---|---|---|---|---|"]
            for r in sw["quasi_static"]:
                b = base[(r["theta"], r["mu"])]
                lines.append(f"| {r['theta']:g} | {r['mu']:g} | {b['tau_sn']:.5f} | {r['tau_sn']:.5f} | "
                             f"{(r['tau_sn'] / b['tau_sn'] - 1) * 100:+.3f} % | {b['w_ratio']:.5f} | {r['w_ratio']:.5f} |")
            lines.append("")
        if sw.get("shift0"):
            lines += ["Lattice offset (shift 0.25: no particle on the plane; the sweep has a row on it at theta 0 and 45):", "",
                      "| theta | mu | tau/sigma_n | W ratio | verdict | tau/sigma_n with shift 0 |",
                      "|---|---|---|---|---|---|"]
            for r in sw["shift0"]:
                b = base[(r["theta"], r["mu"])]
                lines.append(f"| {r['theta']:g} | {r['mu']:g} | {r['tau_sn']:.5f} | {r['w_ratio']:.5f} | "
                             f"{r['verdict']} | {b['tau_sn']:.5f} |")
            lines.append("")
    for c in res.get("checks", []):
        lines += [f"Check ({c['date']}):", "", "| theta | mu | vs | slide (mm) | shift | dx (mm) | tau/sigma_n | W ratio | verdict |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for r in c["cases"]:
            lines.append(f"| {r['theta']:g} | {r['mu']:g} | {r['vs']:g} | {r['slide'] * 1e3:g} | {r['shift']:g} | "
                         f"{r['dx'] * 1e3:g} | {r['tau_sn']:.5f} | {fmt(r['w_ratio'], 5)} | {r['verdict']} |")
        lines.append("")
    lines += ["![direct shear](../../doc/figures/direct_shear.png)", ""]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")
    if sw:
        figure(sw)


def figure(sw):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIG.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7.6, 4.6))
    styles = {0.0: "-", 30.0: "--", 45.0: ":"}
    for k, mu in enumerate(MUS):
        ax.axhline(mu, color=f"C{k}", lw=3, alpha=0.25)
        for r in sw["cases"]:
            if r["mu"] != mu:
                continue
            c = np.array(r["curve"])
            ax.plot(c[:, 0] * 1e3, c[:, 1], styles[r["theta"]], color=f"C{k}", lw=0.7,
                    label=f"theta {r['theta']:g}" if k == 2 else None)
    for k, mu in enumerate(MUS):
        ax.plot([], [], color=f"C{k}", lw=3, alpha=0.4, label=f"mu = {mu:g}")
    ax.axvline(WINDOW * sw["slide"] * 1e3, color="k", lw=0.5, ls="-.")
    ax.set_xlabel("slip of the upper half (mm)")
    ax.set_ylabel("tau / sigma_n")
    ax.set_ylim(-0.05, 1.2)
    ax.set_title(f"Direct shear, sigma_n 10 MPa, vs {sw['vs']:g} m/s (dash-dot: start of the averaging);\n"
                 "mu 0.7 at theta 30 and 45 keeps oscillating (about 180 kHz)", fontsize=8)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(FIG / "direct_shear.png", dpi=130)


if __name__ == "__main__":
    main()
