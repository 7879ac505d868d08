// The interface stiffness checked against (and, for `interface_stiffness model`, taken from) the contact model of
// the coupled meshes, once per run at init.
//
// The contact model of a mesh is the one of the `fix wall/gran` that lists it (LIGGGHTS' public
// FixWallGran::mesh_list and contact_match). Only rrlinear holds a kt/kn of its own (kt = kn / kratio, kratio =
// property/global normalToShearStiffnessRatio, doc/rrlinear.md); its table is read through LIGGGHTS' property
// registry with the model's own creator, so the fix sees exactly the numbers the contacts use. rrlinear is
// linear: its tangent stiffness is the secant |F_n| / overlap, so no Hertz factor applies.
//   model          the mesh's wall must be rrlinear; fills InterfaceStiffness::model_kratio
//   secant RATIO   with an rrlinear wall, RATIO must be 1 / kratio for every type pair with the mesh's type
//   hertz RATIO    refused with an rrlinear wall (linear contacts)
//   contact, none  not checked
#ifndef DSPILE_INTERFACE_STIFFNESS_MODEL_H
#define DSPILE_INTERFACE_STIFFNESS_MODEL_H

#include <string>
#include <vector>

#include "interface_stiffness.h"

namespace LAMMPS_NS {

class LAMMPS;
class ShellMeshContactTap;

// taps[p] records the contacts of coupled mesh p, whose fix ID is ids[p]. Returns "" or why the keyword is
// refused (collective: every rank reaches the same answer). A missing normalToShearStiffnessRatio stops the run
// in the registry's reader, with the caller named.
std::string bind_interface_stiffness(LAMMPS *lmp, const std::vector<ShellMeshContactTap *> &taps,
                                     const std::vector<std::string> &ids, InterfaceStiffness &stiffness);

}  // namespace LAMMPS_NS

#endif
