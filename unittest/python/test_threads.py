"""The bond loops give the same bits on any number of threads and with or without wide vectors.

Each particle gathers its own bonds and writes only its own results, and sums over particles
are taken in particle order (doc/theory.rst section 2.11), so a run must not depend on
OMP_NUM_THREADS nor on ``pair_style ... simd no``.  The reference is the single-thread run with
the portable loops; the scenes break bonds (brittle in 2D with crack-face friction, softening
in 3D with a flaw), so the fragment, stale-row and contact paths are all exercised, and the
energy and virial (thermo pe, press) are printed every few steps.
"""

import re

import pytest

import gpdtest

SCENE_2D = """units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
lattice sq 1e-3
region box block -1 13 -1 23 -0.5 0.5
create_box 1 box
region cells block 0 11.5 0 21.5 -0.5 0.5
create_atoms 1 region cells
mass * $(2650.0*1e-6)
pair_style gpd/bond 1.5e-3 @SIMD@
pair_coeff * * @ROCK@ granite
region rlo block INF INF INF 2.5e-3 INF INF units box
region rhi block INF INF 18.5e-3 INF INF INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
velocity lo set 0.0 -3.0 NULL units box
velocity hi set 0.0 3.0 NULL units box
fix nve all nve
fix glo lo setforce 0.0 0.0 NULL
fix ghi hi setforce 0.0 0.0 NULL
fix dmg body gpd/damage sigma_c 20e6 sigma_t 2e6 flaw 3e-3 8.3e-3 8e-3 12.7e-3
fix fric all gpd/friction mu_k 0.5 prescribed ends
timestep 1e-7
thermo_style custom step pe ke press pxx pyy pxy f_dmg[1] f_dmg[2]
thermo_modify format float %.17g
thermo 25
run 400
write_dump all custom final.dump id x y vx vy fx fy modify sort id format float %.17g
"""

SCENE_3D = """units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
lattice sc 1e-3
region box block -1 8 -1 8 -1 15
create_box 1 box
region cells block 0 6.5 0 6.5 0 13.5
create_atoms 1 region cells
mass * $(2650.0*1e-9)
pair_style gpd/bond 1.5e-3 @SIMD@
pair_coeff * * @ROCK@ granite
region rlo block INF INF INF INF INF 1.5e-3 units box
region rhi block INF INF INF INF 12.5e-3 INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
velocity lo set 0.0 0.0 -2.0 units box
velocity hi set 0.0 0.0 2.0 units box
fix nve all nve
fix glo lo setforce 0.0 0.0 0.0
fix ghi hi setforce 0.0 0.0 0.0
fix dmg body gpd/damage law softening sigma_t 2e6 G_f 5.0 flaw -1e-3 -1e-3 6.6e-3 4e-3 0 0 0 8e-3 0
fix fric all gpd/friction mu_k 0.5 prescribed ends
timestep 1e-7
thermo_style custom step pe ke press pxx pyy pzz pxy pxz pyz f_dmg[1] f_dmg[2]
thermo_modify format float %.17g
thermo 25
run 300
write_dump all custom final.dump id x y z vx vy vz fx fy fz modify sort id format float %.17g
"""


def run(tmp_path, scene, threads, simd, tag):
    d = tmp_path / tag
    d.mkdir()
    text = scene.replace("@ROCK@", str(gpdtest.ROCK_FILE)).replace("@SIMD@", "" if simd else "simd no")
    (d / "in.scene").write_text(gpdtest.plugin_header() + text)
    env_threads = {"OMP_NUM_THREADS": str(threads)}
    res = gpdtest.run_lmp("in.scene", d, timeout=600, env=env_threads)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    log = gpdtest.log_text(d / "log.lammps")
    m = re.search(r"bond loops: (\d+) thread\(s\), (\S+)", log)
    assert m, "the pair reports its threads and loops at setup"
    assert int(m.group(1)) == threads
    thermo = [line for line in log.splitlines() if re.match(r"^\s+\d+\s+-?\d", line)]
    return thermo, (d / "final.dump").read_text(), m.group(2)


@pytest.mark.parametrize("scene", ["2d", "3d"])
def test_same_bits_on_any_thread_count_and_vector_width(tmp_path, scene):
    text = SCENE_2D if scene == "2d" else SCENE_3D
    ref_thermo, ref_dump, ref_loops = run(tmp_path, text, 1, False, "t1_portable")
    broken = float(ref_thermo[-1].split()[-2]) + float(ref_thermo[-1].split()[-1])
    assert broken > 20, "the scene must break bonds to exercise the damage paths"
    for threads, simd in ((2, False), (1, True), (2, True)):
        thermo, dump, loops = run(tmp_path, text, threads, simd, f"t{threads}_{'wide' if simd else 'portable'}")
        assert thermo == ref_thermo, f"{threads} thread(s), loops {loops}: thermo differs"
        assert dump == ref_dump, f"{threads} thread(s), loops {loops}: final state differs"
    print(f"{scene}: {broken:.0f} broken bonds; 1/2 threads x {ref_loops}/{loops} loops: identical")
