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
source "$top/bench/lib/machine.sh"   # bench_machine
source "$here/lib/hload_run.sh"
N=${1:-2000}; d_end=${2:-0.003}; np=${3:-2}; meshes=${4:-6x20 10x30 20x60 40x120}
work=$(mktemp -d)
run() {  # name plates div_w div_h [more lmp arguments]
  hload_run "$work/$1" "$np" "$top/build" "$N" "$d_end" -var plates "$2" -var div_w "$3" -var div_h "$4" "${@:5}" ||
    echo "run $1 failed: $(grep -m1 ERROR "$work/$1/stdout")"
}
loop_time() { hload_loop_time "$1"; }
steps_of() { hload_loop_steps "$1"; }
run rigid rigid 6 20
t_rigid=$(loop_time "$work/rigid/log.liggghts"); steps=$(steps_of "$work/rigid/log.liggghts")
rows="| rigid meshes | - | $t_rigid | $(python3 -c "print(f'{$N*$steps/$t_rigid:.4g}')") | 1 | - | - |"$'\n'
# Fine meshes: a particle then has hundreds of triangles within reach, more than in.hload's neighbour `one` (200)
# allows ("mesh neighbor list overflow"). Every mesh uses in.hload's own linear solver (PETSc LU, RCM ordering).
# From 1200 elements per plate on this script once used shellfe's default MUMPS with
# -shell_pc_factor_mat_ordering_type nd, and that run stopped with "factorization failed: singular system": not a
# singular matrix nor the null-pivot detection, but MUMPS rejecting the PETSc ordering it was handed (INFOG(1) = -4,
# doc/shellfe.md "Linear solver"), which shellfe now refuses with a message. shellfe's defaults (MUMPS, its own
# ordering) ran the coupled 20x60 case to 3 mm (1 DEM rank, FE solve 157-252 ms per exchange, 2026-12-21; PETSc
# LU at 2 DEM ranks: 233 ms); not measured here against PETSc LU in one sitting, so the solver stays in.hload's.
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
  wait_ms=$(hload_partner_wait_ms "$work/$name/stdout")
  fe_ms=$(hload_fe_solve_ms "$work/$name/stdout")
  rows+="| coupled to shellfe | $((w * h)) | $t | $(python3 -c "print(f'{$N*$steps/$t:.4g}')") | $(python3 -c "print(f'{$t_rigid/$t:.3f}')") | ${wait_ms:-?} | ${fe_ms:-?} |"$'\n'
done
machine="$(bench_machine)"
table="### coupling overhead, $(date -u +%F) on $machine
in.hload loading stage, N = $N (Toyoura x36), $steps steps to $d_end m, $np DEM ranks + 1 shellfe process,
coupling every 50 steps

| plates | elements per plate | loop time [s] | particle-steps/s | throughput / rigid (goal >= 0.9) | partner wait per exchange [ms] | FE solve per exchange [ms] |
|---|---|---|---|---|---|---|
$rows"
echo "$table"
echo "$table" >> "$here/results.md"
rm -rf "$work"
