// Material tables of the rrlinear contact model (PFC 6 "rolling-resistance linear"), read from
// `fix property/global` and checked once at init.
//
// Each creator has the signature of LIGGGHTS' MODEL_PARAMS creators, so the models register them with
// PropertyRegistry::registerProperty() and connect to them like every LIGGGHTS model. The registry names carry
// an "rrlinear_" prefix so they never collide with the names LIGGGHTS' own models register.
//
//   property/global name          PFC 6 name   allowed           unit  required
//   effectiveModulus              emod         > 0               Pa    yes
//   normalToShearStiffnessRatio   kratio       > 0               -     yes
//   coefficientFriction           fric         >= 0              -     yes
//   coefficientRollingFriction    rr_fric      >= 0              -     yes (rolling_friction rrlinear)
//   normalDampingRatio            dp_nratio    0 <= beta < 1     -     no (default 0)
//   shearDampingRatio             dp_sratio    0 <= beta < 1     -     no (default 0)
//
// All are peratomtypepair tables (one value per pair of atom types; wall types count as atom types).
#ifndef DSPILE_RRLINEAR_MATERIAL_H
#define DSPILE_RRLINEAR_MATERIAL_H

#include "property_registry.h"

namespace dspile {
namespace rrlinear {

// Registry names (what the models pass to registerProperty / connect).
extern const char *const kEffectiveModulus;
extern const char *const kStiffnessRatio;
extern const char *const kFriction;
extern const char *const kRollingFriction;
extern const char *const kNormalDampingRatio;
extern const char *const kShearDampingRatio;

MatrixProperty *createEffectiveModulus(PropertyRegistry &registry, const char *caller, bool sanity_checks);
MatrixProperty *createStiffnessRatio(PropertyRegistry &registry, const char *caller, bool sanity_checks);
MatrixProperty *createFriction(PropertyRegistry &registry, const char *caller, bool sanity_checks);
MatrixProperty *createRollingFriction(PropertyRegistry &registry, const char *caller, bool sanity_checks);
MatrixProperty *createNormalDampingRatio(PropertyRegistry &registry, const char *caller, bool sanity_checks);
MatrixProperty *createShearDampingRatio(PropertyRegistry &registry, const char *caller, bool sanity_checks);

}  // namespace rrlinear
}  // namespace dspile

#endif
