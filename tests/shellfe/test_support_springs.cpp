// Support springs (`spring SET DOF K [rigid]`, Solver::set_spring_anchor): checked against beam theory on a
// cantilever strip (nu = 0, so the strip is a beam: I = b t^3 / 12).
//  - Series spring at the tip (a compliant loading frame): the anchor moved to a pulls the tip through the spring,
//    tip deflection w = k a / (k + kb) and tip reaction k (a - w) = k kb a / (k + kb), kb = 3 E I / L^3.
//  - Rotational spring K at a tip whose deflection d is prescribed (a head clamp of finite stiffness): the tip force
//    is F = d E I / L^3 / (1/3 - kappa / (4 (1 + kappa))), kappa = K L / (E I) (Euler-Bernoulli cantilever with end
//    force F and end moment -K theta); kappa -> infinity gives the fixed-guided 12 E I / L^3, kappa = 0 the free 3.
#include <cstdio>

#include "benchmarks.h"
#include "shellfe/input.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

namespace {
const double L = 1, b = 0.1, t = 0.01, E = 1e9, I = b * t * t * t / 12;

double mean_tip(const Solver &s, int c) {
  double w = 0;
  const auto &tip = s.node_set("tip");
  for (int n : tip) w += s.displacements()[n](c) / tip.size();
  return w;
}
}  // namespace

TEST(ShellSupportSprings, SeriesSpringAtTheTip) {
  const double kb = 3 * E * I / (L * L * L), k = 1.5 * kb, a = 2e-3;  // small: linear regime for both runs
  for (bool nl : {false, true}) {
    Problem p = cantilever(L, b, t, E, 0.0, 20, 1);
    p.analysis.nonlinear = nl;
    p.springs.push_back({"tip", UZ, k, true, 0.0});
    Solver s(p, PETSC_COMM_WORLD);
    s.solve_static(1);
    EXPECT_NEAR(s.reaction("tip")(UZ), 0.0, 1e-12);  // anchor at 0: nothing moves
    for (double frac : {0.5, 1.0}) {   // the anchor moved in two solves, as the partner moves it
      s.set_spring_anchor("tip", UZ, frac * a);
      s.solve_static(1);
      const double w = mean_tip(s, UZ), w_ref = k * frac * a / (k + kb), F = s.reaction("tip")(UZ);
      if (rank() == 0)
        std::printf("series spring (%s, anchor %.0e): tip w %.6e vs %.6e (%.3f %%), reaction %.6e vs %.6e\n",
                    nl ? "nonlinear" : "linear", frac * a, w, w_ref, 100 * (w / w_ref - 1), F, kb * w_ref);
      EXPECT_NEAR(w / w_ref, 1.0, 0.01);
      // the reaction is the spring's force k (a - w) and balances the root's
      EXPECT_NEAR(F, k * (frac * a - w), 1e-9 * std::abs(F));
      EXPECT_NEAR(F / (kb * w_ref), 1.0, 0.01);
      EXPECT_NEAR(F + s.reaction("root")(UZ), 0.0, 1e-8 * std::abs(F));
      // rigid: the tip moves as one in uz
      for (int n : s.node_set("tip")) EXPECT_NEAR(s.displacements()[n].z(), w, 1e-14);
    }
  }
}

TEST(ShellSupportSprings, RotationalHeadSpring) {
  const double d = 1e-3;
  for (double kappa : {0.3, 1.0, 10.0}) {
    for (bool nl : {false, true}) {
      Problem p = cantilever(L, b, t, E, 0.0, 20, 1);
      p.analysis.nonlinear = nl;
      p.prescribed.push_back({"tip", UZ, d});
      p.springs.push_back({"tip", RY, kappa * E * I / L, true, 0.0});
      Solver s(p, PETSC_COMM_WORLD);
      s.solve_static(1);
      const double F = s.reaction("tip")(UZ), F_ref = d * E * I / (L * L * L) / (1.0 / 3 - kappa / (4 * (1 + kappa)));
      if (rank() == 0)
        std::printf("head rotational spring kappa %.1f (%s): tip force %.6e vs beam %.6e (%.3f %%)\n", kappa,
                    nl ? "nonlinear" : "linear", F, F_ref, 100 * (F / F_ref - 1));
      EXPECT_NEAR(F / F_ref, 1.0, 0.01);
      // the spring's moment is the tip's moment reaction: -K theta, theta the tip rotation about Y
      const double theta = s.rotation_vectors()[s.node_set("tip")[0]].y();
      EXPECT_NEAR(s.reaction("tip")(RY), -kappa * E * I / L * theta, 1e-6 * std::abs(kappa * E * I / L * theta));
    }
  }
}

TEST(ShellSupportSprings, SaveRestoreKeepsTheAnchor) {
  Problem p = cantilever(L, b, t, E, 0.0, 10, 1);
  p.analysis.nonlinear = true;
  p.springs.push_back({"tip", UZ, 3 * E * I / (L * L * L), true, 0.0});
  Solver a(p, PETSC_COMM_WORLD), b2(p, PETSC_COMM_WORLD);
  a.set_spring_anchor("tip", UZ, 1e-3);
  a.solve_static(1);
  b2.restore_state(a.save_state());
  a.solve_static(1);
  b2.solve_static(1);  // the restored solver continues from the saved anchor, not from 0
  EXPECT_NEAR(mean_tip(b2, UZ), mean_tip(a, UZ), 1e-12);
  EXPECT_GT(mean_tip(b2, UZ), 1e-4);
}

TEST(ShellSupportSprings, BadUse) {
  Problem p = cantilever(L, b, t, E, 0.0, 4, 1);
  Solver s(p, PETSC_COMM_WORLD);
  EXPECT_THROW(s.set_spring_anchor("tip", UZ, 1.0), Error);  // no spring there
  Problem q = p;
  q.springs.push_back({"root", UZ, 1.0, false, 0.0});         // root is clamped: uz is prescribed
  EXPECT_THROW(q.validate(), Error);
  Problem r = p;
  r.springs.push_back({"tip", UZ, -1.0, false, 0.0});
  EXPECT_THROW(r.validate(), Error);
}
