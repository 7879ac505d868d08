// Getting the two sides connected.
//
// Spawn: the DEM side starts the structure executable with MPI_Comm_spawn (spawn_structure) and talks to it over
// the resulting intercommunicator; the child finds it with MPI_Comm_get_parent.
// MPMD: `mpirun -np N lmp ... : -np M shellfe ...` puts both applications in one MPI_COMM_WORLD. Each side, right
// after MPI_Init, splits MPI_COMM_WORLD by the MPI_APPNUM attribute and builds an intercommunicator to the other
// application with MPI_Intercomm_create (dem_communicator for lmp, structure_connect for the structure).
#ifndef DSPILE_COUPLING_LAUNCH_H
#define DSPILE_COUPLING_LAUNCH_H

#include <mpi.h>

#include <string>
#include <vector>

namespace dspile {
namespace coupling {

// For lmp's main, after MPI_Init: the communicator LIGGGHTS runs on. MPI_COMM_WORLD unless lmp runs as one
// application of an MPMD launch, then lmp's own ranks (and mpmd_intercomm() is the link to the other app).
// More than two applications: prints an error and aborts.
MPI_Comm dem_communicator();

// Intercommunicator to the structure application built by dem_communicator (MPI_COMM_NULL when not MPMD).
MPI_Comm mpmd_intercomm();
// fix shell/couple calls this when its MPMD session has ended, cleanly or by an Abort it sent.
void mpmd_session_ended();
// For lmp's MPI_Finalize (every way out of LIGGGHTS that finalizes: the end of the input, `quit`, error->all):
// an MPMD structure whose session has not ended (the input had no fix shell/couple partner mpmd, stopped before
// it, or stopped with an ERROR during it) is sent Abort with the reason. Open MPI's MPI_Finalize waits for every
// process of the launch, so without it lmp and a partner that waits for its input or for the next message would
// both hang. Called on every DEM rank; only rank 0 of `dem` sends, so it needs no other rank.
void release_mpmd_partner();

// Collective over `dem`: spawns `nprocs` copies of `command args...`; returns the intercommunicator, or
// MPI_COMM_NULL and an explanation in *error.
MPI_Comm spawn_structure(MPI_Comm dem, const std::string &command, const std::vector<std::string> &args, int nprocs,
                         std::string *error);

// For the structure executable, after MPI_Init: its own communicator and the intercommunicator to the DEM side
// (spawned: the parent; MPMD: the other application). inter == MPI_COMM_NULL: started standalone.
struct StructureConnection {
  MPI_Comm local = MPI_COMM_WORLD;
  MPI_Comm inter = MPI_COMM_NULL;
  bool spawned = false;
};
StructureConnection structure_connect();

}  // namespace coupling
}  // namespace dspile

#endif
