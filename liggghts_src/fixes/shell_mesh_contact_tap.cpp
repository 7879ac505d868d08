#include "shell_mesh_contact_tap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "atom.h"
#include "fix_mesh_surface.h"
#include "liggghts_internals.h"

namespace LAMMPS_NS {

namespace {
const char *const kTapName = "dspile_shell_couple_tap";
}

ShellMeshContactTap::ShellMeshContactTap(LAMMPS *lmp, int &iarg, FixMeshSurface *fix_mesh, int groupbit)
    : MeshModule(lmp, iarg, 0, nullptr, fix_mesh), groupbit_(groupbit) {}

ShellMeshContactTap *ShellMeshContactTap::install(LAMMPS *lmp, FixMeshSurface *fix_mesh, int groupbit) {
  int iarg = 0;
  ShellMeshContactTap *tap = new ShellMeshContactTap(lmp, iarg, fix_mesh, groupbit);
  dspile::internals::mesh_modules(*fix_mesh)[kTapName] = tap;
  std::vector<std::string> &order = dspile::internals::mesh_module_order(*fix_mesh);
  order.insert(order.begin(), kTapName);
  return tap;
}

void ShellMeshContactTap::uninstall(ShellMeshContactTap *tap) {
  if (!tap) return;
  FixMeshSurface *fm = tap->fix_mesh;
  dspile::internals::mesh_modules(*fm).erase(kTapName);
  std::vector<std::string> &order = dspile::internals::mesh_module_order(*fm);
  order.erase(std::remove(order.begin(), order.end(), std::string(kTapName)), order.end());
  delete tap;
}

void ShellMeshContactTap::add_particle_contribution(int ip, double *frc, double *delta, int iTri, double *) {
  if (!recording_ || !(atom->mask[ip] & groupbit_)) return;
  // frc is the force on the particle (this module runs before the stress module negates it); the wall gets -frc.
  // The contact point is the particle centre plus delta (the closest point of the triangle).
  Contact c;
  c.tri = iTri;
  c.tri_id = fix_mesh->triMesh()->id(iTri);
  c.atom_tag = atom->tag[ip];
  c.atom_type = atom->type[ip];
  const double *x = atom->x[ip];
  for (int k = 0; k < 3; ++k) {
    c.f[k] = -frc[k];
    c.c[k] = x[k] + delta[k];
  }
  const double dist = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]);
  const double overlap = atom->radius ? atom->radius[ip] - dist : 0.0;
  c.k_secant = 0;
  for (int k = 0; k < 3; ++k) c.n[k] = dist > 0 ? delta[k] / dist : 0.0;
  if (overlap > 0) c.k_secant = std::fabs(c.f[0] * c.n[0] + c.f[1] * c.n[1] + c.f[2] * c.n[2]) / overlap;
  contacts_.push_back(c);
}

const std::vector<ShellMeshContactTap::Contact> &ShellMeshContactTap::sorted_contacts() {
  std::sort(contacts_.begin(), contacts_.end(), [](const Contact &a, const Contact &b) {
    return a.tri_id != b.tri_id ? a.tri_id < b.tri_id : a.atom_tag < b.atom_tag;
  });
  return contacts_;
}

}  // namespace LAMMPS_NS
