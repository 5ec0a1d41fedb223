"""Slip of a closed joint under confinement against the single-plane-of-weakness theory.

A granite specimen (potentials/rock.gpd, E 69 GPa, nu 0.26; the rock made unbreakable) is
cut right through by one closed joint whose normal makes `beta` with the loading axis; it is
confined by sigma_3 = 20 MPa (surface loads that hold the initial uniform stress) and loaded
axially at the strain rate 20/s.  The joint faces are a Coulomb interface (fix gpd/friction
mu_k = mu).  Jaeger's single plane of weakness slides at

    sigma_1 = sigma_3 + 2 mu sigma_3 / ((1 - mu cot beta) sin 2 beta),

i.e. (sigma_1 - sigma_3) / sigma_3 = 2 mu / ((1 - mu cot beta) sin 2 beta), U-shaped in beta
with its minimum at beta = 45 deg + atan(mu) / 2; where 1 - mu cot beta <= 0 the joint is
locked (it never slides); with mu = 0 it slides at once (sigma_1 = sigma_3).

    .venv/bin/python bench/joint_slip/run.py                 # 2D sweep (plane strain, in.joint_slip)
    .venv/bin/python bench/joint_slip/run.py --dim 3         # 3D sweep (in.joint_slip_3d)
    # checks (each appends to "checks" in results.json):
    .venv/bin/python bench/joint_slip/run.py --dx 5e-4 --cases 0.5:60 0.3:50 0.7:70 0.5:80 0:60
    .venv/bin/python bench/joint_slip/run.py --ranks 2 --cases 0.5:60 0.5:80
    .venv/bin/python bench/joint_slip/run.py --dim 3 --ranks 2 --cases 0.5:60
    .venv/bin/python bench/joint_slip/run.py --rate 10 --cases 0.5:60 0.5:80     # rate
    .venv/bin/python bench/joint_slip/run.py --joff 0.5 --cases 0.5:60 0.5:80    # joint position
    .venv/bin/python bench/joint_slip/run.py --dim 3 --dump --cases 0.5:60       # face traction
    .venv/bin/python bench/joint_slip/run.py --report-only   # results.md + figure from results.json

A sweep (no --cases, default dx/ranks/rate/joff) replaces that dimension's section of
results.json; a run with --cases, --dx, --ranks, --rate, --joff or --dump is a check, stored
under "checks" and compared with the sweep's value of the same case (joint offset 0.25 dx).
With --dump, 12 snapshots are written and the contact forces summed over one face give the
face's tangential / normal ratio against the slip (= mu while the whole face slides).  Runs 2 LAMMPS processes at once (--jobs); logs and
histories go to bench/joint_slip/work/ (git-ignored).

Set-up (both dimensions):
  * 2D: 20 mm wide, dx 1 mm, plane strain.  3D: 10 x 10 mm prism, sigma_2 = sigma_3.
  * Height: the joint must leave through the sides, not through the loading plates (4 layers
    at each end, moving as rigid plates along the axis; a joint that cuts them cannot slide
    and stays locked: beta 80 in a 20 x 40 mm specimen rose past 220 MPa).  Its trace rises by
    (width/2) tan(beta) from the centre, so height = max(40 mm (2D) / 20 mm (3D),
    2 (n_w/2 tan(beta) + grip + 2) dx): 2D 40/40/46/66/120 mm at beta 40/50/60/70/80.
  * The joint passes `joff` = 0.25 dx beside the centre, so that it does not run exactly
    through a row of particles (at beta = 45 deg through the centre it would).  The 3D sweep
    is run at joff 0.25 and 0.5 dx: the 3D results depend on where the plane cuts the
    lattice (a check scans joff); at 0.25 dx the mu = 0 runs at beta 50 and 60 blew up
    (particles at the prism's x = 0 edge, 0.07 dx from the plane, were ejected) until the
    contact's overlap term became a velocity target (18 Dec): now (s1 - s3)/s3 = 0.027, 0.042.
  * strain_end: 2.5 x the elastic strain at slip, (sigma_1 - sigma_3)_Jaeger / E' (E' = E /
    (1 - nu^2) in plane strain, E in 3D), at least 0.001; locked cases: the strain of an
    elastic (sigma_1 - sigma_3) = 10 sigma_3; mu = 0: max(0.002, 15 rate H / c_p), about six
    periods of the sliding halves' free oscillation.

Measured sliding stress (the definition):
  * mu > 0: W(strain) the frictional work (fix gpd/friction, f_fric[1]); its rate
    dW/d(strain) taken over windows of 5 % of the run; the onset of sliding e_on = the first
    strain at which that rate reaches half its maximum over the run (the rate jumps by
    orders of magnitude when the joint slides; its later value falls in some cases, so the
    maximum, not the late rate, is the reference).  Sliding stress = the mean axial stress
    over [e_on, strain_end] (its standard deviation is reported too).
  * mu = 0 (no frictional work): the mean axial stress over the second half of the run.
  * Also reported: the peak axial stress (the onset of sliding, before the plateau) and its
    ratio to Jaeger; the slip at the end, estimated from the inelastic axial shortening
    (strain_end - (sigma_end - sigma_start) / E') * height / sin(beta).
  * Slid or not: slid when the axial stress at the end (mean over the last 10 % of the run)
    is below sigma_start + 0.5 E' strain_end (half the elastic rise).  A case that did not
    slide has no sliding stress (reported as its final stress).

Targets (the issue): mu = 0.3, 0.5, 0.7 at >= 4 angles, the measured sliding stress
sigma_1 / Jaeger's sigma_1 within 10 % (0.9 <= ratio <= 1.1; the ratio of sigma_1 - sigma_3,
stricter, is reported too); mu = 0: (sigma_1 - sigma_3) / sigma_3 <= 0.1; locked angles
(1 - mu cot beta <= 0): no sliding.  Writes results.json, results.md and
doc/figures/joint_slip.png; the runtime (wall, and CPU summed over the runs) is printed, and
the plugin's sha1/mtime is recorded per run (the plugin may be rebuilt during a sweep).
Default sweeps: 2D 23 runs, about 2 min on 2 cores (170 s CPU); 3D 29 runs (mu 0.3, 0.5
and 0.7 at 40-70 deg, both joint positions), about 13 min on 2 otherwise idle cores.
"""

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
BIN = pathlib.Path(sys.executable).parent
LMP = BIN / "lmp"
MPIRUN = BIN / "mpirun"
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

E, NU = 69e9, 0.26
CP = 5644.3                    # P-wave speed reported by pair gpd/bond (m/s)
SIG3 = 20e6
GRIP = 4
RATE = 20.0
JOFF = 0.25                    # joint offset from the centre, in dx
TOL = 0.10                     # measured / Jaeger
TOL0 = 0.10                    # mu = 0: (sigma_1 - sigma_3) / sigma_3
MUS = (0.3, 0.5, 0.7)
BETAS = {2: (40.0, 50.0, 60.0, 70.0, 80.0), 3: (40.0, 50.0, 60.0, 70.0)}
LOCKED = {0.3: 10.0, 0.5: 20.0, 0.7: 30.0}    # 1 - mu cot beta < 0
JOFFS3 = (0.25, 0.5)           # 3D sweep: joint offsets (dx)


def sweep_cases(dim):
    """(mu, beta, joff) of a sweep; 3D at two joint positions (its results depend on it)."""
    if dim == 2:
        cases = [(mu, b) for mu in MUS for b in (LOCKED[mu],) + BETAS[2]]
        cases += [(0.0, b) for b in BETAS[2]]
        return [(mu, b, JOFF) for mu, b in cases]
    cases = [(0.5, LOCKED[0.5])] + [(mu, b) for mu in (0.3, 0.5, 0.7) for b in BETAS[3]]
    cases += [(0.0, 50.0), (0.0, 60.0)]
    # the locked case once (it does not slide at either offset)
    return [(mu, b, j) for j in JOFFS3 for mu, b in cases if j == JOFF or math.isfinite(jaeger(b, mu))]


def jaeger(beta, mu):
    """(sigma_1 - sigma_3) / sigma_3 at slip; inf where the joint is locked."""
    b = math.radians(beta)
    d = (1.0 - mu / math.tan(b)) * math.sin(2.0 * b)
    return 2.0 * mu / d if d > 0 else math.inf


def geometry(dim, beta, dx):
    width = 0.02 if dim == 2 else 0.01
    h0 = 0.04 if dim == 2 else 0.02
    nw = round(width / dx)
    rise = 0.5 * (nw - 1) * math.tan(math.radians(beta)) + JOFF     # in dx
    nh = max(round(h0 / dx), 2 * math.ceil(rise + GRIP + 2))
    return width, nh * dx


def strain_end(dim, beta, mu, height, rate):
    ep = modulus(dim)
    if mu == 0.0:
        return max(0.002, 15.0 * rate * height / CP)
    j = jaeger(beta, mu)
    if not math.isfinite(j):
        return 10.0 * SIG3 / ep
    return max(2.5 * j * SIG3 / ep, 0.001)


def face_series(dump, dim, beta, dx, joff):
    """Per snapshot: slip (relative tangential displacement of the particles within 2 dx of
    the joint, side A minus side B), the contact force summed over side A, its tangential /
    normal ratio (= mu while every contact slides), and the atoms with a contact force."""
    sys.path.insert(0, str(REPO / "python"))
    from lammps_gpd.dump import read_dump
    snaps = read_dump(dump)
    b = math.radians(beta)
    if dim == 2:
        n = np.array([-math.sin(b), math.cos(b)])
        keys, fkeys = ("x", "y"), ("f_fric[1]", "f_fric[2]")
    else:
        n = np.array([math.sin(b), 0.0, math.cos(b)])
        keys, fkeys = ("x", "y", "z"), ("f_fric[1]", "f_fric[2]", "f_fric[3]")
    c0 = snaps[0][2]
    X = np.c_[tuple(c0[k] for k in keys)]
    cen = 0.5 * (X.min(0) + X.max(0))
    cen[-1] += joff * dx
    d = (X - cen) @ n
    A, near = d > 0, np.abs(d) < 2 * dx
    out = []
    for step, _, c in snaps:
        u = np.c_[tuple(c[k] for k in keys)] - X
        f = np.c_[tuple(c[k] for k in fkeys)]
        jump = u[A & near].mean(0) - u[~A & near].mean(0)
        fa = f[A].sum(0)
        fn = float(fa @ n)
        ft = float(np.linalg.norm(fa - fn * n))
        out.append(dict(step=int(step), slip_dx=float(np.linalg.norm(jump - (jump @ n) * n)) / dx,
                        fn=fn, ratio=abs(ft / fn) if fn else math.nan,
                        atoms_in_contact=int((np.abs(f).sum(1) > 0).sum())))
    return out


def run_case(dim, mu, beta, dx, ranks, rate, dump=False, joff=JOFF):
    width, height = geometry(dim, beta, dx)
    eend = strain_end(dim, beta, mu, height, rate)
    tag = f"d{dim}_mu{mu:g}_b{beta:g}_dx{dx * 1e3:g}_np{ranks}_r{rate:g}" + (f"_j{joff:g}" if joff != JOFF else "")
    inp = HERE / ("in.joint_slip" if dim == 2 else "in.joint_slip_3d")
    cmd = [] if ranks == 1 else [str(MPIRUN), "-np", str(ranks)]
    cmd += [str(LMP), "-in", str(inp), "-log", f"log.{tag}", "-screen", "none", "-nocite"]
    for k, v in dict(tag=tag, beta=beta, mu=mu, dx=dx, height=height, rate=rate,
                     strain_end=eend, joff=joff * dx).items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    if dump:
        cmd += ["-var", "dumpevery", str(max(1, round(eend / (rate * 3e-5 * dx)) // 12))]
    t0 = time.time()
    ok, ru, plug = launch(cmd, WORK, tag)
    if not ok:
        return dict(failed=tag)
    wall = time.time() - t0
    h = np.loadtxt(WORK / f"{tag}.txt")
    out = dict(dim=dim, mu=mu, beta=beta, dx=dx, joff=joff, ranks=ranks, rate=rate, width=width, height=height,
               strain_end=eend, wall_s=wall, cpu_s=ru.ru_utime + ru.ru_stime, tag=tag,
               plugin=sorted({plug, plugin_id()}))
    out.update(measure(h, mu, dim, beta, height, dx))
    out["theory"] = jaeger(beta, mu)
    if dump:
        out["face"] = face_series(WORK / f"{tag}.dump", dim, beta, dx, joff)
        for q in out["face"]:
            print(f"    {tag} step {q['step']:6d} slip {q['slip_dx']:.3f} dx  face |Ft|/Fn {q['ratio']:.3f}  "
                  f"atoms in contact {q['atoms_in_contact']}")
    judge(out)
    print(f"  {tag}: {out['verdict']}  measured {out['measured']:.3f}  theory {out['theory']:.3f}  "
          f"wall {wall:.0f} s cpu {out['cpu_s']:.0f} s", flush=True)
    return out


def slope(x, y):
    return float(np.polyfit(x, y, 1)[0])


def modulus(dim):
    """Axial stiffness under a constant lateral stress: E / (1 - nu^2) in plane strain, E in 3D."""
    return E / (1.0 - NU * NU) if dim == 2 else E


def measure(h, mu, dim, beta, height, dx):
    e, s, w = h[:, 1], h[:, 2], h[:, 3]
    n = len(e)
    span = e[-1] - e[0]
    late = e >= e[0] + 0.6 * span
    end = e >= e[0] + 0.9 * span
    s_end = float(s[end].mean())
    # slid: the stress at the end is below half of the elastic line's rise
    slid = s_end < s[0] + 0.5 * modulus(dim) * e[-1]
    e_on = None
    if mu > 0.0:
        win = max(2, n // 20)
        rate = (w[win:] - w[:-win]) / (e[win:] - e[:-win])
        hit = np.nonzero(rate >= 0.5 * rate.max())[0] if rate.max() > 0 else []
        if len(hit):
            e_on = float(e[hit[0] + win // 2])
    else:
        e_on = float(e[0] + 0.5 * span)
    sel = e >= e_on if e_on is not None else e >= e[-1]
    plateau = float(s[sel].mean())
    # slip at the end, estimated from the inelastic axial shortening: its component along the
    # axis is slip * sin(beta)
    inel = max(0.0, e[-1] - (s_end - s[0]) / modulus(dim)) * height
    nstick, nslip = (h[-1, 4], h[-1, 5]) if h.shape[1] > 5 else (math.nan, math.nan)
    return dict(slid=bool(slid), e_on=e_on, sigma1=plateau, sigma1_std=float(s[sel].std()),
                sigma1_peak=float(s.max()), strain_peak=float(e[int(np.argmax(s))]),
                sigma1_final=s_end, sigma_start=float(s[0]),
                measured=(plateau - SIG3) / SIG3, slip_end_dx=inel / math.sin(math.radians(beta)) / dx,
                work_final=float(w[-1]), pairs0=float(h[0, 4] + h[0, 5]) if h.shape[1] > 5 else math.nan,
                pairs_end=float(nstick + nslip), pairs_slip_end=float(nslip),
                curve=[[float(f"{v:.5g}") for v in row] for row in h[:: max(1, n // 100), 1:4]])


def judge(r):
    if r["mu"] == 0.0:
        r["ratio"] = math.nan
        r["verdict"] = "pass" if r["slid"] and r["measured"] <= TOL0 else "miss"
    elif not math.isfinite(r["theory"]):
        r["ratio"] = math.nan
        r["verdict"] = "pass (locked)" if not r["slid"] else "miss (slid)"
    else:
        r["ratio"] = r["measured"] / r["theory"] if r["slid"] else math.nan
        # the issue's target is on sigma_1 itself; the ratio of sigma_1 - sigma_3 is also reported
        r["ratio_sigma1"] = r["sigma1"] / (SIG3 * (1.0 + r["theory"])) if r["slid"] else math.nan
        r["ratio_peak"] = r["sigma1_peak"] / (SIG3 * (1.0 + r["theory"])) if r["slid"] else math.nan
        ok = r["slid"] and abs(r["ratio_sigma1"] - 1.0) <= TOL
        r["verdict"] = "pass" if ok else ("miss" if r["slid"] else "miss (no slide)")


def load():
    f = HERE / "results.json"
    return json.loads(f.read_text()) if f.exists() else {}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dim", type=int, default=2, choices=(2, 3))
    ap.add_argument("--dx", type=float, default=1e-3)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--rate", type=float, default=RATE)
    ap.add_argument("--cases", nargs="*", help="mu:beta pairs (a check)")
    ap.add_argument("--joff", type=float, default=JOFF, help="joint offset from the centre in dx (a check)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--dump", action="store_true", help="dump 12 snapshots; face traction ratio against slip")
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    res = load()
    if not args.report_only:
        WORK.mkdir(exist_ok=True)
        check = bool(args.cases) or args.dump or args.joff != JOFF or args.dx != 1e-3 or args.ranks != 1 or args.rate != RATE
        cases = ([tuple(float(v) for v in c.split(":")) + (args.joff,) for c in args.cases] if args.cases
                 else sweep_cases(args.dim))
        jobs = max(1, args.jobs // args.ranks)
        t0 = time.time()
        with ThreadPoolExecutor(jobs) as ex:
            out = list(ex.map(lambda c: run_case(args.dim, c[0], c[1], args.dx, args.ranks, args.rate,
                                                   args.dump, c[2]), cases))
        wall = time.time() - t0
        failed = [r["failed"] for r in out if "failed" in r]
        out = [r for r in out if "failed" not in r]
        if failed:
            print("FAILED runs (not in the results):", " ".join(failed))
        cpu = sum(r["cpu_s"] for r in out)
        print(f"runtime: {wall:.0f} s wall with {jobs} process(es) of {args.ranks} rank(s) at once "
              f"on {os.cpu_count()} cores, {cpu:.0f} s CPU summed over {len(out)} runs "
              f"(load average {os.getloadavg()[0]:.1f})")
        meta = dict(failed=failed, git=git_head(), plugins=sorted({p for r in out for p in r["plugin"]}), wall_s=wall, cpu_s=cpu, load=os.getloadavg()[0], date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                    dx=args.dx, ranks=args.ranks, rate=args.rate)
        res = load()        # again: another invocation may have written checks meanwhile
        if check:
            for r in out:
                r.pop("curve", None)      # keep results.json small: checks store the numbers only
            res.setdefault("checks", []).append(dict(meta, dim=args.dim, cases=out))
        else:
            res[f"{args.dim}d"] = dict(meta, cases=out)
        (HERE / "results.json").write_text(json.dumps(res, indent=1))
    report(res)


def fmt(x, d=3):
    return "inf" if x == math.inf else ("n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}")


def table(cases):
    lines = ["| mu | beta (deg) | joff (dx) | height (mm) | measured sigma_1 (MPa) | Jaeger sigma_1 (MPa) | ratio sigma_1 | "
             "(s1-s3)/s3 measured | (s1-s3)/s3 Jaeger | ratio (s1-s3) | std (MPa) | peak (MPa) | ratio peak | "
             "slip at end (dx) | pairs in contact end/start | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(cases, key=lambda r: (r["mu"], r["beta"], r.get("joff", JOFF))):
        th = r["theory"]
        s1th = SIG3 * (1 + th) / 1e6 if math.isfinite(th) else math.inf
        if r["mu"] > 0 and not math.isfinite(th):
            meas = f"no slide: {r['sigma1_final'] / 1e6:.0f} at end"
        elif not r["slid"]:
            meas = f"no slide: {r['sigma1_final'] / 1e6:.0f} at end"
        else:
            meas = f"{r['sigma1'] / 1e6:.1f}"
        lines.append(f"| {r['mu']:g} | {r['beta']:g} | {r.get('joff', JOFF):g} | {r['height'] * 1e3:.0f} | {meas} | {fmt(s1th, 1)} | "
                     f"{fmt(r.get('ratio_sigma1', math.nan))} | {r['measured']:.3f} | {fmt(th)} | {fmt(r['ratio'])} | "
                     f"{r['sigma1_std'] / 1e6:.1f} | {r['sigma1_peak'] / 1e6:.1f} | {fmt(r.get('ratio_peak', math.nan))} | "
                     f"{r['slip_end_dx']:.2f} | "
                     f"{r['pairs_end']:.0f}/{r['pairs0']:.0f} | {r['verdict']} |")
    return lines


def worst(cases):
    fin = [r for r in cases if r["mu"] > 0 and math.isfinite(r["theory"])]
    out = []
    if fin:
        w = max(fin, key=lambda r: abs(r.get("ratio_sigma1", math.nan) - 1) if r["slid"] else math.inf)
        out.append(f"worst sigma_1 ratio (plateau): mu {w['mu']:g}, beta {w['beta']:g}: {fmt(w.get('ratio_sigma1'))} "
                   f"((s1-s3) ratio {fmt(w['ratio'])})")
        w = max(fin, key=lambda r: abs(r.get("ratio_peak", math.nan) - 1) if r["slid"] else math.inf)
        out.append(f"worst peak ratio: mu {w['mu']:g}, beta {w['beta']:g}: {fmt(w.get('ratio_peak'))}")
    z = [r for r in cases if r["mu"] == 0]
    if z:
        w = max(z, key=lambda r: abs(r["measured"]))
        out.append(f"worst mu = 0: beta {w['beta']:g}: (s1-s3)/s3 = {w['measured']:.3f}")
    n = sum(r["verdict"].startswith("pass") for r in cases)
    out.append(f"{n} of {len(cases)} cases pass")
    return out


def report(res):
    lines = ["# Joint slip under confinement against the single plane of weakness (Jaeger)", "",
             "Generated by `bench/joint_slip/run.py` (definitions and targets in its docstring).",
             "Granite, sigma_3 = 20 MPa, strain rate 20/s, joint 0.25 dx beside the centre; "
             "sigma_1 target: measured / Jaeger within 10 %; mu = 0: (s1-s3)/s3 <= 0.1; locked "
             "angles (1 - mu cot beta <= 0): no sliding.", ""]
    for dim, title in ((2, "Plane strain (in.joint_slip, 20 mm wide, dx 1 mm)"),
                       (3, "3D (in.joint_slip_3d, 10 x 10 mm prism, sigma_2 = sigma_3, dx 1 mm)")):
        sec = res.get(f"{dim}d")
        if not sec:
            continue
        lines += [f"## {title}", "",
                  f"Run {sec['date']}, {sec['wall_s']:.0f} s wall ({sec['cpu_s']:.0f} s CPU summed, "
                  f"load average {sec['load']:.1f} on 2 cores); git {sec.get('git', '?')}, plugin (sha1, mtime) "
                  f"{', '.join(sec.get('plugins', []))}.", ""]
        lines += table(sec["cases"]) + [""] + ["* " + w for w in worst(sec["cases"])] + [""]
    checks = res.get("checks", [])
    if checks:
        lines += ["## Checks (resolution, ranks, rate) against the sweep", "",
                  "| dim | mu | beta | dx (mm) | ranks | rate (1/s) | joff (dx) | sigma_1 (MPa) | sweep sigma_1 (MPa) | "
                  "change | ratio sigma_1 | (s1-s3)/s3 | verdict | plugin |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for c in checks:
            base = {(r["mu"], r["beta"]): r for r in res.get(f"{c['dim']}d", {}).get("cases", [])
                    if r.get("joff", JOFF) == JOFF}
            for r in c["cases"]:
                b = base.get((r["mu"], r["beta"]))
                s = r["sigma1"] if r["slid"] else r["sigma1_final"]
                bs = (b["sigma1"] if b["slid"] else b["sigma1_final"]) if b else math.nan
                ch = f"{(s - bs) / bs * 100:+.2f} %" if b else "n/a"
                lines.append(f"| {c['dim']} | {r['mu']:g} | {r['beta']:g} | {r['dx'] * 1e3:g} | {r['ranks']} | "
                             f"{r['rate']:g} | {r.get('joff', JOFF):g} | {s / 1e6:.2f} | {bs / 1e6:.2f} | {ch} | "
                             f"{fmt(r.get('ratio_sigma1', math.nan))} | {r['measured']:.3f} | {r['verdict']} | "
                             f"{r['plugin'][-1][:10] if r.get('plugin') else '?'}{' (dump)' if r.get('face') else ''} |")
        lines.append("")
        faces = [r for c in checks for r in c["cases"] if r.get("face")]
        if faces:
            lines += ["Face traction (--dump): contact forces summed over one face of the joint, tangential / "
                      "normal (= mu while the whole face slides), at the last snapshots:", "",
                      "| dim | mu | beta | joff | Ft/Fn at the last 3 snapshots | slip there (dx) | ratio sigma_1 |",
                      "|---|---|---|---|---|---|---|"]
            for r in faces:
                q = r["face"][-3:]
                ratios = " / ".join(f"{x['ratio']:.3f}" for x in q)
                slips = " / ".join(f"{x['slip_dx']:.3f}" for x in q)
                lines.append(f"| {r['dim']} | {r['mu']:g} | {r['beta']:g} | {r.get('joff', JOFF):g} | {ratios} | "
                             f"{slips} | {fmt(r.get('ratio_sigma1', math.nan))} |")
            lines.append("")
    lines += ["![joint slip](../../doc/figures/joint_slip.png)", ""]
    (HERE / "results.md").write_text("\n".join(lines) + "\n")
    figure(res)


def figure(res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIG.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7.0, 5.6))
    floor = 0.02
    for k, mu in enumerate(MUS):
        lock = math.degrees(math.atan(mu))
        bb = np.linspace(lock + 0.3, 89.7, 400)
        ax.plot(bb, [jaeger(b, mu) for b in bb], "-", color=f"C{k}", lw=1.2, label=f"Jaeger, mu {mu:g}")
        ax.axvline(lock, color=f"C{k}", lw=0.6, ls=":")
    ax.axhline(TOL0, color="C3", lw=0.8, ls="--", label="mu 0 target (s1-s3)/s3 = 0.1")
    for dim, mk, fill in ((2, "o", True), (3, "s", False)):
        sec = res.get(f"{dim}d")
        if not sec:
            continue
        for r in sec["cases"]:
            mu = r["mu"]
            col = "C3" if mu == 0 else f"C{MUS.index(mu)}"
            kw = dict(color=col, mfc=col if fill else "none", ms=6 if fill else 8, ls="none")
            mk = "D" if dim == 3 and r.get("joff", JOFF) != JOFF else ("s" if dim == 3 else "o")
            if mu == 0 and r["verdict"] != "pass":
                y = (r["sigma1"] if r["slid"] else r["sigma1_final"]) / SIG3 - 1.0
                ax.plot(r["beta"], y, mk, **kw)
                ax.annotate(f"3D, offset {r.get('joff', JOFF):g}: blow-up",
                            xy=(r["beta"], y), xytext=(r["beta"] + 3, y), fontsize=6, color=col, va="center")
            elif r["slid"]:
                ax.plot(r["beta"], max(r["measured"], floor), mk, **kw)
                if mu > 0:
                    ax.plot(r["beta"] + (0.8 if dim == 3 else 0.0), (r["sigma1_peak"] - SIG3) / SIG3, "_",
                            color=col, ms=9, mew=1.5)
            else:      # did not slide: the stress at the end, a lower bound
                y = (r["sigma1_final"] - SIG3) / SIG3
                ax.plot(r["beta"], y, mk, **kw)
                ax.annotate("", xy=(r["beta"], y * 1.6), xytext=(r["beta"], y),
                            arrowprops=dict(arrowstyle="->", color=col, lw=1))
    ax.plot([], [], "ko", label="GPD plane strain")
    ax.plot([], [], "ks", mfc="none", ms=8, label=f"GPD 3D, joint offset {JOFF:g} dx")
    ax.plot([], [], "kD", mfc="none", ms=8, label=f"GPD 3D, joint offset {JOFFS3[-1]:g} dx")
    ax.plot([], [], "C3o", label="GPD mu 0 (slides at once)")
    ax.plot([], [], "k_", ms=9, mew=1.5, label="peak (onset of sliding)")
    ax.set_yscale("log")
    ax.set_ylim(floor * 0.8, 30)
    ax.set_xlim(5, 90)
    ax.set_xlabel("angle beta between the loading axis and the joint normal (deg)")
    ax.set_ylabel("(sigma_1 - sigma_3) / sigma_3 at slip")
    ax.set_title("Joint slip, sigma_3 = 20 MPa: plateau mean (markers), peak (dashes); arrows: locked, "
                 f"no slide;\nmu 0 values below {floor:g} drawn at {floor:g}", fontsize=8)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.tight_layout()
    fig.savefig(FIG / "joint_slip.png", dpi=130)


if __name__ == "__main__":
    main()
