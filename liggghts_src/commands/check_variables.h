// check_variables: checks an input's variables against its table before anything runs (doc/check_variables.md).
//
//   check_variables TABLE [folder VAR] [unknown error|warn] [record FILE] [same_as FILE] [may_differ A,B,...]
//
// TABLE (inputs/checks/in.NAME.vars) lists every variable of the input with its type and what it allows; a value
// that is not allowed stops the run with "ERROR: in.NAME: variable X = VALUE; allowed: ...". With `folder VAR`,
// TABLE is relative to the folder ${VAR}, and a folder without the table is reported as a bad value of VAR.
// `unknown` (default error): what to do with an index variable (e.g. from -var) that the table does not list.
// `record FILE`: the table's variables and their values written to FILE (atomically) once they pass; `same_as FILE`:
// every variable of the table must have the value FILE records (a resumed run, inputs/include/hload_resume.in),
// except those listed by `may_differ`.
#ifndef DSPILE_CHECK_VARIABLES_H
#define DSPILE_CHECK_VARIABLES_H

#include "pointers.h"

namespace LAMMPS_NS {

class CheckVariables : protected Pointers {
 public:
  explicit CheckVariables(LAMMPS *lmp) : Pointers(lmp) {}
  void command(int narg, char **arg);
};

}  // namespace LAMMPS_NS

#endif
