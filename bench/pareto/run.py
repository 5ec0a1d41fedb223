#!/usr/bin/env python3
"""Run time against error: gpd/bond, peri/pmb, peri/lps and smd/tlsph on two elastic problems.

One command (from the repository root):

    .venv/bin/python bench/pareto/run.py               # full run, ~12 min on 2 cores
    .venv/bin/python bench/pareto/run.py --quick       # smoke test, < 2 min, writes to work/
    .venv/bin/python bench/pareto/run.py --report-only

Problems (3D, granite density and E with nu = 0.25, the only Poisson ratio 3D bond-based PMB
can represent; each a body of fixed size at several resolutions n, dx = size / n; every
deformation is started by velocities, because smd/tlsph ignores displace_atoms):

* pwave_periodic: a periodic cube of edge one wavelength carries a standing longitudinal wave
  (bench/elastic_cost's method: a(t) = sum u_x sin(k X) is a sinusoid, its fitted frequency,
  corrected for the velocity-Verlet shift, gives c / c_p - 1).  Only the methods that run
  periodic boxes correctly in this LAMMPS: gpd/bond and peri/pmb.
* pwave_free: a free cube whose particles may only move along x (fix setforce NULL 0 0: zero
  lateral strain, as in a P-wave), in the free-free mode of one wavelength across the cube,
  u_x ~ cos(2 pi X / L), omega = 2 pi c_p / L: the same wave and particles per wavelength as
  pwave_periodic at the same n.  All methods (peri/lps and smd/tlsph cannot run periodic boxes,
  bench/README.md).
* static: a free 2:1 prism stretched along x by grips (2 end layers, frictionless), relaxed
  by viscous damping to static equilibrium: E = grip stress / core axial strain,
  nu = - core lateral / axial strain.  Error = max(|E / E_in - 1|, |nu / nu_in - 1|).

The same time step c_p dt / dx = 0.3 for every method; cost = LAMMPS "Loop time" of the timed
runs x ranks (core-seconds), bond creation apart.  For each method and problem the core-seconds
to reach 2 % (and 0.5 %) error are interpolated in log-log between resolutions, and each peer's
time is divided by gpd/bond's (h = 1.5 dx).

Writes results.json, results.md and pareto.png next to this script; LAMMPS inputs and logs go
to work/ (git-ignored).
"""

import argparse
import datetime
import importlib.util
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

# the frequency fit of bench/elastic_cost (least squares of B cos(wt) + C sin(wt))
_spec = importlib.util.spec_from_file_location("elastic_cost_run", HERE.parent / "elastic_cost" / "run.py")
_ec = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_ec)
fit_frequency = _ec.fit_frequency


def fit_damped(t, a):
    """a(t) = exp(-g t) (B cos(w t) + C sin(w t)): w, g and the relative residual.  Starts from
    elastic_cost's undamped fit and refines g and w alternately by golden-section search; for a
    method without numerical dissipation it returns that fit (g ~ 0)."""
    w0, r0 = fit_frequency(t, a)
    t = np.asarray(t) - t[0]
    a = np.asarray(a)
    if not math.isfinite(w0):
        return w0, float("nan"), r0

    def resid(w, g):
        e = np.exp(-g * t)
        M = np.column_stack([e * np.cos(w * t), e * np.sin(w * t)])
        coef, *_ = np.linalg.lstsq(M, a, rcond=None)
        return float(np.sum((M @ coef - a) ** 2))

    def golden(f, lo, hi, it=60):
        q = (math.sqrt(5.0) - 1.0) / 2.0
        for _ in range(it):
            x1, x2 = hi - q * (hi - lo), lo + q * (hi - lo)
            if f(x1) < f(x2):
                hi = x2
            else:
                lo = x1
        return 0.5 * (lo + hi)

    w, g = w0, 0.0
    for _ in range(8):
        g = golden(lambda x: resid(w, x), -0.5 * w0, 0.5 * w0)
        w = golden(lambda x: resid(x, g), 0.95 * w, 1.05 * w)
    r = resid(w, g) / float(np.sum(a ** 2))
    if r >= r0:                      # no better than the undamped fit: keep that one
        return w0, 0.0, r0
    return w, g, r

# ---------------------------------------------------------------------------------------------
# material (SI units), the same as bench/elastic_cost
# ---------------------------------------------------------------------------------------------
RHO = 2650.0
E_IN = 69.0e9
NU_IN = 0.25
K_BULK = E_IN / (3.0 * (1.0 - 2.0 * NU_IN))
G_SHEAR = E_IN / (2.0 * (1.0 + NU_IN))
LAME = E_IN * NU_IN / ((1.0 + NU_IN) * (1.0 - 2.0 * NU_IN))
CP = math.sqrt((LAME + 2.0 * G_SHEAR) / RHO)
CFL = 0.3                       # c_p dt / dx, every method and problem
STRAIN = 1.0e-5                 # peak strain of the waves, strain of the static problem
HORIZON_CELLS = 3.0001          # peri horizon / dx (3 dx, as in the LAMMPS examples)
TLSPH_SUPPORT_CELLS = 3.0       # smd/tlsph kernel support r_i + r_j, / dx
TLSPH_HOURGLASS = 10.0          # value of the LAMMPS smd examples
MATERIAL = "granite_nu25"
TARGET = 0.02                   # error at which the times are compared (the target)
TARGET2 = 0.005                 # a stricter one, for problems that both reach 2 % at once

# problem sizes (m), fixed; the resolution n sets dx = size / n
PROBLEMS = {
    "pwave_periodic": dict(size=0.030, sizes=[10, 15, 20, 30], quick=[10, 14], periods=2.0,
                           title="P-wave, periodic cube (one wavelength)"),
    "pwave_free": dict(size=0.030, sizes=[8, 10, 15, 20, 30], quick=[8, 12], periods=2.0,
                       title="P-wave, free cube, x-motion only (one wavelength)"),
    "static": dict(size=0.012, sizes=[4, 6, 8, 12, 16], quick=[4, 6], ramp=2.0, relax=8.0, damping=4.0, grip=2,
                   title="static E and nu, free 2:1 prism in uniaxial stress"),
}
METHODS = {
    "gpd/bond": dict(kind="gpd", h=1.5),
    "gpd/bond h=1.3dx": dict(kind="gpd", h=1.3),
    "peri/pmb": dict(kind="pmb"),
    "peri/lps": dict(kind="lps"),
    "smd/tlsph": dict(kind="tlsph"),
}
DEFAULT_METHODS = ["gpd/bond", "gpd/bond h=1.3dx", "peri/pmb", "peri/lps", "smd/tlsph"]
GPD = "gpd/bond"                # the method the peers' times are divided by
PERIODIC_OK = ("gpd", "pmb")    # kinds that run a periodic box correctly (bench/README.md)
NO_PERIODIC = {"peri/lps": "FixPeriNeigh::setup computes the weighted volume without minimum image "
                           "(wrong near every periodic boundary)",
               "smd/tlsph": "smd/tlsph finds no partners across periodic boundaries and takes x_j - x_i "
                            "without minimum image"}


def material_file(path):
    path.write_text(
        "# DATE: 2026-12-20 UNITS: si CONTRIBUTOR: bench/pareto\n"
        "# granite density and Young's modulus with nu = 0.25 (the Poisson ratio of 3D PMB)\n"
        "#  name        rho     E       nu    sigma_c  m_b  s    a    sigma_t  G_f\n"
        f"{MATERIAL}  {RHO:g}  {E_IN:g}  {NU_IN:g}  200.0e6  32   1.0  0.5  6.0e6    30.4\n")


# ---------------------------------------------------------------------------------------------
# LAMMPS inputs
# ---------------------------------------------------------------------------------------------
def geometry(problem, n):
    """Lattice cells (nx, ny, nz), dx and the boundary of a problem at resolution n."""
    P = PROBLEMS[problem]
    dx = P["size"] / n
    if problem == "static":
        return (2 * n, n, n), dx, "s s s"
    return (n, n, n), dx, ("p p p" if problem == "pwave_periodic" else "s s s")


def steps_of(problem, n):
    P = PROBLEMS[problem]
    _, dx, _ = geometry(problem, n)
    dt = CFL * dx / CP
    if problem == "pwave_periodic":
        period = P["size"] / CP                       # wavelength = box edge
    elif problem == "pwave_free":
        period = P["size"] / CP                       # second free-free mode: one wavelength
    else:                                             # ramp + hold, in width-transit times
        return ramp_steps(n) + int(math.ceil(P["relax"] * P["size"] / CP / dt))
    return int(math.ceil(P["periods"] * period / dt))


def ramp_steps(n):
    """Steps of the static problem's loading ramp (PROBLEMS['static']['ramp'] transits)."""
    P = PROBLEMS["static"]
    dt = CFL * (P["size"] / n) / CP
    return int(math.ceil(P["ramp"] * P["size"] / CP / dt))


def make_input(problem, method, n, matfile):
    spec = METHODS[method]
    kind = spec["kind"]
    (nx, ny, nz), dx, boundary = geometry(problem, n)
    dt = CFL * dx / CP
    steps = total_steps = steps_of(problem, n)
    L_ = PROBLEMS[problem]["size"]
    if boundary == "p p p":
        lo = (0.0, 0.0, 0.0)
        hi = (nx, ny, nz)
    else:                                  # exactly nx x ny x nz lattice points, at i dx
        lo = (-0.5, -0.5, -0.5)
        hi = (nx - 0.5, ny - 0.5, nz - 0.5)
    style = {"gpd": "atomic", "pmb": "peri", "lps": "peri", "tlsph": "smd"}[kind]
    # peri: rmass is the density and forces are force densities (LAMMPS PERI convention)
    mass = {"gpd": RHO * dx ** 3, "pmb": RHO, "lps": RHO, "tlsph": RHO * dx ** 3}[kind]
    fscale = dx ** 3 if kind in ("pmb", "lps") else 1.0     # force per atom = f x fscale
    horizon = HORIZON_CELLS * dx
    L = [f"# {problem}: {method}, resolution n = {n} ({nx} x {ny} x {nz} particles, dx = {dx:.6g} m), "
         f"{steps} steps of dt = {dt:.6g} s",
         "units           si",
         "dimension       3",
         f"boundary        {boundary}",
         f"atom_style      {style}",
         "atom_modify     map array"]
    if kind == "tlsph":
        L += ["comm_modify     vel yes", "newton          off"]
    L += [f"lattice         sc {dx:.12g}",
          f"region          box block {lo[0]} {hi[0]} {lo[1]} {hi[1]} {lo[2]} {hi[2]}",
          "create_box      1 box",
          "create_atoms    1 box",
          f"neighbor        {0.1 * dx:.12g} bin"]
    if kind == "gpd":
        L += [f"mass            1 {mass:.12g}",
              f"pair_style      gpd/bond {spec['h'] * dx:.12g}",
              f"pair_coeff      * * {matfile} {MATERIAL}"]
    elif kind == "pmb":
        c = 18.0 * K_BULK / (math.pi * horizon ** 4)
        L += ["pair_style      peri/pmb",
              f"pair_coeff      * * {c:.12g} {horizon:.12g} 1.0 0.0    # c horizon s00 alpha",
              f"set             group all density {RHO:g}",
              f"set             group all volume {dx ** 3:.12g}"]
    elif kind == "lps":
        L += ["pair_style      peri/lps",
              f"pair_coeff      * * {K_BULK:.12g} {G_SHEAR:.12g} {horizon:.12g} 1.0 0.0  # K G horizon s00 alpha",
              f"set             group all density {RHO:g}",
              f"set             group all volume {dx ** 3:.12g}"]
    else:
        L += ["group           tlsph type 1",
              f"set             group all volume {dx ** 3:.12g}",
              f"set             group all smd/mass/density {RHO:g}",
              f"set             group all diameter {TLSPH_SUPPORT_CELLS * dx:.12g}     # support = r_i + r_j",
              "pair_style      smd/tlsph",
              f"pair_coeff      1 1 *COMMON {RHO:g} {E_IN:g} {NU_IN:g} 0.0 0.0 {TLSPH_HOURGLASS:g} 1.0 &",
              "                *STRENGTH_LINEAR *EOS_LINEAR *END   # rho E nu Q1 Q2 hg Cp"]
    L += [f"timestep        {dt:.12g}",
          "thermo_style    custom step pe",
          "run             0 post no          # bonds / reference configuration from the lattice"]
    if kind in ("pmb", "lps"):
        # LAMMPS peri: the set-up force call of the first run comes before fix PERI_NEIGH has
        # made the bonds, so s0 is then copied from an s0_new that no bond has set; a second
        # run 0 sets s0 = s00 before anything is stretched (without it peri/lps breaks every
        # stretched bond at the first step; bench/README.md)
        L += ["run             0 post no          # s0 = s00 (peri), see bench/README.md"]
    L += ["compute         dsp all displace/atom"]
    integ = "fix             integ tlsph smd/integrate_tlsph" if kind == "tlsph" else "fix             integ all nve"
    every = max(1, steps // 80)
    vamp = STRAIN * CP          # velocity amplitude of a wave of peak strain STRAIN
    # every deformation is started by velocities, not displace_atoms: smd/tlsph integrates
    # its stress from the rate of deformation and ignores a displacement made between runs
    if problem == "pwave_periodic":
        k = 2.0 * math.pi / L_
        L += [f"variable        vx atom {vamp:.12g}*sin(x*{k:.12g})",
              "velocity        all set v_vx 0 0 units box",
              f"variable        pa atom c_dsp[1]*sin((x-c_dsp[1])*{k:.12g})",
              "compute         proj all reduce sum v_pa",
              integ,
              f"thermo          {every}",
              "thermo_style    custom step time c_proj"]
    elif problem == "pwave_free":
        k = 2.0 * math.pi / L_                        # X + dx/2 runs from 0 to L
        x0 = -0.5 * dx
        L += [f"variable        vx atom {vamp:.12g}*cos((x-({x0:.12g}))*{k:.12g})",
              "velocity        all set v_vx 0 0 units box",
              f"variable        pa atom c_dsp[1]*cos((x-c_dsp[1]-({x0:.12g}))*{k:.12g})",
              "compute         proj all reduce sum v_pa",
              integ,
              "fix             xonly all setforce NULL 0.0 0.0      # x-motion only: zero lateral strain",
              f"thermo          {every}",
              "thermo_style    custom step time c_proj"]
    else:
        P = PROBLEMS["static"]
        g = P["grip"]
        xc = 0.5 * (nx - 1) * dx
        yc = 0.5 * (ny - 1) * dx
        q = 0.25 * n * dx + 1e-6 * dx                 # core: central half in each direction
        qx = 0.25 * nx * dx + 1e-6 * dx
        area = ny * nz * dx * dx                       # reference cross-section
        width = n * dx
        beta = P["damping"] * CP / width               # damping rate (1/s): 4 c_p / width
        ramp = ramp_steps(n)
        rate = STRAIN / (ramp * dt)                    # strain rate of the ramp
        L += [f"region          rlo block INF {(g - 0.5) * dx:.12g} INF INF INF INF units box",
              f"region          rhi block {(nx - g - 0.5) * dx:.12g} INF INF INF INF INF units box",
              "group           glo region rlo",
              "group           ghi region rhi",
              f"region          rcore block {xc - qx:.12g} {xc + qx:.12g} {yc - q:.12g} {yc + q:.12g} "
              f"{yc - q:.12g} {yc + q:.12g} units box",
              "group           core region rcore",
              f"variable        vx atom {rate:.12g}*(x-{xc:.12g})",
              "velocity        all set v_vx 0 0 units box     # affine stretching at the ramp's rate",
              f"variable        X atom x-c_dsp[1]-{xc:.12g}",
              f"variable        Y atom y-c_dsp[2]-{yc:.12g}",
              f"variable        Z atom z-c_dsp[3]-{yc:.12g}",
              "variable        ax atom c_dsp[1]*v_X",
              "variable        ay atom c_dsp[2]*v_Y",
              "variable        az atom c_dsp[3]*v_Z",
              "variable        xx atom v_X*v_X",
              "variable        yy atom v_Y*v_Y",
              "compute         cs core reduce sum v_ax v_ay v_az v_xx v_yy",
              integ,
              f"fix             visc all viscous {beta * mass:.12g}      # damping rate {beta:.6g} 1/s",
              "fix             slo glo setforce 0.0 NULL NULL     # grips: x-velocity imposed, free laterally",
              "fix             shi ghi setforce 0.0 NULL NULL",
              "variable        exx equal c_cs[1]/c_cs[4]",
              "variable        eyy equal c_cs[2]/c_cs[5]",
              "variable        ezz equal c_cs[3]/c_cs[5]",
              f"variable        sig equal (f_slo[1]-f_shi[1])*{fscale:.12g}/2/{area:.12g}",
              "variable        Eapp equal v_sig/(v_exx+1e-30)          # +1e-30: no 0/0 at step 0",
              "variable        nuapp equal -(v_eyy+v_ezz)/(2*(v_exx+1e-30))",
              f"thermo          {ramp}",
              "thermo_style    custom step time v_exx v_eyy v_ezz v_sig v_Eapp v_nuapp",
              f"run             {ramp}                # ramp: grips pulled apart to strain {STRAIN:g}",
              "velocity        glo set 0.0 NULL NULL units box",
              "velocity        ghi set 0.0 NULL NULL units box",
              f"thermo          {max(1, (steps - ramp) // 8)}"]
        steps = steps - ramp                           # the hold (relaxation) run below
    L += ["thermo_modify   format float %.14g",
          f"run             {steps}"]
    if kind == "tlsph":   # neighbours per particle, after the timed run
        L += ["compute         nn all smd/tlsph/num/neighs",
              "compute         nnave all reduce ave c_nn",
              "thermo_style    custom step c_nnave",
              "run             0 post no"]
    return "\n".join(L) + "\n", total_steps, dt


# ---------------------------------------------------------------------------------------------
# running and parsing
# ---------------------------------------------------------------------------------------------
def lmp_command(ranks):
    bindir = ROOT / ".venv" / "bin"
    if not (bindir / "lmp").exists():
        bindir = Path(sys.executable).parent
    if ranks == 1:
        return [str(bindir / "lmp")]
    return [str(bindir / "mpirun"), "-np", str(ranks), str(bindir / "lmp")]


def parse_log(text):
    out = {}
    timed = benchlib.timed_runs(text)
    lt, procs, steps, natoms = timed[-1]
    # the static problem has two timed runs (ramp, hold): cost = their sum
    out.update(loop=sum(float(l[0]) for l in timed), procs=int(procs),
               steps=sum(int(l[2]) for l in timed), natoms=int(natoms), timed_runs=len(timed))
    idx = text.rfind(f"Loop time of {lt}")
    pairs = re.findall(r"^Pair\s*\|\s*([0-9.eE+-]+)\s*\|\s*([0-9.eE+-]+)\s*\|", text, re.M)
    out["pair"] = sum(float(p[1]) for p in pairs) if pairs else None
    mems = [m for m, at in benchlib.memory_reports(text) if at < idx]
    if mems:
        out["mem_avg_mb"] = mems[-1][1]
    m = re.search(r"created \d+ virtual bonds \(([0-9.]+) per particle", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    m = re.search(r"bonds/atom = ([0-9.]+)", text)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    tail = text[idx:]
    m = re.search(r"Step\s+c_nnave\s*\n\s*\d+\s+([0-9.eE+-]+)", tail)
    if m:
        out["bonds_per_particle"] = float(m.group(1))
    # thermo rows of the timed run
    head = text[:idx]
    start = head.rfind("Step")
    cols = head[start:].splitlines()[0].split()
    rows = []
    for line in head[start:].splitlines()[1:]:
        parts = line.split()
        if len(parts) == len(cols):
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                pass
    out["columns"], out["series"] = cols, rows
    return out


def evaluate(problem, n, dt, res):
    """Error of a finished run: wave speed or static E, nu."""
    arr = np.array(res["series"])
    L_ = PROBLEMS[problem]["size"]
    if problem.startswith("pwave"):
        w_num, gam, rel = fit_damped(arr[:, 1], arr[:, 2])
        w_space = 2.0 / dt * math.sin(0.5 * w_num * dt)   # undo the velocity-Verlet shift
        k = 2.0 * math.pi / L_                            # one wavelength across the cube
        c = w_space / k
        return dict(error=c / CP - 1.0, c=c, error_uncorrected=w_num / k / CP - 1.0, fit_rel_residual=rel,
                    damping_ratio=gam / w_num, abs_error=abs(c / CP - 1.0))
    cols = res["columns"]
    iE, inu = cols.index("v_Eapp"), cols.index("v_nuapp")
    Ea, nua = arr[-1, iE], arr[-1, inu]
    eE, enu = Ea / E_IN - 1.0, nua / NU_IN - 1.0
    # convergence of the relaxation: change over the last eighth of the run
    dE = abs(arr[-1, iE] / arr[-2, iE] - 1.0) if len(arr) > 1 else float("nan")
    dnu = abs(arr[-1, inu] / arr[-2, inu] - 1.0) if len(arr) > 1 else float("nan")
    return dict(E=Ea, nu=nua, error_E=eE, error_nu=enu, abs_error=max(abs(eE), abs(enu)),
                relax_change_E=dE, relax_change_nu=dnu)


def run_case(case, matfile, say):
    d = WORK / case["id"]
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    text, steps, dt = make_input(case["problem"], case["method"], case["n"], matfile)
    (d / "in.lmp").write_text(text)
    cmd = lmp_command(case["ranks"]) + ["-in", "in.lmp", "-log", "log.lammps", "-screen", "none"]
    env = dict(os.environ, OMP_NUM_THREADS=str(case["threads"]))
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True, timeout=7200)
    res = dict(case, steps=steps, dt=dt, wall_process=time.time() - t0)
    logtext = (d / "log.lammps").read_text() if (d / "log.lammps").exists() else ""
    if proc.returncode != 0 or "ERROR" in logtext:
        err = [l for l in (logtext + proc.stdout + proc.stderr).splitlines() if "ERROR" in l]
        res["failed"] = err[0] if err else f"exit code {proc.returncode}"
        say(f"  FAILED {case['id']}: {res['failed']}")
        return res
    res.update(parse_log(logtext))
    cores = case["ranks"] * case["threads"]
    res["core_s"] = res["loop"] * cores
    res["core_s_process"] = res["wall_process"] * cores
    try:
        res["result"] = evaluate(case["problem"], case["n"], dt, res)
    except Exception as exc:
        res["failed"] = f"evaluation failed: {exc}"
        say(f"  FAILED {case['id']}: {res['failed']}")
        return res
    res["ns_per_particle_step"] = res["loop"] * cores / (res["natoms"] * res["steps"]) * 1e9   # core-ns
    del res["series"]
    r = res["result"]
    extra = (f"c/c_p-1 {r['error']:+.4%}  fit resid {r['fit_rel_residual']:.1e}" if "c" in r else
             f"E {r['error_E']:+.3%}  nu {r['error_nu']:+.3%}  (last change {r['relax_change_E']:.1e}/"
             f"{r['relax_change_nu']:.1e})")
    say(f"  {case['id']:<40s} {res['natoms']:6d} atoms {steps:5d} steps  loop {res['loop']:7.2f} s  {extra}")
    return res


# ---------------------------------------------------------------------------------------------
# plan, time to reach the target, report
# ---------------------------------------------------------------------------------------------
def applicable(problem, method):
    return problem != "pwave_periodic" or METHODS[method]["kind"] in PERIODIC_OK


def plan(args):
    cases = []
    for problem in args.problems:
        sizes = PROBLEMS[problem]["quick" if args.quick else "sizes"]
        if args.sizes:
            sizes = args.sizes
        methods = [m for m in args.methods if applicable(problem, m)]
        for i, n in enumerate(sizes):
            order = methods if i % 2 == 0 else list(reversed(methods))   # alternate the order
            for m in order:
                cid = f"{problem}_n{n}_np{args.ranks}_{m.replace('/', '-').replace('=', '').replace('.', 'p')}"
                cases.append(dict(id=cid, problem=problem, method=m, n=n, ranks=args.ranks, threads=args.threads))
    return cases


def time_to_target(points, target=TARGET):
    """points: [(core_s, abs_error)] of one method, any order.  Core-seconds from which on the
    error stays at or below `target` at every costlier resolution run, interpolated in log-log
    between the last resolution above it and the first below (an error that dips below the
    target and rises again does not count until it stays below).  Returns a dict with kind
    'reached' / 'coarsest' (below at every resolution: the cheapest one's time, an upper
    bound) / 'not reached' (the finest is above: the smallest error)."""
    pts = sorted((t, e) for t, e in points if t > 0 and e is not None and math.isfinite(e))
    if not pts:
        return dict(kind="no data")
    if pts[-1][1] > target:
        best = min(pts, key=lambda p: p[1])
        return dict(kind="not reached", min_error=best[1], at_core_s=best[0])
    i = len(pts) - 1
    while i > 0 and pts[i - 1][1] <= target:
        i -= 1
    if i == 0:
        return dict(kind="coarsest", core_s=pts[0][0], error=pts[0][1])
    (t1, e1), (t2, e2) = pts[i - 1], pts[i]
    if e2 <= 0:
        return dict(kind="reached", core_s=t2, error=e2)
    f = (math.log(target) - math.log(e1)) / (math.log(e2) - math.log(e1))
    return dict(kind="reached", core_s=math.exp(math.log(t1) + f * (math.log(t2) - math.log(t1))),
                between=[t1, t2])


def aggregate(results, args):
    ok = [r for r in results if "failed" not in r]
    series = {}
    for r in ok:
        s = series.setdefault(f"{r['problem']}/{r['method']}", dict(problem=r["problem"], method=r["method"],
                                                                   points=[]))
        s["points"].append(dict(n=r["n"], natoms=r["natoms"], steps=r["steps"], core_s=r["core_s"],
                                core_s_process=r["core_s_process"],
                                ns_per_particle_step=r["ns_per_particle_step"],
                                bonds_per_particle=r.get("bonds_per_particle"), **r["result"]))
    for s in series.values():
        s["points"].sort(key=lambda p: p["n"])
        s["to_target"] = time_to_target([(p["core_s"], p["abs_error"]) for p in s["points"]])
        s["to_target2"] = time_to_target([(p["core_s"], p["abs_error"]) for p in s["points"]], TARGET2)
        s["to_target_process"] = time_to_target([(p["core_s_process"], p["abs_error"]) for p in s["points"]])
        if s["problem"] == "static":
            s["to_target_E"] = time_to_target([(p["core_s"], abs(p["error_E"])) for p in s["points"]])
            s["to_target_nu"] = time_to_target([(p["core_s"], abs(p["error_nu"])) for p in s["points"]])
    # ratios of each peer's time to gpd/bond's, per problem
    comparisons = {}
    for key in ("to_target", "to_target2"):
        comp = comparisons[key] = {}
        for problem in PROBLEMS:
            comp[problem] = compare([series[k] for k in series if series[k]["problem"] == problem],
                                    series.get(f"{problem}/{GPD}"), key)
        # the P-wave with each method on its own box: periodic where it runs correctly, else free
        mixed = []
        for m in METHODS:
            s = series.get(f"pwave_periodic/{m}") or series.get(f"pwave_free/{m}")
            if s:
                mixed.append(s)
        comp["pwave_mixed"] = compare(mixed, series.get(f"pwave_periodic/{GPD}") or series.get(f"pwave_free/{GPD}"),
                                      key)
    return series, comparisons


def compare(sers, ref, key="to_target"):
    """Peer time / gpd/bond time at one target (key: 'to_target' 2 %, 'to_target2' 0.5 %)."""
    out = {}
    if not ref:
        return out
    tg = ref[key]
    for s in sers:
        if METHODS[s["method"]]["kind"] == "gpd":
            continue
        tp = s[key]
        ent = dict(method=s["method"], problem=s["problem"], peer=tp, gpd=tg)
        if tp["kind"] in ("reached", "coarsest") and tg["kind"] in ("reached", "coarsest"):
            r = ent["ratio"] = tp["core_s"] / tg["core_s"]
            # a 'coarsest' time is an upper bound (already below the target at the cheapest
            # resolution): gpd/bond's makes the ratio a lower bound, the peer's an upper bound
            ent["bound"] = {("reached", "reached"): "=", ("reached", "coarsest"): ">=",
                            ("coarsest", "reached"): "<=", ("coarsest", "coarsest"): "?"}[(tp["kind"], tg["kind"])]
            ent["meets_10x"] = {"=": r >= 10.0, ">=": True if r >= 10.0 else None,
                                "<=": False if r < 10.0 else None, "?": None}[ent["bound"]]
        out[s["method"]] = ent
    return out


def fmt_target(t, target=TARGET):
    if t["kind"] == "reached":
        return f"{t['core_s']:.3g} core-s"
    if t["kind"] == "coarsest":
        return (f"<= {t['core_s']:.3g} core-s (below {100 * target:g} % at the coarsest resolution: "
                f"{100 * t['error']:.2f} %)")
    if t["kind"] == "not reached":
        return f"not reached (smallest error {100 * t['min_error']:.2f} % at {t['at_core_s']:.3g} core-s)"
    return "no data"


def machine_info():
    return benchlib.machine_info()


def write_markdown(path, meta, series, comparisons, results):
    mi = meta["machine"]
    L = ["# Pareto benchmark: run time against error, gpd/bond and LAMMPS peers\n",
         f"Run {mi['date']} on {mi.get('cpu', '?')} ({mi['nproc']} cores, shared; load average at start "
         f"{' '.join(mi.get('loadavg_start', []))}, at end {' '.join(mi.get('loadavg_end', []))}), "
         f"{meta['lammps']}, repo {mi.get('git_commit', '?')}{' (src/ modified)' if mi.get('git_dirty_src') else ''}, "
         f"{meta['ranks']} MPI rank(s), OMP_NUM_THREADS={meta['args'].get('threads', 1)}; total {meta['total_minutes']:.1f} min"
         + (f" (the runs of {', '.join(meta['merged']['kept_problems'])} are kept from the run of "
            f"{meta['merged']['kept_from']}, {meta['merged']['kept_total_minutes']:.1f} min)" if meta.get("merged") else "")
         + ".\n",
         f"Granite rho = {RHO:g}, E = {E_IN / 1e9:g} GPa, nu = {NU_IN} (c_p = {CP:.1f} m/s); c_p dt/dx = {CFL} "
         f"for every method; core-s = LAMMPS 'Loop time' of the timed runs x ranks x threads (bond creation not included; "
         "'process core-s' = the whole lmp process x ranks).  Error: |c/c_p - 1| for the waves, "
         "max(|E/E_in - 1|, |nu/nu_in - 1|) for the static problem.\n"]
    for problem, P in PROBLEMS.items():
        sers = [s for s in series.values() if s["problem"] == problem]
        if not sers:
            continue
        L.append(f"\n## {P['title']} ({problem})\n")
        if problem == "static":
            L.append("| method | n | particles | steps | bonds/particle | core-s | process core-s | core-ns/particle-step "
                     "| E/E_in - 1 | nu/nu_in - 1 | error | relaxation change E / nu (last 1/8) |")
            L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        else:
            L.append("| method | n | particles | steps | bonds/particle | core-s | process core-s | core-ns/particle-step "
                     "| c/c_p - 1 | damping ratio | fit residual |")
            L.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for s in sers:
            for p in s["points"]:
                row = (f"| {s['method']} | {p['n']} | {p['natoms']} | {p['steps']} | "
                       f"{p['bonds_per_particle'] or 0:.1f} | {p['core_s']:.3g} | {p['core_s_process']:.3g} "
                       f"| {p['ns_per_particle_step']:.0f} ")
                if problem == "static":
                    row += (f"| {100 * p['error_E']:+.2f} % | {100 * p['error_nu']:+.2f} % | {100 * p['abs_error']:.2f} % "
                            f"| {p['relax_change_E']:.1e} / {p['relax_change_nu']:.1e} |")
                else:
                    row += f"| {100 * p['error']:+.2f} % | {p['damping_ratio']:.1e} | {p['fit_rel_residual']:.1e} |"
                L.append(row)
        L.append("")
        L.append(f"Core-seconds to reach {100 * TARGET:g} % (and {100 * TARGET2:g} %) error, log-log "
                 "interpolation between resolutions:\n")
        for s in sers:
            line = (f"* {s['method']}: {fmt_target(s['to_target'])}; {100 * TARGET2:g} %: "
                    f"{fmt_target(s['to_target2'], TARGET2)}")
            if problem == "static":
                line += (f"; {100 * TARGET:g} % in E alone: {fmt_target(s['to_target_E'])}, in nu alone: "
                         f"{fmt_target(s['to_target_nu'])}")
            L.append(line)
    names = dict(PROBLEMS, pwave_mixed=dict(title="P-wave, each method on its own box (periodic: gpd/bond, "
                                                    "peri/pmb; free: peri/lps, smd/tlsph)"))
    for key, target, head in (("to_target", TARGET, "target of the issue: >= 10 for every peer that reaches it"),
                              ("to_target2", TARGET2, "for information")):
        L.append(f"\n## Time to {100 * target:g} % error: peer / gpd/bond ({head})\n")
        L.append("| problem | peer | peer's time | gpd/bond's time | ratio | >= 10x |")
        L.append("|---|---|---|---|---|---|")
        for problem, comp in comparisons.get(key, {}).items():
            for m, ent in comp.items():
                ratio = ({"=": "{:.3g}", ">=": ">= {:.3g}", "<=": "<= {:.3g}",
                          "?": "{:.3g} (both times upper bounds)"}[ent["bound"]].format(ent["ratio"])
                         if "ratio" in ent else "n/a")
                meets = ({True: "yes", False: "no", None: "undecided"}[ent.get("meets_10x")] if "ratio" in ent
                         else ("n/a (peer does not reach it)" if ent["peer"]["kind"] == "not reached"
                               else "n/a (gpd/bond does not reach it)"))
                L.append(f"| {names[problem]['title']} | {m} | {fmt_target(ent['peer'], target)} "
                         f"| {fmt_target(ent['gpd'], target)} | {ratio} | {meets} |")
    failed = [r for r in results if "failed" in r]
    P = meta.get("problems", PROBLEMS)
    L.append("\n## Notes\n")
    for r in failed:
        L.append(f"* FAILED {r['id']}: {r['failed']}")
    L += [
        "* **Resolutions and cost.**  Each problem is a body of fixed size (periodic cube "
        f"{1e3 * P['pwave_periodic']['size']:g} mm, free cube {1e3 * P['pwave_free']['size']:g} mm, prism "
        f"{2e3 * P['static']['size']:g} x {1e3 * P['static']['size']:g} x {1e3 * P['static']['size']:g} mm) "
        "at resolutions n (dx = size / n, n in the tables); every run of a problem simulates the same physical "
        f"time with the same c_p dt / dx = {CFL}, so its loop time is the cost of that answer at that "
        "resolution.  A method with a larger stable step could run fewer steps; none is given one here.  "
        "core-s excludes the bond creation (run 0) and LAMMPS start-up; 'process core-s' includes them.",
        "* **Loading by velocities.**  Every deformation starts from velocities, not from displace_atoms: "
        "smd/tlsph integrates its stress from the rate of deformation and ignores a displacement made between "
        "runs (checked: fmax ~ 1e-10 after a 1e-5 stretch by displace_atoms).  The waves start at "
        "u = 0 with v = strain x c_p x (mode shape), so a(t) ~ sin(omega t).",
        "* **pwave_periodic** is bench/elastic_cost's measurement (one wavelength across the box, 2 periods): only "
        "gpd/bond and peri/pmb, because " + "; ".join(f"{m}: {why}" for m, why in NO_PERIODIC.items())
        + " (bench/README.md).",
        "* **pwave_free**: `fix setforce NULL 0 0` on every particle keeps the motion along x, so the continuum "
        "solution is uniaxial strain with free ends, u_x = A cos(2 pi X/L) sin(2 pi c_p t/L) (the free-free "
        "mode of one wavelength across the cube: the same wave and particles per wavelength as "
        "pwave_periodic at the same n), X from the free face half a cell beyond the outer particles "
        "(2 periods).  The lateral and end faces have no "
        "particles beyond them, so surface effects (peridynamic softening, kernel truncation) are part of "
        "the error.  The fit is a damped cosine exp(-g t)(B cos + C sin) (elastic_cost's undamped fit when "
        "that is as good); the damping ratio g / omega and the relative residual are in results.json / the "
        "table (smd/tlsph loses amplitude; peri's residual comes from modes mixed in by the surfaces).",
        "* **static**: a 2n x n x n prism is stretched along x by an affine velocity field whose grips "
        f"({P['static']['grip']} end layers each side) keep their x-velocity (fix setforce 0 NULL NULL: "
        "frictionless, free laterally) for "
        f"{P['static']['ramp']:g} width-transit times (ramp to strain {STRAIN:g}); the grips then stop "
        f"and the prism relaxes for {P['static']['relax']:g} transits under viscous damping (rate "
        f"{P['static']['damping']:g} c_p / width; peri's rmass is the density).  The continuum solution is "
        "homogeneous uniaxial stress.  sigma = mean grip force (setforce's sum, x particle volume for the "
        "peri force densities) / reference cross-section; strains = least-squares slopes of the "
        "displacements of the core (central half of the prism in each direction); E = sigma / e_xx, "
        "nu = -(e_yy + e_zz) / (2 e_xx).  'relaxation change' = change of E / nu over the last eighth of the "
        "hold.  nu comes only from the relaxation (the ramp's velocity field has no lateral part).",
        "* **Time to an error.**  The cost from which on |error| stays at or below the target at every "
        "costlier resolution run, log-log interpolated between the last resolution above and the first below.  A time marked <= is an upper bound (already below the "
        "target at the coarsest resolution run); a ratio marked >= / <= is a bound, 'undecided' when the bound "
        "does not settle >= 10.  The target is compared on one problem for all methods (pwave_free, static) "
        "and, for the P-wave, also with each method on its own box ('each method on its own box' rows; "
        "different problems, so a weaker comparison).  gpd/bond means h = 1.5 dx; gpd/bond h=1.3dx is "
        "shown, not compared.",
        "* **LAMMPS peri s0**: the first run's set-up force call comes before fix PERI_NEIGH has made the "
        "bonds, so every s0 is then copied from an s0_new no bond has set; peri/lps then breaks every "
        "stretched bond at the first step of the next run (pe 3613 -> 0 in a stretched block).  A second "
        "`run 0` before any deformation sets s0 = s00 (here for peri/pmb and peri/lps).",
        "* peri/pmb uses the continuum micromodulus c = 18 K / (pi delta^4); peri/lps K, G; both horizon "
        f"{HORIZON_CELLS:g} dx, s00 = 1, alpha = 0 (nothing breaks); smd/tlsph *STRENGTH_LINEAR *EOS_LINEAR, "
        f"support {TLSPH_SUPPORT_CELLS:g} dx, hourglass {TLSPH_HOURGLASS:g}; gpd/bond h = 1.5 dx (reach 3 dx).",
        "* The machine is shared: times scatter by up to tens of percent between runs (bench/README.md); "
        "the errors are deterministic.",
    ]
    path.write_text("\n".join(L) + "\n")


def make_plot(path, series):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"gpd/bond": "C0", "gpd/bond h=1.3dx": "C2", "peri/pmb": "C3", "peri/lps": "C1", "smd/tlsph": "C4"}
    probs = [p for p in PROBLEMS if any(s["problem"] == p for s in series.values())]
    fig, axes = plt.subplots(1, max(1, len(probs)), figsize=(5.2 * max(1, len(probs)), 4.6), squeeze=False)
    for ax, problem in zip(axes[0], probs):
        for s in series.values():
            if s["problem"] != problem:
                continue
            t = [p["core_s"] for p in s["points"]]
            e = [100 * max(p["abs_error"], 1e-6) for p in s["points"]]
            ax.loglog(t, e, "o-", color=colors.get(s["method"]), label=s["method"])
            pos = [(tt, ee) for p, tt, ee in zip(s["points"], t, e)
                   if (p.get("error", 0) if problem != "static" else
                       (p["error_E"] if abs(p["error_E"]) >= abs(p["error_nu"]) else p["error_nu"])) > 0]
            if pos:     # open markers: positive error (too fast / too stiff)
                ax.plot(*zip(*pos), "o", color=colors.get(s["method"]), mfc="white")
            for p, tt, ee in zip(s["points"], t, e):
                ax.annotate(str(p["n"]), (tt, ee), textcoords="offset points", xytext=(3, 3), fontsize=7)
            tg = s["to_target"]
            if tg["kind"] == "reached":
                ax.plot([tg["core_s"]], [100 * TARGET], "x", color=colors.get(s["method"]), ms=9)
        ax.axhline(100 * TARGET, color="k", lw=0.8, ls="--")
        ax.set_xlabel("core-seconds (loop time x ranks x threads)")
        ax.set_ylabel("error (%)" + (": max(|dE/E|, |dnu/nu|)" if problem == "static" else ": |c/c_p - 1|"))
        ax.set_title(PROBLEMS[problem]["title"], fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"run time against error (labels: resolution n; open markers: error > 0; x: time to "
                 f"{100 * TARGET:g} %)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--problems", nargs="+", default=list(PROBLEMS), choices=list(PROBLEMS))
    ap.add_argument("--methods", nargs="+", default=DEFAULT_METHODS, choices=list(METHODS),
                    help=f"methods (default {' '.join(DEFAULT_METHODS)}; 'gpd/bond' is always kept)")
    ap.add_argument("--sizes", type=int, nargs="+", help="resolutions n for every problem (default per problem: "
                    + "; ".join(f"{p} {' '.join(map(str, P['sizes']))}" for p, P in PROBLEMS.items()) + ")")
    ap.add_argument("--ranks", type=int, default=1, help="MPI ranks per run (default 1; mpirun of the .venv)")
    ap.add_argument("--threads", type=int, default=1,
                    help="OMP_NUM_THREADS per rank (default 1); core-s = loop time x ranks x threads")
    ap.add_argument("--quick", action="store_true", help="smoke test: two coarse resolutions per problem, "
                    "< 2 min, output in work/")
    ap.add_argument("--keep-work", action="store_true", help="do not clear work/ first")
    ap.add_argument("--merge", action="store_true",
                    help="keep the runs of the other problems from results.json (redo some problems only)")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite results.md and pareto.png from results.json, run nothing")
    args = ap.parse_args()
    if args.report_only:
        data = json.loads((HERE / "results.json").read_text())
        data["series"], data["comparisons"] = aggregate(data["runs"], args)     # current definitions
        (HERE / "results.json").write_text(json.dumps(data, indent=1) + "\n")
        write_markdown(HERE / "results.md", data["meta"], data["series"], data["comparisons"], data["runs"])
        make_plot(HERE / "pareto.png", data["series"])
        print((HERE / "results.md").read_text())
        return 0
    if GPD not in args.methods:
        args.methods = [GPD] + args.methods
    outdir = WORK if args.quick else HERE
    if args.merge:
        args.keep_work = True
    if not args.keep_work and WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True, exist_ok=True)
    matfile = WORK / f"{MATERIAL}.gpd"
    material_file(matfile)
    cases = plan(args)
    meta = dict(machine=machine_info(), ranks=args.ranks, cfl=CFL, rho=RHO, E=E_IN, nu=NU_IN, c_p=CP,
                strain=STRAIN, target=TARGET, problems=PROBLEMS, args=vars(args))
    print(f"[pareto] {len(cases)} runs; work dir {WORK}", flush=True)
    t_start = time.time()
    results = []
    for i, case in enumerate(cases, 1):
        print(f"[pareto] {i}/{len(cases)} {case['id']}", flush=True)
        results.append(run_case(case, matfile, lambda s: print(s, flush=True)))
    benchlib.close_runs(meta, results, WORK, t_start)
    if args.merge and (outdir / "results.json").exists():
        old = json.loads((outdir / "results.json").read_text())
        kept = [r for r in old["runs"] if r["problem"] not in args.problems]
        meta["merged"] = dict(kept_problems=sorted({r["problem"] for r in kept}),
                              kept_from=old["meta"]["machine"]["date"],
                              kept_total_minutes=old["meta"].get("total_minutes"))
        results = kept + results
    series, comparisons = aggregate(results, args)
    out = dict(meta=meta, series=series, comparisons=comparisons, runs=results)
    return benchlib.publish(outdir, out, lambda md: write_markdown(md, meta, series, comparisons, results),
                            lambda: make_plot(outdir / "pareto.png", series), "pareto")


if __name__ == "__main__":
    sys.exit(main())
