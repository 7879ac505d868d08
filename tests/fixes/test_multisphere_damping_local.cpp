// fix multisphere/damping/local against closed forms for one clump of two spheres:
// - under gravity alone, the clump's acceleration is (1 - alpha) g while it falls and (1 + alpha) g while it
//   rises (PFC clump local damping, Cundall 1987), whatever its mass and inertia (LIGGGHTS computes those by
//   Monte Carlo);
// - under a constant torque, its angular momentum grows at (1 - alpha) times the torque;
// - resting on a plane, the two contacts carry its weight (statics); fix damping/local on the spheres does not
//   let it settle, which is why it refuses clumps (tests/fixes/bad_input.table).
// On 2 ranks the clump straddles the processor boundary (its spheres at x = -/+0.0008 m).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <sstream>
#include <string>

#include "atom.h"
#include "fix_multisphere.h"
#include "modify.h"
#include "multisphere.h"
#include "lammps.h"
#include "lammps_session.h"
#include "test_fix_support.h"

using dspile_test::LammpsSession;

namespace {

const double kPi = 3.14159265358979323846;
const double kG = 9.81;          // m/s2
const double kR = 0.002;         // m, radius of both spheres
const double kHalfGap = 0.0008;  // m, each sphere's centre from the clump's centre (aspect ratio 1.4)
const double kEmod = 2.5e7;      // Pa, the paper's Table 1 effective modulus
const double kDt = 2.5e-6;       // s

// A value of atom `tag` on every rank (it lives on the owner only).
void gather(const LammpsSession &s, bool (LammpsSession::*get)(int, double *) const, int tag, double out[3]) {
  double mine[3] = {0, 0, 0};
  (s.*get)(tag, mine);
  MPI_Allreduce(mine, out, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

// One clump (two equal spheres along x) inserted with velocity (vx, 0, vz) at x = 4 mm, height z0, in a box split
// at x = 0 over 2 ranks; the rrlinear law of the paper, a frictionless plane at z = 0 if `plane`. (LIGGGHTS
// inserts a clump only inside one rank's subdomain: the tests give it the vx that carries it across x = 0 by
// their end. Nothing acts along x, so vx is not damped.)
std::string one_clump(double z0, double vx, double vz, bool plane) {
  std::ostringstream s;
  s.precision(17);
  s << "units si\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
       "communicate single vel yes\nprocessors * 1 1\n"
       "region box block -0.015 0.015 -0.006 0.006 -0.001 0.04 units box\ncreate_box 2 box\n"
       "neighbor 0.0005 bin\nneigh_modify delay 0\n"
    << "fix m_emod all property/global effectiveModulus peratomtypepair 2 " << kEmod << " " << kEmod << " "
    << kEmod << " " << kEmod << "\n"
    << "fix m_kratio all property/global normalToShearStiffnessRatio peratomtypepair 2 2 2 2 2\n"
       "fix m_fric all property/global coefficientFriction peratomtypepair 2 0.65 0 0 0\n"
       "fix m_rfric all property/global coefficientRollingFriction peratomtypepair 2 0.2 0 0 0\n"
       "pair_style gran model rrlinear tangential history rolling_friction rrlinear\npair_coeff * *\n"
    << "timestep " << kDt << "\n"
    << "fix grav all gravity " << kG << " vector 0 0 -1\n";
  if (plane)
    s << "fix plane all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
         "zplane 0.0\n";
  s << "fix tpl all particletemplate/multisphere 15485863 atom_type 1 density constant 2650 nspheres 2 "
       "ntry 1000000 spheres "
    << -kHalfGap << " 0 0 " << kR << " " << kHalfGap << " 0 0 " << kR << " type 1\n"
    << "fix dist all particledistribution/discrete 32452843 1 tpl 1.0\n"
    << "region ins block 0.0035 0.0045 -0.0005 0.0005 " << z0 << " " << z0 + 0.0005 << " units box\n"
    << "fix ins all insert/pack seed 49979687 distributiontemplate dist insert_every once overlapcheck yes "
       "all_in no vel constant "
    << vx << " 0 " << vz << " particles_in_region 1 region ins\n";
  return s.str();
}

// The clump's z velocity gained over `steps` steps, from the 11th step after its insertion on. (The first steps
// of an inserted clump are not a clean start: its first half kick has no force yet, and its first force meets
// V = 0, which sign(0) leaves undamped.) At a run boundary the set-up's force is damped with the full-step
// velocity, of the same sign here, so the interval's kicks are all damped.
double vz_gain(double alpha, double vz0, int steps) {
  LammpsSession s;
  s.commands(one_clump(0.015, -0.4, vz0, false));  // 4 mm in 0.01 s
  s.command("fix ms all multisphere/damping/local " + std::to_string(alpha));
  s.command("run 11");
  double v0[3], v1[3], v2[3];
  gather(s, &LammpsSession::velocity, 1, v0);
  s.command("run " + std::to_string(steps));
  gather(s, &LammpsSession::velocity, 1, v1);
  gather(s, &LammpsSession::velocity, 2, v2);
  EXPECT_NEAR(v1[2], v2[2], 1e-12) << "a translating clump's spheres move together";
  EXPECT_NE(v1[2], 0.0) << "test set-up: the clump must be in the box";
  double x1[3], x2[3];
  gather(s, &LammpsSession::position, 1, x1);
  gather(s, &LammpsSession::position, 2, x2);
  EXPECT_LT(x1[0] * x2[0], 0.0) << "test set-up: the clump must end across x = 0 (the ranks' boundary)";
  return v1[2] - v0[2];
}

// Angular momentum of the clump (space frame), from fix multisphere's body data on the rank that owns the body.
void angular_momentum(LammpsSession &s, const char *fix_id, double out[3]) {
  LAMMPS_NS::Modify *modify = s.lmp()->modify;
  auto *ms = static_cast<LAMMPS_NS::FixMultisphere *>(modify->fix[modify->find_fix(fix_id)]);
  double mine[3] = {0, 0, 0};
  if (ms->data().n_body() == 1)
    ms->data().angmom(mine, 0);
  MPI_Allreduce(mine, out, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

}  // namespace

TEST(FixMultisphereDampingLocal, GravityDampedFallingAndRising) {
  const double alpha = 0.3;
  const int steps = 4000;  // 0.01 s
  const double t = steps * kDt;
  EXPECT_NEAR(vz_gain(alpha, 0.0, steps), -(1 - alpha) * kG * t, 1e-12);  // falling: damped
  // thrown upward at 1 m/s: still rising after 0.01 s, decelerated by (1 + alpha) g
  EXPECT_NEAR(vz_gain(alpha, 1.0, steps), -(1 + alpha) * kG * t, 1e-12);
  // without damping it is fix multisphere's free fall
  EXPECT_NEAR(vz_gain(0.0, 0.0, steps), -kG * t, 1e-12);
}

// A torque about z on both spheres: the clump's angular momentum grows at (1 - alpha) times the torque. (Its
// angular velocity is not compared: LIGGGHTS' Monte Carlo inertia tilts the principal axes a little, so omega
// is not quite along z and depends on how far the clump has turned.)
TEST(FixMultisphereDampingLocal, ConstantTorqueDamped) {
  const double alpha = 0.4, T = 1.0e-7;  // N m about z on each sphere
  const int steps = 2000;
  const double alphas[2] = {alpha, 0.0};
  for (double a : alphas) {
    LammpsSession s;
    dspile_test::register_test_fixes(s.lmp());
    s.commands(one_clump(0.015, -0.4, 0.0, false));
    s.command("unfix grav");
    // defined before the clumps' fix: its set-up (the first half kick of a run) sums the torque added by then
    std::ostringstream spin;
    spin << "fix spin all test/addtorque 0 0 " << T;
    s.command(spin.str());
    s.command("fix ms all multisphere/damping/local " + std::to_string(a));
    s.command("run 11");
    double L0[3], L1[3];
    angular_momentum(s, "ms", L0);
    ASSERT_GT(L0[2], 0.0) << "test set-up: the torque must spin the clump";
    s.command("run " + std::to_string(steps));
    angular_momentum(s, "ms", L1);
    EXPECT_NEAR(L1[2] - L0[2], (1 - a) * 2 * T * steps * kDt, 1e-12 * T * steps * kDt) << "alpha " << a;
    EXPECT_NEAR(L1[0] - L0[0], 0.0, 1e-12 * T * steps * kDt);
    EXPECT_NEAR(L1[1] - L0[1], 0.0, 1e-12 * T * steps * kDt);
  }
}

TEST(FixMultisphereDampingLocal, ClumpRestingOnAPlaneCarriesItsWeight) {
  LammpsSession s;
  s.commands(one_clump(kR + 1e-5, -4e-3 / 3.0, 0.0, true));  // 4 mm in 3 s
  s.command("fix ms all multisphere/damping/local 0.7");
  s.command("run 1200000");
  double x1[3], x2[3], m[3] = {0, 0, 0};
  gather(s, &LammpsSession::position, 1, x1);
  gather(s, &LammpsSession::position, 2, x2);
  // the clump's mass (LIGGGHTS gives each sphere of a clump the clump's mass)
  LAMMPS_NS::Atom *atom = s.lmp()->atom;
  const int i = atom->map(1);
  double mine = (i >= 0 && i < atom->nlocal) ? atom->rmass[i] : 0.0;
  MPI_Allreduce(&mine, &m[0], 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_LT(x1[0] * x2[0], 0.0) << "test set-up: the clump must end across x = 0 (the ranks' boundary)";
  const double kn = kPi * kR * kEmod;  // ball-facet deformability stiffness (doc/rrlinear.md)
  const double support = kn * (kR - x1[2]) + kn * (kR - x2[2]);
  EXPECT_NEAR(support / (m[0] * kG), 1.0, 1e-6);
}
