// Run-time registration of dspile's input-script commands into one LAMMPS instance's command table
// (Input::command_map, private in libliggghts 3.8: see liggghts_internals.h).
//
// To add a command: put it in commands/<name>.{h,cpp} (a class with a constructor (LAMMPS *) and
// command(int narg, char **arg), as LIGGGHTS' own commands) and add one line below.
#include "check_variables.h"
#include "lammps.h"
#include "liggghts_internals.h"
#include "register_styles.h"

namespace {
template <typename T>
void run_command(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  T cmd(lmp);
  cmd.command(narg, arg);
}
}  // namespace

namespace dspile {

void register_command_styles(LAMMPS_NS::LAMMPS *lmp) {
  auto &commands = internals::command_styles(*lmp->input);
  commands["check_variables"] = &run_command<LAMMPS_NS::CheckVariables>;
}

}  // namespace dspile
