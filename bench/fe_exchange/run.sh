#!/usr/bin/env bash
# FE partner at the limit: the shellfe partner's cost per coupling exchange against one solve with a factorised
# matrix of the same plates (PETSc's MatSolve per call), at 120 / 300 / 1200 elements per plate (in.hload's two
# plates, 6 x 20, 10 x 30, 20 x 60), for full Newton, the landed modified Newton (in.hload's tangent_reuse 10, a
# new tangent every exchange because the interface springs change) and the partner's new default (the tangent kept
# across exchanges and changed springs, -shell_tangent_reuse_persists, up to 100 iterations, refreshed when the
# convergence slows, and each exchange started from the last increment, -shell_predictor). All runs of one mesh side
# by side in one script run, one process at a time. fe_exchange (fe_exchange.cpp) replays the exchanges without the
# DEM: 30 exchanges pre-load the plates, 50 settle, then M exchanges of in.hload's interval are timed. Prints the
# tables and appends them to bench/results.md with the machine and date.
# usage: bench/fe_exchange/run.sh [build dir (build)] [exchanges M (100)] [-- extra fe_exchange options]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
build=${1:-$top/build}; M=${2:-100}
shift $(( $# > 2 ? 2 : $# )); [[ "${1:-}" == "--" ]] && shift
extra=("$@")
source "$top/scripts/env.sh"
exe="$build/bench/fe_exchange/fe_exchange"
[[ -x "$exe" ]] || { echo "no $exe: build first (cmake --build $build --target fe_exchange)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source "$here/plates_in.sh"  # plates_in FILE DIV_W DIV_H: in.hload's two plates
val() { tr ' ' '\n' <<<"$1" | grep "^$2=" | cut -d= -f2; }
py() { /usr/bin/python3 -c "$1"; }

declare -A modes=(
  [newton]="-shell_tangent_reuse 0"
  [before]="-shell_tangent_reuse 10 -shell_tangent_reuse_persists 0 -shell_predictor 0"
  [after]=""
)
order=(newton before after)
main_rows=""; detail_rows=""
for mesh in "6 20" "10 30" "20 60"; do
  read -r w h <<<"$mesh"
  ne=$((w * h))
  in="$work/plates_${w}x${h}.in"; plates_in "$in" "$w" "$h"
  # in.hload's linear solver for its small plates (PETSc LU); shellfe's default MUMPS (its own ordering) from 1200
  # elements per plate on
  if ((ne >= 1200)); then lin=(); else lin=(-shell_ksp_type preonly -shell_pc_type lu -shell_pc_factor_mat_solver_type petsc); fi
  declare -A out=()
  for m in "${order[@]}"; do
    # shellcheck disable=SC2086
    line=$("$exe" "$in" -exchanges "$M" -trace "$work/trace_${ne}_$m.csv" "${lin[@]}" ${modes[$m]} "${extra[@]}" | grep '^fe_exchange')
    out[$m]=$line
    echo "$ne elements per plate, $m: $line"
  done
  # the limit: one solve with the factorised matrix of these plates (MatSolve per call, over all runs of the mesh)
  lim=$(py "print(min(float(x) for x in '''$(for m in "${order[@]}"; do val "${out[$m]}" ms_matsolve; done)'''.split()))")
  dev() {  # largest relative deviation of the head reaction from full Newton over the timed exchanges
    py "
import csv
a=[float(r['head_reaction_x_N']) for r in csv.DictReader(open('$work/trace_${ne}_newton.csv'))]
b=[float(r['head_reaction_x_N']) for r in csv.DictReader(open('$work/trace_${ne}_$1.csv'))]
s=max(abs(x) for x in a)
print(f'{max(abs(x-y) for x,y in zip(a,b))/s:.1e}')"
  }
  tb=$(val "${out[before]}" ms_per_exchange); ta=$(val "${out[after]}" ms_per_exchange); tn=$(val "${out[newton]}" ms_per_exchange)
  main_rows+="| $ne | $(val "${out[after]}" dofs) | $lim | $tn ($(py "print(f'{$tn/$lim:.0f}')")) | $tb ($(py "print(f'{$tb/$lim:.0f}')")) | $ta ($(py "print(f'{$ta/$lim:.1f}')")) | $(py "print(f'{$tb/$ta:.1f}')") | $(dev before) / $(dev after) |"$'\n'
  for m in "${order[@]}"; do
    o=${out[$m]}
    t=$(val "$o" ms_per_exchange); tt=$(val "$o" ms_tangent_per_exchange); tf=$(val "$o" ms_force_per_exchange); tk=$(val "$o" ms_linear_per_exchange)
    detail_rows+="| $ne | $m | $t | $(val "$o" newton_per_exchange) | $(val "$o" tangents_per_exchange) | $(val "$o" factorisations_per_exchange) | $tt | $tf | $tk | $(py "print(f'{$t-$tt-$tf-$tk:.3f}')") | $(val "$o" ms_tangent) | $(val "$o" ms_force) | $(val "$o" ms_factor) | $(val "$o" ms_matsolve) |"$'\n'
  done
done
cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
machine="$(uname -n), ${DSPILE_CORES:-$(nproc)} cores ($(lscpu | awk -F: '/^CPU\(s\)/{gsub(/ /,"",$2); print $2}') CPUs), $cpu"
table="### FE partner per exchange (bench/fe_exchange/run.sh), $(date -u '+%F %H:%M UTC') on $machine
in.hload's two plates (0.5 mm aluminium, 60 x 200 mm, clamped bottoms, heads fixed-guided and tied in X, 50 kPa
air pressure), static nonlinear (co-rotational), tol 1e-8; fe_exchange replays the partner's exchanges without the
DEM: 30 exchanges pre-load the plates (head to 3 mm), 50 of in.hload's interval (50 x 4e-6 s, head +10 um each)
settle, then $M more are timed, with synthetic sand forces and interface stiffnesses (fe_exchange.cpp: +-2 % noise
per node and exchange, the sand's elastic answer to the last move). Linear solver: PETSc LU at 120 / 300 elements
per plate (in.hload's), MUMPS at 1200. The limit is one solve with the factorised matrix of the same plates
(PETSc's MatSolve per call). Times in ms per exchange, in brackets the ratio to the limit; before = the landed
modified Newton with in.hload's tangent_reuse 10 (a new tangent every exchange: the interface springs change;
-shell_tangent_reuse 10 -shell_tangent_reuse_persists 0 -shell_predictor 0), after = the partner's new default
(tangent kept across exchanges up to 100 iterations, refreshed when the residual falls by less than 4x in an
iteration, each exchange started from the last increment); full Newton = -shell_tangent_reuse 0. The last column is
the largest deviation of the head reaction from full Newton's over the timed exchanges, relative to its largest
value (Newton tol 1e-8 on the residual).

| elements per plate | dofs | limit: one factorised solve [ms] | full Newton [ms] (/ limit) | before [ms] (/ limit) | after [ms] (/ limit) | before / after | head reaction vs full Newton: before / after |
|---|---|---|---|---|---|---|---|
$main_rows
Where one exchange goes (ms per exchange; tangent = finite-difference element tangents and their assembly,
force = element internal forces, KSP = factorisation + solves with their residual checks; other = the rest of the
Newton loop and the partner's own work: springs, predictor, contact face, velocities, reactions; per call: one
tangent, one internal force, one numeric factorisation, one MatSolve):

| elements per plate | run | ms per exchange | Newton iterations | tangents | factorisations | tangent | force | KSP | other | per call: tangent | force | factor | MatSolve |
|---|---|---|---|---|---|---|---|---|---|---|---|---|---|
$detail_rows"
echo "$table"
echo "$table" >> "$top/bench/results.md"
