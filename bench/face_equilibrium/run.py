"""Is a uniform stress along a closed flaw an equilibrium?  (issue 10, "stress next to cracks")

In the continuum a crack parallel to a uniaxial stress changes nothing: the uniform state is
an equilibrium, and the crack faces carry no traction.  Here a plane-strain granite plate
(80 x 80 particles, dx = 1 mm, gpd/bond h = 1.5 dx) is cut by a closed flaw of 40 dx through
its centre at an angle theta to the lattice rows (fix gpd/damage flaw, offset from the rows
as the examples place flaws).  The uniform deformation of a uniaxial stress sigma along the
flaw (strain 1e-4, plane strain) is imposed on every particle and the forces are evaluated
once (`run 0`).  Reported: the largest and the rms force on the particles within 3 dx of the
flaw and more than 4 dx from its tips, in units of sigma dx (the force a face particle's
share of a face would carry), and the largest force on particles 5-12 dx away (the bulk: it
should be round-off).  A non-zero force next to the flaw is the spurious stress that the
truncated supports of a stepped cut produce (doc/decisions.rst, "Stress next to cracks").

    .venv/bin/python bench/face_equilibrium/run.py [--angles 0 10 20 30 45]

Seconds.  Writes results.json and results.md next to this script.
"""

import argparse
import json
import math
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import benchlib  # noqa: E402

N, DX, FLAW = 80, 1e-3, 40
E, NU = 69e9, 0.26          # granite of potentials/rock.gpd (the plane-strain scale of sigma)
STRAIN = 1e-4


def measure(theta):
    from lammps import lammps

    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    c = lmp.command
    for line in ("units si", "dimension 2", "boundary s s p", "atom_style atomic", "atom_modify map array",
                 f"lattice sq {DX}", f"region box block 0 {N} 0 {N} -0.5 0.5", "create_box 1 box",
                 f"region cells block 0 {N - 0.5} 0 {N - 0.5} -0.5 0.5", "create_atoms 1 region cells",
                 f"mass * {2650 * DX * DX}", f"pair_style gpd/bond {1.5 * DX}",
                 f"pair_coeff * * {ROOT / 'potentials' / 'rock.gpd'} granite"):
        c(line)
    centre = np.array([(N - 1) * DX / 2 + 0.25 * DX, (N - 1) * DX / 2 + 0.38 * DX])
    t = np.array([math.cos(math.radians(theta)), math.sin(math.radians(theta))])
    n = np.array([-t[1], t[0]])
    a, b = centre - 0.5 * FLAW * DX * t, centre + 0.5 * FLAW * DX * t
    c(f"fix dmg all gpd/damage flaw {a[0]:.12g} {a[1]:.12g} {b[0]:.12g} {b[1]:.12g}")
    c("timestep 1e-9")
    c("fix nve all nve")
    c("run 0 post no")
    nup = NU / (1 - NU)
    F = np.eye(2) + STRAIN * (np.outer(t, t) - nup * np.outer(n, n))
    x = lmp.numpy.extract_atom("x")
    X0 = x[:, :2].copy()
    x[:, :2] = X0 @ F.T
    c("run 0 post no")
    f = lmp.numpy.extract_atom("f")[:, :2].copy()
    lmp.close()
    sigma = E / (1 - NU * NU) * STRAIN
    scale = sigma * DX
    rel = X0 - centre
    s, d = rel @ t, rel @ n
    along = np.abs(s) < 0.5 * FLAW * DX - 4 * DX
    face = along & (np.abs(d) < 3 * DX)
    bulk = along & (np.abs(d) > 5 * DX) & (np.abs(d) < 12 * DX)
    fn = np.linalg.norm(f, axis=1)
    return dict(theta=theta, face_max=float(fn[face].max() / scale), face_rms=float(np.sqrt((fn[face] ** 2).mean()) / scale),
                bulk_max=float(fn[bulk].max() / scale), face_particles=int(face.sum()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--angles", type=float, nargs="+", default=[0.0, 10.0, 20.0, 30.0, 45.0])
    args = ap.parse_args()
    info = benchlib.machine_info(utc=True)
    rows = [measure(th) for th in args.angles]
    lines = [f"Run {info['date']} (repo {info.get('git_commit', '?')}).", "",
             "| theta (deg) | particles next to the flaw | max abs(f) / (sigma dx) | rms / (sigma dx) | bulk max / (sigma dx) |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['theta']:g} | {r['face_particles']} | {r['face_max']:.3g} | {r['face_rms']:.3g} | {r['bulk_max']:.2g} |")
    text = "\n".join(lines) + "\n"
    print(text)
    (HERE / "results.md").write_text(text)
    (HERE / "results.json").write_text(json.dumps(dict(machine=info, rows=rows), indent=1) + "\n")


if __name__ == "__main__":
    main()
