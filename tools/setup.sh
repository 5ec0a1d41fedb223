#!/usr/bin/env bash
# Set up the GPD for LAMMPS development environment (idempotent).
#
#  * Debian packages: cmake g++ make libeigen3-dev libgtest-dev (+ python3-venv)
#  * .venv/ at the repo root with pinned lammps[mpi] wheel, scikit-build-core,
#    numpy, matplotlib, pytest, and sphinx (+ its theme) for tools/build_docs.sh
#  * pip install --no-build-isolation .   (builds and installs gpdplugin.so)
#  * CMake build of the core GoogleTest suite (and the plugin) in build/
#
# Runs from any directory.  Output of pip/cmake goes to build/setup.log; each step prints
# what it does, a line every 30 s while it runs, and how long it took.
# Environment: GPD_PYTHON (python used to create .venv, default python3),
#              GPD_JOBS (parallel build jobs, default nproc).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

# ---- pinned versions -------------------------------------------------------
LAMMPS_VERSION="2025.7.22.4.0"
PY_PINS=(
  "lammps[mpi]==$LAMMPS_VERSION"
  "mpich==5.0.2"
  "scikit-build-core==0.11.6"
  "numpy==2.3.5"
  "matplotlib==3.10.8"
  "pytest==8.4.2"
  "sphinx==9.0.4"
  "alabaster==1.0.0"
  "docutils==0.22.4"
  "pygments==2.21.0"
)
DEB_PKGS=(cmake g++ make libeigen3-dev libgtest-dev)

VENV="$ROOT/.venv"
BUILD="$ROOT/build"
LOG="$BUILD/setup.log"
JOBS="${GPD_JOBS:-$(nproc 2>/dev/null || echo 2)}"
PYTHON="${GPD_PYTHON:-python3}"

mkdir -p "$BUILD"
: > "$LOG"
T0=$SECONDS

say()  { printf '[setup] %s\n' "$*"; }
die()  { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }
trap 'rc=$?; printf "[setup] FAILED (line %s, exit %s); log: %s\n" "$LINENO" "$rc" "$LOG" >&2' ERR

# run DESCRIPTION CMD... : log output, print progress and the time taken, show the log tail
# on failure
run() {
  local what="$1"; shift
  local t0=$SECONDS next=30 pid
  say "$what ..."
  printf '\n===== %s\n$ %s\n' "$what" "$*" >> "$LOG"
  "$@" >> "$LOG" 2>&1 &
  pid=$!
  while kill -0 "$pid" 2>/dev/null; do
    sleep 1
    if [ $((SECONDS - t0)) -ge "$next" ]; then
      say "  ... still at it ($((SECONDS - t0)) s; details in build/setup.log)"
      next=$((next + 30))
    fi
  done
  if ! wait "$pid"; then
    printf '[setup] ERROR: %s failed after %s s; last lines of %s:\n' "$what" "$((SECONDS - t0))" "$LOG" >&2
    tail -n 40 "$LOG" >&2
    exit 1
  fi
  say "  done in $((SECONDS - t0)) s"
}

# ---- Debian packages -------------------------------------------------------
deb_installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

missing=()
for p in "${DEB_PKGS[@]}"; do
  deb_installed "$p" || missing+=("$p")
done
if [ ! -x "$VENV/bin/python" ]; then
  if ! command -v "$PYTHON" >/dev/null 2>&1; then
    [ "$PYTHON" = python3 ] || die "GPD_PYTHON=$PYTHON not found"
    missing+=(python3 python3-venv)
  elif ! "$PYTHON" -c 'import venv, ensurepip' >/dev/null 2>&1; then
    # Debian's python3 needs python3-venv for `python3 -m venv`
    missing+=(python3-venv)
  fi
fi
if [ "${#missing[@]}" -gt 0 ]; then
  command -v apt-get >/dev/null 2>&1 || die "missing packages ${missing[*]} and no apt-get"
  [ "$(id -u)" -eq 0 ] || die "missing Debian packages (${missing[*]}); run as root or install them"
  export DEBIAN_FRONTEND=noninteractive
  run "apt-get update" apt-get update
  run "apt-get install ${missing[*]}" apt-get install -y --no-install-recommends "${missing[@]}"
else
  say "Debian packages present"
fi

# ---- virtual environment ---------------------------------------------------
if [ -x "$VENV/bin/python" ] && ! "$VENV/bin/python" -c 'import sys' >/dev/null 2>&1; then
  say "removing broken $VENV"
  rm -rf "$VENV"
fi
if [ ! -x "$VENV/bin/python" ]; then
  run "create venv .venv ($("$PYTHON" --version 2>&1))" "$PYTHON" -m venv "$VENV"
fi
VPY="$VENV/bin/python"
export PIP_DISABLE_PIP_VERSION_CHECK=1

# all pins satisfied?  (cheap check, avoids pip resolver round trips)
pins_ok() {
  "$VPY" - "${PY_PINS[@]}" <<'EOF'
import sys
from importlib import metadata
for pin in sys.argv[1:]:
    name, want = pin.split("==")
    name = name.split("[")[0]
    try:
        have = metadata.version(name)
    except metadata.PackageNotFoundError:
        sys.exit(1)
    if have != want:
        sys.exit(1)
EOF
}
if pins_ok; then
  say "pinned Python packages present"
else
  run "pip install pinned packages (lammps wheel, mpich, scikit-build-core, numpy, matplotlib, pytest, sphinx); about 1-2 min on a fresh machine" \
    "$VPY" -m pip install --quiet "${PY_PINS[@]}"
fi

# ---- plugin via pip (incremental build dir build/wheel) --------------------
run "pip install --no-build-isolation . (compile gpdplugin.so; about 1 min the first time)" \
  "$VPY" -m pip install --no-build-isolation --no-deps --quiet \
    --config-settings=build-dir=build/wheel "$ROOT"
PLUGIN_DIR="$("$VPY" -c 'import lammps_gpd; print(lammps_gpd.plugin_dir())' 2>>"$LOG")" \
  || die "lammps_gpd not importable after install (see $LOG)"
[ -f "$PLUGIN_DIR/gpdplugin.so" ] || die "gpdplugin.so missing in $PLUGIN_DIR"
say "plugin installed: $PLUGIN_DIR/gpdplugin.so"

# ---- CMake build: core tests (+ plugin) ------------------------------------
run "cmake configure build/" \
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
    -DGPD_BUILD_PLUGIN=ON -DGPD_BUILD_TESTS=ON -DPython3_EXECUTABLE="$VPY"
run "cmake build build/ (-j$JOBS: core library, GoogleTest suite, plugin; about 1 min the first time)" \
  cmake --build "$BUILD" -j "$JOBS"

trap - ERR
say "done in $((SECONDS - T0)) s (venv .venv, build build/, log build/setup.log)"
