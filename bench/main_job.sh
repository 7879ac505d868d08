#!/usr/bin/env bash
# Main-job benchmark (goal: under 5 minutes on 2 cores, with its peak memory): wall time and peak memory of the full
# horizontal loading test (scripts/hload.sh: inputs/in.hload, 10000 particles, 15 mm, 2 DEM ranks + the spawned
# shellfe) under /usr/bin/time -v, with the time split into preparation and loading (LIGGGHTS' loop times) and the
# load at 6 and 15 mm beside it, so a speed-up that changed the physics shows. Appends the table to
# bench/results.md.
# usage: bench/main_job.sh [extra -var NAME VALUE pairs for in.hload, e.g. -var couple_every 100]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
source "$top/bench/lib/machine.sh"   # bench_machine
out=${DSPILE_OUT:-$(mktemp -d)/hload}
export DSPILE_OUT="$out"
/usr/bin/time -v -o "$out.time" bash "$top/scripts/hload.sh" "$@" > "$out.stdout" 2>&1
wall=$(grep "Elapsed (wall clock)" "$out.time" | awk '{print $NF}')
rss=$(grep "Maximum resident set size" "$out.time" | awk '{print $NF}')
loops=$(grep "^Loop time" "$out/log.liggghts" | awk '{s += $4} END {printf "%.1f", s}')
load_s=$(grep "^Loop time" "$out/log.liggghts" | tail -1 | awk '{printf "%.1f", $4}')
at() { "$DSPILE_PYTHON" - "$out/load_displacement.csv" "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
x = float(sys.argv[2])
best = min(rows, key=lambda r: abs(float(r['head_disp_mm']) - x))
print(f"{float(best['load_N']):.1f} N at {float(best['head_disp_mm']):.2f} mm")
PY
}
machine="$(bench_machine)"
table="### main job, $(date -u +%F) on $machine
scripts/hload.sh $* (inputs/in.hload, 10000 particles to 15 mm, 2 DEM ranks + 1 shellfe)

| wall time (goal < 5 min) | LIGGGHTS loops: all / loading [s] | peak memory, largest process [kB] | load at 6 mm | load at 15 mm |
|---|---|---|---|---|
| $wall | $loops / $load_s | $rss | $(at 6) | $(at 15) |
"
echo "$table"
echo "$table" >> "$here/results.md"
