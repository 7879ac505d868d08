// fix damping/local against the closed-form motion of one sphere under a constant force / torque.
// With PFC local damping the acceleration is (1 - alpha) F/m while the particle moves with the force and
// (1 + alpha) F/m while it moves against it (Cundall 1987; PFC manual, "local damping"); likewise for moments.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "atom.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"
#include "lammps_session.h"
#include "test_fix_support.h"

using dspile_test::LammpsSession;

namespace {

const double kPi = 3.14159265358979323846;
const double kRadius = 0.005;      // m
const double kDensity = 2650.0;    // kg/m3
const double kDt = 1e-5;           // s
const int kSteps = 1000;
const double kMass = kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
const double kInertia = 0.4 * kMass * kRadius * kRadius;  // solid sphere

// One sphere at the origin in a large non-periodic box, no pair forces. (The 3.8 set command has no omega
// keyword; set_omega() writes it directly.)
std::string one_particle(double vx, double vy, double vz) {
  std::ostringstream s;
  s.precision(17);
  s << "units si\natom_style sphere\natom_modify map array sort 0 0.0\nboundary f f f\n"
       "communicate single vel yes\n"
       "region box block -1 1 -1 1 -1 1 units box\ncreate_box 1 box\n"
       "create_atoms 1 single 0 0 0 units box\n"
    << "set atom 1 diameter " << 2 * kRadius << " density " << kDensity << "\n"
    << "velocity all set " << vx << " " << vy << " " << vz << " units box\n"
    << "timestep " << kDt << "\nneighbor 0.001 bin\n";
  return s.str();
}

void set_omega(LammpsSession &s, double wx, double wy, double wz) {
  int i = s.lmp()->atom->map(1);
  ASSERT_GE(i, 0);
  s.lmp()->atom->omega[i][0] = wx;
  s.lmp()->atom->omega[i][1] = wy;
  s.lmp()->atom->omega[i][2] = wz;
}

struct Result {
  double v[3], w[3];
};

// The fix's global vector f_ID[1..3]: the total damping force of its last application.
double damping_force(LammpsSession &s, const char *fix_id, int component) {
  LAMMPS_NS::Modify *modify = s.lmp()->modify;
  const int ifix = modify->find_fix(fix_id);
  EXPECT_GE(ifix, 0) << "no fix " << fix_id;
  return ifix < 0 ? 0.0 : modify->fix[ifix]->compute_vector(component);
}

Result run(LammpsSession &s, int steps) {
  s.command("run " + std::to_string(steps));
  Result r;
  EXPECT_TRUE(s.velocity(1, r.v));
  EXPECT_TRUE(s.omega(1, r.w));
  return r;
}

}  // namespace

// Force along +x and +y; the particle moves along +x (with the force) and -y (against it), z: no force.
TEST(FixDampingLocal, ConstantForceWithAndAgainstMotion) {
  const double alpha = 0.5, F = 2.0e-3;  // N
  const double v0 = 0.5;                 // m/s, large enough that vy stays negative
  LammpsSession s;
  s.commands(one_particle(v0, -v0, 0.1));
  s.commands("fix damp all damping/local 0.5\n"  // defined before the force: must still see it
             "fix nve all nve/sphere\n"
             "fix push all addforce 2.0e-3 2.0e-3 0.0\n");
  Result r = run(s, kSteps);
  const double t = kSteps * kDt;
  const double a = F / kMass;
  EXPECT_NEAR(r.v[0], v0 + (1 - alpha) * a * t, 1e-12 * (v0 + a * t));
  EXPECT_NEAR(r.v[1], -v0 + (1 + alpha) * a * t, 1e-12 * (v0 + a * t));
  EXPECT_NEAR(r.v[2], 0.1, 1e-14);
  ASSERT_LT(r.v[1], 0.0) << "test set-up: vy must not change sign";
  // the damping force the fix reports: -alpha F with the motion (x), +alpha F against it (y), none in z
  EXPECT_NEAR(damping_force(s, "damp", 0), -alpha * F, 1e-15);
  EXPECT_NEAR(damping_force(s, "damp", 1), alpha * F, 1e-15);
  EXPECT_EQ(damping_force(s, "damp", 2), 0.0);
}

// Gravity (fix gravity, its own post_force fix) is damped like any other force.
TEST(FixDampingLocal, GravityDampedFallingAndRising) {
  const double alpha = 0.3, g = 9.81;
  LammpsSession s;
  s.commands(one_particle(0, 0, 1.0));  // thrown upward: moving against gravity
  s.commands("fix nve all nve/sphere\nfix damp all damping/local 0.3\n"
             "fix grav all gravity 9.81 vector 0 0 -1\n");
  Result r = run(s, kSteps);  // t = 0.01 s: vz = 1 - 1.3*9.81*0.01 > 0 still
  const double t = kSteps * kDt;
  EXPECT_NEAR(r.v[2], 1.0 - (1 + alpha) * g * t, 1e-12);
  ASSERT_GT(r.v[2], 0.0);

  LammpsSession d;
  d.commands(one_particle(0, 0, -1.0));  // thrown downward: moving with gravity
  d.commands("fix nve all nve/sphere\nfix damp all damping/local 0.3\n"
             "fix grav all gravity 9.81 vector 0 0 -1\n");
  r = run(d, kSteps);
  EXPECT_NEAR(r.v[2], -1.0 - (1 - alpha) * g * t, 1e-12);
}

TEST(FixDampingLocal, ConstantTorqueWithAndAgainstRotation) {
  const double alpha = 0.5, T = 1.0e-6;  // N m
  const double w0 = 50.0;               // rad/s
  LammpsSession s;
  dspile_test::register_test_fixes(s.lmp());
  s.commands(one_particle(0, 0, 0));
  set_omega(s, w0, -w0, 0);
  s.commands("fix nve all nve/sphere\nfix spin all test/addtorque 1.0e-6 1.0e-6 1.0e-6\n"
             "fix damp all damping/local 0.5\n");
  Result r = run(s, kSteps);
  const double t = kSteps * kDt, b = T / kInertia;
  ASSERT_LT(-w0 + (1 + alpha) * b * t, 0.0) << "test set-up: omega_y must not change sign";
  EXPECT_NEAR(r.w[0], w0 + (1 - alpha) * b * t, 1e-12 * (w0 + b * t));
  EXPECT_NEAR(r.w[1], -w0 + (1 + alpha) * b * t, 1e-12 * (w0 + b * t));
  // omega_z starts at 0: sign(0) = 0 leaves the first half kick undamped, then it rotates with the torque.
  EXPECT_NEAR(r.w[2], 0.5 * b * kDt + (1 - alpha) * b * (t - 0.5 * kDt), 1e-12 * b * t);
}

TEST(FixDampingLocal, TorqueNoLeavesMomentsAlone) {
  const double alpha = 0.5, F = 2.0e-3, T = 1.0e-6, w0 = 50.0, v0 = 0.5;
  LammpsSession s;
  dspile_test::register_test_fixes(s.lmp());
  s.commands(one_particle(v0, 0, 0));
  set_omega(s, w0, 0, 0);
  s.commands("fix nve all nve/sphere\nfix spin all test/addtorque 1.0e-6 0 0\n"
             "fix push all addforce 2.0e-3 0 0\nfix damp all damping/local 0.5 torque no\n");
  Result r = run(s, kSteps);
  const double t = kSteps * kDt;
  EXPECT_NEAR(r.w[0], w0 + T / kInertia * t, 1e-12 * w0);
  EXPECT_NEAR(r.v[0], v0 + (1 - alpha) * F / kMass * t, 1e-12 * v0);
}

// A particle outside the fix group is not damped; alpha = 0 is plain Newton.
TEST(FixDampingLocal, GroupAndZeroAlpha) {
  const double F = 2.0e-3, v0 = 0.5;
  LammpsSession s;
  s.commands(one_particle(v0, 0, 0));
  s.commands("create_atoms 1 single 0.5 0 0 units box\nset atom 2 diameter 0.01 density 2650\n"
             "velocity all set 0.5 0 0 units box\ngroup one id 1\n"
             "fix nve all nve/sphere\nfix push all addforce 2.0e-3 0 0\n"
             "fix damp one damping/local 0.9\nfix none all damping/local 0.0\n");
  s.command("run " + std::to_string(kSteps));
  double v1[3], v2[3];
  ASSERT_TRUE(s.velocity(1, v1));
  ASSERT_TRUE(s.velocity(2, v2));
  const double t = kSteps * kDt, a = F / kMass;
  EXPECT_NEAR(v1[0], v0 + 0.1 * a * t, 1e-12 * v0);
  EXPECT_NEAR(v2[0], v0 + a * t, 1e-12 * v0);
  // each fix reports the damping of its own group only: 0.9 F on particle 1, nothing from alpha = 0
  EXPECT_NEAR(damping_force(s, "damp", 0), -0.9 * F, 1e-15);
  EXPECT_EQ(damping_force(s, "none", 0), 0.0);
}

// Wall forces (fix wall/gran adds them in post_force, defined after the damping fix) are damped too. The sphere is
// pressed into a frictionless, undamped hooke/stiffness plane: after each step the force array must equal
// (1 -+ alpha) * kn * overlap (Hooke's law at the new position), the sign from the half-step velocity.
TEST(FixDampingLocal, WallForceIncluded) {
  const double alpha = 0.5, kn = 1.0e4;  // N/m
  LammpsSession s;
  s.commands(one_particle(0, 0, -0.2));
  s.commands("set atom 1 z 0.0049\n"  // 0.1 mm overlap with the plane z = 0
             "fix m1 all property/global kn peratomtypepair 1 1.0e4\n"
             "fix m2 all property/global kt peratomtypepair 1 0.0\n"
             "fix m3 all property/global gamman peratomtypepair 1 0.0\n"
             "fix m4 all property/global gammat peratomtypepair 1 0.0\n"
             "fix m5 all property/global coefficientFriction peratomtypepair 1 0.0\n"
             "fix nve all nve/sphere\nfix damp all damping/local 0.5\n"
             "fix wall all wall/gran model hooke/stiffness tangential no_history primitive type 1 zplane 0.0\n");
  for (int step = 0; step < 5; step++) {
    s.command("run 1 pre no post no");
    double x[3], v[3], f[3];
    ASSERT_TRUE(s.position(1, x));
    ASSERT_TRUE(s.velocity(1, v));
    ASSERT_TRUE(s.force(1, f));
    const double overlap = kRadius - x[2];
    ASSERT_GT(overlap, 0.0);
    const double fwall = kn * overlap;                     // +z, Hooke
    const double v_half = v[2] - 0.5 * kDt * f[2] / kMass;  // velocity the damping saw
    ASSERT_LT(v_half, 0.0) << "sphere still moving into the wall";
    EXPECT_NEAR(f[2], (1 + alpha) * fwall, 1e-9 * fwall) << "step " << step;
  }
}
