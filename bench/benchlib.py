"""What the benchmarks of bench/ share: the machine they ran on and the timed runs of a LAMMPS log."""

import datetime
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

LOOP_RE = r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms"
SECTIONS = ("Pair", "Bond", "Neigh", "Comm", "Output", "Modify")


def machine_info(utc=False):
    """CPU, memory, load average and repository state at the start of a benchmark."""
    now = datetime.datetime.now(datetime.timezone.utc) if utc else datetime.datetime.now().astimezone()
    info = dict(date=now.isoformat(timespec="seconds"), host=platform.node(), platform=platform.platform(),
                python=sys.version.split()[0], nproc=os.cpu_count())
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                info["mem_total_gib"] = int(line.split()[1]) / 1024 ** 2
        info["loadavg_start"] = open("/proc/loadavg").read().split()[:3]
    except OSError:
        pass
    try:
        info["git_commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                            capture_output=True, text=True).stdout.strip()
        info["git_dirty_src"] = bool(subprocess.run(["git", "status", "--porcelain", "src"], cwd=ROOT,
                                                    capture_output=True, text=True).stdout.strip())
    except OSError:
        pass
    return info


def timed_runs(text):
    """(loop time, procs, steps, atoms) of every run of the log with steps > 0; an error if none."""
    timed = [l for l in re.findall(LOOP_RE, text) if int(l[2]) > 0]
    if not timed:
        raise RuntimeError("no timed run in the log")
    return timed


def last_timed_run(text, missing=None):
    """The last run with steps > 0: loop, procs, steps, natoms and the average time of each
    timing section (a section the log lacks gets `missing`, or is left out if None), and the
    position of its Loop line in the text."""
    lt, procs, steps, natoms = timed_runs(text)[-1]
    out = dict(loop=float(lt), procs=int(procs), steps=int(steps), natoms=int(natoms))
    idx = text.rfind(f"Loop time of {lt}")
    block = text[idx: idx + 3000]
    for sec in SECTIONS:
        m = re.search(rf"^{sec}\s*\|\s*([0-9.eE+-]+)\s*\|\s*([0-9.eE+-]+)\s*\|", block, re.M)
        if m:
            out[sec.lower()] = float(m.group(2))    # average over ranks
        elif missing is not None:
            out[sec.lower()] = missing
    m = re.search(r"^Other\s*\|\s*\|\s*([0-9.eE+-]+)", block, re.M)
    if m or missing is not None:
        out["other"] = float(m.group(1)) if m else missing
    m = re.search(r"Neighbor list builds = (\d+)", block)
    out["neigh_builds"] = int(m.group(1)) if m else None
    return out, idx


def memory_reports(text):
    """Every 'Per MPI rank memory allocation (min/avg/max)' of the log as (min, avg, max) in MB,
    with their positions (LAMMPS prints 1.069e+04 above 10^4 MB)."""
    num = r"([0-9.]+(?:[eE][+-]?[0-9]+)?)"
    return [((float(m.group(1)), float(m.group(2)), float(m.group(3))), m.start())
            for m in re.finditer(rf"Per MPI rank memory allocation \(min/avg/max\) = {num} \| {num} \| {num} Mbytes",
                                 text)]


def close_runs(meta, results, work, t_start):
    """After the runs: the wall time, the load average at the end and the LAMMPS version (the
    first line of the first completed run's log) into meta."""
    import time
    meta["total_minutes"] = (time.time() - t_start) / 60.0
    try:
        meta["machine"]["loadavg_end"] = open("/proc/loadavg").read().split()[:3]
    except OSError:
        pass
    first = next((Path(work) / r["id"] / "log.lammps" for r in results if "failed" not in r and "skipped" not in r),
                 None)
    meta["lammps"] = first.read_text().splitlines()[0].strip() if first else "LAMMPS ?"


def publish(outdir, out, write_markdown, plot, tag):
    """Write results.json, results.md (write_markdown(path)) and the figures (plot(); a failure
    there is only reported: the numbers matter more than the picture), print the table; the
    exit code is 1 if a run failed."""
    import json
    outdir = Path(outdir)
    (outdir / "results.json").write_text(json.dumps(out, indent=1) + "\n")
    write_markdown(outdir / "results.md")
    try:
        plot()
    except Exception as exc:
        print(f"[{tag}] plot failed: {exc}", flush=True)
    print((outdir / "results.md").read_text())
    failed = [r for r in out["runs"] if "failed" in r]
    if failed:
        print(f"[{tag}] {len(failed)} runs failed", flush=True)
    return 1 if failed else 0
