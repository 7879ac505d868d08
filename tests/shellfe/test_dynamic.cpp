// Dynamics: lumped masses + generalized-alpha. A cantilever strip released from a static tip deflection vibrates
// in its first bending mode; its period must match beam theory, f1 = 1.875^2 / (2 pi L^2) sqrt(E I / (rho A)).
// Every test runs with both dynamic drivers (-shell_dynamic native / ts: the hand-written step and PETSc's TSALPHA2,
// shellfe/src/ts_driver.cpp) and the same assertions; the two are also compared with each other.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "benchmarks.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

// Fixture of tests that run with both dynamic drivers, selected through the options database as a user would.
class DynamicDriverTest : public ::testing::TestWithParam<const char *> {
 protected:
  void SetUp() override { PetscOptionsSetValue(NULL, "-shell_dynamic", GetParam()); }
  void TearDown() override { PetscOptionsClearValue(NULL, "-shell_dynamic"); }
};
INSTANTIATE_TEST_SUITE_P(Drivers, DynamicDriverTest, ::testing::Values("native", "ts"));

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

TEST_P(DynamicDriverTest, CantileverFirstBendingPeriodLinear) { measured_period(false); }
TEST_P(DynamicDriverTest, CantileverFirstBendingPeriodNonlinear) { measured_period(true); }
// Numerical damping (rho_inf = 0.8) must not change the low-frequency period noticeably (second-order accuracy).
TEST_P(DynamicDriverTest, CantileverFirstBendingPeriodWithNumericalDamping) { measured_period(false, 0.8); }

// Energy: with rho_inf = 1 the generalized-alpha scheme conserves the energy of a linear system, so the kinetic
// energy from velocities() plus the strain energy 1/2 u . f_int stays at the strain energy of the released static
// state... from the end of the first step on: generalized-alpha interpolates the external force over a step, so
// the release happens during the first step and the load does work on it. kinetic_energy() includes the rotary
// inertia; the translational part from velocities() and the nodal masses must agree with it closely.
TEST_P(DynamicDriverTest, EnergyConservedWithoutNumericalDamping) {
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

// The tip history of the released cantilever (as measured_period) over `steps` steps of T1/80 with the driver
// `driver`; `switch_at` > 0: the run is saved after that many steps and continued by a new solver with the other
// driver from restore_state (the state of one driver must be the state of the other).
struct TipHistory {
  std::vector<double> t, w;
  int iterations = 0;
};
static TipHistory tip_history(const char *driver, bool nonlinear, double rho_inf, int steps, int switch_at = 0) {
  const double L = 0.2, b = 0.02, t = 0.002, E = 7e10, rho = 2700;
  Problem p = cantilever(L, b, t, E, 0.0, 10, 1);
  p.density = rho;
  p.analysis.nonlinear = nonlinear;
  p.analysis.rho_inf = rho_inf;
  add_tip_load(p, UZ, nonlinear ? 7.0 : 1.0);  // P L^3 / (3 E I) = 2.9 mm / 20 mm (0.1 of the length)
  const double I = b * t * t * t / 12, f1 = 1.875104 * 1.875104 / (2 * M_PI * L * L) * std::sqrt(E * I / (rho * b * t));
  const double dt = 1 / f1 / 80;
  const std::string other = std::string(driver) == "ts" ? "native" : "ts";
  PetscOptionsSetValue(NULL, "-shell_dynamic", driver);
  auto s = std::make_unique<Solver>(p, PETSC_COMM_WORLD);
  s->solve_static(nonlinear ? 4 : 1);
  s->set_load_factor(0.0);
  const int tip = s->node_set("tip")[0];
  TipHistory h;
  for (int k = 1; k <= steps; ++k) {
    if (k == switch_at + 1 && switch_at > 0) {
      const std::vector<double> state = s->save_state();
      PetscOptionsSetValue(NULL, "-shell_dynamic", other.c_str());
      s = std::make_unique<Solver>(p, PETSC_COMM_WORLD);
      s->restore_state(state);
      s->set_load_factor(0.0);
    }
    h.iterations += s->advance(dt).iterations;
    h.t.push_back(s->time());
    h.w.push_back(s->displacements()[tip].z());
  }
  PetscOptionsClearValue(NULL, "-shell_dynamic");
  return h;
}

// Largest difference of two tip histories relative to the largest tip displacement of the first.
static double history_difference(const TipHistory &a, const TipHistory &b) {
  double d = 0, m = 0;
  for (size_t k = 0; k < a.w.size(); ++k) d = std::max(d, std::abs(a.w[k] - b.w[k])), m = std::max(m, std::abs(a.w[k]));
  return d / m;
}

// Amplitude ratio of the last to the first positive peak and the mean period between upward zero crossings.
static void decay_and_period(const TipHistory &h, double *ratio, double *period) {
  std::vector<double> peaks, ups;
  for (size_t k = 1; k + 1 < h.w.size(); ++k)
    if (h.w[k] > h.w[k - 1] && h.w[k] >= h.w[k + 1] && h.w[k] > 0) peaks.push_back(h.w[k]);
  for (size_t k = 1; k < h.w.size(); ++k)
    if (h.w[k - 1] < 0 && h.w[k] >= 0) ups.push_back(h.t[k] - (h.t[k] - h.t[k - 1]) * h.w[k] / (h.w[k] - h.w[k - 1]));
  *ratio = peaks.size() >= 2 ? peaks.back() / peaks.front() : 0;
  *period = ups.size() >= 2 ? (ups.back() - ups.front()) / (ups.size() - 1) : 0;
}

// TSALPHA2 and the hand-written step are the same method on the same equations (ts_driver.cpp): with numerical
// damping (rho_inf = 0.5, 0.8) the released cantilever's tip history, its amplitude decay and its period must agree
// to round-off, linear and co-rotational (a large deflection), also for a run switched from one driver to the
// other in the middle through save_state / restore_state. Measured: tip histories within 1.2e-10 of the amplitude
// (linear: one Newton iteration per step, so the last-bit differences of the drivers' arithmetic pass through one
// solve of the ill-conditioned operator per step, doc/shellfe.md) and 1.6e-12 (nonlinear: Newton converges both
// onto one solution). The decay itself is checked against the native driver
// only (both are the scheme's own damping; the period is checked against beam theory above).
TEST(ShellDynamicDrivers, TsAgreesWithNativeWithNumericalDamping) {
  for (bool nonlinear : {false, true})
    for (double rho_inf : {0.5, 0.8}) {
      const int steps = nonlinear ? 240 : 400;  // 3 / 5 periods
      const TipHistory n = tip_history("native", nonlinear, rho_inf, steps);
      const TipHistory t = tip_history("ts", nonlinear, rho_inf, steps);
      const TipHistory sw = tip_history("native", nonlinear, rho_inf, steps, steps / 2);
      double rn, pn, rt, pt;
      decay_and_period(n, &rn, &pn);
      decay_and_period(t, &rt, &pt);
      const double dh = history_difference(n, t), ds = history_difference(n, sw);
      if (rank() == 0)
        std::printf("%s rho_inf %.1f, %d steps: amplitude ratio native %.12f ts %.12f, period native %.9e ts %.9e s; "
                    "tip history max difference / amplitude %.1e (switched in the middle %.1e); Newton iterations "
                    "native %d ts %d\n",
                    nonlinear ? "nonlinear" : "linear", rho_inf, steps, rn, rt, pn, pt, dh, ds, n.iterations,
                    t.iterations);
      EXPECT_GT(rn, 0.0);
      EXPECT_LT(rn, 1.0);  // the scheme damps
      EXPECT_NEAR(rt / rn, 1.0, 1e-9);
      EXPECT_NEAR(pt / pn, 1.0, 1e-9);
      EXPECT_LT(dh, 1e-9);
      EXPECT_LT(ds, 1e-9);
      // the same iterations but where a residual lands within round-off of tol (measured: 1 step in 240)
      EXPECT_NEAR(t.iterations, n.iterations, 0.01 * n.iterations);
    }
}

// An unknown dynamic driver is refused with the option, the value and what is allowed.
TEST(ShellDynamicDrivers, UnknownDriverIsRefused) {
  Problem p = cantilever(0.2, 0.02, 0.002, 7e10, 0.0, 4, 1);
  p.density = 2700;
  PetscOptionsSetValue(NULL, "-shell_dynamic", "newmark");
  try {
    Solver s(p, PETSC_COMM_WORLD);
    ADD_FAILURE() << "no error for -shell_dynamic newmark";
  } catch (const Error &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("-shell_dynamic newmark"), std::string::npos) << m;
    EXPECT_NE(m.find("native"), std::string::npos) << m;
    EXPECT_NE(m.find("ts"), std::string::npos) << m;
  }
  PetscOptionsClearValue(NULL, "-shell_dynamic");
}

// The TS driver applies every Newton correction to the solver's configuration itself: PETSc's line searches are
// refused when the solver is made, and a residual asked at another point (here PETSc's Jacobian test, which
// evaluates it at perturbed unknowns) stops the step with the options named.
TEST(ShellDynamicDrivers, TsRefusesWhatBypassesItsUpdate) {
  Problem p = cantilever(0.2, 0.02, 0.002, 7e10, 0.0, 4, 1);
  p.density = 2700;
  add_tip_load(p, UZ, 1.0);
  PetscOptionsSetValue(NULL, "-shell_dynamic", "ts");
  PetscOptionsSetValue(NULL, "-shell_snes_linesearch_type", "bt");
  try {
    Solver s(p, PETSC_COMM_WORLD);
    ADD_FAILURE() << "no error for -shell_snes_linesearch_type bt with -shell_dynamic ts";
  } catch (const Error &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("-shell_snes_linesearch_type bt"), std::string::npos) << m;
    EXPECT_NE(m.find("-shell_dynamic ts"), std::string::npos) << m;
    EXPECT_NE(m.find("allowed: shell"), std::string::npos) << m;
  }
  PetscOptionsClearValue(NULL, "-shell_snes_linesearch_type");
  PetscOptionsSetValue(NULL, "-shell_snes_test_jacobian", NULL);
  PetscOptionsSetValue(NULL, "-shell_snes_test_jacobian_view", "ascii:/dev/null");  // its report is not needed
  {
    Solver s(p, PETSC_COMM_WORLD);
    try {
      s.advance(1e-4);
      ADD_FAILURE() << "no error for -shell_snes_test_jacobian with -shell_dynamic ts";
    } catch (const Error &e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("-shell_dynamic ts"), std::string::npos) << m;
      EXPECT_NE(m.find("-shell_snes_test_jacobian"), std::string::npos) << m;
    }
  }
  PetscOptionsClearValue(NULL, "-shell_snes_test_jacobian");
  PetscOptionsClearValue(NULL, "-shell_snes_test_jacobian_view");
  PetscOptionsClearValue(NULL, "-shell_dynamic");
}

// Modified Newton in the TS driver (ts_driver.cpp): the input's tangent_reuse kept as PETSc's lagged Jacobian, as
// in a coupled run, where the partner sets new interface springs before every step. The released co-rotational
// cantilever (tip deflection 0.1 of the length) with springs that change at every step (a third of the nodes
// without, the rest up to 0.2 of the tip stiffness 3 E I / L^3 shared among the nodes) is run by full Newton
// (hand-written driver, tangent_reuse 0) and by modified Newton (tangent_reuse 100, the partner's) with both
// drivers. Every step converges to tol 1e-8 on the residual, so the modified runs must follow full Newton's
// history to about that (1e-6 of the largest displacement), with fewer element tangents than full Newton, and the
// two drivers' modified Newton must do the same work. The TS driver ran full Newton whatever tangent_reuse said
// before. Measured: differences 1.7e-10 (both modified runs) and 6e-14 (TS full Newton); iterations / element
// tangents / spring refreshes 487 / 487 / 0 full Newton, 1003 / 182 / 158 native and 970 / 186 / 158 TS modified.
struct SpringRun {
  std::vector<std::vector<Vec3>> u;
  int iterations = 0, tangents = 0, refreshes = 0;  // element tangents formed, spring refreshes
};
static SpringRun run_with_changing_springs(const char *driver, int tangent_reuse, int steps) {
  const double L = 0.2, b = 0.02, t = 0.002, E = 7e10, rho = 2700, I = b * t * t * t / 12;
  const double kb = 3 * E * I / (L * L * L);
  Problem p = cantilever(L, b, t, E, 0.0, 10, 1);
  p.density = rho;
  p.analysis.nonlinear = true;
  p.analysis.rho_inf = 0.8;
  p.analysis.tangent_reuse = tangent_reuse;
  add_tip_load(p, UZ, 7.0);
  const double f1 = 1.875104 * 1.875104 / (2 * M_PI * L * L) * std::sqrt(E * I / (rho * b * t)), dt = 1 / f1 / 80;
  PetscOptionsSetValue(NULL, "-shell_dynamic", driver);
  SpringRun r;
  {
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(4);
    s.set_load_factor(0.0);
    const int N = s.num_nodes();
    std::mt19937 rng(20261221);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const int t0 = petsc_event_count("ShellTangent"), r0 = petsc_event_count("ShellSpringRefresh");
    for (int k = 0; k < steps; ++k) {
      std::vector<double> ks(3 * N, 0.0), u0(3 * N, 0.0);
      for (int n = 0; n < N; ++n) {
        const double x = uni(rng);
        ks[3 * n + 2] = x < 1.0 / 3 ? 0.0 : 0.2 * kb * x / N;
      }
      s.set_interface_springs(ks, u0);
      r.iterations += s.advance(dt).iterations;
      r.u.push_back(s.displacements());
    }
    r.tangents = petsc_event_count("ShellTangent") - t0;
    r.refreshes = petsc_event_count("ShellSpringRefresh") - r0;
  }
  PetscOptionsClearValue(NULL, "-shell_dynamic");
  return r;
}

TEST(ShellDynamicDrivers, TsModifiedNewtonFollowsFullNewtonWithChangingSprings) {
  ASSERT_EQ(PetscLogDefaultBegin(), 0);  // the event counts (tangents)
  const int steps = 160;                 // two periods
  const SpringRun full = run_with_changing_springs("native", 0, steps);
  const SpringRun ts_full = run_with_changing_springs("ts", 0, steps);
  const SpringRun native_mod = run_with_changing_springs("native", 100, steps);
  const SpringRun ts_mod = run_with_changing_springs("ts", 100, steps);
  auto difference = [&](const SpringRun &a) {
    double d = 0, m = 0;
    for (int k = 0; k < steps; ++k)
      for (size_t n = 0; n < a.u[k].size(); ++n)
        d = std::max(d, (a.u[k][n] - full.u[k][n]).norm()), m = std::max(m, full.u[k][n].norm());
    return d / m;
  };
  double wmax = 0;
  for (const auto &u : full.u) wmax = std::max(wmax, u.back().norm());
  const double d_ts_full = difference(ts_full), d_native = difference(native_mod), d_ts = difference(ts_mod);
  if (rank() == 0)
    std::printf("changing springs, %d steps: iterations / element tangents / spring refreshes: native full %d / %d / "
                "%d, ts full %d / %d / %d, native modified %d / %d / %d, ts modified %d / %d / %d; largest difference "
                "from full Newton / largest displacement: ts full %.1e, native modified %.1e, ts modified %.1e\n",
                steps, full.iterations, full.tangents, full.refreshes, ts_full.iterations, ts_full.tangents,
                ts_full.refreshes, native_mod.iterations, native_mod.tangents, native_mod.refreshes, ts_mod.iterations,
                ts_mod.tangents, ts_mod.refreshes, d_ts_full, d_native, d_ts);
  EXPECT_GT(wmax, 0.05 * 0.2);  // the co-rotational regime the test claims (the tip, 0.2 m strip)
  EXPECT_GT(full.tangents, 0);  // the counts are logged
  EXPECT_LT(d_ts_full, 1e-9);   // the two drivers, full Newton (as TsAgreesWithNativeWithNumericalDamping)
  EXPECT_LT(d_native, 1e-6);
  EXPECT_LT(d_ts, 1e-6);
  // modified Newton: fewer element tangents than full Newton (the kept one and the spring refreshes serve)
  EXPECT_LT(native_mod.tangents, full.tangents / 2);
  EXPECT_LT(ts_mod.tangents, ts_full.tangents / 2);
  EXPECT_GT(ts_mod.refreshes, 0);
  // the same method in both drivers: the same work within 10 % (residuals that land within round-off of a test)
  EXPECT_NEAR(ts_mod.tangents, native_mod.tangents, 0.1 * native_mod.tangents);
  EXPECT_NEAR(ts_mod.iterations, native_mod.iterations, 0.1 * native_mod.iterations);
}
