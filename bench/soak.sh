#!/usr/bin/env bash
# Long-run health soak (a long coupled run must not leak memory or drift): a small coupled case (bench/in.soak: 49
# grains resting on one shellfe plate, bench/soak_plate.in, coupling every 10 steps, 1 DEM rank + 1 spawned shellfe)
# over many exchanges.
#  (a) memory: VmRSS of the run's lmp and shellfe processes sampled every second (bench/soak_monitor.py, only
#      processes below this script's mpirun), RSS at 10 / 50 / 100 % of the exchanges and the growth in kB per
#      1000 exchanges fitted over the second half;
#  (b) leaks: two shorter runs of the same case as an MPMD launch with both lmp and shellfe under valgrind
#      --leak-check=full (Open MPI's suppression file): "definitely" / "indirectly lost" in total and in our code
#      (records with a frame of our functions); the two lengths show whether anything grows with the exchanges;
#  (c) force balance: sent force f_cpl[1..3] + the plate's support reactions f_cpl[7..12] = 0, and sent force =
#      minus the grains' weight, at the start and the end of the run.
# Prints a table and appends it to bench/results.md with the machine and date.
# usage: bench/soak.sh [exchanges (40000)] [valgrind exchanges, short and long ("100 300")] [every (10)]
#        (SOAK_NO_APPEND=1: print only, do not append to bench/results.md)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
source "$top/bench/lib/machine.sh"   # bench_machine
N=${1:-40000}; read -r vg_short vg_long <<<"${2:-100 300}"; every=${3:-10}
lmp="$top/build/lmp"; shellfe="$top/build/shellfe/shellfe"
py=${DSPILE_PYTHON:-python3}
mon="$here/soak_monitor.py"
work=$(mktemp -d)
cp "$here/soak_plate.in" "$work/"
cd "$work"

# (a) + (c): the soak run, spawned partner
t0=$(date +%s)
mpirun -np 1 "$lmp" -in "$here/in.soak" -var shellfe "$shellfe" -var plate soak_plate.in -var every "$every" \
  -var exchanges "$N" -var nthermo 50 -log log.soak > screen.soak 2>&1 &
run_pid=$!
"$py" "$mon" sample "$run_pid" screen.soak rss.csv 1.0
rc=0; wait "$run_pid" || rc=$?
t_soak=$(( $(date +%s) - t0 ))
if [[ $rc != 0 ]] || ! grep -q "^SOAK DONE" screen.soak; then
  echo "soak run failed (exit $rc); last lines:"; tail -20 screen.soak; exit 1
fi
cpl=$(grep -m1 "^fix shell/couple: [0-9]* exchanges" screen.soak | sed 's/^fix shell\/couple: //')
fe=$(grep -m1 "^shellfe partner: [0-9]* exchanges" screen.soak | sed 's/^shellfe partner: //')
mem_rows=$("$py" "$mon" memory rss.csv "$every" "$N")
bal_rows=$("$py" "$mon" balance screen.soak "$every")

# (b): valgrind, MPMD, both sides
vg=(valgrind --leak-check=full --num-callers=30 --errors-for-leak-kinds=definite --error-exitcode=42)
[[ -f /usr/share/openmpi/openmpi-valgrind.supp ]] && vg+=(--suppressions=/usr/share/openmpi/openmpi-valgrind.supp)
vg_rows=""; vg_funcs=""
for n in $vg_short $vg_long; do
  t1=$(date +%s)
  vrc=0
  mpirun -np 1 "${vg[@]}" --log-file="vg_lmp_$n.log" "$lmp" -in "$here/in.soak" -var mpmd 1 -var every "$every" \
      -var exchanges "$n" -var nthermo 50 -var timeout 900 -log "log.vg_$n" \
    : -np 1 "${vg[@]}" --log-file="vg_shellfe_$n.log" "$shellfe" -in soak_plate.in -partner \
    > "screen.vg_$n" 2>&1 || vrc=$?
  t_vg=$(( $(date +%s) - t1 ))
  grep -q "^SOAK DONE" "screen.vg_$n" || { echo "valgrind run of $n exchanges did not finish:"; tail -20 "screen.vg_$n"; }
  for side in lmp shellfe; do
    read -r d i od oi errs ob funcs <<<"$("$py" "$mon" valgrind "vg_${side}_$n.log")"
    vg_rows+="| $side | $n | $d | $i | **$od** ($ob blocks) | $oi | $errs | $t_vg s, exit $vrc |"$'\n'
    [[ $n == "$vg_long" ]] && vg_funcs+="${side}: ${funcs}"$'\n'
  done
done

machine="$(bench_machine)"
table="### soak, $(date -u +%F) on $machine
bench/soak.sh: bench/in.soak, 49 grains (weight 5.034 mN) resting on one shellfe plate (20 x 20 x 0.5 mm, 81
nodes, linear static), 1 DEM rank + 1 spawned shellfe, every $every steps, $N exchanges ($((N * every)) steps)
in $t_soak s wall; coupling: $cpl; shellfe: $fe

(a) resident set size [kB], sampled every second (goal: no growth beyond noise after the start-up; the scatter
is that of the samples about the fitted line)

| process | RSS at 10 % | at 50 % | at 100 % | peak | growth, 2nd half [kB / 1000 exchanges] | scatter [kB] | samples |
|---|---|---|---|---|---|---|---|
$mem_rows

(b) valgrind memcheck --leak-check=full, MPMD (lmp : shellfe), both under valgrind [bytes] (goal: 0 definitely
lost in our code, nothing growing with the exchanges; the totals are Open MPI's / PETSc's / LIGGGHTS' one-time
allocations at initialisation and finalisation, and make valgrind's exit status 42 in every run)

| program | exchanges | definitely lost, total | indirectly lost, total | definitely lost in our code | indirectly lost in our code | valgrind errors | run |
|---|---|---|---|---|---|---|---|
${vg_rows}
our code's records ($vg_long exchanges):
$(sed 's/^/    /' <<<"${vg_funcs%$'\n'}")

(c) force balance of the resting grains (goal: no drift; residuals relative to the weight W: plate = max_k
|F_k + R_k| with R = sum of both support reactions, grains = (|Fx| + |Fy| + |Fz + W|))

| instant | sent Fz [N] | reactions Rz [N] | weight W [N] | plate residual | grains residual |
|---|---|---|---|---|---|
$bal_rows
"
echo "$table"
[[ -n "${SOAK_NO_APPEND:-}" ]] || echo "$table" >> "$here/results.md"
rm -rf "$work"
