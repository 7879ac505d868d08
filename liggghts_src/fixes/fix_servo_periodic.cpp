/* ----------------------------------------------------------------------
   dspile - fix servo/periodic: see fix_servo_periodic.h and doc/fix_servo_periodic.md.

   Stress measure: a compute pressure (temperature thermo_temp, keyword pair) created by this fix, i.e. the
   contact virial sum_c (x_i - x_j) (x) f_ij of pair gran divided by the box volume; kinetic part excluded
   (PFC uses contact forces only). In a fully periodic box there are no walls to add; fix wall/gran would not
   contribute to this virial anyway. The virial is only tallied on steps for which the compute was scheduled
   (Compute::addstep), which this fix does for every servo step.

   Servo law (PFC-style, Itasca's periodic-space servo): rate_k = G_k (sigma_k - target_k), limited to maxrate.
   Auto gain: over one servo interval (N steps of dt) a strain increment de_k changes the stress by about
   de_k * kn * sum_c l_ck^2 / V (l_c: branch vector of contact c). Asking for the fraction alpha of the stress
   error to be removed per interval gives
       G_k = alpha * V / (kn * sum_c l_ck^2 * N * dt),
   the periodic-cell form of PFC's wall servo G = alpha A / (kn N_c dt). With no contacts G is unbounded and the
   rate is maxrate (free compaction).

   Kinematics (YADE's Cell::homoDeform, PFC's periodic space): the group's velocities carry the affine field
   v_aff,k = rate_k (x_k - c_k) about the box centre c, so every contact, across the periodic boundary too, sees
   the full relative motion (the shear spring integrates relative velocities: a field missing from v would give
   affine sliding without friction). Per step of LIGGGHTS' Verlet:
     initial_integrate (nve/sphere)  x += v dt: the drift carries the affine motion
     post_integrate (this fix)       box L_k <- L_k (1 + rate_k dt) about c; v_k += rate_k dt v_k (the drift moved
                                     the atom by v dt, so its affine velocity grows by rate * v dt: this keeps the
                                     fluctuation u = v - rate (x - c) unchanged and the atoms in step with the box
                                     to all orders of rate dt)
     forces, damping                 fix damping/local damps u, not v (Domain's streaming field h_rate, h_ratelo)
     end_of_step (this fix)          stress -> new rates; v_k += (rate_new - rate_old)_k (x_k - c_k)
   Domain's deform_vremap machinery (as fix deform remap v) adds the boundary velocity h_rate_k = rate_k L_k to
   ghost images and to atoms that cross a periodic boundary: there v jumps by the affine field's difference
   across one period. When the fix goes away (unfix) it takes its field out of the velocities again.
------------------------------------------------------------------------- */

#include "fix_servo_periodic.h"

#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const double kPi = 3.14159265358979323846;

bool parse_double(const char *s, double &out) {
  char *end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(out);
}

}  // namespace

FixServoPeriodic::FixServoPeriodic(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      mode_(MODE_NONE),
      gain_mode_(GAIN_NONE),
      axis_(-1),
      axial_rate_(0.0),
      gain_alpha_(0.0),
      gain_kn_(0.0),
      gain_value_(0.0),
      maxrate_(-1.0),
      volume0_(0.0),
      porosity_(0.0),
      stress_step_(-1),
      pressure_(nullptr) {
  for (int k = 0; k < 3; k++) {
    target_[k] = -1.0;
    rate_[k] = sigma_[k] = carried_[k] = 0.0;
  }
  nevery = 1;
  parse(narg, arg);

  if (!domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    error->all(FLERR, "Fix servo/periodic needs a box periodic in x, y and z (boundary p p p)");
  if (domain->triclinic) error->all(FLERR, "Fix servo/periodic supports orthogonal boxes only");

  box_change_size = 1;
  no_change_box = 1;
  restart_global = 1;  // the rates carried by the velocities, which a restart file keeps
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 11;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;

  for (int k = 0; k < 3; k++) length0_[k] = domain->prd[k];
  volume0_ = domain->xprd * domain->yprd * domain->zprd;

  // compute pressure on the pair (contact) virial only
  id_press_ = std::string(id) + "_press";
  std::vector<std::string> words = {id_press_, "all", "pressure", "thermo_temp", "pair"};
  std::vector<char *> cargs;
  for (auto &w : words) cargs.push_back(const_cast<char *>(w.c_str()));
  modify->add_compute(static_cast<int>(cargs.size()), cargs.data());
}

FixServoPeriodic::~FixServoPeriodic() {
  // unfix: the velocities give back the affine field, so what follows (another servo, a fixed box) starts from
  // the fluctuation alone. (At the end of LIGGGHTS the atoms may be gone already.)
  if (atom && atom->v) {
    const double zero[3] = {0.0, 0.0, 0.0};
    set_affine_field(zero);
  }
  if (modify->find_compute(id_press_.c_str()) >= 0) modify->delete_compute(id_press_.c_str());
  if (domain->deform_vremap && domain->deform_groupbit == groupbit) {
    domain->deform_flag = domain->deform_vremap = 0;
    for (int k = 0; k < 3; k++) domain->h_rate[k] = domain->h_ratelo[k] = 0.0;
  }
}

void FixServoPeriodic::parse(int narg, char **arg) {
  auto fail = [&](const std::string &what) {
    std::string msg = "Illegal fix servo/periodic command: " + what;
    error->all(FLERR, msg.c_str());
  };
  auto number = [&](int i, const char *keyword, double &out) {
    if (i >= narg) fail(std::string("keyword ") + keyword + " is missing a value");
    if (!parse_double(arg[i], out)) fail(std::string("keyword ") + keyword + " value '" + arg[i] + "' is not a number");
  };
  bool rate_given = false;
  int iarg = 3;
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (strcmp(kw, "mode") == 0) {
      if (iarg + 1 >= narg) fail("keyword mode is missing a value (iso or triax)");
      if (strcmp(arg[iarg + 1], "iso") == 0) mode_ = MODE_ISO;
      else if (strcmp(arg[iarg + 1], "triax") == 0) mode_ = MODE_TRIAX;
      else fail(std::string("keyword mode value '") + arg[iarg + 1] + "' (allowed iso or triax)");
      iarg += 2;
    } else if (strcmp(kw, "target") == 0) {
      for (int k = 0; k < 3; k++) {
        number(iarg + 1 + k, "target", target_[k]);
        if (target_[k] <= 0.0) fail(std::string("keyword target value ") + arg[iarg + 1 + k] + " (stresses in Pa, compression positive, must be > 0)");
      }
      iarg += 4;
    } else if (strcmp(kw, "axis") == 0) {
      if (iarg + 1 >= narg) fail("keyword axis is missing a value (x, y or z)");
      if (strcmp(arg[iarg + 1], "x") == 0) axis_ = 0;
      else if (strcmp(arg[iarg + 1], "y") == 0) axis_ = 1;
      else if (strcmp(arg[iarg + 1], "z") == 0) axis_ = 2;
      else fail(std::string("keyword axis value '") + arg[iarg + 1] + "' (allowed x, y or z)");
      iarg += 2;
    } else if (strcmp(kw, "rate") == 0) {
      number(iarg + 1, "rate", axial_rate_);
      rate_given = true;
      iarg += 2;
    } else if (strcmp(kw, "sigma3") == 0) {
      double s3 = 0.0;
      number(iarg + 1, "sigma3", s3);
      if (s3 <= 0.0) fail(std::string("keyword sigma3 value ") + arg[iarg + 1] + " (confining stress in Pa must be > 0)");
      for (int k = 0; k < 3; k++) target_[k] = s3;
      iarg += 2;
    } else if (strcmp(kw, "maxrate") == 0) {
      number(iarg + 1, "maxrate", maxrate_);
      if (maxrate_ <= 0.0) fail(std::string("keyword maxrate value ") + arg[iarg + 1] + " (maximum strain rate in 1/s must be > 0)");
      iarg += 2;
    } else if (strcmp(kw, "gain") == 0) {
      if (iarg + 1 >= narg) fail("keyword gain is missing a value (auto alpha kn K, or value G)");
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        gain_mode_ = GAIN_AUTO;
        number(iarg + 2, "gain auto (alpha)", gain_alpha_);
        if (gain_alpha_ <= 0.0 || gain_alpha_ > 1.0)
          fail(std::string("keyword gain auto alpha = ") + arg[iarg + 2] + " (allowed 0 < alpha <= 1)");
        if (iarg + 3 >= narg || strcmp(arg[iarg + 3], "kn") != 0)
          fail("keyword gain auto needs 'kn K' after alpha (mean normal contact stiffness in N/m)");
        number(iarg + 4, "gain auto kn", gain_kn_);
        if (gain_kn_ <= 0.0) fail(std::string("keyword gain auto kn = ") + arg[iarg + 4] + " (stiffness in N/m must be > 0)");
        iarg += 5;
      } else if (strcmp(arg[iarg + 1], "value") == 0) {
        gain_mode_ = GAIN_VALUE;
        number(iarg + 2, "gain value", gain_value_);
        if (gain_value_ <= 0.0) fail(std::string("keyword gain value ") + arg[iarg + 2] + " (gain in 1/(Pa s) must be > 0)");
        iarg += 3;
      } else {
        fail(std::string("keyword gain value '") + arg[iarg + 1] + "' (allowed auto or value)");
      }
    } else if (strcmp(kw, "every") == 0) {
      double n = 0.0;
      number(iarg + 1, "every", n);
      if (n < 1.0 || n != std::floor(n)) fail(std::string("keyword every value ") + arg[iarg + 1] + " (must be an integer >= 1)");
      nevery = static_cast<int>(n);
      iarg += 2;
    } else if (strcmp(kw, "vremap") == 0) {
      fail("keyword vremap was removed: the velocities carry the cell's affine field and images always get the "
           "boundary velocity (doc/fix_servo_periodic.md, Kinematics)");
    } else {
      fail(std::string("unknown keyword '") + kw + "' (allowed mode target axis rate sigma3 maxrate gain every)");
    }
  }
  if (mode_ == MODE_NONE) fail("keyword mode is required (mode iso or mode triax)");
  if (mode_ == MODE_ISO && target_[0] <= 0.0) fail("mode iso needs keyword target sx sy sz (Pa)");
  if (mode_ == MODE_TRIAX) {
    if (axis_ < 0) fail("mode triax needs keyword axis (x, y or z)");
    if (!rate_given) fail("mode triax needs keyword rate (axial strain rate in 1/s, negative shortens)");
    if (target_[0] <= 0.0) fail("mode triax needs keyword sigma3 (confining stress in Pa)");
    if (maxrate_ > 0.0 && std::fabs(axial_rate_) > maxrate_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "keyword rate value %g: |rate| must not exceed maxrate %g (1/s)", axial_rate_,
                    maxrate_);
      fail(buf);
    }
  }
  if (maxrate_ <= 0.0) fail("keyword maxrate is required (maximum strain rate of the servo, 1/s)");
  if (gain_mode_ == GAIN_NONE) fail("keyword gain is required (gain auto alpha kn K, or gain value G)");
}

int FixServoPeriodic::setmask() {
  int mask = 0;
  mask |= POST_INTEGRATE;
  mask |= END_OF_STEP;
  return mask;
}

void FixServoPeriodic::init() {
  int ip = modify->find_compute(id_press_.c_str());
  if (ip < 0) error->all(FLERR, "Fix servo/periodic: its compute pressure was deleted");
  pressure_ = modify->compute[ip];
  if (force->pair == nullptr || force->pair_match("gran", 0) == nullptr)
    error->all(FLERR, "Fix servo/periodic needs pair_style gran (the contact virial gives the stress)");
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] != this && modify->fix[i]->box_change_size) {
      std::string msg = std::string("Fix servo/periodic: fix ") + modify->fix[i]->id + " (" + modify->fix[i]->style +
                        ") also changes the box size";
      error->all(FLERR, msg.c_str());
    }
  }
  // Velocities that carry the affine field need the image velocities (LIGGGHTS' comm of ghost velocities)
  if (!comm->ghost_velocity)
    error->all(FLERR, "Fix servo/periodic needs ghost velocities: add 'communicate single vel yes' (the contacts "
                      "with periodic images must see the images' affine velocity)");
  // Domain::init (run before Modify::init) clears these flags unless a fix of style "deform" exists, and the atom
  // style keeps a copy of them taken in Atom::init, also before us: set them, then let the atom style copy
  // them again (AtomVec::init only re-reads Domain's settings), or ghost images would get no box velocity.
  domain->deform_flag = 1;
  domain->deform_vremap = 1;
  domain->deform_groupbit = groupbit;
  atom->avec->init();
}

void FixServoPeriodic::setup(int) {
  // A full setup (Modify::init schedules every compute for this step) has the virial of this step; a
  // "run ... pre no" setup may not, then the rates of the last servo step are kept.
  double rate[3] = {rate_[0], rate_[1], rate_[2]};
  if (update->vflag_global == update->ntimestep) {
    measure_stress();
    update_rates();
    for (int k = 0; k < 3; k++) rate[k] = rate_[k];
  }
  set_affine_field(rate);
  publish_box_velocity();
  update_porosity();
  const bigint next = (update->ntimestep / nevery) * nevery + nevery;
  pressure_->addstep(next);
}

void FixServoPeriodic::post_integrate() {
  deform_box();
  advect_affine_field();
}

void FixServoPeriodic::end_of_step() {
  if (update->ntimestep % nevery == 0) {
    measure_stress();
    update_rates();
    set_affine_field(rate_);
    publish_box_velocity();
    pressure_->addstep(update->ntimestep + nevery);
  }
  update_porosity();
}

void FixServoPeriodic::measure_stress() {
  if (pressure_->invoked_vector != update->ntimestep) pressure_->compute_vector();
  for (int k = 0; k < 3; k++) sigma_[k] = pressure_->vector[k];  // P = W/V: compression positive
  stress_step_ = update->ntimestep;
}

void FixServoPeriodic::contact_branch_sums(double sum_l2[3]) {
  double local[3] = {0.0, 0.0, 0.0};
  NeighList *list = force->pair->list;
  double **x = atom->x;
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double radsum = radius[i] + radius[j];
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= radsum * radsum) continue;
      // newton off: a pair with a ghost partner is in the lists of both owners
      const double w = (j >= nlocal && !newton_pair) ? 0.5 : 1.0;
      for (int k = 0; k < 3; k++) local[k] += w * d[k] * d[k];
    }
  }
  MPI_Allreduce(local, sum_l2, 3, MPI_DOUBLE, MPI_SUM, world);
}

void FixServoPeriodic::update_rates() {
  double gain[3];
  if (gain_mode_ == GAIN_AUTO) {
    double sum_l2[3];
    contact_branch_sums(sum_l2);
    const double volume = domain->xprd * domain->yprd * domain->zprd;
    for (int k = 0; k < 3; k++) {
      const double stiffness = gain_kn_ * sum_l2[k] * nevery * update->dt;  // N m s
      gain[k] = stiffness > 0.0 ? gain_alpha_ * volume / stiffness : HUGE_VAL;
    }
  } else {
    for (int k = 0; k < 3; k++) gain[k] = gain_value_;
  }
  for (int k = 0; k < 3; k++) {
    if (mode_ == MODE_TRIAX && k == axis_) {
      rate_[k] = axial_rate_;
      continue;
    }
    const double error_k = sigma_[k] - target_[k];
    double r = std::isinf(gain[k]) ? (error_k > 0 ? maxrate_ : (error_k < 0 ? -maxrate_ : 0.0)) : gain[k] * error_k;
    if (r > maxrate_) r = maxrate_;
    if (r < -maxrate_) r = -maxrate_;
    rate_[k] = r;
  }
}

void FixServoPeriodic::set_affine_field(const double new_rate[3]) {
  double change[3], centre[3];
  bool any = false;
  for (int k = 0; k < 3; k++) {
    change[k] = new_rate[k] - carried_[k];
    centre[k] = 0.5 * (domain->boxlo[k] + domain->boxhi[k]);
    any = any || change[k] != 0.0;
    carried_[k] = new_rate[k];
  }
  if (!any) return;
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) v[i][k] += change[k] * (x[i][k] - centre[k]);
  }
}

void FixServoPeriodic::deform_box() {
  const double dt = update->dt;
  for (int k = 0; k < 3; k++) {
    const double centre = 0.5 * (domain->boxlo[k] + domain->boxhi[k]);
    const double half = 0.5 * domain->prd[k] * (1.0 + carried_[k] * dt);
    domain->boxlo[k] = centre - half;
    domain->boxhi[k] = centre + half;
  }
  domain->set_global_box();
  domain->set_local_box();
  publish_box_velocity();
}

void FixServoPeriodic::advect_affine_field() {
  const double dt = update->dt;
  double **v = atom->v;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) v[i][k] += carried_[k] * dt * v[i][k];
  }
}

// Domain's streaming field: image velocity shift h_rate_k = rate_k L_k (LIGGGHTS' comm and pbc add it) and the
// affine velocity at the low face h_ratelo_k = -h_rate_k / 2 (the cell deforms about its centre); fix
// damping/local reads both to damp only the fluctuation.
void FixServoPeriodic::publish_box_velocity() {
  for (int k = 0; k < 3; k++) {
    domain->h_rate[k] = carried_[k] * domain->prd[k];
    domain->h_ratelo[k] = -0.5 * domain->h_rate[k];
  }
}

// Restart: the rates whose affine field the stored velocities carry (a fix with the same ID takes them over).
void FixServoPeriodic::write_restart(FILE *fp) {
  if (comm->me != 0) return;
  const double list[3] = {carried_[0], carried_[1], carried_[2]};
  const int n = 3 * sizeof(double);
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 3, fp);
}

void FixServoPeriodic::restart(char *buf) {
  const double *list = reinterpret_cast<const double *>(buf);
  for (int k = 0; k < 3; k++) carried_[k] = rate_[k] = list[k];
}

void FixServoPeriodic::update_porosity() {
  double vlocal = 0.0, vsum = 0.0;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) vlocal += 4.0 / 3.0 * kPi * std::pow(atom->radius[i], 3);
  MPI_Allreduce(&vlocal, &vsum, 1, MPI_DOUBLE, MPI_SUM, world);
  porosity_ = 1.0 - vsum / (domain->xprd * domain->yprd * domain->zprd);
}

// Largest relative stress error of the servo-controlled axes at the last measurement.
double FixServoPeriodic::compute_scalar() {
  double e = 0.0;
  for (int k = 0; k < 3; k++) {
    if (mode_ == MODE_TRIAX && k == axis_) continue;
    e = std::fmax(e, std::fabs(sigma_[k] - target_[k]) / target_[k]);
  }
  return e;
}

// 1-3 sigma_xx yy zz (Pa, compression positive), 4-6 box strains (L - L0)/L0, 7-9 strain rates (1/s),
// 10 porosity of the box, 11 volumetric strain (V - V0)/V0.
double FixServoPeriodic::compute_vector(int n) {
  if (n < 3) return sigma_[n];
  if (n < 6) return (domain->prd[n - 3] - length0_[n - 3]) / length0_[n - 3];
  if (n < 9) return rate_[n - 6];
  if (n == 9) return porosity_;
  return (domain->xprd * domain->yprd * domain->zprd - volume0_) / volume0_;
}
