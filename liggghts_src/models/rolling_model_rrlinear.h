// Rolling resistance of the PFC 6 rolling-resistance linear model ("rrlinear"), for LIGGGHTS 3.8.
//
//   pair_style gran model rrlinear tangential history rolling_friction rrlinear
//
// Itasca, PFC 6.0 documentation, "Rolling Resistance Linear Model"; Iwashita & Oda (1998), J. Eng. Mech.
// 124(3) 285-292; Ai, Chen, Rotter & Ooi (2011), Powder Technol. 206, 269-282 (model type A, "elastic-plastic
// spring"); doc/reference.md section 2:
//   Rbar = R1 R2 / (R1 + R2)   (ball-facet: Rbar = R)
//   kr   = ks Rbar^2           (ks = sidata.kt from the normal model)
//   M   <- M - kr dtheta_b     (dtheta_b: bending part of the relative rotation increment (w1 - w2) dt,
//                               i.e. with its twisting component along the contact normal removed)
//   |M| <= rr_fric Rbar Fn     (Fn: linear normal force sidata.Fn; the direction of M is kept)
// +M acts on particle i, -M on particle j (walls: on the particle only). rr_fric = 0 gives M = 0.
//
// The moment is kept in contact-local terms: before each increment the stored vector is rotated with the
// contact, i.e. projected into the current tangent plane and rescaled to its previous magnitude (a rotation
// to first order in the normal's turn per step). LIGGGHTS' epsd2 keeps the same spring in global axes.
#ifdef ROLLING_MODEL
ROLLING_MODEL(ROLLING_RRLINEAR,rrlinear,20)
#else
#ifndef ROLLING_MODEL_RRLINEAR_H_
#define ROLLING_MODEL_RRLINEAR_H_
#include <cmath>

#include "atom.h"
#include "contact_models.h"
#include "error.h"
#include "force.h"
#include "rolling_model_base.h"
#include "rrlinear_material.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class RollingModel<ROLLING_RRLINEAR> : public RollingModelBase {
 public:
  RollingModel(class LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
      : RollingModelBase(lmp, hsetup, c), rr_fric_(NULL) {
    // Moment on particle i; newton flag "1": seen from particle j the value changes sign.
    history_offset_ = hsetup->add_history_value("rrlinear_momentx", "1");
    hsetup->add_history_value("rrlinear_momenty", "1");
    hsetup->add_history_value("rrlinear_momentz", "1");
  }

  void registerSettings(Settings &) {}
  inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry) {
    using namespace dspile::rrlinear;
    registry.registerProperty(kRollingFriction, &createRollingFriction);
    registry.connect(kRollingFriction, rr_fric_, "rolling_friction rrlinear");
    if (force->cg_active()) error->cg(FLERR, "rolling_friction rrlinear");
  }

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_ROLLING_MODEL;
    const double *const n = sidata.en;
    double *const hist = &sidata.contact_history[history_offset_];

    // Rotate the stored moment with the contact (keep it in the tangent plane, keep its magnitude). Squared
    // magnitudes and one square root (bench/contact_kernel.sh: square roots are a visible part of the cost).
    double M[3] = {hist[0], hist[1], hist[2]};
    const double old2 = M[0] * M[0] + M[1] * M[1] + M[2] * M[2];
    const double Mn = M[0] * n[0] + M[1] * n[1] + M[2] * n[2];
    for (int k = 0; k < 3; k++) M[k] -= Mn * n[k];
    const double proj2 = M[0] * M[0] + M[1] * M[1] + M[2] * M[2];
    if (proj2 > 0.0 && proj2 != old2) {
      const double s = std::sqrt(old2 / proj2);
      for (int k = 0; k < 3; k++) M[k] *= s;
    }

    // Relative rotation increment; a wall does not rotate. Only a step adds it: a run's set-up (LIGGGHTS'
    // shearupdate off) recomputes the forces of a step already taken, whose increment the history holds, as
    // LIGGGHTS' tangential history model does. Added there too, every run's first half kick got a second
    // increment, with the full-step spin (a run boundary or a resumed checkpoint moved the run on: measured,
    // doc/checkpoints.md).
    const bool update_history = sidata.computeflag && sidata.shearupdate;
    const double Rbar = sidata.is_wall ? sidata.radi : sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
    if (update_history) {
      const double *const wi = sidata.omega_i;
      double dtheta[3];
      const double dt = update->dt;
      for (int k = 0; k < 3; k++) dtheta[k] = (sidata.is_wall ? wi[k] : wi[k] - sidata.omega_j[k]) * dt;
      const double twist = dtheta[0] * n[0] + dtheta[1] * n[1] + dtheta[2] * n[2];
      for (int k = 0; k < 3; k++) dtheta[k] -= twist * n[k];  // bending only
      const double kr = sidata.kt * Rbar * Rbar;
      for (int k = 0; k < 3; k++) M[k] -= kr * dtheta[k];
    }

    // Plastic limit (Ai et al. 2011 type A): |M| <= rr_fric Rbar Fn, direction kept.
    const double M_max = rr_fric_[sidata.itype][sidata.jtype] * Rbar * std::fabs(sidata.Fn);
    const double M2 = M[0] * M[0] + M[1] * M[1] + M[2] * M[2];
    if (M2 > M_max * M_max) {
      const double s = M_max / std::sqrt(M2);  // M2 > 0 here
      for (int k = 0; k < 3; k++) M[k] *= s;
    }

    if (update_history)
      for (int k = 0; k < 3; k++) hist[k] = M[k];

    const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
    for (int k = 0; k < 3; k++) {
      i_forces.delta_torque[k] += scale * M[k];
      if (!sidata.is_wall) j_forces.delta_torque[k] -= M[k];
    }
  }

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
    if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_ROLLING_MODEL;
    if (!scdata.contact_history) return;
    double *const hist = &scdata.contact_history[history_offset_];
    hist[0] = hist[1] = hist[2] = 0.0;
  }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

 private:
  double **rr_fric_;  // PFC rr_fric
  int history_offset_;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS
#endif  // ROLLING_MODEL_RRLINEAR_H_
#endif
