#include "shell_mesh_deformer.h"

#include <cmath>
#include <cstdio>

#include "domain.h"
#include "fix_mesh_surface.h"
#include "lammps.h"
#include "mesh_mover.h"
#include "liggghts_internals.h"
#include "tri_mesh.h"

namespace LAMMPS_NS {

// MeshMover is a friend of the mesh classes; a mover that never moves on its own gives us the node and "v"
// arrays (get_nodes, get_v).
class ShellMeshMover : public MeshMover {
 public:
  ShellMeshMover(LAMMPS *lmp, AbstractMesh *mesh) : MeshMover(lmp, mesh, nullptr) {}
  void post_create() override {}
  void pre_delete() override {}
  void initial_integrate(double, double, double) override {}
};

ShellMeshDeformer::ShellMeshDeformer(LAMMPS *lmp, FixMeshSurface *fix_mesh,
                                     const dspile::coupling::ContactFaces &faces, int plate)
    : lmp_(lmp), fix_mesh_(fix_mesh), mesh_(fix_mesh->triMesh()), faces_(faces), plate_(plate) {
  if (!mesh_->prop().getElementProperty<MultiVectorContainer<double, 3, 3> >("v"))
    mesh_->prop().addElementProperty<MultiVectorContainer<double, 3, 3> >("v", "comm_exchange_borders",
                                                                          "frame_invariant", "restart_no");
  // A moving mesh: fix neighlist/mesh uses skin-based lists and LIGGGHTS checks node motion against the skin.
  mesh_->registerMove(false, true, false);
  mover_ = new ShellMeshMover(lmp, mesh_);
}

ShellMeshDeformer::~ShellMeshDeformer() {
  if (mesh_) {
    // The mesh stays where the structure put it, but no longer moves: its wall velocity is zero again.
    MultiVectorContainer<double, 3, 3> *v = mesh_->prop().getElementProperty<MultiVectorContainer<double, 3, 3> >("v");
    if (v) v->setAll(0.);
    mesh_->unregisterMove(false, true, false);
  }
  delete mover_;
}

std::string ShellMeshDeformer::map_elements(const std::vector<double> &P) {
  const int nall = mesh_->sizeLocal() + mesh_->sizeGhost();
  // Called at every step (motion extrapolate): the element copies of this rank only change when LIGGGHTS
  // re-distributes the mesh at a neighbour build. If every copy still has the id it had at the last full mapping,
  // and its first node is where the mapping puts it (the last positions written, plus its periodic shift), the
  // mapping stands; the full search below costs about 3 % of a coupled run's DEM time.
  if (static_cast<int>(ids_.size()) == nall && still_mapped(P)) return "";
  ids_.clear();
  const std::vector<std::int32_t> &tris = faces_.of_plate[plate_];
  map_.assign(3 * nall, -1);
  shift_.assign(3 * nall, 0.0);
  Domain *domain = lmp_->domain;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
  for (int i = 0; i < nall; ++i) {
    const int k = mesh_->id(i);
    char buf[512];
    if (k < 0 || k >= static_cast<int>(tris.size())) {
      std::snprintf(buf, sizeof buf, "element id %d of mesh '%s' is outside the %d triangles of FE plate %d", k,
                    mesh_->mesh_id(), static_cast<int>(tris.size()), plate_);
      return buf;
    }
    const dspile::coupling::FaceTriangle &t = faces_.triangles[tris[k]];
    double node[3][3], centre[3] = {0, 0, 0}, fe_centre[3] = {0, 0, 0}, scale = 0;
    for (int j = 0; j < 3; ++j) {
      mesh_->node(i, j, node[j]);
      for (int d = 0; d < 3; ++d) {
        centre[d] += node[j][d] / 3;
        fe_centre[d] += P[3 * t.node[j] + d] / 3;
      }
    }
    for (int d = 0; d < 3; ++d) {
      const double e = P[3 * t.node[1] + d] - P[3 * t.node[0] + d];
      scale += e * e;
    }
    // A ghost copy across a periodic boundary is shifted by whole box lengths.
    for (int d = 0; d < 3; ++d)
      shift_[3 * i + d] = periodic[d] ? std::round((centre[d] - fe_centre[d]) / prd[d]) * prd[d] : 0.0;
    const double tol2 = 1e-16 * scale;  // relative 1e-8 of an edge: the STL carries the exact doubles
    for (int j = 0; j < 3; ++j) {
      for (int m = 0; m < 3; ++m) {
        double d2 = 0;
        for (int d = 0; d < 3; ++d) {
          const double e = node[j][d] - shift_[3 * i + d] - P[3 * t.node[m] + d];
          d2 += e * e;
        }
        if (d2 <= tol2) map_[3 * i + j] = t.node[m];
      }
      if (map_[3 * i + j] < 0) {
        std::snprintf(buf, sizeof buf,
                      "node %d (%.9g %.9g %.9g) of element %d of mesh '%s' is not a node of FE plate %d's contact-face "
                      "triangle %d: the mesh file is not the one generated from this FE mesh",
                      j, node[j][0], node[j][1], node[j][2], k, mesh_->mesh_id(), plate_, k);
        return buf;
      }
    }
  }
  ids_.resize(nall);
  for (int i = 0; i < nall; ++i) ids_[i] = mesh_->id(i);
  return "";
}

bool ShellMeshDeformer::still_mapped(const std::vector<double> &P) const {
  const int nall = static_cast<int>(ids_.size());
  for (int i = 0; i < nall; ++i) {
    if (mesh_->id(i) != ids_[i]) return false;
    double node[3];
    mesh_->node(i, 0, node);
    const int m = map_[3 * i];
    for (int d = 0; d < 3; ++d)
      if (node[d] != P[3 * m + d] + shift_[3 * i + d]) return false;  // the exact doubles apply() wrote
  }
  return true;
}

void ShellMeshDeformer::apply(const std::vector<double> &pos, const std::vector<double> &vel) {
  const int nall = mesh_->sizeLocal() + mesh_->sizeGhost();
  double ***node = mover_->get_nodes();
  double ***v = mover_->get_v();
  for (int i = 0; i < nall; ++i)
    for (int j = 0; j < 3; ++j) {
      const int m = map_[3 * i + j];
      for (int d = 0; d < 3; ++d) {
        node[i][j][d] = pos[3 * m + d] + shift_[3 * i + d];
        v[i][j][d] = vel[3 * m + d];
      }
    }
  mesh_->updateCenterRbound(0, nall);
  dspile::internals::recalc_surface_properties(*fix_mesh_);
}

}  // namespace LAMMPS_NS
