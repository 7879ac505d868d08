# Sourced by dspile's scripts: lets Open MPI's mpirun work as root (containers, CI) and with more ranks than
# cores (the tests run 2- and 4-rank cases on 2-core machines).
export OMPI_ALLOW_RUN_AS_ROOT=1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# No binding of ranks to cores: every mpirun binds its rank 0 to core 0, so two jobs at once (ctest -j2, runs side by
# side) shared one core while the other idled (measured: two 1-rank in.hload runs at 50 % CPU each).
export OMPI_MCA_hwloc_base_binding_policy=none
# The cores this machine gives us, counted before OMP_NUM_THREADS=1 below: GNU nproc honours OMP_NUM_THREADS and
# said 1, so from 2026-12-20 the build and `ctest -j` of scripts/test.sh ran one job at a time. The scripts use this.
DSPILE_CORES=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
export DSPILE_CORES
# One thread per process in the BLAS (Debian's default libblas is OpenBLAS' pthread build): MPI ranks already use
# the cores, and a threaded BLAS splits its sums by the thread count it finds, so the same shellfe solve gave
# results 1e-13 apart depending on how the process was started (coupling_shellfe_partner_mode: spawned from 1 or 2
# DEM ranks, MPMD; identical with one thread).
export OPENBLAS_NUM_THREADS=1
export OMP_NUM_THREADS=1
# Debian's python3 has python3-matplotlib (installed by install-deps.sh); a python3 earlier on PATH may not.
if [[ -x /usr/bin/python3 ]]; then export DSPILE_PYTHON=/usr/bin/python3; else export DSPILE_PYTHON=python3; fi
