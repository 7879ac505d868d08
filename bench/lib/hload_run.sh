# One in.hload run of the benchmarks' reduced specimen (Toyoura PSD scaled 36x, one VTK snapshot, 20 output rows)
# and what they read from its logs; sourced by bench/coupling_overhead.sh and bench/fe_exchange/hload_coupled.sh
# (scripts/env.sh must be sourced first: mpirun flags).
hload_top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

# hload_run OUT NP BUILD N D_END [more lmp arguments]: in.hload from inputs/ on NP DEM ranks with BUILD's lmp and
# shellfe, N particles, loaded to D_END m; stdout and stderr in OUT/stdout, the LIGGGHTS log in OUT/log.liggghts.
# Returns lmp's status.
hload_run() {
  local out=$1 np=$2 build=$3 n=$4 d_end=$5
  shift 5
  mkdir -p "$out"
  (cd "$hload_top/inputs" && mpirun -np "$np" "$build/lmp" -in in.hload -var out "$out" -var N "$n" \
     -var psd toyoura_psd_x36 -var d_end "$d_end" -var n_vtk 1 -var n_out 20 -var shellfe "$build/shellfe/shellfe" \
     -log "$out/log.liggghts" "$@" > "$out/stdout" 2>&1)
}

# The last "Loop time" (the loading stage's) of a LIGGGHTS log or stdout: seconds, and steps.
hload_loop_time() { grep "^Loop time" "$1" | tail -1 | awk '{print $4}'; }
hload_loop_steps() { grep "^Loop time" "$1" | tail -1 | awk '{print $9}'; }

# From a run's stdout, per exchange [ms]: fix shell/couple's partner wait and shellfe's FE solves (empty if absent);
# and the number of exchanges shellfe reports.
hload_partner_wait_ms() { grep -o "partner wait [0-9.]* s ([0-9.]* ms" "$1" | tail -1 | awk '{print $5}' | tr -d '(' || true; }
hload_fe_solve_ms() { grep -o "FE solves [0-9.]* s ([0-9.]* ms" "$1" | tail -1 | awk '{print $5}' | tr -d '(' || true; }
hload_exchanges() { grep -o "shellfe partner: [0-9]* exchanges" "$1" | awk '{print $3}'; }
