/* ----------------------------------------------------------------------
   dspile - fix mesh/servo/state

   Carries the velocity of LIGGGHTS' servo walls (fix mesh/surface/stress/servo) through a restart file, so that a
   run resumed from it (read_restart) continues as the uninterrupted run would.

   Why: a servo wall moves at the start of each step by the velocity its controller set at the end of the step
   before (the mesh's global property vcm, torquecm for a torque-controlled wall), and its contacts see that
   velocity through the mesh's node velocities (element property v). LIGGGHTS 3.8 writes vcm into the restart file,
   but the wall made again after read_restart starts from vcm = 0 and v = 0 (v is not in the restart file), so the
   walls of a resumed run stand still for one step and the contacts see resting walls: measured on in.hload's wall
   compression (800 particles, resumed at step 40000 while the walls close in at their speed limit), every wall one
   step (3.9e-7 m) behind the uninterrupted run, and 1.1 N of 24.4 N apart at the end of the loading.

   This fix writes, for every servo wall, its id and vcm / torquecm into the restart file, and after a read_restart
   (a fix of this style and ID defined again, after the walls) sets them back, with the node velocities of a
   force-controlled wall, in its init() before the first run: the state the walls' final_integrate left. A wall in
   the file that is not defined any more, or a servo wall the file does not know, stops the run with its id.
   See doc/fix_mesh_servo_state.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(mesh/servo/state,FixMeshServoState)

#else

#ifndef LMP_FIX_MESH_SERVO_STATE_H
#define LMP_FIX_MESH_SERVO_STATE_H

#include <array>
#include <string>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixMeshServoState : public Fix {
 public:
  FixMeshServoState(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void write_restart(FILE *);
  void restart(char *);

 private:
  // one servo wall's controller output: its linear and angular velocity (mesh properties vcm, torquecm)
  struct WallState {
    std::string id;
    std::array<double, 3> vcm, omegacm;
  };
  // the servo walls defined now (fixes of style mesh/surface/stress/servo), in the order of definition
  std::vector<class FixMeshSurface *> servo_walls() const;
  std::vector<WallState> restored_;  // read from the restart file, set back at the next init()
  bool pending_ = false;
};

}  // namespace LAMMPS_NS

#endif
#endif
