// Linear benchmarks of the flat shell element against beam theory and the published values of doc/reference.md
// section 6 (MacNeal & Harder 1985; Belytschko et al. 1985).
#include <cstdio>

#include "benchmarks.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

static double tip_mean(const Solver &s, const std::string &set, int comp) {
  const auto u = s.displacements();
  double m = 0;
  for (int n : s.node_set(set)) m += u[n](comp);
  return m / s.node_set(set).size();
}

// Euler-Bernoulli: tip deflection P L^3 / (3 E I) under end shear, M L^2 / (2 E I) under end moment (nu = 0 so the
// strip and the beam have the same stiffness).
TEST(ShellLinear, CantileverTipShearAndMoment) {
  const double L = 1, b = 0.1, t = 0.01, E = 1e9, I = b * t * t * t / 12;
  {
    Problem p = cantilever(L, b, t, E, 0.0, 20, 2);
    add_tip_load(p, UZ, -1.0);
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static();
    const double w = tip_mean(s, "tip", 2), ref = -1.0 * L * L * L / (3 * E * I);
    if (rank() == 0) std::printf("cantilever tip shear: w = %.6e, beam %.6e, error %.3f %%\n", w, ref, 100 * (w / ref - 1));
    EXPECT_NEAR(w / ref, 1.0, 0.01);
    EXPECT_NEAR(s.reaction("root")(UZ), 1.0, 1e-8);  // equilibrium of the reactions
  }
  {
    Problem p = cantilever(L, b, t, E, 0.0, 20, 2);
    add_tip_load(p, RY, 1.0);  // moment about +y: theta_y = -dw/dx, so the tip moves to -z
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static();
    const double w = tip_mean(s, "tip", 2), ref = -1.0 * L * L / (2 * E * I);
    double th = 0;
    for (int n : s.node_set("tip")) th += s.rotation_vectors()[n](1) / s.node_set("tip").size();
    const double th_ref = 1.0 * L / (E * I);
    if (rank() == 0)
      std::printf("cantilever tip moment: w = %.6e, beam %.6e, error %.3f %%; rotation %.6e vs %.6e\n", w, ref,
                  100 * (w / ref - 1), th, th_ref);
    EXPECT_NEAR(w / ref, 1.0, 0.01);
    EXPECT_NEAR(th / th_ref, 1.0, 0.01);
  }
}

static double solve_point(Problem p, const std::string &set, const Eigen::Vector3d &dir) {
  Solver s(p, PETSC_COMM_WORLD);
  s.solve_static();
  return s.displacements()[s.node_set(set)[0]].dot(dir);
}

// Scordelis-Lo roof: vertical displacement at the mid-span free edge 0.3024 (MacNeal & Harder 1985).
TEST(ShellLinear, ScordelisLoRoof) {
  const double ref = 0.3024;
  double last = 0;
  if (rank() == 0) std::printf("Scordelis-Lo roof (quarter model, n x n):\n   n      w_A        w/ref\n");
  for (int n : {4, 8, 16}) {
    last = solve_point(scordelis_lo(n), "A", Eigen::Vector3d(0, 0, -1));
    if (rank() == 0) std::printf("  %2d  %.6f   %.4f\n", n, last, last / ref);
  }
  EXPECT_NEAR(last / ref, 1.0, 0.02);
}

// Pinched cylinder with end diaphragms: radial displacement under the load 1.8248e-5 (Belytschko et al. 1985).
TEST(ShellLinear, PinchedCylinder) {
  const double ref = 1.8248e-5;
  double last = 0;
  if (rank() == 0) std::printf("pinched cylinder (octant, n x n):\n   n      w          w/ref\n");
  for (int n : {8, 16, 32}) {
    last = solve_point(pinched_cylinder(n), "load", Eigen::Vector3d(0, 0, -1));
    if (rank() == 0) std::printf("  %2d  %.5e   %.4f\n", n, last, last / ref);
  }
  EXPECT_NEAR(last / ref, 1.0, 0.03);
}

// Closed pinched hemisphere: radial displacement at the loads 0.0924 (doc/reference.md section 6; closed version,
// e.g. Simo, Fox & Rifai 1989 - the 18-degree-hole version of MacNeal & Harder has 0.094).
TEST(ShellLinear, PinchedHemisphere) {
  const double ref = 0.0924;
  double last = 0;
  if (rank() == 0) std::printf("pinched hemisphere (quarter, 3 patches of n x n):\n   n      u_x        u/ref   (u_y at the other load)\n");
  for (int n : {4, 8, 16}) {
    Problem p = hemisphere(n);
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static();
    last = s.displacements()[s.node_set("Px")[0]](0);
    const double uy = s.displacements()[s.node_set("Py")[0]](1);
    if (rank() == 0) std::printf("  %2d  %.5f   %.4f   %.5f\n", n, last, last / ref, uy);
  }
  EXPECT_NEAR(last / ref, 1.0, 0.03);
}

// Hemisphere with an 18-degree hole (MacNeal & Harder 1985): 0.094. Shown for comparison with the closed version.
TEST(ShellLinear, PinchedHemisphereWithHole) {
  const double ref = 0.094;
  double last = 0;
  if (rank() == 0) std::printf("pinched hemisphere, 18-deg hole (quarter, n x n):\n   n      u_x        u/ref\n");
  for (int n : {4, 8, 16}) {
    Problem p = hemisphere_with_hole(n);
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static();
    last = s.displacements()[s.node_set("Px")[0]](0);
    if (rank() == 0) std::printf("  %2d  %.5f   %.4f\n", n, last, last / ref);
  }
  EXPECT_NEAR(last / ref, 1.0, 0.03);
}
