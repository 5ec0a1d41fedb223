"""Golden results of whole LAMMPS runs, in the manner of LAMMPS's unittest/force-styles.

Each case is an input ``unittest/golden/in.<case>`` that runs a few hundred steps of a small
scene (2D and 3D; elastic, brittle and softening damage, flaws, crack-face friction, body
contacts) and writes every per-atom quantity (positions, velocities, forces, stresses, intact
bond counts, fragment flags, damage, contact forces) and the global thermo values (energy,
virial, broken-bond counts, frictional work) at full precision.  The reference of each case
and rank count is ``unittest/golden/<case>.np<N>.json``.

They guard refactoring: a change that is meant to leave the physics alone must reproduce them
(bitwise when the summation order is unchanged).  A change that is meant to change the
physics regenerates them, and says so in its commit message and in doc/validation.rst:

    .venv/bin/python unittest/python/golden.py --write            # all cases, 1 and 2 ranks
    .venv/bin/python unittest/python/golden.py --compare [case]   # report the differences
"""

import argparse
import json
import math
import pathlib
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import gpdtest  # noqa: E402

GOLDEN = HERE.parent / "golden"
CASES = ["elastic_2d", "plane_stress_2d", "elastic_3d", "brittle_2d", "friction_2d",
         "softening_2d", "bodies_2d", "damage_3d", "softening_3d"]
RANKS = (1, 2)
# columns that carry nothing in 2D
SKIP_2D = {"z", "vz", "fz"}


def reference_path(case, nprocs):
    return GOLDEN / f"{case}.np{nprocs}.json"


def run_case(case, nprocs, workdir):
    """Run one case; return {"atoms": {column: [values by atom ID]}, "globals": {name: value}}."""
    workdir = pathlib.Path(workdir)
    res = gpdtest.run_lmp(GOLDEN / f"in.{case}", workdir, nprocs=nprocs,
                          variables={"out": ".", "golden": GOLDEN})
    if res.returncode != 0:
        raise RuntimeError(f"golden case {case} (np {nprocs}) failed:\n{res.stdout[-3000:]}\n{res.stderr[-2000:]}")
    lines = (workdir / "atoms.dump").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[k].split()[2:]
    rows = [[float(w) for w in line.split()] for line in lines[k + 1:]]
    dim = 2 if "_2d" in case else 3
    atoms = {}
    for c, name in enumerate(names):
        if dim == 2 and name in SKIP_2D:
            continue
        atoms[name] = [row[c] for row in rows]
    words = (workdir / "globals.txt").read_text().split()
    glob, key = {}, None
    for w in words:
        try:
            value = float(w)
        except ValueError:
            key, idx = w, 0
            continue
        glob[key if idx == 0 else f"{key}[{idx}]"] = value
        idx += 1
    return {"atoms": atoms, "globals": glob}


def differences(ref, new):
    """Largest difference of each column, relative to the column's largest magnitude."""
    out = {}
    if ref["atoms"].get("id") != new["atoms"].get("id"):
        out["atom ids"] = math.inf
        return out
    for section in ("atoms", "globals"):
        a, b = ref[section], new[section]
        for name in sorted(set(a) | set(b)):
            if name not in a or name not in b:
                out[f"{section}:{name} (missing)"] = math.inf
                continue
            va = a[name] if isinstance(a[name], list) else [a[name]]
            vb = b[name] if isinstance(b[name], list) else [b[name]]
            scale = max([abs(v) for v in va] + [1e-300])
            diff = max(abs(x - y) for x, y in zip(va, vb)) if va else 0.0
            out[f"{section}:{name}"] = diff / scale
    return out


def load_reference(case, nprocs):
    return json.loads(reference_path(case, nprocs).read_text())


def write_reference(case, nprocs, result):
    reference_path(case, nprocs).write_text(json.dumps(result, separators=(",", ":")) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="*", default=CASES)
    ap.add_argument("--write", action="store_true", help="(re)write the references")
    ap.add_argument("--compare", action="store_true", help="compare with the references (default)")
    ap.add_argument("--np", type=int, nargs="*", default=list(RANKS))
    args = ap.parse_args()
    worst = 0.0
    for case in args.cases:
        for n in args.np:
            with tempfile.TemporaryDirectory() as tmp:
                result = run_case(case, n, tmp)
            if args.write:
                write_reference(case, n, result)
                print(f"{case} np {n}: written ({len(result['atoms']['id'])} atoms)")
                continue
            diff = differences(load_reference(case, n), result)
            top = max(diff.values()) if diff else 0.0
            worst = max(worst, top)
            bad = {k: v for k, v in diff.items() if v > 0.0}
            print(f"{case} np {n}: max relative difference {top:.3g}"
                  + (f"  ({', '.join(f'{k} {v:.2g}' for k, v in sorted(bad.items(), key=lambda kv: -kv[1])[:4])})" if bad else " (bitwise)"))
    if not args.write:
        print(f"largest difference over all cases: {worst:.3g}")


if __name__ == "__main__":
    main()
