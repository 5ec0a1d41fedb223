#!/usr/bin/env bash
# Set up (tools/setup.sh), then run the core GoogleTest suite (ctest) and the
# Python/LAMMPS tests (pytest unittest/python, which includes the docs build with zero
# warnings and the check of the equation numbers cited in the code: test_docs.py).
# Exit non-zero if any fails.
#
# pytest runs verbosely: each test is printed when it starts, long ones print a line every
# GPD_HEARTBEAT seconds (default 30), and the 15 slowest are listed at the end.
# GPD_TIMEOUT_FACTOR=3 (default 1) stretches every wall-clock timeout of the tests by 3, for a
# slow or busy machine.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

bash "$ROOT/tools/setup.sh"

# lmp, mpirun, python of the venv first
export PATH="$ROOT/.venv/bin:$PATH"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export GPD_REQUIRE_DOCS=1         # the docs test must build, not skip
T0=$SECONDS

status=0

echo "[tests] ctest (core GoogleTest suite)"
if ! ctest --test-dir "$ROOT/build" --output-on-failure -j "${GPD_JOBS:-$(nproc 2>/dev/null || echo 2)}"; then
  echo "[tests] ctest FAILED" >&2
  status=1
fi

echo "[tests] pytest unittest/python"
if [ -d "$ROOT/unittest/python" ]; then
  set +e
  "$ROOT/.venv/bin/python" -m pytest -v --durations=15 "$ROOT/unittest/python"
  rc=$?
  set -e
  if [ "$rc" -eq 5 ]; then
    echo "[tests] pytest: no Python tests collected (not an error)"
  elif [ "$rc" -ne 0 ]; then
    echo "[tests] pytest FAILED (exit $rc)" >&2
    status=1
  fi
else
  echo "[tests] no unittest/python directory; skipping pytest"
fi

echo "[tests] finished in $((SECONDS - T0)) s (GPD_TIMEOUT_FACTOR=${GPD_TIMEOUT_FACTOR:-1})"
if [ "$status" -eq 0 ]; then
  echo "[tests] all test suites passed"
else
  echo "[tests] some test suites FAILED" >&2
fi
exit "$status"
