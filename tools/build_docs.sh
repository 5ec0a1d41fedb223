#!/usr/bin/env bash
# Build the HTML pages of doc/ with Sphinx: bash tools/build_docs.sh [OUTDIR]
# (default build/docs/html).  Offline, and with -W: any warning fails the build -- among them
# an equation or section cited in src/, unittest/, doc/, examples/, bench/, python/ or
# tools/ that doc/theory.rst does not have, and a figure that a page names but that does
# not exist (doc/_ext/gpd_docs.py).  Sphinx is pinned in tools/setup.sh; if the venv lacks
# it, setup runs first.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/build/docs/html}"
VPY="$ROOT/.venv/bin/python"

if ! { [ -x "$VPY" ] && "$VPY" -c 'import sphinx' >/dev/null 2>&1; }; then
  bash "$ROOT/tools/setup.sh"
fi

echo "[docs] sphinx $("$VPY" -c 'import sphinx; print(sphinx.__version__)'): doc/ -> $OUT"
T0=$SECONDS
"$VPY" -m sphinx -b html -E -W --keep-going -n -q -j 1 \
  -d "$(dirname "$OUT")/doctrees" "$ROOT/doc" "$OUT"
echo "[docs] done in $((SECONDS - T0)) s, no warnings: $OUT/index.html"
