// The one file that names libliggghts' non-public members (see liggghts_internals.h). configure compiles this file
// on its own against the installed headers (cmake/CheckLiggghtsVersion.cmake): a member that is missing or has
// another type in the installed LIGGGHTS stops the configure step.
#include "liggghts_internals.h"

#include "fix_mesh_surface.h"
#include "input.h"
#include "modify.h"
#include "tri_mesh.h"
#include "variable.h"

namespace dspile {
namespace internals {

namespace {

// An explicit instantiation may name a private member pointer; the friend function it defines hands it out.
template <typename Tag, typename Tag::type Member>
struct Rob {
  friend typename Tag::type get(Tag) { return Member; }
};

#define DSPILE_LIGGGHTS_MEMBER(TAG, CLASS, MEMBER_TYPE, MEMBER) \
  struct TAG {                                                  \
    typedef MEMBER_TYPE CLASS::*type;                           \
    friend type get(TAG);                                       \
  };                                                            \
  template struct Rob<TAG, &CLASS::MEMBER>;

typedef std::map<std::string, FixCreator> FixMap;
typedef std::map<std::string, ComputeCreator> ComputeMap;
typedef std::map<std::string, CommandCreator> CommandMap;
typedef std::map<std::string, LAMMPS_NS::MeshModule *> ModuleMap;

DSPILE_LIGGGHTS_MEMBER(FixMapTag, LAMMPS_NS::Modify, FixMap *, fix_map)
DSPILE_LIGGGHTS_MEMBER(ComputeMapTag, LAMMPS_NS::Modify, ComputeMap *, compute_map)
DSPILE_LIGGGHTS_MEMBER(CommandMapTag, LAMMPS_NS::Input, CommandMap *, command_map)
DSPILE_LIGGGHTS_MEMBER(VariableCountTag, LAMMPS_NS::Variable, int, nvar)
DSPILE_LIGGGHTS_MEMBER(VariableNamesTag, LAMMPS_NS::Variable, char **, names)
DSPILE_LIGGGHTS_MEMBER(VariableStylesTag, LAMMPS_NS::Variable, int *, style)
DSPILE_LIGGGHTS_MEMBER(ModulesTag, LAMMPS_NS::FixMeshSurface, ModuleMap, active_mesh_modules)
DSPILE_LIGGGHTS_MEMBER(ModuleOrderTag, LAMMPS_NS::FixMeshSurface, std::vector<std::string>, mesh_module_order)

// Member functions: the same rule, with a member-function pointer type.
struct RecalcLocalTag {
  typedef void (LAMMPS_NS::SurfaceMeshBase::*type)();
  friend type get(RecalcLocalTag);
};
template struct Rob<RecalcLocalTag, &LAMMPS_NS::SurfaceMeshBase::recalcLocalSurfProperties>;
struct RecalcGhostTag {
  typedef void (LAMMPS_NS::SurfaceMeshBase::*type)();
  friend type get(RecalcGhostTag);
};
template struct Rob<RecalcGhostTag, &LAMMPS_NS::SurfaceMeshBase::recalcGhostSurfProperties>;

}  // namespace

FixMap &fix_styles(LAMMPS_NS::Modify &modify) { return *(modify.*get(FixMapTag{})); }
ComputeMap &compute_styles(LAMMPS_NS::Modify &modify) { return *(modify.*get(ComputeMapTag{})); }
CommandMap &command_styles(LAMMPS_NS::Input &input) { return *(input.*get(CommandMapTag{})); }
int variable_count(LAMMPS_NS::Variable &variable) { return variable.*get(VariableCountTag{}); }
char **variable_names(LAMMPS_NS::Variable &variable) { return variable.*get(VariableNamesTag{}); }
int *variable_styles(LAMMPS_NS::Variable &variable) { return variable.*get(VariableStylesTag{}); }
ModuleMap &mesh_modules(LAMMPS_NS::FixMeshSurface &fix) { return fix.*get(ModulesTag{}); }
std::vector<std::string> &mesh_module_order(LAMMPS_NS::FixMeshSurface &fix) { return fix.*get(ModuleOrderTag{}); }

void recalc_surface_properties(LAMMPS_NS::FixMeshSurface &fix) {
  LAMMPS_NS::SurfaceMeshBase *surface = fix.triMesh();
  (surface->*get(RecalcLocalTag{}))();
  (surface->*get(RecalcGhostTag{}))();
}

}  // namespace internals
}  // namespace dspile
