#include "rrlinear_material.h"

#include <cstdio>
#include <string>

#include "atom.h"
#include "error.h"
#include "fix_property_global.h"
#include "modify.h"

namespace dspile {
namespace rrlinear {

const char *const kEffectiveModulus = "rrlinear_effectiveModulus";
const char *const kStiffnessRatio = "rrlinear_normalToShearStiffnessRatio";
const char *const kFriction = "rrlinear_coefficientFriction";
const char *const kRollingFriction = "rrlinear_coefficientRollingFriction";
const char *const kNormalDampingRatio = "rrlinear_normalDampingRatio";
const char *const kShearDampingRatio = "rrlinear_shearDampingRatio";

namespace {

// Allowed interval of a table entry: lo < v (or lo <= v) and v < hi.
struct Range {
  double lo;
  bool lo_inclusive;
  double hi;  // exclusive; 0 means unbounded above
  const char *text;  // how the error message states it
};

// Message buffer for error->all(), which never returns (it ends the run with exit()); static, so the text stays
// valid whatever libliggghts does with the pointer during shut-down.
char error_message[512];

bool inside(double v, const Range &r) {
  const bool above = r.lo_inclusive ? v >= r.lo : v > r.lo;
  const bool below = r.hi == 0.0 || v < r.hi;
  return above && below;  // also false for NaN
}

// Reads the peratomtypepair table `name` from fix property/global. A missing table is an error naming it when
// `required`; otherwise every entry is `fallback`. Every entry is checked against `range`.
MatrixProperty *readTable(PropertyRegistry &registry, const char *name, const char *caller, bool required,
                          double fallback, const Range &range) {
  LAMMPS *lmp = registry.getLAMMPS();
  const int ntypes = registry.max_type();
  MatrixProperty *table = new MatrixProperty(ntypes + 1, ntypes + 1);

  FixPropertyGlobal *fix = static_cast<FixPropertyGlobal *>(
      lmp->modify->find_fix_property(name, "property/global", "peratomtypepair", ntypes, ntypes, caller, false));
  if (!fix && required) {
    snprintf(error_message, sizeof error_message,
             "%s requires 'fix ID all property/global %s peratomtypepair %d ...' (%s); it is missing", caller,
             name, lmp->atom->ntypes, range.text);
    lmp->error->all(FLERR, error_message);
  }
  for (int i = 1; i <= ntypes; i++) {
    for (int j = 1; j <= ntypes; j++) {
      const double v = fix ? fix->compute_array(i - 1, j - 1) : fallback;
      if (!inside(v, range)) {
        snprintf(error_message, sizeof error_message,
                 "%s: property/global %s = %g for atom type pair %d %d; allowed: %s", caller, name, v, i, j,
                 range.text);
        lmp->error->all(FLERR, error_message);
      }
      table->data[i][j] = v;
    }
  }
  return table;
}

}  // namespace

MatrixProperty *createEffectiveModulus(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "effectiveModulus", caller, true, 0.0, {0.0, false, 0.0, "> 0, in Pa (PFC emod)"});
}

MatrixProperty *createStiffnessRatio(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "normalToShearStiffnessRatio", caller, true, 0.0,
                   {0.0, false, 0.0, "kn/ks > 0 (PFC kratio)"});
}

MatrixProperty *createFriction(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "coefficientFriction", caller, true, 0.0, {0.0, true, 0.0, ">= 0 (PFC fric)"});
}

MatrixProperty *createRollingFriction(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "coefficientRollingFriction", caller, true, 0.0,
                   {0.0, true, 0.0, ">= 0 (PFC rr_fric; 0 switches rolling resistance off)"});
}

MatrixProperty *createNormalDampingRatio(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "normalDampingRatio", caller, false, 0.0,
                   {0.0, true, 1.0, "0 <= ratio < 1 of critical damping (PFC dp_nratio), default 0"});
}

MatrixProperty *createShearDampingRatio(PropertyRegistry &registry, const char *caller, bool) {
  return readTable(registry, "shearDampingRatio", caller, false, 0.0,
                   {0.0, true, 1.0, "0 <= ratio < 1 of critical damping (PFC dp_sratio), default 0"});
}

}  // namespace rrlinear
}  // namespace dspile
