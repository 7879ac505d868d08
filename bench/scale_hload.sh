#!/usr/bin/env bash
# The coupled horizontal loading test at a finer particle scale beside the main job's (issue "a measured road to
# 10^6 particles"): in.hload with N particles of the Toyoura PSD scaled SCALE x (the same 60 x 60 x 160 mm specimen,
# time step scaled with the radius: dt = 4e-6 s x SCALE / 21), and the main job's 10000 x21 as the reference, both
# on 2 DEM ranks + the spawned shellfe, loaded to D_END. Per run: preparation and loading loop times, time per
# loading step and per particle-step, LIGGGHTS' Pair / Comm / Other split of the loading, fix shell/couple's partner
# wait and shellfe's FE solve per exchange (the coupling's share), and the largest resident memory of each DEM rank
# (/usr/bin/time -v; LIGGGHTS' own "Memory usage per processor" beside it). Appends the table to bench/results.md.
# usage: bench/scale_hload.sh [N (100000)] [SCALE (9.75)] [D_END m (0.001)]
#   (DSPILE_OUT: keep the runs there; DSPILE_BUILD: a build folder with lmp and shellfe/shellfe)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
source "$top/bench/lib/machine.sh"   # bench_machine
source "$top/bench/lib/hload_run.sh"  # the loop time and the partner figures from a run's log
n=${1:-100000}; scale=${2:-9.75}; d_end=${3:-0.001}
psd=toyoura_psd_x$scale
[[ -f "$top/inputs/data/$psd.vars" ]] || { echo "scale_hload.sh: no inputs/data/$psd.vars (make it with" \
  "inputs/tools/psd_to_templates.py data/toyoura_psd.csv $scale 2650 inputs/data/$psd)" >&2; exit 2; }
dt=$("$DSPILE_PYTHON" -c "print(f'{4.0e-6 * $scale / 21:.4g}')")
work=${DSPILE_OUT:-$(mktemp -d)}
build=${DSPILE_BUILD:-$top/build}   # a copy of the build keeps a long run safe from rebuilds

# run TAG N PSD DT: in.hload from inputs/, each DEM rank under /usr/bin/time -v (OUT/time.rank0, .rank1)
run() {
  local out=$work/$1
  mkdir -p "$out"
  (cd "$top/inputs" && mpirun -np 2 bash -c 'exec /usr/bin/time -v -o "$0.rank$OMPI_COMM_WORLD_RANK" "$@"' \
     "$out/time" "$build/lmp" -in in.hload -var out "$out" -var N "$2" -var psd "$3" -var dt "$4" \
     -var d_end "$d_end" -var n_vtk 1 -var shellfe "$build/shellfe/shellfe" -log "$out/log.liggghts" \
     > "$out/stdout" 2>&1)
}

# row TAG N: one markdown row of the run's figures
row() {
  local out=$work/$1 log=$work/$1/log.liggghts
  "$DSPILE_PYTHON" - "$log" "$out" "$2" "$(hload_loop_time "$log")" "$(hload_loop_steps "$log")" \
    "$(hload_partner_wait_ms "$log")" "$(hload_fe_solve_ms "$out/stdout")" <<'PY'
import glob, re, sys
log, out, n = open(sys.argv[1]).read(), sys.argv[2], int(sys.argv[3])
t_load, steps, wait, fe = float(sys.argv[4]), int(sys.argv[5]), sys.argv[6] or '-', sys.argv[7] or '-'
loops = re.findall(r'^Loop time of ([0-9.]+) on', log, re.M)
prep = sum(float(t) for t in loops[:-1])
last = log[log.rindex('Loop time of'):]
part = {k: float(v) for k, v in re.findall(r'^(Pair|Comm|Other) +time \(%\) = ([0-9.]+)', last, re.M)}
mem = re.findall(r'^Memory usage per processor = ([0-9.]+) Mbytes', log, re.M)
rss = [int(re.search(r'Maximum resident set size \(kbytes\): (\d+)', open(f).read()).group(1)) / 1024
       for f in sorted(glob.glob(out + '/time.rank*'))]
ms = 1e3 * t_load / steps
print(f'| {n} | {prep:.0f} | {t_load:.1f} / {steps} | {ms:.2f} | {1e6 * ms / n:.3f} | '
      f'{part["Pair"]:.1f} / {part["Comm"]:.1f} / {part["Other"]:.1f} | {wait} / {fe} | '
      f'{" / ".join(f"{r:.0f}" for r in rss)} | {mem[-1] if mem else "-"} |')
PY
}

run ref 10000 toyoura_psd_x21 4.0e-6
run fine "$n" "$psd" "$dt"
machine="$(bench_machine)"
table="### hload at $n particles (x$scale, dt $dt s) beside the main job's 10000 (x21), $(date -u +%F) on $machine
bench/scale_hload.sh $n $scale $d_end: in.hload to $d_end m, 2 DEM ranks + 1 shellfe, 2 x 300 elements, runs in $work

| particles | preparation [s] | loading [s] / steps | ms per step | us per 1000 particle-steps | loading Pair / Comm / Other [s] | partner wait / FE solve per exchange [ms] | largest RSS per DEM rank [MB] | LIGGGHTS memory per rank [MB] |
|---|---|---|---|---|---|---|---|---|
$(row ref 10000)
$(row fine "$n")
"
echo "$table"
echo "$table" >> "$here/results.md"
