#!/usr/bin/env bash
# Installs the Debian packages dspile needs, and only those that are missing. Debian 12, as root or with sudo.
# --no-install-recommends: the recommended paraview/python3-vtk packages conflict with python3-vtk9 on Debian 12
# and would make apt refuse the whole set.
set -euo pipefail
PACKAGES=(
  cmake make g++ pkg-config
  liggghts libliggghts-dev              # LIGGGHTS 3.8.0: the DEM library we extend, and the stock binary (peer code)
  libopenmpi-dev openmpi-bin            # MPI
  libeigen3-dev                         # small dense algebra
  petsc-dev                             # sparse solvers, Newton (with MUMPS, SuperLU_dist, hypre)
  libvtk9-dev                           # VTK files
  googletest libgtest-dev               # unit tests
  python3 python3-matplotlib python3-numpy   # figures and test checkers
  python3-scipy                         # statistics in the test checkers (Student-t quantiles, fits)
  python3-vtk9                          # reading the VTK output (.vtu/.vtp) back in the tests
  python3-pytest                        # the Python test runner
  nlohmann-json3-dev                    # JSON reading and writing in the closure tool (dspile-closure)
  python3-psutil                        # process memory (RSS) of lmp and shellfe in the benchmarks and the soak
  yade                                  # YADE, the DEM peer code the sand behaviour is checked against
  lammps                                # LAMMPS (/usr/bin/lmp), the peer of the contact-kernel benchmark (bench/contact_kernel.sh)
  clang libclang-rt-14-dev              # libFuzzer builds of the readers (scripts/fuzz.sh); the runtime is only recommended
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
