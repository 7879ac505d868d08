#!/usr/bin/env bash
# The calibration job: installs what is missing, builds, runs the periodic triaxial test of the paper's section 3
# (inputs/in.triaxial, 4000 particles) and draws its figure (the paper's Figure 5 with the measured curve).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/job_start.sh" triaxial
cd "$top/inputs"
mpirun -np "$np" "$top/build/lmp" -in in.triaxial -var out "$out" -log "$out/log.liggghts"
"$DSPILE_PYTHON" "$top/scripts/make_pvd.py" "$out/particles.pvd" "$out/particles_" vtp 2.5e-6
"$DSPILE_PYTHON" "$top/scripts/plot_triaxial.py" "$out" "$top/data/toyoura_triaxial_49kPa_dense.csv"
echo "triaxial test done: figure $out/triaxial.png, data $out/triaxial.csv, particles $out/particles.pvd"
