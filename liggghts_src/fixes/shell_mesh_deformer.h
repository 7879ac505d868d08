// Deforms a LIGGGHTS triangle mesh (fix mesh/surface) to given FE node positions and velocities.
//
// LIGGGHTS 3.8 has no deforming meshes, but stores every triangle's three nodes with the element (a shared node
// is repeated in each triangle, owned and ghost copies alike) and a per-node velocity property "v" that fix
// wall/gran interpolates at the contact point for the wall velocity. This class
//  - maps each local element (owned and ghost, by its global id and node coordinates) to its three FE nodes,
//  - writes positions and velocities into every copy, reached through a MeshMover (a friend of the mesh class,
//    which exposes the node and velocity arrays),
//  - recomputes centres, bounding radii, edge vectors, normals and areas with SurfaceMesh's own protected routines
//    (liggghts_internals.h), and
//  - registers the mesh as moving, so that fix neighlist/mesh keeps its skin-based lists and LIGGGHTS itself
//    rebuilds them once a node has moved half the skin (MultiNodeMesh::decideRebuild).
// Not updated: which edges/corners are "active" (decided from coplanarity when the mesh is read); see the doc page.
#ifndef DSPILE_SHELL_MESH_DEFORMER_H
#define DSPILE_SHELL_MESH_DEFORMER_H

#include <string>
#include <vector>

#include "shell_mesh.h"

namespace LAMMPS_NS {

class FixMeshSurface;
class LAMMPS;
class TriMesh;
class ShellMeshMover;

class ShellMeshDeformer {
 public:
  // plate: index of the FE plate whose contact face this mesh is; faces: triangulation from the FE mesh.
  ShellMeshDeformer(LAMMPS *lmp, FixMeshSurface *fix_mesh, const dspile::coupling::ContactFaces &faces, int plate);
  ~ShellMeshDeformer();
  ShellMeshDeformer(const ShellMeshDeformer &) = delete;
  ShellMeshDeformer &operator=(const ShellMeshDeformer &) = delete;

  // Maps every local element to its FE nodes, given the FE positions the mesh currently has (3 per FE node).
  // Returns "" or a message naming the first element that matches no FE triangle (e.g. a stale STL file).
  std::string map_elements(const std::vector<double> &fe_positions);

  // FE node index of node j of local element i (after map_elements).
  int fe_node(int i, int j) const { return map_[3 * i + j]; }

  // Writes FE positions [m] and velocities [m/s] (3 per FE node) into all element copies and recomputes the
  // geometry. Collective over the DEM ranks. Call map_elements first (same step).
  void apply(const std::vector<double> &positions, const std::vector<double> &velocities);

  // The mesh fix was deleted (unfix): forget it, the destructor then leaves it alone.
  void detach() { mesh_ = nullptr; }

  TriMesh *mesh() { return mesh_; }
  FixMeshSurface *fix() { return fix_mesh_; }
  int plate() const { return plate_; }

 private:
  LAMMPS *lmp_;
  FixMeshSurface *fix_mesh_;
  TriMesh *mesh_;
  const dspile::coupling::ContactFaces &faces_;
  int plate_;
  ShellMeshMover *mover_ = nullptr;
  std::vector<int> map_;        // 3 FE node indices per local element
  std::vector<double> shift_;   // periodic image shift per local element (3)
  std::vector<int> ids_;        // element id per local element at the last full mapping (empty: none valid)
  // The last mapping still holds for these element copies and FE positions (see map_elements).
  bool still_mapped(const std::vector<double> &fe_positions) const;
};

}  // namespace LAMMPS_NS

#endif
