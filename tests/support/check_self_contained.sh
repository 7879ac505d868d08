#!/usr/bin/env bash
# The repository is self-contained: no tracked file outside results/ reads or names the folder that used to sit
# beside the checkout (the measured data are in data/, the reference values in doc/reference.md). A user who clones
# only this repository has no such folder, so any such reference breaks a build, a run or a test, or sends a reader
# nowhere. results/ is left out: old reports may record where their data were read from at the time.
#
#   check_self_contained.sh [SOURCE_DIR]      (default: DSPILE_SOURCE_DIR, else the checkout holding this script)
# Exits 1 and lists file:line for every hit; 0 when there is none.
set -euo pipefail
top=${1:-${DSPILE_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}}
cd "$top"

# The patterns are spelled in pieces so that this file does not match itself: a relative path into the folder
# (dot-dot, slash, its name; at any depth), the same built with os.path.join of '..' and its name, the old
# CMake/environment variable, the folder's absolute path on the machine this project was first written on, and its
# reference sheet cited by its file name alone (upper case; the project's own page is doc/reference.md).
dots='\.\.'
name='shared'
pattern="${dots}/+${name}\\b|${dots}['\"] *, *['\"]${name}['\"]|DSPILE_SHARED""_DIR|/work/${name}/|\\bREFER""ENCE\\.md"

if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -d '' files < <(git ls-files -z | grep -z -v '^results/')
else
  # not a git checkout (e.g. an unpacked archive): every file but results/, build trees and VCS data
  mapfile -d '' files < <(find . -type f ! -path './results/*' ! -path './.git/*' ! -path './build*' ! -path './out/*' \
                            -printf '%P\0')
fi

hits=$(printf '%s\0' "${files[@]}" | xargs -0 grep -n -I -E -- "$pattern" 2>/dev/null || true)
if [[ -n "$hits" ]]; then
  echo "FAIL: these tracked files read or name the folder beside the checkout (use data/ and doc/reference.md):"
  echo "$hits"
  exit 1
fi
echo "ok: ${#files[@]} tracked files outside results/, none reads or names the folder beside the checkout"
