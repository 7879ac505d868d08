// The interface stiffness fix shell/couple sends with the forces (keyword interface_stiffness): per overlapping
// particle-plate contact, a normal stiffness kn and a tangential kt [N/m], which the nodal force assembly shares
// among the triangle's nodes. The structure adds them to its tangent, so that the staggered exchange stays stable
// when the contacts are much stiffer than the plate (doc/fix_shell_couple.md, Coupling scheme).
#ifndef DSPILE_INTERFACE_STIFFNESS_H
#define DSPILE_INTERFACE_STIFFNESS_H

namespace LAMMPS_NS {

struct InterfaceStiffness {
  // none: nothing sent; secant: kn = |F_n| / overlap (the tangent of linear contacts); hertz: 1.5 |F_n| / overlap
  // (the tangent of F ~ overlap^1.5); contact: fixed kn, kt per overlapping contact. secant and hertz: kt = ratio kn.
  enum class Law { None, Secant, Hertz, Contact };
  Law law = Law::None;
  double tangential_ratio = 0;  // secant / hertz: kt / kn
  double kn = 0, kt = 0;        // contact: [N/m]

  bool active() const { return law != Law::None; }

  // The contact's stiffnesses from its secant normal stiffness |F_n| / overlap (> 0: the contact overlaps).
  void of_contact(double k_secant, double &kn_out, double &kt_out) const {
    if (law == Law::Contact) {
      kn_out = kn;
      kt_out = kt;
      return;
    }
    kn_out = (law == Law::Hertz ? 1.5 : 1.0) * k_secant;  // d(c x^1.5)/dx = 1.5 F / x
    kt_out = tangential_ratio * kn_out;
  }
};

}  // namespace LAMMPS_NS

#endif
