// The interface stiffness fix shell/couple sends with the forces (keyword interface_stiffness): per overlapping
// particle-plate contact, a normal stiffness kn and a tangential kt [N/m], which the nodal force assembly shares
// among the triangle's nodes. The structure adds them to its tangent, so that the staggered exchange stays stable
// when the contacts are much stiffer than the plate (doc/fix_shell_couple.md, Coupling scheme).
#ifndef DSPILE_INTERFACE_STIFFNESS_H
#define DSPILE_INTERFACE_STIFFNESS_H

#include <vector>

namespace LAMMPS_NS {

struct InterfaceStiffness {
  // none: nothing sent; model: kn = |F_n| / overlap and kt = kn / kratio, kratio = the normalToShearStiffnessRatio
  // the meshes' contact model (rrlinear, a linear law: its tangent is the secant) reads for the contact's type pair;
  // secant: kn = |F_n| / overlap (the tangent of linear contacts); hertz: 1.5 |F_n| / overlap (the tangent of
  // F ~ overlap^1.5); contact: fixed kn, kt per overlapping contact. secant and hertz: kt = ratio kn.
  enum class Law { None, Model, Secant, Hertz, Contact };
  Law law = Law::None;
  double tangential_ratio = 0;  // secant / hertz: kt / kn
  double kn = 0, kt = 0;        // contact: [N/m]
  // model: kn / kt of the contact model per coupled mesh (the fix's plate order) and particle atom type (index 1 ..
  // ntypes), read at init (interface_stiffness_model.h).
  std::vector<std::vector<double>> model_kratio;

  bool active() const { return law != Law::None; }

  // The stiffnesses of a contact of a particle of `atom_type` with coupled mesh `mesh` from its secant normal
  // stiffness |F_n| / overlap (> 0: the contact overlaps).
  void of_contact(double k_secant, int mesh, int atom_type, double &kn_out, double &kt_out) const {
    if (law == Law::Contact) {
      kn_out = kn;
      kt_out = kt;
      return;
    }
    kn_out = (law == Law::Hertz ? 1.5 : 1.0) * k_secant;  // d(c x^1.5)/dx = 1.5 F / x
    // model: divided as the contact model divides (normal_model_rrlinear.h: ks = kn / kratio).
    kt_out = law == Law::Model ? kn_out / model_kratio[mesh][atom_type] : tangential_ratio * kn_out;
  }
};

}  // namespace LAMMPS_NS

#endif
