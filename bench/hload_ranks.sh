#!/usr/bin/env bash
# The coupled horizontal loading test on 1, 2, 4 and 8 DEM ranks (4 and 8 oversubscribed on a 2-core machine): the
# CTest case coupling_hload_ranks (tests/coupling/run_hload_ranks.py: seed A on 1 rank against five seeds on 2, a
# 99 % prediction interval from their scatter) with seed A also on 4 and 8 ranks, each checked against the same
# interval. Prints the loads and the wall time per run and appends them to bench/results.md with the machine and
# date. It is a check as well as a record: pytest fails if a rank count lies outside the interval.
# usage: bench/hload_ranks.sh [particles (800)] [d_end m (0.002)] [more ranks (4,8)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
n=${1:-800}; d_end=${2:-0.002}; more=${3:-4,8}
source "$top/scripts/env.sh"
export DSPILE_LMP=${DSPILE_LMP:-$top/build/lmp} DSPILE_SHELLFE=${DSPILE_SHELLFE:-$top/build/shellfe/shellfe}
export DSPILE_SOURCE_DIR=${DSPILE_SOURCE_DIR:-$top} DSPILE_MPIEXEC=${DSPILE_MPIEXEC:-"mpirun --oversubscribe"}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set +e
(cd "$top/tests/coupling" && "$DSPILE_PYTHON" -m pytest -p no:cacheprovider -s -q run_hload_ranks.py \
   --particles "$n" --d-end "$d_end" --more-ranks "$more") > "$log" 2>&1
rc=$?
set -e
grep -E "rank\(s\):|^load at|^mean over|ranks - mean|passed|failed" "$log"
cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
table="### DEM rank counts of the coupled test (bench/hload_ranks.sh), $(date -u '+%F %H:%M UTC') on $(uname -n), ${DSPILE_CORES:-$(nproc)} cores, $cpu
in.hload with shellfe plates, $n particles x36, heads to $d_end m; seed A on 1, 2, ${more//,/, } DEM ranks, seeds A-E
on 2 (the spread), each rank count against the 99 % prediction interval of the 2-rank seeds (mean over the last half of
the output points); pytest exit $rc (0: every rank count inside)

\`\`\`
$(grep -E "rank\(s\):|^load at|^mean over|ranks - mean|passed|failed" "$log")
\`\`\`
"
echo "$table" >> "$here/results.md"
exit $rc
