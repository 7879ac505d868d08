#!/usr/bin/env bash
# Validation of dspile-closure on the coupled horizontal loading test (issue 5): "measured" data from the model
# (closure/setups/hload.cfg, 1500 particles) with one catalog effect at a strength the tool is not told, on a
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
mkdir -p "$out"
common=(--setup "$top/closure/setups/hload.cfg" --cache "$cache" --grid 1.0)
# effect strength seed noise-seed (seeds: primes > 10000 outside the search packings 10007 10009 10037)
cases=("none - 10067 4" "frame_compliance 0.04 10061 3" "hidden:emod 5.0e7 10079 6" "head_fixity 2.0 10091 7")
for c in "${cases[@]}"; do
  read -r effect strength seed noise <<< "$c"
  name=$(echo "${effect}_${strength}" | tr ':' '_')
  args=(--effect "$effect" --seed "$seed" --noise-seed "$noise")
  [ "$strength" != "-" ] && args+=(--strength "$strength")
  echo "== $name"
  "$tool" validate "${common[@]}" "${args[@]}" --out "$out/$name" > "$out/$name.log" 2>&1 || true
  tail -3 "$out/$name.log"
done
"$DSPILE_PYTHON" "$top/closure/validation_table.py" "$out" > "$out/validation.md"
cat "$out/validation.md"
