/* ----------------------------------------------------------------------
   dspile - fix multisphere/damping/local

   LIGGGHTS' fix multisphere (rigid clumps of spheres) with PFC's local damping of every clump's out-of-balance
   force and moment: per component k, after the clump's force and moment are summed,
       F_k <- F_k - alpha * |F_k| * sign(V_k),       M_k <- M_k - alpha * |M_k| * sign(W_k),
   with V the clump's centre-of-mass velocity and W its angular velocity (PFC 6 clump local damping; Cundall
   1987). fix damping/local cannot do this: it damps the forces of the member spheres, which are not the clump's
   out-of-balance force (gravity, for one, is added to the body and not to its spheres), so a clump at rest on a
   plane settles 2-3 % off its weight. Everything else is fix multisphere's: the same keywords after
   [torque yes|no], the same integration. See doc/fix_multisphere_damping_local.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(multisphere/damping/local,FixMultisphereDampingLocal)

#else

#ifndef LMP_FIX_MULTISPHERE_DAMPING_LOCAL_H
#define LMP_FIX_MULTISPHERE_DAMPING_LOCAL_H

#include <vector>

#include "fix_multisphere.h"

namespace LAMMPS_NS {

class FixMultisphereDampingLocal : public FixMultisphere {
 public:
  FixMultisphereDampingLocal(class LAMMPS *, int, char **);

  // fix multisphere's set-up of a run, then this fix's check (every fix's init has run by then)
  void setup(int vflag) override;
  // fix multisphere's sum of the member spheres' forces, gravity and drag, then the damping of the sums
  void calc_force(bool setupflag) override;

  double damping_ratio() const { return alpha_; }

 private:
  // The command's own arguments (alpha, torque) taken out; fix multisphere gets "ID group style" and the rest.
  struct Arguments {
    double alpha = 0.0;
    bool torque = true;
    std::vector<char *> rest;
  };
  static Arguments parse(class LAMMPS *, int narg, char **arg);
  // The parsed arguments are a temporary of the delegating constructor's call, so they outlive the base's reading.
  FixMultisphereDampingLocal(class LAMMPS *, Arguments &&);

  double alpha_;      // damping ratio, dimensionless, 0 <= alpha <= 1 (PFC "damp" / paper Table 1: 0.5)
  bool torque_flag_;  // also damp the moments (default yes, as PFC)
};

}  // namespace LAMMPS_NS

#endif
#endif
