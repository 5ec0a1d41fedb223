"""Bad input stops with an ERROR that says what to change.

Each case is a small 2D block (5 x 5 particles) with one thing wrong; the LAMMPS
exception must carry a distinctive part of the message written in
src/GPD/pair_gpd_bond.cpp, compute_gpd_atom.cpp, fix_gpd_bonds.cpp or
core/material.cpp (the part that names the remedy where there is one).
"""

import subprocess
import sys
import textwrap

import pytest

import gpdtest

DX = 1e-3


def base(dim=2, units="si", boundary=None, atom_modify="atom_modify map array", ntypes=1,
         box=None):
    boundary = boundary or ("s s p" if dim == 2 else "s s s")
    lat = "sq" if dim == 2 else "sc"
    box = box or ("0 4 0 4 -0.5 0.5" if dim == 2 else "0 4 0 4 0 4")
    return f"""units {units}
dimension {dim}
boundary {boundary}
atom_style atomic
{atom_modify}
lattice {lat} {DX}
region box block {box}
create_box {ntypes} box
create_atoms 1 box
mass * 2.5e-3
"""


expect_error = gpdtest.expect_error


def material(tmp_path, line, units="si", name="bad.gpd"):
    p = tmp_path / name
    p.write_text(gpdtest.DATE_LINE.format(units=units) + "\n" + line + "\n")
    return p


GOOD = "testrock 2500 50e9 0.2 100e6 10 1 0.5"


# ---- material file --------------------------------------------------------------

def test_poisson_ratio_half(make_lmp, tmp_path):
    mat = material(tmp_path, "testrock 2500 50e9 0.5 100e6 10 1 0.5")
    msg = expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                       r"Poisson's ratio nu must lie in \(0, 0\.5\)")
    assert "line 2" in msg


def test_poisson_ratio_above_half(make_lmp, tmp_path):
    mat = material(tmp_path, "testrock 2500 50e9 0.6 100e6 10 1 0.5")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"Poisson")


@pytest.mark.parametrize("E", ["0", "-50e9"])
def test_youngs_modulus_not_positive(make_lmp, tmp_path, E):
    mat = material(tmp_path, f"testrock 2500 {E} 0.2 100e6 10 1 0.5")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"Young's modulus E must be > 0")


def test_density_not_positive(make_lmp, tmp_path):
    mat = material(tmp_path, "testrock 0 50e9 0.2 100e6 10 1 0.5")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"density must be > 0")


def test_material_line_too_short(make_lmp, tmp_path):
    mat = material(tmp_path, "testrock 2500 50e9 0.2 100e6 10 1")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"needs 8 to 10 fields")


def test_material_field_not_a_number(make_lmp, tmp_path):
    mat = material(tmp_path, "testrock 2500 fifty 0.2 100e6 10 1 0.5")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"field E is not a number: 'fifty'")


def test_material_defined_twice(make_lmp, tmp_path):
    mat = material(tmp_path, GOOD + "\n" + GOOD)
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"defines 'testrock' twice")


def test_unknown_material_name(make_lmp):
    msg = expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\n"
                                          f"pair_coeff * * {gpdtest.ROCK_FILE} basalt\n",
                       r"material 'basalt' \(atom type 1\) is not in")
    assert "granite" in msg      # lists what the file defines


def test_missing_material_file(make_lmp, tmp_path):
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\n"
                                    f"pair_coeff * * {tmp_path / 'nosuch.gpd'} granite\n",
                 r"cannot find material file")


def test_file_in_metal_units_with_units_si(make_lmp, tmp_path):
    mat = material(tmp_path, GOOD, units="metal")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {mat} testrock\n",
                 r"written in 'metal' units but the input uses 'units si'")


def test_si_file_with_units_metal(make_lmp):
    text = base(units="metal").replace("lattice sq 0.001", "lattice sq 3.0")
    expect_error(make_lmp, text + f"pair_style gpd/bond 4.5\npair_coeff * * {gpdtest.ROCK_FILE} granite\n",
                 r"written in 'si' units but the input uses 'units metal'")


def test_file_without_units_tag(make_lmp, tmp_path):
    p = tmp_path / "nounits.gpd"
    p.write_text("# a material file without the tag\n" + GOOD + "\n")
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\npair_coeff * * {p} testrock\n",
                 r"has no 'UNITS:' tag")


# ---- pair_style / pair_coeff ----------------------------------------------------

def test_missing_atom_map(make_lmp):
    expect_error(make_lmp, base(atom_modify="") + "pair_style gpd/bond 0.0015\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\nrun 0\n",
                 r"requires an atom map: add 'atom_modify map array'")


@pytest.mark.parametrize("h", ["0", "-0.0015", "0.0"])
def test_smoothing_length_not_positive(make_lmp, h):
    expect_error(make_lmp, base() + f"pair_style gpd/bond {h}\n",
                 r"smoothing length h must be > 0")


def test_no_smoothing_length(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond\n", r"give the smoothing length h")


def test_type_without_material(make_lmp):
    expect_error(make_lmp, base(ntypes=2) + "pair_style gpd/bond 0.0015\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\n",
                 r"expected 2 material names \(one per atom type")


def test_unknown_keyword(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 foo 1\n",
                 r"unknown keyword 'foo'; known: kernel, plane")


def test_keyword_without_value(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 kernel\n",
                 r"keyword kernel needs a value")


def test_unknown_kernel(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 kernel gauss\n",
                 r"unknown kernel 'gauss'; use cubic or wendland")


def test_bad_plane_mode(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 plane strian\n",
                 r"plane must be 'strain' or 'stress'")


def test_unknown_elastic_law(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 law mooney\n",
                 r"unknown elastic law 'mooney'; use svk or neohookean")


# ---- loud failure: a run that blows up stops with an ERROR naming the cause ------------

@pytest.mark.parametrize("law", ["svk", "neohookean"])
def test_inverted_particle_stops_the_run(make_lmp, law):
    """A mirrored block (x -> -x after the bonds are made) has det F = -1 everywhere."""
    lmp = make_lmp()
    lmp.commands_string(base() + f"pair_style gpd/bond 0.0015 law {law}\n"
                        f"pair_coeff * * {gpdtest.ROCK_FILE} granite\ntimestep 1e-8\nrun 0\n")
    x = lmp.numpy.extract_atom("x")
    x[:lmp.extract_global("nlocal"), 0] *= -1.0
    with pytest.raises(Exception, match=r"is inverted \(det F = -1 <= 0\)") as info:
        lmp.command("run 0")
    msg = str(info.value)
    assert "ERROR" in msg and "reduce the timestep" in msg
    assert ("law neohookean" in msg) == (law == "svk"), msg


def test_particle_moving_too_far_stops_the_run(make_lmp):
    """|v| dt above h/2: a particle would cross its neighbours within a step."""
    lmp = make_lmp()
    lmp.commands_string(base() + "pair_style gpd/bond 0.0015\n"
                        f"pair_coeff * * {gpdtest.ROCK_FILE} granite\ntimestep 1e-8\nrun 0\n")
    lmp.numpy.extract_atom("v")[5, 0] = 8e4       # 8e-4 m per step > 0.5 h = 7.5e-4 m
    with pytest.raises(Exception, match=r"moved 0.0008 in one step on step 0 \(\|v\| = 80000; the limits "
                                        r"are 0.5 h = 0.00075 per step and 0.5 c_p = 2822.16\): the run "
                                        r"has blown up") as info:
        lmp.command("run 1")
    assert "reduce the timestep" in str(info.value)


def test_plane_stress_in_3d(make_lmp):
    expect_error(make_lmp, base(dim=3) + "pair_style gpd/bond 0.0015 plane stress\n",
                 r"'plane stress' applies to dimension 2 only")


def test_thickness_in_3d(make_lmp):
    expect_error(make_lmp, base(dim=3) + "pair_style gpd/bond 0.0015 thickness 0.01\n",
                 r"'thickness' applies to dimension 2 only")


@pytest.mark.parametrize("kw,val,pattern", [
    ("safety", "0", r"safety factor must lie in \(0, 1\]"),
    ("safety", "1.5", r"safety factor must lie in \(0, 1\]"),
    ("thickness", "0", r"thickness must be > 0"),
    ("hourglass", "-1", r"hourglass coefficient must be >= 0"),
    ("viscosity", "-0.1", r"viscosity coefficient must be >= 0"),
])
def test_bad_keyword_values(make_lmp, kw, val, pattern):
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015 {kw} {val}\n", pattern)


def test_pair_coeff_none_before_materials(make_lmp):
    expect_error(make_lmp, base(ntypes=2) + "pair_style gpd/bond 0.0015\npair_coeff 1 2 none\n",
                 r"give 'pair_coeff \* \* <file> <materials>' first")


def test_pair_coeff_not_star_star(make_lmp):
    expect_error(make_lmp, base() + f"pair_style gpd/bond 0.0015\n"
                                    f"pair_coeff 1 1 {gpdtest.ROCK_FILE} granite\n",
                 r"must be '\* \* <material file> <one material per type>'")


def test_viscosity_needs_ghost_velocities(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015 viscosity 0.1\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\nrun 0\n",
                 r"add 'comm_modify vel yes'")


def test_periodic_box_too_small(make_lmp):
    # 5 periodic columns of 1 mm: 5 mm < 2 * 2h = 6 mm
    text = base(boundary="p s p", box="0 5 0 4 -0.5 0.5")
    expect_error(make_lmp, text + "pair_style gpd/bond 0.0015\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\nrun 0\n",
                 r"must exceed twice the bond cutoff 2h")


def test_triclinic_refused(make_lmp):
    text = base().replace("region box block 0 4 0 4 -0.5 0.5",
                          "region box prism 0 4 0 4 -0.5 0.5 0.5 0 0")
    expect_error(make_lmp, text + "pair_style gpd/bond 0.0015\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\nrun 0\n",
                 r"does not support triclinic")


def test_user_defined_bond_store_fix(make_lmp):
    expect_error(make_lmp, base() + "fix b all GPD_BONDS extra\n",
                 r"created by pair_style gpd/bond; do not define it")


# ---- compute gpd/atom -----------------------------------------------------------

def test_compute_unknown_attribute(make_lmp):
    expect_error(make_lmp, base() + "pair_style gpd/bond 0.0015\n"
                 f"pair_coeff * * {gpdtest.ROCK_FILE} granite\ncompute g all gpd/atom sigma\n",
                 r"unknown attribute 'sigma'; use sxx")


def test_compute_without_attribute(make_lmp):
    expect_error(make_lmp, base() + "compute g all gpd/atom\n", r"give at least one attribute")


def test_compute_needs_gpd_pair(make_lmp):
    expect_error(make_lmp, base() + "pair_style zero 0.003\npair_coeff * *\n"
                 "compute g all gpd/atom sxx\nrun 0\n",
                 r"compute gpd/atom requires pair_style gpd/bond")


def test_extract_compute_before_any_run(tmp_path):
    """Python asks for the per-atom compute before any run (lammps_extract_compute
    calls compute_peratom without init()): an ERROR, not a crash.  Run in a child
    process so that a crash cannot take the test session down."""
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(gpdtest.REPO / 'unittest' / 'python')!r})
        import gpdtest, test_errors
        lmp = gpdtest.new_lammps()
        lmp.commands_string(test_errors.base() + "pair_style gpd/bond 0.0015\\n"
                            "pair_coeff * * {gpdtest.ROCK_FILE} granite\\n"
                            "compute g all gpd/atom sxx\\n")
        try:
            lmp.numpy.extract_compute("g", gpdtest.LMP_STYLE_ATOM, gpdtest.LMP_TYPE_VECTOR)
            print("NO ERROR")
        except Exception as e:
            print("RAISED:", e)
        lmp.close()
        """)
    res = subprocess.run([sys.executable, "-c", script], cwd=str(tmp_path), capture_output=True,
                         text=True, env=gpdtest.subprocess_env(), timeout=gpdtest.scaled_timeout(120))
    assert res.returncode == 0, (f"child died with return code {res.returncode} "
                                 f"(segfault = -11)\n{res.stdout[-1500:]}\n{res.stderr[-1500:]}")
    assert "RAISED:" in res.stdout and "no GPD state yet" in res.stdout, res.stdout


# ---- bonds and atom IDs -----------------------------------------------------------

@pytest.mark.parametrize("compress, pattern", [
    ("yes", r"atom IDs changed after the bonds were created"),
    ("no", r"lost its bond partner .*do not\s+delete bonded atoms"),
])
def test_deleted_atoms_after_bonds(make_lmp, compress, pattern):
    """Deleting a bonded atom after the bonds exist must stop the next run: with ID
    compression the stored partner IDs would silently point at other atoms."""
    text = base(box="0 8 0 6 -0.5 0.5") + (
        "pair_style gpd/bond 0.0015\npair_coeff * * rock.gpd granite\nrun 0\n"
        f"group one id 10\ndelete_atoms group one compress {compress}\nrun 0\n")
    expect_error(make_lmp, text, pattern)


def test_particle_faster_than_half_the_wave_speed_stops_the_run(make_lmp):
    """|v| above c_p / 2 (granite: 2822 m/s), although it moves only 3e-5 m per step."""
    lmp = make_lmp()
    lmp.commands_string(base() + "pair_style gpd/bond 0.0015\n"
                        f"pair_coeff * * {gpdtest.ROCK_FILE} granite\ntimestep 1e-8\nrun 0\n")
    lmp.numpy.extract_atom("v")[5, 1] = 3000.0
    with pytest.raises(Exception, match=r"\(\|v\| = 3000; the limits are 0.5 h = 0.00075 per step and "
                                        r"0.5 c_p = 2822.16\): the run has blown up"):
        lmp.command("run 1")
    lmp = make_lmp()
    lmp.commands_string(base() + "pair_style gpd/bond 0.0015\n"
                        f"pair_coeff * * {gpdtest.ROCK_FILE} granite\ntimestep 1e-8\nrun 0\n")
    lmp.numpy.extract_atom("v")[5, 1] = 2800.0          # below: a fast fragment, no error
    lmp.command("run 1")
