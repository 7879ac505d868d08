/* ----------------------------------------------------------------------
   dspile - fix servo/periodic

   Stress-controlled fully periodic cell (PFC periodic-space servo, as used for the triaxial test of the source
   paper, section 3): the three box lengths change at strain rates set by a servo on the contact stress,
       rate_k = G_k * (sigma_k - sigma_target_k),  |rate_k| <= maxrate,
   (compression positive). mode iso holds three target stresses; mode triax drives one axis at a constant strain
   rate and holds sigma3 on the other two.
   Kinematics (as PFC's periodic space and YADE's Cell::homoDeform): the particle velocities carry the affine
   field v_aff,k = rate_k (x_k - c_k) of the deforming cell (c: box centre), so contacts, images included, see
   the full relative motion, affine plus fluctuation; positions are never mapped. See doc/fix_servo_periodic.md.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(servo/periodic,FixServoPeriodic)

#else

#ifndef LMP_FIX_SERVO_PERIODIC_H
#define LMP_FIX_SERVO_PERIODIC_H

#include <cstdio>
#include <string>

#include "fix.h"

namespace LAMMPS_NS {

class FixServoPeriodic : public Fix {
 public:
  FixServoPeriodic(class LAMMPS *, int, char **);
  ~FixServoPeriodic();
  int setmask();
  void init();
  void setup(int);
  void post_integrate();
  void end_of_step();
  void write_restart(FILE *);
  void restart(char *);
  double compute_scalar();
  double compute_vector(int);

 private:
  enum Mode { MODE_NONE, MODE_ISO, MODE_TRIAX };
  enum Gain { GAIN_NONE, GAIN_AUTO, GAIN_VALUE };

  void parse(int narg, char **arg);
  // Contact stress (Pa, compression positive) from the compute pressure on the pair virial.
  void measure_stress();
  // New strain rates from the measured stress.
  void update_rates();
  // Sum over particle-particle contacts of the squared branch-vector components (m^2), for the auto gain.
  void contact_branch_sums(double sum_l2[3]);
  // Adds (new_rate - carried rate) (x - c) to the group's velocities: the affine field follows the rates.
  void set_affine_field(const double new_rate[3]);
  // Changes the box by one step at the current rates about its centre (the positions moved in the drift).
  void deform_box();
  // Convective term of the affine field: the drift moved each atom by v dt, so its affine velocity grows by
  // rate * v dt (YADE's second-order homothetic update); keeps v - rate (x - c) unchanged.
  void advect_affine_field();
  void publish_box_velocity();
  void update_porosity();

  Mode mode_;
  Gain gain_mode_;
  double target_[3];     // Pa, compression positive
  int axis_;             // triax: strain-controlled axis (0,1,2)
  double axial_rate_;    // triax: 1/s, dL/L/dt of the axis (negative shortens)
  double gain_alpha_;    // auto gain: fraction of the stress error corrected per servo interval (PFC 0.5)
  double gain_kn_;       // auto gain: mean normal contact stiffness, N/m
  double gain_value_;    // fixed gain, 1/(Pa s)
  double maxrate_;       // 1/s
  double rate_[3];       // current strain rates, 1/s (the box's and the velocities' affine field)
  double carried_[3];    // strain rates whose affine field the group's velocities carry now, 1/s
  double sigma_[3];      // last measured stress, Pa
  double length0_[3];    // box lengths when the fix was defined, m
  double volume0_;
  double porosity_;
  bigint stress_step_;   // step of the last stress measurement

  std::string id_press_;
  class Compute *pressure_;
};

}  // namespace LAMMPS_NS

#endif
#endif
