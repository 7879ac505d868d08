// Run-time registration of dspile's fixes and computes into one LAMMPS instance's style tables.
//
// To add a fix: put it in fixes/fix_<name>.{h,cpp} and add one line to the table below.
#include "lammps.h"
#include "liggghts_internals.h"
#include "register_styles.h"
#include "compute_measure_sphere.h"
#include "fix_checkpoint.h"
#include "fix_damping_local.h"
#include "fix_mesh_servo_state.h"
#include "fix_multisphere_damping_local.h"
#include "fix_servo_periodic.h"

namespace {
template <typename T>
LAMMPS_NS::Fix *make_fix(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
// libliggghts 3.8 calls a compute creator as (lmp, iarg = 0, narg, arg) (liggghts_internals.h); LIGGGHTS compute
// constructors take (lmp, int &iarg, narg, arg) and advance iarg past "ID group style".
template <typename T>
LAMMPS_NS::Compute *make_compute(LAMMPS_NS::LAMMPS *lmp, int iarg, int narg, char **arg) {
  return new T(lmp, iarg, narg, arg);
}
}  // namespace

namespace dspile {

void register_fix_and_compute_styles(LAMMPS_NS::LAMMPS *lmp) {
  auto &fixes = internals::fix_styles(*lmp->modify);
  auto &computes = internals::compute_styles(*lmp->modify);
  fixes["checkpoint"] = &make_fix<LAMMPS_NS::FixCheckpoint>;
  fixes["damping/local"] = &make_fix<LAMMPS_NS::FixDampingLocal>;
  fixes["mesh/servo/state"] = &make_fix<LAMMPS_NS::FixMeshServoState>;
  fixes["multisphere/damping/local"] = &make_fix<LAMMPS_NS::FixMultisphereDampingLocal>;
  fixes["servo/periodic"] = &make_fix<LAMMPS_NS::FixServoPeriodic>;
  computes["measure/sphere"] = &make_compute<LAMMPS_NS::ComputeMeasureSphere>;
}

}  // namespace dspile
