// Geometrically nonlinear (co-rotational) benchmarks: Sze, Liu & Lo (2004) cantilever under end shear, the
// end-moment roll-up into a full circle (elastica), and the paper's plate with its head moved 15 mm. Every test runs
// with both static drivers: the hand-written Newton and PETSc's SNES (-shell_nonlinear newton / snes).
#include <cstdio>

#include "benchmarks.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

class ShellNonlinear : public StaticDriverTest {};
INSTANTIATE_TEST_SUITE_P(Drivers, ShellNonlinear, ::testing::Values("newton", "snes"));

static Vec3 mean_disp(const Solver &s, const std::string &set) {
  Vec3 m = Vec3::Zero();
  for (int n : s.node_set(set)) m += s.displacements()[n];
  return m / s.node_set(set).size();
}

// Sze, Liu & Lo 2004 cantilever strip (sze_cantilever, benchmarks.h), end shear P = 4: tip -3.286 along the axis
// and 6.698 transverse (their 16 x 1 S4R mesh reference).
TEST_P(ShellNonlinear, SzeCantileverEndShear) {
  Problem p = sze_cantilever(1, 4.0);
  p.analysis.steps = 10;
  Solver s(p, PETSC_COMM_WORLD);
  const SolveInfo info = s.solve_static();
  const Vec3 u = mean_disp(s, "tip");
  if (rank() == 0)
    std::printf("[%s] Sze cantilever P = 4 (16x1, %d steps, %d Newton its): u = %.4f (ref -3.286, %.2f %%), w = %.4f (ref 6.698, %.2f %%)\n",
                GetParam(), info.steps, info.iterations, u.x(), 100 * (u.x() / -3.286 - 1), u.z(), 100 * (u.z() / 6.698 - 1));
  EXPECT_NEAR(u.x() / -3.286, 1.0, 0.01);
  EXPECT_NEAR(u.z() / 6.698, 1.0, 0.01);
}

// The same problem in one load step that Newton cannot do in 8 iterations: with cutbacks the step is halved until
// it converges, and the answer is the same benchmark value; without cutbacks it fails with a clear error.
TEST_P(ShellNonlinear, SzeCantileverWithCutbacks) {
  Problem p = sze_cantilever(1, 4.0);
  p.analysis.steps = 1;
  p.analysis.max_iter = 8;
  {
    Solver s(p, PETSC_COMM_WORLD);
    EXPECT_THROW(s.solve_static(), Error);
  }
  p.analysis.cutbacks = 6;
  Solver s(p, PETSC_COMM_WORLD);
  const SolveInfo info = s.solve_static();
  const Vec3 u = mean_disp(s, "tip");
  if (rank() == 0) std::printf("[%s] Sze cantilever in 1 step with cutbacks: %d Newton its, u = %.4f, w = %.4f\n", GetParam(), info.iterations, u.x(), u.z());
  EXPECT_NEAR(u.x() / -3.286, 1.0, 0.01);
  EXPECT_NEAR(u.z() / 6.698, 1.0, 0.01);
}

// Modified Newton (tangent kept for up to 4 iterations): same benchmark answer.
TEST_P(ShellNonlinear, SzeCantileverModifiedNewton) {
  Problem p = sze_cantilever(1, 4.0);
  p.analysis.steps = 10;
  p.analysis.tangent_reuse = 4;
  p.analysis.max_iter = 60;
  Solver s(p, PETSC_COMM_WORLD);
  const SolveInfo info = s.solve_static();
  const Vec3 u = mean_disp(s, "tip");
  if (rank() == 0) std::printf("[%s] Sze cantilever, modified Newton: %d iterations, u = %.4f, w = %.4f\n", GetParam(), info.iterations, u.x(), u.z());
  EXPECT_NEAR(u.x() / -3.286, 1.0, 0.01);
  EXPECT_NEAR(u.z() / 6.698, 1.0, 0.01);
}

// End moment M = 2 pi E I / L bends the strip into a full circle: the tip comes back to the root with its
// rotation 2 pi (identity); at half the moment the tip is at x = 0, z = -2 L / pi (half circle).
TEST_P(ShellNonlinear, EndMomentRollUp) {
  const double L = 10;  // the strip's length in end_moment_rollup (benchmarks.h)
  Solver s(end_moment_rollup(), PETSC_COMM_WORLD);
  s.set_load_factor(0.5);
  s.solve_static(10);
  const Vec3 xh = 0.0 * Vec3::Zero() + s.positions()[s.node_set("tip")[0]];
  s.set_load_factor(1.0);
  const SolveInfo info = s.solve_static(10);
  const Vec3 x = s.positions()[s.node_set("tip")[0]] - s.reference_coordinates()[s.node_set("root")[0]];
  const Mat3 Rt = s.rotations()[s.node_set("tip")[0]];
  if (rank() == 0)
    std::printf("[%s] roll-up (20x1, 20 steps): half moment tip at (%.4f, %.4f) (ref 0, %.4f); full moment tip - root = (%.2e, %.2e, %.2e), "
                "|R - I| = %.2e, %d Newton its in the last 10 steps\n",
                GetParam(), xh.x(), xh.z(), -2 * L / M_PI, x.x(), x.y(), x.z(), (Rt - Mat3::Identity()).norm(), info.iterations);
  EXPECT_LT(std::abs(xh.x()), 0.005 * L);
  EXPECT_NEAR(xh.z(), -2 * L / M_PI, 0.005 * L);
  EXPECT_LT(x.norm(), 0.005 * L);  // back at the root within 0.5 % of the length
  EXPECT_LT((Rt - Mat3::Identity()).norm(), 1e-3);
}

// The paper's plate alone: 60 mm wide, 160 mm free height, 0.5 mm, E 7e10, nu 0.3, clamped at the bottom, head
// moved 15 mm in X. Beam theory: fixed-guided 12 EI d / L^3, free head 3 EI d / L^3. For a 60 mm wide strip the
// anticlastic curvature is suppressed (b^2 / (R t) ~ 25 >> 1), so the plate stiffness E t^3 b / (12 (1 - nu^2))
// applies rather than E t^3 b / 12: the linear FE result must lie between the two (closer to the plate value; the
// free edges soften it slightly).
// Nonlinear, head free to move in Z: the elastica correction is of order (d/L)^2 (~1 %), and the large deflection
// couples the anticlastic curvature to membrane strains (Searle / Ashwell effect), which moves the stiffness
// further toward the plate value: the result must stay between the beam and the plate values (2 % allowed for the
// elastica part). With the head held in Z
// (the paper's wording) the plate must lengthen by sqrt(L^2 + d^2) - L = 0.70 mm: it acts as a tie, and the head
// force is dominated by the membrane force, F ~ E t b (sqrt(L^2 + d^2) - L) / L * d / sqrt(L^2 + d^2) (a string
// estimate; checked within 10 %).
static double head_force(bool guided, bool hold_z, bool nonlinear, int steps) {
  Problem p = paper_plate(0.015, guided, hold_z);
  p.analysis.nonlinear = nonlinear;
  p.analysis.steps = steps;
  Solver s(p, PETSC_COMM_WORLD);
  s.solve_static();
  return s.reaction("pile.v1")(UX);
}

TEST_P(ShellNonlinear, PaperPlateHeadMoved15mm) {
  const double E = 7e10, nu = 0.3, t = 5e-4, b = 0.06, L = 0.16, d = 0.015;
  const double EI_beam = E * t * t * t * b / 12, EI_plate = EI_beam / (1 - nu * nu);
  const double Lc = std::sqrt(L * L + d * d), string = E * t * b * (Lc - L) / L * d / Lc;
  struct Case {
    const char *name;
    bool guided;
    double k;
  } cases[] = {{"fixed-guided", true, 12}, {"free head", false, 3}};
  for (const auto &c : cases) {
    const double beam = c.k * EI_beam * d / (L * L * L), plate = c.k * EI_plate * d / (L * L * L);
    const double lin = head_force(c.guided, false, false, 1);
    const double nl_free = head_force(c.guided, false, true, 5), nl_held = head_force(c.guided, true, true, 10);
    if (rank() == 0)
      std::printf("paper plate, %s: %g EI d/L^3 = %.4f N (beam EI), %.4f N (plate EI); FE linear %.4f N; "
                  "FE nonlinear, head free in Z %.4f N (%+.2f %%); head held in Z %.1f N (string estimate %.1f N)\n",
                  c.name, c.k, beam, plate, lin, nl_free, 100 * (nl_free / lin - 1), nl_held, string + lin);
    EXPECT_GT(lin, 0.99 * beam);
    EXPECT_LT(lin, 1.01 * plate);
    EXPECT_GT(nl_free, 0.98 * beam);
    EXPECT_LT(nl_free, 1.02 * plate);
    EXPECT_NEAR(nl_held / (string + lin), 1.0, 0.10);
  }
}

// An unknown static driver is refused with the option, the value and what is allowed.
TEST(ShellNonlinearDriver, UnknownDriverIsRefused) {
  Problem p = cantilever(10, 1, 0.1, 1.2e6, 0.0, 4, 1);
  p.analysis.nonlinear = true;
  PetscOptionsSetValue(NULL, "-shell_nonlinear", "trust");
  try {
    Solver s(p, PETSC_COMM_WORLD);
    ADD_FAILURE() << "no error for -shell_nonlinear trust";
  } catch (const Error &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("-shell_nonlinear trust"), std::string::npos) << m;
    EXPECT_NE(m.find("newton"), std::string::npos) << m;
    EXPECT_NE(m.find("snes"), std::string::npos) << m;
  }
  PetscOptionsClearValue(NULL, "-shell_nonlinear");
}
