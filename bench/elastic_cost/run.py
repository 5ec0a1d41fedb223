#!/usr/bin/env python3
"""Cost per particle-step and P-wave-speed error of pair_style gpd/bond against LAMMPS peers.

One command (from the repository root):

    .venv/bin/python bench/elastic_cost/run.py            # full run, ~10 min on 2 cores
    .venv/bin/python bench/elastic_cost/run.py --quick    # smoke test, < 1 min

Scene: a periodic block of n^3 particles on a simple cubic lattice (spacing dx) is given a
standing longitudinal wave u_x = A sin(2 pi x / lambda) at rest and left to vibrate.  By
translation invariance the wave is an exact eigenmode of every method, so the projection
a(t) = sum_i u_x,i sin(k X_i) is a pure cosine; its fitted frequency gives the P-wave speed
c = omega / k, compared with c_p = sqrt((lambda + 2 mu) / rho) (nu = 0.25, so the
bond-based PMB model can represent the material).

Methods: gpd/bond (h = 1.5 dx and 1.3 dx), peri/pmb and peri/lps (horizon 3 dx), and
smd/tlsph (kernel support 3 dx).  smd/tlsph cannot run a periodic box in this LAMMPS
(see README), so it is timed in a free (shrink-wrapped) block of the same n^3 particles,
together with gpd/bond and peri/pmb in that block for same-geometry ratios.

Writes results.json, results.md and cost_vs_error.png next to this script; the LAMMPS
inputs and logs go to work/ (git-ignored).
"""

import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import benchlib  # noqa: E402  (machine and log helpers shared by bench/)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WORK = HERE / "work"

# ---------------------------------------------------------------------------------------------
# material and discretisation (SI units)
# ---------------------------------------------------------------------------------------------
DX = 1.0e-3                 # lattice spacing (m)
RHO = 2650.0                # kg/m^3 (granite)
E = 69.0e9                  # Pa (granite)
NU = 0.25                   # PMB in 3D fixes nu = 1/4
K_BULK = E / (3.0 * (1.0 - 2.0 * NU))
G_SHEAR = E / (2.0 * (1.0 + NU))
LAME = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU))
M_PWAVE = LAME + 2.0 * G_SHEAR          # lambda + 2 mu
CP = math.sqrt(M_PWAVE / RHO)           # 5589.75 m/s
CFL = 0.3                               # c_p dt / dx, the same for every method
DT = CFL * DX / CP
STRAIN = 1.0e-5                         # peak strain of the wave (linear regime)
THERMO_EVERY = 5
HORIZON = 3.0001 * DX                   # peri horizon (3 dx, as in the LAMMPS examples)
TLSPH_SUPPORT = 3.0 * DX                # smd/tlsph kernel support = radius_i + radius_j
TLSPH_HOURGLASS = 10.0                  # value of the LAMMPS smd examples
MATERIAL = "granite_nu25"

# method name -> description (order = table order)
METHODS = {
    "gpd/bond h=1.5dx": dict(kind="gpd", h=1.5),
    "gpd/bond h=1.3dx": dict(kind="gpd", h=1.3),
    "peri/pmb": dict(kind="pmb"),
    "peri/lps": dict(kind="lps"),
    "smd/tlsph": dict(kind="tlsph"),
}
REFERENCE = "peri/pmb"
# results of these methods in a periodic box are wrong because of LAMMPS bugs (README);
# they are timed (the work per step does not depend on the values) but give no wave speed
NO_ERROR = {"peri/lps": "LAMMPS bug: peri/lps weighted volume is not minimum-imaged "
                        "in a periodic box (FixPeriNeigh::setup)",
            "smd/tlsph": "LAMMPS limitation: smd/tlsph does not support periodic boxes"}


def material_file(path):
    path.write_text(
        "# DATE: 2026-12-14 UNITS: si CONTRIBUTOR: bench/elastic_cost\n"
        "# granite density and Young's modulus with nu = 0.25 (the Poisson ratio of 3D PMB)\n"
        "#  name        rho     E       nu    sigma_c  m_b  s    a    sigma_t  G_f\n"
        f"{MATERIAL}  {RHO:g}  {E:g}  {NU:g}  200.0e6  32   1.0  0.5  6.9e6    30.4\n")


# ---------------------------------------------------------------------------------------------
# LAMMPS inputs
# ---------------------------------------------------------------------------------------------
def make_input(method, n, lam_cells, steps, geometry, matfile):
    spec = METHODS[method]
    kind = spec["kind"]
    lam = lam_cells * DX
    amp = STRAIN * lam / (2.0 * math.pi)
    if geometry == "periodic":
        boundary, lo, hi = "p p p", 0.0, float(n)
    else:   # free block of exactly n^3 lattice points
        boundary, lo, hi = "s s s", -0.5, n - 0.5
    style = {"gpd": "atomic", "pmb": "peri", "lps": "peri", "tlsph": "smd"}[kind]
    L = [
        f"# {method}, {n}^3 particles, {geometry}, lambda = {lam_cells} dx, {steps} steps",
        "units           si",
        "dimension       3",
        f"boundary        {boundary}",
        f"atom_style      {style}",
        "atom_modify     map array",
    ]
    if kind == "tlsph":
        L += ["comm_modify     vel yes", "newton          off"]
    L += [
        f"lattice         sc {DX:.10g}",
        f"region          box block {lo} {hi} {lo} {hi} {lo} {hi}",
        "create_box      1 box",
        "create_atoms    1 box",
        f"neighbor        {0.1 * DX:.10g} bin",
    ]
    if kind == "gpd":
        L += [
            f"mass            1 {RHO * DX ** 3:.12g}",
            f"pair_style      gpd/bond {spec['h'] * DX:.10g}",
            f"pair_coeff      * * {matfile} {MATERIAL}",
        ]
    elif kind == "pmb":
        c = 18.0 * K_BULK / (math.pi * HORIZON ** 4)    # micromodulus for bulk modulus K
        L += [
            "pair_style      peri/pmb",
            f"pair_coeff      * * {c:.10g} {HORIZON:.10g} 1.0 0.0    # c horizon s00 alpha",
            f"set             group all density {RHO:g}",
            f"set             group all volume {DX ** 3:.10g}",
        ]
    elif kind == "lps":
        L += [
            "pair_style      peri/lps",
            f"pair_coeff      * * {K_BULK:.10g} {G_SHEAR:.10g} {HORIZON:.10g} 1.0 0.0  # K G horizon s00 alpha",
            f"set             group all density {RHO:g}",
            f"set             group all volume {DX ** 3:.10g}",
        ]
    elif kind == "tlsph":
        L += [
            "group           tlsph type 1",
            f"set             group all volume {DX ** 3:.10g}",
            f"set             group all smd/mass/density {RHO:g}",
            f"set             group all diameter {TLSPH_SUPPORT:.10g}     # support = r_i + r_j",
            "pair_style      smd/tlsph",
            f"pair_coeff      1 1 *COMMON {RHO:g} {E:g} {NU:g} 0.0 0.0 {TLSPH_HOURGLASS:g} 1.0 &",
            "                *STRENGTH_LINEAR *EOS_LINEAR *END   # rho E nu Q1 Q2 hg Cp",
        ]
    L += [
        f"timestep        {DT:.10g}",
        "run             0 post no          # bonds / reference configuration from the lattice",
        "compute         dsp all displace/atom",
        f"variable        ux atom {amp:.10g}*sin(2*PI*x/{lam:.10g})",
        "displace_atoms  all move v_ux 0 0 units box",
        f"variable        pa atom c_dsp[1]*sin(2*PI*(x-c_dsp[1])/{lam:.10g})",
        "compute         proj all reduce sum v_pa",
    ]
    L += ["fix             integ tlsph smd/integrate_tlsph" if kind == "tlsph" else
          "fix             integ all nve"]
    L += [
        f"thermo          {THERMO_EVERY}",
        "thermo_style    custom step time c_proj",
        "thermo_modify   format float %.14g",
        f"run             {steps}",
    ]
    if kind == "tlsph":   # neighbours per particle, after the timed run
        L += ["compute         nn all smd/tlsph/num/neighs",
              "compute         nnave all reduce ave c_nn",
              "thermo_style    custom step c_nnave",
              "run             0 post no"]
    return "\n".join(L) + "\n"


# ---------------------------------------------------------------------------------------------
# running and parsing
# ---------------------------------------------------------------------------------------------
def lmp_command(ranks):
    lmp = ROOT / ".venv" / "bin" / "lmp"
    if ranks == 1:
        return [str(lmp)]
    return [str(ROOT / ".venv" / "bin" / "mpirun"), "-np", str(ranks), str(lmp)]


def parse_log(text):
    out, idx = benchlib.last_timed_run(text)
    # memory of the timed run: the last report before its Loop line
    mems = [m for m, at in benchlib.memory_reports(text) if at < idx]
    if mems:
        out["mem_avg_mb"], out["mem_max_mb"] = mems[-1][1], mems[-1][2]
    # bonds / neighbours per particle
    m = re.search(r"created \d+ virtual bonds \(([0-9.]+) per particle", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    m = re.search(r"bonds/atom = ([0-9.]+)", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    # thermo of the timed run: rows "step time proj"
    rows = []
    head = text[:idx]
    start = head.rfind("Step")
    for line in head[start:].splitlines()[1:]:
        parts = line.split()
        if len(parts) == 3:
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                pass
    out["series"] = rows
    # trailing run 0 of smd/tlsph: average neighbours
    tail = text[idx:]
    m = re.search(r"Step\s+c_nnave\s*\n\s*\d+\s+([0-9.eE+-]+)", tail)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    return out


def fit_frequency(t, a):
    """Angular frequency of a(t) = B cos(w t) + C sin(w t) by least squares (scan + golden section)."""
    t = np.asarray(t) - t[0]
    a = np.asarray(a)
    if len(t) < 8 or not np.all(np.isfinite(a)) or np.max(np.abs(a)) == 0:
        return float("nan"), float("nan")

    def resid(w):
        M = np.column_stack([np.cos(w * t), np.sin(w * t)])
        coef, *_ = np.linalg.lstsq(M, a, rcond=None)
        return float(np.sum((M @ coef - a) ** 2))

    wmax = math.pi / (t[1] - t[0])                     # Nyquist of the samples
    ws = np.linspace(0.02 * wmax, 0.98 * wmax, 3000)
    r = np.array([resid(w) for w in ws])
    k = int(np.argmin(r))
    lo, hi = ws[max(k - 1, 0)], ws[min(k + 1, len(ws) - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if resid(x1) < resid(x2):
            hi = x2
        else:
            lo = x1
    w = 0.5 * (lo + hi)
    return w, resid(w) / float(np.sum(a ** 2))


def wave_speed_error(series, lam_cells):
    arr = np.array(series)
    if arr.size == 0:
        return None
    w_num, rel_resid = fit_frequency(arr[:, 1], arr[:, 2])
    # velocity Verlet turns omega into w_num with sin(w_num dt/2) = omega dt/2: undo it, so that
    # the error is that of the spatial discretisation only (a 0.2 % effect at lambda = 10 dx)
    w_space = 2.0 / DT * math.sin(0.5 * w_num * DT)
    k = 2.0 * math.pi / (lam_cells * DX)
    return dict(error=w_space / k / CP - 1.0, error_uncorrected=w_num / k / CP - 1.0,
                fit_rel_residual=rel_resid)


def run_case(case, matfile, log_every):
    d = WORK / case["id"]
    d.mkdir(parents=True, exist_ok=True)
    (d / "in.lmp").write_text(make_input(case["method"], case["n"], case["lam"], case["steps"],
                                         case["geometry"], matfile))
    cmd = lmp_command(case["ranks"]) + ["-in", "in.lmp", "-log", "log.lammps", "-screen", "none"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True, timeout=1800)
    wall = time.time() - t0
    logtext = (d / "log.lammps").read_text() if (d / "log.lammps").exists() else ""
    res = dict(case)
    res["wall_process"] = wall
    if proc.returncode != 0 or "ERROR" in logtext:
        err = [l for l in (logtext + proc.stdout + proc.stderr).splitlines() if "ERROR" in l]
        res["failed"] = err[0] if err else f"exit code {proc.returncode}"
        log_every(f"  FAILED {case['id']}: {res['failed']}")
        return res
    res.update(parse_log(logtext))
    if res["natoms"] != case["n"] ** 3:
        raise RuntimeError(f"{case['id']}: {res['natoms']} atoms, expected {case['n'] ** 3}")
    ps = res["natoms"] * res["steps"]
    res["ns_per_particle_step"] = res["loop"] / ps * 1e9
    res["pair_ns_per_particle_step"] = res["pair"] / ps * 1e9
    if case["geometry"] == "periodic" and case["method"] not in NO_ERROR:
        res["wave"] = wave_speed_error(res["series"], case["lam"])
    del res["series"]
    log_every(f"  {case['id']:<44s} loop {res['loop']:7.2f} s  {res['ns_per_particle_step']:7.0f} ns/p-step"
              + (f"  err {res['wave']['error']:+.4f}" if res.get("wave") else ""))
    return res


# ---------------------------------------------------------------------------------------------
# plan, aggregate, report
# ---------------------------------------------------------------------------------------------
def plan(args):
    cases = []
    periodic = [m for m in METHODS if m != "smd/tlsph"]
    free = ["smd/tlsph", "gpd/bond h=1.5dx", REFERENCE]
    if args.methods:
        periodic = [m for m in periodic if m in args.methods or m == REFERENCE]
        free = [m for m in free if m in args.methods or m == REFERENCE]
    groups = []
    for n, reps in ((args.small, args.reps), (args.large, args.reps_large)):
        if n <= 0 or reps <= 0:
            continue
        lams = [n, n // 2] if n % 2 == 0 and n // 2 >= 10 else [n]
        if n == 30:
            lams = [30, 10]
        for rep in range(reps):
            for ranks in args.ranks:
                groups.append(("periodic", n, ranks, rep, lams[rep % len(lams)], periodic))
    if args.free_reps > 0 and free and "smd/tlsph" in free:
        for rep in range(args.free_reps):
            for ranks in args.ranks:
                groups.append(("free", args.small, ranks, rep, args.small, free))
    for geometry, n, ranks, rep, lam, methods in groups:
        # round robin: the methods of one group run back to back, so machine noise hits them alike
        order = methods if rep % 2 == 0 else list(reversed(methods))
        for m in order:
            cid = f"{geometry}_n{n}_np{ranks}_r{rep}_{m.replace('/', '-').replace('=', '').replace('.', 'p')}"
            cases.append(dict(id=cid, method=m, n=n, ranks=ranks, rep=rep, lam=lam,
                              steps=args.steps, geometry=geometry))
    return cases


def median(xs):
    xs = [x for x in xs if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(xs) if xs else None


def aggregate(results):
    ok = [r for r in results if "failed" not in r]
    cost = {}
    keys = sorted({(r["geometry"], r["n"], r["ranks"], r["method"]) for r in ok},
                  key=lambda k: (k[0] != "periodic", k[1], k[2], list(METHODS).index(k[3])))
    for key in keys:
        geometry, n, ranks, method = key
        rs = [r for r in ok if (r["geometry"], r["n"], r["ranks"], r["method"]) == key]
        ratios = []
        for r in rs:
            ref = [q for q in ok if q["geometry"] == geometry and q["n"] == n and q["ranks"] == ranks
                   and q["rep"] == r["rep"] and q["method"] == REFERENCE]
            if ref:
                ratios.append(r["loop"] / ref[0]["loop"])
        loop = median([r["loop"] for r in rs])
        ent = dict(geometry=geometry, n=n, ranks=ranks, method=method, reps=len(rs),
                   natoms=rs[0]["natoms"], steps=rs[0]["steps"],
                   bonds_per_particle=rs[0].get("bonds_per_particle"),
                   loop_s=loop,
                   loop_s_all=[r["loop"] for r in rs],
                   ns_per_particle_step=median([r["ns_per_particle_step"] for r in rs]),
                   pair_ns_per_particle_step=median([r["pair_ns_per_particle_step"] for r in rs]),
                   core_ns_per_particle_step=median([r["ns_per_particle_step"] * ranks for r in rs]),
                   ratio_to_pmb=median(ratios),
                   ratio_to_pmb_all=ratios,
                   mem_avg_mb=median([r.get("mem_avg_mb") for r in rs]),
                   neigh_builds=rs[0].get("neigh_builds"))
        for sec in ("pair", "neigh", "comm", "output", "modify", "other"):
            ent[f"{sec}_frac"] = median([(r.get(sec) or 0.0) / r["loop"] for r in rs])
        if ent["bonds_per_particle"]:
            ent["ns_per_bond_step"] = ent["pair_ns_per_particle_step"] / ent["bonds_per_particle"]
        cost[f"{geometry}/n{n}/np{ranks}/{method}"] = ent
    # parallel speed-up 1 -> 2 ranks
    for ent in cost.values():
        one = cost.get(f"{ent['geometry']}/n{ent['n']}/np1/{ent['method']}")
        if one and ent["ranks"] > 1 and ent["loop_s"]:
            ent["speedup_vs_1rank"] = one["loop_s"] / ent["loop_s"]
    errors = {}
    for r in ok:
        if r.get("wave"):
            e = errors.setdefault(f"{r['method']}/lam{r['lam']}", dict(method=r["method"], lam_cells=r["lam"],
                                                                      runs=[]))
            e["runs"].append(dict(n=r["n"], ranks=r["ranks"], **r["wave"]))
    for e in errors.values():
        vals = [x["error"] for x in e["runs"]]
        e["error"] = median(vals)
        e["spread"] = max(vals) - min(vals)
        e["fit_rel_residual"] = max(x["fit_rel_residual"] for x in e["runs"])
    return cost, errors


def fmt(x, spec):
    return "n/a" if x is None else format(x, spec)


def machine_info():
    return benchlib.machine_info()


def write_markdown(path, meta, cost, errors):
    L = []
    L.append(f"# Elastic cost benchmark: gpd/bond vs LAMMPS peers\n")
    L.append(f"Run {meta['machine']['date']} on {meta['machine'].get('cpu', '?')} "
             f"({meta['machine']['nproc']} cores, shared; load average at start "
             f"{' '.join(meta['machine'].get('loadavg_start', []))}, at end "
             f"{' '.join(meta['machine'].get('loadavg_end', []))}), {meta['lammps']}, "
             f"repo {meta['machine'].get('git_commit', '?')}; total {meta['total_minutes']:.1f} min.\n")
    L.append(f"{meta['steps']} steps of dt = {DT:.4g} s (c_p dt/dx = {CFL}), dx = {DX * 1e3:g} mm, "
             f"granite rho = {RHO:g}, E = {E / 1e9:g} GPa, nu = {NU} -> c_p = {CP:.1f} m/s. "
             "Times are LAMMPS 'Loop time' (wall) and the 'Pair' row of its breakdown, divided by "
             "particles x steps; medians over repetitions; *ratio* = loop time / loop time of peri/pmb "
             "in the same repetition and decomposition (median).  Memory = 'Per MPI rank memory "
             "allocation' (avg).\n")
    for geometry, title in (("periodic", "Periodic block (gpd/bond, peri/pmb, peri/lps)"),
                            ("free", "Free block of the same particles (smd/tlsph cannot run periodic)")):
        ents = [e for e in cost.values() if e["geometry"] == geometry]
        if not ents:
            continue
        L.append(f"\n## Cost: {title}\n")
        L.append("| particles | ranks | method | bonds/particle | loop ns/particle-step | pair ns/particle-step "
                 "| pair ns/bond-step | ratio to peri/pmb | Pair/Comm/Modify+Other % | MB/rank | speed-up 1->2 | reps |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for e in ents:
            rest = (e["modify_frac"] or 0) + (e["other_frac"] or 0) + (e["output_frac"] or 0) + (e["neigh_frac"] or 0)
            L.append(f"| {e['n']}^3 | {e['ranks']} | {e['method']} | {fmt(e['bonds_per_particle'], '.1f')} "
                     f"| {fmt(e['ns_per_particle_step'], '.0f')} | {fmt(e['pair_ns_per_particle_step'], '.0f')} "
                     f"| {fmt(e.get('ns_per_bond_step'), '.1f')} | {fmt(e['ratio_to_pmb'], '.2f')} "
                     f"| {100 * e['pair_frac']:.0f}/{100 * e['comm_frac']:.0f}/{100 * rest:.0f} "
                     f"| {fmt(e['mem_avg_mb'], '.0f')} | {fmt(e.get('speedup_vs_1rank'), '.2f')} | {e['reps']} |")
    L.append("\n## P-wave speed error c/c_p - 1 (periodic block, standing wave)\n")
    lams = sorted({e["lam_cells"] for e in errors.values()})
    L.append("| method | " + " | ".join(f"lambda = {l} dx" for l in lams) + " |")
    L.append("|---|" + "---|" * len(lams))
    for m in METHODS:
        if m in NO_ERROR:
            L.append(f"| {m} | " + " | ".join("n/a" for _ in lams) + f" |")
            continue
        cells = []
        for l in lams:
            e = errors.get(f"{m}/lam{l}")
            cells.append("n/a" if not e else f"{100 * e['error']:+.2f} %")
        L.append(f"| {m} | " + " | ".join(cells) + " |")
    L.append("")
    for m, why in NO_ERROR.items():
        L.append(f"* {m}: no wave speed, {why} (see bench/README.md).")
    L.append("* The error is that of the spatial discretisation: the frequency is corrected for the "
             "velocity-Verlet time-step shift (at most 0.2 %).  Each fit's relative residual is below "
             f"{max([e['fit_rel_residual'] for e in errors.values()] or [0]):.1e}; runs of the same "
             f"wavelength on 1 and 2 ranks agree to {max([e['spread'] for e in errors.values()] or [0]):.1e}.")
    pp = cost.get(f"periodic/n{meta['args']['small']}/np1/{REFERENCE}")
    pf = cost.get(f"free/n{meta['args']['small']}/np1/{REFERENCE}")
    if pp and pf and pp.get("ns_per_bond_step") and pf.get("ns_per_bond_step"):
        L.append(f"* peri/pmb costs {pp['ns_per_bond_step'] / pf['ns_per_bond_step']:.1f}x more per bond in the "
                 "periodic block than in the free block: it calls domain->minimum_image() on every bond and "
                 "every contact pair of every step when any dimension is periodic.  gpd/bond's cost per bond "
                 "does not depend on the boundary (closest images are found at reneighboring only), so the "
                 "free-block ratio is the fairer per-bond comparison.")
    L.append("* peri/pmb's c = 18 K / (pi delta^4) is the continuum micromodulus; its error includes the "
             "lattice sum over the 3 dx horizon (does not vanish as lambda/dx grows at fixed delta/dx) "
             "and the non-local dispersion of the horizon.")
    path.write_text("\n".join(L) + "\n")


def make_plot(path, cost, errors):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = {"gpd/bond h=1.5dx": "C0", "gpd/bond h=1.3dx": "C2", "peri/pmb": "C3"}
    small = min((e["n"] for e in cost.values() if e["geometry"] == "periodic"), default=None)
    for m, col in colors.items():
        pts = sorted((e["lam_cells"], e["error"]) for e in errors.values() if e["method"] == m)
        if not pts:
            continue
        lam = np.array([p[0] for p in pts], float)
        err = np.abs(np.array([p[1] for p in pts]))
        ax1.loglog(lam, 100 * err, "o-", color=col, label=m)
        ent = cost.get(f"periodic/n{small}/np1/{m}")
        if ent:
            # core-seconds to advance one wavelength cube by one wave period at this resolution
            t_ps = ent["ns_per_particle_step"] * 1e-9
            work = t_ps * lam ** 3 * (lam / CFL)
            ax2.loglog(work, 100 * err, "o-", color=col, label=m)
            for w, e_, l in zip(work, err, lam):
                ax2.annotate(f"{int(l)} dx", (w, 100 * e_), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax1.set_xlabel("particles per wavelength  lambda / dx")
    ax1.set_ylabel("|c / c_p - 1|  (%)")
    ax1.set_title("P-wave speed error")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()
    ax2.set_xlabel("core-seconds per wavelength^3 per wave period (1 rank)")
    ax2.set_ylabel("|c / c_p - 1|  (%)")
    ax2.set_title("run time against error")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend()
    fig.suptitle("3D standing P-wave, periodic block, nu = 0.25  (peri/lps, smd/tlsph: no periodic result)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=200, help="time steps per run (default 200)")
    ap.add_argument("--small", type=int, default=20, help="particles per edge, small block (default 20)")
    ap.add_argument("--large", type=int, default=30, help="particles per edge, large block (default 30; 0 = off)")
    ap.add_argument("--reps", type=int, default=3, help="repetitions of the small block (default 3)")
    ap.add_argument("--reps-large", type=int, default=1, help="repetitions of the large block (default 1)")
    ap.add_argument("--free-reps", type=int, default=1, help="repetitions of the free-block smd/tlsph group (default 1)")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI ranks (default 1 2)")
    ap.add_argument("--methods", nargs="+", help="subset of methods (peri/pmb is always kept)")
    ap.add_argument("--quick", action="store_true", help="smoke test: 12^3, 60 steps, 1 repetition")
    ap.add_argument("--keep-work", action="store_true", help="do not clear work/ first")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite results.md and cost_vs_error.png from results.json, run nothing")
    args = ap.parse_args()
    if args.report_only:
        data = json.loads((HERE / "results.json").read_text())
        write_markdown(HERE / "results.md", data["meta"], data["cost"], data["wave_speed_error"])
        make_plot(HERE / "cost_vs_error.png", data["cost"], data["wave_speed_error"])
        print((HERE / "results.md").read_text())
        return 0
    outdir = HERE
    if args.quick:
        args.small, args.large, args.steps, args.reps, args.reps_large, args.free_reps = 12, 0, 60, 2, 0, 1
        outdir = WORK          # a smoke test does not overwrite the committed results

    if not args.keep_work and WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True, exist_ok=True)
    outdir.mkdir(parents=True, exist_ok=True)
    matfile = WORK / f"{MATERIAL}.gpd"
    material_file(matfile)

    cases = plan(args)
    t_start = time.time()
    meta = dict(machine=machine_info(), steps=args.steps, dt=DT, cfl=CFL, dx=DX, rho=RHO, E=E, nu=NU,
                c_p=CP, horizon=HORIZON, tlsph_support=TLSPH_SUPPORT, tlsph_hourglass=TLSPH_HOURGLASS,
                thermo_every=THERMO_EVERY, strain=STRAIN, args=vars(args))
    print(f"[bench] {len(cases)} runs, {args.steps} steps each; work dir {WORK}", flush=True)
    results = []
    for i, case in enumerate(cases, 1):
        print(f"[bench] {i}/{len(cases)} {case['id']}", flush=True)
        results.append(run_case(case, matfile, lambda s: print(s, flush=True)))
    benchlib.close_runs(meta, results, WORK, t_start)

    cost, errors = aggregate(results)
    out = dict(meta=meta, cost=cost, wave_speed_error=errors, no_error_reason=NO_ERROR, runs=results)
    return benchlib.publish(outdir, out, lambda md: write_markdown(md, meta, cost, errors),
                            lambda: make_plot(outdir / "cost_vs_error.png", cost, errors), "bench")


if __name__ == "__main__":
    sys.exit(main())
