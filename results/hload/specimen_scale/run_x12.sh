#!/usr/bin/env bash
# The specimen of the main job prepared at a finer particle scale (Toyoura x12: 53594 particles fill the same
# 60 x 60 x 160 mm box at the porosity that 10000 particles x21 do), loading cut to 0.2 mm of rigid plates: only
# the stresses before loading are read (specimen_stress.csv, centre_stress.csv). The time step is scaled with the
# particle size (dt ~ sqrt(m / kn) ~ r: 4e-6 s x 12 / 21). About 40 min on 2 cores.
# usage: results/hload/specimen_scale/run_x12.sh OUT_DIR
set -euo pipefail
top=$(cd "$(dirname "$0")/../../.." && pwd)
source "$top/scripts/env.sh"
out=${1:?output folder}
mkdir -p "$out"
cd "$top/inputs"
mpirun -np 2 "$top/build/lmp" -in in.hload -var out "$out" -var shellfe "$top/build/shellfe/shellfe" \
  -var plates rigid -var psd toyoura_psd_x12 -var N 53594 -var dt 2.29e-6 -var d_end 0.0002 -var n_vtk 1 \
  -log "$out/log.liggghts"
