#!/usr/bin/env bash
# shellfe's dynamic drivers side by side in one run: the hand-written generalized-alpha step (-shell_dynamic native,
# the default) against PETSc's TS TSALPHA2 (-shell_dynamic ts, shellfe/src/ts_driver.cpp), time per dynamic step on
# the same problems and steps (ts_vs_native.cpp: a cantilever strip and a cantilever plate, linear and co-rotational,
# released from a static tip load, rho_inf 0.8), one process, the two drivers interleaved, R repeats (times: the
# minimum; counts and differences: the first). Prints the table with the ratios TS / native and appends it to
# bench/results.md with the machine and date.
# usage: bench/ts_driver/run.sh [build dir (build)] [repeats R (3)] [steps N (100)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
build=${1:-$top/build}; R=${2:-3}; N=${3:-100}
source "$top/scripts/env.sh"
exe="$build/bench/ts_driver/ts_vs_native"
[[ -x "$exe" ]] || { echo "no $exe: build first (cmake --build $build --target ts_vs_native)"; exit 1; }
out=$("$exe" -repeats "$R" -steps "$N" | grep '^ts_vs_native')

cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
machine="$(uname -n), ${DSPILE_CORES:-$(nproc --all)} cores, $cpu"
load=$(cut -d' ' -f1-3 /proc/loadavg)
tables=$(/usr/bin/python3 - "$R" <<EOF2
import sys
R = int(sys.argv[1])
kv = lambda line: dict(w.split('=', 1) for w in line.split() if '=' in w)
rows = [kv(l) for l in """$out""".splitlines()]
out = ['| case | driver | steps | Newton its | factorisations | ms per step (min of %d) | TS / native: time | largest displacement difference from native (relative) |' % R,
       '|---|---|---|---|---|---|---|---|']
base = {}
for d in rows:
    t = float(d['ms_per_step'])
    if d['driver'] == 'native': base[d['case']] = t; rat = ''
    else: rat = f"{t / base[d['case']]:.2f}"
    out.append(f"| {d['case']} | {d['driver']} | {d['steps']} | {d['newton_its']} | {d['factorisations']} | {t:.2f} | {rat} | {d['rel_diff'] if d['driver'] != 'native' else ''} |")
print('\n'.join(out))
EOF2
)
table="### Dynamic drivers: hand-written generalized-alpha vs PETSc TS TSALPHA2 (bench/ts_driver/run.sh), $(date -u '+%F %H:%M UTC') on $machine (load at the end $load)
Both drivers solve the same equations (dynamic_residual) with the same tangent, convergence test (tol 1e-8) and
linear solver (MUMPS LU); ts = -shell_dynamic ts. The problems (ts_vs_native.cpp): cantilever strip 0.2 x 0.02 x
0.002 m, 40 x 4 elements, and plate 0.2 x 0.2 x 0.002 m, 24 x 24 elements, released from a static tip deflection of
1 mm (linear) or 20 mm (co-rotational), rho_inf 0.8, dt = 1/80 of the strip's first period, $N steps.

$tables
"
echo "$table"
printf "\n%s\n" "$table" >> "$top/bench/results.md"
