// The signals after which a coupled run stops cleanly instead of dying: SIGTERM (batch systems at the time limit,
// scancel, kill, mpirun passing on its own SIGTERM), SIGINT (Ctrl-C), SIGUSR1 (the "warn me before the limit"
// signal of SLURM's --signal and of PBS, and one that mpirun forwards at once) and SIGXCPU (a CPU-time limit).
// The DEM side decides (fix checkpoint `signals yes` records them and stops after a checkpoint); the structure
// partner ignores them, since it must answer that checkpoint and the shutdown that follows.
#ifndef DSPILE_COUPLING_STOP_SIGNALS_H
#define DSPILE_COUPLING_STOP_SIGNALS_H

#include <array>

namespace dspile::coupling {

// the stop signals' numbers
const std::array<int, 4> &stop_signals();
// "SIGTERM", ... for messages ("a signal" for another number)
const char *stop_signal_name(int signo);
// the structure partner's side: every stop signal ignored (replaces PETSc's handler, which aborts the job) while
// it serves the DEM side, and their default actions back once the DEM side has shut it down: mpirun, ending a job
// whose DEM ranks exited with a non-zero status, sends SIGTERM to what is left and waits its
// odls_base_sigkill_timeout before SIGKILL, so an ignoring partner would keep the job alive that long
void ignore_stop_signals();
void default_stop_signals();

}  // namespace dspile::coupling

#endif
