// Run-time registration of the shell coupling fix (fix shell/couple, doc/fix_shell_couple.md) into Modify's fix table.
#include "fix_shell_couple.h"
#include "lammps.h"
#include "liggghts_internals.h"
#include "register_styles.h"

namespace {
template <typename T>
LAMMPS_NS::Fix *make_fix(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
}  // namespace

namespace dspile {

void register_coupling_styles(LAMMPS_NS::LAMMPS *lmp) {
  auto &fixes = internals::fix_styles(*lmp->modify);
  fixes["shell/couple"] = &make_fix<LAMMPS_NS::FixShellCouple>;
}

}  // namespace dspile
