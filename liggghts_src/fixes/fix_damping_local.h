/* ----------------------------------------------------------------------
   dspile - fix damping/local

   Local (non-viscous) damping of the out-of-balance force and moment of every particle in the group, as in
   PFC (Itasca) and Cundall (1987): per component k,
       F_k <- F_k - alpha * |F_k| * sign(u_k),       M_k <- M_k - alpha * |M_k| * sign(omega_k),
   u = v minus the box's streaming velocity in a deforming periodic cell whose velocities carry the affine
   field (fix servo/periodic, fix deform remap v), u = v otherwise.
   Applied in pre_final_integrate, i.e. after every force contribution of the step (pair, post_force fixes such
   as wall/gran, gravity, addforce) has been summed. Global vector (as fix addforce has): the total damping
   force on the group's atoms at the last application, 3 components in force units (f_ID[1..3]), so that a
   force balance of a particle assembly can count it. See doc/fix_damping_local.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(damping/local,FixDampingLocal)

#else

#ifndef LMP_FIX_DAMPING_LOCAL_H
#define LMP_FIX_DAMPING_LOCAL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDampingLocal : public Fix {
 public:
  FixDampingLocal(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void pre_initial_integrate();
  void pre_final_integrate();
  double compute_vector(int);

  double damping_ratio() const { return alpha_; }
  bool damps_torque() const { return torque_flag_; }

 private:
  // Damps f (and torque) of the group's owned atoms against the sign of their fluctuation velocity.
  void apply_damping();

  double alpha_;      // damping ratio, dimensionless, 0 <= alpha <= 1 (PFC "damp" / paper Table 1: 0.5)
  bool torque_flag_;  // also damp the moments (default yes, as PFC)
  bool setup_forces_pending_;  // setup() computed new forces; damp them before the first kick of the run
  double force_local_[3];      // damping force summed over this rank's damped atoms, last application
  double force_all_[3];        // the same summed over the ranks, once asked for after that application
  bool force_reduced_;         // force_all_ is the sum of the current force_local_
};

}  // namespace LAMMPS_NS

#endif
#endif
