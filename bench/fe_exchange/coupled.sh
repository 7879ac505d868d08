#!/usr/bin/env bash
# The FE partner per exchange in a real coupled run, before and after the tangent was kept across exchanges, side
# by side: tests/coupling/in.interval_convergence (one shellfe plate of 6 x 16 elements, tangent_reuse 10, pushed
# 2 mm into a layer of tethered grains, contact stiffness sent every exchange; lmp + spawned shellfe, 1 DEM rank)
# at the coupling intervals given (DEM steps per exchange). The shellfe options reach the spawned partner through
# PETSC_OPTIONS. Prints the table and appends it to bench/results.md with the machine and date.
# usage: bench/fe_exchange/coupled.sh [build dir (build)] [intervals ("50 5")]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
build=${1:-$top/build}; intervals=${2:-50 5}
source "$top/scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A modes=([before]="-shell_tangent_reuse 10 -shell_tangent_reuse_persists 0 -shell_predictor 0" [after]="")
rows=""
for every in $intervals; do
  for m in before after; do
    out="$work/${m}_$every"; mkdir -p "$out"
    PETSC_OPTIONS="${modes[$m]}" mpiexec -np 1 "$build/lmp" -in "$top/tests/coupling/in.interval_convergence" \
      -log "$out/log.lammps" -screen /dev/null -var every "$every" -var shellfe "$build/shellfe/shellfe" \
      -var out "$out" > "$out/stdout" 2>&1 || { echo "run $m every $every failed: $(grep -m1 ERROR "$out/stdout")"; continue; }
    fe=$(grep -o "FE solves [0-9.]* s ([0-9.]* ms" "$out/stdout" | tail -1 | awk '{print $5}' | tr -d '(')
    nex=$(grep -o "shellfe partner: [0-9]* exchanges" "$out/stdout" | tail -1 | awk '{print $3}')
    wait_ms=$(grep -o "partner wait [0-9.]* s ([0-9.]* ms" "$out/log.lammps" | tail -1 | awk '{print $5}' | tr -d '(' || true)
    loop=$(grep "^Loop time" "$out/log.lammps" | tail -1 | awk '{print $4}')
    load=$(tail -1 "$out/load.csv" | cut -d, -f3)
    echo "every $every, $m: $nex exchanges, FE $fe ms per exchange, partner wait ${wait_ms:-?} ms, loop $loop s, load $load N"
    eval "fe_${m}=$fe"
    rows+="| $every | $m | $nex | $fe | ${wait_ms:-?} | $loop | $load |"$'\n'
  done
  rows+="| $every | before / after | | $(/usr/bin/python3 -c "print(f'{$fe_before/$fe_after:.2f}')") | | | |"$'\n'
done
cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
table="### FE partner in a coupled run (bench/fe_exchange/coupled.sh), $(date -u '+%F %H:%M UTC') on $(uname -n), ${DSPILE_CORES:-$(nproc)} cores, $cpu
tests/coupling/in.interval_convergence: one plate (6 x 16 elements, 119 nodes), tethered grains, 2 mm at 0.05 m/s,
1 DEM rank + 1 spawned shellfe; before = -shell_tangent_reuse 10 -shell_tangent_reuse_persists 0 -shell_predictor 0
(the landed modified Newton), after = the partner's new default

| DEM steps per exchange | run | exchanges | FE solve per exchange [ms] | partner wait per exchange [ms] | loop time [s] | load at 2 mm [N] |
|---|---|---|---|---|---|---|
$rows"
echo "$table"
echo "$table" >> "$top/bench/results.md"
