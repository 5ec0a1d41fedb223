"""Issue 11, item 5 "Every bad input named": hostile inputs stop with an ERROR that says what
to change, or give a WARNING where the input is legal but surely unintended.

One test per kind of bad input, each on the tiny 2D scene of test_errors.base() (5 x 5
particles of granite, dx = 1 mm, h = 1.5 mm).  The checks live in core/material.cpp (the
bytes, numbers and ranges of a material file), core/hoek_brown.cpp (s > 0),
core/heterogeneity.h (Weibull modulus), core/solid_model.h (mass against spacing),
pair_gpd_bond.cpp, fix_gpd_bonds.cpp and fix_gpd_damage.cpp.
"""

import os
import re
import subprocess
import sys
import textwrap

import pytest

import gpdtest
from test_errors import GOOD, base, material

expect_error = gpdtest.expect_error
PAIR = "pair_style gpd/bond 0.0015\n"
GRANITE = f"pair_coeff * * {gpdtest.ROCK_FILE} granite\n"


def write_bytes(tmp_path, data, name="bytes.gpd"):
    p = tmp_path / name
    p.write_bytes(data)
    return p


HEADER = gpdtest.DATE_LINE.format(units="si").encode()


def log_of(lmp_log):
    return gpdtest.log_text(lmp_log)


# ---- the material file must be a regular text file --------------------------------

def test_material_file_not_a_regular_file(tmp_path):
    """A directory, a FIFO and /dev/zero: an ERROR naming the path, never a hang (the file
    is checked with stat before it is opened).  Run in a child process with a timeout, so a
    regression hangs the child, not the test session."""
    fifo = tmp_path / "pipe.gpd"
    os.mkfifo(fifo)
    paths = {"directory": str(tmp_path), "FIFO": str(fifo), "character device": "/dev/zero"}
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(gpdtest.REPO / 'unittest' / 'python')!r})
        import gpdtest, test_errors
        for kind, path in {paths!r}.items():
            lmp = gpdtest.new_lammps()
            try:
                lmp.commands_string(test_errors.base() + "pair_style gpd/bond 0.0015\\n"
                                    f"pair_coeff * * {{path}} granite\\n")
                print(kind, "NO ERROR")
            except Exception as e:
                print(kind, "RAISED:", e)
            lmp.close()
        """)
    res = subprocess.run([sys.executable, "-c", script], cwd=str(tmp_path), capture_output=True,
                         text=True, env=gpdtest.subprocess_env(), timeout=gpdtest.scaled_timeout(120))
    assert res.returncode == 0, res.stdout[-1500:] + res.stderr[-1500:]
    for kind, path in paths.items():
        what = {"directory": "a directory", "FIFO": r"a FIFO \(named pipe\)",
                "character device": "a character device"}[kind]
        pattern = (rf"{kind} RAISED: ERROR: pair_coeff: material file '{re.escape(path)}' is {what}; "
                   r"it must be a regular text file")
        assert re.search(pattern, res.stdout), res.stdout


# ---- byte order mark and line ends --------------------------------------------------

def test_material_file_with_bom_and_crlf_is_read(make_lmp, tmp_path):
    """A UTF-8 byte order mark is skipped and CR LF line ends are accepted."""
    p = write_bytes(tmp_path, b"\xef\xbb\xbf" + HEADER + b"\r\n" + GOOD.encode() + b"  # ok\r\n\r\n")
    lmp = make_lmp()
    lmp.commands_string(base() + PAIR + f"pair_coeff * * {p} testrock\nrun 0\n")
    assert abs(lmp.get_thermo("pe")) < 1e-20     # the reference state: no strain energy


def test_material_file_with_cr_only_line_ends(make_lmp, tmp_path):
    p = write_bytes(tmp_path, HEADER + b"\r" + GOOD.encode() + b"\r")
    msg = expect_error(make_lmp, base() + PAIR + f"pair_coeff * * {p} testrock\n",
                       r"line 1: a carriage return \(CR\) ends a line without a line feed: the file "
                       r"has old Mac OS line ends; convert it")
    assert str(p) in msg


def test_material_file_with_nul_byte(make_lmp, tmp_path):
    p = write_bytes(tmp_path, HEADER + b"\n" + b"testrock 2500 50e9\x000.2 100e6 10 1 0.5\n")
    expect_error(make_lmp, base() + PAIR + f"pair_coeff * * {p} testrock\n",
                 r"line 2: contains a NUL byte: the file is not a text file")


# ---- numbers: decimal only ---------------------------------------------------------

@pytest.mark.parametrize("field, word", [("E", "0x1p35"), ("nu", "nan"), ("sigma_c", "inf"),
                                         ("density", "-infinity")])
def test_material_value_not_decimal(make_lmp, tmp_path, field, word):
    vals = dict(density="2500", E="50e9", nu="0.2", sigma_c="100e6")
    vals[field] = word
    mat = material(tmp_path, f"testrock {vals['density']} {vals['E']} {vals['nu']} {vals['sigma_c']} 10 1 0.5")
    expect_error(make_lmp, base() + PAIR + f"pair_coeff * * {mat} testrock\n",
                 rf"line 2: material 'testrock': field {field} is not a number: '{re.escape(word)}' "
                 r"\(not a decimal number")


# ---- values outside the documented ranges --------------------------------------------

@pytest.mark.parametrize("line, pattern", [
    ("testrock 2500 50e9 0 100e6 10 1 0.5", r"Poisson's ratio nu must lie in \(0, 0\.5\) \(got 0\)"),
    ("testrock 2500 50e9 -0.9 100e6 10 1 0.5", r"Poisson's ratio nu must lie in \(0, 0\.5\) \(got -0\.9\)"),
    ("testrock 2500 50e9 0.2 100e6 10 1 0.5 0", r"tensile strength sigma_t must be > 0 \(got 0\); write '-'"),
    ("testrock 2500 1e-320 0.2 100e6 10 1 0.5", r"field E is not a number: '1e-320' \(too small"),
    ("testrock 2500 1e-200 0.2 100e6 10 1 0.5", r"Young's modulus E must lie between 1e-100 and 1e\+100"),
    ("testrock 1e150 50e9 0.2 100e6 10 1 0.5", r"density must lie between 1e-100 and 1e\+100"),
    ("testrock 2500 50e9 0.2 100e6 10 0 0.5", r"Hoek-Brown s must lie in \(0, 1\]: s = 0 means zero"),
    ("testrock 2500 50e9 0.2 100e6 10 1 0.5 - 0", r"fracture energy G_f must be > 0 \(got 0\); leave"),
])
def test_material_value_out_of_range(make_lmp, tmp_path, line, pattern):
    mat = material(tmp_path, line)
    expect_error(make_lmp, base() + PAIR + f"pair_coeff * * {mat} testrock\n", r"line 2: .*" + pattern)


@pytest.mark.parametrize("args, pattern", [
    ("0.0015 thickness 1e308", r"thickness must lie between 1e-100 and 1e\+100 \(got 1e\+308\)"),
    ("1e-320", r"smoothing length h must lie between"),
    ("0.0015 hourglass 1e999", r"Floating point number 1e999 .*is out of range"),    # utils::numeric
    ("0.0015 simd maybe", r"simd must be 'yes' or 'no', not 'maybe'"),
])
def test_pair_setting_out_of_range(make_lmp, args, pattern):
    expect_error(make_lmp, base() + f"pair_style gpd/bond {args}\n", pattern)


# ---- fix gpd/damage: strengths that make every bond break at once --------------------

def test_weibull_modulus_too_small(make_lmp):
    expect_error(make_lmp, base() + PAIR + GRANITE + "fix d all gpd/damage weibull 0.01 5\n",
                 r"Weibull modulus 0\.01 is below 0\.5: 100 % of the bonds would get under 1 % of the "
                 r"mean strength and break at the first load; give m >= 1")


def test_weibull_modulus_below_one_warns(make_lmp, tmp_path):
    lmp = make_lmp(log=tmp_path / "log.lammps")
    lmp.commands_string(base() + PAIR + GRANITE + "fix d all gpd/damage weibull 0.7 5\n")
    lmp.close()      # flushes the log
    assert re.search(r"WARNING: fix gpd/damage: Weibull modulus 0\.7 is below 1: the bond strengths "
                     r"scatter more than their mean \(\d+\.\d % of the bonds", log_of(tmp_path / "log.lammps"))


def test_hoek_brown_s_zero(make_lmp):
    expect_error(make_lmp, base() + PAIR + GRANITE + "fix d all gpd/damage s 0\nrun 0\n",
                 r"fix gpd/damage: s of type 1 must lie in \(0, 1\]: s = 0 means zero tensile and "
                 r"uniaxial compressive strength, so every bond that is not confined breaks at once")


@pytest.mark.parametrize("args, pattern", [
    ("sigma_c 1e-320", r"sigma_c of type 1 must lie between 1e-100 and 1e\+100"),
    ("sigma_t 1e200", r"sigma_t of type 1 must lie between 1e-100 and 1e\+100"),
    ("law softening G_f 1e300", r"G_f must lie between 1e-100 and 1e\+100"),
])
def test_damage_strength_override_out_of_range(make_lmp, args, pattern):
    expect_error(make_lmp, base() + PAIR + GRANITE + f"fix d all gpd/damage {args}\nrun 0\n", pattern)


# ---- the bonds once made --------------------------------------------------------------

def test_unfix_bond_store(make_lmp):
    expect_error(make_lmp, base() + PAIR + GRANITE + "run 0\nunfix GPD_BONDS\nrun 0\n",
                 r"the bond store GPD_BONDS was deleted \(unfix\); bonds cannot be re-made from the "
                 r"deformed state")


def test_unfix_bond_store_before_the_bonds_exist_is_harmless(make_lmp):
    lmp = make_lmp()
    lmp.commands_string(base() + PAIR + GRANITE + "fix d all gpd/damage\nunfix GPD_BONDS\nrun 0\n")


def test_pair_style_reissued_after_bonds(make_lmp):
    expect_error(make_lmp, base() + PAIR + GRANITE + "run 0\npair_style gpd/bond 0.0012\n",
                 r"the virtual bonds exist already \(made at the first run\); a new pair_style "
                 r"gpd/bond cannot re-make them.*\(clear\)")


def test_pair_style_after_read_restart_keeps_h(make_lmp, tmp_path):
    """After read_restart the pair_style line may be given again with the h the bonds were
    made with; another h is an error."""
    rst = tmp_path / "a.restart"
    make_lmp().commands_string(base() + PAIR + GRANITE + f"run 0\nwrite_restart {rst}\n")
    same = make_lmp()
    same.commands_string(f"read_restart {rst}\n" + PAIR + GRANITE + "run 0\n")
    expect_error(make_lmp, f"read_restart {rst}\npair_style gpd/bond 0.0012\n",
                 r"h = 0\.0012 differs from h = 0\.0015 of the restart file")


def test_atoms_created_after_bonds_warn(make_lmp, tmp_path):
    """Atoms created after the bonds have none: a WARNING with their number at the next run,
    once.  An atom that has no bond because no particle is within reach (the lone atom at
    x = 20 mm, created before the first run) is legal and not counted."""
    lmp = make_lmp(log=tmp_path / "log.lammps")
    text = base(box="0 30 0 4 -0.5 0.5").replace(
        "create_atoms 1 box", "region blk block 0 4 0 4 -0.5 0.5\ncreate_atoms 1 region blk\n"
        "create_atoms 1 single 20 2 0")
    lmp.commands_string(text + PAIR + GRANITE + "run 0\n"
                        "region more block 10 12 0 4 -0.5 0.5\ncreate_atoms 1 region more\nrun 0\nrun 0\n")
    lmp.close()      # flushes the log
    log = log_of(tmp_path / "log.lammps")
    found = re.findall(r"WARNING: pair gpd/bond: (\d+) atoms of bonded types appeared after the bonds "
                       r"were made", log)
    assert found == ["15"], log[-3000:]      # 3 x 5 new atoms, reported once


# ---- particle masses ----------------------------------------------------------------

@pytest.mark.parametrize("mass_line, factor", [
    ("mass * 0.265", "100"),                 # 100 x rho dx^2
    ("mass * 2.65e-6", "0.001"),             # the 3D formula rho dx^3 in 2D
])
def test_mass_inconsistent_with_spacing(make_lmp, mass_line, factor):
    text = base().replace("mass * 2.5e-3", mass_line)
    msg = expect_error(make_lmp, text + PAIR + GRANITE + "run 0\n",
                       rf"atom 1 \(type 1\) has mass \S+, but its material and spacing give density "
                       rf"2650 x spacing\^2 0\.001\^2 x thickness 1 = 0\.00265 \(off by a factor {factor};"
                       r" 25 bonded atoms")
    assert "rho dx^2 t, not rho dx^3" in msg


def test_atom_style_sphere_default_mass(make_lmp):
    text = base().replace("atom_style atomic", "atom_style sphere").replace("mass * 2.5e-3\n", "")
    expect_error(make_lmp, text + PAIR + GRANITE + "run 0\n",
                 r"atom 1 \(type 1\) has mass 0\.5\d*, but its material and spacing give")


# ---- atoms lost through a fixed boundary --------------------------------------------

def test_atoms_lost_through_fixed_boundary(make_lmp):
    """The block moves as a whole out of a box with fixed ('f') boundaries: the message
    names the lost atoms, not a bond longer than the ghost cutoff."""
    text = base(boundary="f f p", box="-1 5 -1 5 -0.5 0.5").replace(
        "create_atoms 1 box", "region blk block 0 4 0 4 -0.5 0.5\ncreate_atoms 1 region blk")
    expect_error(make_lmp, text + PAIR + GRANITE +
                 "neighbor 0.3e-3 bin\nvelocity all set 200 0 0 units box\nfix nve all nve\n"
                 "timestep 5e-8\nthermo 100000\nrun 400\n",
                 r"pair gpd/bond: \d+ atoms were lost \(\d+ of 25 left\): they left the box through a "
                 r"non-periodic fixed boundary \('f'\).*boundary s or m\) or walls")
