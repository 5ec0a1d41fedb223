"""Where the flagship's damage lies: the fraction of particles with D above a threshold, and
how many of them are near the loading layers, near the free sides, and in each third of the
height (issue 10: damage must localise into cracks; the target counts D > 0.1 at the end).

    python ../damage_regions.py [RUN_DIR] [--threshold 0.1] [--dx 5e-4] [--grip 4] [--near 6] [--history]

Reads frictional_flaw.dump (id x y damage ...) in RUN_DIR (default: the current directory)
and prints one line per snapshot asked for (the last one, and the last one at or before
three quarters of the run).  Positions are those of the first snapshot (the reference
lattice), so the regions do not move with the deformation.  "body": the particles between
the loading layers (`grip` rows at each end, as in in.frictional_flaw); "near a layer":
within `near` spacings of one; "near a side": within 3 spacings of x = 0 or x = width.
"""

import argparse
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "python"))
from lammps_gpd.dump import read_dump  # noqa: E402


def regions(ref, dx, grip, near):
    x, y = ref["x"], ref["y"]
    top = y.max()
    body = (y > (grip - 0.5) * dx) & (y < top - (grip - 0.5) * dx)
    near_layer = body & ((y < (grip + near - 0.5) * dx) | (y > top - (grip + near - 0.5) * dx))
    near_side = body & ((x < 3 * dx) | (x > x.max() - 3 * dx))
    thirds = [body & (y >= k * top / 3) & (y < (k + 1) * top / 3 + (k == 2) * dx) for k in range(3)]
    return body, near_layer, near_side, thirds


def history(run_dir, snaps, threshold):
    """One line per snapshot: step, stress / peak (the nearest row of frictional_flaw.txt at
    or before the snapshot), fraction of all particles with D above the threshold."""
    h = np.loadtxt(run_dir / "frictional_flaw.txt")
    k_peak = int(np.argmax(h[:, 2]))
    peak = h[k_peak, 2]
    print(f"peak {peak / 1e6:.1f} MPa at step {int(h[k_peak, 0])}")
    for step, _, cols in snaps:
        rows = h[h[:, 0] <= step]
        at = f"{rows[-1, 2] / peak:.3f} of the peak (step {int(rows[-1, 0])})" if len(rows) else "-"
        print(f"  step {step}: stress {at}; D > {threshold:g} on {np.mean(cols['damage'] > threshold):.3f} of all")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", nargs="?", default=".")
    ap.add_argument("--threshold", type=float, default=0.1, help="damage threshold (default 0.1)")
    ap.add_argument("--dx", type=float, default=5e-4, help="lattice spacing in m (default 5e-4)")
    ap.add_argument("--grip", type=int, default=4, help="rows in each loading layer (default 4)")
    ap.add_argument("--near", type=int, default=6, help="spacings from a layer that count as near it (default 6)")
    ap.add_argument("--history", action="store_true",
                    help="also list every snapshot: the stress there as a fraction of the peak "
                         "(from frictional_flaw.txt) and the fraction of all particles above the threshold")
    args = ap.parse_args()
    snaps = read_dump(pathlib.Path(args.run_dir) / "frictional_flaw.dump")
    if args.history:
        history(pathlib.Path(args.run_dir), snaps, args.threshold)
    order = lambda cols: np.argsort(cols["id"])    # noqa: E731
    ref = {k: v[order(snaps[0][2])] for k, v in snaps[0][2].items()}
    body, near_layer, near_side, thirds = regions(ref, args.dx, args.grip, args.near)
    picks = sorted({len(snaps) - 1, max(0, (3 * (len(snaps) - 1)) // 4)})
    for s in picks:
        step, _, cols = snaps[s]
        D = cols["damage"][order(cols)]
        hit = (D > args.threshold) & body
        n = max(1, hit.sum())
        print(f"step {step}: D > {args.threshold:g} on {hit.sum()} of {body.sum()} body particles "
              f"({hit.sum() / body.sum():.3f}; {np.sum(D > args.threshold) / len(D):.3f} of all {len(D)}); "
              f"of them near a loading layer {np.sum(hit & near_layer) / n:.2f}, near a free side "
              f"{np.sum(hit & near_side) / n:.2f}; by height third (bottom, middle, top) "
              + ", ".join(f"{np.sum(hit & t) / body.sum():.3f}" for t in thirds) + " of the body")


if __name__ == "__main__":
    main()
