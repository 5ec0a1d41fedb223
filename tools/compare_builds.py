"""Compare GPD builds on the MPI test scenes (unittest/python/test_mpi.py).

    python tools/compare_builds.py run NAME OUTDIR   # run the scenes with this environment's
                                                     # LAMMPS (GPD_LMP, GPD_MPIRUN, ...), 1 and
                                                     # 2 ranks; dumps into OUTDIR/NAME/
    python tools/compare_builds.py diff OUTDIR REF   # each build in OUTDIR against build REF

The scenes are those of test_mpi.py (2D strip, 3D bar, 2D with viscosity; drift across the
periodic boundary, 300 steps).  The difference is scaled as in that test: positions by the
largest elastic displacement of the reference, velocities by the largest |v - v_drift|.
Run it with the Python of the LAMMPS build being measured (tools/own_lammps.sh does).
"""

import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "unittest" / "python"))

SCENES = {
    "2d": (2, (30, 10), 300, ""),
    "3d": (3, (10, 6, 6), 300, ""),
    "2d_viscosity": (2, (30, 10), 300, "viscosity 1.0 hourglass 2"),
}


def run(name, outdir):
    import gpdtest
    import test_mpi

    base = pathlib.Path(outdir).resolve() / name
    for scene, (dim, n, nsteps, opts) in SCENES.items():
        wd0 = base / scene
        wd0.mkdir(parents=True, exist_ok=True)
        mat = gpdtest.write_material(wd0 / "mat.gpd", rho=test_mpi.RHO, E=test_mpi.E_MOD,
                                     nu=test_mpi.NU)
        data = gpdtest.write_block_data(wd0 / "block.data", dim, n, test_mpi.DX,
                                        (True, False, False))
        text, dt = test_mpi.scene_input(dim, n, nsteps, mat, data, opts)
        (wd0 / "dt").write_text(repr(dt))
        for np_ in (1, 2):
            wd = wd0 / f"np{np_}"
            wd.mkdir(exist_ok=True)
            (wd / "in.x").write_text(text)
            res = gpdtest.run_lmp("in.x", wd, nprocs=np_)
            if res.returncode != 0:
                sys.exit(f"{name} {scene} np {np_} failed:\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}")
        print(f"[compare] {name}: {scene} done")


def diff(outdir, ref):
    out = pathlib.Path(outdir)
    import gpdtest

    builds = sorted(p.name for p in out.iterdir() if p.is_dir() and p.name != ref)
    worst = 0.0
    print(f"[compare] largest relative difference against {ref} (positions / velocities)")
    for scene in SCENES:
        r = out / ref / scene
        dt = float((r / "dt").read_text())
        s1 = gpdtest.read_dump(r / "np1" / "start.dump")
        e1 = gpdtest.read_dump(r / "np1" / "end.dump")
        t = SCENES[scene][2] * dt
        u = e1[:, 1:4] - s1[:, 1:4]
        u[:, 0] -= 100.0 * t
        vel = e1[:, 4:7].copy()
        vel[:, 0] -= 100.0
        su, sv = np.max(np.abs(u)), np.max(np.abs(vel))
        for b in [ref] + builds:
            for np_ in (1, 2):
                if b == ref and np_ == 1:
                    continue
                e = gpdtest.read_dump(out / b / scene / f"np{np_}" / "end.dump")
                assert np.array_equal(e[:, 0], e1[:, 0])
                dxr = np.max(np.abs(e[:, 1:4] - e1[:, 1:4])) / su
                dvr = np.max(np.abs(e[:, 4:7] - e1[:, 4:7])) / sv
                worst = max(worst, dxr, dvr)
                print(f"[compare]   {scene:13s} {b:16s} np {np_}: {dxr:.1e} / {dvr:.1e}")
    print(f"[compare] largest: {worst:.1e} (test_mpi.py tolerance 1e-10)")
    return 0 if worst < 1e-10 else 1


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "diff":
        sys.exit(diff(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
