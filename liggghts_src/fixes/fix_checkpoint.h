/* ----------------------------------------------------------------------
   dspile - fix checkpoint

   Writes LIGGGHTS restart files during a run, every N steps and, with `seconds T`, at the first poll step after
   T seconds of wall-clock time since the last one (and with `first yes` at the run's start), so that
   a killed run can be resumed
   (read_restart): PREFIX_<step>.restart, written as PREFIX_<step>.restart.tmp and renamed when complete, so
   that a file with the final name is always whole; the `keep` newest are kept, older ones are deleted.
   Unlike `write_restart` between two runs, it does not end the run: LIGGGHTS' run set-up (new neighbour lists,
   and a first step that adds the mesh walls' forces twice) would perturb the run at every checkpoint.
   With `signals yes` (the default) a SIGTERM, SIGINT, SIGUSR1 or SIGXCPU (a batch system's time limit, Ctrl-C)
   does not kill the run: at the next poll step every rank agrees, a checkpoint of that step is written, and the
   process ends cleanly (dspile::RunStopRequest: dumps, logs and a coupling partner closed) with status 128 + the
   signal's number. With `fresh yes` the checkpoints of this prefix already on disk (an earlier run's) are deleted
   when the fix is made. Define it after every other fix: it writes at the end of the step, after the others'
   end_of_step. See doc/fix_checkpoint.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(checkpoint,FixCheckpoint)

#else

#ifndef LMP_FIX_CHECKPOINT_H
#define LMP_FIX_CHECKPOINT_H

#include <string>
#include <utility>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixCheckpoint : public Fix {
 public:
  FixCheckpoint(class LAMMPS *, int, char **);
  ~FixCheckpoint();
  int setmask();
  void setup(int);
  void end_of_step();

 private:
  // PREFIX_<step>.restart for the current step (every rank takes part); returns its name
  std::string write_checkpoint();
  // signals yes or seconds T: end_of_step asks every rank at each poll step
  bool polls() const { return signals_ || seconds_ > 0; }
  // the signal any rank has caught since the run started (0: none) and whether seconds T have passed since the
  // last checkpoint on rank 0's clock, agreed by every rank
  struct PollResult {
    int signo;
    bool time_due;
  };
  PollResult poll_ranks() const;
  // writes this step's checkpoint (unless just written), says so and throws dspile::RunStopRequest on every rank
  void stop_for_signal(int signo, bool written_now);
  // the checkpoint files of this prefix on disk (PREFIX_<step>.restart; with_partial: also the .tmp of an
  // unfinished write), sorted by step
  std::vector<std::pair<long long, std::string>> checkpoint_files(bool with_partial) const;
  // the checkpoint files of this prefix on disk, by step, without the `keep` newest: deleted after a write
  void drop_old_checkpoints() const;

  std::string prefix_;  // files PREFIX_<step>.restart
  int keep_;            // checkpoints kept (>= 1)
  bool first_;          // also write one at the run's set-up (its first step), before the first multiple of N
  int period_;          // N: steps between two checkpoints
  bool signals_;        // catch the stop signals (coupling/stop_signals.h) and stop cleanly after a checkpoint
  int poll_;            // steps between two checks whether a rank caught a signal or T has passed (an MPI_Allreduce)
  double seconds_;      // T: wall-clock seconds between two checkpoints (0: by steps only)
  double last_time_;    // MPI_Wtime() of the last checkpoint (of the fix's creation before the first)
  std::string last_written_;  // the newest checkpoint this fix wrote
};

}  // namespace LAMMPS_NS

#endif
#endif
