# The machine line of every benchmark table in bench/results.md (host, cores, CPU model); sourced by the bench
# scripts. nproc --all counts the machine's cores whatever OMP_NUM_THREADS or the affinity say (contact_kernel.sh
# sets OMP_NUM_THREADS=1 for its LAMMPS run); DSPILE_CORES overrides it.
bench_machine() {
  echo "$(uname -n), ${DSPILE_CORES:-$(nproc --all)} cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
}
