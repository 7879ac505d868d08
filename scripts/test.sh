#!/usr/bin/env bash
# One command: install what is missing, build, run the whole test suite (CTest). Exits non-zero on any failure.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/env.sh"
bash "$top/scripts/install-deps.sh"
bash "$top/scripts/build.sh"
cd "$top/build"
ctest --output-on-failure -j "${DSPILE_CORES:-$(nproc)}" --timeout 1500 "$@"
