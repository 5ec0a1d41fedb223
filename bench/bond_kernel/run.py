#!/usr/bin/env python3
"""The bond kernel of pair_style gpd/bond: cost against peri/pmb, threads, vector width, and
achieved memory bandwidth against the machine's (issue 12).

One command (from the repository root):

    .venv/bin/python bench/bond_kernel/run.py            # full run, about 8 min on 2 cores
    .venv/bin/python bench/bond_kernel/run.py --quick    # smoke test, < 1 min

Scenes: the free and the periodic blocks of bench/elastic_cost (n^3 particles, sc lattice
dx = 1 mm, granite with nu = 0.25, small standing P-wave, gpd/bond h = 1.5 dx, peri/pmb with
horizon 3 dx), n = 10 (the bond rows fit in the last-level cache), 20 and 30 (they do not).
For each size, in one repetition and back to back: peri/pmb, gpd/bond with the portable loops
(``simd no``) and with the wide ones (AVX2 where the CPU has it), gpd/bond on 2 OpenMP threads;
medians over the repetitions of the ratios to peri/pmb (same repetition) and of the
thread speed-up.

Bandwidth: a STREAM-like read and triad loop (compiled here with the system C++ compiler,
-O2, one thread and two threads) gives the machine's memory bandwidth; the bond loops stream
4 + 8 bytes per bond in passes 1 and 3 (partner index and w_ij) and 4 + 4 in pass 2 (partner
index and k_ij / t, a float since 25 Dec); g_ij = w_ij X_ij and X_ij come from the gathered
reference positions: 32 bytes per bond and step; doc/architecture.rst), so bytes / Pair time is their achieved
bandwidth.

Writes results.json and results.md next to this script; inputs and logs go to work/.
"""

import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WORK = HERE / "work"
sys.path.insert(0, str(ROOT / "bench" / "elastic_cost"))
import run as ec  # noqa: E402  (the scenes and the log parser of bench/elastic_cost)

BYTES_PER_BOND_STEP_3D = (4 + 8) + (4 + 4) + (4 + 8)    # passes 1, 2 (k_ij / t a float), 3

STREAM_SRC = r"""
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <thread>
int main(int argc, char **argv) {
  const int nt = argc > 1 ? atoi(argv[1]) : 1;
  const size_t n = size_t(1) << 25;    // 256 MB per array
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
  double best_read = 1e30, best_triad = 1e30, sink = 0.0;
  for (int r = 0; r < 5; r++) {
    std::vector<double> part(nt, 0.0);
    auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> th;
    for (int t = 0; t < nt; t++) th.emplace_back([&, t] {
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      for (size_t i = t * (n / nt); i < (t + 1) * (n / nt); i += 4) { s0 += a[i]; s1 += a[i+1]; s2 += a[i+2]; s3 += a[i+3]; }
      part[t] = s0 + s1 + s2 + s3; });
    for (auto &x : th) x.join();
    auto t1 = std::chrono::steady_clock::now();
    th.clear();
    for (int t = 0; t < nt; t++) th.emplace_back([&, t] {
      for (size_t i = t * (n / nt); i < (t + 1) * (n / nt); i++) c[i] = a[i] + 3.0 * b[i]; });
    for (auto &x : th) x.join();
    auto t2 = std::chrono::steady_clock::now();
    for (double p : part) sink += p;
    best_read = std::min(best_read, std::chrono::duration<double>(t1 - t0).count());
    best_triad = std::min(best_triad, std::chrono::duration<double>(t2 - t1).count());
  }
  std::printf("%.4f %.4f %g\n", n * 8 / best_read / 1e9, n * 24 / best_triad / 1e9, sink + c[7]);
}
"""


def stream(threads):
    exe = WORK / "stream"
    if not exe.exists():
        (WORK / "stream.cpp").write_text(STREAM_SRC)
        subprocess.run(["g++", "-O2", "-std=c++17", "-pthread", str(WORK / "stream.cpp"), "-o", str(exe)], check=True)
    out = subprocess.run([str(exe), str(threads)], capture_output=True, text=True, check=True).stdout.split()
    return {"read_GBs": float(out[0]), "triad_GBs": float(out[1])}


def run_one(tag, text, threads):
    d = WORK / tag
    d.mkdir(parents=True, exist_ok=True)
    (d / "in.lmp").write_text(text)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    t0 = time.time()
    res = subprocess.run(ec.lmp_command(1) + ["-in", "in.lmp", "-log", "log.lammps", "-screen", "none"],
                         cwd=d, env=env, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"{tag} failed:\n{res.stdout[-2000:]}{res.stderr[-2000:]}")
    log = (d / "log.lammps").read_text()
    out = ec.parse_log(log)
    out["wall"] = time.time() - t0
    m = re.search(r"bond loops: (\d+) thread\(s\), (\S+)", log)
    if m:
        out["threads"], out["loops"] = int(m.group(1)), m.group(2)
    out.pop("series", None)
    return out


def variants(n, steps, geometry, matfile):
    base = ec.make_input("gpd/bond h=1.5dx", n, n, steps, geometry, matfile)
    simd_no = base.replace(f"pair_style      gpd/bond {1.5 * ec.DX:.10g}",
                           f"pair_style      gpd/bond {1.5 * ec.DX:.10g} simd no")
    assert simd_no != base
    pmb = ec.make_input("peri/pmb", n, n, steps, geometry, matfile)
    return [("peri/pmb", pmb, 1), ("gpd portable", simd_no, 1), ("gpd wide", base, 1), ("gpd wide 2 threads", base, 2)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 30])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--geometries", nargs="+", default=["free", "periodic"])
    ap.add_argument("--quick", action="store_true", help="n = 10 and 16, 1 repetition, few steps")
    args = ap.parse_args()
    if args.quick:
        args.sizes, args.reps = [10, 16], 1
    WORK.mkdir(exist_ok=True)
    matfile = WORK / "granite_nu25.gpd"
    ec.material_file(matfile)
    started = datetime.datetime.now(datetime.timezone.utc)
    load_before = os.getloadavg()
    results = []
    for geometry in args.geometries:
        for n in args.sizes:
            steps = max(20, int(2.0e7 / n ** 3 / 10)) if not args.quick else 20
            steps = min(steps, 2000)
            for rep in range(args.reps):
                vs = variants(n, steps, geometry, matfile)
                if rep % 2:
                    vs = vs[::-1]
                for name, text, threads in vs:
                    tag = f"{geometry}_n{n}_r{rep}_{name.replace(' ', '_').replace('/', '-')}"
                    r = run_one(tag, text, threads)
                    r.update(method=name, n=n, rep=rep, geometry=geometry)
                    results.append(r)
                    print(f"{geometry:8s} n={n:3d} rep {rep} {name:20s} loop {r['loop']:.3f} s pair {r.get('pair', 0):.3f} s"
                          f" {r.get('loops', '')}", flush=True)
    bw1, bw2 = stream(1), stream(2)
    meta = dict(date=started.strftime("%Y-%m-%d %H:%M UTC"), load_before=load_before, load_after=os.getloadavg(),
                stream_1thread=bw1, stream_2threads=bw2, cpu=ec.machine_info())
    (HERE / ("results_quick.json" if args.quick else "results.json")).write_text(json.dumps(dict(meta=meta, runs=results), indent=1))
    write_report(meta, results, HERE / ("results_quick.md" if args.quick else "results.md"))


def write_report(meta, results, path):
    rows = []
    keys = sorted({(r["geometry"], r["n"]) for r in results}, key=lambda k: (k[0], k[1]))
    for geometry, n in keys:
        sel = [r for r in results if r["geometry"] == geometry and r["n"] == n]
        reps = sorted({r["rep"] for r in sel})
        def by(rep, name):
            return next(r for r in sel if r["rep"] == rep and r["method"] == name)
        ratio = {name: statistics.median(by(rep, name)["loop"] / by(rep, "peri/pmb")["loop"] for rep in reps)
                 for name in ("gpd portable", "gpd wide", "gpd wide 2 threads")}
        speedup = statistics.median(by(rep, "gpd wide")["pair"] / by(rep, "gpd wide 2 threads")["pair"] for rep in reps)
        wide = [by(rep, "gpd wide") for rep in reps]
        natoms, steps = wide[0]["natoms"], wide[0]["steps"]
        bonds = wide[0].get("bonds_per_particle", 0.0) * natoms
        pair_t = statistics.median(w["pair"] for w in wide)
        gbs = BYTES_PER_BOND_STEP_3D * bonds * steps / pair_t / 1e9
        ns_bond = pair_t / (bonds * steps) * 1e9
        pmb_ns = statistics.median(by(rep, "peri/pmb")["loop"] for rep in reps) / (natoms * steps) * 1e9
        mem = {name: by(reps[0], name).get("mem_avg_mb", float("nan")) for name in ("peri/pmb", "gpd wide")}
        rows.append((geometry, n, natoms, wide[0].get("bonds_per_particle", 0.0), pmb_ns,
                     ratio["gpd portable"], ratio["gpd wide"], ratio["gpd wide 2 threads"], speedup, ns_bond, gbs,
                     mem["gpd wide"] / mem["peri/pmb"], wide[0].get("loops", "?"), len(reps)))
    L = [f"Run {meta['date']}; load average before {meta['load_before'][0]:.2f}, after {meta['load_after'][0]:.2f} "
         f"(2 cores); STREAM-like read {meta['stream_1thread']['read_GBs']:.1f} GB/s and triad "
         f"{meta['stream_1thread']['triad_GBs']:.1f} GB/s on one thread, read {meta['stream_2threads']['read_GBs']:.1f} / "
         f"triad {meta['stream_2threads']['triad_GBs']:.1f} GB/s on two.", "",
         "| block | n | particles | bonds/particle | peri/pmb ns/particle-step | gpd portable / pmb | gpd wide / pmb "
         "| gpd wide 2 threads / pmb | 2-thread speed-up (Pair) | gpd ns/bond-step | gpd achieved GB/s | memory gpd / pmb "
         "| wide loops | reps |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.1f} | {r[4]:.0f} | {r[5]:.2f} | {r[6]:.2f} | {r[7]:.2f} | {r[8]:.2f} "
                 f"| {r[9]:.1f} | {r[10]:.1f} | {r[11]:.2f} | {r[12]} | {r[13]} |")
    L += ["", "Ratios are of LAMMPS Loop time in the same repetition (medians); the speed-up is of the Pair "
          "section (the only threaded part); GB/s = 32 bytes x bonds x steps / Pair time (the rows the "
          "bond loops stream; gathered F, A, x and x0 come from the caches); memory = LAMMPS's per-rank "
          "memory report (both styles count their own arrays)."]
    path.write_text("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
