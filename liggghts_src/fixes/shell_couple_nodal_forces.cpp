#include "shell_couple_nodal_forces.h"

#include "nodal_forces.h"
#include "shell_mesh_contact_tap.h"
#include "shell_mesh_deformer.h"
#include "tri_mesh.h"

namespace LAMMPS_NS {

std::string add_contacts_to_nodes(const std::vector<ShellMeshContactTap *> &taps,
                                  const std::vector<std::unique_ptr<ShellMeshDeformer>> &deformers,
                                  const std::vector<double> &positions, const InterfaceStiffness &stiffness,
                                  std::vector<double> &local) {
  // Forces, then the interface stiffness, in one buffer so that one reduction does both.
  const std::size_t n3 = positions.size();
  const bool with_k = stiffness.active();
  if (local.size() != (with_k ? 2 : 1) * n3) local.assign((with_k ? 2 : 1) * n3, 0.0);
  for (std::size_t p = 0; p < taps.size(); ++p) {
    ShellMeshDeformer &def = *deformers[p];
    const std::string why = def.map_elements(positions);
    if (!why.empty()) return why;
    TriMesh *mesh = def.mesh();
    // In (triangle id, atom tag) order: the sums do not depend on LIGGGHTS' element order (restart: bit-identical).
    for (const ShellMeshContactTap::Contact &c : taps[p]->sorted_contacts()) {
      double x[3][3], w[3];
      for (int j = 0; j < 3; ++j) mesh->node(c.tri, j, x[j]);
      dspile::coupling::barycentric_weights(x[0], x[1], x[2], c.c, w);
      // The stiffness is shared with clipped weights: with the plain ones a contact point just outside its
      // triangle gave a node a negative spring, which the partner refused (full in.hload run, at 6.7 mm).
      double wk[3];
      dspile::coupling::stiffness_weights(w, wk);
      double kn = 0, kt = 0;
      if (with_k && c.k_secant > 0) stiffness.of_contact(c.k_secant, static_cast<int>(p), c.atom_type, kn, kt);
      for (int j = 0; j < 3; ++j) {
        const int m = def.fe_node(c.tri, j);
        for (int d = 0; d < 3; ++d) local[3 * m + d] += w[j] * c.f[d];
        // Diagonal of w (kn n n^T + kt (I - n n^T)): the node's share of the contact's stiffness.
        if (with_k && c.k_secant > 0)
          for (int d = 0; d < 3; ++d)
            local[n3 + 3 * m + d] += wk[j] * (kn * c.n[d] * c.n[d] + kt * (1.0 - c.n[d] * c.n[d]));
      }
    }
  }
  return "";
}

void sum_nodal_loads(MPI_Comm world, std::vector<double> local, std::size_t n3, bool with_stiffness,
                     std::vector<double> &forces, std::vector<double> &stiffness) {
  if (local.empty()) local.assign((with_stiffness ? 2 : 1) * n3, 0.0);
  // Every rank gets the sum (the in-process partner runs on every rank).
  std::vector<double> sum(local.size(), 0.0);
  MPI_Allreduce(local.data(), sum.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, world);
  forces.assign(sum.begin(), sum.begin() + n3);
  stiffness.assign(sum.begin() + n3, sum.end());
}

void force_and_moment(const std::vector<double> &forces, const std::vector<double> &positions, double out[6]) {
  for (int k = 0; k < 6; ++k) out[k] = 0;
  const std::size_t n = forces.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double *f = &forces[3 * i], *x = &positions[3 * i];
    for (int d = 0; d < 3; ++d) out[d] += f[d];
    out[3] += x[1] * f[2] - x[2] * f[1];
    out[4] += x[2] * f[0] - x[0] * f[2];
    out[5] += x[0] * f[1] - x[1] * f[0];
  }
}

}  // namespace LAMMPS_NS
