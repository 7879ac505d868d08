// Every place where dspile reads a member of libliggghts that LIGGGHTS does not make public, in one header.
//
// dspile is a run-time add-on to Debian's libliggghts 3.8.0 (built once, not rebuilt by us). Where LIGGGHTS 3.8
// offers no public way to do what the add-on needs, the accessors below reach the private or protected member
// through the explicit-instantiation rule of C++ ([temp.explicit]/12 in C++17: access checking does not apply to
// the names in an explicit instantiation); the one place that names the members is liggghts_internals.cpp. This is
// standard C++, not "#define private public", and it ties dspile to the class layout of that one version: the
// configure step checks the library's version and compiles liggghts_internals.cpp against the installed headers
// (cmake/CheckLiggghtsVersion.cmake), so another LIGGGHTS stops at configure time with a message, not at run time.
#ifndef DSPILE_LIGGGHTS_INTERNALS_H
#define DSPILE_LIGGGHTS_INTERNALS_H

#include <map>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class Fix;
class Compute;
class Modify;
class Input;
class FixMeshSurface;
class MeshModule;
class Variable;
}  // namespace LAMMPS_NS

namespace dspile {
namespace internals {

// The creator signatures of LIGGGHTS 3.8's style tables (Modify::FixCreator, Modify::ComputeCreator,
// Input::CommandCreator; private typedefs there, repeated here exactly).
typedef LAMMPS_NS::Fix *(*FixCreator)(LAMMPS_NS::LAMMPS *, int, char **);
// libliggghts 3.8 calls a compute creator as (lmp, iarg = 0, narg, arg) (seen in Modify::add_compute's machine code).
typedef LAMMPS_NS::Compute *(*ComputeCreator)(LAMMPS_NS::LAMMPS *, int, int, char **);
typedef void (*CommandCreator)(LAMMPS_NS::LAMMPS *, int, char **);

// Modify::fix_map and Modify::compute_map (private): LIGGGHTS fills them at compile time from style_fix.h /
// style_compute.h; lmp adds dspile's fixes and computes at run time (register_fix_styles.cpp,
// register_coupling_styles.cpp).
std::map<std::string, FixCreator> &fix_styles(LAMMPS_NS::Modify &modify);
std::map<std::string, ComputeCreator> &compute_styles(LAMMPS_NS::Modify &modify);

// Input::command_map (private): the same for input-script commands (register_command_styles.cpp).
std::map<std::string, CommandCreator> &command_styles(LAMMPS_NS::Input &input);

// Variable::nvar, names and style (private): the variables an input defined and their styles, which
// check_variables compares with its table (commands/check_variables.cpp; style 0 = index in LIGGGHTS 3.8).
int variable_count(LAMMPS_NS::Variable &variable);
char **variable_names(LAMMPS_NS::Variable &variable);
int *variable_styles(LAMMPS_NS::Variable &variable);

// FixMeshSurface::active_mesh_modules and mesh_module_order (private): a mesh fix's modules, called in that order
// for every particle-wall contact. LIGGGHTS 3.8 has no public way to add a module to an existing mesh fix;
// fix shell/couple inserts its contact tap at the front (fixes/shell_mesh_contact_tap.cpp).
std::map<std::string, LAMMPS_NS::MeshModule *> &mesh_modules(LAMMPS_NS::FixMeshSurface &fix);
std::vector<std::string> &mesh_module_order(LAMMPS_NS::FixMeshSurface &fix);

// SurfaceMesh<3,5>::recalcLocalSurfProperties and recalcGhostSurfProperties (protected) of the fix's triangle
// mesh: centres, edges, normals and areas of the owned and ghost elements after fix shell/couple moved their nodes
// (fixes/shell_mesh_deformer.cpp; the node arrays themselves come through MeshMover, LIGGGHTS' own friend class).
void recalc_surface_properties(LAMMPS_NS::FixMeshSurface &fix);

}  // namespace internals
}  // namespace dspile

#endif
