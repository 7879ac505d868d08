#!/usr/bin/env bash
# Mesh convergence of the coupled horizontal loading test: the load at 6 and 15 mm for 120 / 300 / 1200 elements
# per sheet pile (div_w x div_h = 6 x 20, 10 x 30, 20 x 60), everything else in.hload's defaults except the size
# given here (default: 2000 particles of the PSD scaled 36x, which fill the box at the porosity as 10000 x21 do, 1 DEM rank,
# because 1200 elements per pile cost minutes of FE time per run at full size).
# usage: results/hload/mesh/run_mesh.sh OUT [N PSD]      then summarize: see results/hload/README.md
set -euo pipefail
top=$(cd "$(dirname "$0")/../../.." && pwd)
source "$top/scripts/env.sh"
out=${1:?usage: run_mesh.sh OUT [N PSD]}; N=${2:-2000}; psd=${3:-toyoura_psd_x36}
# DSPILE_MESHES: the meshes to run (e.g. one per shell, side by side); DSPILE_LMP, DSPILE_SHELLFE: other binaries
for mesh in ${DSPILE_MESHES:-6x20 10x30 20x60}; do
  w=${mesh%x*}; h=${mesh#*x}; d="$out/mesh_${mesh}"
  [ -f "$d/done" ] && continue
  mkdir -p "$d"
  (cd "$top/inputs" && mpirun -np 1 "${DSPILE_LMP:-$top/build/lmp}" -in in.hload -var out "$d" -var N "$N" -var psd "$psd" \
     -var div_w "$w" -var div_h "$h" -var n_vtk 1 -var shellfe "${DSPILE_SHELLFE:-$top/build/shellfe/shellfe}" -log "$d/log.liggghts" \
     -screen /dev/null)
  touch "$d/done"
  "$DSPILE_PYTHON" "$top/results/hload/summarize.py" "$d" --markdown "$((w * h)) ($mesh)"
done
