#!/usr/bin/env bash
# Grain shape between walls (issue: close the loop on the corrected model, "particle shape must be represented by
# more than rolling friction"): in.triaxial_walls with two-sphere clumps (-var shape clump) against its spheres,
# 4000 grains, Table 1's law (rolling friction 0.2 kept), to 15 % axial strain; results/triaxial/README.md reports
# them.
#   results/triaxial/run_shape.sh [RUNDIR] [JOBS]   (RUNDIR default results/triaxial/runs_shape; JOBS runs side by
#   side, default 2; CSVs are what is kept)
# The runs read a copy of inputs/ taken at the start, so that editing the inputs meanwhile cannot reach them
# (LIGGGHTS reads its input file as it goes).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
source "$ROOT/scripts/env.sh"
RUNDIR=${1:-$HERE/runs_shape}
JOBS=${2:-2}
mkdir -p "$RUNDIR"
SNAP="$RUNDIR/inputs_snapshot"
rm -rf "$SNAP" && cp -r "$ROOT/inputs" "$SNAP"
run() {  # name, then -var pairs
  local name=$1; shift
  local d="$RUNDIR/$name"
  [[ -e "$d/done" ]] && return 0
  mkdir -p "$d"
  local t=$SECONDS
  (cd "$SNAP" && mpirun -np 1 "$ROOT/build/lmp" -in in.triaxial_walls -var out "$d" -var N 4000 -var n_vtk 1 "$@" \
      -log "$d/log.lammps" > "$d/screen.txt" 2>&1) || true
  grep -q "triaxial done" "$d/screen.txt" && echo "$((SECONDS - t))" > "$d/done"
  echo "$name: $(grep 'after confinement: porosity' "$d/screen.txt") ($((SECONDS - t)) s)"
}
cases=(
  "clump1.3 -var shape clump -var clump_aspect 1.3 -var fric_prep 0.10"
  "clump1.5 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.10"
  "clump1.5_fric_prep_0.30 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.30"
  "clump1.5_fric_prep_0.60 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.60"
  # the packing scatter of aspect 1.5 at the same preparation
  "clump1.5_seed_15485863 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.10 -var seed 15485863"
  "clump1.5_seed_49979687 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.10 -var seed 49979687"
  # the measured specimen's porosity (e0.3 = 0.658: 0.397); aspect 1.5 without rolling resistance (shape in its
  # place)
  "clump1.5_fric_prep_0.25 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.25"
  "clump1.5_rfric_0 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.10 -var rfric 0.0"
  # aspect 1.5 with a stiffer contact (Emod x4, the closure catalog's contact_stiffness; half the time step)
  "clump1.5_emod_1e8 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.10 -var emod 1.0e8 -var dt 1.25e-6"
  # near the measured specimen's relative density (Dr 86 % of each assembly's own range, below)
  "clump1.5_fric_prep_0.03 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.03"
  "clump1.3_fric_prep_0.03 -var shape clump -var clump_aspect 1.3 -var fric_prep 0.03"
  # each assembly's densest and loosest states between walls (preparation friction 0 and 0.5, the preparation
  # only), for its own relative density
  "range/clump_fp0.0 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.0 -var eps_end 0.0001 -var n_out 1"
  "range/clump_fp0.5 -var shape clump -var clump_aspect 1.5 -var fric_prep 0.5 -var eps_end 0.0001 -var n_out 1"
  "range/sphere_fp0.0 -var fric_prep 0.0 -var eps_end 0.0001 -var n_out 1"
  "range/sphere_fp0.5 -var fric_prep 0.5 -var eps_end 0.0001 -var n_out 1"
  # spheres between walls at the same preparation, the two other packings
  "sphere_seed_15485863 -var fric_prep 0.10 -var seed 15485863"
  "sphere_seed_49979687 -var fric_prep 0.10 -var seed 49979687"
)
i=0
for c in "${cases[@]}"; do
  # shellcheck disable=SC2086
  run $c &
  i=$((i + 1))
  (( i % JOBS == 0 )) && wait
done
wait
