/* ----------------------------------------------------------------------
   dspile - fix damping/local: PFC / Cundall (1987) local damping. See fix_damping_local.h and
   doc/fix_damping_local.md.

   Where in the time step (LIGGGHTS 3.8 Verlet::run):
     pre_initial_integrate                              <- first step of a run only: damps the setup forces
     initial_integrate  (v += dt/2 f/m, x += dt v)      -> v is the half-step velocity v(t+dt/2)
     pair->compute, reverse comm, post_force fixes      -> forces of t+dt complete (walls, gravity, addforce ...)
     pre_final_integrate                                <- this fix damps f(t+dt) with sign(v(t+dt/2))
     final_integrate    (v += dt/2 f/m)
   Because the force array is only cleared after the next initial_integrate, the damped force is used by both
   half kicks. Using the half-step velocity for the sign matches PFC's central-difference scheme, where the
   force of time t is damped with the velocity of t-dt/2.
   A post_force hook would depend on the order of the fix commands (wall/gran, gravity ... defined after this
   fix would add their forces after the damping); pre_final_integrate runs after every post_force of every fix,
   so it does not. Fixes that themselves work in pre_final_integrate are checked in init(), and so are clumps
   (fix multisphere), which fix multisphere/damping/local damps.
------------------------------------------------------------------------- */

#include "fix_damping_local.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// sign(x) with sign(0) = 0: a particle at rest in a component is not damped in it (PFC convention).
inline double sign_of(double x) { return (x > 0.0) - (x < 0.0); }

// Parses a floating-point argument completely; returns false on trailing garbage or no number.
bool parse_double(const char *s, double &out) {
  char *end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(out);
}

}  // namespace

FixDampingLocal::FixDampingLocal(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), alpha_(0.0), torque_flag_(true), setup_forces_pending_(false),
      force_local_{0.0, 0.0, 0.0}, force_all_{0.0, 0.0, 0.0}, force_reduced_(true) {
  // fix ID group damping/local alpha [torque yes|no]
  if (narg < 4)
    error->all(FLERR, "Illegal fix damping/local command: damping ratio alpha missing "
                      "(syntax: fix ID group damping/local alpha [torque yes|no], 0 <= alpha <= 1)");
  if (!parse_double(arg[3], alpha_)) {
    std::string msg = std::string("Illegal fix damping/local command: alpha '") + arg[3] +
                      "' is not a number (allowed 0 <= alpha <= 1)";
    error->all(FLERR, msg.c_str());
  }
  if (alpha_ < 0.0 || alpha_ > 1.0) {
    std::string msg = std::string("Illegal fix damping/local command: alpha = ") + arg[3] +
                      " out of range (allowed 0 <= alpha <= 1; alpha > 1 would reverse the force)";
    error->all(FLERR, msg.c_str());
  }

  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "torque") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Illegal fix damping/local command: keyword torque needs a value (yes or no)");
      if (strcmp(arg[iarg + 1], "yes") == 0) torque_flag_ = true;
      else if (strcmp(arg[iarg + 1], "no") == 0) torque_flag_ = false;
      else {
        std::string msg = std::string("Illegal fix damping/local command: keyword torque value '") +
                          arg[iarg + 1] + "' (allowed yes or no)";
        error->all(FLERR, msg.c_str());
      }
      iarg += 2;
    } else {
      std::string msg = std::string("Illegal fix damping/local command: unknown keyword '") + arg[iarg] +
                        "' (allowed: torque)";
      error->all(FLERR, msg.c_str());
    }
  }

  // f_ID[1..3]: the total damping force, an extensive global vector (summed over the atoms, as fix addforce's)
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;

  if (torque_flag_ && (!atom->torque_flag || !atom->omega_flag))
    error->all(FLERR, "Fix damping/local with torque yes needs per-atom omega and torque "
                      "(atom_style sphere/granular) or use 'torque no'");
}

int FixDampingLocal::setmask() {
  int mask = 0;
  mask |= PRE_INITIAL_INTEGRATE;
  mask |= PRE_FINAL_INTEGRATE;
  return mask;
}

void FixDampingLocal::init() {
  // The spheres of a clump are not free particles: their forces are not the clump's out-of-balance force (fix
  // multisphere adds gravity to the body), so damping them gives a clump that never settles (a clump resting on a
  // plane wanders 2-3 % about its weight). PFC damps the clump; so does fix multisphere/damping/local.
  for (int i = 0; i < modify->nfix; i++) {
    Fix *other = modify->fix[i];
    if (std::strncmp(other->style, "multisphere", std::strlen("multisphere")) != 0) continue;
    if (igroup == 0 || other->igroup == 0 || other->igroup == igroup) {
      std::string msg = std::string("Fix damping/local: the atoms of group ") + group->names[igroup] +
                        " include the clumps of fix " + other->id + " (" + other->style +
                        "), whose spheres' forces are not the clumps' out-of-balance forces; damp the clumps "
                        "with fix multisphere/damping/local instead (doc/fix_multisphere_damping_local.md)";
      error->all(FLERR, msg.c_str());
    }
  }
  // Other fixes that change forces in pre_final_integrate and come after this one would not be damped.
  int me = -1;
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] == this) me = i;
  for (int i = me + 1; i < modify->nfix; i++) {
    if (modify->fmask[i] & PRE_FINAL_INTEGRATE) {
      std::string msg = std::string("Fix damping/local: fix ") + modify->fix[i]->id + " (" +
                        modify->fix[i]->style +
                        ") also acts in pre_final_integrate and is defined after damping/local; "
                        "its forces are not damped. Define fix damping/local after it.";
      error->warning(FLERR, msg.c_str());
    }
  }
  for (int i = 0; i < modify->nfix; i++) {
    if (i != me && strcmp(modify->fix[i]->style, "damping/local") == 0 &&
        (modify->fix[i]->groupbit & groupbit)) {
      std::string msg = std::string("Fix damping/local: fixes ") + id + " and " + modify->fix[i]->id +
                        " damp the same atoms twice";
      error->warning(FLERR, msg.c_str());
    }
  }
}

// Setup (start of every run) computes the forces of the first step; they must be damped too, or the first half
// kick of each run would be undamped. Modify::setup calls the fixes in input order, so in setup() the forces of
// post_force fixes defined after this one (wall/gran, gravity ...) may still be missing. Therefore setup() only
// notes that fresh forces exist and they are damped in pre_initial_integrate of the first step, when every
// fix's setup has run. At that point v is the full-step velocity v(t0), the only one available.
void FixDampingLocal::setup(int) { setup_forces_pending_ = true; }

void FixDampingLocal::pre_initial_integrate() {
  if (!setup_forces_pending_) return;  // later steps: the forces were already damped in pre_final_integrate
  setup_forces_pending_ = false;
  apply_damping();
}

void FixDampingLocal::pre_final_integrate() { apply_damping(); }

// The velocity whose sign decides is the fluctuation u = v - v_stream(x): in a deforming periodic cell whose
// velocities carry the affine field (fix servo/periodic, fix deform remap v: Domain::deform_vremap), the
// streaming velocity is v_stream,k = h_ratelo_k + h_rate_k (x_k - boxlo_k) / L_k, LIGGGHTS' own definition of
// the box's velocity field. Damping the full v would brake the cell's homogeneous deformation itself (YADE's
// NewtonIntegrator damps the fluctuation in a periodic cell for the same reason). Rotations carry no affine part.
void FixDampingLocal::apply_damping() {
  double **f = atom->f;
  double **v = atom->v;
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool streaming = domain->deform_vremap != 0;
  const int stream_bits = domain->deform_groupbit;
  double rate_per_length[3] = {0.0, 0.0, 0.0};
  if (streaming)
    for (int k = 0; k < 3; k++) rate_per_length[k] = domain->h_rate[k] / domain->prd[k];
  for (int k = 0; k < 3; k++) force_local_[k] = 0.0;
  force_reduced_ = false;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const bool fluctuation = streaming && (mask[i] & stream_bits);  // damp v less the streaming velocity
    for (int k = 0; k < 3; k++) {
      const double u = fluctuation
                           ? v[i][k] - domain->h_ratelo[k] - rate_per_length[k] * (x[i][k] - domain->boxlo[k])
                           : v[i][k];
      const double damping = -alpha_ * std::fabs(f[i][k]) * sign_of(u);
      f[i][k] += damping;
      force_local_[k] += damping;
    }
  }
  if (!torque_flag_) return;
  double **torque = atom->torque;
  double **omega = atom->omega;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) torque[i][k] -= alpha_ * std::fabs(torque[i][k]) * sign_of(omega[i][k]);
  }
}

// f_ID[n]: the damping force of the last application summed over the ranks (reduced once per application, on
// the first request, so thermo output and variables may ask for all three components at no extra cost)
double FixDampingLocal::compute_vector(int n) {
  if (!force_reduced_) {
    MPI_Allreduce(force_local_, force_all_, 3, MPI_DOUBLE, MPI_SUM, world);
    force_reduced_ = true;
  }
  return force_all_[n];
}
