#include "shell_couple_stl.h"

#include "shell_couple_log.h"

namespace LAMMPS_NS {

bool write_contact_face_files(MPI_Comm world, const dspile::coupling::ShellMesh &mesh,
                              const dspile::coupling::ContactFaces &faces, const std::string &prefix, FILE *screen,
                              FILE *logfile, std::string &bad_path) {
  int me = 0;
  MPI_Comm_rank(world, &me);
  int ok = 1;
  if (me == 0) {
    for (std::size_t p = 0; p < mesh.plates.size(); ++p) {
      const std::string path = prefix + mesh.plates[p].name + ".stl";
      if (!dspile::coupling::write_plate_stl(mesh, faces, static_cast<int>(p), path)) {
        ok = 0;
        bad_path = path;
        break;
      }
      char buf[512];
      std::snprintf(buf, sizeof buf, "fix shell/couple: wrote contact face of plate '%s' (%zu triangles) to %s\n",
                    mesh.plates[p].name.c_str(), faces.of_plate[p].size(), path.c_str());
      shell_couple_log(screen, logfile, buf);
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  return ok != 0;
}

}  // namespace LAMMPS_NS
