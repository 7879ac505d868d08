# Shared by closure/run_validation*.sh (sourced): runs `dspile-closure validate` for each case and writes the
# table. Expects: tool (the dspile-closure binary), top (the source tree), out (the folder), the array `common`
# (set-up, cache and run-size options) and the array `cases` of "effect strength seed noise-seed" entries
# (strength - for the control `none`; seeds: primes > 10000 outside the set-up's search packings).
run_validation_cases() {
  mkdir -p "$out"
  local c effect strength seed noise name
  for c in "${cases[@]}"; do
    read -r effect strength seed noise <<< "$c"
    name=$(echo "${effect}_${strength}" | tr ':' '_')
    local args=(--effect "$effect" --seed "$seed" --noise-seed "$noise")
    [ "$strength" != "-" ] && args+=(--strength "$strength")
    echo "== $name"
    "$tool" validate "${common[@]}" "${args[@]}" --out "$out/$name" > "$out/$name.log" 2>&1 || true
    tail -3 "$out/$name.log"
  done
  "${DSPILE_PYTHON:-/usr/bin/python3}" "$top/closure/validation_table.py" "$out" > "$out/validation.md"
  cat "$out/validation.md"
}
