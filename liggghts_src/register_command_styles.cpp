// Run-time registration of dspile's input-script commands into one LAMMPS instance's command table
// (Input::command_map, private in libliggghts 3.8: see private_access.h).
//
// To add a command: put it in commands/<name>.{h,cpp} (a class with a constructor (LAMMPS *) and
// command(int narg, char **arg), as LIGGGHTS' own commands) and add one line below.
#include <map>
#include <string>

#include "check_variables.h"
#include "input.h"
#include "lammps.h"
#include "private_access.h"
#include "register_styles.h"

namespace {
typedef void (*CommandCreator)(LAMMPS_NS::LAMMPS *, int, char **);
typedef std::map<std::string, CommandCreator> CommandMap;

template <typename T>
void run_command(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  T cmd(lmp);
  cmd.command(narg, arg);
}
}  // namespace

namespace dspile {

DSPILE_PRIVATE_MEMBER(InputCommandMap, LAMMPS_NS::Input, CommandMap *, command_map)

void register_command_styles(LAMMPS_NS::LAMMPS *lmp) {
  CommandMap &commands = *(lmp->input->*get(InputCommandMap{}));
  commands["check_variables"] = &run_command<LAMMPS_NS::CheckVariables>;
}

}  // namespace dspile
