#!/usr/bin/env bash
# Scaling benchmark (goal: cost linear in the particle count): wall time of the rrlinear + damping/local kernel
# against particle count (2500 to 40000: one confined periodic packing of N0 particles replicated 1, 2, 4, 8, 16
# times by bench/in.kernel_replicate, so density, coordination and contact forces are the same at every size) and
# against MPI ranks (1, 2 and 4, the last one oversubscribed on a 2-core machine to show that the domain
# decomposition works). Prints a table with the growth exponent of the cost with particle count (least squares of
# log time on log N; goal: 1 = linear) and appends it to bench/results.md with the machine and date.
# usage: bench/scaling.sh [N0 (2500)] [steps (5000)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
source "$top/bench/lib/machine.sh"   # bench_machine
N0=${1:-2500}; steps=${2:-5000}
lmp="$top/build/lmp"
work=$(mktemp -d)
cd "$here"
mpirun -np 2 "$lmp" -in "$top/inputs/in.density" -var inputs "$top/inputs" -var out "$work" -var N "$N0" \
  -var fric_prep 0.1 -var packing_out "$work/kernel_packing.data" -log "$work/log.prepare" > /dev/null
grep "^density test" "$work/log.prepare"
loop_time() { grep -m1 "^Loop time" "$1" | awk '{print $4}'; }
run() {  # ranks rx ry rz -> loop time [s]
  local log="$work/log.$1.$2$3$4"
  [[ -f "$work/kernel_packing_$2$3$4.data" ]] || "$lmp" -in in.kernel_replicate -var out "$work" \
    -var rx "$2" -var ry "$3" -var rz "$4" -log "$work/log.replicate" > /dev/null
  mpirun --oversubscribe -np "$1" "$lmp" -in in.kernel_run -var law rrlinear -var steps "$steps" -var out "$work" \
    -var packing "kernel_packing_$2$3$4.data" -log "$log" > /dev/null
  loop_time "$log"
}
rows=""; pts=""
for rep in "1 1 1" "2 1 1" "2 2 1" "2 2 2" "4 2 2"; do
  read -r rx ry rz <<<"$rep"
  n=$((N0 * rx * ry * rz))
  t=$(run 2 $rx $ry $rz)
  pps=$(python3 -c "print(f'{$n*$steps/$t:.4g}')")
  rows+="| $n | 2 | $t | $pps |"$'\n'
  pts+="$n $t,"
done
exponent=$(python3 -c "
import math
p=[tuple(map(float,s.split())) for s in '$pts'.strip(',').split(',')]
x=[math.log(a) for a,_ in p]; y=[math.log(b) for _,b in p]
mx=sum(x)/len(x); my=sum(y)/len(y)
print(f'{sum((a-mx)*(b-my) for a,b in zip(x,y))/sum((a-mx)**2 for a in x):.3f}')")
n10=$((N0 * 4))
rank_rows=""
for np in 1 2 4; do
  t=$(run $np 2 2 1)
  rank_rows+="| $n10 | $np | $t | $(python3 -c "print(f'{$n10*$steps/$t:.4g}')") |"$'\n'
done
machine="$(bench_machine)"
table="### scaling, $(date -u +%F) on $machine
rrlinear + damping/local on a confined periodic packing (N0 = $N0 replicated), $steps steps

| particles | ranks | loop time [s] | particle-steps/s |
|---|---|---|---|
$rows
cost growth exponent with particle count: $exponent (goal: 1.0, linear)

| particles | ranks | loop time [s] | particle-steps/s |
|---|---|---|---|
$rank_rows
(4 ranks on ${DSPILE_CORES:-$(nproc)} cores are oversubscribed: they show that the decomposition runs, not a speed-up)
"
echo "$table"
echo "$table" >> "$here/results.md"
rm -rf "$work"
