#!/usr/bin/env bash
# Set up (tools/setup.sh), then run the flagship example and plot its result.
# Outputs go to examples/frictional_flaw/run/ (ignored by git); the committed
# log.frictional_flaw and frictional_flaw.png next to the input are the reference results.
# Change the variables below when the flagship example changes.
set -euo pipefail

EXAMPLE_DIR="examples/frictional_flaw"   # relative to the repo root
INPUT="in.frictional_flaw"
LOGFILE="log.frictional_flaw"
PLOT="plot.py"
FIGURE="frictional_flaw.png"
NP="${GPD_NP:-2}"                     # MPI ranks (GPD_NP=1 tools/run_flagship.sh for serial)

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

bash "$ROOT/tools/setup.sh"

export PATH="$ROOT/.venv/bin:$PATH"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
RUN="$ROOT/$EXAMPLE_DIR/run"
mkdir -p "$RUN"
cd "$RUN"

echo "[flagship] $EXAMPLE_DIR/run: lmp -in ../$INPUT -log $LOGFILE (np=$NP)"
T0=$SECONDS
if [ "$NP" -gt 1 ]; then
  "$ROOT/.venv/bin/mpirun" -np "$NP" "$ROOT/.venv/bin/lmp" -in "../$INPUT" -log "$LOGFILE"
else
  "$ROOT/.venv/bin/lmp" -in "../$INPUT" -log "$LOGFILE"
fi
echo "[flagship] LAMMPS finished in $((SECONDS - T0)) s"

echo "[flagship] python ../$PLOT"
MPLBACKEND="${MPLBACKEND:-Agg}" "$ROOT/.venv/bin/python" "../$PLOT"
echo "[flagship] done: $EXAMPLE_DIR/run/{$LOGFILE,$FIGURE,frictional_flaw.txt,frictional_flaw.dump}"
echo "[flagship] reference results to compare with: $EXAMPLE_DIR/$LOGFILE, $EXAMPLE_DIR/$FIGURE"
