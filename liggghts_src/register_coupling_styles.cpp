// Run-time registration of the shell coupling fix (fix shell/couple, doc/fix_shell_couple.md) into Modify's fix table.
#include <map>
#include <string>

#include "fix_shell_couple.h"
#include "lammps.h"
#include "modify.h"
#include "private_access.h"
#include "register_styles.h"

namespace {
typedef LAMMPS_NS::Fix *(*FixCreator)(LAMMPS_NS::LAMMPS *, int, char **);
typedef std::map<std::string, FixCreator> FixMap;

template <typename T>
LAMMPS_NS::Fix *make_fix(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
}  // namespace

namespace dspile {

DSPILE_PRIVATE_MEMBER(CouplingFixMap, LAMMPS_NS::Modify, FixMap *, fix_map)

void register_coupling_styles(LAMMPS_NS::LAMMPS *lmp) {
  FixMap &fixes = *(lmp->modify->*get(CouplingFixMap{}));
  fixes["shell/couple"] = &make_fix<LAMMPS_NS::FixShellCouple>;
}

}  // namespace dspile
