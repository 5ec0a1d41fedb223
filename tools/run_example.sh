#!/usr/bin/env bash
# Run one example in its run folder and plot it:
#   bash tools/run_example.sh CASE [lmp arguments ...]      e.g. elastic_wave, stick_slip
# runs examples/CASE/in.CASE in examples/CASE/run/ (git ignores it; the committed logs and
# figures next to the input are the reference results and are never overwritten), with the log
# run/log.CASE, on GPD_NP ranks (default 1), then, if the example has a plot.py, runs it there.
# Needs tools/setup.sh first (tools/run_flagship.sh does both for the flagship).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CASE="${1:?usage: tools/run_example.sh CASE [lmp arguments ...]}"
shift
DIR="$ROOT/examples/$CASE"
[ -f "$DIR/in.$CASE" ] || { echo "[example] no examples/$CASE/in.$CASE" >&2; exit 1; }
[ -x "$ROOT/.venv/bin/lmp" ] || { echo "[example] no .venv: run bash tools/setup.sh first" >&2; exit 1; }
NP="${GPD_NP:-1}"

export PATH="$ROOT/.venv/bin:$PATH"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
mkdir -p "$DIR/run"
cd "$DIR/run"

echo "[example] examples/$CASE/run: lmp -in ../in.$CASE -log log.$CASE $* (np=$NP)"
T0=$SECONDS
if [ "$NP" -gt 1 ]; then
  mpirun -np "$NP" lmp -in "../in.$CASE" -log "log.$CASE" "$@"
else
  lmp -in "../in.$CASE" -log "log.$CASE" "$@"
fi
echo "[example] LAMMPS finished in $((SECONDS - T0)) s"
if [ -f "$DIR/plot.py" ]; then
  echo "[example] python ../plot.py"
  MPLBACKEND="${MPLBACKEND:-Agg}" python "$DIR/plot.py"
fi
echo "[example] outputs in examples/$CASE/run/ (references: examples/$CASE/log.* and *.png)"
