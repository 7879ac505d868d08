#!/usr/bin/env bash
# What else separates our Table 1 model from PFC's 42 / 27 deg (issue: the sand model must reproduce PFC):
# each candidate is one in.triaxial run (4000 particles, packing seed 32452843, to 15 % axial strain) that changes
# one thing against the calibrated run; results/triaxial/README.md reports them.
#   results/triaxial/run_gap.sh [RUNDIR] [GROUP]    (RUNDIR default results/triaxial/runs_gap; CSVs are what is kept)
#   GROUP: gap (default: density and cell size, to EPS_END = 15 %) or damping (local damping in the shearing only, on
#   one packing: written by the first run, read by the others; EPS_END 10 % unless set)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
source "$ROOT/scripts/env.sh"
RUNDIR=${1:-$HERE/runs_gap}
GROUP=${2:-gap}
case "$GROUP" in
  gap) EPS_END=${EPS_END:-0.15} ;;
  damping) EPS_END=${EPS_END:-0.10} ;;
  *) echo "run_gap.sh: GROUP '$GROUP' unknown (allowed: gap, damping)" >&2; exit 2 ;;
esac
mkdir -p "$RUNDIR"
run() {  # name, then -var pairs
  local name=$1; shift
  local d="$RUNDIR/$name"
  [[ -e "$d/done" ]] && return 0
  mkdir -p "$d"
  local t=$SECONDS
  (cd "$ROOT/inputs" && mpirun -np 1 "$ROOT/build/lmp" -in in.triaxial -var out "$d" -var N 4000 -var seed 32452843 \
      -var eps_end "$EPS_END" -var n_vtk 1 "$@" -log "$d/log.lammps" > "$d/screen.txt" 2>&1)
  grep -q "triaxial done" "$d/screen.txt" && echo "$((SECONDS - t))" > "$d/done"
  echo "$name: $(grep 'after confinement' "$d/screen.txt") ($((SECONDS - t)) s)"
}
if [[ "$GROUP" == damping ]]; then
  # Table 1's 0.5 during the preparation and the shearing; then the same packing (prepare read: the servo brings it
  # back to p_conf with the damping of the run, a few hundred steps) sheared with 0.2 / 0.5 / 0.8
  run damp_0.5 -var fric_prep 0.10
  for a in 0.2 0.5 0.8; do
    run "damp_${a}_read" -var fric_prep 0.10 -var prepare read -var packing "$RUNDIR/damp_0.5/packing.data" -var damp "$a"
  done
  exit 0
fi
# density: the paper's "Dr 90 %" read as the DEM assembly's own densest-loosest range, or the densest state
run fric_prep_0.00 -var fric_prep 0.0
run fric_prep_0.05 -var fric_prep 0.05
run fric_prep_0.03 -var fric_prep 0.03
# cell size: twice the particles
run n8000 -var fric_prep 0.10 -var N 8000
