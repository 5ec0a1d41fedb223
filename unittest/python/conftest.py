"""pytest fixtures for the GPD for LAMMPS Python tests.

* ``make_lmp``: factory for LAMMPS instances (``lammps(cmdargs=['-log', ..., '-screen',
  'none'])``), closed at the end of the test.  The plugin comes from the installed
  ``lammps_gpd`` package (auto-loaded, no ``plugin load`` line); only if the
  environment variable GPD_PLUGIN is set does the factory issue
  ``plugin load $GPD_PLUGIN`` (developer convenience, see gpdtest.py).
* ``testrock``: factory writing a one-material file ``testrock`` in tmp_path.

Progress: with ``-v`` (as tools/run_tests.sh runs it) each test's name is printed when it
starts and its result when it ends, with its duration if it took 5 s or more; a test still
running prints a line every GPD_HEARTBEAT seconds (default 30; 0 turns it off).  Timeouts of
child processes scale with GPD_TIMEOUT_FACTOR (gpdtest.scaled_timeout).

Run from the repository root:  ``.venv/bin/python -m pytest unittest/python``.
"""

import os
import sys
import threading
import time

import pytest

import gpdtest

SLOW_TEST = 5.0      # s: a passing test at least this long shows its duration


def _heartbeat_seconds():
    try:
        return float(os.environ.get("GPD_HEARTBEAT", "30"))
    except ValueError:
        return 30.0


def _terminal_writer(config):
    """A function writing a line to the terminal past pytest's output capture (None: quiet)."""
    if config.get_verbosity() < 1:
        return None
    capman = config.pluginmanager.getplugin("capturemanager")
    fd = getattr(getattr(getattr(capman, "_global_capturing", None), "out", None), "targetfd_save", None)
    if fd is None:                                   # no fd capture (-s): stdout is the terminal
        def write(text):
            sys.__stdout__.write(text)
            sys.__stdout__.flush()
        return write
    return lambda text: os.write(fd, text.encode())


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """While a test runs, print a line every GPD_HEARTBEAT seconds."""
    every = _heartbeat_seconds()
    stop = threading.Event()
    write = _terminal_writer(item.config)
    if write is not None and every > 0:
        t0 = time.monotonic()

        def beat():
            while not stop.wait(every):
                write(f"\n    ... still running, {time.monotonic() - t0:.0f} s\n{item.nodeid} ")

        threading.Thread(target=beat, daemon=True).start()
    try:
        yield
    finally:
        stop.set()


def pytest_report_teststatus(report, config):
    """PASSED (12 s) for a test of SLOW_TEST seconds or more (verbose mode)."""
    if report.when == "call" and report.passed and report.duration >= SLOW_TEST:
        return "passed", ".", (f"PASSED ({report.duration:.0f} s)", {"green": True})
    return None


@pytest.fixture
def make_lmp():
    created = []

    def factory(log=None):
        lmp = gpdtest.new_lammps(log)
        created.append(lmp)
        return lmp

    yield factory
    for lmp in created:
        lmp.close()


@pytest.fixture
def testrock(tmp_path):
    counter = [0]

    def factory(**kw):
        counter[0] += 1
        return gpdtest.write_material(tmp_path / f"mat{counter[0]}.gpd", **kw)

    return factory
