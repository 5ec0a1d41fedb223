#!/usr/bin/env python3
"""What fix gpd/damage and fix gpd/friction cost per step when nothing is near failure.

One command (from the repository root):

    .venv/bin/python bench/fix_cost/run.py            # full run (3D), about 2 min on 2 cores
    .venv/bin/python bench/fix_cost/run.py --dim 2    # the same in 2D (plane strain), about 2 min
    .venv/bin/python bench/fix_cost/run.py --quick    # smoke test, < 1 min, writes to work/

Scene: a free (shrink-wrapped) block of n^3 granite particles (potentials/rock.gpd) on a
simple cubic lattice (--dim 2: n^2 on a square lattice, plane strain), dx = 1 mm,
pair_style gpd/bond with h = 1.5 dx.  After a `run 0` that
creates the bonds, a standing wave u_x = A sin(2 pi x / (n dx)) of peak strain 1e-5 is set
at rest (bond stresses about a tenth of the strength: nothing breaks, which the script
checks) and 200 velocity-Verlet steps are run on 1 rank, reneighbouring every 50 steps (so
the per-reneighbouring work of the fixes is in the figures too).

Cases (the same scene; `fix nve` in all of them):
  nve                 pair only: the reference for the Modify section (fix nve, bond store)
  brittle             + fix gpd/damage (law brittle, uniform strengths)
  weibull             + fix gpd/damage weibull 6 12345
  softening           + fix gpd/damage law softening (G_f of the material file)
  friction            + fix gpd/friction mu_k 0.6 (no broken bonds, no bodies)
  both                + fix gpd/damage and fix gpd/friction
  *-simple            the same with fix gpd/damage screen no (every intact bond screened
                      on its own, the path before the particle bound)

The fix cost is the Modify section of LAMMPS's timing breakdown minus that of the nve case
of the same repetition (it holds fix nve and the bond store), as a fraction of the Pair
section of the case. fix gpd/damage has the pair keep the Cauchy stresses of its own
evaluation of the law, so part of its cost is in the Pair section: the pair increase (Pair of
the case - Pair of the nve case) is reported, and the target is judged on the sum (the total
cost of the fix); the change of the whole loop time against the nve case is reported too.
Medians of 3 repetitions; the cases of one repetition run back to back.

Writes results.json and results.md next to this script (--dim 2: results_2d.*; or
results_<label>.* with --label);
the LAMMPS inputs and logs go to work/ (git-ignored).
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
MATERIAL_FILE = ROOT / "potentials" / "rock.gpd"

DX = 1.0e-3                # lattice spacing (m)
RHO, E, NU = 2650.0, 69.0e9, 0.26    # granite in rock.gpd
H_FACTOR = 1.5
STRAIN = 1.0e-5            # peak strain of the standing wave
CFL = 0.3                  # c_p dt / dx
REBUILD_EVERY = 50         # steps between reneighbourings
THERMO_EVERY = 50

# case id -> (label, fix commands after fix nve); order = table order
CASES = {
    "nve": ("pair only (fix nve)", []),
    "brittle": ("gpd/damage law brittle", ["fix d all gpd/damage"]),
    "weibull": ("gpd/damage weibull 6", ["fix d all gpd/damage weibull 6 12345"]),
    "softening": ("gpd/damage law softening", ["fix d all gpd/damage law softening"]),
    "friction": ("gpd/friction (idle)", ["fix fr all gpd/friction mu_k 0.6"]),
    "both": ("gpd/damage + gpd/friction", ["fix d all gpd/damage", "fix fr all gpd/friction mu_k 0.6"]),
    "brittle-simple": ("gpd/damage law brittle, screen no", ["fix d all gpd/damage screen no"]),
    "weibull-simple": ("gpd/damage weibull 6, screen no", ["fix d all gpd/damage weibull 6 12345 screen no"]),
    "softening-simple": ("gpd/damage law softening, screen no", ["fix d all gpd/damage law softening screen no"]),
    "both-simple": ("gpd/damage + gpd/friction, screen no",
                    ["fix d all gpd/damage screen no", "fix fr all gpd/friction mu_k 0.6"]),
}
REFERENCE = "nve"
# the targets of issue 12: fix cost at most this fraction of the pair
TARGET = {"brittle": 0.10, "weibull": 0.10, "softening": 0.10, "friction": 0.02}


def make_input(case, n, steps, dim=3):
    cp = math.sqrt(E * (1.0 - NU) / ((1.0 + NU) * (1.0 - 2.0 * NU)) / RHO)    # 3D and plane strain
    dt = CFL * DX / cp
    lam = n * DX
    amp = STRAIN * lam / (2.0 * math.pi)
    fixes = CASES[case][1]
    damaged = any("gpd/damage" in f for f in fixes)
    L = [
        f"# fix cost benchmark: {CASES[case][0]}, {n}^{dim} particles, {steps} steps",
        "units           si",
        f"dimension       {dim}",
        f"boundary        {'s s s' if dim == 3 else 's s p'}",
        "atom_style      atomic",
        "atom_modify     map array",
        f"lattice         {'sc' if dim == 3 else 'sq'} {DX:.10g}",
        f"region          box block -0.5 {n - 0.5} -0.5 {n - 0.5} "
        + (f"-0.5 {n - 0.5}" if dim == 3 else "-0.5 0.5"),
        "create_box      1 box",
        "create_atoms    1 box",
        f"mass            1 {RHO * DX ** dim:.12g}",
        f"pair_style      gpd/bond {H_FACTOR * DX:.10g}" + ("" if dim == 3 else " plane strain"),
        f"pair_coeff      * * {MATERIAL_FILE} granite",
        f"neighbor        {0.1 * DX:.10g} bin",
        f"neigh_modify    every {REBUILD_EVERY} delay 0 check no",
        f"timestep        {dt:.10g}",
        "run             0 post no          # the bonds, in the reference configuration",
        f"variable        ux atom {amp:.10g}*sin(2*PI*x/{lam:.10g})",
        "displace_atoms  all move v_ux 0 0 units box",
        "fix             integ all nve",
    ]
    L += fixes
    if damaged:
        L += ["variable        nt equal f_d[1]",
              "variable        ns equal f_d[2]",
              f"thermo          {THERMO_EVERY}",
              "thermo_style    custom step pe ke v_nt v_ns"]
    else:
        L += [f"thermo          {THERMO_EVERY}", "thermo_style    custom step pe ke"]
    L += [f"run             {steps}"]
    if damaged:
        L += ['print           "BROKEN ${nt} ${ns}"']
    return "\n".join(L) + "\n"


def parse_log(text):
    out, _ = benchlib.last_timed_run(text, missing=0.0)
    m = re.search(r"created \d+ virtual bonds \(([0-9.]+) per particle", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    m = re.findall(r"^BROKEN (\S+) (\S+)", text, re.M)
    if m:
        out["broken"] = float(m[-1][0]) + float(m[-1][1])
    return out


def run_case(case, n, steps, rep, dim=3):
    d = WORK / f"{case}_r{rep}"
    d.mkdir(parents=True, exist_ok=True)
    (d / "in.lmp").write_text(make_input(case, n, steps, dim))
    cmd = [str(ROOT / ".venv" / "bin" / "lmp"), "-in", "in.lmp", "-log", "log.lammps", "-screen", "none",
           "-nocite"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    load_before = os.getloadavg()[0]
    proc = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True, timeout=1800)
    logtext = (d / "log.lammps").read_text() if (d / "log.lammps").exists() else ""
    res = dict(case=case, rep=rep, n=n, load1_before=load_before, load1_after=os.getloadavg()[0])
    if proc.returncode != 0 or "ERROR" in logtext:
        err = [l for l in (logtext + proc.stdout + proc.stderr).splitlines() if "ERROR" in l]
        res["failed"] = err[0] if err else f"exit code {proc.returncode}"
        return res
    res.update(parse_log(logtext))
    if res["natoms"] != n ** dim:
        raise RuntimeError(f"{case}: {res['natoms']} atoms, expected {n ** dim}")
    if res.get("broken", 0.0) != 0.0:
        res["failed"] = f"{res['broken']:g} bonds broke: the scene is not far from failure"
    return res


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def aggregate(results):
    ok = [r for r in results if "failed" not in r]
    ref = {r["rep"]: r for r in ok if r["case"] == REFERENCE}
    table = {}
    for case in CASES:
        rs = [r for r in ok if r["case"] == case]
        if not rs:
            continue
        fix_frac, loop_frac, pair_frac, total_frac = [], [], [], []
        for r in rs:
            base = ref.get(r["rep"])
            if base is None:
                continue
            fix_frac.append((r["modify"] - base["modify"]) / r["pair"])
            loop_frac.append((r["loop"] - base["loop"]) / r["pair"])
            pair_frac.append((r["pair"] - base["pair"]) / base["pair"])
            total_frac.append((r["modify"] - base["modify"] + r["pair"] - base["pair"]) / base["pair"])
        ps = rs[0]["natoms"] * rs[0]["steps"]
        table[case] = dict(
            label=CASES[case][0], reps=len(rs), natoms=rs[0]["natoms"], steps=rs[0]["steps"],
            bonds_per_particle=rs[0].get("bonds_per_particle"),
            pair_s=median([r["pair"] for r in rs]), modify_s=median([r["modify"] for r in rs]),
            neigh_s=median([r["neigh"] for r in rs]), loop_s=median([r["loop"] for r in rs]),
            pair_ns_per_particle_step=median([r["pair"] / ps * 1e9 for r in rs]),
            modify_over_pair=median([r["modify"] / r["pair"] for r in rs]),
            fix_over_pair=median(fix_frac) if case != REFERENCE else None,
            fix_over_pair_all=fix_frac if case != REFERENCE else None,
            loop_increase_over_pair=median(loop_frac) if case != REFERENCE else None,
            pair_increase=median(pair_frac) if case != REFERENCE else None,
            total_over_pair=median(total_frac) if case != REFERENCE else None,
            total_over_pair_all=total_frac if case != REFERENCE else None,
            fix_ns_per_particle_step=median([(r["modify"] - ref[r["rep"]]["modify"]) / ps * 1e9
                                             for r in rs if r["rep"] in ref]) if case != REFERENCE else None,
            target=TARGET.get(case))
    return table


def machine_info():
    return dict(benchlib.machine_info(utc=True), uptime_start=uptime())


def uptime():
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def fmt(x, spec, none="n/a"):
    return none if x is None else format(x, spec)


def pct(x):
    return "-" if x is None else f"{100 * x:.1f} %"


def span(xs):
    return f" ({100 * min(xs):.1f} to {100 * max(xs):.1f})" if xs else ""


def write_markdown(path, meta, table, results):
    L = ["# Fix cost benchmark: fix gpd/damage and fix gpd/friction with nothing near failure\n"]
    m = meta["machine"]
    L.append(f"Run {m['date']} on {m.get('cpu', '?')} ({m['nproc']} cores, shared), repo "
             f"{m.get('git_commit', '?')}{' (src modified)' if m.get('git_dirty_src') else ''}; "
             f"{meta['n']}^{meta.get('dim', 3)} particles{' (2D, plane strain)' if meta.get('dim', 3) == 2 else ''}, "
             f"{meta['steps']} steps, 1 rank, median of {meta['reps']} "
             f"repetitions, {meta['total_minutes']:.1f} min.")
    L.append(f"Machine load: at start `{m['uptime_start']}`; at end `{m.get('uptime_end', '?')}`; "
             f"1-min load average before the runs {min(r['load1_before'] for r in results):.2f} to "
             f"{max(r['load1_before'] for r in results):.2f}.\n")
    L.append("| case | Pair s | Modify s | Neigh ms | Modify/Pair | fix cost / Pair | pair increase "
             "| total: fix + pair increase | loop increase / Pair | fix ns/particle-step | target (total) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for case, e in table.items():
        spread = ""
        if e["fix_over_pair_all"]:
            spread = f" ({100 * min(e['fix_over_pair_all']):.1f} to {100 * max(e['fix_over_pair_all']):.1f})"
        L.append(f"| {e['label']} | {e['pair_s']:.3f} | {e['modify_s']:.3f} | {1e3 * e['neigh_s']:.2f} "
                 f"| {100 * e['modify_over_pair']:.1f} % "
                 f"| {fmt(e['fix_over_pair'] and 100 * e['fix_over_pair'], '.1f', '-')}"
                 f"{' %' if e['fix_over_pair'] is not None else ''}{spread} "
                 f"| {pct(e.get('pair_increase'))} | {pct(e.get('total_over_pair'))}{span(e.get('total_over_pair_all'))} "
                 f"| {fmt(e['loop_increase_over_pair'] and 100 * e['loop_increase_over_pair'], '.1f', '-')}"
                 f"{' %' if e['loop_increase_over_pair'] is not None else ''} "
                 f"| {fmt(e['fix_ns_per_particle_step'], '.0f', '-')} "
                 f"| {'<= ' + format(100 * e['target'], '.0f') + ' %' if e['target'] else ''} |")
    L.append("")
    L.append("* fix cost / Pair = (Modify of the case - Modify of the nve case of the same repetition) / "
             "Pair of the case; in parentheses the range over the repetitions.  The Modify section of "
             "the nve case (fix nve and the bond store) is "
             f"{100 * table[REFERENCE]['modify_over_pair']:.1f} % of its Pair."
             if REFERENCE in table else "")
    L.append("* pair increase = (Pair of the case - Pair of the nve case) / Pair of the nve case, same "
             "repetition: with fix gpd/damage the pair keeps the Cauchy stresses of its own evaluation of "
             "the law for the fix (pass 2), so part of the fix's cost is there (the rest of it is noise, "
             "a few %).  total = (Modify and Pair of the case - those of the nve case) / Pair of the nve "
             "case: the cost of the fix, judged against the target.")
    L.append("* loop increase / Pair: (loop time of the case - loop time of the nve case) / Pair; it "
             "includes the noise of the Pair section itself (a few %), so it is the looser figure.")
    L.append(f"* Neigh: {meta['steps'] // meta['rebuild_every']} reneighbourings; the pair needs no neighbour "
             "list, and with fix gpd/friction (also the frictionless one fix gpd/damage adds) LAMMPS bins "
             "the atoms at each reneighbouring for its occasional list, which is built only once bonds "
             "are broken.")
    L.append(f"* Pair: {table[REFERENCE]['pair_ns_per_particle_step']:.0f} ns per particle-step, "
             f"{fmt(table[REFERENCE]['bonds_per_particle'], '.0f')} bonds per particle."
             if REFERENCE in table else "")
    path.write_text("\n".join(L) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3, help="2: plane strain, n^2 particles (default 3)")
    ap.add_argument("--n", type=int, help="particles per edge (default 20 in 3D, 200 in 2D)")
    ap.add_argument("--steps", type=int, help="time steps of the timed run (default 200 in 3D, 400 in 2D)")
    ap.add_argument("--reps", type=int, default=3, help="repetitions (default 3)")
    ap.add_argument("--cases", nargs="+", choices=list(CASES), help="subset of the cases (nve is always run)")
    ap.add_argument("--label", help="write results_<label>.json/.md instead of results.json/.md")
    ap.add_argument("--quick", action="store_true", help="smoke test: 10^3, 100 steps, 1 repetition, to work/")
    ap.add_argument("--report-only", action="store_true", help="rewrite results.md from results.json")
    args = ap.parse_args()
    if args.n is None:
        args.n = 20 if args.dim == 3 else 200
    if args.steps is None:
        args.steps = 200 if args.dim == 3 else 400
    if args.label is None and args.dim == 2:
        args.label = "2d"
    stem = f"results_{args.label}" if args.label else "results"
    if args.report_only:
        data = json.loads((HERE / f"{stem}.json").read_text())
        write_markdown(HERE / f"{stem}.md", data["meta"], data["table"], data["runs"])
        print((HERE / f"{stem}.md").read_text())
        return 0
    outdir = HERE
    if args.quick:
        args.n, args.steps, args.reps = (10 if args.dim == 3 else 40), 100, 1
        outdir = WORK
    cases = [c for c in CASES if not args.cases or c in args.cases or c == REFERENCE]

    if WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True)
    meta = dict(machine=machine_info(), dim=args.dim, n=args.n, steps=args.steps, reps=args.reps, dx=DX, h_factor=H_FACTOR,
                strain=STRAIN, cfl=CFL, rebuild_every=REBUILD_EVERY, cases=cases)
    t0 = time.time()
    results = []
    total = len(cases) * args.reps
    for rep in range(args.reps):
        order = cases if rep % 2 == 0 else list(reversed(cases))
        for case in order:
            print(f"[bench] {len(results) + 1}/{total} {case} rep {rep}", flush=True)
            r = run_case(case, args.n, args.steps, rep, args.dim)
            results.append(r)
            if "failed" in r:
                print(f"  FAILED: {r['failed']}", flush=True)
            else:
                print(f"  pair {r['pair']:.3f} s  modify {r['modify']:.3f} s  loop {r['loop']:.3f} s  "
                      f"load {r['load1_before']:.2f}", flush=True)
    meta["total_minutes"] = (time.time() - t0) / 60.0
    meta["machine"]["uptime_end"] = uptime()
    first = next((WORK / f"{r['case']}_r{r['rep']}" / "log.lammps" for r in results if "failed" not in r), None)
    meta["lammps"] = first.read_text().splitlines()[0].strip() if first else "LAMMPS ?"
    table = aggregate(results)
    (outdir / f"{stem}.json").write_text(json.dumps(dict(meta=meta, table=table, runs=results), indent=1) + "\n")
    write_markdown(outdir / f"{stem}.md", meta, table, results)
    print((outdir / f"{stem}.md").read_text())
    failed = [r for r in results if "failed" in r]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
