// A request to end the LIGGGHTS process cleanly in the middle of a run, thrown on every rank at the same step (fix
// checkpoint's signal handling, doc/fix_checkpoint.md). LIGGGHTS 3.8 cannot end a run early from a fix (Verlet's
// loop runs its N steps), and error->all would skip the destructors that close the dumps and shut down a coupling
// partner. lmp's main catches this, lets the LAMMPS object be destroyed (fixes, dumps, log closed in order),
// finalises MPI and exits with `exit_status`.
#ifndef DSPILE_RUN_STOP_REQUEST_H
#define DSPILE_RUN_STOP_REQUEST_H

#include <stdexcept>
#include <string>

namespace dspile {

struct RunStopRequest : std::runtime_error {
  RunStopRequest(const std::string &why, int status) : std::runtime_error(why), exit_status(status) {}
  int exit_status;  // the process's exit status: 128 + the signal's number, as a shell reports a signalled process
};

}  // namespace dspile

#endif
