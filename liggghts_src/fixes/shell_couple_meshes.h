// fix shell/couple's hold on the input's mesh fixes: per FE plate, its `fix mesh/surface(/stress)`, the contact tap
// installed in it (ShellMeshContactTap) and the deformer that moves it (ShellMeshDeformer).
#ifndef DSPILE_SHELL_COUPLE_MESHES_H
#define DSPILE_SHELL_COUPLE_MESHES_H

#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "shell_mesh.h"

namespace LAMMPS_NS {

class LAMMPS;
class ShellMeshContactTap;
class ShellMeshDeformer;

class ShellCoupleMeshes {
 public:
  // Binds plate p to the mesh fix ids[p]: it must exist, be a mesh/surface fix and not be moved by anything else.
  // Returns "" or the refusal. groupbit: the particles whose contacts count.
  std::string bind(LAMMPS *lmp, const std::vector<std::string> &ids, const dspile::coupling::ShellMesh &fe,
                   const dspile::coupling::ContactFaces &faces, int groupbit, const std::string &stl_prefix);
  bool bound() const { return bound_; }

  // After LIGGGHTS distributed the meshes: each must be exactly its FE contact face at `positions` (catches stale
  // or hand-made STL files). Collective; returns "" or why (local: only this rank knows the details).
  std::string check(MPI_Comm world, const std::vector<std::string> &ids, const dspile::coupling::ShellMesh &fe,
                    const dspile::coupling::ContactFaces &faces, const std::vector<double> &positions, bool &local);

  // Maps every local element of every mesh to its FE nodes at `positions`; "" or why one matches none.
  std::string map(const std::vector<double> &positions);
  // Writes positions and velocities (3 per FE node) into every mesh.
  void apply(const std::vector<double> &positions, const std::vector<double> &velocities);

  // Removes the taps from the mesh fixes that still exist (unfix may have deleted one before us).
  void unbind(LAMMPS *lmp, const std::vector<std::string> &ids);

  const std::vector<ShellMeshContactTap *> &taps() const { return taps_; }
  const std::vector<std::unique_ptr<ShellMeshDeformer>> &deformers() const { return deformers_; }

  ShellCoupleMeshes();
  ~ShellCoupleMeshes();

 private:
  std::vector<ShellMeshContactTap *> taps_;
  std::vector<std::unique_ptr<ShellMeshDeformer>> deformers_;
  bool bound_ = false;
};

}  // namespace LAMMPS_NS

#endif
