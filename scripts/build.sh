#!/usr/bin/env bash
# Configures and builds dspile into build/ (Release). Re-running only rebuilds what changed.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cmake -S "$top" -B "$top/build" -DCMAKE_BUILD_TYPE=Release > "$top/build.configure.log" 2>&1 || {
  cat "$top/build.configure.log"; exit 1; }
cmake --build "$top/build" -j "${DSPILE_CORES:-$(nproc)}"
