"""Particles of one body that never had a bond touch: a fragmented specimen carries load.

Scene: a plane-strain granite specimen, 8 x 16 particles at dx = 2 mm (h = 1.5 dx), made weak
(sigma_c 10 MPa, sigma_t 1 MPa) so that it fragments early, compressed between loading layers
of 3 rows (prescribed motion, also for the contact) to 50 % strain at 10 m/s from each end,
fix gpd/friction mu_k 0.5.  Once fragmented, the debris moves far from the particles it was
bonded to, and the pairs that touch then never had a bond: only the never-bonded contact of
fix gpd/friction (theory section 4.5) keeps them apart.

Expectations (independent of the code: a granular column between platens cannot lose its
stiffness, and matter cannot pass through a platen): no particle of the specimen within the
platens' width lies beyond a platen at any output; the stress on the upper platen (its
setforce reaction plus the contact reactions, which a prescribed particle only reports) stays
positive over the last fifth of the strain; the specimen is broken (more than 40 % of its
bonds); the same run on 2 ranks ends in the same state, bitwise.  Without the never-bonded
contact the stress falls to about zero after fragmentation and particles pass the platens
(measured: 10 by 47 % strain).
"""

import re

import gpdtest

INPUT = """variable sc index 10e6
variable strain index 0.5
variable nx index 8
variable ny index 16
units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
lattice sq 2e-3
region box block -2 $(v_nx+2) -2 $(v_ny+2) -0.5 0.5
create_box 1 box
region cells block 0 $(v_nx-0.5) 0 $(v_ny-0.5) -0.5 0.5
create_atoms 1 region cells
mass * $(2650.0*4e-6)
pair_style gpd/bond 3e-3
pair_coeff * * @ROCK@ granite
region rlo block INF INF INF 5e-3 INF INF units box
region rhi block INF INF $((v_ny-3)*2e-3+1e-3) INF INF INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
variable v equal 10.0
variable yc equal (v_ny-1)*1e-3
variable vy atom -2*v_v*(y-v_yc)/((v_ny-1)*2e-3)
velocity all set 0.0 v_vy NULL units box
fix nve all nve
fix glo lo setforce 0.0 0.0 NULL
fix ghi hi setforce 0.0 0.0 NULL
fix dmg body gpd/damage sigma_c ${sc} sigma_t $(v_sc/10)
fix fric all gpd/friction mu_k 0.5 prescribed ends
timestep 1e-7
variable L0 equal (v_ny-1)*2e-3
variable closure equal 2*v_v*step*dt
variable eps equal v_closure/v_L0
compute fy hi reduce sum f_fric[2]
variable stress equal (f_ghi[2]+c_fy)/(v_nx*2e-3)/1e6
variable ylo equal bound(lo,ymax)
variable yhi equal bound(hi,ymin)
variable bmin equal bound(body,ymin)
variable bmax equal bound(body,ymax)
variable xlo equal bound(lo,xmin)+2e-3
variable xhi equal bound(lo,xmax)-2e-3
variable pass atom (x>v_xlo)*(x<v_xhi)*((y<v_ylo)+(y>v_yhi))
compute npass body reduce sum v_pass
variable ke equal ke
thermo_style custom step v_eps v_stress f_dmg[1] f_dmg[2] c_npass f_fric[2] f_fric[3] ke
thermo 250
run $(floor(v_strain*v_L0/(2*v_v*dt)))
write_dump all custom final.dump id x y vx vy modify sort id format float %.17g
"""


def run(tmp_path, nprocs):
    (tmp_path / "in.frag").write_text(gpdtest.plugin_header() + INPUT.replace("@ROCK@", str(gpdtest.ROCK_FILE)))
    res = gpdtest.run_lmp("in.frag", tmp_path, nprocs=nprocs, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-2000:]
    return gpdtest.log_text(tmp_path / "log.lammps"), (tmp_path / "final.dump").read_text()


def test_fragmented_specimen_keeps_a_stress_and_the_platens_tight(tmp_path):
    log, final = run(tmp_path, 1)
    # on 2 ranks the same, bitwise: the never-bonded pairs across the ranks' boundary, found
    # with the ghosts' reference positions, and the intact bonds of fragments whose partners
    # drift beyond the ghost cutoff (they carry no stress; that was an ERROR on 2 ranks)
    _, final2 = run(tmp_path, 2)
    assert final2 == final
    nbonds = int(re.search(r"created (\d+) virtual bonds", log).group(1))
    rows = [line.split() for line in log.splitlines()
            if re.match(r"^\s+\d+\s+[-0-9.e]+\s+[-0-9.e]+", line)]
    data = [[float(w) for w in r] for r in rows if len(r) == 9]
    eps = [d[1] for d in data]
    stress = [d[2] for d in data]
    broken = data[-1][3] + data[-1][4]
    passed = max(d[5] for d in data)
    late = [s for e, s in zip(eps, stress) if e >= 0.4]
    print(f"broken {broken:.0f} of {nbonds}; particles beyond a platen at most {passed:.0f}; "
          f"stress at 40-50 % strain {min(late):.1f} to {max(late):.1f} MPa")
    assert eps[-1] > 0.49
    assert broken > 0.4 * nbonds
    assert passed == 0
    assert late and min(late) > 0.0
