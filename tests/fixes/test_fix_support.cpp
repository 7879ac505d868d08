#include "test_fix_support.h"

#include <map>
#include <string>

#include "modify.h"
#include "liggghts_internals.h"


namespace dspile_test {
namespace {
LAMMPS_NS::Fix *make_addtorque(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new FixTestAddTorque(lmp, narg, arg);
}
}  // namespace

void register_test_fixes(LAMMPS_NS::LAMMPS *lmp) {
  dspile::internals::fix_styles(*lmp->modify)["test/addtorque"] = &make_addtorque;
}
}  // namespace dspile_test
