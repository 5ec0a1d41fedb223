#!/usr/bin/env bash
# GPD against a LAMMPS of your own, built with Open MPI (the cluster path).
#
#   bash tools/own_lammps.sh            # build everything, run all tests on both GPD builds
#   bash tools/own_lammps.sh --build    # build only (prints how to use the result)
#   bash tools/own_lammps.sh --env plugin|intree   # print the shell settings of one build
#
# What it does (idempotent; a second run reuses what is built):
#  1. Debian packages: cmake g++ make libeigen3-dev libgtest-dev libopenmpi-dev openmpi-bin
#     python3-venv curl xz-utils.
#  2. The LAMMPS 4 Feb 2025 source, as Debian ships it (orig tarball of the source package
#     lammps 20250204+dfsg.1, suite trixie), from the Debian archive named in this machine's
#     own apt configuration; the SHA256 is checked.  Nothing is installed from trixie.
#  3. LAMMPS built with this machine's Open MPI (PLUGIN PERI MACHDYN OPENMP, shared library,
#     Python module installed into a venv) into a cache outside the clone:
#        ${GPD_LAMMPS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gpd-lammps}/<version>-<hash>/
#     <hash> covers the CMake options, compiler, MPI and Python versions.
#  4. GPD from this clone, two ways, under build-openmpi/ in the clone:
#       plugin/   gpdplugin.so built against the cached LAMMPS (CMake, -DLAMMPS_DIR=...)
#       intree/   LAMMPS rebuilt with GPD compiled in (-D PKG_GPD=on): lmp and liblammps
#                 carry the gpd styles, no plugin at all.  The LAMMPS tree used is a
#                 symlink copy of the cached source whose src/GPD points at this clone's
#                 src/GPD; only LAMMPS's cmake/CMakeLists.txt is patched (package list).
#  5. Tests (default --tests all): ctest of the core once, then pytest unittest/python on
#     each build, with GPD_LMP / GPD_MPIRUN / LD_LIBRARY_PATH / LAMMPS_PLUGIN_PATH set.
#     --tests subset runs a subset on both builds (the golden results, test_mpi, test_restart,
#     test_drivers, test_static, test_pwave, test_patch, test_energy, test_interface and the
#     restart and MPI tests of test_damage and test_friction; CI uses it); --tests none builds
#     only.
#
# Environment: GPD_JOBS (build jobs, default nproc), GPD_LAMMPS_CACHE (cache root),
#   GPD_DEBIAN_MIRROR (archive URL; default: first Debian archive in /etc/apt/sources.list*),
#   GPD_PYTEST_ARGS (extra pytest arguments).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

# ---- what is built --------------------------------------------------------------
LMP_DATE="20250204"                                # LAMMPS 4 Feb 2025
LMP_TREE="lammps-4Feb2025"                          # top directory of the tarball
DEB_ORIG="lammps_20250204+dfsg.1.orig.tar.xz"
DEB_ORIG_SHA256="3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7"
DEB_POOL="pool/main/l/lammps"
DEB_PKGS=(cmake g++ make libeigen3-dev libgtest-dev libopenmpi-dev openmpi-bin python3-venv
          curl xz-utils)
PY_PINS=("numpy==2.3.5" "matplotlib==3.10.8" "pytest==8.4.2")
LMP_OPTIONS=(
  -D CMAKE_BUILD_TYPE=Release
  -D BUILD_MPI=on -D BUILD_OMP=on -D BUILD_SHARED_LIBS=on
  -D PKG_PLUGIN=on -D PKG_PERI=on -D PKG_MACHDYN=on -D DOWNLOAD_EIGEN3=no -D PKG_OPENMP=on
  -D BUILD_TOOLS=off -D DOWNLOAD_POTENTIALS=off -D ENABLE_TESTING=off
  -D LAMMPS_INSTALL_RPATH=off
)
MPICXX=/usr/bin/mpicxx.openmpi
MPIRUN=/usr/bin/mpirun.openmpi

JOBS="${GPD_JOBS:-$(nproc 2>/dev/null || echo 2)}"
CACHE_ROOT="${GPD_LAMMPS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gpd-lammps}"
mkdir -p "$CACHE_ROOT"; CACHE_ROOT="$(cd "$CACHE_ROOT" && pwd)"
OUT="$ROOT/build-openmpi"
LOG="$OUT/own_lammps.log"

MODE=all
TESTS=all
while [ $# -gt 0 ]; do
  case "$1" in
    --build) TESTS=none ;;
    --tests) TESTS="$2"; shift ;;
    --tests=*) TESTS="${1#--tests=}" ;;
    --env) MODE=env; ENV_WHICH="$2"; shift ;;
    -h|--help) sed -n "2,36p" "$0"; exit 0 ;;
    *) echo "own_lammps.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$TESTS" in all|subset|none) ;; *) echo "--tests all|subset|none" >&2; exit 2 ;; esac

mkdir -p "$OUT"
[ "$MODE" = env ] || : > "$LOG"
T0=$SECONDS
say()  { printf '[own-lammps] %s\n' "$*"; }
die()  { printf '[own-lammps] ERROR: %s\n' "$*" >&2; exit 1; }
run() {
  local what="$1"; shift
  local t=$SECONDS
  say "$what"
  printf '\n===== %s\n$ %s\n' "$what" "$*" >> "$LOG"
  if ! "$@" >> "$LOG" 2>&1; then
    printf '[own-lammps] ERROR: %s failed; last lines of %s:\n' "$what" "$LOG" >&2
    tail -n 40 "$LOG" >&2
    exit 1
  fi
  say "  ... $((SECONDS - t)) s"
}

# ---- 1. Debian packages ---------------------------------------------------------
deb_installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
if [ "$MODE" != env ]; then
  missing=()
  for p in "${DEB_PKGS[@]}"; do deb_installed "$p" || missing+=("$p"); done
  if [ "${#missing[@]}" -gt 0 ]; then
    [ "$(id -u)" -eq 0 ] || die "missing Debian packages (${missing[*]}); run as root or install them"
    export DEBIAN_FRONTEND=noninteractive
    run "apt-get update" apt-get update
    run "apt-get install ${missing[*]}" apt-get install -y --no-install-recommends "${missing[@]}"
  else
    say "Debian packages present"
  fi
fi
[ -x "$MPICXX" ] || die "$MPICXX missing (Debian package libopenmpi-dev)"

# ---- cache key --------------------------------------------------------------------
key_text() {
  printf '%s\n' "$LMP_DATE" "$DEB_ORIG_SHA256" "${LMP_OPTIONS[*]}" "${PY_PINS[*]}"
  "$MPICXX" --showme:version 2>&1
  g++ -dumpfullversion 2>&1
  python3 --version 2>&1
}
KEY="$LMP_DATE-$(key_text | sha256sum | cut -c1-12)"
CACHE="$CACHE_ROOT/$KEY"
SRC="$CACHE_ROOT/src/$LMP_TREE"
PREFIX="$CACHE/prefix"
VENV="$CACHE/venv"
PLUGIN_BUILD="$OUT/plugin"
INTREE="$OUT/intree"

print_env() {   # shell settings that make one build usable by hand
  local which="$1" prefix venv
  case "$which" in
    plugin) prefix="$PREFIX"; venv="$VENV" ;;
    intree) prefix="$INTREE/prefix"; venv="$INTREE/venv" ;;
    *) die "--env plugin|intree" ;;
  esac
  echo "export PATH=\"$prefix/bin:$venv/bin:\$PATH\""
  echo "export LD_LIBRARY_PATH=\"$prefix/lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}\""
  echo "export PYTHONPATH=\"$ROOT/python\${PYTHONPATH:+:\$PYTHONPATH}\""
  echo "export GPD_LMP=\"$prefix/bin/lmp\" GPD_MPIRUN=\"$MPIRUN\""
  if [ "$which" = plugin ]; then
    echo "export LAMMPS_PLUGIN_PATH=\"$PLUGIN_BUILD\""
  else
    echo "unset LAMMPS_PLUGIN_PATH"
  fi
  if [ "$(id -u)" -eq 0 ]; then
    echo "export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  fi
}
if [ "$MODE" = env ]; then print_env "$ENV_WHICH"; exit 0; fi

mkdir -p "$CACHE_ROOT/src" "$CACHE"
# one run at a time per cache entry (two clones may share the cache)
exec 9> "$CACHE/.lock"
flock 9

# ---- 2. LAMMPS source --------------------------------------------------------------
debian_mirror() {
  if [ -n "${GPD_DEBIAN_MIRROR:-}" ]; then echo "$GPD_DEBIAN_MIRROR"; return; fi
  # deb822 .sources files: the URIs of a stanza whose Suites are a Debian release
  # (not -security); one-line format: "deb URI suite ..."
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'BEGIN{RS=""; FS="\n"}
         { uri=""; suites=""; types=""
           for (i = 1; i <= NF; i++) {
             if ($i ~ /^URIs:/)   { uri = $i;    sub(/^URIs:[ \t]*/, "", uri); sub(/[ \t].*/, "", uri) }
             if ($i ~ /^Suites:/) { suites = $i }
             if ($i ~ /^Types:/)  { types = $i }
           }
           if (uri != "" && types ~ /deb/ && suites ~ /(bookworm|trixie|sid|stable|testing)/ \
               && suites !~ /security/ && uri ~ /debian\/?$/) { print uri; exit }
         }' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk '$1 ~ /^deb(-src)?$/ { u = $2; if ($2 ~ /^\[/) { for (i = 2; i <= NF; i++) if ($i ~ /\]$/) { u = $(i+1); break } }
           if (u ~ /debian\/?$/ && $0 !~ /security/) { print u; exit } }' "$f"
  done
}
TARBALL="$CACHE_ROOT/src/$DEB_ORIG"
if [ ! -f "$TARBALL" ]; then
  MIRROR="$(debian_mirror | head -n 1)"
  [ -n "$MIRROR" ] || die "no Debian archive found in /etc/apt/sources.list*; set GPD_DEBIAN_MIRROR"
  run "download $DEB_ORIG (Debian source package lammps, suite trixie)" \
    curl -fsSL --retry 3 -o "$TARBALL.part" "${MIRROR%/}/$DEB_POOL/$DEB_ORIG"
  echo "$DEB_ORIG_SHA256  $TARBALL.part" | sha256sum -c --quiet - >> "$LOG" 2>&1 \
    || { rm -f "$TARBALL.part"; die "SHA256 of $DEB_ORIG does not match"; }
  mv "$TARBALL.part" "$TARBALL"
else
  say "LAMMPS source tarball cached"
fi
if [ ! -f "$SRC/src/version.h" ]; then
  rm -rf "$SRC.part"; mkdir -p "$SRC.part"
  run "unpack $DEB_ORIG" tar -C "$SRC.part" --strip-components=1 -xJf "$TARBALL"
  grep -q '"4 Feb 2025"' "$SRC.part/src/version.h" || die "unexpected LAMMPS version in $DEB_ORIG"
  mv "$SRC.part" "$SRC"
fi

# ---- 3. LAMMPS with Open MPI (cached) -------------------------------------------------
make_venv() {   # make_venv DIR: venv with the test packages
  local dir="$1"
  if [ ! -x "$dir/bin/python" ]; then
    run "venv $dir" python3 -m venv "$dir"
  fi
  if ! "$dir/bin/python" -c 'import numpy, matplotlib, pytest' >/dev/null 2>&1; then
    run "pip install ${PY_PINS[*]}" env PIP_DISABLE_PIP_VERSION_CHECK=1 \
      "$dir/bin/python" -m pip install --quiet "${PY_PINS[@]}"
  fi
}
# build_lammps SOURCE BUILD PREFIX VENV EXTRA-CMAKE-ARGS...
build_lammps() {
  local src="$1" build="$2" prefix="$3" venv="$4"; shift 4
  make_venv "$venv"
  run "configure LAMMPS ($(basename "$build"))" \
    cmake -S "$src/cmake" -B "$build" "${LMP_OPTIONS[@]}" "$@" \
      -D CMAKE_CXX_COMPILER=g++ -D MPI_CXX_COMPILER="$MPICXX" \
      -D CMAKE_INSTALL_PREFIX="$prefix" -D Python_EXECUTABLE="$venv/bin/python"
  run "build LAMMPS ($(basename "$build"), -j$JOBS; several minutes)" cmake --build "$build" -j "$JOBS"
  run "install LAMMPS into $prefix" cmake --install "$build"
  run "install the LAMMPS Python module into $venv" cmake --build "$build" --target install-python
}
if [ -f "$CACHE/.done" ]; then
  say "LAMMPS $LMP_DATE with Open MPI cached: $CACHE"
else
  T1=$SECONDS
  build_lammps "$SRC" "$CACHE/build" "$PREFIX" "$VENV"
  echo "LAMMPS $LMP_DATE, Open MPI $("$MPICXX" --showme:version 2>&1), built in $((SECONDS - T1)) s" > "$CACHE/.done"
  say "LAMMPS cached in $CACHE ($((SECONDS - T1)) s)"
fi

# ---- 4a. GPD as a plugin --------------------------------------------------------------
run "configure GPD plugin against $PREFIX" \
  cmake -S "$ROOT" -B "$PLUGIN_BUILD" -D CMAKE_BUILD_TYPE=Release \
    -D LAMMPS_DIR="$PREFIX/lib/cmake/LAMMPS" -D MPI_CXX_COMPILER="$MPICXX" \
    -D GPD_BUILD_TESTS=ON
run "build GPD plugin (-j$JOBS)" cmake --build "$PLUGIN_BUILD" -j "$JOBS"
[ -f "$PLUGIN_BUILD/gpdplugin.so" ] || die "no gpdplugin.so in $PLUGIN_BUILD"

# ---- 4b. GPD compiled into LAMMPS (PKG_GPD) --------------------------------------------
# A LAMMPS tree of symlinks to the cached source, with src/GPD -> this clone's sources
# (every src/GPD/*.cpp, *.h and core/ except the plugin entry point) and a patched copy of
# cmake/CMakeLists.txt that knows the package GPD; cmake/Modules/Packages/GPD.cmake comes
# from this repository (cmake/PKG_GPD.cmake).
ISRC="$INTREE/lammps"
if [ ! -f "$ISRC/cmake/.gpd-patched" ] || [ "$(cat "$ISRC/cmake/.gpd-patched")" != "$SRC" ]; then
  rm -rf "$ISRC"; mkdir -p "$INTREE"
  run "symlink copy of the LAMMPS source" cp -rs "$SRC" "$ISRC"
  rm -f "$ISRC/cmake/CMakeLists.txt"
  sed -e 's/^set(STANDARD_PACKAGES$/set(STANDARD_PACKAGES\n  GPD/' \
      -e 's/^foreach(PKG_WITH_INCL KSPACE /foreach(PKG_WITH_INCL GPD KSPACE /' \
      "$SRC/cmake/CMakeLists.txt" > "$ISRC/cmake/CMakeLists.txt"
  grep -q '^  GPD$' "$ISRC/cmake/CMakeLists.txt" && grep -q 'PKG_WITH_INCL GPD ' "$ISRC/cmake/CMakeLists.txt" \
    || die "could not add GPD to the package lists of $SRC/cmake/CMakeLists.txt"
  echo "$SRC" > "$ISRC/cmake/.gpd-patched"
fi
rm -f "$ISRC/cmake/Modules/Packages/GPD.cmake"
cp "$ROOT/cmake/PKG_GPD.cmake" "$ISRC/cmake/Modules/Packages/GPD.cmake"
rm -rf "$ISRC/src/GPD"; mkdir -p "$ISRC/src/GPD"
for f in "$ROOT"/src/GPD/*.cpp "$ROOT"/src/GPD/*.h; do
  case "$(basename "$f")" in gpdplugin.cpp|lammpsplugin_abi.h) continue ;; esac
  ln -s "$f" "$ISRC/src/GPD/"
done
ln -s "$ROOT/src/GPD/core" "$ISRC/src/GPD/core"
mkdir -p "$INTREE/build"
if [ ! -f "$INTREE/build/CMakeCache.txt" ]; then
  say "in-tree build: a full LAMMPS compile with GPD (several minutes)"
fi
T1=$SECONDS
build_lammps "$ISRC" "$INTREE/build" "$INTREE/prefix" "$INTREE/venv" -D PKG_GPD=on
# the shipped material files where the package looks: beside liblammps.so (as beside the
# plugin), for lmp in prefix/lib and for the Python module's own copy of liblammps.so
PYLMP="$("$INTREE/venv/bin/python" -c 'import lammps, os; print(os.path.dirname(lammps.__file__))')"
for d in "$INTREE/prefix/lib" "$PYLMP"; do
  mkdir -p "$d/potentials"
  cp "$ROOT"/potentials/*.gpd "$d/potentials/"
done
INTREE_TIME=$((SECONDS - T1))
LD_LIBRARY_PATH="$INTREE/prefix/lib" "$INTREE/prefix/bin/lmp" -h > "$OUT/intree-lmp-h.txt" 2>&1 || true
grep -q 'gpd/bond' "$OUT/intree-lmp-h.txt" || die "in-tree lmp -h does not list gpd/bond (see $OUT/intree-lmp-h.txt)"
say "in-tree lmp -h lists: $(grep -o 'gpd/[a-z]*' "$OUT/intree-lmp-h.txt" | sort -u | tr '\n' ' ')"

say "built in $((SECONDS - T0)) s (in-tree LAMMPS+GPD $INTREE_TIME s)"
if [ "$TESTS" = none ]; then
  say "use a build by hand:  eval \"\$(bash tools/own_lammps.sh --env plugin)\"   (or intree)"
  exit 0
fi

# ---- 5. tests -----------------------------------------------------------------------
status=0
run_suite() {   # run_suite NAME WHICH PYTEST-ARGS...
  local name="$1" which="$2"; shift 2
  local t=$SECONDS rc
  say "pytest on the $name build: $*"
  set +e
  (
    eval "$(print_env "$which")"
    export OMP_NUM_THREADS=1
    cd "$ROOT"
    if [ "$which" = plugin ]; then py="$VENV/bin/python"; else py="$INTREE/venv/bin/python"; fi
    "$py" -m pytest -q -p no:cacheprovider ${GPD_PYTEST_ARGS:-} "$@"
  ) 2>&1 | tee "$OUT/pytest-$which.log"
  rc=${PIPESTATUS[0]}
  set -e
  say "pytest on the $name build: exit $rc, $((SECONDS - t)) s"
  [ "$rc" -eq 0 ] || status=1
}

say "ctest (core GoogleTest suite, build $PLUGIN_BUILD)"
if ! ctest --test-dir "$PLUGIN_BUILD" --output-on-failure -j "$JOBS" > "$OUT/ctest.log" 2>&1; then
  tail -n 30 "$OUT/ctest.log"; status=1
fi
tail -n 3 "$OUT/ctest.log"

SUBSET=(unittest/python/test_golden.py unittest/python/test_mpi.py unittest/python/test_restart.py
        unittest/python/test_drivers.py unittest/python/test_static.py unittest/python/test_pwave.py
        unittest/python/test_patch.py unittest/python/test_energy.py unittest/python/test_interface.py
        unittest/python/test_continuation.py unittest/python/test_impact.py unittest/python/test_fragments.py
        unittest/python/test_damage.py::test_restart_in_the_middle_of_cracking
        unittest/python/test_damage.py::test_mpi_same_broken_bonds
        unittest/python/test_friction.py::test_restart_during_sliding)
if [ "$TESTS" = all ]; then
  run_suite "Open MPI plugin" plugin unittest/python
  run_suite "Open MPI in-tree" intree unittest/python
else
  # the golden results (written with the wheel) and the MPI, restart and physics tests
  run_suite "Open MPI plugin (subset: golden, MPI, restart, physics)" plugin "${SUBSET[@]}"
  run_suite "Open MPI in-tree (subset: golden, MPI, restart, physics)" intree "${SUBSET[@]}"
fi

# ---- 6. the MPI test scenes on the wheel and on both Open MPI builds ---------------------
if [ -x "$ROOT/.venv/bin/python" ] && "$ROOT/.venv/bin/python" -c 'import lammps_gpd' >/dev/null 2>&1; then
  t=$SECONDS
  CMP="$OUT/compare"; rm -rf "$CMP"
  say "MPI scenes (test_mpi.py, 1 and 2 ranks) on the wheel, the plugin and the in-tree build"
  set +e
  (
    unset GPD_LMP GPD_MPIRUN GPD_MPIRUN_FLAGS LAMMPS_PLUGIN_PATH GPD_PLUGIN
    export OMP_NUM_THREADS=1 PATH="$ROOT/.venv/bin:$PATH"
    "$ROOT/.venv/bin/python" tools/compare_builds.py run wheel "$CMP"
  ) >> "$LOG" 2>&1 \
  && ( eval "$(print_env plugin)"; export OMP_NUM_THREADS=1
       "$VENV/bin/python" tools/compare_builds.py run openmpi-plugin "$CMP" ) >> "$LOG" 2>&1 \
  && ( eval "$(print_env intree)"; export OMP_NUM_THREADS=1
       "$INTREE/venv/bin/python" tools/compare_builds.py run openmpi-intree "$CMP" ) >> "$LOG" 2>&1 \
  && "$VENV/bin/python" tools/compare_builds.py diff "$CMP" wheel | tee "$OUT/compare.txt"
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" -ne 0 ]; then
    say "comparison with the wheel FAILED (see $LOG)"; status=1
  fi
  say "comparison: $((SECONDS - t)) s"
else
  say "no wheel set-up (.venv of tools/setup.sh): comparison with the wheel skipped"
fi

say "total $((SECONDS - T0)) s"
exit "$status"
