"""Shared helpers for the GPD for LAMMPS Python tests (imported by the test files).

Nothing here knows a machine path.  LAMMPS is found as ``from lammps import lammps``
and the plugin is auto-loaded by the installed ``lammps_gpd`` package (entry point
``lammps.plugins``).  Developer convenience: if the environment variable
``GPD_PLUGIN`` names a ``gpdplugin.so``, every LAMMPS instance / input made here
starts with ``plugin load $GPD_PLUGIN`` (CI never sets it).  Do not combine
GPD_PLUGIN with an installed lammps_gpd: LAMMPS then keeps the auto-loaded plugin
and ignores the explicit load.

Timeouts: every wall-clock limit of a child process (``run_lmp`` and the ``subprocess.run``
calls of the tests) goes through ``scaled_timeout``, which multiplies it by the environment
variable GPD_TIMEOUT_FACTOR (default 1).  On a slow or busy machine run e.g.
``GPD_TIMEOUT_FACTOR=3 bash tools/run_tests.sh``.

Scenes are built in SI units on a square (2D) or simple cubic (3D) lattice of
spacing ``dx``; particle mass is ``rho * dx**dim`` so that the particle volume
m/rho is dx^2 (2D, per unit thickness) or dx^3 (3D).
"""

import math
import os
import pathlib
import re
import shlex
import subprocess
import sys
import weakref

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
ROCK_FILE = REPO / "potentials" / "rock.gpd"   # the shipped material library
BIN = pathlib.Path(sys.executable).parent         # lmp, mpirun of this Python's venv
GPD_PLUGIN = os.environ.get("GPD_PLUGIN") or None

TIMEOUT_FACTOR_VARIABLE = "GPD_TIMEOUT_FACTOR"


def timeout_factor():
    """The factor GPD_TIMEOUT_FACTOR (> 0, default 1) applied to every wall-clock timeout."""
    text = os.environ.get(TIMEOUT_FACTOR_VARIABLE, "").strip() or "1"
    try:
        factor = float(text)
    except ValueError:
        raise ValueError(f"{TIMEOUT_FACTOR_VARIABLE}={text!r} is not a number") from None
    if not factor > 0.0:
        raise ValueError(f"{TIMEOUT_FACTOR_VARIABLE}={text!r} must be positive")
    return factor


def scaled_timeout(seconds):
    """A wall-clock limit of `seconds` on an idle 2-core machine, times GPD_TIMEOUT_FACTOR."""
    return None if seconds is None else seconds * timeout_factor()


# Launchers of the subprocess tests.  Defaults: lmp and mpirun of this Python's venv (the
# pip wheel set-up).  Another LAMMPS (tools/own_lammps.sh, a cluster build):
#   GPD_LMP          lmp executable (path, or a name looked up on PATH)
#   GPD_MPIRUN       mpirun / mpiexec
#   GPD_MPIRUN_FLAGS extra mpirun flags, split like a shell (replaces the defaults below)
# With Open MPI the harness adds --oversubscribe (tests run 4 ranks on 2 cores) and, as
# root, --allow-run-as-root, unless GPD_MPIRUN_FLAGS is set.
GPD_LMP = os.environ.get("GPD_LMP") or str(BIN / "lmp")
GPD_MPIRUN = os.environ.get("GPD_MPIRUN") or (
    str(BIN / "mpirun") if (BIN / "mpirun").exists() else "mpirun")

DATE_LINE = "# DATE: 2026-12-13 UNITS: {units} CONTRIBUTOR: test"


def _preload_mpi():
    """Make a bare ``lammps()`` work with the mpich wheel.

    The installed lammps_gpd does this when ``import lammps`` loads its entry
    point; without it (GPD_PLUGIN development setup) do the same here: load the
    mpich wheel's libmpi.so.12 with RTLD_GLOBAL.
    """
    try:
        import lammps_gpd  # noqa: F401  (preloads libmpi)
        return
    except ImportError:
        pass
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        from importlib import metadata

        for f in metadata.files("mpich") or []:
            if f.name == "libmpi.so.12":
                ctypes.CDLL(os.path.realpath(str(f.locate())), mode=ctypes.RTLD_GLOBAL)
                return
    except Exception:
        pass


_preload_mpi()
from lammps import lammps  # noqa: E402  (after the MPI preload)
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR  # noqa: E402,F401


def _full_error_text():
    """Give the Python module of LAMMPS 4 Feb 2025 the whole error message.

    Its ``lammps._lammps_exception`` reads the last error into a 100-byte buffer, so the
    exception text stops after 99 characters (later versions read the whole message); the
    C library keeps it all.  Only that version's property is replaced, by one reading up
    to 4096 bytes; the tests then match GPD's full messages on any LAMMPS.
    """
    import inspect

    prop = getattr(lammps, "_lammps_exception", None)
    try:
        src = inspect.getsource(prop.fget)
    except (AttributeError, OSError, TypeError):
        return False
    if "create_string_buffer(100)" not in src:
        return False
    from ctypes import create_string_buffer
    try:
        from lammps.core import MPIAbortException
    except ImportError:
        MPIAbortException = Exception

    def _lammps_exception(self):
        sb = create_string_buffer(4096)
        error_type = self.lib.lammps_get_last_error_message(self.lmp, sb, 4096)
        msg = sb.value.decode(errors="replace").strip()
        return MPIAbortException(msg) if error_type == 2 else Exception(msg)

    lammps._lammps_exception = property(_lammps_exception)
    return True


ERROR_TEXT_PATCHED = _full_error_text()
_OPEN = weakref.WeakSet()      # LAMMPS instances made by new_lammps


# ----------------------------------------------------------------------------
# LAMMPS instances and inputs
# ----------------------------------------------------------------------------

def plugin_header():
    """Input lines that load the plugin (only for the GPD_PLUGIN developer setup)."""
    return f"plugin load {GPD_PLUGIN}\n" if GPD_PLUGIN else ""


def new_lammps(log=None):
    """A LAMMPS instance, no screen output; log to ``log`` (a path) or none."""
    lmp = lammps(cmdargs=["-log", str(log) if log else "none", "-screen", "none", "-nocite"])
    if GPD_PLUGIN:
        lmp.command(f"plugin load {GPD_PLUGIN}")
    if not lmp.has_style("pair", "gpd/bond"):
        others = [x for x in _OPEN if getattr(x, "lmp", None) and x.has_style("pair", "gpd/bond")]
        lmp.close()
        if others:
            # LAMMPS 4 Feb 2025 registers a plugin's styles in the first LAMMPS instance
            # only; a second instance open at the same time gets none (later versions give
            # them to every instance; 22 Jul 2025 does)
            pytest.skip("needs LAMMPS newer than 4 Feb 2025 (22 Jul 2025 has it) or GPD "
                        "compiled into LAMMPS: on this LAMMPS a plugin's styles reach only the "
                        "first of several LAMMPS instances open at the same time")
        raise RuntimeError("pair style gpd/bond is not loaded: install the package "
                           "(tools/setup.sh, then use .venv/bin/python) or set GPD_PLUGIN "
                           "to a gpdplugin.so; with another LAMMPS set LAMMPS_PLUGIN_PATH to "
                           "the directory of gpdplugin.so (the LAMMPS log says why a load failed)")
    _OPEN.add(lmp)
    return lmp


def subprocess_env():
    """Environment for child processes: this venv's bin first; no potentials override."""
    env = dict(os.environ)
    env["PATH"] = str(BIN) + os.pathsep + env.get("PATH", "")
    env.pop("LAMMPS_POTENTIALS", None)
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


_MPIRUN_FLAGS = None


def mpirun_flags():
    """Flags given to every mpirun: GPD_MPIRUN_FLAGS, else what this MPI needs here."""
    global _MPIRUN_FLAGS
    if _MPIRUN_FLAGS is None:
        if "GPD_MPIRUN_FLAGS" in os.environ:
            _MPIRUN_FLAGS = shlex.split(os.environ["GPD_MPIRUN_FLAGS"])
        else:
            try:
                out = subprocess.run([GPD_MPIRUN, "--version"], capture_output=True, text=True,
                                     timeout=60, env=subprocess_env())
                text = out.stdout + out.stderr
            except (OSError, subprocess.SubprocessError):
                text = ""
            flags = []
            if "Open MPI" in text or "OpenRTE" in text or "Open RTE" in text:
                flags.append("--oversubscribe")
                if hasattr(os, "geteuid") and os.geteuid() == 0:
                    flags.append("--allow-run-as-root")
            _MPIRUN_FLAGS = flags
    return list(_MPIRUN_FLAGS)


def mpirun_command(nprocs):
    """``[mpirun, flags..., -np, N]`` for the selected MPI launcher."""
    return [GPD_MPIRUN] + mpirun_flags() + ["-np", str(nprocs)]


def run_lmp(input_file, cwd, nprocs=1, timeout=300, variables=None, env=None):
    """Run ``lmp -in input_file`` (or ``mpirun -np N lmp ...``) in cwd, with ``-var name value``
    for each item of ``variables`` and the extra environment variables ``env``; return the
    result.  The launchers are GPD_LMP and
    GPD_MPIRUN (see the top of this file); `timeout` (s) is scaled by GPD_TIMEOUT_FACTOR
    (scaled_timeout)."""
    cmd = [GPD_LMP, "-in", str(input_file), "-log", "log.lammps", "-nocite"]
    for name, value in (variables or {}).items():
        cmd += ["-var", name, str(value)]
    if nprocs > 1:
        cmd = mpirun_command(nprocs) + cmd
    child_env = subprocess_env()
    child_env.update(env or {})
    return subprocess.run(cmd, cwd=str(cwd), env=child_env, capture_output=True,
                          text=True, timeout=scaled_timeout(timeout))


# ----------------------------------------------------------------------------
# materials
# ----------------------------------------------------------------------------

def run_on_ranks(tmp_path, text, ranks=(1, 2), timeout=300):
    """Run the input `text` in tmp_path/np<N> with N ranks for each N; returns
    {N: (workdir, subprocess result, log text)}, each run checked to have exited with 0."""
    runs = {}
    for nprocs in ranks:
        wd = pathlib.Path(tmp_path) / f"np{nprocs}"
        wd.mkdir()
        (wd / "in.ranks").write_text(text)
        res = run_lmp("in.ranks", wd, nprocs=nprocs, timeout=timeout)
        log = (wd / "log.lammps").read_text() if (wd / "log.lammps").exists() else ""
        assert res.returncode == 0, f"np {nprocs} failed:\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}"
        runs[nprocs] = (wd, res, log)
    return runs


def write_material(path, name="testrock", rho=2500.0, E=50e9, nu=0.2, units="si",
                   strength="100e6 10 1 0.5", extra_lines=()):
    """Write a one-material file in the rock.gpd format and return its path."""
    lines = [DATE_LINE.format(units=units),
             f"{name} {rho!r} {E!r} {nu!r} {strength}"]
    lines += list(extra_lines)
    path = pathlib.Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def lame(E, nu, dim=3, plane="strain"):
    """(lambda, mu) of the law the pair uses; 2D plane stress uses lambda* = 2 lambda mu/(lambda + 2 mu)."""
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    if dim == 2 and plane == "stress":
        lam = 2.0 * lam * mu / (lam + 2.0 * mu)
    return lam, mu


def p_wave_speed(rho, E, nu, dim=3, plane="strain"):
    lam, mu = lame(E, nu, dim, plane)
    return math.sqrt((lam + 2.0 * mu) / rho)


def stable_dt(h, cp, hourglass=1.0, safety=0.3, vmax=0.0):
    """Stable step of doc/theory.rst eq. 15: C h / (c_p sqrt(1 + c_hg/4) + |v|max)."""
    return safety * h / (cp * math.sqrt(1.0 + 0.25 * hourglass) + vmax)


def svk_cauchy(A, E, nu):
    """Cauchy stress (3x3) of St Venant-Kirchhoff for the homogeneous 3x3 gradient A.

    sigma = A S A^T / det A with S = lambda tr(Eg) I + 2 mu Eg, Eg = (A^T A - I)/2.
    A 2D plane-strain state is A with A[2,2] = 1 and no out-of-plane shear.
    """
    lam, mu = lame(E, nu)
    Eg = 0.5 * (A.T @ A - np.eye(3))
    S = lam * np.trace(Eg) * np.eye(3) + 2.0 * mu * Eg
    return A @ S @ A.T / np.linalg.det(A)


def svk_energy_density(A, E, nu):
    lam, mu = lame(E, nu)
    Eg = 0.5 * (A.T @ A - np.eye(3))
    return 0.5 * lam * np.trace(Eg) ** 2 + mu * np.sum(Eg * Eg)


# ----------------------------------------------------------------------------
# scenes
# ----------------------------------------------------------------------------

def write_block_data(path, dim, n, dx=1e-3, periodic=(False, False, False)):
    """Data file of the same block as block_input, IDs in lattice order (x fastest).

    create_atoms numbers atoms per MPI rank, so the IDs (and the partner order of
    the bond sums) depend on the number of ranks; a data file makes them identical.
    """
    lines = ["LAMMPS data file: GPD test block", ""]
    idx = [range(k) for k in n[:dim]]
    pts = np.stack(np.meshgrid(*idx, indexing="ij"), axis=-1).reshape(-1, dim)
    pts = pts[np.lexsort(pts.T)]          # last coordinate slowest, x fastest
    lines += [f"{len(pts)} atoms", "1 atom types", ""]
    names = "xyz"
    for d in range(3):
        if d >= dim:
            lo, hi = -0.5 * dx, 0.5 * dx
        elif periodic[d]:
            lo, hi = 0.0, n[d] * dx
        else:
            lo, hi = -0.5 * dx, (n[d] - 0.5) * dx
        lines.append(f"{lo!r} {hi!r} {names[d]}lo {names[d]}hi")
    lines += ["", "Atoms # atomic", ""]
    for k, p in enumerate(pts):
        c = [repr(float(p[d] * dx)) for d in range(dim)] + ["0.0"] * (3 - dim)
        lines.append(f"{k + 1} 1 {' '.join(c)}")
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
    return path


def block_input(dim, n, material_file, material="testrock", dx=1e-3, rho=2500.0,
                periodic=(False, False, False), h_factor=1.5, pair_options="",
                ntypes=1, atom_modify="atom_modify map array", data_file=None):
    """LAMMPS commands for an n[0] x n[1] (x n[2]) block of particles of one type.

    Non-periodic directions are shrink-wrapped and hold exactly n[d] lattice
    planes; periodic directions have box length n[d]*dx (n[d] planes).  With
    data_file (from write_block_data) the atoms are read instead of created.
    """
    lat = "sq" if dim == 2 else "sc"
    bnd, lo_hi = [], []
    for d in range(dim):
        if periodic[d]:
            bnd.append("p")
            lo_hi.append(f"0 {n[d]}")
        else:
            bnd.append("s")
            lo_hi.append(f"0 {n[d] - 1}")
    if dim == 2:
        bnd.append("p")
        lo_hi.append("-0.5 0.5")
    mass = rho * dx ** dim
    mats = " ".join([material] * ntypes)
    if data_file:
        assert ntypes == 1
        make = f"read_data {data_file}"
    else:
        make = f"region box block {' '.join(lo_hi)}\ncreate_box {ntypes} box\ncreate_atoms 1 box"
    return f"""units si
dimension {dim}
boundary {' '.join(bnd)}
atom_style atomic
{atom_modify}
lattice {lat} {dx!r}
{make}
mass * {mass!r}
pair_style gpd/bond {h_factor * dx!r} {pair_options}
pair_coeff * * {material_file} {mats}
"""


def sorted_ids(lmp):
    """IDs of the local atoms (ghosts excluded) and the order that sorts them."""
    nlocal = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:nlocal], dtype=np.int64)
    return ids, np.argsort(ids)


def atom_array(lmp, name, dim=3):
    """Copy of a per-atom array (x, v, f, ...) ordered by atom ID (serial instance)."""
    ids, order = sorted_ids(lmp)
    a = np.array(lmp.numpy.extract_atom(name)[:len(ids)])
    if a.ndim == 2:
        a = a[:, :dim]
    return a[order].copy()


def compute_array(lmp, cid, ncols):
    """Copy of a per-atom compute (array or vector) ordered by atom ID."""
    ids, order = sorted_ids(lmp)
    if ncols == 1:
        a = np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_ATOM, LMP_TYPE_VECTOR))
    else:
        a = np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_ATOM, LMP_TYPE_ARRAY))
    return a[:len(ids)][order].copy()


def set_positions(lmp, xnew):
    """Overwrite positions (array ordered by ID, dim columns) in the serial instance."""
    ids, order = sorted_ids(lmp)
    assert len(ids) == len(xnew)
    x = lmp.numpy.extract_atom("x")
    dim = xnew.shape[1]
    x[order, :dim] = xnew


def impose_standing_wave(lmp, X, wavelength, strain=1e-5):
    """Displace the particles (reference positions X, ordered by ID) by u_x = a sin(k X_x),
    strain amplitude a k = strain; returns k, a and the mode shape sin(k X_x)."""
    k = 2.0 * math.pi / wavelength
    amp = strain / k
    shape = np.sin(k * X[:, 0])
    xnew = X.copy()
    xnew[:, 0] += amp * shape
    set_positions(lmp, xnew)
    return k, amp, shape


def zero_crossings(times, q):
    """Times at which the sampled amplitude q(t) crosses zero (linear interpolation, accurate at
    a crossing, where q has no curvature) and the mean half period between them."""
    crossings = [times[j] - q[j] * (times[j + 1] - times[j]) / (q[j + 1] - q[j])
                 for j in range(len(q) - 1) if q[j] == 0.0 or q[j] * q[j + 1] < 0.0]
    half_period = (crossings[-1] - crossings[0]) / (len(crossings) - 1) if len(crossings) > 1 else math.nan
    return crossings, half_period


def lattice_partners(X, dx, reach, box_cells=None):
    """Number of partners strictly closer than reach*dx of each lattice point.

    X are positions on a lattice of spacing dx; the count uses the integer lattice
    offsets, so pairs at exactly the cutoff (e.g. 3 dx for 2h = 3 dx, where the kernel
    weight is zero) are excluded without round-off ambiguity.  box_cells[d] is the
    periodic length in lattice cells (minimum image) or None.
    """
    idx = np.rint(np.asarray(X) / dx).astype(np.int64)
    d = idx[:, None, :] - idx[None, :, :]
    if box_cells is not None:
        for k, L in enumerate(box_cells):
            if L:
                d[:, :, k] -= L * np.rint(d[:, :, k] / L).astype(np.int64)
    r2 = np.sum(d * d, axis=2)
    np.fill_diagonal(r2, np.iinfo(np.int64).max)
    return np.sum(r2 < reach * reach, axis=1)


def read_dump(path):
    """Numeric columns of the (single-snapshot) dump written by write_dump custom."""
    lines = pathlib.Path(path).read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    return np.array([[float(w) for w in line.split()] for line in lines[k + 1:]])


def log_text(path):
    return pathlib.Path(path).read_text(errors="replace")


def thermo_rows(log, ncols):
    """The thermo rows of a LAMMPS log with ncols columns (step first), as an array."""
    rows = [line.split() for line in log.splitlines() if re.match(r"^\s+\d+\s+[-0-9.e]+\s", line)]
    return np.array([[float(w) for w in r] for r in rows if len(r) == ncols])


def expect_error(make_lmp, text, pattern):
    """Run `text` in a fresh instance; it must stop with an ERROR matching `pattern`."""
    lmp = make_lmp()
    with pytest.raises(Exception, match=pattern) as info:
        lmp.commands_string(text)
    assert "ERROR" in str(info.value)
    return str(info.value)
