// Normal part of the PFC 6 rolling-resistance linear contact model ("rrlinear"), for LIGGGHTS 3.8.
//
//   pair_style gran model rrlinear tangential history rolling_friction rrlinear
//
// Linear spring with stiffness from the deformability method of the PFC 6 linear model (Itasca, PFC 6.0
// documentation, "Linear Model" and "Rolling Resistance Linear Model"; doc/reference.md section 2):
//   kn = A Emod / L,  A = pi rbar^2
//   ball-ball:   rbar = min(R1, R2), L = R1 + R2
//   ball-facet:  rbar = R,           L = R        (so kn = pi R Emod)
//   ks = kn / kratio
// Fn_l = kn * overlap (no tension: the contact exists only while the surfaces overlap).
// Optional dashpots (PFC dp_nratio, dp_sratio): c = 2 beta sqrt(m_c k), m_c = m1 m2 / (m1 + m2) (walls: m).
//
// What this model hands to the others through SurfacesIntersectData:
//   sidata.Fn     = Fn_l, the linear (spring) part: PFC limits the shear force by fric * Fn_l and the rolling
//                   moment by rr_fric * Rbar * Fn_l; tangential history and rolling rrlinear read it there.
//   sidata.kt     = ks, the shear stiffness used by `tangential history` (Fs = -ks * accumulated shear
//                   displacement, rotated into the current tangent plane, capped at fric * Fn: incremental
//                   PFC shear law for a constant ks) and by `rolling_friction rrlinear` (kr = ks Rbar^2).
//   sidata.gammat = shear dashpot coefficient; `tangential history` applies it only while not sliding.
// The normal force applied is Fn_l + Fn_dashpot, limited to >= 0 (no tensile total force, as PFC dp_mode 1/3).
#ifdef NORMAL_MODEL
NORMAL_MODEL(RRLINEAR,rrlinear,20)
#else
#ifndef NORMAL_MODEL_RRLINEAR_H_
#define NORMAL_MODEL_RRLINEAR_H_
#include <algorithm>
#include <cmath>

#include "contact_models.h"
#include "error.h"
#include "force.h"
#include "neighbor_lists_kept.h"
#include "pair_gran.h"
#include "normal_model_base.h"
#include "rrlinear_material.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class NormalModel<RRLINEAR> : public NormalModelBase {
 public:
  NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
      : NormalModelBase(lmp, hsetup, c),
        of_pair_(dynamic_cast<LAMMPS_NS::PairGran *>(hsetup) != NULL),
        emod_(NULL),
        kratio_(NULL),
        friction_(NULL),
        beta_n_(NULL),
        beta_s_(NULL) {}

  void registerSettings(Settings &) {}
  inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry) {
    using namespace dspile::rrlinear;
    registry.registerProperty(kEffectiveModulus, &createEffectiveModulus);
    registry.registerProperty(kStiffnessRatio, &createStiffnessRatio);
    // coefficientFriction is used by `tangential history`; it is read (and checked >= 0) here too because
    // LIGGGHTS' own reader accepts negative values.
    registry.registerProperty(kFriction, &createFriction);
    registry.registerProperty(kNormalDampingRatio, &createNormalDampingRatio);
    registry.registerProperty(kShearDampingRatio, &createShearDampingRatio);
    registry.connect(kEffectiveModulus, emod_, "model rrlinear");
    registry.connect(kStiffnessRatio, kratio_, "model rrlinear");
    registry.connect(kFriction, friction_, "model rrlinear");
    registry.connect(kNormalDampingRatio, beta_n_, "model rrlinear");
    registry.connect(kShearDampingRatio, beta_s_, "model rrlinear");
    if (force->cg_active()) error->cg(FLERR, "model rrlinear");
    // once per init, before Neighbor::init (the pair's model; a wall's model is initialised later in the same
    // init and would undo a needed rebuild): neighbor_lists_kept.h
    if (of_pair_) dspile::keep_pair_lists_across_runs(lmp);
  }

  inline double stressStrainExponent() { return 1.; }

  // Normal stiffness of one contact (force/length), deformability method.
  static inline double normalStiffness(double emod, double radi, double radj, bool is_wall) {
    if (is_wall) return M_PI * radi * emod;  // rbar = R, L = R
    const double rbar = std::min(radi, radj);
    return M_PI * rbar * rbar * emod / (radi + radj);
  }

  inline void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
    const int itype = sidata.itype;
    const int jtype = sidata.jtype;

    // Emod is a pressure: convert to force/area for non-SI unit styles, as hooke/stiffness does for kn.
    const double emod = emod_[itype][jtype] / force->nktv2p;
    const double kn = normalStiffness(emod, sidata.radi, sidata.radj, sidata.is_wall);
    const double ks = kn / kratio_[itype][jtype];
    const double meff = sidata.meff;
    // Dashpots only where asked for (PFC's default dp_nratio = dp_sratio = 0): the square roots are a measurable part
    // of the per-contact cost (bench/contact_kernel.sh).
    const double bn = beta_n_[itype][jtype], bs = beta_s_[itype][jtype];
    const double cn = bn > 0.0 ? 2.0 * bn * std::sqrt(meff * kn) : 0.0;
    const double cs = bs > 0.0 ? 2.0 * bs * std::sqrt(meff * ks) : 0.0;

    const double Fn_linear = kn * sidata.deltan;
    // vn < 0 while the surfaces approach (en points from j to i, vn = (v_i - v_j) . en).
    const double Fn_total = std::max(0.0, Fn_linear - cn * sidata.vn);

    sidata.Fn = Fn_linear;
    sidata.kn = kn;
    sidata.kt = ks;
    sidata.gamman = cn;
    sidata.gammat = cs;

    const double F = sidata.is_wall ? Fn_total * sidata.area_ratio : Fn_total;
    for (int k = 0; k < 3; k++) {
      i_forces.delta_F[k] += F * sidata.en[k];
      if (!sidata.is_wall) j_forces.delta_F[k] -= F * sidata.en[k];
    }
  }

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
    if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_NORMAL_MODEL;
  }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

 protected:
  const bool of_pair_;  // the pair style's model (not a wall's)
  double **emod_;      // PFC emod, Pa
  double **kratio_;    // PFC kratio = kn / ks
  double **friction_;  // coefficientFriction, only checked here (tangential history uses it)
  double **beta_n_;    // PFC dp_nratio
  double **beta_s_;    // PFC dp_sratio
};

}  // namespace ContactModels
}  // namespace LIGGGHTS
#endif  // NORMAL_MODEL_RRLINEAR_H_
#endif
