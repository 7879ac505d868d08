// The contact faces of the FE plates as STL files, which the input's `fix mesh/surface/stress file ...` then reads
// (the FE mesh is the only source of the plates' geometry). Written by rank 0 (coupling/shell_mesh.h,
// write_plate_stl: 17 significant digits, so that LIGGGHTS' nodes are the FE positions bit for bit).
#ifndef DSPILE_SHELL_COUPLE_STL_H
#define DSPILE_SHELL_COUPLE_STL_H

#include <mpi.h>

#include <cstdio>
#include <string>

#include "shell_mesh.h"

namespace LAMMPS_NS {

// Plate NAME goes to PREFIX NAME .stl; each file written is logged. Collective over world: false on every rank when
// rank 0 could not write a file (bad_path: that file, on rank 0).
bool write_contact_face_files(MPI_Comm world, const dspile::coupling::ShellMesh &mesh,
                              const dspile::coupling::ContactFaces &faces, const std::string &prefix, FILE *screen,
                              FILE *logfile, std::string &bad_path);

}  // namespace LAMMPS_NS

#endif
