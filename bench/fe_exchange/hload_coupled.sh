#!/usr/bin/env bash
# The FE partner's cost per exchange in the main job's own coupling, side by side: in.hload's loading stage (its
# two plates of 10 x 30 elements, the paper's 300 per pile) on the reduced specimen of the closure set-up
# (2000 particles, Toyoura PSD x36), 2 DEM ranks + the spawned shellfe, to d_end. Three partner settings:
#   before         the tangent refreshed by new element tangents only (-shell_tangent_spring_refresh 0) and PETSc's
#                  default nested-dissection ordering for the LU (the landed code before 2026-12-21);
#   spring refresh a refresh after changed interface springs re-uses the last element tangents (shellfe's default);
#   after          spring refresh and reverse Cuthill-McKee ordering (in.hload's shellfe_opts).
# The runs alternate (before, spring refresh, after, before, ...) `repeats` times, so that a busy or drifting machine
# slows all three alike; the table gives the mean and the spread of each. The partner's PETSc log (-log_view) gives
# the element tangents, spring refreshes and factorisations per exchange. Prints the table and appends it to
# bench/results.md with the machine and date.
# usage: bench/fe_exchange/hload_coupled.sh [build dir (build)] [repeats (2)] [d_end m (0.003)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$top/build}" && pwd); repeats=${2:-2}; d_end=${3:-0.003}
source "$top/scripts/env.sh"
source "$top/bench/lib/hload_run.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lu="-shell_ksp_type preonly -shell_pc_type lu -shell_pc_factor_mat_solver_type petsc"
order=(before spring_refresh after)
declare -A opts=(
  [before]="$lu -shell_tangent_spring_refresh 0 -shell_pc_factor_mat_ordering_type nd"
  [spring_refresh]="$lu -shell_pc_factor_mat_ordering_type nd"
  [after]="$lu -shell_pc_factor_mat_ordering_type rcm"
)
declare -A fe wait loop tan spr fac load
for r in $(seq "$repeats"); do
  for m in "${order[@]}"; do
    out="$work/${m}_$r"
    hload_run "$out" 2 "$build" 2000 "$d_end" -var shellfe_opts "${opts[$m]} -log_view :$out/petsc_log.txt" ||
      { echo "run $m $r failed: $(grep -m1 ERROR "$out/stdout")"; exit 1; }
    nex=$(hload_exchanges "$out/stdout")
    count() { awk -v e="$1" '$1 == e {print $2; exit}' "$out/petsc_log.txt"; }
    fe[$m]+=" $(hload_fe_solve_ms "$out/stdout")"
    wait[$m]+=" $(hload_partner_wait_ms "$out/stdout")"
    loop[$m]+=" $(hload_loop_time "$out/stdout")"
    per_exchange() { local c; c=$(count "$1"); /usr/bin/python3 -c "print(${c:-0} / $nex)"; }
    tan[$m]+=" $(per_exchange ShellTangent)"
    spr[$m]+=" $(per_exchange ShellSpringRefresh)"
    fac[$m]+=" $(per_exchange MatLUFactorNum)"
    load[$m]+=" $(tail -1 "$out/load_displacement.csv" | cut -d, -f3)"
    echo "run $r, $m: FE $(echo ${fe[$m]} | awk '{print $NF}') ms per exchange, loop $(echo ${loop[$m]} | awk '{print $NF}') s"
  done
done
stat() {  # mean +- half range of the numbers given
  /usr/bin/python3 -c "
v=[float(x) for x in '$1'.split()]
m=sum(v)/len(v)
print(f'{m:.4g} +- {(max(v)-min(v))/2:.2g}' if len(v) > 1 else f'{m:.4g}')"
}
rows=""
for m in "${order[@]}"; do
  rows+="| $m | $(stat "${fe[$m]}") | $(stat "${wait[$m]}") | $(stat "${loop[$m]}") | $(stat "${tan[$m]}") | $(stat "${spr[$m]}") | $(stat "${fac[$m]}") | $(echo ${load[$m]} | tr ' ' '/') |"$'\n'
done
ratio=$(/usr/bin/python3 -c "
b=[float(x) for x in '${fe[before]}'.split()]; a=[float(x) for x in '${fe[after]}'.split()]
lb=[float(x) for x in '${loop[before]}'.split()]; la=[float(x) for x in '${loop[after]}'.split()]
print(f'{sum(b)/sum(a):.2f} (FE solve per exchange), {sum(lb)/sum(la):.2f} (loop time)')")
cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
table="### FE partner in the main job's coupling (bench/fe_exchange/hload_coupled.sh), $(date -u '+%F %H:%M UTC') on $(uname -n), ${DSPILE_CORES:-$(nproc)} cores, $cpu
in.hload's loading stage to $d_end m, 2000 particles x36, 2 x 300 elements, 2 DEM ranks + 1 spawned shellfe, every
50 steps; $repeats runs of each setting, alternating (mean +- half range); before = no spring refresh and nested
dissection, spring refresh = shellfe's new default refresh with nested dissection, after = spring refresh and RCM
(in.hload's default). before / after: $ratio. Per exchange: element tangents, spring refreshes, LU factorisations
(the partner's -log_view). The load at the end differs between settings by DEM chaos (each FE solve converges to
tol 1e-8 from a different start), not between repeats of one setting.

| setting | FE solve per exchange [ms] | partner wait per exchange [ms] | loop time [s] | element tangents | spring refreshes | factorisations | load at the end [N] |
|---|---|---|---|---|---|---|---|
$rows"
echo "$table"
echo "$table" >> "$top/bench/results.md"
