// Unit tests of the rrlinear contact model (PFC 6 rolling-resistance linear) inside libliggghts.
//
// Every expectation is an independent reference: the closed-form law of doc/reference.md section 2 (written out
// here from the radii and material values, not taken from the model code), or LIGGGHTS' own hooke/stiffness +
// tangential history + rolling_friction epsd2 on a case where both laws coincide.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "atom.h"
#include "fix.h"
#include "lammps.h"
#include "lammps_session.h"
#include "fix_mesh_surface.h"
#include "integrate.h"
#include "timer.h"
#include "update.h"
#include "modify.h"
#include "tri_mesh.h"

using dspile_test::LammpsSession;

namespace {

const double kPi = 3.14159265358979323846;
const double kDensity = 2650.0;  // kg/m^3, quartz
const double kDt = 1.0e-7;       // s

std::string num(double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// `fix ID all property/global NAME peratomtypepair N v11 v12 ... vNN`
std::string table(const std::string &name, int ntypes, const std::vector<double> &v) {
  std::string s = "fix mat_" + name + " all property/global " + name + " peratomtypepair " + std::to_string(ntypes);
  for (double x : v) s += " " + num(x);
  return s + "\n";
}

std::string box(int ntypes) {
  return "units si\n"
         "atom_style sphere\n"
         "atom_modify map array\n"
         "boundary f f f\n"
         "newton off\n"
         "communicate single vel yes\n"
         "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\n"
         "create_box " + std::to_string(ntypes) + " box\n"
         "neighbor 0.0002 bin\n"
         "neigh_modify delay 0\n"
         "timestep " + num(kDt) + "\n";
}

std::string particle(int tag, double x, double y, double z, double radius) {
  return "create_atoms 1 single " + num(x) + " " + num(y) + " " + num(z) + "\n" + "set atom " +
         std::to_string(tag) + " diameter " + num(2 * radius) + " density " + num(kDensity) + "\n";
}

// Material of a single particle type (and optional wall types) with uniform values.
struct Material {
  double emod = 1.0e8;   // Pa
  double kratio = 1.5;   // kn / ks
  double fric = 0.5;
  double rr_fric = 0.25;
};

std::string uniformMaterial(int ntypes, const Material &m) {
  const std::vector<double> n(ntypes * ntypes, 1.0);
  auto all = [&](double v) {
    std::vector<double> t(n);
    for (double &x : t) x = v;
    return t;
  };
  return table("effectiveModulus", ntypes, all(m.emod)) + table("normalToShearStiffnessRatio", ntypes, all(m.kratio)) +
         table("coefficientFriction", ntypes, all(m.fric)) + table("coefficientRollingFriction", ntypes, all(m.rr_fric));
}

const char *kPairRrlinear = "pair_style gran model rrlinear tangential history rolling_friction rrlinear\npair_coeff * *\n";

// Reference law, doc/reference.md section 2 (PFC 6 linear model, deformability method).
double knBallBall(double emod, double r1, double r2) {
  const double rbar = std::min(r1, r2);
  return kPi * rbar * rbar * emod / (r1 + r2);
}
double knBallFacet(double emod, double r) { return kPi * r * r * emod / r; }
double mass(double r) { return kDensity * 4.0 / 3.0 * kPi * r * r * r; }

std::vector<double> vec3(const double *v) { return {v[0], v[1], v[2]}; }

std::vector<double> force(LammpsSession &s, int tag) {
  double f[3];
  EXPECT_TRUE(s.force(tag, f));
  return vec3(f);
}
std::vector<double> torque(LammpsSession &s, int tag) {
  double t[3];
  EXPECT_TRUE(s.torque(tag, t));
  return vec3(t);
}

// LIGGGHTS 3.8's `set` command has no omega keyword: spins are written into atom->omega directly.
void setOmega(LammpsSession &s, int tag, double wx, double wy, double wz) {
  const int i = s.lmp()->atom->map(tag);
  ASSERT_GE(i, 0);
  double *w = s.lmp()->atom->omega[i];
  w[0] = wx;
  w[1] = wy;
  w[2] = wz;
}

// Relative round-off tolerance for quantities computed in a few floating-point operations.
const double kRoundOff = 1e-12;

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Normal force: Fn = kn * overlap with kn = pi rbar^2 Emod / L from the radii.

class NormalBallBall : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(NormalBallBall, ForceIsKnTimesOverlap) {
  const double r1 = GetParam().first, r2 = GetParam().second;
  const double overlap = 2.0e-5;
  Material m;
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + kPairRrlinear + particle(1, 0, 0, 0, r1) +
             particle(2, r1 + r2 - overlap, 0, 0, r2) + "run 0\n");
  const double fn = knBallBall(m.emod, r1, r2) * overlap;
  const auto f1 = force(s, 1), f2 = force(s, 2);
  EXPECT_NEAR(f1[0], -fn, kRoundOff * fn);  // particle 1 pushed towards -x
  EXPECT_NEAR(f2[0], fn, kRoundOff * fn);
  for (int k : {1, 2}) {
    EXPECT_EQ(f1[k], 0.0);
    EXPECT_EQ(f2[k], 0.0);
  }
  for (int k = 0; k < 3; k++) EXPECT_EQ(torque(s, 1)[k], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Radii, NormalBallBall,
                         ::testing::Values(std::make_pair(1.0e-3, 1.0e-3), std::make_pair(1.0e-3, 0.4e-3),
                                           std::make_pair(0.3e-3, 0.8e-3)));

// Every registered combination (tangential history | no_history, rolling_friction rrlinear | off) resolves to
// the rrlinear normal law, for pairs and for walls.
class Combinations : public ::testing::TestWithParam<const char *> {};

TEST_P(Combinations, PairAndWallUseTheRrlinearNormalLaw) {
  const double r = 1.0e-3, overlap = 2.0e-5;
  const std::string models = GetParam();
  Material m;
  LammpsSession s;
  s.commands(box(2) + uniformMaterial(2, m) + "pair_style gran " + models + "\npair_coeff * *\n" +
             particle(1, 0, 0, 0.004, r) + particle(2, 2 * r - overlap, 0, 0.004, r) +
             particle(3, -0.005, 0, r - overlap, r) +
             "fix wall all wall/gran " + models + " primitive type 2 zplane 0.0\nrun 0\n");
  const double fn = knBallBall(m.emod, r, r) * overlap, fw = knBallFacet(m.emod, r) * overlap;
  EXPECT_NEAR(force(s, 2)[0], fn, kRoundOff * fn);
  EXPECT_NEAR(force(s, 3)[2], fw, kRoundOff * fw);
}

INSTANTIATE_TEST_SUITE_P(Registered, Combinations,
                         ::testing::Values("model rrlinear tangential history rolling_friction rrlinear",
                                           "model rrlinear tangential history",
                                           "model rrlinear tangential no_history rolling_friction rrlinear",
                                           "model rrlinear tangential no_history"));

TEST(NormalBallFacet, PrimitiveWallForceIsPiREmodTimesOverlap) {
  const double r = 0.8e-3, overlap = 1.5e-5;
  Material m;
  LammpsSession s;
  s.commands(box(2) + uniformMaterial(2, m) + kPairRrlinear + particle(1, 0, 0, r - overlap, r) +
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
             "zplane 0.0\nrun 0\n");
  const double fn = knBallFacet(m.emod, r) * overlap;  // = pi R Emod overlap
  EXPECT_NEAR(fn, kPi * r * m.emod * overlap, kRoundOff * fn);
  const auto f = force(s, 1);
  EXPECT_NEAR(f[2], fn, kRoundOff * fn);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 0.0);
}

TEST(NormalBallFacet, MeshFacetForceAndMeshStress) {
  // Two particles, one on each triangle of the square plate (plate.stl: triangle 0 below the diagonal y = x,
  // triangle 1 above it), with different radii and overlaps.
  const double r1 = 0.8e-3, overlap1 = 1.5e-5, r2 = 0.5e-3, overlap2 = 0.7e-5;
  Material m;
  // Screen output on: LIGGGHTS' STL reader writes to the screen without checking for "-screen none".
  LammpsSession s(MPI_COMM_WORLD, true);
  s.commands(box(2) + uniformMaterial(2, m) + kPairRrlinear + particle(1, 0.002, -0.001, r1 - overlap1, r1) +
             particle(2, -0.002, 0.003, r2 - overlap2, r2) +
             "fix plate all mesh/surface/stress file " DSPILE_CONTACT_DATA_DIR "/plate.stl type 2\n"
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear mesh n_meshes 1 "
             "meshes plate\n"
             "run 0\nrun 1\n");  // the mesh sums its force during a step, not at setup
  const double fn1 = knBallFacet(m.emod, r1) * overlap1, fn2 = knBallFacet(m.emod, r2) * overlap2;
  const auto f1 = force(s, 1), f2 = force(s, 2);
  EXPECT_NEAR(f1[2], fn1, kRoundOff * fn1);
  EXPECT_NEAR(f2[2], fn2, kRoundOff * fn2);
  for (int k : {0, 1}) {
    EXPECT_EQ(f1[k], 0.0);
    EXPECT_EQ(f2[k], 0.0);
  }
  // fix mesh/surface/stress: global vector 1..3 = total force on the mesh = minus the sum of the particle forces.
  LAMMPS_NS::Fix *plate = s.lmp()->modify->find_fix_id("plate");
  ASSERT_NE(plate, nullptr);
  EXPECT_NEAR(plate->compute_vector(2), -(f1[2] + f2[2]), kRoundOff * fn1);
  EXPECT_NEAR(plate->compute_vector(0), 0.0, kRoundOff * fn1);
  EXPECT_NEAR(plate->compute_vector(1), 0.0, kRoundOff * fn1);
  // Per triangle ("f" element property): each triangle carries the reaction of its own particle.
  LAMMPS_NS::TriMesh *mesh = static_cast<LAMMPS_NS::FixMeshSurface *>(plate)->triMesh();
  ASSERT_EQ(mesh->sizeLocal(), 2);
  auto *ftri = mesh->prop().getElementProperty<LAMMPS_NS::VectorContainer<double, 3>>("f");
  ASSERT_NE(ftri, nullptr);
  EXPECT_NEAR((*ftri)(0)[2], -f1[2], kRoundOff * fn1);
  EXPECT_NEAR((*ftri)(1)[2], -f2[2], kRoundOff * fn2);
  for (int t = 0; t < 2; t++)
    for (int k : {0, 1}) EXPECT_NEAR((*ftri)(t)[k], 0.0, kRoundOff * fn1);
}

TEST(NormalDashpot, CriticalDampingRatioGivesTwoBetaSqrtMK) {
  const double r = 1.0e-3, overlap = 2.0e-5, vapp = 0.05, beta = 0.3;
  Material m;
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + table("normalDampingRatio", 1, {beta}) +
             table("shearDampingRatio", 1, {0.2}) + kPairRrlinear + particle(1, 0, 0, 0, r) +
             particle(2, 2 * r - overlap, 0, 0, r) + "group g1 id 1\ngroup g2 id 2\n" +
             "velocity g1 set " + num(vapp) + " 0 0\nvelocity g2 set " + num(-vapp) + " 0 0\nrun 0\n");
  const double kn = knBallBall(m.emod, r, r);
  const double meff = mass(r) / 2.0;
  const double fn = kn * overlap + 2.0 * beta * std::sqrt(meff * kn) * (2 * vapp);  // approaching: repulsive
  EXPECT_NEAR(force(s, 2)[0], fn, kRoundOff * fn);
  EXPECT_NEAR(force(s, 1)[0], -fn, kRoundOff * fn);
}

// ---------------------------------------------------------------------------------------------------------------
// Tangential: elastic Fs = ks * us (ks = kn / kratio), then slip at exactly fric * Fn.
// The particles are not integrated: a prescribed sliding velocity drives the shear displacement us = u * dt * n.

namespace {
void checkShearLoading(LammpsSession &s, double ks, double fn, double fric, double u, int tag, int axis) {
  int elastic = 0, sliding = 0;
  for (int n = 1; n <= 40; n++) {
    s.command("run 1 pre no post no");
    const double elastic_force = ks * u * kDt * n;
    const double expected = std::min(elastic_force, fric * fn);
    (elastic_force < fric * fn ? elastic : sliding)++;
    EXPECT_NEAR(-force(s, tag)[axis], expected, kRoundOff * fric * fn) << "step " << n;
  }
  EXPECT_GT(elastic, 5);  // both regimes covered
  EXPECT_GT(sliding, 5);
}
}  // namespace

TEST(Tangential, BallBallElasticThenSlipAtFrictionTimesFn) {
  const double r1 = 1.0e-3, r2 = 0.6e-3, overlap = 2.0e-5;
  Material m;
  m.fric = 0.4;
  const double kn = knBallBall(m.emod, r1, r2);
  const double u = m.fric * kn * overlap / (kn / m.kratio * kDt * 20.5);  // slip starts after 20 steps
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + kPairRrlinear + particle(1, 0, 0, 0, r1) +
             particle(2, r1 + r2 - overlap, 0, 0, r2) + "group g1 id 1\nvelocity g1 set 0 " + num(u) + " 0\n" +
             "run 0\n");
  checkShearLoading(s, kn / m.kratio, kn * overlap, m.fric, u, 1, 1);
}

TEST(Tangential, PrimitiveWallElasticThenSlipAtFrictionTimesFn) {
  const double r = 1.0e-3, overlap = 1.0e-5;
  Material m;
  m.fric = 0.3;
  m.kratio = 2.5;
  const double kn = knBallFacet(m.emod, r);
  const double u = m.fric * kn * overlap / (kn / m.kratio * kDt * 15.5);  // slip starts after 15 steps
  LammpsSession s;
  s.commands(box(2) + uniformMaterial(2, m) + kPairRrlinear + particle(1, 0, 0, r - overlap, r) +
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
             "zplane 0.0\nvelocity all set " + num(u) + " 0 0\nrun 0\n");
  checkShearLoading(s, kn / m.kratio, kn * overlap, m.fric, u, 1, 0);
}

TEST(Tangential, ShearDashpotWhileStickingNoneWhileSliding) {
  // Shear dashpot c_s = 2 beta_s sqrt(m_c ks), active while the contact sticks (LIGGGHTS tangential history,
  // PFC dashpot mode "slip"); the Coulomb test uses the spring force alone.
  const double r = 1.0e-3, overlap = 2.0e-5, beta_s = 0.4;
  Material m;
  const double kn = knBallBall(m.emod, r, r), ks = kn / m.kratio, fn = kn * overlap;
  const double u = m.fric * fn / (ks * kDt * 20.5);
  const double cs = 2.0 * beta_s * std::sqrt(mass(r) / 2.0 * ks);
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + table("shearDampingRatio", 1, {beta_s}) + kPairRrlinear +
             particle(1, 0, 0, 0, r) + particle(2, 2 * r - overlap, 0, 0, r) + "group g1 id 1\n" +
             "velocity g1 set 0 " + num(u) + " 0\nrun 0\n");
  for (int n = 1; n <= 30; n++) {
    s.command("run 1 pre no post no");
    const double spring = ks * u * kDt * n;
    const double expected = spring > m.fric * fn ? m.fric * fn : spring + cs * u;
    EXPECT_NEAR(-force(s, 1)[1], expected, kRoundOff * m.fric * fn) << "step " << n;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Rolling: M = kr * theta (kr = ks Rbar^2) opposing the relative rotation, capped at rr_fric * Rbar * Fn;
// no moment for rr_fric = 0. Particles are not integrated; a prescribed spin gives theta = w_rel * dt * n.

namespace {
// Expects torque_axis(tag) = -min(kr * w_rel * dt * n, rr * Rbar * Fn) for n = 1..steps.
void checkRollingLoading(LammpsSession &s, double kr, double mcap, double wrel, int tag, int axis, int steps) {
  int elastic = 0, capped = 0;
  for (int n = 1; n <= steps; n++) {
    s.command("run 1 pre no post no");
    const double elastic_moment = kr * wrel * kDt * n;
    const double expected = std::min(elastic_moment, mcap);
    (elastic_moment < mcap ? elastic : capped)++;
    EXPECT_NEAR(-torque(s, tag)[axis], expected, kRoundOff * mcap) << "step " << n;
  }
  EXPECT_GT(elastic, 5);
  EXPECT_GT(capped, 5);
}
}  // namespace

TEST(Rolling, BallBallEqualRadiiPureRollingMomentThenCap) {
  // Opposite spins about z of two equal balls touching along x: the surfaces roll on each other without slip
  // (no shear force), the relative rotation rate is 2w.
  const double r = 1.0e-3, overlap = 2.0e-5;
  Material m;
  const double kn = knBallBall(m.emod, r, r), ks = kn / m.kratio, rbar = r * r / (2 * r);
  const double kr = ks * rbar * rbar, mcap = m.rr_fric * rbar * kn * overlap;
  const double w = mcap / (kr * kDt * 20.5) / 2;  // cap reached after 20 steps
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + kPairRrlinear + particle(1, 0, 0, 0, r) +
             particle(2, 2 * r - overlap, 0, 0, r));
  setOmega(s, 1, 0, 0, w);
  setOmega(s, 2, 0, 0, -w);
  s.command("run 0");
  // The moment on particle 1 opposes its spin; particle 2 gets the opposite moment.
  checkRollingLoading(s, kr, mcap, 2 * w, 1, 2, 40);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(torque(s, 2)[k], -torque(s, 1)[k], kRoundOff * mcap);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(force(s, 1)[k], k == 0 ? -kn * overlap : 0.0, kRoundOff * kn * overlap);
}

TEST(Rolling, BallBallUnequalRadiiUsesHarmonicMeanRadius) {
  const double r1 = 1.0e-3, r2 = 0.5e-3, overlap = 2.0e-5;
  Material m;
  m.fric = 0.0;  // no shear force, so the torque is the rolling moment alone
  const double kn = knBallBall(m.emod, r1, r2), ks = kn / m.kratio, rbar = r1 * r2 / (r1 + r2);
  const double kr = ks * rbar * rbar, mcap = m.rr_fric * rbar * kn * overlap;
  const double w = mcap / (kr * kDt * 25.5);
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + kPairRrlinear + particle(1, 0, 0, 0, r1) +
             particle(2, 0, r1 + r2 - overlap, 0, r2));
  setOmega(s, 1, w, 0, 0);
  s.command("run 0");
  checkRollingLoading(s, kr, mcap, w, 1, 0, 40);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(torque(s, 2)[k], -torque(s, 1)[k], kRoundOff * mcap);
}

TEST(Rolling, TwistingComponentGivesNoMoment) {
  const double r = 1.0e-3, overlap = 2.0e-5;
  Material m;
  m.fric = 0.0;
  LammpsSession s;
  s.commands(box(1) + uniformMaterial(1, m) + kPairRrlinear + particle(1, 0, 0, 0, r) +
             particle(2, 2 * r - overlap, 0, 0, r));
  setOmega(s, 1, 3000, 0, 0);  // spin about the contact normal
  s.command("run 0");
  for (int n = 0; n < 10; n++) s.command("run 1 pre no post no");
  for (int k = 0; k < 3; k++) EXPECT_EQ(torque(s, 1)[k], 0.0);
}

TEST(Rolling, PrimitiveWallMomentThenCapWithRbarEqualR) {
  const double r = 1.0e-3, overlap = 1.0e-5;
  Material m;
  m.fric = 0.0;
  m.rr_fric = 0.1;
  const double kn = knBallFacet(m.emod, r), ks = kn / m.kratio;
  const double kr = ks * r * r, mcap = m.rr_fric * r * kn * overlap;
  const double w = mcap / (kr * kDt * 12.5);
  LammpsSession s;
  s.commands(box(2) + uniformMaterial(2, m) + kPairRrlinear + particle(1, 0, 0, r - overlap, r) +
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
             "zplane 0.0\n");
  setOmega(s, 1, 0, w, 0);
  s.command("run 0");
  checkRollingLoading(s, kr, mcap, w, 1, 1, 40);
}

TEST(Rolling, ZeroRollingFrictionOnATypePairGivesNoMoment) {
  // Type pair 1-2 (particle-plate) has rr_fric = 0, type pair 1-1 has 0.25.
  const double r = 1.0e-3, overlap = 1.0e-5;
  LammpsSession s;
  s.commands(box(2) + table("effectiveModulus", 2, {1e8, 1e8, 1e8, 1e8}) +
             table("normalToShearStiffnessRatio", 2, {1.5, 1.5, 1.5, 1.5}) +
             table("coefficientFriction", 2, {0, 0, 0, 0}) +
             table("coefficientRollingFriction", 2, {0.25, 0.0, 0.0, 0.0}) + kPairRrlinear +
             particle(1, 0, 0, r - overlap, r) +
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
             "zplane 0.0\n");
  setOmega(s, 1, 0, 500, 0);
  s.command("run 0");
  for (int n = 0; n < 20; n++) {
    s.command("run 1 pre no post no");
    for (int k = 0; k < 3; k++) EXPECT_EQ(torque(s, 1)[k], 0.0);
  }
  EXPECT_GT(force(s, 1)[2], 0.0);  // the contact is there
}

// ---------------------------------------------------------------------------------------------------------------
// Equivalence with LIGGGHTS' own hooke/stiffness + tangential history + rolling_friction epsd2.
//
// For equal radii R, rrlinear's kn = pi R Emod / 2 is one number per type pair, so hooke/stiffness with that kn and
// kt = kn / kratio (no damping) has the same normal and shear law, and epsd2 has the same rolling spring kr = kt
// Rbar^2 and limit rr_fric Rbar Fn. The laws differ only in how the rolling moment follows a turning contact
// (epsd2: global axes; rrlinear: rotated with the contact). Two pairs of equal balls pressed together by
// opposite forces, spinning with opposite tangential spins (pure rolling, so no shear force turns the normal):
// one pair along x, one along the (1,1,1) diagonal. The rolling moment reaches its cap; the normal force
// oscillates, so the cap moves. Same trajectories to round-off over 3000 steps.

namespace {
struct Trajectory {
  std::vector<double> x, omega, torque;
};

// What LIGGGHTS' `run N` does, with the set-up's torques replaced by those the last step ended with. A run's
// set-up recomputes the forces of the step it starts from: LIGGGHTS' epsd2 adds its rolling increment once more
// there, rrlinear does not (tests/contact/check_run_boundary.py). So that the blocks of runs compare the laws and
// not the set-ups, both get the step's own torques (zero at the very start: no spring is loaded yet).
void runWithNeutralSetup(LammpsSession &s, int nsteps) {
  LAMMPS_NS::LAMMPS *lmp = s.lmp();
  LAMMPS_NS::Update *u = lmp->update;
  LAMMPS_NS::Atom *a = lmp->atom;
  std::vector<double> kept(3 * a->nlocal, 0.0);
  const bool first = u->ntimestep == 0;
  if (!first)
    for (int i = 0; i < a->nlocal; i++)
      for (int k = 0; k < 3; k++) kept[3 * i + k] = a->torque[i][k];
  u->whichflag = 1;
  u->nsteps = nsteps;
  u->beginstep = u->firststep = u->ntimestep;
  u->endstep = u->laststep = u->firststep + nsteps;
  lmp->init();
  u->integrate->setup();
  for (int i = 0; i < a->nlocal; i++)
    for (int k = 0; k < 3; k++) a->torque[i][k] = kept[3 * i + k];
  lmp->timer->init();
  lmp->timer->barrier_start(TIME_LOOP);
  u->integrate->run(nsteps);
  lmp->timer->barrier_stop(TIME_LOOP);
  u->integrate->cleanup();
  u->whichflag = 0;
  u->firststep = u->laststep = 0;
  u->beginstep = u->endstep = 0;
}

Trajectory runPressedRollingPairs(const std::string &pair_style, const std::string &extra_material) {
  const double r = 1.0e-3, emod = 1.0e8, kn = kPi * r * emod / 2.0;
  const double d1 = 2 * r - 0.5 * 5.0 / kn;  // half the static overlap under 5 N
  const double d2 = 2 * r - 1.5 * 3.0 / kn;  // 1.5 x the static overlap under 3 N
  const double s3 = std::sqrt(3.0), c = 0.004;
  LammpsSession s;
  std::string in = box(1) + uniformMaterial(1, Material()) + extra_material + pair_style;
  in += particle(1, -d1 / 2, 0, 0, r) + particle(2, d1 / 2, 0, 0, r);
  in += particle(3, c - d2 / (2 * s3), c - d2 / (2 * s3), c - d2 / (2 * s3), r);
  in += particle(4, c + d2 / (2 * s3), c + d2 / (2 * s3), c + d2 / (2 * s3), r);
  in += "group a1 id 1\ngroup a2 id 2\ngroup a3 id 3\ngroup a4 id 4\n";
  in += "fix p1 a1 addforce 5 0 0\nfix p2 a2 addforce -5 0 0\n";
  in += "fix p3 a3 addforce " + num(3 / s3) + " " + num(3 / s3) + " " + num(3 / s3) + "\n";
  in += "fix p4 a4 addforce " + num(-3 / s3) + " " + num(-3 / s3) + " " + num(-3 / s3) + "\n";
  in += "fix integr all nve/sphere\n";
  s.commands(in);
  // Tangential spins opposite, twisting spins different (twist must not matter).
  setOmega(s, 1, 3, 2000, -1000);
  setOmega(s, 2, 1, -2000, 1000);
  setOmega(s, 3, 1500 + 5 / s3, -1500 + 5 / s3, 5 / s3);
  setOmega(s, 4, -1500 - 2 / s3, 1500 - 2 / s3, -2 / s3);
  Trajectory t;
  for (int block = 0; block < 30; block++) {
    runWithNeutralSetup(s, 100);
    for (int tag = 1; tag <= 4; tag++) {
      double v[3];
      s.position(tag, v);
      t.x.insert(t.x.end(), v, v + 3);
      s.omega(tag, v);
      t.omega.insert(t.omega.end(), v, v + 3);
      s.torque(tag, v);
      t.torque.insert(t.torque.end(), v, v + 3);
    }
  }
  return t;
}
}  // namespace

TEST(Equivalence, SameTrajectoriesAsHookeStiffnessWithEpsd2) {
  const double r = 1.0e-3, emod = 1.0e8, kratio = 1.5, kn = kPi * r * emod / 2.0;
  const Trajectory ours = runPressedRollingPairs(kPairRrlinear, "");
  const Trajectory liggghts = runPressedRollingPairs(
      "pair_style gran model hooke/stiffness tangential history rolling_friction epsd2 tangential_damping off\n"
      "pair_coeff * *\n",
      table("kn", 1, {kn}) + table("kt", 1, {kn / kratio}) + table("gamman", 1, {0.0}) + table("gammat", 1, {0.0}));
  ASSERT_EQ(ours.x.size(), liggghts.x.size());
  double max_torque = 0.0, max_spin_change = 0.0, max_dx = 0.0, max_dw = 0.0, max_dt = 0.0;
  for (size_t k = 0; k < ours.x.size(); k++) {
    max_dx = std::max(max_dx, std::fabs(ours.x[k] - liggghts.x[k]));
    max_dw = std::max(max_dw, std::fabs(ours.omega[k] - liggghts.omega[k]));
    max_dt = std::max(max_dt, std::fabs(ours.torque[k] - liggghts.torque[k]));
    max_torque = std::max(max_torque, std::fabs(ours.torque[k]));
  }
  for (size_t k = 0; k < 12; k++)
    max_spin_change = std::max(max_spin_change, std::fabs(ours.omega[ours.omega.size() - 12 + k] - ours.omega[k]));
  printf("equivalence: max |dx| = %.3e m, max |domega| = %.3e rad/s, max |dtorque| = %.3e N m; "
         "max |torque| = %.3e N m, max spin change = %.1f rad/s\n",
         max_dx, max_dw, max_dt, max_torque, max_spin_change);
  EXPECT_LT(max_dx, 1e-12 * 0.01);  // 1e-12 of the box size
  EXPECT_LT(max_dw, 1e-9 * 2000.0);  // 1e-9 of the initial spin
  EXPECT_LT(max_dt, 1e-9 * max_torque);
  // The case is not trivial: the moments are of the cap size, the spins change by far more than the tolerance.
  const double rbar = r / 2, cap_at_static_load = 0.25 * rbar * 3.0;
  EXPECT_GT(max_torque, 0.5 * cap_at_static_load);
  EXPECT_GT(max_spin_change, 100.0);
}

// ---------------------------------------------------------------------------------------------------------------
// Physical sign check: a ball rolling on a plane under gravity is decelerated by the rolling moment.
// With the moment at its limit M = rr_fric R m g (ball-facet: Rbar = R) and rolling without slip, the equations
// m dv/dt = F_t, I dw/dt = -R F_t - M, v = R w, I = 2/5 m R^2 give dv/dt = -(5/7) rr_fric g
// (Ai et al. 2011, section 4.1; PFC 6 verification "Rolling Resistance Linear Contact Model: Single Ball on a
// Flat Surface"). With rr_fric = 0 the ball keeps rolling at constant speed.

namespace {
// Returns the ball's x-velocities at t = 5 ms and t = 20 ms.
std::pair<double, double> rollOnPlane(double rr_fric) {
  const double r = 1.0e-3, g = 9.81, v0 = 0.1, dt = 1.0e-6;
  Material m;
  m.rr_fric = rr_fric;
  const double kn = knBallFacet(m.emod, r);
  const double sink = mass(r) * g / kn;  // static overlap
  LammpsSession s;
  s.commands(box(2) + uniformMaterial(2, m) + table("normalDampingRatio", 2, {0.3, 0.3, 0.3, 0.3}) +
             table("shearDampingRatio", 2, {0.3, 0.3, 0.3, 0.3}) + kPairRrlinear +
             particle(1, -0.008, 0, r - sink, r) + "timestep " + num(dt) + "\n" +
             "fix wall all wall/gran model rrlinear tangential history rolling_friction rrlinear primitive type 2 "
             "zplane 0.0\n"
             "fix grav all gravity " + num(g) + " vector 0 0 -1\n"
             "fix integr all nve/sphere\n"
             "velocity all set " + num(v0) + " 0 0\n");
  setOmega(s, 1, 0, v0 / r, 0);  // rolling without slip in +x
  double v[3];
  s.command("run 5000");
  s.velocity(1, v);
  const double v5 = v[0];
  s.command("run 15000");
  s.velocity(1, v);
  return {v5, v[0]};
}
}  // namespace

TEST(RollingSign, BallRollingOnAPlaneDeceleratesAtFiveSeventhsRrFricG) {
  const double rr_fric = 0.25, g = 9.81;
  const auto v = rollOnPlane(rr_fric);
  const double decel = (v.first - v.second) / 0.015;
  const double expected = 5.0 / 7.0 * rr_fric * g;
  printf("rolling ball: deceleration %.5f m/s^2, expected (5/7) rr_fric g = %.5f m/s^2\n", decel, expected);
  EXPECT_NEAR(decel, expected, 0.005 * expected);
}

TEST(RollingSign, BallRollingOnAPlaneWithoutRollingFrictionKeepsItsSpeed) {
  const auto v = rollOnPlane(0.0);
  EXPECT_NEAR(v.second, v.first, 1e-3 * v.first);
  EXPECT_NEAR(v.first, 0.1, 1e-3 * 0.1);
}
