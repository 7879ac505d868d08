# The start of a job script (scripts/hload.sh, scripts/triaxial.sh), sourced with the job's name once the script has
# set $top to the checkout:   source "$top/scripts/job_start.sh" NAME
# Sets the run environment (env.sh), installs what is missing, builds, and sets np (DEM ranks: DSPILE_NP, default
# 2) and out (the output folder: DSPILE_OUT, default out/NAME), which it creates.
source "$top/scripts/env.sh"
bash "$top/scripts/install-deps.sh"
bash "$top/scripts/build.sh"
np=${DSPILE_NP:-2}
out=${DSPILE_OUT:-$top/out/$1}
mkdir -p "$out"
