// lmp: LIGGGHTS (Debian's libliggghts 3.8.0) with the dspile styles registered at run time.
// Command line and behaviour are those of the stock `liggghts` executable; dspile only adds styles.
// In an MPMD launch (mpirun -np N lmp ... : -np M shellfe ...) LIGGGHTS runs on lmp's own ranks only.
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "launch.h"

#include "input.h"
#include "lammps.h"
#include "register_styles.h"
#include "run_stop_request.h"

// Every MPI_Finalize of this program, libliggghts' included (the end of the input, `quit`, error->all), passes
// here first (the MPI profiling interface: the executable's definition comes before libmpi's): an MPMD partner
// still waiting is told to stop (coupling/launch.h), else Open MPI's MPI_Finalize would wait for it for ever.
extern "C" int MPI_Finalize() {
  dspile::coupling::release_mpmd_partner();
  return PMPI_Finalize();
}

// `-screen none` (or `-sc none`) becomes `-screen /dev/null`: libliggghts 3.8 prints to rank 0's screen without
// checking it, for example when a mesh file is read (InputMeshTri::meshtrifile), so a run without a screen ended
// in a segmentation fault at its first mesh wall. /dev/null is the same silence, with a stream to write to.
static std::vector<char *> screen_none_to_dev_null(int argc, char **argv) {
  static char dev_null[] = "/dev/null";
  std::vector<char *> args(argv, argv + argc);
  for (int i = 1; i + 1 < argc; ++i) {
    const bool screen = std::strcmp(argv[i], "-screen") == 0 || std::strcmp(argv[i], "-sc") == 0;
    if (screen && std::strcmp(argv[i + 1], "none") == 0) args[i + 1] = dev_null;
  }
  args.push_back(nullptr);
  return args;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  std::vector<char *> args = screen_none_to_dev_null(argc, argv);
  // Line-buffered screen output: libliggghts' error->one() ends with MPI_Abort, which discards a fully
  // buffered stdout, so its "ERROR on proc N: ..." would never reach the user (seen with the stock binary).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  dspile::register_contact_styles();
  int status = 0;
  try {
    LAMMPS_NS::LAMMPS lammps(argc, args.data(), dspile::coupling::dem_communicator());
    dspile::register_all_styles(&lammps);
    lammps.input->file();
  } catch (const dspile::RunStopRequest &stop) {
    // A run stopped on a signal (fix checkpoint): the LAMMPS object is gone by now, its files closed and a
    // coupling partner shut down; the reason is in the log already.
    status = stop.exit_status;
  }
  MPI_Finalize();
  return status;
}
