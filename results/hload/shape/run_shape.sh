#!/usr/bin/env bash
# The candidates for the load curve's shape (results/hload/README.md, "Where the load goes"): in.hload at the
# reduced size of the mesh runs (2000 particles of the PSD scaled 36x, 300 elements per pile, 1 DEM rank, the same
# seed, so the same specimen), in.hload's defaults except the variables of each case. Each case's folder gets the
# run's CSVs; results/hload/shape/breakdown.py OUT... prints the sand's X force balance at 1-15 mm.
# usage: results/hload/shape/run_shape.sh OUT [CASE ...]    (cases: below; default all)
set -euo pipefail
top=$(cd "$(dirname "$0")/../../.." && pwd)
source "$top/scripts/env.sh"
out=${1:?usage: run_shape.sh OUT [CASE ...]}; shift
declare -A vars=(
  [defaults]=""
  [walls_frictionless]="-var fric_wall 0"
  [all_walls_frictionless]="-var fric_wall 0 -var fric_base 0"
  [plates_1mm]="-var t_plate 1.0e-3"
  [half_speed]="-var v_head 0.025"
  [bottoms_at_base]="-var ext_bottom 0"
  [plate_friction_0.3]="-var fric_plate 0.3"
  [bottoms_pinned]="-var plate_bottom pin"
  [bottoms_pinned_at_base]="-var plate_bottom pin -var ext_bottom 0"
  [heads_free]="-var head_rot free"
  [heads_free_bottoms_pinned]="-var head_rot free -var plate_bottom pin"
  [particles_bottoms_pinned]="-var head particles -var plate_bottom pin"
  [heads_free_ext_top_5mm]="-var head_rot free -var ext_top 0.005"
  [heads_free_ext_top_10mm]="-var head_rot free -var ext_top 0.010"
  [heads_free_ext_top_15mm]="-var head_rot free -var ext_top 0.015"
)
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(defaults walls_frictionless all_walls_frictionless plates_1mm half_speed bottoms_at_base plate_friction_0.3
  bottoms_pinned bottoms_pinned_at_base heads_free heads_free_bottoms_pinned particles_bottoms_pinned
  heads_free_ext_top_5mm heads_free_ext_top_10mm heads_free_ext_top_15mm)
for c in "${cases[@]}"; do
  [ -n "${vars[$c]+set}" ] || { echo "run_shape.sh: unknown case '$c' (allowed: ${!vars[*]})" >&2; exit 2; }
  d="$out/$c"
  [ -f "$d/done" ] && continue
  mkdir -p "$d"
  # shellcheck disable=SC2086
  (cd "$top/inputs" && mpirun -np 1 "${DSPILE_LMP:-$top/build/lmp}" -in in.hload -var out "$d" -var N 2000 \
     -var psd toyoura_psd_x36 -var n_vtk 1 -var shellfe "${DSPILE_SHELLFE:-$top/build/shellfe/shellfe}" ${vars[$c]} \
     -log "$d/log.liggghts" -screen /dev/null)
  touch "$d/done"
  "$DSPILE_PYTHON" "$top/results/hload/summarize.py" "$d" --markdown "$c"
done
