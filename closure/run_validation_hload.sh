#!/usr/bin/env bash
# Validation of dspile-closure on the coupled horizontal loading test (undeclared effects): "measured" data from the
# model (closure/setups/hload.cfg, 2000 particles) with one catalog effect at a strength the tool is not told, on a
# packing it never sees, with noise at the data's uncertainty (load +-15 N); plus a no-effect control and an
# out-of-catalog change (the sand's contact modulus emod doubled). Then the table.
#
#   closure/run_validation_hload.sh OUT_DIR [CACHE]     (a closure run's cache makes it ~3x faster: same packings)
#
# Needs build/closure/dspile-closure (or DSPILE_CLOSURE), build/lmp and build/shellfe/shellfe.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: run_validation_hload.sh OUT_DIR [CACHE]}
cache=${2:-$out/cache}
tool=${DSPILE_CLOSURE:-$top/build/closure/dspile-closure}
source "$top/scripts/env.sh"
common=(--setup "$top/closure/setups/hload.cfg" --cache "$cache" --grid 1.0)
# effect strength seed noise-seed (seeds: primes > 10000 outside the search packings 10007 10009 10037)
cases=("none - 10067 4" "frame_compliance 0.04 10061 3" "hidden:emod 5.0e7 10079 6" "head_fixity 2.0 10091 7")
source "$top/closure/validation_cases.sh"
run_validation_cases
