#!/usr/bin/env bash
# Set up (tools/setup.sh), then run the flagship example and plot its result.
# Change the variables below when the flagship example changes.
set -euo pipefail

EXAMPLE_DIR="examples/frictional_flaw"   # relative to the repo root
INPUT="in.frictional_flaw"
LOGFILE="log.frictional_flaw"
PLOT="plot.py"
NP="${GPD_NP:-2}"                     # MPI ranks (GPD_NP=1 tools/run_flagship.sh for serial)

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

bash "$ROOT/tools/setup.sh"

export PATH="$ROOT/.venv/bin:$PATH"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
cd "$ROOT/$EXAMPLE_DIR"

echo "[flagship] $EXAMPLE_DIR: lmp -in $INPUT -log $LOGFILE (np=$NP)"
T0=$SECONDS
if [ "$NP" -gt 1 ]; then
  "$ROOT/.venv/bin/mpirun" -np "$NP" "$ROOT/.venv/bin/lmp" -in "$INPUT" -log "$LOGFILE"
else
  "$ROOT/.venv/bin/lmp" -in "$INPUT" -log "$LOGFILE"
fi
echo "[flagship] LAMMPS finished in $((SECONDS - T0)) s"

echo "[flagship] python $PLOT"
MPLBACKEND="${MPLBACKEND:-Agg}" "$ROOT/.venv/bin/python" "$PLOT"
echo "[flagship] done"
