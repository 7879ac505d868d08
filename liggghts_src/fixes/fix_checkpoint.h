/* ----------------------------------------------------------------------
   dspile - fix checkpoint

   Writes LIGGGHTS restart files during a run, every N steps (and with `first yes` at the run's start), so that
   a killed run can be resumed
   (read_restart): PREFIX_<step>.restart, written as PREFIX_<step>.restart.tmp and renamed when complete, so
   that a file with the final name is always whole; the `keep` newest are kept, older ones are deleted.
   Unlike `write_restart` between two runs, it does not end the run: LIGGGHTS' run set-up (new neighbour lists,
   and a first step that adds the mesh walls' forces twice) would perturb the run at every checkpoint.
   Define it after every other fix: it writes at the end of the step, after the others' end_of_step.
   See doc/fix_checkpoint.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(checkpoint,FixCheckpoint)

#else

#ifndef LMP_FIX_CHECKPOINT_H
#define LMP_FIX_CHECKPOINT_H

#include <string>

#include "fix.h"

namespace LAMMPS_NS {

class FixCheckpoint : public Fix {
 public:
  FixCheckpoint(class LAMMPS *, int, char **);
  int setmask();
  void setup(int);
  void end_of_step();

 private:
  // PREFIX_<step>.restart for the current step (every rank takes part)
  void write_checkpoint();
  // the checkpoint files of this prefix on disk, by step, without the `keep` newest: deleted after a write
  void drop_old_checkpoints() const;

  std::string prefix_;  // files PREFIX_<step>.restart
  int keep_;            // checkpoints kept (>= 1)
  bool first_;          // also write one at the run's set-up (its first step), before the first multiple of N
};

}  // namespace LAMMPS_NS

#endif
#endif
