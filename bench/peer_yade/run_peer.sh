#!/usr/bin/env bash
# Peer check of inputs/in.triaxial against an independent DEM code, YADE: for each packing (insertion seed), run our
# in.triaxial, then YADE (triaxial_yade.py) on the packing it wrote, then compare.py over all packings.
#
#   bench/peer_yade/run_peer.sh [RUNDIR]
#
# Environment (defaults in brackets):
#   N [4000]         particles                     EPS_END [0.30]   final axial strain
#   ERATE [0.5]      axial strain rate, 1/s        SEEDS ["15485863 32452843 49979687"]  primes > 10000
#   LMP [build/lmp]  our LIGGGHTS executable       YADE [yade]      YADE launcher
#   FORCE [0]        1: rerun steps whose output is already complete (default: such steps are skipped, so an
#                    interrupted run resumes; a step's output counts as complete once its `done` file exists)
#   LMP_VARS [""]    extra -var pairs for in.triaxial (e.g. "fric_prep 0.05"); YADE_ARGS [""] extra options
#                    for triaxial_yade.py (e.g. "--law native")
# RUNDIR [bench/peer_yade/runs/N<N>_eps<EPS_END>] gets seed_<S>/{ours,yade}/ and compare.{png,md,json}.
# One simulation at a time, 1 MPI rank, 1 YADE thread (the project's machines have 2 shared cores).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
# shellcheck source=../../scripts/env.sh
source "$ROOT/scripts/env.sh"

N="${N:-4000}"
EPS_END="${EPS_END:-0.30}"
ERATE="${ERATE:-0.5}"
SEEDS="${SEEDS:-15485863 32452843 49979687}"
FORCE="${FORCE:-0}"
LMP_VARS="${LMP_VARS:-}"
YADE_ARGS="${YADE_ARGS:-}"
YADE="${YADE:-yade}"
PY="${DSPILE_PYTHON:-python3}"
RUNDIR="${1:-$HERE/runs/N${N}_eps${EPS_END}}"

if [[ -z "${LMP:-}" ]]; then
  for c in "$ROOT/build/lmp" "$ROOT/build/liggghts_src/lmp"; do
    if [[ -x "$c" ]]; then LMP="$c"; break; fi
  done
fi
if [[ -z "${LMP:-}" || ! -x "$LMP" ]]; then
  echo "run_peer.sh: no LIGGGHTS executable (looked for build/lmp, build/liggghts_src/lmp; set LMP)" >&2
  exit 2
fi
if ! command -v "$YADE" >/dev/null; then
  echo "run_peer.sh: no YADE launcher '$YADE' (Debian package yade; set YADE)" >&2
  exit 2
fi
[[ "$N" =~ ^[0-9]+$ && "$N" -gt 0 ]] || { echo "run_peer.sh: N must be a positive integer, got '$N'" >&2; exit 2; }
"$PY" -c "import sys; e=float('$EPS_END'); r=float('$ERATE'); sys.exit(0 if 0<e<1 and r>0 else 1)" \
  || { echo "run_peer.sh: need 0 < EPS_END < 1 and ERATE > 0 (got $EPS_END, $ERATE)" >&2; exit 2; }
for s in $SEEDS; do
  [[ "$s" =~ ^[0-9]+$ && "$s" -gt 10000 ]] || { echo "run_peer.sh: seed '$s' is not an integer > 10000" >&2; exit 2; }
done

read -ra kv <<< "$LMP_VARS"
(( ${#kv[@]} % 2 == 0 )) || { echo "run_peer.sh: LMP_VARS needs name value pairs, got '$LMP_VARS'" >&2; exit 2; }
EXTRA_VARS=()
for ((i = 0; i < ${#kv[@]}; i += 2)); do EXTRA_VARS+=(-var "${kv[i]}" "${kv[i+1]}"); done

mkdir -p "$RUNDIR"
RUNDIR="$(cd "$RUNDIR" && pwd)"
echo "run_peer.sh: N=$N EPS_END=$EPS_END ERATE=$ERATE seeds: $SEEDS -> $RUNDIR"
echo "  LIGGGHTS: $LMP ($(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?'), binary of $(date -r "$LMP" '+%F %T'))"
echo "  YADE: $("$YADE" --version 2>/dev/null | grep -m1 -i 'yade version' || echo "$YADE")"
newer=$(find "$ROOT/liggghts_src" -type f -newer "$LMP" 2>/dev/null | head -3 | tr '\n' ' ')
[[ -z "$newer" ]] || echo "  WARNING: sources newer than $LMP (not rebuilt?): $newer"
T0=$SECONDS
{
  [[ -z "$newer" ]] || echo "WARNING: sources newer than the LIGGGHTS binary: $newer"
  echo "run_peer.sh started $(date '+%F %T') on $(hostname), ${DSPILE_CORES:-$(nproc)} cores"
  echo "N=$N EPS_END=$EPS_END ERATE=$ERATE SEEDS=$SEEDS LMP_VARS=$LMP_VARS YADE_ARGS=$YADE_ARGS"
  echo "LIGGGHTS: $LMP, binary of $(date -r "$LMP" '+%F %T'), md5 $(md5sum < "$LMP" | cut -c1-32)"
  echo "source: $(git -C "$ROOT" rev-parse HEAD 2>/dev/null || echo '?')$(git -C "$ROOT" diff --quiet HEAD -- liggghts_src inputs 2>/dev/null || echo ' (liggghts_src or inputs modified)')"
  echo "YADE: $("$YADE" --version 2>/dev/null | grep -m1 -i 'yade version' || echo "$YADE")"
} >> "$RUNDIR/run_info.txt"

for S in $SEEDS; do
  D="$RUNDIR/seed_$S"
  mkdir -p "$D/ours" "$D/yade"
  # ---- ours: in.triaxial from its own preparation (writes packing.data after the confinement) ----
  if [[ "$FORCE" == 1 || ! -e "$D/ours/done" ]]; then
    rm -f "$D/ours/done"
    echo "[seed $S] in.triaxial (N $N, to $EPS_END) ..."
    t=$SECONDS
    (cd "$ROOT/inputs" && mpirun -np 1 "$LMP" -in in.triaxial -var out "$D/ours" -var N "$N" -var seed "$S" \
        -var eps_end "$EPS_END" -var erate "$ERATE" -var n_vtk 1 "${EXTRA_VARS[@]}" \
        -log "$D/ours/log.lammps" > "$D/ours/screen.txt" 2>&1) \
      || { echo "[seed $S] in.triaxial FAILED, see $D/ours/screen.txt" >&2; tail -5 "$D/ours/screen.txt" >&2; exit 1; }
    grep -q "triaxial done" "$D/ours/screen.txt" \
      || { echo "[seed $S] in.triaxial did not finish, see $D/ours/screen.txt" >&2; exit 1; }
    echo "$((SECONDS - t))" > "$D/ours/done"
    echo "[seed $S] in.triaxial: $((SECONDS - t)) s; $(grep -m1 'after confinement' "$D/ours/screen.txt")"
  else
    echo "[seed $S] in.triaxial: done before ($(cat "$D/ours/done") s), skipped"
  fi
  [[ -s "$D/ours/packing.data" ]] || { echo "[seed $S] no $D/ours/packing.data" >&2; exit 1; }
  # ---- YADE on the packing in.triaxial wrote ----
  if [[ "$FORCE" == 1 || ! -e "$D/yade/done" ]]; then
    rm -f "$D/yade/done"
    echo "[seed $S] YADE (1 thread) ..."
    t=$SECONDS
    : > "$D/yade/log.txt"    # exists before tail follows it
    # shellcheck disable=SC2086  # YADE_ARGS: options, split on purpose
    "$YADE" -n -j1 -x "$HERE/triaxial_yade.py" "$D/ours/packing.data" "$D/yade/triaxial.csv" \
        --eps-end "$EPS_END" --erate "$ERATE" --progress-pct 5 $YADE_ARGS >> "$D/yade/log.txt" 2>&1 &
    ypid=$!
    # progress: the stage lines and every 5 % of the shearing, from the log
    tail -n +1 -f --pid=$ypid "$D/yade/log.txt" 2>/dev/null | grep --line-buffered '^\[triaxial_yade\]' | \
        sed -u "s/^\[triaxial_yade\]/[seed $S] yade:/" || true
    wait $ypid || { echo "[seed $S] YADE FAILED, see $D/yade/log.txt" >&2; tail -5 "$D/yade/log.txt" >&2; exit 1; }
    grep -q '^\[triaxial_yade\] done' "$D/yade/log.txt" \
      || { echo "[seed $S] YADE did not finish, see $D/yade/log.txt" >&2; exit 1; }
    echo "$((SECONDS - t))" > "$D/yade/done"
    echo "[seed $S] YADE: $((SECONDS - t)) s"
  else
    echo "[seed $S] YADE: done before ($(cat "$D/yade/done") s), skipped"
  fi
done

"$PY" "$HERE/compare.py" "$RUNDIR" --label "N $N, to $EPS_END, erate $ERATE"
echo "run_peer.sh finished $(date '+%F %T'), $((SECONDS - T0)) s" >> "$RUNDIR/run_info.txt"
echo "run_peer.sh: all done in $((SECONDS - T0)) s ($RUNDIR)"
