// Dynamics: lumped masses + generalized-alpha. A cantilever strip released from a static tip deflection vibrates
// in its first bending mode; its period must match beam theory, f1 = 1.875^2 / (2 pi L^2) sqrt(E I / (rho A)).
#include <cstdio>

#include "benchmarks.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

static double measured_period(bool nonlinear, double rho_inf = 1.0) {
  const double L = 0.2, b = 0.02, t = 0.002, E = 7e10, rho = 2700;
  Problem p = cantilever(L, b, t, E, 0.0, 10, 1);
  p.density = rho;
  p.analysis.nonlinear = nonlinear;
  p.analysis.rho_inf = rho_inf;  // 1: no numerical damping
  add_tip_load(p, UZ, 1.0);  // static tip deflection ~ 0.1 mm (linear regime)
  const double I = b * t * t * t / 12, f1 = 1.875104 * 1.875104 / (2 * M_PI * L * L) * std::sqrt(E * I / (rho * b * t));
  const double T1 = 1 / f1, dt = T1 / 80;
  Solver s(p, PETSC_COMM_WORLD);
  s.solve_static();
  s.set_load_factor(0.0);  // release
  const int tip = s.node_set("tip")[0];
  std::vector<double> up_crossings;
  double w_prev = s.displacements()[tip].z();
  for (int k = 1; k <= 320 && up_crossings.size() < 3; ++k) {
    s.advance(dt);
    const double w = s.displacements()[tip].z();
    if (w_prev < 0 && w >= 0) up_crossings.push_back(s.time() - dt * w / (w - w_prev));
    w_prev = w;
  }
  EXPECT_EQ(up_crossings.size(), 3u);
  if (up_crossings.size() < 3) return 0;
  const double T = (up_crossings[2] - up_crossings[0]) / 2;
  if (rank() == 0)
    std::printf("cantilever free vibration (%s, rho_inf %.1f, 10x1, dt = T/80): period %.6e s, beam theory %.6e s, error %.2f %%\n",
                nonlinear ? "nonlinear" : "linear", rho_inf, T, T1, 100 * (T / T1 - 1));
  EXPECT_NEAR(T / T1, 1.0, 0.03);
  return T;
}

TEST(ShellDynamic, CantileverFirstBendingPeriodLinear) { measured_period(false); }
TEST(ShellDynamic, CantileverFirstBendingPeriodNonlinear) { measured_period(true); }
// Numerical damping (rho_inf = 0.8) must not change the low-frequency period noticeably (second-order accuracy).
TEST(ShellDynamic, CantileverFirstBendingPeriodWithNumericalDamping) { measured_period(false, 0.8); }

// Energy: with rho_inf = 1 the generalized-alpha scheme conserves the energy of a linear system, so the kinetic
// energy from velocities() plus the strain energy 1/2 u . f_int stays at the strain energy of the released static
// state... from the end of the first step on: generalized-alpha interpolates the external force over a step, so
// the release happens during the first step and the load does work on it. kinetic_energy() includes the rotary
// inertia; the translational part from velocities() and the nodal masses must agree with it closely.
TEST(ShellDynamic, EnergyConservedWithoutNumericalDamping) {
  const double L = 0.2, b = 0.02, t = 0.002, E = 7e10, rho = 2700;
  const int nx = 10;
  Problem p = cantilever(L, b, t, E, 0.0, nx, 1);
  p.density = rho;
  p.analysis.rho_inf = 1.0;
  add_tip_load(p, UZ, 1.0);
  Solver s(p, PETSC_COMM_WORLD);
  s.solve_static();
  // lumped masses rho t A / 4 per element node
  std::vector<double> m(s.num_nodes(), 0.0);
  for (const auto &q : s.elements())
    for (int a = 0; a < 4; ++a) m[q[a]] += rho * t * (L / nx) * b / 4;
  EXPECT_NEAR(s.total_mass(), rho * t * L * b, 1e-12);
  auto energy = [&](double *kin) {
    const auto u = s.displacements(), th = s.rotation_vectors(), v = s.velocities();
    const auto fi = s.internal_force();
    double se = 0, ke = 0;
    for (int n = 0; n < s.num_nodes(); ++n) {
      for (int c = 0; c < 3; ++c) se += 0.5 * (u[n](c) * fi[6 * n + c] + th[n](c) * fi[6 * n + 3 + c]);
      ke += 0.5 * m[n] * v[n].squaredNorm();
    }
    if (kin) *kin = ke;
    return se + ke;
  };
  s.set_load_factor(0.0);
  s.advance(2.4e-2 / 40);
  double ke;
  const double E0 = energy(&ke) - ke + s.kinetic_energy();
  double worst = 0, kmax = 0, kdiff = 0;
  for (int k = 0; k < 100; ++k) {
    s.advance(2.4e-2 / 40);
    const double Et = energy(&ke) - ke + s.kinetic_energy();
    worst = std::max(worst, std::abs(Et / E0 - 1));
    kmax = std::max(kmax, ke);
    kdiff = std::max(kdiff, std::abs(s.kinetic_energy() - ke) / E0);
  }
  if (rank() == 0) std::printf("energy over 2.5 periods: max |E/E0 - 1| = %.2e, max kinetic / E0 = %.3f\n", worst, kmax / E0);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(kdiff, 1e-3);
  EXPECT_GT(kmax / E0, 0.9);  // the energy really goes through the kinetic form
}
