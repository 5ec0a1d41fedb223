"""Exact continuation: a run split in two, or restarted, continues as one uninterrupted run.

Scenes (small, with everything that carries state across a step): plane-strain compression
with a closed flaw, brittle damage and Coulomb friction on the flaw and crack faces; a notched
strip pulled apart with the softening (cohesive) law; a bonded block sliding on a held slope
(body contacts, a prescribed group); a 3D prism with a flaw, Weibull strengths, the smooth
criterion and crack-face friction.  Each runs N steps

* in one run (the reference, on 2 ranks),
* as ``run a; run N-a`` on 2 ranks,
* as ``run a; write_restart`` on 2 ranks, then ``read_restart`` on 1, 2 and 3 ranks and
  ``run N-a``, with a split step a at which bonds are breaking and contacts act.

Expectation: the same positions and velocities bitwise (the forces of a step are sums over
each particle's bonds in the order of its bond list, which the restart file keeps, and over
its body contacts in the order of the partners' IDs, so neither a rebuilt neighbour list nor
the number of ranks changes them), the same broken-bond counts and intact-bond counts per
particle, the frictional work to 1e-12 (a sum over the ranks, in another order).  A split
that changed anything would show: bonds broken at the end of step a used to leave the
forces recomputed at the next set-up, and the contact forces were recomputed there from the
full-step velocity.
"""

import numpy as np
import pytest

import gpdtest

ROCK = gpdtest.ROCK_FILE

HEAD_2D = """units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array sort 20 0.0
"""

HEAD_3D = HEAD_2D.replace("dimension 2", "dimension 3").replace("boundary s s p", "boundary s s s")


def granite_block(n, grip):
    """A granite block of n particles per direction (dx = 1 mm, h = 1.5 dx) with end layers of
    `grip` rows along the last direction (groups lo, hi, ends) and the rest as group body."""
    dim = len(n)
    extent = " ".join(f"0 {k}" for k in n) + (" -0.5 0.5" if dim == 2 else "")
    cells = " ".join(f"0 {k - 0.5}" for k in n) + (" -0.5 0.5" if dim == 2 else "")
    # bounds of the end layers along the last direction, the others unbounded
    free = "INF INF " * (dim - 1)
    rest = "" if dim == 3 else " INF INF"
    lo = f"{free}INF {(grip - 0.5) * 1e-3:g}{rest}"
    hi = f"{free}{(n[-1] - grip - 0.5) * 1e-3:g} INF{rest}"
    return f"""{HEAD_2D if dim == 2 else HEAD_3D}lattice {'sq' if dim == 2 else 'sc'} 1e-3
region box block {extent}
create_box 1 box
region cells block {cells}
create_atoms 1 region cells
mass * $(2650.0*1e-{3 * dim})
timestep 5e-8
pair_style gpd/bond 1.5e-3
pair_coeff * * {ROCK} granite
region rlo block {lo} units box
region rhi block {hi} units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
"""


COMPRESSION_2D = granite_block((16, 24), 4) + """variable vx atom 0.35*300.0*(x-7.5e-3)
variable vy atom -300.0*(y-11.5e-3)
velocity all set v_vx v_vy NULL units box
"""
COMPRESSION_2D_FIXES = """fix nve all nve
fix glo lo setforce NULL 0.0 NULL
fix ghi hi setforce NULL 0.0 NULL
fix dmg body gpd/damage flaw 4.1e-3 8.2e-3 10.8e-3 14.9e-3 sigma_c 25e6
fix fric all gpd/friction mu_k 0.4 mu_s 0.6
"""

SOFTENING_2D = granite_block((12, 20), 4) + """velocity lo set 0.0 -2.0 NULL units box
velocity hi set 0.0 2.0 NULL units box
"""
SOFTENING_2D_FIXES = """fix nve all nve
fix glo lo setforce 0.0 0.0 NULL
fix ghi hi setforce 0.0 0.0 NULL
fix dmg body gpd/damage law softening sigma_t 1.5e6 G_f 5.0 flaw -1e-3 9.75e-3 5.25e-3 9.75e-3
"""

BODIES_2D = f"""{HEAD_2D}lattice sq 1e-3
region box block 0 24 0 9 -0.5 0.5
create_box 2 box
region cells block 0 23.5 0 8.5 -0.5 0.5
create_atoms 1 region cells
mass * $(2650.0*1e-6)
timestep 5e-8
region blk block 6.5e-3 16.5e-3 3.5e-3 INF INF INF units box
region air block INF INF 3.5e-3 INF INF INF units box
group above region air
group inblk region blk
group floating subtract above inblk
delete_atoms group floating
set region blk type 2
group base type 1
group block type 2
pair_style gpd/bond 1.5e-3
pair_coeff * * {ROCK} granite granite
pair_coeff 1 2 none
velocity block set 0.5 -0.02 NULL units box
"""
BODIES_2D_FIXES = """fix nve block nve
fix grav block gravity 50000 vector 0.5 -0.8660254037844386 0
fix fric all gpd/friction mu_k 0.3 mu_s 0.4 bodies 1 2 distance 1e-3 prescribed base
"""

DAMAGE_3D = granite_block((7, 7, 11), 3) + """variable vx atom 0.13*300.0*(x-3e-3)
variable vy atom 0.13*300.0*(y-3e-3)
variable vz atom -300.0*(z-5e-3)
velocity all set v_vx v_vy v_vz units box
"""
DAMAGE_3D_FIXES = """fix nve all nve
fix glo lo setforce NULL NULL 0.0
fix ghi hi setforce NULL NULL 0.0
fix dmg body gpd/damage flaw 1.2e-3 -0.5e-3 3.1e-3 3.6e-3 0 3.6e-3 0 7.5e-3 0 sigma_c 30e6 sigma_t 2e6 weibull 5 3 smooth yes
fix fric all gpd/friction mu_k 0.5
"""

# name: (build, fixes, dimension, steps N, split step a, friction fix ID or None)
SCENES = {
    "flaw_friction_2d": (COMPRESSION_2D, COMPRESSION_2D_FIXES, 2, 250, 120, "fric"),
    "softening_2d": (SOFTENING_2D, SOFTENING_2D_FIXES, 2, 300, 200, None),
    "bodies_2d": (BODIES_2D, BODIES_2D_FIXES, 2, 200, 120, "fric"),
    "flaw_friction_3d": (DAMAGE_3D, DAMAGE_3D_FIXES, 3, 200, 130, "fric"),
}

OUTPUT = """write_dump all custom {name}.dump id x y z vx vy vz c_nb f_dmg modify sort id format float %.17g
print "{globals}" file {name}.globals screen no
"""


def globals_line(fric, damage=True):
    words = []
    if damage:
        words.append("breaks $(f_dmg[1]) $(f_dmg[2]) $(f_dmg[3]) cohesive $(f_dmg[4]:%.17g) "
                     "released $(f_dmg[5]:%.17g)")
    if fric:
        words.append(f"work $(f_{fric}[1]:%.17g) stick $(f_{fric}[2]) slip $(f_{fric}[3]) "
                     f"contact $(f_{fric}[4]:%.17g)")
    return " ".join(words)


def read_result(path, name):
    dump = gpdtest.read_dump(path / f"{name}.dump")
    words = (path / f"{name}.globals").read_text().split()
    glob = {}
    key = None
    for w in words:
        try:
            glob.setdefault(key, []).append(float(w))
        except ValueError:
            key = w
    return dump, glob


def run(tmp_path, text, name, nprocs):
    (tmp_path / f"in.{name}").write_text(gpdtest.plugin_header() + text)
    res = gpdtest.run_lmp(f"in.{name}", tmp_path, nprocs=nprocs, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    return gpdtest.log_text(tmp_path / "log.lammps")


@pytest.mark.parametrize("scene", list(SCENES))
def test_split_and_restart_continue_exactly(tmp_path, scene):
    build, fixes, dim, steps, split, fric = SCENES[scene]
    has_damage = "gpd/damage" in fixes
    glob = globals_line(fric, has_damage)
    if not has_damage:
        fixes = fixes + "variable dmg atom 0\nfix dmg all store/state 0 v_dmg\n"
    fixes = fixes + "compute nb all gpd/atom nbond\n"
    out = OUTPUT.replace("{globals}", glob)
    probe = "variable probe string \"" + glob + "\"\nprint \"at the split: ${probe}\"\n"

    run(tmp_path, build + fixes + f"run {steps}\n" + out.format(name="full"), "full", 2)
    run(tmp_path, build + fixes + f"run {split}\n" + probe + f"run {steps - split}\n"
        + out.format(name="split"), "split", 2)
    log = run(tmp_path, build + fixes + f"run {split}\n" + probe + "write_restart state.restart\n",
              "write", 2)
    at_split = next(line for line in log.splitlines() if line.startswith("at the split:")).split()
    nprocs_read = (1, 2, 3) if dim == 2 else (1, 2)
    for n in nprocs_read:
        run(tmp_path, "read_restart state.restart\n" + fixes + f"run {steps - split}\n"
            + out.format(name=f"restart{n}"), f"restart{n}", n)

    ref_dump, ref_glob = read_result(tmp_path, "full")
    # the split step is in the middle of what the test is about: bonds breaking, contacts on
    if has_damage:
        k = at_split.index("breaks")
        breaks_then = float(at_split[k + 1]) + float(at_split[k + 2])
        assert breaks_then > 0 and sum(ref_glob["breaks"][:2]) > breaks_then, (at_split, ref_glob)
    if fric:
        assert ref_glob["work"][0] > 0.0 and ref_glob["stick"][0] + ref_glob["slip"][0] > 0
    print(f"{scene}: at the split {' '.join(at_split[3:])}; at the end {ref_glob}")

    cols = [1, 2, 3, 4, 5, 6][: 2 * dim] if dim == 3 else [1, 2, 4, 5]
    for name in ["split"] + [f"restart{n}" for n in nprocs_read]:
        dump, g = read_result(tmp_path, name)
        assert np.array_equal(dump[:, 0], ref_dump[:, 0]), name
        dx = np.max(np.abs(dump[:, cols] - ref_dump[:, cols]))
        print(f"  {name}: max |difference| of x, v {dx:.3g}; {g}")
        assert np.array_equal(dump[:, cols], ref_dump[:, cols]), f"{name}: positions/velocities differ by {dx:.3g}"
        assert np.array_equal(dump[:, 7:9], ref_dump[:, 7:9]), f"{name}: intact bonds or damage differ"
        if has_damage:
            assert g["breaks"] == ref_glob["breaks"], name
            assert g["cohesive"][0] == pytest.approx(ref_glob["cohesive"][0], rel=1e-12, abs=0.0), name
            assert g["released"][0] == pytest.approx(ref_glob["released"][0], rel=1e-12, abs=0.0), name
        if fric:
            assert g["stick"] == ref_glob["stick"] and g["slip"] == ref_glob["slip"], name
            assert g["work"][0] == pytest.approx(ref_glob["work"][0], rel=1e-12, abs=0.0), name
            assert g["contact"][0] == pytest.approx(ref_glob["contact"][0], rel=1e-12, abs=0.0), name
