#!/usr/bin/env bash
# libFuzzer runs of dspile's readers (doc/testing.md, "libFuzzer"; tests/fuzz/libfuzzer/).
#   bash scripts/fuzz.sh [BUILD_DIR]            (default: build-fuzz in the repository)
# Builds the fuzz targets with clang (-fsanitize=fuzzer,address,undefined; the libraries with fuzzer-no-link so
# that libFuzzer sees their coverage), then runs each from its committed seed corpus tests/fuzz/corpus/<target>/
# for DSPILE_FUZZ_RUNS executions (default 100000), at most DSPILE_FUZZ_MAX_TIME seconds (default 600) per target.
# New corpus entries go to BUILD_DIR/fuzz_work/<target>/corpus (not committed). A crash, timeout or out-of-memory
# input is copied to tests/fuzz/regressions/<target>/, which fuzz_regressions (CTest) replays; the script then
# fails. The figures of each run (executions, exec/s, cov, ft) go to BUILD_DIR/fuzz_summary.md.
# DSPILE_FUZZ_TARGETS="shellfe_input closure_data" runs only those.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-fuzz}
runs=${DSPILE_FUZZ_RUNS:-100000}
max_time=${DSPILE_FUZZ_MAX_TIME:-600}
read -r -a targets <<<"${DSPILE_FUZZ_TARGETS:-shellfe_input shellfe_quad_mesh closure_setup closure_data coupling_mesh}"

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g"
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDSPILE_LIBFUZZER=ON \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j"${DSPILE_FUZZ_JOBS:-1}" --target "${targets[@]/#/fuzz_}"

# A leak report inside a reader is a finding too (LeakSanitizer runs after each input that grew the heap).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
summary="$build/fuzz_summary.md"
{
  echo "machine: ${DSPILE_CORES:-$(nproc)} cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(clang --version | head -1)"
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); runs $runs, max_total_time $max_time s per target"
  echo
  echo "| target | executions | exec/s | time [s] | cov | ft | corpus | crashes |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
} >"$summary"
status=0
for t in "${targets[@]}"; do
  work="$build/fuzz_work/$t"
  mkdir -p "$work/corpus" "$work/artifacts"
  log="$work/fuzz.log"
  echo "fuzz: $t ($runs runs, at most $max_time s)"
  start=$(date +%s)
  set +e
  # -timeout 5: the 5 s per case of the in-process fuzzer; -rss_limit_mb: a reader that allocates without bound
  # is a finding, as the 3 GB address-space bound of fuzz_readers makes it one.
  "$build/tests/fuzz/libfuzzer/fuzz_$t" -runs="$runs" -max_total_time="$max_time" -timeout=5 -rss_limit_mb=2560 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" "$root/tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  secs=$(($(date +%s) - start))
  # the last status line: "#100000 DONE cov: 512 ft: 1630 corp: 140/9Kb ..." (or the last pulse before a crash)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
  corp=$(sed -nE 's/.* corp: ([^ ]+).*/\1/p' <<<"$last")
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log")
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log")
  crashes=0
  for a in "$work"/artifacts/*; do
    [[ -e "$a" ]] || continue
    crashes=$((crashes + 1))
    cp "$a" "$root/tests/fuzz/regressions/$t/"
    echo "fuzz: $t: kept $(basename "$a") as tests/fuzz/regressions/$t/$(basename "$a")"
  done
  if ((rc != 0)) || ((crashes > 0)); then
    status=1
    echo "fuzz: $t FAILED (exit $rc); log $log:"
    grep -E "ERROR|SUMMARY|runtime error|inconsistent|terminate|Test unit written" "$log" | head -20
  fi
  echo "| $t | ${execs:-?} | ${rate:-?} | $secs | ${cov:-?} | ${ft:-?} | ${corp:-?} | $crashes |" >>"$summary"
done
cat "$summary"
exit $status
