"""fix gpd/friction (first version): contact and static/kinetic friction between bodies.

Scenes are 2D granite particles (dx = 1 mm) on a bonded base of 40 x 4 particles whose
motion is prescribed (setforce 0, at rest, the 'prescribed' group of the fix). Gravity is
tilted by the incline angle theta instead of tilting the geometry. The expectations are the
rigid-block solution: at rest when tan(theta) < mu_s, otherwise
x(t) = g (sin(theta) - mu_k cos(theta)) t^2 / 2, and the frictional work
mu_k N x with N = m g cos(theta).
"""

import math
import re

import numpy as np
import pytest

import gpdtest

DX = 1e-3
G = 9.81
MU_K, MU_S = 0.3, 0.4
DT = 5e-8


def incline(theta_deg, block="15 25 4 8.5", steps=40000, extra="", pair_extra=""):
    return f"""units si
dimension 2
boundary s s p
atom_modify map array
lattice sq {DX}
region box block -2 42 -1 12 -0.5 0.5
create_box 2 box
region base block 0 40 0 3.5 INF INF
region blk block {block} INF INF
create_atoms 1 region base
create_atoms 2 region blk
mass * 2.65e-3
pair_style gpd/bond 1.5e-3 {pair_extra}
pair_coeff * * rock.gpd granite granite
pair_coeff 1 2 none
group base type 1
group block type 2
variable th equal {theta_deg}*PI/180
fix g block gravity {G} vector $(sin(v_th)) $(-cos(v_th)) 0
fix nve all nve
fix hold base setforce 0 0 0
fix fr all gpd/friction mu_k {MU_K} mu_s {MU_S} bodies 1 2 prescribed base {extra}
compute xc block com
variable x equal c_xc[1]
variable w equal f_fr[1]
timestep {DT}
thermo_style custom step c_xc[1] c_xc[2] f_fr[1]
run 0
variable x0 equal $x
run {steps}
variable dx equal $x-${{x0}}
"""


def analytical(theta_deg, t):
    a = math.radians(theta_deg)
    if math.tan(a) <= MU_S:
        return 0.0
    return 0.5 * G * (math.sin(a) - MU_K * math.cos(a)) * t * t


def run(make_lmp, text):
    lmp = make_lmp()
    lmp.commands_string(text)
    return lmp.extract_variable("dx"), lmp.extract_variable("w")


def test_single_particle_at_rest_below_static_friction(make_lmp):
    dx, _ = run(make_lmp, incline(15.0, block="19.5 20.5 3.5 4.5", steps=20000))
    assert abs(dx) < 1e-12 * DX


def test_single_particle_slides_as_the_rigid_block(make_lmp):
    steps = 40000
    dx, work = run(make_lmp, incline(30.0, block="19.5 20.5 3.5 4.5", steps=steps))
    x = analytical(30.0, steps * DT)
    print(f"single particle, theta 30: x = {dx:.6e}, analytical {x:.6e}, error {dx / x - 1:+.3%}")
    assert dx == pytest.approx(x, rel=1e-2)
    # frictional work mu_k N x of the slide, N = m g cos(theta)
    expected_work = MU_K * 2.65e-3 * G * math.cos(math.radians(30.0)) * dx
    print(f"frictional work {work:.6e}, mu_k N x = {expected_work:.6e}")
    assert work == pytest.approx(expected_work, rel=1e-2)


def test_frictional_work_of_a_particle_brought_to_rest(make_lmp):
    """A particle launched along the slope at u = 1e-4 m/s, theta = 15 deg (tan theta < mu_s),
    slides for about 6600 steps and comes to rest: the friction has taken its kinetic energy
    and the work of gravity on the way, W = m u^2 / 2 + m g (sin theta dx - cos theta dy)
    (independent of the tally), within 0.1 % (0.99986; 0.99971 with the tally of earlier
    versions)."""
    u = 1e-4
    lmp = make_lmp()
    text = incline(15.0, block="19.5 20.5 3.5 4.5", steps=0)
    lmp.commands_string(text)
    y0 = lmp.extract_compute("xc", 0, 1)[1]
    lmp.command(f"velocity block set {u} 0 NULL units box")
    lmp.command("compute vc block reduce ave vx")
    lmp.command("run 12000")
    dx = lmp.extract_variable("x") - lmp.extract_variable("x0")
    dy = lmp.extract_compute("xc", 0, 1)[1] - y0
    th = math.radians(15.0)
    m = 2.65e-3
    expected = 0.5 * m * u * u + m * G * (math.sin(th) * dx - math.cos(th) * dy)
    work = lmp.extract_fix("fr", 0, 1, 0)
    v_end = lmp.extract_compute("vc", 0, 0)
    print(f"launched at {u:g} m/s: slid {dx:.3e} m, W_f {work:.6e}, m u^2/2 + W_g {expected:.6e}, "
          f"ratio {work / expected:.5f}, velocity left {v_end:.1e} m/s")
    assert abs(v_end) < 1e-3 * u
    assert work == pytest.approx(expected, rel=1e-3, abs=0.0)


def test_block_slides_as_the_rigid_block(make_lmp):
    steps = 40000
    dx, _ = run(make_lmp, incline(30.0, steps=steps))
    x = analytical(30.0, steps * DT)
    print(f"block 10 x 5, theta 30: x = {dx:.6e}, analytical {x:.6e}, error {dx / x - 1:+.3%}")
    assert dx == pytest.approx(x, rel=1e-2)


def test_damped_block_at_rest_below_static_friction(make_lmp):
    """The bonded 10 x 5 block (10 mm long) at theta = 15 deg stays at rest. The block needs
    internal damping (the pair's artificial viscosity): undamped, the vibration excited by
    the sudden gravity keeps some bottom contacts slipping and the block creeps (3.7e-6 of
    its size in 3 ms, see doc/validation.rst)."""
    dx, _ = run(make_lmp, "comm_modify vel yes\n" + incline(15.0, steps=40000, pair_extra="viscosity 1.0"))
    print(f"damped block, theta 15: drift {dx:.3e} m = {dx / 0.01:.2e} of its size")
    assert abs(dx) < 1e-6 * 0.01


def test_damped_block_slides_as_the_rigid_block(make_lmp):
    steps = 40000
    dx, _ = run(make_lmp, "comm_modify vel yes\n" + incline(30.0, steps=steps, pair_extra="viscosity 1.0"))
    x = analytical(30.0, steps * DT)
    print(f"damped block, theta 30: x = {dx:.6e}, analytical {x:.6e}, error {dx / x - 1:+.3%}")
    assert dx == pytest.approx(x, rel=1e-2)


def test_energy_balance_of_the_sliding_block(make_lmp):
    """Work of gravity on the block = change of kinetic + elastic energy + frictional work
    (no damping in this run), a balance that must close within 1 % (doc/validation.rst)."""
    lmp = make_lmp()
    text = incline(30.0, steps=0).replace("thermo_style custom step c_xc[1] c_xc[2] f_fr[1]",
                                          "thermo_style custom step c_xc[1] c_xc[2] f_fr[1] ke pe")
    lmp.commands_string(text)
    mass = 55 * 2.65e-3    # 11 x 5 block particles
    x0, y0 = lmp.extract_compute("xc", 0, 1)[0:2]
    ke0, pe0 = lmp.get_thermo("ke"), lmp.get_thermo("pe")
    lmp.command("run 40000")
    x1, y1 = lmp.extract_compute("xc", 0, 1)[0:2]
    th = math.radians(30.0)
    w_gravity = mass * G * (math.sin(th) * (x1 - x0) - math.cos(th) * (y1 - y0))
    dke, dpe = lmp.get_thermo("ke") - ke0, lmp.get_thermo("pe") - pe0
    w_friction = lmp.extract_fix("fr", 0, 1, 0)
    residual = (w_gravity - dke - dpe - w_friction) / w_gravity
    print(f"energy balance: W_g {w_gravity:.6e}, dKE {dke:.6e}, dPE {dpe:.3e}, "
          f"W_f {w_friction:.6e}, residual {residual:+.2e}")
    assert abs(residual) < 1e-2


def test_mpi_same_slide(tmp_path):
    """1 and 2 ranks: the same positions of the sliding block. create_atoms numbers the
    atoms per rank, so atoms are matched by their lattice site at the start."""
    text = gpdtest.plugin_header() + incline(30.0, steps=4000).replace(
        "run 0\n", "run 0\nwrite_dump all custom start.dump id x y modify sort id format float %.17g\n", 1) + (
        "write_dump all custom final.dump id x y modify sort id format float %.17g\n")
    res = {}
    for np_ in (1, 2):
        wd = tmp_path / f"np{np_}"
        wd.mkdir()
        (wd / "in.fr").write_text(text)
        r = gpdtest.run_lmp("in.fr", wd, nprocs=np_, timeout=120)
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        start = gpdtest.read_dump(wd / "start.dump")
        final = gpdtest.read_dump(wd / "final.dump")
        sites = {(round(a[1] / DX), round(a[2] / DX)): int(a[0]) for a in start}
        pos = {int(a[0]): a[1:3] for a in final}
        res[np_] = {site: pos[i] for site, i in sites.items()}
    assert res[1].keys() == res[2].keys()
    diff = max(abs(res[1][k] - res[2][k]).max() for k in res[1])
    print(f"1 vs 2 ranks: max position difference {diff:.2e} m")
    assert diff <= 1e-10 * DX


GLOBAL_LOW = "mu_k 0.05 mu_s 0.05"   # the global law of the type-pair tests: far below MU_K, MU_S


def type_pair_incline(theta_deg, types, steps):
    return incline(theta_deg, block="19.5 20.5 3.5 4.5", steps=steps, extra=types).replace(
        f"mu_k {MU_K} mu_s {MU_S}", GLOBAL_LOW)


def test_type_pair_coefficients_slide(make_lmp):
    """'types 1 2 mu_k mu_s' replaces the global coefficients for that pair: the particle
    slides as with MU_K (the global 0.05 would give 2.3 times the distance)."""
    steps = 40000
    dx, _ = run(make_lmp, type_pair_incline(30.0, f"types 1 2 {MU_K} {MU_S} types 2 2 0.9 0.9", steps))
    x = analytical(30.0, steps * DT)
    print(f"types 1 2 {MU_K} {MU_S}, theta 30: x = {dx:.6e}, analytical {x:.6e}, error {dx / x - 1:+.3%}")
    assert dx == pytest.approx(x, rel=1e-2)


def test_type_pair_coefficients_hold(make_lmp):
    """With mu_s = MU_S for the pair the particle stays at rest at 15 deg, where the global
    0.05 would let it slide; a later 'types' with wildcards overrides an earlier one."""
    dx, _ = run(make_lmp, type_pair_incline(15.0, f"types * * 0.01 0.01 types 1 2 {MU_K} {MU_S}", 20000))
    assert abs(dx) < 1e-12 * DX
    dx_low, _ = run(make_lmp, type_pair_incline(15.0, "", 20000))
    assert dx_low > 1e-3 * DX, "the global coefficients must let it slide"


def test_restart_during_sliding(make_lmp, tmp_path):
    """A restart written while the block slides continues as the uninterrupted run: the
    friction state (frictional work) is in the restart and the contact law has no other
    history. Equal to round-off, not bitwise: the body contacts come from a neighbour list
    whose order follows the atoms' order in memory, which read_restart changes, so the
    contact forces on a particle are summed in another order (measured: positions equal,
    velocities to 1e-18 m/s)."""
    rst = tmp_path / "slide.restart"
    text = incline(30.0, steps=3000).replace("run 3000\n", f"run 3000\nwrite_restart {rst}\nrun 3000\n")
    lmp = make_lmp()
    lmp.commands_string(text)
    ref_x = gpdtest.atom_array(lmp, "x", 2)
    ref_v = gpdtest.atom_array(lmp, "v", 2)
    ref_w = lmp.extract_variable("w")
    lmp2 = make_lmp()
    lmp2.commands_string(f"""read_restart {rst}
lattice sq {DX}
pair_style gpd/bond 1.5e-3
pair_coeff * * rock.gpd granite granite
pair_coeff 1 2 none
group base type 1
group block type 2
fix g block gravity {G} vector $(sin(30*PI/180)) $(-cos(30*PI/180)) 0
fix nve all nve
fix hold base setforce 0 0 0
fix fr all gpd/friction mu_k {MU_K} mu_s {MU_S} bodies 1 2 prescribed base
variable w equal f_fr[1]
timestep {DT}
run 3000
""")
    x = gpdtest.atom_array(lmp2, "x", 2)
    v = gpdtest.atom_array(lmp2, "v", 2)
    w = lmp2.extract_variable("w")
    print(f"restart during sliding: max |dx| {abs(x - ref_x).max():.1e}, max |dv| {abs(v - ref_v).max():.1e}, "
          f"work {w:.9e} vs {ref_w:.9e}")
    assert abs(x - ref_x).max() <= 1e-12 * DX
    assert abs(v - ref_v).max() <= 1e-12 * abs(ref_v).max()
    assert w == pytest.approx(ref_w, rel=1e-12)
    assert ref_w > 0.0, "the block must be sliding"


@pytest.mark.parametrize("args, pattern", [
    ("mu_k -0.1", r"mu_k must be >= 0"),
    ("mu_k 0.5 types 1 2 -0.1 0.2", r"types 1 2: mu_k must be >= 0"),
    ("mu_k 0.5 types 1 2 0.4 0.3", r"types 1 2: mu_s \(0\.3\) must be >= mu_k \(0\.4\)"),
    ("mu_k 0.5 types 1 2 0.4", r"types needs I J mu_k mu_s"),
    ("mu_k 0.5 mu_s 0.4", r"mu_s \(0\.4\) must be >= mu_k \(0\.5\)"),
    ("mu_k 0.5 bodies 1 2 distance 0", r"contact distance must be > 0"),
    ("mu_k 0.5 bodies 1 2 distance 2.5e-3", r"reaches 0\.003128.* beyond the pair cutoff 2h = 0\.003"),
    ("mu_k 0.5 automatic fr", r"unknown keyword 'automatic'"),
    ("mu_k 0.5 bodies 1 1", r"bodies 1 1 are bonded to each other; add 'pair_coeff 1 1 none'"),
    ("mu_k 0.5 colour red", r"unknown keyword 'colour'"),
])
def test_bad_input(make_lmp, args, pattern):
    text = incline(30.0, steps=10).replace(
        f"fix fr all gpd/friction mu_k {MU_K} mu_s {MU_S} bodies 1 2 prescribed base ",
        f"fix fr all gpd/friction {args}")
    gpdtest.expect_error(make_lmp, text, pattern)


def test_needs_the_pair_style(make_lmp):
    text = """units si
dimension 2
boundary s s p
atom_modify map array
lattice sq 0.001
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 2.65e-3
pair_style zero 0.003
pair_coeff * *
fix fr all gpd/friction mu_k 0.5
run 0
"""
    gpdtest.expect_error(make_lmp, text, r"fix gpd/friction requires pair_style gpd/bond")


@pytest.mark.parametrize("dim", [2, 3])
def test_specimen_at_rest_on_a_platen_of_its_width(make_lmp, dim):
    """A bonded block resting, unloaded, on a prescribed platen of the same width (edges
    stacked): nothing moves.  Next to the edges the two bodies' surface normals tilt in mirror
    image; the normal of one side measured an overlap of 0.11 to 0.29 d across the other, and
    the platen kicked the block to 290 m/s (2D) / 560 m/s (3D) at the first step."""
    if dim == 2:
        geometry = """dimension 2
boundary s s p
lattice sq 1e-3
region box block -2 14 -2 12 -0.5 0.5
create_box 2 box
region plat block -0.25 11.25 -0.25 2.25 INF INF
region blk block -0.25 11.25 2.75 8.25 INF INF
mass * 2.65e-3"""
    else:
        geometry = """dimension 3
boundary s s s
lattice sc 1e-3
region box block -2 9 -2 9 -2 12
create_box 2 box
region plat block -0.25 6.25 -0.25 6.25 -0.25 2.25
region blk block -0.25 6.25 -0.25 6.25 2.75 6.25
mass * 2.65e-6"""
    lmp = make_lmp()
    lmp.commands_string(f"""units si
atom_modify map array
{geometry}
create_atoms 1 region plat
create_atoms 2 region blk
pair_style gpd/bond 1.5e-3
pair_coeff * * {gpdtest.ROCK_FILE} granite granite
pair_coeff 1 2 none
group plat type 1
group block type 2
fix nve all nve
fix hold plat setforce 0 0 0
fix fr all gpd/friction mu_k 0.5 bodies 1 2 prescribed plat
variable speed atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax block reduce max v_speed
variable fn atom abs(f_fr[{dim}])
compute fn plat reduce sum v_fn
timestep 5e-8
thermo_style custom step c_vmax c_fn
run 0
variable fn0 equal c_fn
variable fn0_value equal ${{fn0}}
run 300
""")
    vmax = lmp.extract_compute("vmax", 0, 0)
    fn0 = lmp.extract_variable("fn0_value")
    print(f"\n{dim}D block on a platen of its width: max speed {vmax:.3g} m/s after 300 steps; "
          f"platen normal reaction at the first step {fn0:.3g} N")
    assert vmax < 1e-6
    assert fn0 < 1e-3


@pytest.mark.parametrize("overlap", [0.05, 0.2])
def test_overlap_on_a_platen_is_recovered_at_the_bounded_rate(make_lmp, overlap):
    """A lone particle (type 2, at rest) put inside the contact distance d of a prescribed
    platen's face by `overlap` d: it leaves at the bounded rate of theory eq. 25a,
    beta max(|w| dt, kappa d) / dt = 20 m/s (beta = 0.1, kappa = 0.01, w = 0 at first; the
    velocity after 10 steps), not at the full rate beta delta / dt of eq. 25 (100 and 400 m/s).
    A body pair with a prescribed particle measures its gap along surface normals like any
    body pair, and with the full rate a false overlap next to a platen's edge threw particles
    off at 726 m/s."""
    dx, dt, beta, kappa = 1e-3, 5e-8, 0.1, 0.01
    lmp = make_lmp()
    lmp.commands_string(f"""units si
dimension 2
boundary s s p
atom_modify map array
lattice sq {dx}
region box block -2 14 -2 8 -0.5 0.5
create_box 2 box
region plat block -0.25 11.25 -0.25 2.25 INF INF
create_atoms 1 region plat
create_atoms 2 single 5.0 {3.0 - overlap} 0.0
mass * 2.65e-3
pair_style gpd/bond 1.5e-3
pair_coeff * * {gpdtest.ROCK_FILE} granite granite
pair_coeff 1 2 none
group plat type 1
group probe type 2
fix nve all nve
fix hold plat setforce 0 0 0
fix fr all gpd/friction mu_k 0.5 bodies 1 2 prescribed plat distance {dx}
compute vy probe reduce max vy
timestep {dt}
thermo_style custom step c_vy
run 10
""")
    vy = lmp.extract_compute("vy", 0, 0)
    expected = beta * kappa * dx / dt
    print(f"\nparticle {overlap} d inside a platen's face: leaves at {vy:.6g} m/s (eq. 25a: {expected:.6g}; "
          f"full rate {beta * overlap * dx / dt:.6g})")
    assert vy == pytest.approx(expected, rel=1e-9)


def closed_flaw(contact):
    """contact: 'friction' (fix gpd/friction), 'damage' (the automatic frictionless contact of
    fix gpd/damage) or 'none' (contact no)."""
    fr = "fix fr all gpd/friction mu_k 0.5 prescribed grips\n" if contact == "friction" else ""
    no = " contact no" if contact == "none" else ""
    return f"""units si
dimension 2
boundary s s p
atom_modify map array
lattice sq {DX}
region box block -2 12 -2 12 -0.5 0.5
create_box 1 box
region blk block 0 10 0 10 INF INF
create_atoms 1 region blk
mass 1 2.65e-3
pair_style gpd/bond 1.5e-3
pair_coeff * * rock.gpd granite
region top block INF INF 8.5 INF INF INF
region bot block INF INF INF 1.5 INF INF
group top region top
group bot region bot
group grips union top bot
fix dmg all gpd/damage flaw -0.0005 0.0045 0.0105 0.0045 sigma_c 1e12 sigma_t 1e12{no}
velocity top set 0 -0.25 0 units box
velocity bot set 0 0.25 0 units box
fix nve all nve
fix hold grips setforce 0 0 0
{fr}timestep {DT}
run 8000
"""


@pytest.mark.parametrize("contact", ["friction", "damage", "none"])
def test_closed_flaw_faces_do_not_interpenetrate(make_lmp, contact):
    """A flaw cuts the block into two halves that are pressed together (the grips close by
    0.2 mm, 2 % of the height). The faces are the rows at y = 4 dx and 5 dx: with the contact
    of fix gpd/friction a broken bond is in contact when shorter than in the reference state,
    so the faces stay one spacing apart while the body compresses. Without a friction fix the
    damage fix adds the same contact without friction (its default 'contact yes'); with
    'contact no' nothing holds the faces and the rows close in (the check that the test can
    fail)."""
    lmp = make_lmp()
    lmp.commands_string(closed_flaw(contact))
    x = gpdtest.atom_array(lmp, "x")
    col = {}
    # reference sites from the lattice: the halves only moved vertically by < 0.3 dx
    for xi in x:
        col.setdefault(round(xi[0] / DX), []).append(xi[1])
    flaw_gap, body_gap = [], []
    for c, ys in col.items():
        ys = sorted(ys)
        assert len(ys) == 11
        flaw_gap.append(ys[5] - ys[4])
        body_gap.extend(ys[k + 1] - ys[k] for k in range(2, 8) if k != 4)
    smallest = min(flaw_gap) / DX
    body = min(body_gap) / DX
    print(f"contact {contact}: smallest gap across the flaw {smallest:.4f} dx, "
          f"in the compressed body {body:.4f} dx")
    if contact != "none":
        # the halves carry the load through the closed flaw: the body is compressed, and the
        # contact (eq. 25) keeps the faces closer to their reference distance than the rock
        assert body < 0.99
        assert smallest > body and smallest > 0.95
    else:
        assert smallest < 0.9    # nothing holds the faces: the rows close in


def test_automatic_contact_gives_way_to_the_friction_fix(make_lmp, tmp_path):
    """The frictionless contact that fix gpd/damage adds (fix dmg_CONTACT) is idle while the
    input has its own fix gpd/friction: the closed flaw's contacts are counted by the friction
    fix only. 'unfix dmg' removes it with the damage fix, and the friction fix warns about a
    force-changing fix defined after it."""
    lmp = make_lmp(log=tmp_path / "log.lammps")
    text = closed_flaw("friction").replace("run 8000", "fix late grips setforce 0 0 0\nrun 2000")
    lmp.commands_string(text)
    own = lmp.extract_fix("fr", 0, 1, 1) + lmp.extract_fix("fr", 0, 1, 2)
    auto = lmp.extract_fix("dmg_CONTACT", 0, 1, 1) + lmp.extract_fix("dmg_CONTACT", 0, 1, 2)
    print(f"contacts: fix gpd/friction {own:.0f}, automatic {auto:.0f}")
    assert own > 0 and auto == 0
    lmp.command("unfix dmg")
    with pytest.raises(Exception, match="ERROR"):    # went with its damage fix
        lmp.command("unfix dmg_CONTACT")
    lmp.command("run 10")
    log = gpdtest.log_text(tmp_path / "log.lammps")
    assert re.search(r"WARNING: fix gpd/friction fr: fix late \(setforce\) changes forces after it", log)


# ----------------------------------------------------------------------------
# stick-slip: examples/stick_slip (a block pulled through a spring at constant speed)
# ----------------------------------------------------------------------------

STICK_SLIP = gpdtest.REPO / "examples" / "stick_slip"


def stick_slip(tmp_path, **variables):
    """Run examples/stick_slip with -var overrides; return its analysis module, header, events
    (spring force at slip, drop) and the spring force."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("stick_slip_plot", STICK_SLIP / "plot.py")
    plot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot)
    variables.setdefault("tag", "run")
    res = gpdtest.run_lmp(STICK_SLIP / "in.stick_slip", tmp_path, variables=variables, timeout=600)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    head, h = plot.read(tmp_path / f"{variables['tag']}.txt")
    force = h[:, 1]
    ev = [(float(force[p]), float(force[p] - force[q])) for p, q in plot.events(force, plot.rigid_block_drop(head))]
    return plot, head, ev


def test_stick_slip_of_a_particle_is_the_spring_block_model(tmp_path):
    """A single particle (no weakening) is the spring-block model: it slips at mu_s N and the
    spring force falls by 2 sqrt(((mu_s - mu_k) N)^2 + (k v / omega)^2) (here 19 % above the
    quasi-static 2 (mu_s - mu_k) N: the pull is fast for so light a block)."""
    plot, head, ev = stick_slip(tmp_path, nx=1, ny=1, vc=0, settle=2000, steps=6000)
    exact = plot.rigid_block_drop(head, quasi_static=False)
    assert exact / plot.rigid_block_drop(head) > 1.1    # the test sees the pull speed
    print(f"particle: {len(ev)} events, slip at {[round(f, 3) for f, _ in ev]} N, drops "
          f"{[round(d, 3) for _, d in ev]} N, spring-block {exact:.3f} N")
    assert len(ev) >= 3
    for f, d in ev:
        assert d == pytest.approx(exact, rel=1e-2)
        # the spring force peaks after the onset of slip at mu_s N, at mu_k N + drop / 2
        assert f == pytest.approx(head["mu_k"] * head["N"] + exact / 2, rel=1e-2)


def test_stick_slip_of_a_bonded_block_drops_as_the_rigid_block(tmp_path):
    """The example's bonded 20 x 2 block with velocity weakening (v_c 0.01 m/s): periodic
    events whose force drop is within 10 % of the rigid block's 2 (mu_s - mu_k) N (issue 4) and
    of the rigid block integrated with the same weakening law."""
    plot, head, ev = stick_slip(tmp_path, steps=60000)
    quasi = plot.rigid_block_drop(head)
    weakening = plot.rigid_block_event(head, head["v_c"])
    print(f"block 20 x 2: slip at {[round(f / (head['mu_s'] * head['N']), 4) for f, _ in ev]} mu_s N, "
          f"drops {[f'{d / quasi - 1:+.2%}' for _, d in ev]} of 2 (mu_s - mu_k) N, "
          f"{[f'{d / weakening - 1:+.2%}' for _, d in ev]} of the rigid block with weakening")
    assert len(ev) >= 3
    for f, d in ev:
        assert d == pytest.approx(quasi, rel=0.1)
        assert d == pytest.approx(weakening, rel=0.1)
        assert f == pytest.approx(head["mu_s"] * head["N"], rel=0.05)



# ----------------------------------------------------------------------------
# incline with velocity weakening: examples/incline
# ----------------------------------------------------------------------------

def incline_example(tmp_path, **variables):
    variables.setdefault("tag", "run")
    res = gpdtest.run_lmp(gpdtest.REPO / "examples" / "incline" / "in.incline", tmp_path,
                          variables=variables, timeout=600)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    h = np.loadtxt(tmp_path / f"{variables['tag']}.txt")
    return h[-1, 0], h[-1, 1]


def test_weakening_block_holds_between_mu_k_and_mu_s(tmp_path):
    """tan(20 deg) = 0.36 lies between mu_k 0.3 and mu_s 0.4: with velocity weakening the
    contacts that the overturning moment of the weight unloads creep at nearly mu_s and the
    block stays at rest (without weakening it slides at mu_k: doc/validation.rst)."""
    _, x = incline_example(tmp_path, theta=20, vc=0.002)
    print(f"weakening 2 mm/s, theta 20: drift {abs(x) / 0.011:.2e} of the block")
    assert abs(x) < 1e-6 * 0.011


def test_weakening_block_slides_as_the_rigid_block_with_that_law(tmp_path):
    """At 30 deg the block slides as a rigid block with the same law mu(v), integrated."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("incline_sweep", gpdtest.REPO / "examples" / "incline" / "sweep.py")
    sweep = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(sweep)
    t, x = incline_example(tmp_path, theta=30, vc=0.002)
    rigid = sweep.rigid_block(30.0, 0.3, 0.4, 0.002, t)
    plain = sweep.rigid_block(30.0, 0.3, 0.4, 0.0, t)
    print(f"weakening 2 mm/s, theta 30: x {x:.6e}, rigid block with the law {rigid:.6e} "
          f"({x / rigid - 1:+.3%}); with mu_k only {plain:.6e}")
    assert plain / rigid > 1.1    # the law matters here
    assert x == pytest.approx(rigid, rel=1e-2)


# ----------------------------------------------------------------------------
# 3D: a bonded cube on a bonded plate (surface normals of body contacts in 3D, eqs. 28a-28c)
# ----------------------------------------------------------------------------

def incline_3d(theta_deg, steps):
    return f"""units si
dimension 3
boundary s s s
atom_modify map array
comm_modify vel yes
lattice sc {DX}
region box block -2 22 -2 14 -1 10
create_box 2 box
region slope block 0 20 0 12 0 1.5
region blk block 6 11 3 8 2 4.5
create_atoms 1 region slope
create_atoms 2 region blk
mass * 2.65e-6
pair_style gpd/bond 1.5e-3 viscosity 1.0
pair_coeff * * rock.gpd granite granite
pair_coeff 1 2 none
group slope type 1
group block type 2
variable th equal {theta_deg}*PI/180
fix g block gravity {G} vector $(sin(v_th)) 0 $(-cos(v_th))
fix nve all nve
fix hold slope setforce 0 0 0
fix fr all gpd/friction mu_k {MU_K} mu_s {MU_S} bodies 1 2 prescribed slope
compute xc block com
variable x equal c_xc[1]
variable w equal f_fr[1]
timestep {DT}
run 0
variable x0 equal $x
run {steps}
variable dx equal $x-${{x0}}
"""


@pytest.mark.parametrize("theta", [15.0, 30.0])
def test_block_3d_on_a_plate(make_lmp, theta):
    """A 6 x 6 x 3 bonded cube on a 21 x 13 x 2 plate (contact through its 36 bottom
    particles, internal damping as in the damped 2D tests): at 15 deg at rest, at 30 deg x(t)
    of the rigid block within 1 %."""
    steps = 10000
    dx, _ = run(make_lmp, incline_3d(theta, steps))
    x = analytical(theta, steps * DT)
    if x == 0.0:
        print(f"3D cube, theta {theta:g}: drift {abs(dx) / 0.006:.2e} of its size")
        assert abs(dx) < 1e-6 * 0.006
    else:
        print(f"3D cube, theta {theta:g}: x = {dx:.6e}, analytical {x:.6e}, error {dx / x - 1:+.3%}")
        assert dx == pytest.approx(x, rel=1e-2)
