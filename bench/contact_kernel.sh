#!/usr/bin/env bash
# Contact-kernel benchmark (goal: rrlinear at least as fast as LIGGGHTS' built-in law): particle-steps per second of
# dspile's rrlinear + damping/local against LIGGGHTS' hooke/stiffness + epsd2 + fix viscous, on the same dense
# periodic packing (the triaxial specimen at 50 kPa), same steps, in the same run. Prints a table and appends it to
# bench/results.md with the machine and date.
# usage: bench/contact_kernel.sh [N particles (8000)] [steps (20000)] [ranks (2)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
N=${1:-8000}; steps=${2:-20000}; np=${3:-2}
lmp="$top/build/lmp"
work=$(mktemp -d)
cd "$here"
# the packing: the triaxial test's specimen, confined at 50 kPa (inputs/in.density: Z about 5, porosity 0.387)
mpirun -np "$np" "$lmp" -in "$top/inputs/in.density" -var inputs "$top/inputs" -var out "$work" -var N "$N" \
  -var fric_prep 0.1 -var packing_out "$work/kernel_packing.data" -log "$work/log.prepare" > /dev/null
grep "^density test" "$work/log.prepare"
loop_time() { grep -m1 "^Loop time" "$1" | awk '{print $4}'; }
contacts() { grep -m1 "^Total # of neighbors" "$1" | awk '{print $6}'; }
declare -A t
for law in builtin rrlinear builtin rrlinear; do   # alternate, twice, so a busy moment hits both alike
  mpirun -np "$np" "$lmp" -in in.kernel_run -var law $law -var steps "$steps" -var out "$work" \
    -log "$work/log.$law" > /dev/null
  t[$law]="${t[$law]:-} $(loop_time "$work/log.$law")"
  cp "$work/log.$law" "$work/last.$law"
done
best() { tr ' ' '\n' <<<"$1" | grep . | sort -g | head -1; }
tb=$(best "${t[builtin]}"); tr=$(best "${t[rrlinear]}")
pps_b=$(python3 -c "print(f'{$N*$steps/$tb:.4g}')"); pps_r=$(python3 -c "print(f'{$N*$steps/$tr:.4g}')")
ratio=$(python3 -c "print(f'{$tb/$tr:.3f}')")
breakdown=$(sed -n '/^Pair  *time/,/^Other/p' "$work/last.rrlinear" | sed 's/^/    /')
machine="$(uname -n), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
table="### contact kernel, $(date -u +%F) on $machine
N = $N particles, $steps steps, $np MPI ranks (best of 2 each)

| law | loop time [s] | particle-steps/s |
|---|---|---|
| LIGGGHTS hooke/stiffness + epsd2 + viscous | $tb | $pps_b |
| dspile rrlinear + damping/local | $tr | $pps_r |
| ratio rrlinear / builtin (goal >= 1.0) | | $ratio |

timer breakdown of the rrlinear run:
$breakdown
"
echo "$table"
echo "$table" >> "$here/results.md"
rm -rf "$work"
