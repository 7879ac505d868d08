#!/usr/bin/env bash
# Coupling-overhead benchmark (goal: coupled >= 0.9 of rigid): DEM throughput of the horizontal loading test's
# loading stage with the plates coupled to shellfe against the same run with the plates as rigid meshes, and how the
# time per exchange grows with the plate mesh (elements per plate: 120, 300 = the paper's, 1200, 4800).
# The specimen is in.hload's with the Toyoura PSD scaled 36x and N = 2000 (which fill the box at the test's
# porosity at that scale, as 10000 do at 21x; a smaller, coarser specimen), loaded to d_end; the preparation is the same in
# every run and not timed (LIGGGHTS' last "Loop time" is
# the loading stage's). fix shell/couple and shellfe report where the coupling time went (gather, partner wait,
# FE solves). Prints a table and appends it to bench/results.md with the machine and date.
# usage: bench/coupling_overhead.sh [N (2000)] [d_end m (0.003)] [ranks (2)] [meshes ("6x20 10x30 20x60 40x120")]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
N=${1:-2000}; d_end=${2:-0.003}; np=${3:-2}; meshes=${4:-6x20 10x30 20x60 40x120}
work=$(mktemp -d)
run() {  # name plates div_w div_h [more lmp arguments]
  local out="$work/$1"; mkdir -p "$out"
  (cd "$top/inputs" && mpirun -np "$np" "$top/build/lmp" -in in.hload -var out "$out" -var plates "$2" \
     -var N "$N" -var psd toyoura_psd_x36 -var d_end "$d_end" -var n_vtk 1 -var n_out 20 \
     -var div_w "$3" -var div_h "$4" -var shellfe "$top/build/shellfe/shellfe" -log "$out/log.liggghts" \
     "${@:5}" > "$out/stdout" 2>&1) || echo "run $1 failed: $(grep -m1 ERROR "$out/stdout")"
}
loop_time() { grep "^Loop time" "$1" | tail -1 | awk '{print $4}'; }
steps_of() { grep "^Loop time" "$1" | tail -1 | awk '{print $9}'; }
run rigid rigid 6 20
t_rigid=$(loop_time "$work/rigid/log.liggghts"); steps=$(steps_of "$work/rigid/log.liggghts")
rows="| rigid meshes | - | $t_rigid | $(python3 -c "print(f'{$N*$steps/$t_rigid:.4g}')") | 1 | - | - |"$'\n'
# Fine meshes: a particle then has hundreds of triangles within reach, more than in.hload's neighbour `one` (200)
# allows ("mesh neighbor list overflow"). Every mesh uses in.hload's own linear solver (PETSc LU, RCM ordering):
# shellfe's MUMPS, which this script used from 1200 elements per plate on, stops there with "factorization failed:
# singular system" in the coupled run (its null-pivot detection, ICNTL(24); the same on commit cf1647f's binaries,
# 2026-12-21), while PETSc's LU solves it.
for mesh in $meshes; do
  w=${mesh%x*}; h=${mesh#*x}
  name="shell_${w}x${h}"
  extra=()
  if ((w * h >= 1200)); then
    extra=(-var neigh_one 2000 -var neigh_page 100000)
  fi
  run "$name" shell "$w" "$h" "${extra[@]}"
  t=$(loop_time "$work/$name/log.liggghts" || true)
  if [[ -z "$t" || "$(steps_of "$work/$name/log.liggghts")" != "$steps" ]]; then
    rows+="| coupled to shellfe | $((w * h)) | failed: $(grep -m1 -o 'ERROR.*' "$work/$name/stdout" | cut -c1-120) | | | | |"$'\n'
    continue
  fi
  wait_ms=$(grep -o "partner wait [0-9.]* s ([0-9.]* ms" "$work/$name/stdout" | tail -1 | awk '{print $5}' | tr -d '(' || true)
  fe_ms=$(grep -o "FE solves [0-9.]* s ([0-9.]* ms" "$work/$name/stdout" | tail -1 | awk '{print $5}' | tr -d '(' || true)
  rows+="| coupled to shellfe | $((w * h)) | $t | $(python3 -c "print(f'{$N*$steps/$t:.4g}')") | $(python3 -c "print(f'{$t_rigid/$t:.3f}')") | ${wait_ms:-?} | ${fe_ms:-?} |"$'\n'
done
machine="$(uname -n), ${DSPILE_CORES:-$(nproc)} cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
table="### coupling overhead, $(date -u +%F) on $machine
in.hload loading stage, N = $N (Toyoura x36), $steps steps to $d_end m, $np DEM ranks + 1 shellfe process,
coupling every 50 steps

| plates | elements per plate | loop time [s] | particle-steps/s | throughput / rigid (goal >= 0.9) | partner wait per exchange [ms] | FE solve per exchange [ms] |
|---|---|---|---|---|---|---|
$rows"
echo "$table"
echo "$table" >> "$here/results.md"
rm -rf "$work"
