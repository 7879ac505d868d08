#!/usr/bin/env bash
# Validation of dspile-closure (it must find an effect it was not told of): for every triaxial catalog effect,
# "measured" data from the model with that effect at a strength the tool is not told, on a packing it never sees,
# with noise at the measured data's uncertainty; plus a no-effect control and an out-of-catalog effect (kn/ks). Then
# the table.
#
#   closure/run_validation.sh OUT_DIR [N] [EPS_END] [CACHE]      (defaults: 300 particles, 6 % strain)
#
# Needs build-closure/dspile-closure (or DSPILE_CLOSURE) and build/lmp (or DSPILE_LMP).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: run_validation.sh OUT_DIR [N] [EPS_END] [CACHE]}
n=${2:-300}
eps=${3:-0.06}
cache=${4:-$out/cache}
tool=${DSPILE_CLOSURE:-$top/build-closure/dspile-closure}
lmp=${DSPILE_LMP:-$top/build/lmp}
common=(--setup "$top/closure/setups/triaxial.cfg" --cache "$cache" --grid 0.25 --set "lmp=$lmp" --set "N=$n"
        --set "eps_end=$eps")
# effect strength seed noise-seed (seeds: primes > 10000 outside the search packings 10007 10009 10037)
cases=("shape_rolling 0.15 10061 3" "shape_rolling 0.3 10061 3" "surface_roughness 0.15 10091 7"
       "contact_stiffness 0.4 10069 5" "loading_rate 3.0 10093 8" "none - 10067 4" "hidden:eff_xkratio 1.0 10079 6" "hidden:eff_xkratio 3.0 10079 6")
source "$top/closure/validation_cases.sh"
run_validation_cases
