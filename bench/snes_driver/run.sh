#!/usr/bin/env bash
# shellfe's static drivers side by side in one run: the hand-written Newton (-shell_nonlinear newton, the default)
# against PETSc's SNES (-shell_nonlinear snes, shellfe/src/snes_driver.cpp) with its defaults (shellfe's refresh hook
# and line search with the take-back), with PETSc's full step (-shell_snes_linesearch_type basic: no take-back),
# with PETSc alone (lag schedule and full step: -shell_snes_lag_refresh 0 as well) and with PETSc's default line
# search (bt, benchmarks only).
#  1. snes_vs_newton (snes_vs_newton.cpp): the nonlinear benchmarks of tests/shellfe and partner-like sequences of
#     small load changes (200 consecutive one-step solves, full and modified Newton);
#  2. fe_exchange (bench/fe_exchange): the coupling case, the partner's exchanges replayed on in.hload's two plates
#     (120 and 300 elements per plate) with changing interface springs, the partner's modified Newton (tangent kept
#     across exchanges, up to 100 iterations; for SNES -snes_lag_jacobian 101 -snes_lag_jacobian_persists).
# Every run is repeated R times, one process at a time, interleaved; times are the minimum over the repeats (the
# machine is shared), counts and results are those of the first. Prints the tables with the ratios SNES / Newton and
# appends them to bench/results.md with the machine and date.
# usage: bench/snes_driver/run.sh [build dir (build)] [repeats R (3)] [exchanges M (100)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
build=${1:-$top/build}; R=${2:-3}; M=${3:-100}
source "$top/scripts/env.sh"
source "$top/bench/fe_exchange/plates_in.sh"
svn="$build/bench/snes_driver/snes_vs_newton"; fex="$build/bench/fe_exchange/fe_exchange"
for exe in "$svn" "$fex"; do
  [[ -x "$exe" ]] || { echo "no $exe: build first (cmake --build $build --target snes_vs_newton fe_exchange)"; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for r in $(seq "$R"); do
  "$svn" -solves 200 | grep '^snes_vs_newton' > "$work/svn_$r.txt"
done
declare -A fmodes=([newton]="" [snes]="-shell_nonlinear snes" [snes_basic]="-shell_nonlinear snes -shell_snes_linesearch_type basic"
  [snes_lag_only]="-shell_nonlinear snes -shell_snes_lag_refresh 0 -shell_snes_linesearch_type basic")
for mesh in "6 20" "10 30"; do
  read -r w h <<<"$mesh"
  in="$work/plates_${w}x${h}.in"; plates_in "$in" "$w" "$h"
  for r in $(seq "$R"); do
    for m in newton snes snes_basic snes_lag_only; do
      # shellcheck disable=SC2086
      line=$("$fex" "$in" -exchanges "$M" -trace "$work/trace_$((w * h))_${m}_$r.csv" -shell_ksp_type preonly \
        -shell_pc_type lu -shell_pc_factor_mat_solver_type petsc ${fmodes[$m]} 2>&1 | grep '^fe_exchange' || echo "fe_exchange failed")
      echo "$((w * h)) $m $r $line" >> "$work/fex.txt"
    done
  done
done

cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
machine="$(uname -n), ${DSPILE_CORES:-$(nproc)} cores ($(lscpu | awk -F: '/^CPU\(s\)/{gsub(/ /,"",$2); print $2}') CPUs), $cpu"
tables=$(/usr/bin/python3 - "$work" "$R" "$M" <<'EOF'
import csv, glob, os, sys
work, R, M = sys.argv[1], int(sys.argv[2]), sys.argv[3]
kv = lambda line: dict(w.split('=', 1) for w in line.split() if '=' in w)
runs = {}  # (case, driver) -> list of dicts over the repeats
order = []
for r in range(1, R + 1):
    for line in open(f'{work}/svn_{r}.txt'):
        d = kv(line)
        key = (d['case'], d['driver'])
        if key not in runs: runs[key] = []; order.append(key)
        runs[key].append(d if 'newton_its' in d else {'failed': line.split('failed:', 1)[1].strip()})
def ratio(a, b): return f'{float(a) / float(b):.2f}' if float(b) else '-'
out = ['| case | driver | solves | Newton its | tangents = factorisations | ms per solve (min of %d) | SNES / Newton: its, factorisations, time | largest displacement difference from Newton (relative) |' % R,
       '|---|---|---|---|---|---|---|---|']
for case, drv in order:
    rs = runs[(case, drv)]
    if 'failed' in rs[0]:
        out.append(f'| {case} | {drv} | failed: {rs[0]["failed"][:140]} | | | | | |'); continue
    d = rs[0]; t = min(float(x['ms_per_solve']) for x in rs if 'ms_per_solve' in x)
    if drv == 'newton': base = (d, t); rat = ''
    else:
        b, bt = base
        rat = f'{ratio(d["newton_its"], b["newton_its"])}, {ratio(d["factorisations"], b["factorisations"])}, {t / bt:.2f}'
    out.append(f'| {case} | {drv} | {d["solves"]} | {d["newton_its"]} | {d["factorisations"]} | {t:.2f} | {rat} | {d["rel_diff"]} |')
out.append('')
out.append(f'Coupling case (fe_exchange, {M} timed exchanges after 30 + 50 untimed; PETSc LU as in.hload):')
out.append('')
out.append('| elements per plate | driver | ms per exchange (min of %d) | Newton its per exchange | factorisations per exchange | SNES / Newton: its, factorisations, time | head reaction vs Newton (largest relative difference) | umax [m] |' % R)
out.append('|---|---|---|---|---|---|---|---|')
fex = {}
for line in open(f'{work}/fex.txt'):
    ne, m, r, rest = line.split(' ', 3)
    fex.setdefault((ne, m), []).append((int(r), kv(rest) if 'ms_per_exchange' in rest else None))
for (ne, m), rs in fex.items():
    rs.sort()
    if rs[0][1] is None:
        out.append(f'| {ne} | {m} | failed | | | | | |'); continue
    d = rs[0][1]; t = min(float(x['ms_per_exchange']) for _, x in rs if x)
    a = [float(x['head_reaction_x_N']) for x in csv.DictReader(open(f'{work}/trace_{ne}_newton_1.csv'))]
    b = [float(x['head_reaction_x_N']) for x in csv.DictReader(open(f'{work}/trace_{ne}_{m}_1.csv'))]
    dev = max(abs(x - y) for x, y in zip(a, b)) / max(abs(x) for x in a)
    if m == 'newton': base = (d, t); rat = ''
    else:
        bd, bt = base
        rat = f'{ratio(d["newton_per_exchange"], bd["newton_per_exchange"])}, {ratio(d["factorisations_per_exchange"], bd["factorisations_per_exchange"])}, {t / bt:.2f}'
    out.append(f'| {ne} | {m} | {t:.3f} | {d["newton_per_exchange"]} | {d["factorisations_per_exchange"]} | {rat} | {dev:.1e} | {d["umax_m"]} |')
print('\n'.join(out))
EOF
)
table="### Static drivers: hand-written Newton vs PETSc SNES (bench/snes_driver/run.sh), $(date -u '+%F %H:%M UTC') on $machine
Both drivers share the residual, the tangent (assembly.cpp), the convergence test (relative residual <= tol 1e-8) and
the linear solver (MUMPS LU for the benchmarks, PETSc LU in fe_exchange); snes = -shell_nonlinear snes with its
defaults (modified Newton as -snes_lag_jacobian K+1 with shellfe's refresh hook; shellfe's line search: the full
step, taken back when a kept Jacobian made the residual grow), snes_basic = PETSc's full step without the take-back
(-shell_snes_linesearch_type basic), snes_lag_only = PETSc alone (basic, and -shell_snes_lag_refresh 0: the lag
schedule without the refresh), snes_bt = PETSc's default line search for newtonls (-shell_snes_linesearch_type bt).

$tables
"
echo "$table"
echo "$table" >> "$top/bench/results.md"
