// A mesh module that records every particle-triangle contact force of a `fix mesh/surface(/stress)` mesh with
// its contact point, for fix shell/couple.
//
// fix wall/gran hands each particle-wall force, the vector from the particle centre to the contact point and the
// local triangle index to FixMeshSurface::add_particle_contribution, which passes them to the mesh's modules in
// order (the stress module sums them per triangle). LIGGGHTS 3.8 has no public way to add a module to an
// existing mesh fix, so install() inserts this one at the front of the module list (liggghts_internals.h); at the front it sees the force before the stress module negates it in place.
#ifndef DSPILE_SHELL_MESH_CONTACT_TAP_H
#define DSPILE_SHELL_MESH_CONTACT_TAP_H

#include <vector>

#include "mesh_module.h"

namespace LAMMPS_NS {

class ShellMeshContactTap : public MeshModule {
 public:
  // One record per contact: local triangle index, the particle's atom type, force on the wall [N] (3), contact
  // point [m] (3), unit contact normal (3) and secant normal stiffness |F.n| / overlap [N/m] (0 without overlap).
  // The atom tag and the triangle's global id give the contacts an order that does not depend on how LIGGGHTS
  // stores the mesh elements (their local order differs after read_restart).
  struct Contact {
    int tri;
    int tri_id;
    int atom_tag;
    int atom_type;
    double f[3];
    double c[3];
    double n[3];
    double k_secant;
  };

  // Creates the tap and inserts it into fix_mesh's module list (front). groupbit: particles that count.
  static ShellMeshContactTap *install(LAMMPS *lmp, FixMeshSurface *fix_mesh, int groupbit);
  // Removes the tap from the module list of its mesh fix and deletes it.
  static void uninstall(ShellMeshContactTap *tap);

  void add_particle_contribution(int ip, double *frc, double *delta, int iTri, double *v_wall) override;

  void set_recording(bool on) { recording_ = on; }
  void clear() { contacts_.clear(); }
  const std::vector<Contact> &contacts() const { return contacts_; }
  // Sorts the recorded contacts by (triangle id, atom tag), in place, and returns them: summing in this order gives
  // the same bits whatever the local element order.
  const std::vector<Contact> &sorted_contacts();
  FixMeshSurface *fix() { return fix_mesh; }

 private:
  ShellMeshContactTap(LAMMPS *lmp, int &iarg, FixMeshSurface *fix_mesh, int groupbit);

  int groupbit_;
  bool recording_ = false;
  std::vector<Contact> contacts_;
};

}  // namespace LAMMPS_NS

#endif
