#!/usr/bin/env python3
"""Cost per particle-step and memory of pair_style gpd/bond against the particle count.

One command (from the repository root):

    .venv/bin/python bench/scale/run.py              # full run: 1e3 .. 1e6 particles, 2D and 3D
    .venv/bin/python bench/scale/run.py --quick      # smoke test, < 2 min, writes to work/
    .venv/bin/python bench/scale/run.py --report-only

Scene: a periodic block of n^3 (3D) or n^2 (2D plane strain) particles on a simple cubic /
square lattice (dx = 1 mm, granite density and E, nu = 0.25) carrying an elastic standing
longitudinal wave (one wavelength across the box, peak strain 1e-5, far below any strength),
with pair_style gpd/bond h = 1.5 dx and both fix gpd/damage and fix gpd/friction defined
(nothing breaks).  peri/pmb (horizon 3 dx = gpd/bond's reach 2h) runs the same 3D blocks.

Every case runs in its own Python process that drives LAMMPS through the `lammps` module, so
that the process's resident memory (/proc/self/status VmRSS, VmHWM; the peak is reset with
/proc/self/clear_refs between phases) can be read before the atoms exist, after the bonds
are created (`run 0`) and after the timed run, and compared with LAMMPS's "Per MPI rank
memory allocation".  Cost = LAMMPS "Loop time" of the timed run / (particles x steps); the
bond creation (`run 0`) and the set-up of the timed run are timed separately.

Writes results.json, results.md, scale_cost.png and scale_memory.png next to this script;
LAMMPS inputs, logs and per-case JSON go to work/ (git-ignored).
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

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import benchlib  # noqa: E402  (machine and log helpers shared by bench/)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WORK = HERE / "work"

# ---------------------------------------------------------------------------------------------
# material and discretisation (SI units); the same as bench/elastic_cost
# ---------------------------------------------------------------------------------------------
DX = 1.0e-3
RHO = 2650.0
E = 69.0e9
NU = 0.25                       # the Poisson ratio 3D bond-based PMB can represent
K_BULK = E / (3.0 * (1.0 - 2.0 * NU))
G_SHEAR = E / (2.0 * (1.0 + NU))
LAME = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU))
CP = math.sqrt((LAME + 2.0 * G_SHEAR) / RHO)
CFL = 0.3
DT = CFL * DX / CP
STRAIN = 1.0e-5                 # peak strain of the standing wave
H_GPD = 1.5                     # gpd/bond h / dx  (reach 2h = 3 dx)
HORIZON = 3.0001 * DX           # peri/pmb horizon, = gpd/bond's reach
SIGMA_T = 6.0e6                 # below the Hoek-Brown tip s sigma_c / m_b = 6.25 MPa (no warning)
MATERIAL = "granite_nu25"
MU_FRICTION = 0.5

SIZES_3D = [10, 22, 46, 100]    # n^3 = 1e3, 1.06e4, 9.7e4, 1e6
SIZES_2D = [32, 100, 316, 1000]  # n^2 = 1.02e3, 1e4, 1e5, 1e6
METHODS = {"gpd/bond": dict(kind="gpd", dims=(2, 3)),
           "peri/pmb": dict(kind="pmb", dims=(3,))}
FLAT_TOL = 0.15                 # target: cost per particle-step within +-15 % of the median
MEM_RATIO_TARGET = 1.5          # target: memory per particle <= 1.5 x peri/pmb
MEM_LIMIT_GIB = 24.0            # target: 1e6 particles within 24 GiB


def material_file(path):
    path.write_text(
        "# DATE: 2026-12-20 UNITS: si CONTRIBUTOR: bench/scale\n"
        "# granite density and Young's modulus with nu = 0.25 (the Poisson ratio of 3D PMB);\n"
        "# sigma_t below the Hoek-Brown tip s sigma_c / m_b (nothing breaks in this bench)\n"
        "#  name        rho     E       nu    sigma_c  m_b  s    a    sigma_t  G_f\n"
        f"{MATERIAL}  {RHO:g}  {E:g}  {NU:g}  200.0e6  32   1.0  0.5  {SIGMA_T:g}    30.4\n")


# ---------------------------------------------------------------------------------------------
# LAMMPS input, split into phases by "# @phase NAME" lines (plain comments for lmp -in)
# ---------------------------------------------------------------------------------------------
def make_input(case, matfile):
    kind = METHODS[case["method"]]["kind"]
    n, dim, steps = case["n"], case["dim"], case["steps"]
    lam = n * DX                                  # one wavelength across the periodic box
    amp = STRAIN * lam / (2.0 * math.pi)
    if case["boundary"] == "periodic":
        bnd, lo, hi = ("p p p" if dim == 3 else "p p p"), 0.0, float(n)
    else:
        bnd, lo, hi = ("s s s" if dim == 3 else "s s p"), -0.5, n - 0.5
    zlo, zhi = (lo, hi) if dim == 3 else (-0.5, 0.5)
    L = [f"# {case['method']}, {n}^{dim} particles, {case['boundary']}, {steps} steps",
         "# @phase atoms",
         "units           si",
         f"dimension       {dim}",
         f"boundary        {bnd}",
         f"atom_style      {'atomic' if kind == 'gpd' else 'peri'}",
         "atom_modify     map array",
         f"lattice         {'sc' if dim == 3 else 'sq'} {DX:.10g}",
         f"region          box block {lo} {hi} {lo} {hi} {zlo} {zhi}",
         "create_box      1 box",
         "create_atoms    1 box",
         f"neighbor        {0.1 * DX:.10g} bin"]
    if kind == "gpd":
        L += [f"mass            1 {RHO * DX ** dim:.12g}      # rho dx^dim (2D: thickness 1 m)",
              f"pair_style      gpd/bond {H_GPD * DX:.10g}" + ("" if dim == 3 else " plane strain"),
              f"pair_coeff      * * {matfile} {MATERIAL}"]
    else:
        c = 18.0 * K_BULK / (math.pi * HORIZON ** 4)
        L += ["pair_style      peri/pmb",
              f"pair_coeff      * * {c:.10g} {HORIZON:.10g} 1.0 0.0    # c horizon s00 alpha",
              f"set             group all density {RHO:g}",
              f"set             group all volume {DX ** 3:.10g}"]
    L += [f"timestep        {DT:.10g}",
          "fix             integ all nve"]
    if kind == "gpd":
        L += ["fix             dmg all gpd/damage                 # defined, nothing near failure",
              f"fix             fric all gpd/friction mu_k {MU_FRICTION:g}"]
    L += ["thermo_style    custom step pe ke",
          "# @phase bonds",
          "run             0 post no          # bonds / reference configuration from the lattice",
          "# @phase perturb",
          f"variable        ux atom {amp:.10g}*sin(2*PI*x/{lam:.10g})",
          "displace_atoms  all move v_ux 0 0 units box",
          f"thermo          {steps}",
          "# @phase timed",
          f"run             {steps}"]
    return "\n".join(L) + "\n"


# ---------------------------------------------------------------------------------------------
# child process: drive LAMMPS phase by phase, read /proc/self/status in between
# ---------------------------------------------------------------------------------------------
def proc_status():
    out = {}
    try:
        for line in open("/proc/self/status"):
            if line.startswith(("VmHWM", "VmRSS")):
                out[line.split(":")[0]] = int(line.split()[1]) * 1024      # bytes
    except OSError:
        pass
    return out


def reset_peak():
    """Reset VmHWM to the current RSS (Linux >= 4.0); False if not possible."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def child(case_dir):
    case_dir = Path(case_dir)
    text = (case_dir / "in.lmp").read_text()
    phases, name, buf = [], None, []
    for line in text.splitlines():
        m = re.match(r"#\s*@phase\s+(\w+)", line)
        if m:
            if name:
                phases.append((name, "\n".join(buf)))
            name, buf = m.group(1), []
        elif name:
            buf.append(line)
    phases.append((name, "\n".join(buf)))
    os.chdir(case_dir)
    from lammps import lammps                          # the .venv wheel; plugin auto-loaded
    rec = dict(status={}, wall={}, peak_reset=None)
    rec["status"]["python"] = proc_status()
    lmp = lammps(cmdargs=["-log", "log.lammps", "-screen", "none", "-nocite"])
    rec["status"]["base"] = proc_status()              # LAMMPS instance + plugin, no atoms
    rec["peak_reset"] = reset_peak()
    peak = rec["status"]["base"].get("VmHWM", 0)
    try:
        for name, block in phases:
            if name == "timed" or name == "bonds":
                rec["peak_reset"] = reset_peak() and rec["peak_reset"]
            t0 = time.perf_counter()
            lmp.commands_string(block)
            rec["wall"][name] = time.perf_counter() - t0
            st = proc_status()
            rec["status"][name] = st
            peak = max(peak, st.get("VmHWM", 0))
    except Exception as exc:                           # LAMMPS error: message into the JSON
        rec["failed"] = str(exc).strip().splitlines()[0] if str(exc).strip() else repr(exc)
    rec["peak_bytes"] = peak
    lmp.close()
    (case_dir / "child.json").write_text(json.dumps(rec, indent=1) + "\n")
    return 0


# ---------------------------------------------------------------------------------------------
# parent: run a case, parse its log
# ---------------------------------------------------------------------------------------------
def parse_log(text):
    out, idx = benchlib.last_timed_run(text)
    block = text[idx: idx + 3000]
    m = re.search(r"Nghost:\s+([0-9.eE+-]+) ave", block)
    out["nghost"] = float(m.group(1)) if m else None
    mems = [m for m, _ in benchlib.memory_reports(text)]
    if mems:   # first: set-up of run 0 (bonds just made), last: set-up of the timed run
        out["lammps_mem_bonds_mib"] = mems[0][1]
        out["lammps_mem_timed_mib"] = mems[-1][1]
    m = re.search(r"created (\d+) virtual bonds \(([0-9.]+) per particle", text)
    if m:
        out["bonds_per_particle"] = float(m.group(2))
    m = re.search(r"bonds/atom = ([0-9.]+)", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    return out


def run_case(case, matfile, say):
    d = WORK / case["id"]
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    (d / "in.lmp").write_text(make_input(case, matfile))
    env = dict(os.environ, OMP_NUM_THREADS=str(case["threads"]))
    t0 = time.time()
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", str(d)],
                          env=env, capture_output=True, text=True, timeout=7200)
    case = dict(case, wall_process=time.time() - t0, returncode=proc.returncode,
                stderr_tail=(proc.stderr.strip().splitlines() or [""])[-1])
    (d / "case.json").write_text(json.dumps(case, indent=1) + "\n")
    return collect(case, say)


def collect(case, say):
    """Parse one finished case from its work directory (log.lammps, child.json)."""
    d = WORK / case["id"]
    res = dict(case)
    logtext = (d / "log.lammps").read_text() if (d / "log.lammps").exists() else ""
    rec = json.loads((d / "child.json").read_text()) if (d / "child.json").exists() else None
    if rec is None or rec.get("failed") or case["returncode"] != 0:
        err = [l for l in logtext.splitlines() if "ERROR" in l]
        res["failed"] = (err[0] if err else (rec or {}).get("failed") or case["stderr_tail"]
                         or f"exit code {case['returncode']}")
        say(f"  FAILED {case['id']}: {res['failed']}")
        return res
    res.update(parse_log(logtext))
    N = case["n"] ** case["dim"]
    if res["natoms"] != N:
        raise RuntimeError(f"{case['id']}: {res['natoms']} atoms, expected {N}")
    st = rec["status"]
    base = st["base"]["VmRSS"]
    res["mem"] = dict(
        python_rss=st["python"].get("VmRSS"),
        base_rss=base,
        rss_after_atoms=st["atoms"]["VmRSS"],
        rss_after_bonds=st["bonds"]["VmRSS"],
        rss_after_timed=st["timed"]["VmRSS"],
        hwm_bonds=st["bonds"]["VmHWM"],           # peak during run 0 (bond creation)
        hwm_timed=st["timed"]["VmHWM"],           # peak during the timed run
        peak=rec["peak_bytes"],                   # peak of the whole process
        peak_reset_works=bool(rec["peak_reset"]))
    m = res["mem"]
    m["peak_growth"] = m["peak"] - base
    m["steady_growth"] = m["rss_after_timed"] - base
    m["timed_peak_growth"] = m["hwm_timed"] - base
    mib = 1024.0 ** 2
    m["peak_growth_per_particle"] = m["peak_growth"] / N
    m["steady_growth_per_particle"] = m["steady_growth"] / N
    if res.get("lammps_mem_timed_mib"):
        m["lammps_per_particle"] = res["lammps_mem_timed_mib"] * mib / N
        m["lammps_over_steady"] = res["lammps_mem_timed_mib"] * mib / m["steady_growth"]
        m["lammps_over_peak"] = res["lammps_mem_timed_mib"] * mib / m["peak_growth"]
    ps = N * res["steps"]
    res["ns_per_particle_step"] = res["loop"] / ps * 1e9
    res["pair_ns_per_particle_step"] = res.get("pair", 0.0) / ps * 1e9
    res["modify_ns_per_particle_step"] = res.get("modify", 0.0) / ps * 1e9
    res["t_atoms"] = rec["wall"]["atoms"]
    res["t_bonds"] = rec["wall"]["bonds"]           # run 0: bond creation + first force
    res["t_timed_setup"] = rec["wall"]["timed"] - res["loop"]
    res["bond_setup_us_per_particle"] = res["t_bonds"] / N * 1e6
    say(f"  {case['id']:<36s} loop {res['loop']:8.2f} s  {res['ns_per_particle_step']:7.0f} ns/p-step  "
        f"bonds {res['t_bonds']:6.1f} s  LAMMPS {res.get('lammps_mem_timed_mib', 0):8.0f} MiB  "
        f"RSS peak +{m['peak_growth'] / mib:8.0f} MiB")
    return res


# ---------------------------------------------------------------------------------------------
# plan, aggregate, report
# ---------------------------------------------------------------------------------------------
def steps_for(N, args):
    return int(min(args.max_steps, max(args.min_steps, round(args.particle_steps / N))))


def plan(args):
    cases = []
    for dim, sizes in ((3, args.sizes3d), (2, args.sizes2d)):
        methods = [m for m in METHODS if dim in METHODS[m]["dims"] and m in args.methods]
        for n in sizes:
            N = n ** dim
            for rep in range(args.reps):
                order = methods if rep % 2 == 0 else list(reversed(methods))
                for m in order:
                    cid = f"d{dim}_n{n}_r{rep}_{m.replace('/', '-')}"
                    cases.append(dict(id=cid, method=m, dim=dim, n=n, natoms_planned=N, rep=rep,
                                      steps=steps_for(N, args), boundary=args.boundary, threads=args.threads))
    return cases


def mem_available():
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemAvailable"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def fits(case, done, args):
    """None if the case should fit in memory, else the reason to skip it (estimated from the
    largest finished case of the same method and dimension, scaled with the particle count)."""
    N = case["n"] ** case["dim"]
    if args.max_natoms and N > args.max_natoms:
        return f"more than --max-natoms {args.max_natoms:g} particles"
    prev = [r for r in done if "failed" not in r and "skipped" not in r
            and r["method"] == case["method"] and r["dim"] == case["dim"]]
    if not prev:
        return None
    p = max(prev, key=lambda r: r["natoms"])
    est = p["mem"]["base_rss"] + p["mem"]["peak_growth_per_particle"] * N * 1.15
    avail = mem_available()
    limit = min(x for x in (avail, args.mem_limit_gib * 1024 ** 3) if x)
    case["estimated_peak_bytes"] = est
    if est > limit:
        return (f"estimated peak {est / 1024 ** 3:.1f} GiB (from {p['natoms']} particles) exceeds "
                f"{limit / 1024 ** 3:.1f} GiB available")
    return None


def median(xs):
    xs = [x for x in xs if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(xs) if xs else None


def aggregate(results):
    ok = [r for r in results if "failed" not in r and "skipped" not in r]
    summ = {}
    for key in sorted({(r["dim"], r["method"], r["n"]) for r in ok},
                      key=lambda k: (-k[0], list(METHODS).index(k[1]), k[2])):
        dim, method, n = key
        rs = [r for r in ok if (r["dim"], r["method"], r["n"]) == key]
        N = rs[0]["natoms"]
        ent = dict(dim=dim, method=method, n=n, natoms=N, reps=len(rs), steps=rs[0]["steps"],
                   bonds_per_particle=rs[0].get("bonds_per_particle"),
                   nghost=rs[0].get("nghost"),
                   ns_per_particle_step=median([r["ns_per_particle_step"] for r in rs]),
                   ns_all=[r["ns_per_particle_step"] for r in rs],
                   pair_ns_per_particle_step=median([r["pair_ns_per_particle_step"] for r in rs]),
                   modify_ns_per_particle_step=median([r["modify_ns_per_particle_step"] for r in rs]),
                   t_bonds=median([r["t_bonds"] for r in rs]),
                   bond_setup_us_per_particle=median([r["bond_setup_us_per_particle"] for r in rs]),
                   t_timed_setup=median([r["t_timed_setup"] for r in rs]),
                   lammps_mem_mib=median([r.get("lammps_mem_timed_mib") for r in rs]),
                   lammps_mem_bonds_mib=median([r.get("lammps_mem_bonds_mib") for r in rs]),
                   peak_growth=median([r["mem"]["peak_growth"] for r in rs]),
                   steady_growth=median([r["mem"]["steady_growth"] for r in rs]),
                   peak_abs=max(r["mem"]["peak"] for r in rs),
                   base_rss=median([r["mem"]["base_rss"] for r in rs]))
        for f in ("pair", "comm", "modify", "neigh", "other", "output"):
            ent[f"{f}_frac"] = median([(r.get(f) or 0.0) / r["loop"] for r in rs])
        ent["peak_per_particle"] = ent["peak_growth"] / N
        ent["steady_per_particle"] = ent["steady_growth"] / N
        if ent["lammps_mem_mib"]:
            ent["lammps_per_particle"] = ent["lammps_mem_mib"] * 1024 ** 2 / N
            ent["lammps_over_steady"] = ent["lammps_mem_mib"] * 1024 ** 2 / ent["steady_growth"]
            ent["lammps_over_peak"] = ent["lammps_mem_mib"] * 1024 ** 2 / ent["peak_growth"]
        summ[f"d{dim}/{method}/n{n}"] = ent
    # ratios to peri/pmb at the same size
    for ent in summ.values():
        ref = summ.get(f"d{ent['dim']}/peri/pmb/n{ent['n']}")
        if ref and ent["method"] != "peri/pmb":
            ent["cost_ratio_to_pmb"] = ent["ns_per_particle_step"] / ref["ns_per_particle_step"]
            ent["mem_peak_ratio_to_pmb"] = ent["peak_growth"] / ref["peak_growth"]
            ent["mem_steady_ratio_to_pmb"] = ent["steady_growth"] / ref["steady_growth"]
            if ent.get("lammps_mem_mib") and ref.get("lammps_mem_mib"):
                ent["mem_lammps_ratio_to_pmb"] = ent["lammps_mem_mib"] / ref["lammps_mem_mib"]
    # flatness of each series
    flat = {}
    for dim in (3, 2):
        for method in METHODS:
            ser = sorted((e for e in summ.values() if e["dim"] == dim and e["method"] == method),
                         key=lambda e: e["natoms"])
            if len(ser) < 2:
                continue
            vals = [e["ns_per_particle_step"] for e in ser]
            med = statistics.median(vals)
            dev = [v / med - 1.0 for v in vals]
            flat[f"d{dim}/{method}"] = dict(dim=dim, method=method, median=med,
                                            natoms=[e["natoms"] for e in ser], deviation=dev,
                                            max_abs_deviation=max(abs(x) for x in dev),
                                            max_over_min=max(vals) / min(vals),
                                            within=all(abs(x) <= FLAT_TOL for x in dev))
    return summ, flat


def fmt(x, spec):
    return "n/a" if x is None else format(x, spec)


def machine_info():
    return benchlib.machine_info()


def write_markdown(path, meta, summ, flat, results):
    M = 1024.0 ** 2
    G = 1024.0 ** 3
    mi = meta["machine"]
    L = ["# Scale benchmark: cost and memory of gpd/bond against the particle count\n",
         f"Run {mi['date']} on {mi.get('cpu', '?')} ({mi['nproc']} cores, shared; "
         f"{mi.get('mem_total_gib', 0):.1f} GiB; load average at start {' '.join(mi.get('loadavg_start', []))}, "
         f"at end {' '.join(mi.get('loadavg_end', []))}), {meta['lammps']}, repo {mi.get('git_commit', '?')}"
         f"{' (src/ modified)' if mi.get('git_dirty_src') else ''}; total {meta['total_minutes']:.1f} min.\n",
         f"{meta['boundary'].capitalize()} block, sc (3D) / square (2D, plane strain) lattice, dx = 1 mm, "
         f"granite rho = {RHO:g}, E = {E / 1e9:g} GPa, nu = {NU}; standing longitudinal wave (one "
         f"wavelength across the box, peak strain {STRAIN:g}) at rest, dt = {DT:.4g} s (c_p dt/dx = {CFL}); "
         f"1 MPI rank, OMP_NUM_THREADS={meta['args'].get('threads', 1)}.  gpd/bond h = {H_GPD} dx with `fix gpd/damage` and "
         f"`fix gpd/friction mu_k {MU_FRICTION:g}` defined (nothing breaks); peri/pmb horizon 3 dx "
         f"(= gpd/bond's reach 2h).  Steps per run = {meta['args']['particle_steps']:g} particle-steps / "
         "particles, clamped to "
         f"[{meta['args']['min_steps']}, {meta['args']['max_steps']}]; medians over {meta['args']['reps']} "
         "repetition(s).\n"]
    L.append("\n## Cost per particle-step\n")
    L.append("| dim | method | particles | steps | bonds/particle | ghosts/particle | loop ns/particle-step "
             "| pair ns | modify ns | Pair/Comm/Modify % | ratio to peri/pmb | run 0 (bonds) s | run 0 us/particle "
             "| timed-run set-up s | reps |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for e in summ.values():
        L.append(f"| {e['dim']}D | {e['method']} | {e['n']}^{e['dim']} = {e['natoms']:,} | {e['steps']} "
                 f"| {fmt(e['bonds_per_particle'], '.1f')} | {fmt((e['nghost'] or 0) / e['natoms'], '.2f')} "
                 f"| {e['ns_per_particle_step']:.0f} | {e['pair_ns_per_particle_step']:.0f} "
                 f"| {e['modify_ns_per_particle_step']:.0f} "
                 f"| {100 * e['pair_frac']:.0f}/{100 * e['comm_frac']:.0f}/{100 * e['modify_frac']:.0f} "
                 f"| {fmt(e.get('cost_ratio_to_pmb'), '.2f')} | {e['t_bonds']:.2f} "
                 f"| {e['bond_setup_us_per_particle']:.1f} | {e['t_timed_setup']:.2f} | {e['reps']} |")
    L.append("\n## Memory\n")
    L.append("LAMMPS = 'Per MPI rank memory allocation' (avg) at the set-up of the timed run (memory_usage() "
             "of atoms, fixes, pair, neighbor lists).  RSS growth = the process's resident set size "
             "(/proc/self/status) minus that of the LAMMPS instance before any atom exists (plugin loaded, "
             "Python included in both): *peak* = VmHWM over the whole run (bond creation included), "
             "*steady* = VmRSS after the timed run.  1 MiB = 2^20 bytes.\n")
    L.append("| dim | method | particles | LAMMPS MiB | RSS peak growth MiB | RSS steady growth MiB "
             "| LAMMPS / steady | LAMMPS / peak | bytes/particle LAMMPS | bytes/particle peak | "
             "bytes/particle steady | peak ratio to peri/pmb | steady ratio to peri/pmb | process peak GiB |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for e in summ.values():
        L.append(f"| {e['dim']}D | {e['method']} | {e['natoms']:,} | {fmt(e['lammps_mem_mib'], '.0f')} "
                 f"| {e['peak_growth'] / M:.0f} | {e['steady_growth'] / M:.0f} "
                 f"| {fmt(e.get('lammps_over_steady'), '.2f')} | {fmt(e.get('lammps_over_peak'), '.2f')} "
                 f"| {fmt(e.get('lammps_per_particle'), '.0f')} | {e['peak_per_particle']:.0f} "
                 f"| {e['steady_per_particle']:.0f} | {fmt(e.get('mem_peak_ratio_to_pmb'), '.2f')} "
                 f"| {fmt(e.get('mem_steady_ratio_to_pmb'), '.2f')} | {e['peak_abs'] / G:.2f} |")
    skipped = [r for r in results if "skipped" in r]
    failed = [r for r in results if "failed" in r]
    L.append("\n## Targets\n")
    for f in flat.values():
        devs = ", ".join(f"{x:+.0%}" for x in f["deviation"])
        L.append(f"* **Flat cost, {f['dim']}D {f['method']}** (within +-{FLAT_TOL:.0%} of the median "
                 f"{f['median']:.0f} ns/particle-step from {f['natoms'][0]:,} to {f['natoms'][-1]:,} "
                 f"particles): deviations {devs}; max/min {f['max_over_min']:.2f} -> "
                 f"**{'met' if f['within'] else 'not met'}**.")
    big = [e for e in summ.values() if e["dim"] == 3 and e["method"] == "gpd/bond" and e["natoms"] >= 900_000]
    if big:
        e = max(big, key=lambda e: e["natoms"])
        L.append(f"* **{e['natoms']:,} particles (3D gpd/bond, damage + friction fixes) within "
                 f"{MEM_LIMIT_GIB:g} GiB**: process peak {e['peak_abs'] / G:.2f} GiB (growth "
                 f"{e['peak_growth'] / G:.2f} GiB; LAMMPS reports {fmt(e['lammps_mem_mib'] and e['lammps_mem_mib'] / 1024, '.2f')} GiB) "
                 f"-> **{'met' if e['peak_abs'] <= MEM_LIMIT_GIB * G else 'not met'}**.")
    else:
        L.append("* 1e6 particles in 3D: not run in this run.")
    ratios = [e for e in summ.values() if e.get("mem_peak_ratio_to_pmb")]
    if ratios:
        txt = ", ".join(f"{e['natoms']:,}: {e['mem_peak_ratio_to_pmb']:.2f} (steady "
                        f"{e['mem_steady_ratio_to_pmb']:.2f}, LAMMPS {fmt(e.get('mem_lammps_ratio_to_pmb'), '.2f')})"
                        for e in ratios)
        ok = all(e["mem_peak_ratio_to_pmb"] <= MEM_RATIO_TARGET for e in ratios)
        L.append(f"* **Memory per particle <= {MEM_RATIO_TARGET}x peri/pmb at equal reach** (RSS peak "
                 f"growth, 3D): {txt} -> **{'met' if ok else 'not met'}**.")
    tr = [e for e in summ.values() if e.get("lammps_over_steady")]
    if tr:
        lo = min(e["lammps_over_steady"] for e in tr)
        hi = max(e["lammps_over_steady"] for e in tr)
        L.append(f"* **memory_usage() against the truth**: LAMMPS / RSS steady growth = {lo:.2f} .. {hi:.2f} "
                 "over all cases (1 = exact; > 1: LAMMPS counts allocated memory that is never touched, "
                 "< 1: memory LAMMPS does not count).  Per case in the memory table.")
    L.append("\n## Notes\n")
    for r in skipped:
        L.append(f"* skipped {r['method']} {r['dim']}D n = {r['n']}: {r['skipped']}.")
    for r in failed:
        L.append(f"* FAILED {r['method']} {r['dim']}D n = {r['n']}: {r['failed']}.")
    L.append("* Cost = LAMMPS 'Loop time' of the timed run / (particles x steps), wall time on 1 rank.  "
             "*run 0 (bonds)* = wall time of the `run 0` that creates the bonds (gpd/bond's bond store, "
             "peri/pmb's fix PERI_NEIGH) and computes the first forces; *timed-run set-up* = wall time of "
             "the timed `run` minus its loop time.")
    L.append("* Periodic boxes give every particle the same bonds at every size, so the cost per particle "
             "does not change with the surface fraction; small boxes have more ghost atoms per particle "
             "(the ghosts/particle column), which costs forward communication (Comm).  peri/pmb calls "
             "domain->minimum_image() on every bond in a periodic box (bench/README.md, elastic_cost), so "
             "its periodic cost per bond is higher than in a free block.")
    L.append("* The machine is shared: other processes may have run during the measurement (load averages "
             "above); each size is one process run back to back with the other method.")
    path.write_text("\n".join(L) + "\n")


def make_plots(outdir, summ, flat):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    style = {("gpd/bond", 3): ("C0", "o"), ("gpd/bond", 2): ("C2", "s"), ("peri/pmb", 3): ("C3", "^")}
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax, dim in zip(axes, (2, 3)):
        for method in METHODS:
            ser = sorted((e for e in summ.values() if e["dim"] == dim and e["method"] == method),
                         key=lambda e: e["natoms"])
            if not ser:
                continue
            col, mk = style[(method, dim)]
            N = np.array([e["natoms"] for e in ser], float)
            ax.plot(N, [e["ns_per_particle_step"] for e in ser], mk + "-", color=col, label=f"{method} loop")
            ax.plot(N, [e["pair_ns_per_particle_step"] for e in ser], mk + "--", color=col, alpha=0.6,
                    mfc="none", label=f"{method} Pair only")
            f = flat.get(f"d{dim}/{method}")
            if f and method == "gpd/bond":
                ax.axhline(f["median"], color=col, lw=0.8)
                ax.fill_between([N.min() / 1.5, N.max() * 1.5], (1 - FLAT_TOL) * f["median"],
                                (1 + FLAT_TOL) * f["median"], color=col, alpha=0.15,
                                label=f"gpd/bond median +-{FLAT_TOL:.0%}")
        ax.set_xscale("log")
        ax.set_ylim(bottom=0)
        ax.set_xlabel("particles N")
        ax.set_ylabel("ns per particle-step (1 rank)")
        ax.set_title(f"{dim}D periodic block" + (" (plane strain)" if dim == 2 else ""))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("cost per particle-step against particle count (gpd/bond h = 1.5 dx with fix gpd/damage "
                 "+ gpd/friction; peri/pmb horizon 3 dx)", fontsize=10)
    fig.tight_layout()
    fig.savefig(outdir / "scale_cost.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for (method, dim), (col, mk) in style.items():
        ser = sorted((e for e in summ.values() if e["dim"] == dim and e["method"] == method),
                     key=lambda e: e["natoms"])
        if not ser:
            continue
        N = np.array([e["natoms"] for e in ser], float)
        lab = f"{method} {dim}D"
        ax.plot(N, [e["peak_per_particle"] / 1024 for e in ser], mk + "-", color=col, label=f"{lab}: RSS peak growth")
        ax.plot(N, [e["steady_per_particle"] / 1024 for e in ser], mk + ":", color=col, label=f"{lab}: RSS steady growth")
        if all(e.get("lammps_per_particle") for e in ser):
            ax.plot(N, [e["lammps_per_particle"] / 1024 for e in ser], mk + "--", color=col, mfc="none",
                    label=f"{lab}: LAMMPS memory_usage")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles N")
    ax.set_ylabel("KiB per particle (1 rank)")
    ax.set_title("memory per particle: LAMMPS's report against the process's RSS", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(outdir / "scale_memory.png", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes3d", type=int, nargs="*", default=SIZES_3D,
                    help=f"particles per edge in 3D (default {' '.join(map(str, SIZES_3D))}; none = skip 3D)")
    ap.add_argument("--sizes2d", type=int, nargs="*", default=SIZES_2D,
                    help=f"particles per edge in 2D (default {' '.join(map(str, SIZES_2D))}; none = skip 2D)")
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS),
                    help="methods (default both; peri/pmb runs in 3D only)")
    ap.add_argument("--particle-steps", type=float, default=2.0e7,
                    help="particles x steps per timed run (default 2e7: 20 steps at 1e6 particles)")
    ap.add_argument("--min-steps", type=int, default=20, help="at least this many steps (default 20)")
    ap.add_argument("--max-steps", type=int, default=2000, help="at most this many steps (default 2000)")
    ap.add_argument("--reps", type=int, default=1, help="repetitions of every case (default 1; median)")
    ap.add_argument("--boundary", choices=("periodic", "free"), default="periodic",
                    help="periodic block (default) or free (shrink-wrapped) block")
    ap.add_argument("--threads", type=int, default=1,
                    help="OMP_NUM_THREADS of every run (default 1); costs stay wall time per particle-step")
    ap.add_argument("--max-natoms", type=float, default=0, help="skip cases with more particles (0 = no limit)")
    ap.add_argument("--mem-limit-gib", type=float, default=MEM_LIMIT_GIB,
                    help="skip a case whose estimated peak exceeds this or MemAvailable (default 24)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke test: 3D n = 10 22, 2D n = 32 100, 2e6 particle-steps, < 2 min, output in work/")
    ap.add_argument("--keep-work", action="store_true", help="do not clear work/ first")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite results.md and the PNGs from results.json, run nothing")
    ap.add_argument("--reparse", action="store_true",
                    help="re-read the logs in work/ of the run recorded in results.json (e.g. after a parser "
                         "fix) and rewrite results.*, run nothing")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child)
    if args.reparse:
        data = json.loads((HERE / "results.json").read_text())
        runs = [r if "skipped" in r else collect(json.loads((WORK / r["id"] / "case.json").read_text())
                                                 if (WORK / r["id"] / "case.json").exists() else
                                                 dict(r, returncode=0 if "failed" not in r else 1,
                                                      stderr_tail=r.get("failed", "")),
                                                 lambda s: print(s, flush=True))
                for r in data["runs"]]
        data["summary"], data["flat"] = aggregate(runs)
        data["runs"] = runs
        (HERE / "results.json").write_text(json.dumps(data, indent=1) + "\n")
        args.report_only = True
    if args.report_only:
        data = json.loads((HERE / "results.json").read_text())
        write_markdown(HERE / "results.md", data["meta"], data["summary"], data["flat"], data["runs"])
        make_plots(HERE, data["summary"], data["flat"])
        print((HERE / "results.md").read_text())
        return 0
    outdir = HERE
    if args.quick:
        args.sizes3d, args.sizes2d = [10, 22], [32, 100]
        args.particle_steps, args.min_steps, args.max_steps, args.reps = 2.0e6, 10, 500, 1
        outdir = WORK                  # a smoke test does not overwrite the committed results
    if not args.keep_work and WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True, exist_ok=True)
    matfile = WORK / f"{MATERIAL}.gpd"
    material_file(matfile)
    cases = plan(args)
    meta = dict(machine=machine_info(), boundary=args.boundary, dt=DT, cfl=CFL, dx=DX, rho=RHO, E=E, nu=NU,
                c_p=CP, h_over_dx=H_GPD, horizon=HORIZON, strain=STRAIN, args=vars(args))
    print(f"[scale] {len(cases)} runs; work dir {WORK}", flush=True)
    t_start = time.time()
    results = []
    for i, case in enumerate(cases, 1):
        why = fits(case, results, args)
        if why:
            print(f"[scale] {i}/{len(cases)} {case['id']}: skipped, {why}", flush=True)
            results.append(dict(case, skipped=why))
            continue
        print(f"[scale] {i}/{len(cases)} {case['id']} ({case['natoms_planned']:,} particles, "
              f"{case['steps']} steps)", flush=True)
        results.append(run_case(case, matfile, lambda s: print(s, flush=True)))
    benchlib.close_runs(meta, results, WORK, t_start)
    summ, flat = aggregate(results)
    out = dict(meta=meta, summary=summ, flat=flat, runs=results)
    return benchlib.publish(outdir, out, lambda md: write_markdown(md, meta, summ, flat, results),
                            lambda: make_plots(outdir, summ, flat), "scale")


if __name__ == "__main__":
    sys.exit(main())
