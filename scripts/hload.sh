#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the coupled horizontal loading test of the paper's
# section 4 (inputs/in.hload: 10000 particles between two shellfe sheet piles, heads pushed 15 mm) on 2 DEM ranks
# (shellfe is spawned on one more process) and draws the figures like the paper's Figures 7, 8 and 9.
# Extra arguments go to lmp, e.g. `scripts/hload.sh -var N 2000 -var psd toyoura_psd_x36` (a quick look).
# DSPILE_NP: DEM ranks (2); DSPILE_OUT: output folder (out/hload). `--resume` first: go on from the newest
# checkpoint of a stopped run in that folder (doc/checkpoints.md). `--mpmd` (after `--resume`, if given): shellfe
# as the second application of the mpirun instead of spawned (a cluster's fixed slots, doc/cluster.md).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/job_start.sh" hload
# --resume: the run goes on from the newest complete checkpoint in $out/checkpoint, of its loading or of its
# preparation (doc/checkpoints.md); give
# the same other arguments as the run that was stopped (a different setting is refused, naming it)
log="$out/log.liggghts"
resume=()
if [[ "${1:-}" == "--resume" ]]; then
  shift
  # `-var resume S` (a checkpoint of the loading) or `-var resume_prep S` (of the preparation)
  vars=$("$DSPILE_PYTHON" "$top/scripts/resume_point.py" --lmp-vars "$out")
  read -r -a resume <<< "$vars"
  step=${resume[2]}
  log="$out/log.${resume[1]}_$step.liggghts"
  echo "resuming the horizontal loading test in $out from the checkpoint of step $step (${resume[1]})"
fi
# --mpmd: shellfe started beside lmp as `shellfe -partner`; fix shell/couple sends it plates.in and its options
# once the run has written them (include/hload_couple.in), for a new run and a resumed one alike
mpmd=()
again=--resume   # how the stop message below says to go on
if [[ "${1:-}" == "--mpmd" ]]; then
  shift
  again="--resume --mpmd"
  mpmd=(-var partner mpmd : -np 1 "$top/build/shellfe/shellfe" -partner)
  echo "shellfe as the second application of the mpirun: ${mpmd[*]:4}"
fi
cd "$top/inputs"
# A run stopped by a signal (a batch system's time limit, Ctrl-C: doc/fix_checkpoint.md) has written a checkpoint
# of the step it stopped at: say how to go on, and end with its status.
status=0
mpirun -np "$np" "$top/build/lmp" -in in.hload -var out "$out" -var shellfe "$top/build/shellfe/shellfe" \
  -log "$log" "${resume[@]}" "$@" "${mpmd[@]}" || status=$?
if (( status != 0 )); then
  if grep -q "^fix checkpoint: run stopped by" "$log" 2>/dev/null; then
    echo "the horizontal loading test stopped on a signal after a checkpoint; go on with:"
    echo "  DSPILE_OUT=$out bash $top/scripts/main.sh $again $*"
  fi
  exit "$status"
fi
"$DSPILE_PYTHON" "$top/scripts/dump_to_vtp.py" "$out"   # the text snapshots of a run under MPMD, if any
"$DSPILE_PYTHON" "$top/scripts/make_pvd.py" "$out/particles.pvd" "$out/particles_" vtp 4.0e-6
"$DSPILE_PYTHON" "$top/scripts/plates_alone.py" "$out" "$top/build/shellfe/shellfe"
"$DSPILE_PYTHON" "$top/scripts/plot_hload.py" "$out"
echo "horizontal loading test done: figures $out/hload_load.png, hload_displacement.png, hload_centre_stress.png;"
echo "data $out/load_displacement.csv, $out/centre_stress.csv; ParaView: $out/particles.pvd, $out/plates.pvd"
