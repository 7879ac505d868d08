#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (doc/testing.md, "Sanitizers").
#   bash scripts/sanitize.sh [BUILD_DIR]        (default: build-asan in the repository, the CMake preset asan-ubsan)
# Configures the preset asan-ubsan (CMakePresets.json), builds the executables of the CTest tests labelled `unit`
# (the GoogleTest programs and fuzz_replay) and not `slow` (which leaves out the DEM runs of fix servo/periodic and
# fix shell/couple and the FE partner), and runs them with ctest -L unit -LE slow. DSPILE_SANITIZE_SLOW=1 takes the
# slow unit tests too. Extra ctest arguments: DSPILE_SANITIZE_CTEST="-R shellfe_".
# A sanitizer report fails the test: halt_on_error for ASan, -fno-sanitize-recover for UBSan; LeakSanitizer runs
# at exit with the suppressions of tests/sanitize/lsan.supp (leaks inside Open MPI, PMIx, hwloc, PETSc and
# libliggghts, which are not built with the sanitizers and free their memory at MPI_Finalize or never).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-asan}
jobs=${DSPILE_SANITIZE_JOBS:-1}
source "$root/scripts/env.sh"

cd "$root"
mkdir -p "$build"
cmake --preset asan-ubsan -S "$root" -B "$build" >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }

select=(-L unit)
if [[ "${DSPILE_SANITIZE_SLOW:-0}" != 1 ]]; then select+=(-LE slow); fi
# shellcheck disable=SC2206
extra=(${DSPILE_SANITIZE_CTEST:-})
# The targets behind the selected tests: the basename of the first argument of each test's add_test line
# (CTestTestfile.cmake) that lies in the build tree (a test runs under mpirun; ctest's JSON omits the command of a
# test whose program is not built yet).
mapfile -t targets < <(ctest --test-dir "$build" -N "${select[@]}" "${extra[@]}" --show-only=json-v1 |
  /usr/bin/python3 -c '
import glob, json, os, re, shlex, sys
build = os.path.realpath(sys.argv[1])
wanted = {t["name"] for t in json.load(sys.stdin)["tests"]}
names = set()
for f in glob.glob(build + "/**/CTestTestfile.cmake", recursive=True):
    for m in re.finditer(r"^add_test\((\S+) (.*)\)$", open(f).read(), re.M):
        if m.group(1) in wanted:
            for a in shlex.split(m.group(2)):
                if os.path.realpath(a).startswith(build + os.sep):
                    names.add(os.path.basename(a)); break
print("\n".join(sorted(names)))' "$build")
echo "sanitize: building ${#targets[@]} executables: ${targets[*]}"
start=$(date +%s)
cmake --build "$build" -j"$jobs" --target "${targets[@]}"
built=$(date +%s)

# ASan: stop at the first error; new[] of an absurd size throws std::bad_alloc as in the normal build (the readers'
# tests rely on it) instead of an ASan report; LeakSanitizer on. fast_unwind_on_malloc=0: Open MPI and PETSc are
# built without frame pointers, so the fast unwinder stops at their first frame, often in an Open MPI component
# that is dlclose'd before LSan runs ("<unknown module>"), and no suppression can match; the DWARF unwinder sees
# the whole stack (measured: contact_rrlinear 10 s either way).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:allocator_may_return_null=1:fast_unwind_on_malloc=0:malloc_context_size=30:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:print_summary=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:print_summary=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=1"
set +e
ctest --test-dir "$build" "${select[@]}" "${extra[@]}" -j"$jobs" --output-on-failure --timeout 1800 \
  2>&1 | tee "$build/sanitize.log"
status=${PIPESTATUS[0]}
set -e
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s; log $build/sanitize.log"
# Any report the tests let pass (a test that catches the abort, a report of a child process) still shows here.
if grep -Eq "ERROR: (Address|Leak)Sanitizer|runtime error:" "$build/sanitize.log" "$build"/Testing/Temporary/LastTest.log 2>/dev/null; then
  echo "sanitize: sanitizer reports found:"
  grep -Eh "ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY:" "$build"/Testing/Temporary/LastTest.log | sort | uniq -c | head -40
  status=1
fi
exit $status
