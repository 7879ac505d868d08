// lmp: LIGGGHTS (Debian's libliggghts 3.8.0) with the dspile styles registered at run time.
// Command line and behaviour are those of the stock `liggghts` executable; dspile only adds styles.
// In an MPMD launch (mpirun -np N lmp ... : -np M shellfe ...) LIGGGHTS runs on lmp's own ranks only.
#include <mpi.h>

#include <cstdio>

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

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  // Line-buffered screen output: libliggghts' error->one() ends with MPI_Abort, which discards a fully
  // buffered stdout, so its "ERROR on proc N: ..." would never reach the user (seen with the stock binary).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  dspile::register_contact_styles();
  int status = 0;
  try {
    LAMMPS_NS::LAMMPS lammps(argc, argv, dspile::coupling::dem_communicator());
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
