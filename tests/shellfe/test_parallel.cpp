// Parallel consistency: the solver on all ranks of MPI_COMM_WORLD gives the same displacements as the serial solver
// (PETSC_COMM_SELF, run on every rank) to solver tolerance; tied plate heads (two plates side by side) carry twice
// the force of one plate. Registered with 1, 2 and 4 ranks; every test runs with both static drivers.
#include <cstdio>

#include "benchmarks.h"

using namespace shelltest;

static auto *const petsc_env = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

class ShellParallel : public StaticDriverTest {};
INSTANTIATE_TEST_SUITE_P(Drivers, ShellParallel, ::testing::Values("newton", "snes"));

static double max_diff(const std::vector<Vec3> &a, const std::vector<Vec3> &b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

static double max_norm(const std::vector<Vec3> &a) {
  double m = 0;
  for (const auto &v : a) m = std::max(m, v.norm());
  return m;
}

static void compare(const Problem &p, const char *name) {
  Solver par(p, PETSC_COMM_WORLD), ser(p, PETSC_COMM_SELF);
  par.solve_static();
  ser.solve_static();
  const double d = max_diff(par.displacements(), ser.displacements()), u = max_norm(ser.displacements());
  const double dr = max_diff(par.rotation_vectors(), ser.rotation_vectors()), r = max_norm(ser.rotation_vectors());
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank() == 0) std::printf("%s on %d rank(s): max |u_par - u_ser| / max |u| = %.2e, rotations %.2e\n", name, size, d / u, dr / r);
  EXPECT_LT(d, 1e-8 * u);
  EXPECT_LT(dr, 1e-8 * r);
}

TEST_P(ShellParallel, LinearScordelisLoSameAsSerial) { compare(scordelis_lo(8), "Scordelis-Lo 8x8 linear"); }

TEST_P(ShellParallel, NonlinearCantileverSameAsSerial) {
  Problem p = sze_cantilever(2, 2.0);
  p.analysis.steps = 4;
  compare(p, "Sze cantilever 16x2 nonlinear (P = 2)");
}

// Two piles (normal x, at x = 0 and x = 0.06) with the heads tied in ux; only pile A's head is driven. Each plate
// alone needs F1 for the same head motion, so the pair must need 2 F1, and both heads must move together.
TEST_P(ShellParallel, TiedHeadsOfTwoPlates) {
  auto build = [](bool pair) {
    Problem p;
    p.section = {7e10, 0.3, 5e-4};
    for (int k = 0; k < (pair ? 2 : 1); ++k) {
      PlateSpec ps;
      ps.name = k == 0 ? "A" : "B";
      ps.origin = Vec3(0.06 * k, 0, 0);
      ps.axis_u = Vec3::UnitY();
      ps.axis_v = Vec3::UnitZ();
      ps.length_u = 0.06;
      ps.length_v = 0.16;
      ps.nu = 4;
      ps.nv = 10;
      add_plate(p.mesh, ps);
      p.clamp(ps.name + ".v0");
      p.prescribed.push_back({ps.name + ".v1", RY, 0.0});
    }
    p.prescribed.push_back({"A.v1", UX, 0.015});
    if (pair) p.ties.push_back({"A.v1", "B.v1", {UX}});
    return p;
  };
  Solver one(build(false), PETSC_COMM_WORLD), two(build(true), PETSC_COMM_WORLD);
  one.solve_static();
  two.solve_static();
  const double F1 = one.reaction("A.v1")(UX);
  const double F2 = two.reaction("A.v1")(UX) + two.reaction("B.v1")(UX);
  double worst = 0;
  for (int n : two.node_set("B.v1")) worst = std::max(worst, std::abs(two.displacements()[n].x() - 0.015));
  if (rank() == 0) std::printf("tied heads: one plate %.5f N, pair %.5f N (ratio %.6f), slave head error %.1e m\n", F1, F2, F2 / F1, worst);
  EXPECT_NEAR(F2 / F1, 2.0, 1e-8);
  EXPECT_LT(worst, 1e-12);
}

// An element that fails on one rank only (here the second of two, collapsed by a prescribed tip displacement onto
// the first's edge: zero area, the co-rotational frame is refused) must stop every rank with that element's
// message, not leave the others waiting in the force sum.
TEST_P(ShellParallel, ElementFailingOnOneRankStopsEveryRank) {
  Problem p = cantilever(2.0, 1.0, 0.1, 1e7, 0.0, 2, 1);
  p.analysis.nonlinear = true;
  p.mesh.node_sets["middle"] = nodes_where(p.mesh, [](const Vec3 &x) { return std::abs(x(0) - 1.0) < 1e-12; });
  p.prescribed.push_back({"middle", UX, 0.0});
  p.prescribed.push_back({"tip", UX, -1.0});
  Solver s(p, PETSC_COMM_WORLD);
  try {
    s.solve_static();
    ADD_FAILURE() << "no error for a collapsed element";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("degenerate element"), std::string::npos) << e.what();
  }
}
