#include "shell_couple_meshes.h"

#include "fix_mesh_surface.h"
#include "lammps.h"
#include "modify.h"
#include "shell_mesh_contact_tap.h"
#include "shell_mesh_deformer.h"
#include "tri_mesh.h"

namespace LAMMPS_NS {

ShellCoupleMeshes::ShellCoupleMeshes() = default;
ShellCoupleMeshes::~ShellCoupleMeshes() = default;

std::string ShellCoupleMeshes::bind(LAMMPS *lmp, const std::vector<std::string> &ids,
                                    const dspile::coupling::ShellMesh &fe, const dspile::coupling::ContactFaces &faces,
                                    int groupbit, const std::string &stl_prefix) {
  Modify *modify = lmp->modify;
  for (std::size_t p = 0; p < ids.size(); ++p) {
    const std::string &id = ids[p];
    const int ifix = modify->find_fix(id.c_str());
    if (ifix < 0)
      return "Fix shell/couple: no fix with ID '" + id + "' for FE plate '" + fe.plates[p].name +
             "' (define it with fix " + id + " all mesh/surface/stress file " + stl_prefix + fe.plates[p].name +
             ".stl type T, or name it with keyword meshes)";
    FixMeshSurface *fm = dynamic_cast<FixMeshSurface *>(modify->fix[ifix]);
    if (!fm) return "fix '" + id + "' is not a fix mesh/surface (style " + modify->fix[ifix]->style + ")";
    TriMesh *mesh = fm->triMesh();
    if (mesh->isMoving())
      return "mesh '" + id + "' is already moved by another fix (fix move/mesh); a coupled mesh moves only with the structure";
    if (fm->surfaceVel())
      return "mesh '" + id + "' has a surface velocity (keyword surface_vel/surface_ang_vel); not allowed on a coupled mesh";
    taps_.push_back(ShellMeshContactTap::install(lmp, fm, groupbit));
    deformers_.emplace_back(new ShellMeshDeformer(lmp, fm, faces, static_cast<int>(p)));
  }
  bound_ = true;
  return "";
}

std::string ShellCoupleMeshes::check(MPI_Comm world, const std::vector<std::string> &ids,
                                     const dspile::coupling::ShellMesh &fe, const dspile::coupling::ContactFaces &faces,
                                     const std::vector<double> &positions, bool &local) {
  int nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  local = false;
  for (std::size_t p = 0; p < deformers_.size(); ++p) {
    TriMesh *mesh = deformers_[p]->mesh();
    const std::size_t expected = faces.of_plate[p].size();
    if (static_cast<std::size_t>(mesh->sizeGlobal()) != expected)
      return "mesh '" + ids[p] + "' has " + std::to_string(mesh->sizeGlobal()) + " triangles, FE plate '" +
             fe.plates[p].name + "' has " + std::to_string(expected) +
             ": the mesh file is not the one generated from this FE mesh";
    const std::string why = deformers_[p]->map_elements(positions);
    const int bad = !why.empty();
    int any = 0;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, world);
    if (any) {
      local = nprocs > 1 && bad;
      return bad ? why : "mesh '" + ids[p] + "' does not match the FE contact face (see the other ranks)";
    }
  }
  return "";
}

std::string ShellCoupleMeshes::map(const std::vector<double> &positions) {
  for (auto &d : deformers_) {
    const std::string why = d->map_elements(positions);
    if (!why.empty()) return why;
  }
  return "";
}

void ShellCoupleMeshes::apply(const std::vector<double> &positions, const std::vector<double> &velocities) {
  for (auto &d : deformers_) d->apply(positions, velocities);
}

void ShellCoupleMeshes::unbind(LAMMPS *lmp, const std::vector<std::string> &ids) {
  for (std::size_t p = 0; p < taps_.size(); ++p) {
    // The mesh fix may have been deleted before us (unfix); then its module list went with it (LIGGGHTS deletes
    // fixes through Modify::delete_fix, so the fix list never holds a deleted fix).
    const int i = lmp->modify->find_fix(ids[p].c_str());
    if (i >= 0 && lmp->modify->fix[i] == taps_[p]->fix()) {
      ShellMeshContactTap::uninstall(taps_[p]);
    } else {
      delete taps_[p];
      deformers_[p]->detach();
    }
  }
  taps_.clear();
  deformers_.clear();
}

}  // namespace LAMMPS_NS
