"""Bonds across periodic boundaries while the atoms cross them (core/bond_loops.h: the bond
loops take X_ij = x0_j - x0_i from the reference positions moved into the frame of the
current positions, by the image flags of local atoms and the periodic shift of the ghosts).

Scene: a block periodic along x (2D) and along x and y (3D), dx = 1 mm, h = 1.5 dx, hourglass
control on (its error e_ij = x_ij - F X_ij uses X_ij at every step), a standing wave of strain
amplitude 1e-5 along x.  Run once at rest and once drifting at 200 m/s (along x, and x and y
in 3D) for 1000 steps, long enough for the block to travel half its length: every atom near a
boundary wraps, its image flags change, and bonds change between local and ghost partners
many times, on 1 and 2 ranks.

Expectation (independent of the code): elasticity is Galilean invariant, so the drifting
block's displacement and velocity relative to the drift equal those of the block at rest,
up to the round-off of the larger coordinates (1e-6 of the wave's scale).  An X_ij taken in
the wrong periodic image is off by a box length and gives forces of order E (the run blows
up or its wave is destroyed).
"""

import math

import numpy as np
import pytest

import gpdtest

E_MOD, NU, RHO, DX = 50e9, 0.25, 2500.0, 1e-3
DRIFT, STEPS = 200.0, 1000


def block_input(mat, dim, drift):
    if dim == 2:
        geometry = f"""dimension 2
boundary p f p
lattice sq {DX!r}
region box block 0 30 -1 9 -0.5 0.5
create_box 1 box
region body block 0 30 -0.1 7.9 -0.5 0.5
create_atoms 1 region body
mass * {RHO * DX ** 2!r}
"""
        velocity = f"{drift!r} 0 0"
    else:
        geometry = f"""dimension 3
boundary p p f
lattice sc {DX!r}
region box block 0 12 0 12 -1 7
create_box 1 box
region body block 0 12 0 12 -0.1 5.9
create_atoms 1 region body
mass * {RHO * DX ** 3!r}
"""
        velocity = f"{drift!r} {0.5 * drift!r} 0"
    cp = math.sqrt(E_MOD * (1 - NU) / (RHO * (1 + NU) * (1 - 2 * NU)))
    dt = gpdtest.stable_dt(1.5 * DX, cp, vmax=1.2 * DRIFT)    # the same step at rest and drifting
    k = 2.0 * math.pi / (30 * DX if dim == 2 else 12 * DX)
    return gpdtest.plugin_header() + f"""units si
atom_style atomic
atom_modify map array
{geometry}reset_atoms id sort yes
pair_style gpd/bond {1.5 * DX!r} hourglass 1.0
pair_coeff * * {mat} testrock
neighbor {0.5 * DX!r} bin
neigh_modify every 1 delay 0 check yes
timestep {dt!r}
fix nve all nve
run 0
variable ux atom {1e-5 / k!r}*sin({k!r}*x)
displace_atoms all move v_ux 0 0 units box
velocity all set {velocity} units box
write_dump all custom start.dump id x y z modify sort id format float %.17g
run {STEPS}
write_dump all custom end.dump id xu yu zu vx vy vz modify sort id format float %.17g
""", dt


@pytest.mark.parametrize("dim", [2, 3])
def test_bonds_across_periodic_boundaries_are_galilean_invariant(tmp_path, testrock, dim):
    mat = testrock(rho=RHO, E=E_MOD, nu=NU)
    results = {}
    for drift in (0.0, DRIFT):
        text, dt = block_input(mat, dim, drift)
        (tmp_path / f"v{int(drift)}").mkdir()
        runs = gpdtest.run_on_ranks(tmp_path / f"v{int(drift)}", text)
        for nprocs, (wd, _, log) in runs.items():
            start, end = gpdtest.read_dump(wd / "start.dump"), gpdtest.read_dump(wd / "end.dump")
            shift = np.array([1.0, 0.0 if dim == 2 else 0.5, 0.0]) * drift
            u = end[:, 1:4] - start[:, 1:4] - shift * STEPS * dt
            vel = end[:, 4:7] - shift
            results[drift, nprocs] = (u, vel, log)
    travel = DRIFT * STEPS * dt
    assert travel > 0.4 * (30 if dim == 2 else 12) * DX    # every atom near a boundary wrapped
    u0, v0, _ = results[0.0, 1]
    scale_u, scale_v = np.max(np.abs(u0)), np.max(np.abs(v0))
    assert scale_u > 1e-8 and scale_v > 1e-4                # the wave moved
    for nprocs in (1, 2):
        u, vel, log = results[DRIFT, nprocs]
        du = np.max(np.abs(u - u0)) / scale_u
        dv = np.max(np.abs(vel - v0)) / scale_v
        print(f"{dim}D, {nprocs} rank(s), drift {travel / DX:.1f} dx: displacement {du:.1e}, velocity {dv:.1e} "
              "of the wave's scale off the block at rest")
        assert du < 1e-6 and dv < 1e-6
