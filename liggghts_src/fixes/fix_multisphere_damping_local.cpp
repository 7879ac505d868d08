/* ----------------------------------------------------------------------
   dspile - fix multisphere/damping/local: PFC's clump local damping on LIGGGHTS' fix multisphere. See
   fix_multisphere_damping_local.h and doc/fix_multisphere_damping_local.md.

   Where in the time step (LIGGGHTS 3.8, FixMultisphere):
     initial_integrate   V += dt/2 F/M, x_cm += dt V, the spheres placed  -> V is the half-step velocity V(t+dt/2)
     pair, walls, post_force fixes on the member spheres
     final_integrate -> calc_force: F = sum of the spheres' forces + M g + drag, M = sum of moments
                     -> here: F and M damped with sign(V(t+dt/2)), sign(W(t+dt/2))
                     V += dt/2 F/M, angular momentum += dt/2 M
   The same half-step convention as fix damping/local (PFC's central differences damp the force of t with the
   velocity of t-dt/2). fix multisphere also calls calc_force in the set-up of a run, where V is the full-step
   velocity, the only one there is.
------------------------------------------------------------------------- */

#include "fix_multisphere_damping_local.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "domain.h"
#include "error.h"
#include "multisphere.h"

using namespace LAMMPS_NS;

namespace {

// sign(x) with sign(0) = 0: a clump at rest in a component is not damped in it (PFC convention).
inline double sign_of(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

FixMultisphereDampingLocal::Arguments FixMultisphereDampingLocal::parse(LAMMPS *lmp, int narg, char **arg) {
  const char *syntax = " (syntax: fix ID group multisphere/damping/local alpha [torque yes|no] "
                       "[fix multisphere keywords], 0 <= alpha <= 1)";
  Arguments out;
  if (narg < 4)
    lmp->error->all(FLERR, (std::string("Illegal fix multisphere/damping/local command: damping ratio alpha "
                                        "missing") + syntax).c_str());
  char *end = nullptr;
  out.alpha = std::strtod(arg[3], &end);
  if (end == arg[3] || *end != '\0' || !std::isfinite(out.alpha))
    lmp->error->all(FLERR, (std::string("Illegal fix multisphere/damping/local command: alpha '") + arg[3] +
                            "' is not a number (allowed 0 <= alpha <= 1)").c_str());
  if (out.alpha < 0.0 || out.alpha > 1.0)
    lmp->error->all(FLERR, (std::string("Illegal fix multisphere/damping/local command: alpha = ") + arg[3] +
                            " out of range (allowed 0 <= alpha <= 1; alpha > 1 would reverse the force)").c_str());
  out.rest.assign(arg, arg + 3);
  int iarg = 4;
  if (iarg < narg && std::strcmp(arg[iarg], "torque") == 0) {
    if (iarg + 1 >= narg)
      lmp->error->all(FLERR, "Illegal fix multisphere/damping/local command: keyword torque needs a value "
                             "(yes or no)");
    if (std::strcmp(arg[iarg + 1], "yes") == 0) out.torque = true;
    else if (std::strcmp(arg[iarg + 1], "no") == 0) out.torque = false;
    else
      lmp->error->all(FLERR, (std::string("Illegal fix multisphere/damping/local command: keyword torque value '") +
                              arg[iarg + 1] + "' (allowed yes or no)").c_str());
    iarg += 2;
  }
  // fix multisphere stops reading at the first keyword it does not know when its style is not "multisphere"
  // itself, so an unknown keyword would be dropped silently: refuse it here.
  for (int k = iarg; k < narg; k++) {
    const char *known[] = {"allow_group_and_set", "allow_heatsource", "CAddRhoFluid"};
    bool ok = false;
    for (const char *name : known) ok = ok || std::strcmp(arg[k], name) == 0;
    if (!ok)
      lmp->error->all(FLERR, (std::string("Illegal fix multisphere/damping/local command: unknown keyword '") +
                              arg[k] + "' (allowed: torque, then fix multisphere's allow_group_and_set, "
                                       "allow_heatsource, CAddRhoFluid)").c_str());
    k += std::strcmp(arg[k], "CAddRhoFluid") == 0 ? 2 : 1;  // skip the keyword's values
  }
  out.rest.insert(out.rest.end(), arg + iarg, arg + narg);
  return out;
}

FixMultisphereDampingLocal::FixMultisphereDampingLocal(LAMMPS *lmp, int narg, char **arg)
    : FixMultisphereDampingLocal(lmp, parse(lmp, narg, arg)) {}

FixMultisphereDampingLocal::FixMultisphereDampingLocal(LAMMPS *lmp, Arguments &&args)
    : FixMultisphere(lmp, static_cast<int>(args.rest.size()), args.rest.data()), alpha_(args.alpha),
      torque_flag_(args.torque) {}

// The damping takes the sign of the clump's own velocity. In a deforming periodic cell whose velocities carry the
// affine field (fix servo/periodic, fix deform remap v) it would have to be the fluctuation, as fix damping/local
// does for spheres; that is not done, so such a cell is refused rather than braked.
void FixMultisphereDampingLocal::setup(int vflag) {
  FixMultisphere::setup(vflag);
  if (domain->deform_vremap)
    error->all(FLERR, "Fix multisphere/damping/local: the box deforms with the affine field in the velocities "
                      "(fix servo/periodic or fix deform remap v); damping clumps there is not supported (it "
                      "would brake the cell's deformation): use walls (inputs/in.triaxial_walls)");
}

void FixMultisphereDampingLocal::calc_force(bool setupflag) {
  FixMultisphere::calc_force(setupflag);
  Multisphere &bodies = data();
  auto &force = *bodies.prop().getElementProperty<VectorContainer<double, 3>>("fcm");
  auto &torque = *bodies.prop().getElementProperty<VectorContainer<double, 3>>("torque");
  auto &velocity = *bodies.prop().getElementProperty<VectorContainer<double, 3>>("vcm");
  auto &omega = *bodies.prop().getElementProperty<VectorContainer<double, 3>>("omega");
  double **f = force.begin();
  double **t = torque.begin();
  double **v = velocity.begin();
  double **w = omega.begin();
  const int nbody = bodies.n_body();
  for (int b = 0; b < nbody; b++)
    for (int k = 0; k < 3; k++) {
      f[b][k] -= alpha_ * std::fabs(f[b][k]) * sign_of(v[b][k]);
      if (torque_flag_) t[b][k] -= alpha_ * std::fabs(t[b][k]) * sign_of(w[b][k]);
    }
}
